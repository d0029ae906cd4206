//! Points, segments, triangles, prisms, spheres, ellipsoids and cylinders on the lattice.
//!
//! Every such primitive is turned into a [`Shape`]: the pieces of its drawn surface (points,
//! segments, triangles, sphere and cylinder surfaces) and, when it encloses a volume, its
//! [`Interior`]. Coordinates are grid coordinates (`(x − origin)/dp`, node `i` at `i`).
//!
//! Rules (checked against GenCase v5.0 counts and `.bi4` positions):
//! - A node is on the surface when its Euclidean distance to some drawn piece is at most
//!   [`SURFACE_DP`] = 0.6 dp. Evidence, as (largest distance drawn, smallest distance not
//!   drawn) in dp: CasePointline_Fixed's `drawline` (0,0,5)–(20,0,2) at dp 0.05 (0.5934,
//!   0.6428; all 39 nodes 0.6 dp off the line in z are drawn, all 40 at 0.65 are not);
//!   CaseBowling's cylinder of radius 25 dp (R + 0.5539, R + 0.6125) and its beach slope
//!   (0.5547, 0.8321); CaseTurekHronCSM3's sphere of radius 10 dp (R + 0.4403, R + 0.6301);
//!   CaseShip's non-planar prism side, split along `p3`–`q0` (0.582, 0.727). CasePistonBeach_REG's
//!   masked prism then gives exactly GenCase's 1126 nodes (0.55 dp would give 1026, 0.7 dp
//!   1226).
//! - `full` draws the surface and the interior, `face` the surface, `solid` the interior
//!   without the surface nodes. A shape without interior (open surfaces, lines, points, and
//!   prisms or beaches with a face masked off) draws its surface in every mode. Evidence:
//!   CaseShip's full-mode prism holds every node of its cross-section (2171); CasePistonBeach_REG's
//!   prism hides its closing side (`mask` 6) and GenCase draws no node inside it.
//! - The interior is decided column by column (rays along z through each node column, shifted
//!   by a tiny irrational offset so that they never run through an edge): a node is inside when
//!   an odd number of triangles lie below it. Nodes where this is ambiguous are within 0.6 dp
//!   of the surface, so the mode rule decides them.
//! - `drawprism`: the first half of the points is one base, the second half the other; the
//!   faces are numbered 1 (first base), 2 (second base) and `3 + i` for the side from point `i`
//!   to point `i + 1` (the last closing back to point 0), and `mask` bit `n` hides face `n`.
//!   Evidence: every masked prism of the corpus hides its top side and (in 2D) its bases with
//!   this numbering, e.g. CaseSolitaryWave_Boussinesq `1|2|3|6` (the left wall and the top of
//!   a 4-point profile), CaseSteppedTank `1|2|7|8|9` (6 points: the left wall, the top and an
//!   unused 9). A side quad `p_i p_{i+1} q_{i+1} q_i` is split along `p_i`–`q_{i+1}` (CaseShip,
//!   see above; the other diagonal would need 0.625 dp). Bases are fans from their first point.
//! - `drawbeach`: the profile (at `y = Y`) is a prism whose second base is the profile at
//!   `y = 0` (CaseBowling's `_Dp.vtk`: its beach at y = 2 spans y 0..2), with the prism's face
//!   numbering and mask (CaseBowling `1|2|5` hides the closing side
//!   of its 3-point profile: GenCase draws the slope and the bottom only, 530 nodes).
//! - `<layers vdp="…">` on an open `drawextrude`: one strip set per value, the snapped profile
//!   offset by `vdp` dp along the strips' normal `segment × extrude` (so negative values go to
//!   the right of the profile's direction seen against the extrusion), the inner vertices
//!   mitred; the layers' surfaces are drawn as one open shape. Evidence: CaseStillWedgeLR
//!   (dp 0.02) and CaseStillWedgeHR (dp 0.01), `0,-0.5,-1,-1.5,-2` on a 7-point tank profile
//!   with a wedge: their 580 and 1144 boundary particles are, node for node in the .bi4, the
//!   union of the five offset profiles under the 0.6 dp rule (the half-dp layers add no node).
//! - `drawsphere`, `drawcylinder`: distances to the exact surfaces (a cylinder is its lateral
//!   surface and two cap disks; `mask` bit 1 hides the cap at the first point, bit 2 the other).
//!   The interior is `|p − c| < r` (sphere) and `ρ < r` between the caps (cylinder).
//! - A cylinder's radius is rounded to a whole number of dp (`⌊r/dp + ½⌋`, the node snap) before
//!   the rules above, for its tube, caps and interior alike (its axis points are snapped to
//!   nodes like any point). Evidence: CaseRZ_FlowCylinder3D's face-mode cylinder of radius
//!   3.75 dp has GenCase's 517 nodes, and its fill GenCase's 12114 fluid particles, with radius
//!   4 dp; the exact radius gives 509 and 12162 (as many nodes per slice, 32, but ρ² = 10
//!   inside where GenCase has ρ² = 20 outside, 48 fluid nodes in all, and a top cap of 61
//!   nodes instead of 69). CaseDemolisher's rods of radius 0.5 dp (`mask="1"`, on lattice
//!   lines along x) have 161, 161, 161 and 160 nodes, `Σ(y² + z²)` = 12 dp² per slice and
//!   centres of mass that put 160 nodes in the 20 slices from the first point and one at the
//!   second: exactly CasePendulum's rods of radius 1 dp (whose `.bi4` positions we reproduce),
//!   the 8 nodes around the axis (ρ = 1 and √2) per slice and the end cap's axis node. The
//!   exact 0.5 dp would give 5 nodes per slice (ρ = 0 and 1). The other cylinders of the
//!   corpus have whole radii (CaseBowling 25 dp, CaseFlowCylinder_Re020 and _Re200 10 dp).
//!   The evidence does not separate rounding from the ceiling (no reference cylinder has a
//!   fractional part below ½). Spheres keep their exact radius: every sphere of the corpus has
//!   a whole one.
//! - `drawellipsoid`: the sphere's rules on the exact ellipsoid ([`super::ellipsoid`]).
//! - `setdrawmode mode="wire"`: see [`super::wire`].

