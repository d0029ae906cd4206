//! GenCase: runs a case's command program on the lattice and produces the initial particles.
//!
//! [`generate`] allocates the [`lattice::Lattice`] of `<definition>` (refusing above
//! [`GenOptions::max_lattice_bytes`]), runs the program with [`draw::run`], and turns the
//! non-void nodes into particles in GenCase's id order:
//! - blocks fixed → moving → floating → fluid, each kind sorted by mk (a mkbound is moving
//!   when an `<objreal ref>` of `<motion>` names it, floating when a `<floating mkbound>` does);
//! - inside a block, x-major, then y, then z (z fastest). Evidence: in all 25 reference `.bi4`
//!   files the ids run 0..n in file order and every block's positions increase
//!   lexicographically in (x, y, z), except CaseFlexibleGate's and CaseWaveTank's fluid blocks
//!   and CaseWaveTank's free-drawn block;
//! - a block named by `<mkorientfluid|mkorientbound mk orient>` is then sorted by its nodes in
//!   the `orient` order, outermost axis first, an upper-case axis downwards (a stable sort: the
//!   two particles of a body-centred node keep their order). CaseFlexibleGate and CaseWaveTank, the
//!   two reference cases with a fluid mk 0 and `orient="Xyz"`, list their fluid x descending,
//!   z ascending inside, and ours now do; no reference shows another orient.
//!
//! Free drawing (`setfrdrawmode`, [`draw::free`]) adds off-lattice particles: the lattice nodes
//! within 0.75 dp of them are void when the program ends, and each goes into the block of its
//! type and mk after that block's lattice particles (no reference case mixes both in a block),
//! ordered by nearest node then z. GenCase's order of CaseWaveTank's free block is another one
//! (1208 of its 1659 particles at the same id), by a sort not identified yet.
//!
//! Positions are `pointmin + index·dp` per axis (y = `data2dposy` in 2D); a node of a
//! body-centred cubic lattice gives two particles around it ([`bcc`]).

pub mod bcc;
pub mod draw;
pub mod lattice;
pub mod mkcells;
pub mod normals;
pub mod output;
pub mod packing;
pub mod relax;
pub mod shapeout;

use crate::case::commands::NodeType;
use crate::case::processed::{BlockKind, ParticleBlock};
use crate::case::Case;
use crate::diag::{Diagnostics, Level, Pos};

/// Options of [`generate`].
#[derive(Debug, Clone, PartialEq)]
pub struct GenOptions {
    /// Largest lattice allowed, in bytes (see [`lattice::estimate_bytes`]).
    pub max_lattice_bytes: u64,
}

impl Default for GenOptions {
    fn default() -> Self {
        GenOptions {
            max_lattice_bytes: 8 << 30,
        }
    }
}

/// Why a case cannot be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenError {
    /// The lattice is too large.
    #[error(transparent)]
    Lattice(#[from] lattice::LatticeError),
    /// A command (or a feature of one) deltasph does not implement yet.
    #[error("line {pos}: {path}: {command}: {why}")]
    Unimplemented {
        /// GenCase's name of the command.
        command: &'static str,
        /// Where it is written.
        pos: Pos,
        /// Its element path.
        path: String,
        /// What is missing.
        why: String,
    },
    /// A command GenCase would reject.
    #[error("line {pos}: {path}: {message}")]
    Invalid {
        /// Where it is written.
        pos: Pos,
        /// Its element path.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// More particles than 32-bit ids can number.
    #[error("{0} particles or more: above the 4294967295 that 32-bit particle ids allow")]
    TooManyParticles(u64),
    /// A `<lattice>` code this generator cannot lay out.
    #[error("<lattice {attr}=\"{code}\">: {why}")]
    LatticeKind {
        /// `bound` or `fluid`.
        attr: &'static str,
        /// The code written.
        code: u32,
        /// Why it cannot be used.
        why: &'static str,
    },
}

/// One generated particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GenParticle {
    /// Position [m].
    pub pos: [f64; 3],
    /// Position of its lattice node [m]: `pos` on a cubic lattice, the pair's midpoint on a
    /// body-centred one (GenCase computes the depth, the densities and the floating bodies on
    /// the nodes, see [`output`]).
    pub node: [f64; 3],
    /// Block kind.
    pub kind: BlockKind,
    /// mkbound or mkfluid.
    pub mk_local: u32,
    /// Global Mk.
    pub mk: u32,
}

