//! The physics as pure functions, written once and followed by every backend (and by GenCase for
//! the initial state): equation of state, kernels, and the pair terms as they are added.

pub mod dt_file;
pub mod eos;
pub mod integrate;
pub mod kernels;
pub mod mdbc;
pub mod pair;
pub mod scheme;
pub mod shifting;
pub mod shifting_adv;
pub mod sps;
