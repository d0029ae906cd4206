//! The node grid GenCase draws on.
//!
//! Nodes are at `pointmin + (i, j, k)·dp`. The number of nodes per axis is `⌊(pointmax −
//! pointmin)/dp⌋` computed in f64 without any tolerance, and at least 1 (the y axis of a 2D
//! case): GenCase v5.0 reports `Domain points: 131 x 1 x 25` for CaseOpenChannel_Re100, whose
//! x span 10.56/0.08 evaluates to 131.99999999999997, and `241 x 123 x 123` for CaseDambreak
//! (2.05/0.0085 = 241.18). A node exactly at `pointmax` is therefore never part of the lattice
//! (CasePendulum: x span 2/0.05 = 40 gives nodes 0..=39). `tests/gencase_counts.rs` checks this
//! against every reference `.out`.
//!
//! Each node stores its type (void, fluid, bound) and its local mk (the `mkfluid` or `mkbound`
//! value, not the global Mk). Nodes are stored x-major, then y, then z (z fastest), which is
//! also GenCase's in-block particle order.

use crate::case::commands::NodeType;
use crate::case::Definition;

/// Bytes per node: one for the type, two for the mk.
const BYTES_PER_NODE: u64 = 3;

/// Nodes per axis of the lattice of `def` (see the module comment for the rule).
pub fn node_counts(def: &Definition) -> [u64; 3] {
    def.node_counts()
}

/// Memory the lattice of `def` needs, in bytes, computed before anything is allocated.
pub fn estimate_bytes(def: &Definition) -> u64 {
    let [nx, ny, nz] = node_counts(def);
    nx.saturating_mul(ny)
        .saturating_mul(nz)
        .saturating_mul(BYTES_PER_NODE)
}

/// Why a lattice cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LatticeError {
    /// The lattice would need more memory than allowed.
    #[error(
        "the lattice of {nodes} nodes ({nx} x {ny} x {nz}) needs {bytes} bytes, above the limit \
         of {limit} bytes: use a larger dp or a smaller pointmin..pointmax"
    )]
    TooLarge {
        /// Nodes along x.
        nx: u64,
        /// Nodes along y.
        ny: u64,
        /// Nodes along z.
        nz: u64,
        /// Total nodes.
        nodes: u64,
        /// Bytes needed.
        bytes: u64,
        /// The limit.
        limit: u64,
    },
}

/// Type codes stored per node.
const VOID: u8 = 0;
const FLUID: u8 = 1;
const BOUND: u8 = 2;

fn code(t: NodeType) -> u8 {
    match t {
        NodeType::Void => VOID,
        NodeType::Fluid => FLUID,
        NodeType::Bound => BOUND,
    }
}

fn decode(c: u8) -> NodeType {
    match c {
        FLUID => NodeType::Fluid,
        BOUND => NodeType::Bound,
        _ => NodeType::Void,
    }
}

/// The node grid with a type and an mk per node.
#[derive(Debug, Clone)]
pub struct Lattice {
    /// Position of node (0, 0, 0): `pointmin` (y = `data2dposy` in 2D).
    pub origin: [f64; 3],
    /// Node spacing.
    pub dp: f64,
    /// Nodes per axis.
    pub dims: [usize; 3],
    /// Whether the case is 2D (x–z, at y = `origin[1]`).
    pub data2d: bool,
    types: Vec<u8>,
    mks: Vec<u16>,
}

impl Lattice {
    /// Allocates the void lattice of `def`, refusing when it needs more than `limit_bytes`.
    pub fn new(def: &Definition, limit_bytes: u64) -> Result<Lattice, LatticeError> {
        let [nx, ny, nz] = node_counts(def);
        let bytes = estimate_bytes(def);
        let nodes = nx.saturating_mul(ny).saturating_mul(nz);
        if bytes > limit_bytes || usize::try_from(nodes).is_err() {
            return Err(LatticeError::TooLarge {
                nx,
                ny,
                nz,
                nodes,
                bytes,
                limit: limit_bytes,
            });
        }
        let n = nodes as usize;
        let mut origin = def.pointmin;
        if def.data2d {
            origin[1] = def.data2dposy;
        }
        Ok(Lattice {
            origin,
            dp: def.dp,
            dims: [nx as usize, ny as usize, nz as usize],
            data2d: def.data2d,
            types: vec![VOID; n],
            mks: vec![0; n],
        })
    }

    /// Total number of nodes.
    pub fn len(&self) -> usize {
        self.types.len()
    }

    /// Whether the lattice has no node (never true for a lattice made by [`Lattice::new`]).
    pub fn is_empty(&self) -> bool {
        self.types.is_empty()
    }