/// What [`generate`] produces.
#[derive(Debug, Clone)]
pub struct Generated {
    /// Particles in GenCase id order (the index is the id).
    pub particles: Vec<GenParticle>,
    /// One block per (kind, mk), in id order.
    pub blocks: Vec<ParticleBlock>,
    /// Messages about the generation.
    pub diags: Diagnostics,
    /// The shape files `shapeout` asked for (written by [`output::write_outputs`]).
    pub shape_files: Vec<draw::surface::ShapeFile>,
    /// The debug files `drawbathymetry` asked for (written by [`output::write_outputs`]).
    pub debug_files: Vec<draw::bathymetry::DebugFile>,
    /// The `MkCells` files: `cellsout`'s, in order, then the final lattice's (`-save:vtkcells`).
    pub cells_files: Vec<mkcells::CellsFile>,
}

/// Runs GenCase on `case`.
pub fn generate(case: &Case, opts: &GenOptions) -> Result<Generated, GenError> {
    let layout_bound = node_layout(case, "bound", case.constants_def.lattice_bound)?;
    let layout_fluid = node_layout(case, "fluid", case.constants_def.lattice_fluid)?;
    let mut lat = lattice::Lattice::new(&case.definition, opts.max_lattice_bytes)?;
    let run = draw::run(&mut lat, &case.program)?;

    let kind_of = |t: NodeType, mk: u32| -> BlockKind {
        if t == NodeType::Fluid {
            BlockKind::Fluid
        } else if case
            .floatings
            .bodies
            .iter()
            .any(|f| f.mkbound.contains(&mk))
        {
            BlockKind::Floating
        } else if case
            .motion
            .all_objects()
            .iter()
            .any(|o| o.reference == Some(mk))
        {
            BlockKind::Moving
        } else {
            BlockKind::Fixed
        }
    };
    // Count per (type, mk) in a flat table (no per-node allocation or map lookup), then place
    // each node at its block's next id.
    let slot_of = |t: NodeType, mk: u16| -> Option<usize> {
        match t {
            NodeType::Void => None,
            NodeType::Bound => Some(usize::from(mk)),
            NodeType::Fluid => Some((1 << 16) + usize::from(mk)),
        }
    };
    let layout_of_slot = |s: usize| {
        if s >> 16 == 0 {
            layout_bound
        } else {
            layout_fluid
        }
    };
    let mut counts = vec![0u32; 2 << 16];
    for (t, mk) in lat.nodes() {
        if let Some(s) = slot_of(t, mk) {
            counts[s] += 1;
        }
    }
    let mut free_counts = vec![0u64; 2 << 16];
    for f in &run.free {
        if let Some(s) = slot_of(f.kind, f.mk) {
            free_counts[s] += 1;
        }
    }
    let mut total = 0u64;
    for (s, n) in counts.iter_mut().enumerate() {
        let particles = u64::from(*n) * u64::from(layout_of_slot(s).per_node()) + free_counts[s];
        total += particles;
        *n = u32::try_from(particles).map_err(|_| GenError::TooManyParticles(total))?;
    }
    if u32::try_from(total).is_err() {
        return Err(GenError::TooManyParticles(total));
    }
    let mut order: Vec<(BlockKind, u32, u32, usize)> = counts
        .iter()
        .enumerate()
        .filter(|&(_, &n)| n > 0)
        .map(|(s, _)| {
            let local = (s & 0xffff) as u32;
            let (ty, global) = if s >> 16 == 0 {
                (NodeType::Bound, case.mkconfig.bound_mk(local))
            } else {
                (NodeType::Fluid, case.mkconfig.fluid_mk(local))
            };
            (kind_of(ty, local), global, local, s)
        })
        .collect();
    order.sort_by_key(|&(k, global, _, _)| (k, global));
    let mut blocks = Vec::with_capacity(order.len());
    // Per slot: the block index, and per block its next id.
    let mut block_of = vec![usize::MAX; 2 << 16];
    let mut next = Vec::with_capacity(order.len());
    let mut begin = 0u32;
    // Moving blocks refer to their motion by their index among the moving blocks (GenCase's
    // `refmotion`; the processed `<motion>` is renumbered the same way).
    let mut moving = 0u32;
    for &(kind, mk, mk_local, s) in &order {
        let count = counts[s];
        block_of[s] = blocks.len();
        next.push(begin as usize);
        let refmotion = (kind == BlockKind::Moving).then(|| {
            moving += 1;
            moving - 1
        });
        blocks.push(ParticleBlock {
            kind,
            mk_local,
            mk,
            begin,
            count,
            refmotion,
            floating: None,
        });
        begin += count;
    }
    let filler = GenParticle {
        pos: [0.0; 3],
        node: [0.0; 3],
        kind: BlockKind::Fixed,
        mk_local: 0,
        mk: 0,
    };
    let mut particles = vec![filler; begin as usize];
    // Slab by slab of x: the first particle of every node of the slab, then the second (BCC).
    let slab = lat.dims[1] * lat.dims[2];
    let passes = layout_bound.per_node().max(layout_fluid.per_node()) as usize;
    for first in (0..lat.len()).step_by(slab.max(1)) {
        for pass in 0..passes {
            for idx in first..first + slab {
                let Some(s) = slot_of(lat.node_type(idx), lat.mk(idx)) else {
                    continue;
                };
                let Some(off) = layout_of_slot(s).offsets().get(pass) else {
                    continue;
                };
                let b = block_of[s];
                let block = &blocks[b];
                let at = lat.position(lat.node(idx));
                particles[next[b]] = GenParticle {
                    // A zero offset leaves the node's coordinate untouched (the sign of 0.0 too).
                    pos: std::array::from_fn(|a| {
                        if off[a] == 0.0 {
                            at[a]
                        } else {
                            at[a] + off[a] * lat.dp
                        }
                    }),
                    node: at,
                    kind: block.kind,
                    mk_local: block.mk_local,
                    mk: block.mk,
                };
                next[b] += 1;
            }
        }
    }
    // Free particles after the lattice particles of their block, in `draw::free::sort_key` order.
    let mut free = run.free.clone();
    free.sort_by(|a, b| {
        let (ka, kb) = (draw::free::sort_key(&lat, a), draw::free::sort_key(&lat, b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    for f in &free {
        let Some(s) = slot_of(f.kind, f.mk) else {
            continue;
        };
        let b = block_of[s];
        let block = &blocks[b];
        particles[next[b]] = GenParticle {
            pos: f.pos,
            node: f.pos,
            kind: block.kind,
            mk_local: block.mk_local,
            mk: block.mk,
        };
        next[b] += 1;
    }
    for orient in &case.mkconfig.orient {
        let Some(key) = orient_key(&orient.orient) else {
            continue;
        };
        let fluid = orient.fluid;
        for b in blocks
            .iter()
            .filter(|b| (b.kind == BlockKind::Fluid) == fluid && b.mk_local == orient.mk)
        {
            let range = b.begin as usize..(b.begin + b.count) as usize;
            sort_by_orientation(&mut particles[range], &key);
        }
    }
    let mut diags = draw::mesh::warnings(case);
    for n in run.notices {
        diags.push(&case.file, n.pos, Level::Warning, &n.path, n.message);
    }
    Ok(Generated {
        particles,
        blocks,
        diags,
        shape_files: run.shape_files,
        debug_files: run.debug_files,
        cells_files: run.cells_files,
    })
}

/// The sort keys of an `orient` attribute (`Xyz`): (axis, descending) from the outermost key
/// to the innermost, an upper-case letter sorting that axis downwards; `None` for GenCase's own
/// order `xyz`, which the particles already have. Evidence: the only reference cases with a
/// fluid mk 0 and `<mkorientfluid mk="0" orient="Xyz"/>`, CaseFlexibleGate and CaseWaveTank,
/// list their fluid x descending and z ascending inside (`tests/gencase_positions.rs`).
fn orient_key(orient: &str) -> Option<[(usize, bool); 3]> {
    if orient == "xyz" {
        return None;
    }
    let mut key = [(0, false); 3];
    for (k, c) in orient.chars().take(3).enumerate() {
        key[k] = (
            match c.to_ascii_lowercase() {
                'x' => 0,
                'y' => 1,
                _ => 2,
            },
            c.is_ascii_uppercase(),
        );
    }
    Some(key)
}

/// Sorts `particles` (stably) by their nodes under `key` (see [`orient_key`]).
fn sort_by_orientation(particles: &mut [GenParticle], key: &[(usize, bool); 3]) {
    particles.sort_by(|p, q| {
        key.iter()
            .map(|&(axis, descending)| {
                let c = p.node[axis].total_cmp(&q.node[axis]);
                if descending {
                    c.reverse()
                } else {
                    c
                }
            })
            .find(|c| c.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
}

/// The node layout of `<lattice attr="code">`, refusing what is not implemented.
fn node_layout(case: &Case, attr: &'static str, code: u32) -> Result<bcc::NodeLayout, GenError> {
    let err = |why| GenError::LatticeKind { attr, code, why };
    let layout = bcc::NodeLayout::from_code(code)
        .ok_or_else(|| err("must be 1 (cubic) or 2 (body-centred cubic)"))?;
    if layout == bcc::NodeLayout::Bcc && case.definition.data2d {
        return Err(err(
            "a body-centred cubic lattice in a 2D case is not implemented",
        ));
    }
    Ok(layout)
}
