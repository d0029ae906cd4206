//! `drawbox` on the lattice.
//!
//! Rules (checked against GenCase v5.0 counts, see `tests/gencase_counts.rs`):
//! - Each box bound is snapped to the nearest node: on axis `a` the box covers node indices
//!   `snap(lo) ..= snap(hi)` with `snap(g) = ⌊g + ½⌋` of the grid coordinate `g = (x −
//!   pointmin)/dp`. Evidence: CaseDambreak's fluid box 0..0.4 × 0..0.67 × 0..0.3 at dp 0.0085
//!   from −0.05 (grid 5.88..52.94 × 5.88..84.7 × 5.88..41.18) keeps 47 × 78 × 35 = 128310 nodes
//!   once the tank faces (snapped to 6, 85 and 6) overwrite it: x 6..=53 minus the left face,
//!   y 6..=85 minus front and back, z 6..=41 minus the bottom.
//! - A face (`bottom|top|left|right|front|back`) is the plane of nodes at the snapped bound on
//!   its axis, spanning the snapped range of the two other axes (CaseFloating: the open tank
//!   `bottom | right | front | back` gives 32300 nodes = the union of four such planes clipped
//!   to the lattice).
//! - Nodes outside the lattice are dropped (clipped), including the faces of a box that
//!   reaches past `pointmin`/`pointmax`; in 2D a box is drawn when its snapped y range
//!   contains the plane's node, so its front and back faces never are.
//! - Draw modes (the default is `solid`, not `full`): `full` draws what `<boxfill>` asks;
//!   `face` draws the requested faces and, for a `solid` fill, the six faces only; `solid`
//!   draws the interior of a `solid` fill only (nodes off all six faces) and the requested
//!   faces of a face fill. Evidence: CaseMotionFloating never sets a draw mode (its
//!   `<_setdrawmode>` is commented out) and GenCase gives its solid boxes of 21 × 21 and
//!   49 × 7 nodes 361 = 19 × 19 and 235 = 47 × 5 particles, while its open tank
//!   `left|bottom|right` keeps all 541 face nodes.
//! - `<layers vdp="v₀,v₁,…">` draws the box once per value, each drawn face moved `vᵢ·dp`
//!   along its outward normal (negative inwards) while the bounds of the faces not drawn stay;
//!   a solid fill moves all six. Evidence: CaseSloshingLR's `all` box of 226 × 129 nodes with
//!   `0,1,2,3` gives 2872 = Σₖ (706 + 8k) particles (its .bi4 matches node by node); in
//!   CaseDamBreak3D the obstacle `all^bottom` with `0,-1,-2` keeps its bottom bound and gives
//!   GenCase's 7083 nodes (6787 if the bottom moved too), and the tank's four open boxes give
//!   356514. Under a rotation (no corpus case has one) each layer is taken in the box's own
//!   coordinates, v·dp over the matrix' scale along the axis, and drawn as a rotated box.
//! - Solid mode in 3D also keeps the nodes of the two x faces (`left`, `right`) that lie on
//!   the faces' diagonal from the (low y, low z) corner to the (high y, high z) corner and off
//!   the box's edges: a node `(j, k)` of a face spanning `jₗ..=jₕ × kₗ..=kₕ` is on it when
//!   `(j − jₗ)(kₕ − kₗ) = (k − kₗ)(jₕ − jₗ)`. GenCase draws a solid box's solid part from 4
//!   triangles (its .out counts `Triangles: 4` for a solid box in solid mode and 16 = 12 face
//!   triangles + 4 in full mode: CaseAngleInlet3D 4, CaseMotionFloating 6 + 4 + 4 = 14,
//!   CaseInitialMotion 4 × 16 = 64, CaseFloating 16 + 8 + 16 = 40, CaseDambreak 16 + 10 + 16 +
//!   10 + 2 = 54), presumably the two x faces, whose nodes its solid-mode test removes
//!   except those on the triangles' shared edge (a reading of the counts, not a known
//!   mechanism: CaseAngleInlet3D is the only corpus case whose count the rule changes; the
//!   other 3D solid-mode solid boxes, CaseWavesFrCylinder's voided first piston and
//!   CaseWaveRunup's, have x faces of 39 × 49 and 49 × 69 intervals, no node on the diagonal
//!   off the edges). Evidence: CaseAngleInlet3D (dp 0.001, x faces of 121 × 4 nodes,
//!   diagonal through 2 nodes off the edges on each) gives GenCase's 23566 = 99 × 119 × 2 + 4.
//!   The x faces, not the others: the same diagonal on the z faces (101 × 121 nodes) would
//!   add 2 × 19 more, and the y faces (101 × 4) have none. The anti-diagonal
//!   gives the same counts (not separated by the corpus). Not in 2D: CaseMotionFloating's
//!   solid boxes (y nodes −20..=20 around the plane, z 260..=280 and 260..=266) would get 2
//!   such nodes each and GenCase keeps 361 and 235. Rejected earlier (exact tests in grid
//!   units on all six faces, closed or open triangles, ray parity along x, y or z: 23364 to
//!   24492).
//! - `wire` draws the edges of the faces `<boxfill>` draws (all 12 for a solid fill): the node
//!   lines along the snapped range's edges (see [`super::wire`]).