    /// Linear index of node `(i, j, k)` (z fastest).
    pub fn index(&self, [i, j, k]: [usize; 3]) -> usize {
        (i * self.dims[1] + j) * self.dims[2] + k
    }

    /// Node `(i, j, k)` of a linear index.
    pub fn node(&self, idx: usize) -> [usize; 3] {
        let k = idx % self.dims[2];
        let r = idx / self.dims[2];
        [r / self.dims[1], r % self.dims[1], k]
    }

    /// Position of node `(i, j, k)`: `origin + index·dp` per axis.
    pub fn position(&self, n: [usize; 3]) -> [f64; 3] {
        std::array::from_fn(|a| self.origin[a] + n[a] as f64 * self.dp)
    }

    /// The coordinate `x` on axis `a` in units of dp from the origin (node `i` is at `i`).
    pub fn grid_coord(&self, a: usize, x: f64) -> f64 {
        (x - self.origin[a]) / self.dp
    }

    /// The position of the node nearest to `p` (`⌊g + ½⌋` per axis, as drawing snaps points),
    /// on the unbounded lattice; in 2D, y is not a lattice axis and is kept.
    pub fn nearest_node(&self, p: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|a| {
            if self.data2d && a == 1 {
                p[a]
            } else {
                self.origin[a] + (self.grid_coord(a, p[a]) + 0.5).floor() * self.dp
            }
        })
    }

    /// Type of the node at a linear index.
    pub fn node_type(&self, idx: usize) -> NodeType {
        decode(self.types[idx])
    }

    /// Local mk of the node at a linear index (0 for void nodes).
    pub fn mk(&self, idx: usize) -> u16 {
        self.mks[idx]
    }

    /// Sets the node at a linear index (void nodes get mk 0).
    pub fn set(&mut self, idx: usize, t: NodeType, mk: u16) {
        self.types[idx] = code(t);
        self.mks[idx] = if t == NodeType::Void { 0 } else { mk };
    }

    /// Every node's type and mk in storage order (x-major, z fastest).
    pub fn nodes(&self) -> impl Iterator<Item = (NodeType, u16)> + '_ {
        self.types
            .iter()
            .zip(&self.mks)
            .map(|(&t, &m)| (decode(t), m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn def(pmin: [f64; 3], pmax: [f64; 3], dp: f64) -> Definition {
        let data2d = pmin[1] == pmax[1];
        Definition {
            dp,
            pointref: None,
            pointmin: pmin,
            pointmax: pmax,
            data2d,
            data2dposy: if data2d { pmin[1] } else { 0.0 },
        }
    }

    #[test]
    fn counts_follow_gencase_domain_points() {
        // CaseDambreak: 241 x 123 x 123.
        let d = def([-0.05; 3], [2.0, 1.0, 1.0], 0.0085);
        assert_eq!(node_counts(&d), [241, 123, 123]);
        // CaseOpenChannel_Re100 (2D): 131 x 1 x 25.
        let d = def([-0.96, 0.0, -0.32], [9.6, 0.0, 1.68], 0.08);
        assert_eq!(node_counts(&d), [131, 1, 25]);
        // CasePendulum: 40 x 180 x 151.
        let d = def([4.0, 0.5, -0.1], [6.0, 9.5, 7.5], 0.05);
        assert_eq!(node_counts(&d), [40, 180, 151]);
    }

    #[test]
    fn refuses_above_the_limit_before_allocating() {
        let d = def([0.0; 3], [1000.0; 3], 0.001);
        assert_eq!(estimate_bytes(&d), 3 * 1_000_000u64.pow(3));
        let e = Lattice::new(&d, 1 << 30).unwrap_err();
        assert!(e.to_string().contains("above the limit"), "{e}");
    }

    #[test]
    fn index_round_trips_and_sets_nodes() {
        let d = def([0.0; 3], [0.5, 0.35, 0.4], 0.1);
        let mut l = Lattice::new(&d, 1 << 20).unwrap();
        assert_eq!(l.dims, [5, 3, 4]);
        for idx in 0..l.len() {
            assert_eq!(l.index(l.node(idx)), idx);
        }
        let idx = l.index([2, 1, 3]);
        l.set(idx, NodeType::Bound, 7);
        assert_eq!((l.node_type(idx), l.mk(idx)), (NodeType::Bound, 7));
        l.set(idx, NodeType::Void, 7);
        assert_eq!((l.node_type(idx), l.mk(idx)), (NodeType::Void, 0));
        assert_eq!(l.position([2, 1, 3]), [0.2, 0.1, 0.30000000000000004]);
    }
}
