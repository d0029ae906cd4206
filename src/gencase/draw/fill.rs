//! `fillbox`, `fillpoint`, `fillvoidpoint`: seeded flood fills.
//!
//! Rules (checked against GenCase v5.0 counts):
//! - The seed is snapped to its nearest node; nothing is filled when that node is outside the
//!   region or its type is not one `<modefill>` lists (`fillvoidpoint` = `void`). Both are
//!   reported as warnings, and so is a `fillpoint`/`fillvoidpoint` that reaches the lattice's
//!   edge (its seed is not enclosed: no reference case does either).
//! - The fill spreads through the six face neighbours (x±1, y±1, z±1) over nodes whose type is
//!   listed in `<modefill>`, and gives them the current mk. A `mkfluid` (`mkbound`) attribute
//!   limits the fluid (boundary) nodes it may spread over to that mk, as on `redraw`; it does
//!   not change what is painted. Evidence: CasePump's `fillbox mkbound="0"` with `<modefill>
//!   void` after `setmkfluid mk="1"`, where GenCase's 758180 nodes are fluid mk 1 and its
//!   boundary mk 0 holds the mesh's nodes only; CaseBathymetryWalls' `setmkvoid` + `redraw
//!   mkbound="1"` erases its mk 1 nodes.
//! - `fillbox` limits the fill to the box's snapped node range (`drawbox`'s rule, ties up)
//!   minus its border nodes: `snap(lo)+1 ..= snap(hi)−1` per axis. Evidence: CaseFloating fills the
//!   tank 0..16 × 0..6 × 0..4 at dp 0.1 from −1 (grid z bound exactly 50) and GenCase gives
//!   338439 = 149 × 59 × 39 − 21 × 21 × 10 fluid nodes, so the layer z = 50 is not filled;
//!   CaseDambreakNN fills 0..0.3 in z at dp 0.0085 from −0.05 (grid 41.18, snapped to 41) and
//!   GenCase fills z 7..=40 only (60996 = 46 × 39 × 34 per phase), so the border is excluded
//!   even where the bound is not on a node. Bounds are `point + size` in f64 before snapping:
//!   CaseRZ_Coupling's fill top is −2 + 2.8 = 0.7999999999999998 (grid 112.49999…, snapped to
//!   112, filled up to 111: 43056 = 897 × 48) while CaseSloshingAcc's top 0 + 0.093 is at grid
//!   546.5 exactly, snapped up to 547 (filled up to 546: 20654).
//! - `setboxlimitmode mode="full"` keeps the border nodes in the region (`snap(lo) ..=
//!   snap(hi)`); `inner` is the default. Evidence: CaseSloshingLR fills z 0..0.093 at dp 0.004
//!   from −0.4 (grid 100..123.25) after `full`: GenCase's 5152 fluid = 224 × 23 fills z 101..=123
//!   (z 100 is the tank's bottom), where `inner` would stop at 122 (224 × 22 = 4928).
//! - Under a rotation (deltasph's rule: no reference case rotates a fill or redraw box) the
//!   region is the nodes whose coordinates in the box's own frame lie more than half a dp
//!   (in world units) inside each face under `inner`, or at most half a dp outside under
//!   `full`. On an axis-aligned box that is the node range above, up to ties.

use super::matrix::Affine;
use super::{Painter, Span};
use crate::case::commands::{BoxGeom, BoxLimitMode, MkOverride, ModeFill, NodeType, Xyz};
use crate::gencase::lattice::Lattice;

/// Whether a node of type `t` and mk `mk` may be filled under `mode`, its fluid or boundary
/// nodes limited to the mk `only` names for their type, if any.
fn fillable(mode: ModeFill, only: &MkOverride, t: NodeType, mk: u16) -> bool {
    let of_mk = |m: Option<u32>| m.is_none_or(|m| m == u32::from(mk));
    match t {
        NodeType::Void => mode.contains(ModeFill::VOID),
        NodeType::Fluid => mode.contains(ModeFill::FLUID) && of_mk(only.mkfluid),
        NodeType::Bound => mode.contains(ModeFill::BOUND) && of_mk(only.mkbound),
    }
}

/// The nodes a `fillbox`, `fillpoint`, `redrawbox` or `redrawnearbox` may change.
#[derive(Debug, Clone, Copy)]
pub(super) struct Region {
    /// The node range: the whole region of an axis-aligned box, a bound of a rotated one.
    span: [Span; 3],
    /// A rotated box: the inverse matrix and the box's own bounds, moved by the half dp of the
    /// limit mode along each axis.
    rotated: Option<(Affine, Xyz, Xyz)>,
}

impl Region {
    /// Every node.
    pub(super) fn whole() -> Region {
        Region {
            span: [Span {
                lo: i64::MIN / 2,
                hi: i64::MAX / 2,
            }; 3],
            rotated: None,
        }
    }

