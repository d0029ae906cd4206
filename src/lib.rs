//! deltasph: reruns DualSPHysics / SPHysics case files unchanged with a δ-SPH solver.
//!
//! The pipeline (see `docs/ARCHITECTURE.md`): case files are read into a typed [`case::Case`];
//! later stages generate particles, run the solver and write DualSPHysics-layout outputs.

pub mod backend;
pub mod case;
pub mod cli;
pub mod compat;
pub mod diag;
pub mod gencase;
pub mod geometry;
pub mod io;
pub mod mklist;
pub mod motion;
pub mod physics;
pub mod post;
pub mod runner;
pub mod solver;
pub mod validate;