use super::ellipsoid::{self, Ellipsoid};
use super::matrix::Affine;
use super::Painter;
use crate::case::commands::{BoxFill, Command, DrawMode, Faces, Layer, Xyz};
use crate::gencase::lattice::Lattice;

/// Largest distance, in dp, of a node drawn as part of a surface (see the module comment).
pub(super) const SURFACE_DP: f64 = 0.6;

/// One piece of a drawn surface, in grid coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Piece {
    /// A point.
    Point(Xyz),
    /// A segment.
    Segment([Xyz; 2]),
    /// A triangle.
    Triangle([Xyz; 3]),
    /// A sphere surface.
    Sphere {
        /// Centre.
        c: Xyz,
        /// Radius.
        r: f64,
    },
    /// An ellipsoid's surface.
    Ellipsoid(Ellipsoid),
    /// A circle (a cylinder's rim in wire mode).
    Circle {
        /// Centre.
        c: Xyz,
        /// The unit normal of its plane.
        n: Xyz,
        /// Radius.
        r: f64,
    },
    /// A cylinder's lateral surface and the caps switched on.
    Cylinder {
        /// Axis start.
        a: Xyz,
        /// Axis end.
        b: Xyz,
        /// Radius.
        r: f64,
        /// Whether the cap at `a` and the cap at `b` are drawn.
        caps: [bool; 2],
    },
}

/// What a shape encloses, in grid coordinates.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Interior {
    /// Nothing (an open surface).
    None,
    /// The inside of a closed triangle mesh.
    Mesh(Vec<[Xyz; 3]>),
    /// A ball.
    Sphere {
        /// Centre.
        c: Xyz,
        /// Radius.
        r: f64,
    },
    /// The inside of an ellipsoid.
    Ellipsoid(Ellipsoid),
    /// A finite solid cylinder.
    Cylinder {
        /// Axis start.
        a: Xyz,
        /// Axis end.
        b: Xyz,
        /// Radius.
        r: f64,
    },
}