    /// The region of box `g` under matrix `m` and `setboxlimitmode` `limit`: for an
    /// axis-aligned matrix its snapped node range (as `drawbox` snaps it), without the border
    /// nodes under `inner` (the default); under a rotation, the module's rule. Errors for a
    /// matrix that flattens the box (a zero scale).
    pub(super) fn of_box(
        p: &Painter<'_>,
        m: &Affine,
        g: &BoxGeom,
        limit: BoxLimitMode,
    ) -> Result<Region, String> {
        let far: Xyz = std::array::from_fn(|k| g.point[k] + g.size[k]);
        if m.is_axis_aligned() {
            let (a, b) = (m.apply(g.point), m.apply(far));
            let shrink = i64::from(limit == BoxLimitMode::Inner);
            let span = std::array::from_fn(|k| {
                let s = p.snap_range(k, a[k].min(b[k]), a[k].max(b[k]));
                Span {
                    lo: s.lo + shrink,
                    hi: s.hi - shrink,
                }
            });
            return Ok(Region {
                span,
                rotated: None,
            });
        }
        let inv = m
            .inverse()
            .ok_or("a box under a matrix with a zero scale has no inside")?;
        let sign = if limit == BoxLimitMode::Inner {
            1.0
        } else {
            -1.0
        };
        let margin: Xyz = std::array::from_fn(|k| sign * 0.5 * p.lat.dp / m.axis_scale(k));
        let lo: Xyz = std::array::from_fn(|k| g.point[k].min(far[k]) + margin[k]);
        let hi: Xyz = std::array::from_fn(|k| g.point[k].max(far[k]) - margin[k]);
        let corners: Vec<Xyz> = (0..8)
            .map(|n| {
                m.apply(std::array::from_fn(|a| {
                    if n >> a & 1 == 1 {
                        hi[a]
                    } else {
                        lo[a]
                    }
                }))
            })
            .collect();
        let span = std::array::from_fn(|k| {
            let (mn, mx) = corners
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
                    (a.min(c[k]), b.max(c[k]))
                });
            Span {
                lo: p.lat.grid_coord(k, mn).floor() as i64,
                hi: p.lat.grid_coord(k, mx).ceil() as i64,
            }
        });
        Ok(Region {
            span,
            rotated: Some((inv, lo, hi)),
        })
    }

    /// Whether the region is a rotated box's (deltasph's rule).
    pub(super) fn is_rotated(&self) -> bool {
        self.rotated.is_some()
    }

    /// Whether node `n` (of the lattice) lies in the region.
    pub(super) fn contains(&self, lat: &Lattice, n: [usize; 3]) -> bool {
        let in_span = (0..3).all(|a| (self.span[a].lo..=self.span[a].hi).contains(&(n[a] as i64)));
        in_span
            && self.rotated.as_ref().is_none_or(|(inv, lo, hi)| {
                let q = inv.apply(lat.position(n));
                (0..3).all(|a| q[a] >= lo[a] && q[a] <= hi[a])
            })
    }

    /// The node range clipped to a lattice of `dims` nodes per axis.
    fn clipped(&self, dims: [usize; 3]) -> [Span; 3] {
        std::array::from_fn(|a| Span {
            lo: self.span[a].lo.max(0),
            hi: self.span[a].hi.min(dims[a] as i64 - 1),
        })
    }
}

/// What a flood fill did, so that a seed that fills nothing or leaks out of the geometry is
/// reported instead of passing silently.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum FloodOutcome {
    /// The seed's node is outside the fill region (or the lattice): nothing filled.
    SeedOutside,
    /// The seed's node has a type `<modefill>` does not fill: nothing filled.
    SeedNotFillable(NodeType),
    /// Filled `nodes` nodes; `reached_edge` when the fill touched the lattice's outer layer on
    /// an axis that has more than one node (the seed is then not enclosed by the geometry).
    Filled { nodes: usize, reached_edge: bool },
}

/// Flood-fills from `seed` within `region` (clipped to the lattice) with the painter's paint,
/// over the nodes `mode` and `only` allow ([`fillable`]).
pub(super) fn flood(
    p: &mut Painter<'_>,
    seed: [f64; 3],
    mode: ModeFill,
    only: &MkOverride,
    region: &Region,
) -> FloodOutcome {
    let dims = p.lat.dims;
    let span = region.clipped(dims);
    let s: [i64; 3] = std::array::from_fn(|a| p.snap(a, seed[a]));
    if (0..3).any(|a| s[a] < span[a].lo || s[a] > span[a].hi)
        || !region.contains(p.lat, s.map(|v| v as usize))
    {
        return FloodOutcome::SeedOutside;
    }
    let start = p.lat.index(s.map(|v| v as usize));
    let seed_type = p.lat.node_type(start);
    if !fillable(mode, only, seed_type, p.lat.mk(start)) {
        return FloodOutcome::SeedNotFillable(seed_type);
    }
    let (mut nodes, mut reached_edge) = (0usize, false);
    let mut seen = vec![0u64; p.lat.len().div_ceil(64)];
    let mut stack = vec![start];
    seen[start / 64] |= 1 << (start % 64);
    let strides = [dims[1] * dims[2], dims[2], 1];
    while let Some(idx) = stack.pop() {
        p.paint_index(idx);
        nodes += 1;
        let n = p.lat.node(idx);
        reached_edge |= (0..3).any(|a| dims[a] > 1 && (n[a] == 0 || n[a] + 1 == dims[a]));
        for a in 0..3 {
            for up in [false, true] {
                let c = n[a] as i64 + if up { 1 } else { -1 };
                if c < span[a].lo || c > span[a].hi {
                    continue;
                }
                let mut m = n;
                m[a] = c as usize;
                if !region.contains(p.lat, m) {
                    continue;
                }
                let next = if up {
                    idx + strides[a]
                } else {
                    idx - strides[a]
                };
                let (w, b) = (next / 64, 1u64 << (next % 64));
                if seen[w] & b == 0 && fillable(mode, only, p.lat.node_type(next), p.lat.mk(next)) {
                    seen[w] |= b;
                    stack.push(next);
                }
            }
        }
    }
    FloodOutcome::Filled {
        nodes,
        reached_edge,
    }
}