use super::{Painter, Span};
use crate::case::commands::{BoxFill, DrawMode, Faces};

/// The bounds of a box's layer at offset `d` (world units, positive outwards): each drawn face
/// moves `d` along its outward normal and the bounds of the faces not drawn stay (all six move
/// for a solid fill). See the module comment for the evidence.
pub(super) fn layer_bounds(
    fill: BoxFill,
    lo: [f64; 3],
    hi: [f64; 3],
    d: f64,
) -> ([f64; 3], [f64; 3]) {
    layer_bounds_by_axis(fill, lo, hi, [d; 3])
}

/// [`layer_bounds`] with the offset given per axis (`d[a]` for the two faces on axis `a`): a
/// box under a rotation or scale takes its layers in its own coordinates, where a world offset
/// of v·dp is v·dp divided by the matrix' scale along that axis.
pub(super) fn layer_bounds_by_axis(
    fill: BoxFill,
    mut lo: [f64; 3],
    mut hi: [f64; 3],
    d: [f64; 3],
) -> ([f64; 3], [f64; 3]) {
    let faces = if fill.solid { Faces::ALL } else { fill.faces };
    for (a, low, high) in [
        (0, Faces::LEFT, Faces::RIGHT),
        (1, Faces::FRONT, Faces::BACK),
        (2, Faces::BOTTOM, Faces::TOP),
    ] {
        if faces.contains(low) {
            lo[a] -= d[a];
        }
        if faces.contains(high) {
            hi[a] += d[a];
        }
    }
    (lo, hi)
}

/// The nodes a 3D solid-mode solid box keeps on its two x faces: those on each face's
/// diagonal from the (low y, low z) corner to the (high y, high z) corner, off the face's
/// edges (see the module comment for the evidence).
fn x_face_diagonal_nodes(span: [Span; 3]) -> Vec<[i64; 3]> {
    let (nj, nk) = (span[1].hi - span[1].lo, span[2].hi - span[2].lo);
    let mut nodes = Vec::new();
    for i in [span[0].lo, span[0].hi] {
        for j in span[1].lo + 1..span[1].hi {
            for k in span[2].lo + 1..span[2].hi {
                if (j - span[1].lo) * nk == (k - span[2].lo) * nj {
                    nodes.push([i, j, k]);
                }
            }
        }
    }
    nodes
}

/// Draws an axis-aligned box already transformed to world coordinates `lo..hi`.
pub(super) fn draw_box(
    p: &mut Painter<'_>,
    mode: DrawMode,
    fill: BoxFill,
    lo: [f64; 3],
    hi: [f64; 3],
) {
    let span: [Span; 3] = std::array::from_fn(|a| p.snap_range(a, lo[a], hi[a]));
    let solid = fill.solid;
    match mode {
        DrawMode::Full if solid => p.paint_span(span),
        DrawMode::Solid if solid => {
            let inner = span.map(|s| Span {
                lo: s.lo + 1,
                hi: s.hi - 1,
            });
            p.paint_span(inner);
            if !p.lat.data2d {
                for node in x_face_diagonal_nodes(span) {
                    p.paint_span(node.map(|n| Span { lo: n, hi: n }));
                }
            }
        }
        DrawMode::Wire => {
            for (axis, at) in drawn_faces(fill, span) {
                // The face's four edges: at both bounds of each other axis, the full range of
                // the third.
                for across in [(axis + 1) % 3, (axis + 2) % 3] {
                    for end in [span[across].lo, span[across].hi] {
                        let mut line = span;
                        line[axis] = Span { lo: at, hi: at };
                        line[across] = Span { lo: end, hi: end };
                        p.paint_span(line);
                    }
                }
            }
        }
        DrawMode::Full | DrawMode::Face | DrawMode::Solid => {
            for (axis, at) in drawn_faces(fill, span) {
                let mut plane = span;
                plane[axis] = Span { lo: at, hi: at };
                p.paint_span(plane);
            }
        }
    }
}

/// The faces of a box that `fill` draws (all of a solid box's), as (axis, node index of the
/// face's plane on that axis).
fn drawn_faces(fill: BoxFill, span: [Span; 3]) -> Vec<(usize, i64)> {
    let faces = if fill.solid { Faces::ALL } else { fill.faces };
    [
        (0, Faces::LEFT, Faces::RIGHT),
        (1, Faces::FRONT, Faces::BACK),
        (2, Faces::BOTTOM, Faces::TOP),
    ]
    .into_iter()
    .flat_map(|(axis, low, high)| {
        [(low, span[axis].lo), (high, span[axis].hi)]
            .into_iter()
            .filter(|(flag, _)| faces.contains(*flag))
            .map(move |(_, at)| (axis, at))
    })
    .collect()
}