/// A primitive ready to be drawn: its surface pieces and its interior.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Shape {
    /// The drawn surface.
    pub pieces: Vec<Piece>,
    /// The enclosed volume.
    pub interior: Interior,
}

fn sub(a: Xyz, b: Xyz) -> Xyz {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: Xyz, b: Xyz) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: Xyz) -> f64 {
    dot(a, a).sqrt()
}

/// Tolerance of the projection tests, in dp.
const EDGE_TOL: f64 = 1e-9;

/// Distance from `p` to the segment's line when `p` projects onto the segment, else infinity.
fn dist_segment(p: Xyz, a: Xyz, b: Xyz) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    if l2 == 0.0 {
        return norm(sub(p, a));
    }
    let l = l2.sqrt();
    let s = dot(sub(p, a), ab) / l;
    if s < -EDGE_TOL || s > l + EDGE_TOL {
        return f64::INFINITY;
    }
    let t = s / l;
    norm(sub(
        p,
        [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]],
    ))
}

fn cross(a: Xyz, b: Xyz) -> Xyz {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Distance from `p` to the triangle's plane when `p` projects into the triangle (edges
/// included), else infinity; a degenerate triangle is its longest side.
fn dist_triangle(p: Xyz, [a, b, c]: [Xyz; 3]) -> f64 {
    let n = cross(sub(b, a), sub(c, a));
    let nn = norm(n);
    if nn == 0.0 {
        let sides = [(a, b), (b, c), (c, a)];
        let (u, v) = sides
            .into_iter()
            .max_by(|x, y| norm(sub(x.1, x.0)).total_cmp(&norm(sub(y.1, y.0))))
            .unwrap_or((a, b));
        return dist_segment(p, u, v);
    }
    let n = n.map(|v| v / nn);
    for (u, v) in [(a, b), (b, c), (c, a)] {
        let e = sub(v, u);
        let side = dot(cross(e, sub(p, u)), n) / norm(e);
        if side < -EDGE_TOL {
            return f64::INFINITY;
        }
    }
    dot(sub(p, a), n).abs()
}

/// Axial coordinate `t` (0 at `a`, `|b − a|` at `b`) and radial distance of `p`.
fn cyl_coords(p: Xyz, a: Xyz, b: Xyz) -> (f64, f64, f64) {
    let ab = sub(b, a);
    let len = norm(ab);
    let ap = sub(p, a);
    let t = if len > 0.0 { dot(ap, ab) / len } else { 0.0 };
    let rho = (dot(ap, ap) - t * t).max(0.0).sqrt();
    (t, rho, len)
}

impl Piece {
    /// Distance from `p` to the piece.
    fn distance(&self, p: Xyz) -> f64 {
        match *self {
            Piece::Point(q) => norm(sub(p, q)),
            Piece::Segment([a, b]) => dist_segment(p, a, b),
            Piece::Triangle(t) => dist_triangle(p, t),
            Piece::Sphere { c, r } => (norm(sub(p, c)) - r).abs(),
            Piece::Ellipsoid(e) => e.distance(p, SURFACE_DP),
            Piece::Circle { c, n, r } => {
                let d = sub(p, c);
                let t = dot(d, n);
                let rho = (dot(d, d) - t * t).max(0.0).sqrt();
                t.hypot(rho - r)
            }
            Piece::Cylinder { a, b, r, caps } => {
                let (t, rho, len) = cyl_coords(p, a, b);
                let dt = if t < 0.0 {
                    -t
                } else if t > len {
                    t - len
                } else {
                    0.0
                };
                let mut d = dt.hypot(rho - r);
                for (on, at) in [(caps[0], 0.0), (caps[1], len)] {
                    if on {
                        let dr = (rho - r).max(0.0);
                        d = d.min((t - at).hypot(dr));
                    }
                }
                d
            }
        }
    }

    /// Bounding box `(lo, hi)`.
    fn bounds(&self) -> (Xyz, Xyz) {
        let pts: Vec<Xyz> = match *self {
            Piece::Point(q) => vec![q],
            Piece::Segment(s) => s.to_vec(),
            Piece::Triangle(t) => t.to_vec(),
            Piece::Sphere { c, r } | Piece::Circle { c, r, .. } => {
                vec![c.map(|v| v - r), c.map(|v| v + r)]
            }
            Piece::Ellipsoid(e) => {
                let (lo, hi) = e.bounds();
                vec![lo, hi]
            }
            Piece::Cylinder { a, b, r, .. } => vec![a.map(|v| v - r), b.map(|v| v + r)]
                .into_iter()
                .chain([a.map(|v| v + r), b.map(|v| v - r)])
                .collect(),
        };
        bounds_of(&pts)
    }
}

fn bounds_of(pts: &[Xyz]) -> (Xyz, Xyz) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in pts {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    (lo, hi)
}

/// The ray offsets of the interior test (see the module comment).
const RAY_SHIFT: [f64; 2] = [1.234_567_1e-7, 2.718_281_8e-7];

impl Interior {
    fn bounds(&self) -> Option<(Xyz, Xyz)> {
        match self {
            Interior::None => None,
            Interior::Mesh(t) => Some(bounds_of(&t.iter().flatten().copied().collect::<Vec<_>>())),
            Interior::Sphere { c, r } => Some(Piece::Sphere { c: *c, r: *r }.bounds()),
            Interior::Ellipsoid(e) => Some(e.bounds()),
            Interior::Cylinder { a, b, r } => Some(
                Piece::Cylinder {
                    a: *a,
                    b: *b,
                    r: *r,
                    caps: [true; 2],
                }
                .bounds(),
            ),
        }
    }

    fn contains(&self, p: Xyz) -> bool {
        match self {
            Interior::None => false,
            Interior::Sphere { c, r } => norm(sub(p, *c)) < *r,
            Interior::Ellipsoid(e) => e.contains(p),
            Interior::Cylinder { a, b, r } => {
                let (t, rho, len) = cyl_coords(p, *a, *b);
                t > 0.0 && t < len && rho < *r
            }
            Interior::Mesh(_) => unreachable!("meshes are tested by columns"),
        }
    }
}

/// The z of the crossings of the vertical line at `(x, y)` with the triangles.
fn column_crossings(tris: &[[Xyz; 3]], x: f64, y: f64, out: &mut Vec<f64>) {
    out.clear();
    for t in tris {
        let [a, b, c] = *t;
        let e = |p: Xyz, q: Xyz| (q[0] - p[0]) * (y - p[1]) - (q[1] - p[1]) * (x - p[0]);
        let (w0, w1, w2) = (e(b, c), e(c, a), e(a, b));
        let pos = w0 > 0.0 && w1 > 0.0 && w2 > 0.0;
        let neg = w0 < 0.0 && w1 < 0.0 && w2 < 0.0;
        if !(pos || neg) {
            continue;
        }
        let s = w0 + w1 + w2;
        out.push((w0 * a[2] + w1 * b[2] + w2 * c[2]) / s);
    }
    out.sort_by(f64::total_cmp);
}

/// Draws `shape` with the painter's paint under draw mode `mode`.
pub(super) fn draw(p: &mut Painter<'_>, shape: &Shape, mode: DrawMode) {
    let dims = p.lat.dims;
    let mut boxes: Vec<(Xyz, Xyz)> = shape.pieces.iter().map(Piece::bounds).collect();
    boxes.extend(shape.interior.bounds());
    let (lo, hi) = bounds_of(&boxes.iter().flat_map(|&(l, h)| [l, h]).collect::<Vec<_>>());
    let range: [(i64, i64); 3] = std::array::from_fn(|a| {
        let l = ((lo[a] - SURFACE_DP).ceil() as i64).max(0);
        let h = ((hi[a] + SURFACE_DP).floor() as i64).min(dims[a] as i64 - 1);
        (l, h)
    });
    if range.iter().any(|&(l, h)| l > h) {
        return;
    }
    let n: [usize; 3] = range.map(|(l, h)| (h - l + 1) as usize);
    let local = |i: [i64; 3]| -> usize {
        (((i[0] - range[0].0) as usize * n[1]) + (i[1] - range[1].0) as usize) * n[2]
            + (i[2] - range[2].0) as usize
    };
    // The surface, piece by piece over each piece's own box.
    let mut surface = vec![false; n[0] * n[1] * n[2]];
    for piece in &shape.pieces {
        let (pl, ph) = piece.bounds();
        let r: [(i64, i64); 3] = std::array::from_fn(|a| {
            (
                ((pl[a] - SURFACE_DP).ceil() as i64).max(range[a].0),
                ((ph[a] + SURFACE_DP).floor() as i64).min(range[a].1),
            )
        });
        for i in r[0].0..=r[0].1 {
            for j in r[1].0..=r[1].1 {
                for k in r[2].0..=r[2].1 {
                    let q = [i as f64, j as f64, k as f64];
                    if piece.distance(q) <= SURFACE_DP {
                        surface[local([i, j, k])] = true;
                    }
                }
            }
        }
    }
    let has_interior = shape.interior != Interior::None;
    let mut crossings = Vec::new();
    for i in range[0].0..=range[0].1 {
        for j in range[1].0..=range[1].1 {
            if let Interior::Mesh(tris) = &shape.interior {
                column_crossings(
                    tris,
                    i as f64 + RAY_SHIFT[0],
                    j as f64 + RAY_SHIFT[1],
                    &mut crossings,
                );
            }
            let base = p.lat.index([i as usize, j as usize, 0]);
            for k in range[2].0..=range[2].1 {
                let on = surface[local([i, j, k])];
                let q = [i as f64, j as f64, k as f64];
                let inside = match &shape.interior {
                    Interior::None => false,
                    Interior::Mesh(_) => crossings.iter().filter(|&&z| z < q[2]).count() % 2 == 1,
                    other => other.contains(q),
                };
                let draw = if !has_interior {
                    on
                } else {
                    match mode {
                        DrawMode::Full | DrawMode::Wire => on || inside,
                        DrawMode::Face => on,
                        DrawMode::Solid => inside && !on,
                    }
                };
                if draw {
                    p.paint_index(base + k as usize);
                }
            }
        }
    }
}

/// The triangles of a polygon, as a fan from its first point.
pub(super) fn fan(pts: &[Xyz]) -> Vec<[Xyz; 3]> {
    (1..pts.len().saturating_sub(1))
        .map(|i| [pts[0], pts[i], pts[i + 1]])
        .collect()
}

/// A `drawprism`'s two bases: the first and second half of its points (an odd count is
/// refused).
pub(super) fn prism_bases(points: &[Xyz]) -> Result<(&[Xyz], &[Xyz]), String> {
    if !points.len().is_multiple_of(2) {
        return Err("an odd number of points is not implemented".into());
    }
    Ok(points.split_at(points.len() / 2))
}

/// A `drawextrude`'s far profile: its points moved by `extrude`.
pub(super) fn extruded(points: &[Xyz], extrude: Xyz) -> Vec<Xyz> {
    points
        .iter()
        .map(|p| std::array::from_fn(|a| p[a] + extrude[a]))
        .collect()
}

/// A `drawbeach`'s second base: its profile moved to `y = 0`.
pub(super) fn beach_mirror(points: &[Xyz]) -> Vec<Xyz> {
    points.iter().map(|p| [p[0], 0.0, p[2]]).collect()
}

/// A prism between the bases `p` and `q` (same length), with the faces of `mask` hidden (see
/// the module comment for the numbering). A prism with a hidden face has no interior.
pub(super) fn prism(p: &[Xyz], q: &[Xyz], mask: u32) -> Shape {
    let n = p.len();
    let shown = |face: usize| mask & (1 << face) == 0;
    let mut faces: Vec<(usize, Vec<[Xyz; 3]>)> = vec![(1, fan(p)), (2, fan(q))];
    for i in 0..n {
        let j = (i + 1) % n;
        faces.push((3 + i, vec![[p[i], p[j], q[j]], [p[i], q[j], q[i]]]));
    }
    let closed = (1..3 + n).all(shown);
    let interior = if closed {
        Interior::Mesh(faces.iter().flat_map(|(_, t)| t.iter().copied()).collect())
    } else {
        Interior::None
    };
    let pieces = faces
        .into_iter()
        .filter(|(f, _)| shown(*f))
        .flat_map(|(_, t)| t.into_iter().map(Piece::Triangle))
        .collect();
    Shape { pieces, interior }
}

/// A pyramid with apex `apex` over the base `base`: face 1 is the base and `2 + i` the side
/// over base edge `i`; `mask` hides faces as for [`prism`].
pub(super) fn pyramid(apex: Xyz, base: &[Xyz], mask: u32) -> Shape {
    let n = base.len();
    let shown = |face: usize| mask & (1 << face) == 0;
    let mut faces: Vec<(usize, Vec<[Xyz; 3]>)> = vec![(1, fan(base))];
    for i in 0..n {
        faces.push((2 + i, vec![[apex, base[i], base[(i + 1) % n]]]));
    }
    let closed = (1..2 + n).all(shown);
    let interior = if closed {
        Interior::Mesh(faces.iter().flat_map(|(_, t)| t.iter().copied()).collect())
    } else {
        Interior::None
    };
    let pieces = faces
        .into_iter()
        .filter(|(f, _)| shown(*f))
        .flat_map(|(_, t)| t.into_iter().map(Piece::Triangle))
        .collect();
    Shape { pieces, interior }
}

/// An open surface or line set: no interior.
pub(super) fn open(pieces: Vec<Piece>) -> Shape {
    Shape {
        pieces,
        interior: Interior::None,
    }
}

/// A box's faces as corner indices `x + 2y + 4z`, counter-clockwise seen from outside.
pub(super) const BOX_FACES: [(Faces, [usize; 4]); 6] = [
    (Faces::LEFT, [0, 4, 6, 2]),
    (Faces::RIGHT, [1, 3, 7, 5]),
    (Faces::FRONT, [0, 1, 5, 4]),
    (Faces::BACK, [2, 6, 7, 3]),
    (Faces::BOTTOM, [0, 2, 3, 1]),
    (Faces::TOP, [4, 5, 7, 6]),
];

/// A box given by its eight corners `c[x + 2y + 4z]` (`x, y, z` ∈ {0, 1}, low then high), with
/// the faces of `fill` drawn (all six for a solid fill) and its inside when the fill is solid.
pub(super) fn box_shape(c: [Xyz; 8], fill: BoxFill) -> Shape {
    let faces = BOX_FACES;
    let quad = |q: [usize; 4]| fan(&q.map(|i| c[i]));
    let pieces = faces
        .iter()
        .filter(|(f, _)| fill.solid || fill.faces.contains(*f))
        .flat_map(|&(_, q)| quad(q).into_iter().map(Piece::Triangle))
        .collect();
    let interior = if fill.solid {
        Interior::Mesh(faces.iter().flat_map(|&(_, q)| quad(q)).collect())
    } else {
        Interior::None
    };
    Shape { pieces, interior }
}

/// The shift of each vertex of an open extrusion's layer at `vdp` (grid units): the profile
/// `p` (extruded to `q`) offset by `vdp` along the strips' normals `nᵢ = dᵢ × e / |dᵢ × e|`
/// (segment `dᵢ`, extrusion `e`), the ends moved along their strip's normal and the inner
/// vertices mitred (`vdp·(nᵢ₋₁ + nᵢ)/(1 + nᵢ₋₁·nᵢ)`) so that every strip stays `vdp` from the
/// original one. See the module comment for the evidence.
pub(super) fn open_offsets(p: &[Xyz], q: &[Xyz], vdp: f64) -> Result<Vec<Xyz>, String> {
    let e = sub(q[0], p[0]);
    let mut normals = Vec::new();
    for w in p.windows(2) {
        let n = cross(sub(w[1], w[0]), e);
        let len = norm(n);
        if len == 0.0 {
            return Err("<layers> on a degenerate extrusion strip".into());
        }
        normals.push(n.map(|v| v / len));
    }
    if normals.is_empty() {
        return Err("<layers> on an extrusion of one point".into());
    }
    let last = normals.len() - 1;
    (0..p.len())
        .map(|i| {
            let (a, b) = (normals[i.saturating_sub(1)], normals[i.min(last)]);
            let c = 1.0 + dot(a, b);
            if c < 1e-9 {
                return Err("<layers> on an extrusion that turns back on itself".to_string());
            }
            Ok(std::array::from_fn(|k| vdp * (a[k] + b[k]) / c))
        })
        .collect()
}

/// Whether `drawsphere mask` is implemented for this draw mode: GenCase's meaning of a sphere's
/// mask is not known, but `mask="1"` in `full` mode changes nothing in all three reference
/// cases that write it (CaseBreakingWall, CaseBreakingWallMany and CaseDemolisher: their
/// spheres of 10, 10 and 7 dp match GenCase's 4945, 4945 and 1839 nodes with the mask left
/// out). Any other mask, or a mask in another mode, is refused.
pub(super) fn check_sphere_mask(mask: u32, mode: DrawMode) -> Result<(), String> {
    if mask == 0 || (mask == 1 << 1 && mode == DrawMode::Full) {
        Ok(())
    } else {
        Err("a sphere mask other than mask=\"1\" in draw mode 'full' is not implemented".into())
    }
}

/// `p` after the matrix `m`, snapped to its nearest node of `lat` (`⌊g + ½⌋` per axis), in
/// grid coordinates.
pub(super) fn grid(lat: &Lattice, m: &Affine, p: Xyz) -> Xyz {
    let w = m.apply(p);
    std::array::from_fn(|a| (lat.grid_coord(a, w[a]) + 0.5).floor())
}

/// A length of the local frame in grid units: `len` times the matrix's mean axis scale.
pub(super) fn grid_len(lat: &Lattice, m: &Affine, len: f64) -> f64 {
    let s: f64 = (0..3)
        .map(|c| (0..3).map(|r| m.0[r][c] * m.0[r][c]).sum::<f64>().sqrt())
        .sum::<f64>()
        / 3.0;
    len * s / lat.dp
}

/// The radius GenCase draws a lattice cylinder with: the radius in grid units rounded to a
/// whole number of dp (`⌊r + ½⌋`, as nodes are snapped). See the module comment for the evidence.
pub(super) fn cylinder_grid_radius(r: f64) -> f64 {
    (r + 0.5).floor()
}

/// The shape a drawing command makes under the matrix `m`, in grid coordinates of `lat`, or
/// what is not implemented about it.
pub(super) fn of_command(lat: &Lattice, m: &Affine, c: &Command) -> Result<Shape, String> {
    use Command as C;
    let g = |p: &Xyz| grid(lat, m, *p);
    let gs = |v: &[Xyz]| v.iter().map(g).collect::<Vec<_>>();
    let no_layers = |l: &[Layer]| {
        if l.is_empty() {
            Ok(())
        } else {
            Err("<layers> is not implemented".to_string())
        }
    };
    let tris = |t: Vec<[Xyz; 3]>| open(t.into_iter().map(Piece::Triangle).collect());
    Ok(match c {
        C::DrawPoint(p) => open(vec![Piece::Point(g(p))]),
        C::DrawPoints(v) => open(gs(v).into_iter().map(Piece::Point).collect()),
        C::DrawLine([a, b]) => open(vec![Piece::Segment([g(a), g(b)])]),
        C::DrawLines(v) => open(
            gs(v)
                .windows(2)
                .map(|w| Piece::Segment([w[0], w[1]]))
                .collect(),
        ),
        C::DrawTriangle(t) => tris(vec![t.map(|p| g(&p))]),
        C::DrawTriangles(mesh) => {
            let pts = gs(&mesh.points);
            let at = |i: u32| pts.get(i as usize).copied();
            let mut out = Vec::new();
            for t in &mesh.triangles {
                match (at(t[0]), at(t[1]), at(t[2])) {
                    (Some(a), Some(b), Some(c)) => out.push([a, b, c]),
                    _ => return Err(format!("triangle {t:?} names a missing point")),
                }
            }
            tris(out)
        }
        C::DrawQuadri(q) => tris(fan(&gs(q))),
        C::DrawPolygon(v) | C::DrawTrianglesFan(v) => tris(fan(&gs(v))),
        C::DrawTrianglesStrip(v) => {
            let p = gs(v);
            tris(p.windows(3).map(|w| [w[0], w[1], w[2]]).collect())
        }
        C::DrawPyramid {
            mask,
            points,
            layers,
        } => {
            no_layers(layers)?;
            let p = gs(points);
            pyramid(p[0], &p[1..], *mask)
        }
        C::DrawPrism {
            mask,
            points,
            layers,
        } => {
            no_layers(layers)?;
            let (a, b) = prism_bases(points)?;
            prism(&gs(a), &gs(b), *mask)
        }
        C::DrawBeach { mask, points } => prism(&gs(points), &gs(&beach_mirror(points)), *mask),
        C::DrawExtrude {
            closed,
            points,
            extrude,
            layers,
        } => {
            let (p, q) = (gs(points), gs(&extruded(points, *extrude)));
            if !layers.is_empty() {
                if *closed {
                    return Err("<layers> on a closed extrusion is not implemented".to_string());
                }
                let mut pieces = Vec::new();
                for l in layers {
                    let shift = open_offsets(&p, &q, l.vdp)?;
                    let moved = |b: &[Xyz]| -> Vec<Xyz> {
                        b.iter()
                            .zip(&shift)
                            .map(|(x, s)| std::array::from_fn(|a| x[a] + s[a]))
                            .collect()
                    };
                    let hide = (1 << 1) | (1 << 2) | (1 << (2 + p.len()));
                    pieces.extend(prism(&moved(&p), &moved(&q), hide).pieces);
                }
                open(pieces)
            } else if *closed {
                prism(&p, &q, 0)
            } else {
                // The strips only: the closing side (face 3 + n − 1) and the two ends hidden.
                let hide = (1 << 1) | (1 << 2) | (1 << (2 + p.len()));
                prism(&p, &q, hide)
            }
        }
        C::DrawSphere {
            radius,
            center,
            layers,
            ..
        } => {
            no_layers(layers)?;
            let (c, r) = (g(center), grid_len(lat, m, *radius));
            Shape {
                pieces: vec![Piece::Sphere { c, r }],
                interior: Interior::Sphere { c, r },
            }
        }
        C::DrawEllipsoid { radius, points } => {
            let (centre, r) = ellipsoid::semi_axes(*radius, points)?;
            let e = Ellipsoid::new(g(&centre), r, m, lat.dp)?;
            Shape {
                pieces: vec![Piece::Ellipsoid(e)],
                interior: Interior::Ellipsoid(e),
            }
        }
        C::DrawCylinder {
            radius,
            mask,
            axis,
            layers,
        } => {
            no_layers(layers)?;
            let (a, b) = (g(&axis[0]), g(&axis[1]));
            let r = cylinder_grid_radius(grid_len(lat, m, *radius));
            let caps = [mask & (1 << 1) == 0, mask & (1 << 2) == 0];
            Shape {
                pieces: vec![Piece::Cylinder { a, b, r, caps }],
                interior: if caps == [true; 2] {
                    Interior::Cylinder { a, b, r }
                } else {
                    Interior::None
                },
            }
        }
        other => return Err(format!("{other:?} is not a shape")),
    })
}
