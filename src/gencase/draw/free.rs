//! Free drawing (`<setfrdrawmode auto="true"/>`): particles placed on the geometry itself, off
//! the lattice, instead of on the lattice nodes the shape covers.
//!
//! The rules, from GenCase v5.0's CaseWaveTank (positions, `.bi4`) and CaseFloatingWaves
//! (counts), both 2D open `drawextrude`s along y with `<layers>`:
//! - each layer is the profile offset by `vdp`·dp along the strips' normals, mitred at inner
//!   vertices ([`super::shapes::open_offsets`], the same layers as lattice drawing); in 2D it is
//!   cut by the plane y = `data2dposy`, which leaves the offset polyline;
//! - each segment of length L gets n = ⌊L/dp + ½⌋ intervals (at least one) and n + 1 points
//!   evenly spaced from its start to its end, so the points lie exactly on the segment, both ends
//!   included; a vertex shared by two segments gives one point. All 1659 positions of
//!   CaseWaveTank agree within 4e-15 m, and the rule gives CaseFloatingWaves' 3113 (one layer
//!   of its four has a segment with L/dp = 527.52, so 528 intervals there, 527 in the others);
//! - lattice nodes closer than [`NODE_CLEARANCE`]·dp to a free particle give no particle
//!   ([`clear_nodes`]): in CaseWaveTank the fluid nodes GenCase keeps are all ≥ 0.752 dp from
//!   the nearest free particle and those it drops above the floor all ≤ 0.745 dp; the piston's
//!   four nodes on the floor line are dropped too (136 → 132). While drawing, those nodes take
//!   the command's type and mk, so a later fill is stopped by the free geometry (GenCase's fill
//!   of CaseWaveTank does not leak under the tank).
//!
//! In 3D, from GenCase v5.0's CaseWavesFrCylinder (counts per mk and the log's particle limits;
//! no `.bi4` holds its positions):
//! - an open `drawextrude` is its profile polyline (the rule above, in 3D) swept along the
//!   extrusion vector E: rows at E·j/n, j = 0 … n, n = ⌊|E|/dp + ½⌋ ([`sweep`]). Two extrusions
//!   that meet give both their rows at the seam: GenCase keeps those duplicates (removing the
//!   429 would leave 431 fewer than its count, and no cut that keeps its highest particle makes
//!   that up);
//! - a free particle beyond the lattice's cells (farther than dp/2 past its outer nodes) is kept
//!   only when a node is closer than [`NODE_CLEARANCE`]·dp ([`kept`]): the beach of
//!   CaseWavesFrCylinder climbs above the last node plane (z = 0.98, dp = 0.02); GenCase's
//!   highest particle is at z = 0.993333, 0.745 dp from its node, while the next points up are
//!   0.785 dp and more from theirs (a plain cut at the cells, z ≤ 0.99, gives 311 particles
//!   fewer than GenCase). Particles inside the cells are all kept (the cylinder's count needs every one). The
//!   tank then has 147120 particles, 2 fewer than GenCase's 147122: not explained yet;
//! - a solid `drawbox` is the grid of ⌊L/dp + ½⌋ intervals along each edge, faces included
//!   ([`solid_box`]): the piston's 6·39·49 = 11466 match;
//! - a full-mode `drawcylinder` is drawn like a face-mode one (below) but capped only on its
//!   outermost layer, with a centre point ([`Caps`]): 2753 match;
//! - ⌊x + ½⌋ rounds a half up even a rounding error short of it ([`intervals`]);
//! - with these, the fluid fill stopped by the free geometry and the nodes cleared near it give
//!   GenCase's 193162 fluid particles.
//!
//! A 2D full-mode `drawcylinder` (a disc) is drawn as rings ([`disc`]; CaseFlowFrCylinder_Re200's
//! counts, fluid included, match exactly), a 3D face-mode one as rings along its axis and capped
//! ends, one surface per layer ([`cylinder_faces`]; CaseImpellersNN's counts match exactly).
//!
//! A face-mode `drawbox` (with or without `<layers>`) is its drawn faces on the solid box's
//! grid, per layer ([`face_box`], deltasph's rule: no reference generates one).
//!
//! Points are put where they are; lines follow the segments' rule above; a `drawquadri` is the
//! bilinear grid of ⌊L/dp + ½⌋ intervals along its first two sides, a `drawtriangle` the
//! barycentric grid of its longest side's intervals ([`quadri`], [`triangle`]; deltasph's rules,
//! as GenCase's template uses these commands in free mode without a reference output). In 2D
//! they must lie in the case's plane.
//!
//! An unmasked `drawsphere` is shells of latitude rings ([`sphere`], deltasph's rule: GenCase's
//! CaseFrSphere count is not reproduced, 5051 against 5121).
//!
//! Other primitives, rotated boxes, solid boxes with `<layers>` outside face mode and closed
//! extrusions are refused by [`points`] with the reason (the caller reports it as not
//! implemented).

use crate::case::commands::{BoxFill, BoxGeom, Command, DrawMode, Faces, NodeType, Xyz};

use super::boxes::layer_bounds_by_axis;

use super::matrix::Affine;
use super::shapes::open_offsets;
use super::Painter;
use crate::gencase::lattice::Lattice;

/// A particle placed off the lattice by free drawing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeParticle {
    /// Position [m].
    pub pos: Xyz,
    /// Bound or fluid.
    pub kind: NodeType,
    /// mkbound or mkfluid.
    pub mk: u16,
}

/// Lattice nodes closer than this many dp to a free particle give no particle.
pub const NODE_CLEARANCE: f64 = 0.75;

/// The world positions free drawing puts for command `c` under the matrix `m`, with the layer
/// offsets `vdps` (in dp), or why free drawing of it is not implemented. Positions outside the lattice are dropped
/// unless a node is near ([`kept`]).
pub(super) fn points(
    lat: &Lattice,
    m: &Affine,
    c: &Command,
    vdps: &[f64],
    mode: DrawMode,
) -> Result<Vec<Xyz>, String> {
    let mut out = match c {
        Command::DrawCylinder {
            radius,
            axis,
            layers,
            ..
        } => cylinder(lat, m, *radius, axis, vdps, mode, layers.is_empty())?,
        Command::DrawExtrude {
            closed: false,
            points,
            extrude,
            ..
        } => extrusion(lat, m, points, *extrude, vdps)?,
        Command::DrawSphere {
            radius,
            center,
            mask: 0,
            ..
        } => sphere(lat, m, *radius, *center, vdps, mode)?,
        Command::DrawPoint(x) => on_plane(lat, vec![m.apply(*x)])?,
        Command::DrawPoints(v) => on_plane(lat, v.iter().map(|&x| m.apply(x)).collect())?,
        Command::DrawLine(v) => {
            let mut out = Vec::new();
            polyline(&v.map(|x| m.apply(x)), lat.dp, &mut out);
            on_plane(lat, out)?
        }
        Command::DrawLines(v) => {
            let mut out = Vec::new();
            polyline(
                &v.iter().map(|&x| m.apply(x)).collect::<Vec<_>>(),
                lat.dp,
                &mut out,
            );
            on_plane(lat, out)?
        }
        Command::DrawQuadri(v) => on_plane(lat, quadri(&v.map(|x| m.apply(x)), lat.dp))?,
        Command::DrawTriangle(v) => on_plane(lat, triangle(&v.map(|x| m.apply(x)), lat.dp))?,
        Command::DrawBox { fill, geom, .. } if !fill.solid || mode == DrawMode::Face => {
            face_box(lat, m, *fill, geom, vdps)?
        }
        Command::DrawBox { fill, geom, .. } => solid_box(lat, m, *fill, geom, vdps)?,
        _ => return Err("free drawing of this command is not implemented".into()),
    };
    out.retain(|x| kept(lat, *x));
    Ok(out)
}

/// `pts`, or an error when the case is 2D and one of them lies off its plane y = `data2dposy`
/// (a free particle there would not be part of the 2D case).
fn on_plane(lat: &Lattice, pts: Vec<Xyz>) -> Result<Vec<Xyz>, String> {
    if lat.data2d {
        if let Some(p) = pts
            .iter()
            .find(|p| (p[1] - lat.origin[1]).abs() > 1e-6 * lat.dp)
        {
            return Err(format!(
                "a free particle at ({}, {}, {}) lies off the 2D case's plane y = {}",
                p[0], p[1], p[2], lat.origin[1]
            ));
        }
    }
    Ok(pts)
}

/// The free particles of a drawquadri p0 p1 p2 p3: the bilinear grid of ⌊L/dp + ½⌋ even
/// intervals along p0 → p1 and along p0 → p3 (the lengths of those two sides), corners and
/// edges included: on a rectangle, an even grid. deltasph's rule (no reference draws one), the
/// surface analogue of the segments' rule.
fn quadri(v: &[Xyz; 4], dp: f64) -> Vec<Xyz> {
    let (nu, nw) = (
        intervals(norm(sub(v[1], v[0])), dp),
        intervals(norm(sub(v[3], v[0])), dp),
    );
    let mut out = Vec::with_capacity((nu + 1) * (nw + 1));
    for i in 0..=nu {
        let s = i as f64 / nu as f64;
        for j in 0..=nw {
            let t = j as f64 / nw as f64;
            out.push(std::array::from_fn(|k| {
                (1.0 - s) * (1.0 - t) * v[0][k]
                    + s * (1.0 - t) * v[1][k]
                    + s * t * v[2][k]
                    + (1.0 - s) * t * v[3][k]
            }));
        }
    }
    out
}

/// The free particles of a drawtriangle p0 p1 p2: with n = ⌊L/dp + ½⌋ for its longest side L,
/// the points p0 + (i/n)(p1 − p0) + (j/n)(p2 − p0), i + j ≤ n, its corners and sides included.
/// deltasph's rule (no reference draws one).
fn triangle(v: &[Xyz; 3], dp: f64) -> Vec<Xyz> {
    let longest = [(0, 1), (1, 2), (2, 0)]
        .iter()
        .map(|&(a, b)| norm(sub(v[b], v[a])))
        .fold(0.0, f64::max);
    let n = intervals(longest, dp);
    let (e1, e2) = (sub(v[1], v[0]), sub(v[2], v[0]));
    let mut out = Vec::new();
    for i in 0..=n {
        for j in 0..=n - i {
            let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
            out.push(std::array::from_fn(|k| v[0][k] + s * e1[k] + t * e2[k]));
        }
    }
    out
}

/// The free particles of an unmasked drawsphere of radius R (deltasph's rule; no GenCase
/// reference holds a free sphere's positions, see below):
/// - in 3D, face mode: one shell per layer, radius R + v·dp; full mode: K = ⌈R/dp⌉ shells of
///   radii R·(1 − k/K), k = 0 … K − 1 (as the free disc's rings), and the centre;
/// - a shell of radius r is ⌈πr/dp⌉ even steps of latitude from pole to pole, each latitude a
///   ring of ⌈2π r sin θ/dp⌉ points (a pole one point), as the free cylinder's rings;
/// - in 2D the sphere is cut by the case's plane: the circle's disc ([`disc`]'s rings, full
///   mode) or its ring per layer (face mode).
///
/// GenCase v5.0's processed CaseFrSphere (R = 10 dp, full mode) counts 5121 particles; this
/// rule gives 5051 (1.4% fewer). No combination of shell, latitude and ring roundings tried
/// gives 5121, and without positions the distribution cannot be identified.
fn sphere(
    lat: &Lattice,
    m: &Affine,
    radius: f64,
    center: Xyz,
    vdps: &[f64],
    mode: DrawMode,
) -> Result<Vec<Xyz>, String> {
    let scales: Vec<f64> = (0..3)
        .map(|c| (0..3).map(|r| m.0[r][c].powi(2)).sum::<f64>().sqrt())
        .collect();
    if scales
        .iter()
        .any(|s| (s - scales[0]).abs() > 1e-9 * scales[0])
    {
        return Err(
            "free drawing of a drawsphere under a non-uniform scale is not implemented".into(),
        );
    }
    let c = m.apply(center);
    let r0 = radius * scales[0];
    let dp = lat.dp;
    let radii: Vec<f64> = match mode {
        DrawMode::Face => vdps
            .iter()
            .map(|v| r0 + v * dp)
            .filter(|&r| r > 0.0)
            .collect(),
        DrawMode::Full if vdps == [0.0] => {
            let k = ((r0 / dp - 1e-9).ceil() as usize).max(1);
            (0..k).map(|i| r0 * (1.0 - i as f64 / k as f64)).collect()
        }
        _ => {
            return Err(
                "free drawing of a drawsphere is implemented in face mode (with <layers>) and \
                 in full mode without <layers> only"
                    .into(),
            )
        }
    };
    let mut out = Vec::new();
    let ring = |out: &mut Vec<Xyz>, centre: Xyz, r: f64, y: Option<f64>| {
        let n = ((std::f64::consts::TAU * r / dp - 1e-9).ceil() as usize).max(1);
        for i in 0..n {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            out.push(match y {
                Some(y) => [centre[0] + r * t.cos(), y, centre[2] + r * t.sin()],
                None => [centre[0] + r * t.cos(), centre[1] + r * t.sin(), centre[2]],
            });
        }
    };
    if lat.data2d {
        let y = lat.origin[1];
        for r in radii {
            let rho2 = r * r - (y - c[1]).powi(2);
            if rho2 > 0.0 {
                ring(&mut out, c, rho2.sqrt(), Some(y));
            }
        }
        if mode == DrawMode::Full && (y - c[1]).abs() < 1e-9 * dp {
            out.push([c[0], y, c[2]]);
        }
        return Ok(out);
    }
    for &r in &radii {
        let rows = ((std::f64::consts::PI * r / dp - 1e-9).ceil() as usize).max(1);
        for j in 0..=rows {
            let th = std::f64::consts::PI * j as f64 / rows as f64;
            let z = c[2] + r * th.cos();
            if j == 0 || j == rows {
                out.push([c[0], c[1], z]);
            } else {
                ring(&mut out, [c[0], c[1], z], r * th.sin(), None);
            }
        }
    }
    if mode == DrawMode::Full {
        out.push(c);
    }
    Ok(out)
}

/// The free particles of a drawcylinder: a 2D full-mode disc without `<layers>` ([`disc`]), a
/// 3D face-mode one ([`cylinder_faces`], caps on every layer) or a 3D full-mode one (caps on the
/// outermost layer only, with a centre point).
fn cylinder(
    lat: &Lattice,
    m: &Affine,
    radius: f64,
    axis: &[Xyz; 2],
    vdps: &[f64],
    mode: DrawMode,
    no_layers: bool,
) -> Result<Vec<Xyz>, String> {
    match (lat.data2d, mode) {
        (true, DrawMode::Full) if no_layers => disc(lat, m, radius, axis),
        (false, DrawMode::Face) => Ok(cylinder_faces(lat, m, radius, axis, vdps, Caps::Every)),
        (false, DrawMode::Full) => Ok(cylinder_faces(lat, m, radius, axis, vdps, Caps::Outer)),
        _ => Err(
            "free drawing of a drawcylinder is implemented for a 2D full-mode disc without \
             <layers> and a 3D face- or full-mode cylinder only"
                .into(),
        ),
    }
}

/// The free particles of an open drawextrude: per layer, the profile offset along the strips'
/// normals ([`open_offsets`]) as a [`polyline`]; in 2D that profile lies in the plane y =
/// `data2dposy` (the extrusion must run along y), in 3D it is swept along the extrusion vector E
/// in ⌊|E|/dp + ½⌋ even steps, both ends included ([`sweep`]).
fn extrusion(
    lat: &Lattice,
    m: &Affine,
    points: &[Xyz],
    extrude: Xyz,
    vdps: &[f64],
) -> Result<Vec<Xyz>, String> {
    let p: Vec<Xyz> = points.iter().map(|&x| m.apply(x)).collect();
    let q: Vec<Xyz> = points
        .iter()
        .map(|x| m.apply(std::array::from_fn(|a| x[a] + extrude[a])))
        .collect();
    let e = match (p.first(), q.first()) {
        (Some(&a), Some(&b)) => sub(b, a),
        _ => return Ok(Vec::new()),
    };
    let len = norm(e);
    if len == 0.0 {
        return Err("free drawing of a drawextrude with a zero extrusion".into());
    }
    if lat.data2d && (e[0].abs() > 1e-9 * len || e[2].abs() > 1e-9 * len) {
        return Err(
            "free drawing of a drawextrude whose extrusion is not along y in a 2D case is not \
             implemented"
                .into(),
        );
    }
    let mut out = Vec::new();
    for &v in vdps {
        let shift = if v == 0.0 {
            vec![[0.0; 3]; p.len()]
        } else {
            open_offsets(&p, &q, v * lat.dp)?
        };
        let mut profile: Vec<Xyz> = p
            .iter()
            .zip(&shift)
            .map(|(x, s)| std::array::from_fn(|a| x[a] + s[a]))
            .collect();
        if lat.data2d {
            profile.iter_mut().for_each(|x| x[1] = lat.origin[1]);
            polyline(&profile, lat.dp, &mut out);
        } else {
            let mut line = Vec::new();
            polyline(&profile, lat.dp, &mut line);
            sweep(&line, e, lat.dp, &mut out);
        }
    }
    Ok(out)
}

/// Appends the points `line` moved by E·j/n, j = 0 … n, n = ⌊|E|/dp + ½⌋ (at least 1): the
/// surface the polyline sweeps along E, both end rows included.
fn sweep(line: &[Xyz], e: Xyz, dp: f64, out: &mut Vec<Xyz>) {
    let n = intervals(norm(e), dp);
    for j in 0..=n {
        let t = j as f64 / n as f64;
        out.extend(
            line.iter()
                .map(|x| -> Xyz { std::array::from_fn(|a| x[a] + e[a] * t) }),
        );
    }
}

/// The free particles of a solid drawbox (no `<layers>`): the grid of [`box_grid`], corners
/// and faces included; an edge of zero length gives one plane.
fn solid_box(
    lat: &Lattice,
    m: &Affine,
    fill: BoxFill,
    geom: &BoxGeom,
    vdps: &[f64],
) -> Result<Vec<Xyz>, String> {
    if !fill.solid || vdps != [0.0] {
        return Err(
            "free drawing of a solid drawbox with <layers> is implemented in face mode only".into(),
        );
    }
    let (lo, hi) = local_bounds(geom);
    let [xs, ys, zs] = box_grid(lat, m, lo, hi)?;
    let mut out = Vec::with_capacity(xs.len() * ys.len() * zs.len());
    for &x in &xs {
        for &y in &ys {
            out.extend(zs.iter().map(|&z| to_world(lat, m, [x, y, z])));
        }
    }
    Ok(out)
}

/// The free particles of a face-mode drawbox (a face fill in any draw mode, or a solid fill in
/// face mode: its six faces), with `<layers>`, all in the box's own coordinates: per layer
/// offset v, the box's bounds moved as lattice drawing moves them ([`layer_bounds_by_axis`]:
/// each drawn face v·dp along its outward normal in world units, the others kept), then the
/// grid of [`box_grid`] on those bounds restricted to the drawn faces, a point shared by two
/// faces once, and the points transformed. In 2D the faces are cut by the plane y =
/// `data2dposy`, which leaves the drawn sides of the x–z rectangle (front and back never cross
/// it). deltasph's rule, the face analogue of the solid box's grid and of the layered
/// extrusions' mitred offsets: no GenCase v5.0 reference generates such a box (CaseFlexibleObstacle,
/// the corpus' one use, stops in GenCase v5.0 on a later element).
fn face_box(
    lat: &Lattice,
    m: &Affine,
    fill: BoxFill,
    geom: &BoxGeom,
    vdps: &[f64],
) -> Result<Vec<Xyz>, String> {
    let (lo, hi) = local_bounds(geom);
    let faces = if fill.solid { Faces::ALL } else { fill.faces };
    let fill = BoxFill {
        solid: false,
        faces,
    };
    let mut out = Vec::new();
    for &v in vdps {
        let d: Xyz = std::array::from_fn(|k| {
            let scale = m.axis_scale(k);
            if scale > 0.0 {
                v * lat.dp / scale
            } else {
                0.0
            }
        });
        let (l, h) = layer_bounds_by_axis(fill, lo, hi, d);
        if (0..3).any(|k| h[k] < l[k]) {
            continue;
        }
        let grid = box_grid(lat, m, l, h)?;
        // The drawn faces as (axis, index on it); a point lies on face f when its index on
        // f's axis is f's; it is put by the first drawn face it lies on.
        let drawn: Vec<(usize, usize)> = FACE_AXES
            .iter()
            .filter(|&&(k, _, _)| !(lat.data2d && k == 1))
            .flat_map(|&(k, low, high)| {
                let last = grid[k].len() - 1;
                [(low, 0), (high, last)]
                    .into_iter()
                    .filter(move |&(f, _)| faces.contains(f))
                    .map(move |(_, i)| (k, i))
            })
            .collect();
        for (f, &(k, i)) in drawn.iter().enumerate() {
            let (u, w) = ((k + 1) % 3, (k + 2) % 3);
            for (ju, &xu) in grid[u].iter().enumerate() {
                for (jw, &xw) in grid[w].iter().enumerate() {
                    let mut idx = [0; 3];
                    idx[k] = i;
                    idx[u] = ju;
                    idx[w] = jw;
                    if drawn[..f].iter().any(|&(g, gi)| idx[g] == gi) {
                        continue;
                    }
                    let mut x = [0.0; 3];
                    x[k] = grid[k][i];
                    x[u] = xu;
                    x[w] = xw;
                    out.push(to_world(lat, m, x));
                }
            }
        }
    }
    Ok(out)
}

/// A box's bounds in its own coordinates, low and high per axis.
fn local_bounds(geom: &BoxGeom) -> (Xyz, Xyz) {
    let far: Xyz = std::array::from_fn(|k| geom.point[k] + geom.size[k]);
    (
        std::array::from_fn(|k| geom.point[k].min(far[k])),
        std::array::from_fn(|k| geom.point[k].max(far[k])),
    )
}

/// The coordinates, in the box's own frame, of the free grid of the box `lo..hi` under `m`
/// along each axis: ⌊L/dp + ½⌋ even intervals (at least one) of the edge's world length L,
/// both ends included; one value on an axis of zero length, and on the y axis of a 2D case
/// (whose points [`to_world`] puts on the plane). In 2D the matrix must keep the box's y axis
/// along y, so that its x–z rectangle stays in the plane.
fn box_grid(lat: &Lattice, m: &Affine, lo: Xyz, hi: Xyz) -> Result<[Vec<f64>; 3], String> {
    let l = &m.0;
    if lat.data2d && (l[0][1] != 0.0 || l[2][1] != 0.0 || l[1][0] != 0.0 || l[1][2] != 0.0) {
        return Err(
            "a free drawbox in a 2D case under a rotation that turns it out of the x-z plane"
                .into(),
        );
    }
    Ok(std::array::from_fn(|k| {
        let len = hi[k] - lo[k];
        if (lat.data2d && k == 1) || len == 0.0 {
            return vec![lo[k]];
        }
        let n = intervals(len * m.axis_scale(k), lat.dp);
        (0..=n).map(|i| lo[k] + len * i as f64 / n as f64).collect()
    }))
}

/// The world position of a point of a box's own frame; in 2D on the plane.
fn to_world(lat: &Lattice, m: &Affine, q: Xyz) -> Xyz {
    let mut x = m.apply(q);
    if lat.data2d {
        x[1] = lat.origin[1];
    }
    x
}

/// The box axes with their low and high faces.
const FACE_AXES: [(usize, Faces, Faces); 3] = [
    (0, Faces::LEFT, Faces::RIGHT),
    (1, Faces::FRONT, Faces::BACK),
    (2, Faces::BOTTOM, Faces::TOP),
];

/// ⌊L/dp + ½⌋, at least 1: the intervals free drawing puts along a length L; a half rounds up
/// even where L/dp falls a rounding error short of it (CaseWavesFrCylinder's cylinder layers
/// have L/dp = 33.5, 31.5 … 25.5, and its count needs every one rounded up).
fn intervals(len: f64, dp: f64) -> usize {
    ((len / dp + 0.5 + 1e-9).floor() as usize).max(1)
}

/// The free particles of a 2D full-mode cylinder (a disc in the x–z plane): K = ⌈R/dp⌉ rings of
/// radii R·(1 − k/K), k = 0 … K − 1, ring k with ⌈2π r_k/dp⌉ evenly spaced points from the +x
/// direction, no centre point. From GenCase v5.0's CaseFlowFrCylinder_Re200 (R = 19.5 dp:
/// 1298 particles, the only combination of ring count and rounding within ±2 rings that gives
/// it; no reference `.bi4` holds the positions, so the angular start is an assumption).
fn disc(lat: &Lattice, m: &Affine, radius: f64, axis: &[Xyz; 2]) -> Result<Vec<Xyz>, String> {
    let a = m.apply(axis[0]);
    let b = m.apply(axis[1]);
    let along = sub(b, a);
    let len = norm(along);
    if len == 0.0 || along[0].abs() > 1e-9 * len || along[2].abs() > 1e-9 * len {
        return Err(
            "free drawing of a drawcylinder whose axis is not along y in a 2D case is not \
             implemented"
                .into(),
        );
    }
    let dp = lat.dp;
    let mut out = Vec::new();
    for r in disc_rings(radius, dp) {
        let n = ((std::f64::consts::TAU * r / dp - 1e-9).ceil() as usize).max(1);
        for i in 0..n {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            out.push([a[0] + r * t.cos(), lat.origin[1], a[2] + r * t.sin()]);
        }
    }
    Ok(out)
}

/// Which layers of a free 3D cylinder get end caps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Caps {
    /// Face mode: every layer is a closed surface, caps without a centre point.
    Every,
    /// Full mode: only the outermost layer (the largest offset), caps with a centre point.
    Outer,
}

/// The free particles of a 3D cylinder of radius R over the axis a → b (length H), one lateral
/// surface per layer offset v (in dp, along the outward normal): radius R + v·dp between the end
/// planes moved by v·dp outward (so a negative layer is inside and shorter), as ⌊H_v/dp + ½⌋
/// even intervals of rows (both ends included), each row a ring of ⌈2π r/dp⌉ points; the end
/// caps are the rings of [`disc_rings`] inside the rim of the capped layers ([`Caps`]).
///
/// Face mode, from GenCase v5.0's CaseImpellersNN (R = 25 dp, H = 75 dp, layers 0, −1, −2:
/// 44104 particles, and its three fluid blocks match). Full mode, from CaseWavesFrCylinder
/// (R = 5 dp, H = 34.5 dp, layers −0.5 … −4.5: 2753 = 2635 lateral + 2·(58 + 1)); among
/// capping every layer or the outermost, rim and centre included or not, and the ring and row
/// roundings, it is the only combination that gives 2753. The angular start (from the axis'
/// first perpendicular, see [`perpendiculars`]) is an assumption.
fn cylinder_faces(
    lat: &Lattice,
    m: &Affine,
    radius: f64,
    axis: &[Xyz; 2],
    vdps: &[f64],
    caps: Caps,
) -> Vec<Xyz> {
    let a = m.apply(axis[0]);
    let along = sub(m.apply(axis[1]), a);
    let h = norm(along);
    let dp = lat.dp;
    let mut out = Vec::new();
    if h == 0.0 {
        return out;
    }
    let u = along.map(|v| v / h);
    let (e1, e2) = perpendiculars(u);
    let ring = |out: &mut Vec<Xyz>, c: Xyz, r: f64| {
        let n = ((std::f64::consts::TAU * r / dp - 1e-9).ceil() as usize).max(1);
        for i in 0..n {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            out.push(std::array::from_fn(|k| {
                c[k] + r * (t.cos() * e1[k] + t.sin() * e2[k])
            }));
        }
    };
    let outer = vdps.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    for &v in vdps {
        let r = radius + v * dp;
        let len = h + 2.0 * v * dp;
        if r <= 0.0 || len <= 0.0 {
            continue;
        }
        let start: Xyz = std::array::from_fn(|k| a[k] - v * dp * u[k]);
        let rows = intervals(len, dp);
        for i in 0..=rows {
            let s = len * i as f64 / rows as f64;
            ring(&mut out, std::array::from_fn(|k| start[k] + s * u[k]), r);
        }
        let centre = match caps {
            Caps::Every => false,
            Caps::Outer if v == outer => true,
            Caps::Outer => continue,
        };
        for s in [0.0, len] {
            let c: Xyz = std::array::from_fn(|k| start[k] + s * u[k]);
            for rk in disc_rings(r, dp).into_iter().skip(1) {
                ring(&mut out, c, rk);
            }
            if centre {
                out.push(c);
            }
        }
    }
    out
}

/// The ring radii of a free disc of radius R: K = ⌈R/dp⌉ rings R·(1 − k/K), k = 0 … K − 1
/// (the rim first, no centre point).
fn disc_rings(radius: f64, dp: f64) -> Vec<f64> {
    let rings = (radius / dp - 1e-9).ceil().max(1.0) as usize;
    (0..rings)
        .map(|k| radius * (1.0 - k as f64 / rings as f64))
        .collect()
}

/// Two unit vectors perpendicular to the unit vector `u` and to each other: the first is the
/// world axis least aligned with `u`, made perpendicular to it (x for an axis along z).
fn perpendiculars(u: Xyz) -> (Xyz, Xyz) {
    let k = (0..3)
        .min_by(|&i, &j| u[i].abs().total_cmp(&u[j].abs()))
        .unwrap_or(0);
    let mut e: Xyz = [0.0; 3];
    e[k] = 1.0;
    let d = e[0] * u[0] + e[1] * u[1] + e[2] * u[2];
    let e1: Xyz = std::array::from_fn(|i| e[i] - d * u[i]);
    let n = e1.iter().map(|v| v * v).sum::<f64>().sqrt();
    let e1 = e1.map(|v| v / n);
    let e2 = [
        u[1] * e1[2] - u[2] * e1[1],
        u[2] * e1[0] - u[0] * e1[2],
        u[0] * e1[1] - u[1] * e1[0],
    ];
    (e1, e2)
}

/// Appends the points of a polyline: ⌊L/dp + ½⌋ (at least 1) even intervals per segment, a
/// shared vertex once.
fn polyline(v: &[Xyz], dp: f64, out: &mut Vec<Xyz>) {
    if let Some(first) = v.first() {
        out.push(*first);
    }
    for w in v.windows(2) {
        let d = sub(w[1], w[0]);
        let len = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        if len == 0.0 {
            continue;
        }
        let n = intervals(len, dp);
        for i in 1..=n {
            let t = i as f64 / n as f64;
            out.push(std::array::from_fn(|a| w[0][a] + d[a] * t));
        }
    }
}

/// Whether free drawing keeps a particle at `x`: inside the lattice's cells (within dp/2 of its
/// outer nodes), or beyond them with a node closer than [`NODE_CLEARANCE`]·dp (GenCase's
/// "Checking free-particles according grid-points").
fn kept(lat: &Lattice, x: Xyz) -> bool {
    let g: [f64; 3] = std::array::from_fn(|a| lat.grid_coord(a, x[a]));
    let last = |a: usize| lat.dims[a] as f64 - 1.0;
    if (0..3).all(|a| g[a] >= -0.5 && g[a] <= last(a) + 0.5) {
        return true;
    }
    let d2: f64 = (0..3)
        .map(|a| g[a] - g[a].round().clamp(0.0, last(a)))
        .map(|d| d * d)
        .sum();
    d2 < NODE_CLEARANCE * NODE_CLEARANCE
}

/// The linear indices of the nodes closer than [`NODE_CLEARANCE`]·dp to `x`.
fn nodes_near(lat: &Lattice, x: Xyz) -> Vec<usize> {
    let g: [f64; 3] = std::array::from_fn(|a| lat.grid_coord(a, x[a]));
    let range = |a: usize| {
        let lo = ((g[a] - NODE_CLEARANCE).ceil() as i64).max(0);
        let hi = ((g[a] + NODE_CLEARANCE).floor() as i64).min(lat.dims[a] as i64 - 1);
        (lo..=hi).map(|v| v as usize)
    };
    let mut out = Vec::new();
    for i in range(0) {
        for j in range(1) {
            for k in range(2) {
                let d2: f64 = [i, j, k]
                    .iter()
                    .zip(&g)
                    .map(|(&n, &c)| (n as f64 - c) * (n as f64 - c))
                    .sum();
                if d2 < NODE_CLEARANCE * NODE_CLEARANCE {
                    out.push(lat.index([i, j, k]));
                }
            }
        }
    }
    out
}

/// Paints the nodes near each point with the painter's type and mk (the free geometry then
/// bounds later fills).
pub(super) fn paint_near(p: &mut Painter<'_>, pts: &[Xyz]) {
    for &x in pts {
        for idx in nodes_near(p.lat, x) {
            p.paint_index(idx);
        }
    }
}

/// Voids every node closer than [`NODE_CLEARANCE`]·dp to a free particle (GenCase's "Updating
/// grid-points with free-particles"): the free particle takes its place.
pub(super) fn clear_nodes(lat: &mut Lattice, free: &[FreeParticle]) {
    for f in free {
        for idx in nodes_near(lat, f.pos) {
            lat.set(idx, NodeType::Void, 0);
        }
    }
}

/// Free particles closer than this many dp to a particle of another block are reported.
pub const OVERLAP: f64 = 0.5;

/// The free particles drawn so far, in drawing order, with a hash of their positions on cells
/// of [`OVERLAP`]·dp so that each command's overlap check costs its own points only.
#[derive(Debug, Clone)]
pub(super) struct FreeParticles {
    list: Vec<FreeParticle>,
    cells: std::collections::HashMap<[i64; 3], Vec<u32>>,
    size: f64,
}

impl FreeParticles {
    /// No particle yet, for a lattice of spacing `dp`.
    pub(super) fn new(dp: f64) -> Self {
        FreeParticles {
            list: Vec::new(),
            cells: Default::default(),
            size: OVERLAP * dp,
        }
    }

    fn cell(&self, x: &Xyz) -> [i64; 3] {
        x.map(|v| (v / self.size).floor() as i64)
    }

    /// How many of the new points `pts` (of block `kind`, `mk`) lie closer than [`OVERLAP`]·dp
    /// to a free particle of another block drawn before, with the first such pair (new point,
    /// earlier particle); `None` when none does. Free drawing does not merge particles (GenCase
    /// keeps even the coincident rows of two extrusions that meet), so such overlaps are kept
    /// and reported.
    pub(super) fn overlaps(
        &self,
        pts: &[Xyz],
        kind: NodeType,
        mk: u16,
    ) -> Option<(usize, Xyz, FreeParticle)> {
        let mut count = 0;
        let mut first = None;
        for x in pts {
            let c = self.cell(x);
            let near = (0..27).find_map(|n| {
                let key = [c[0] + n / 9 - 1, c[1] + n / 3 % 3 - 1, c[2] + n % 3 - 1];
                self.cells
                    .get(&key)?
                    .iter()
                    .map(|&i| self.list[i as usize])
                    .find(|f| (f.kind, f.mk) != (kind, mk) && norm(sub(f.pos, *x)) < self.size)
            });
            if let Some(f) = near {
                count += 1;
                first.get_or_insert((*x, f));
            }
        }
        first.map(|(x, f)| (count, x, f))
    }

    /// Appends the points `pts` as particles of block (`kind`, `mk`).
    pub(super) fn extend(&mut self, pts: Vec<Xyz>, kind: NodeType, mk: u16) {
        for pos in pts {
            let key = self.cell(&pos);
            self.cells
                .entry(key)
                .or_default()
                .push(self.list.len() as u32);
            self.list.push(FreeParticle { pos, kind, mk });
        }
    }

    /// The particles, in drawing order.
    pub(super) fn as_slice(&self) -> &[FreeParticle] {
        &self.list
    }

    /// The particles, in drawing order.
    pub(super) fn into_vec(self) -> Vec<FreeParticle> {
        self.list
    }
}

/// The notice owed to a free-drawn command whose rule is deltasph's own (no GenCase reference
/// output draws it), once per run and kind: its start identifies it, the whole states the rule.
pub(super) fn own_rule(c: &Command, mode: DrawMode, m: &Affine) -> Option<&'static str> {
    match c {
        Command::DrawBox { .. } if !m.is_axis_aligned() => Some(
            "free drawing of a drawbox under a rotation follows deltasph's rule (no GenCase \
             reference turns one): the box's grid taken in its own frame, ⌊L/dp + ½⌋ even \
             intervals of each edge's world length L, then turned",
        ),
        Command::DrawBox { fill, .. } if !fill.solid || mode == DrawMode::Face => Some(
            "free drawing of a face-mode drawbox follows deltasph's rule (no GenCase reference \
             draws one): per layer, the drawn faces of the box's layer bounds as a grid of \
             ⌊L/dp + ½⌋ even intervals per edge, a point shared by two faces once",
        ),
        Command::DrawSphere { .. } => Some(
            "free drawing of a drawsphere follows deltasph's rule (GenCase's positions are not \
             known, and its CaseFrSphere count is 1.4% above this rule's): shells of latitude \
             rings ⌈πr/dp⌉ steps apart, rings of ⌈2π r sin θ/dp⌉ points; full mode ⌈R/dp⌉ \
             shells and the centre",
        ),
        Command::DrawQuadri(_) => Some(
            "free drawing of a drawquadri follows deltasph's rule (no GenCase reference draws \
             one): the bilinear grid of ⌊L/dp + ½⌋ even intervals along its first two sides",
        ),
        Command::DrawTriangle(_) => Some(
            "free drawing of a drawtriangle follows deltasph's rule (no GenCase reference draws \
             one): the barycentric grid of ⌊L/dp + ½⌋ even intervals of its longest side",
        ),
        _ => None,
    }
}

/// The order of free particles inside their block: by nearest lattice node (x-major, then y,
/// then z), then by z. GenCase's own order is not this one: in CaseWaveTank it agrees for 1208
/// of the 1659 free particles (the three layers of a node column come in another order where
/// the column's points straddle a node boundary), by a sort not identified yet.
pub fn sort_key(lat: &Lattice, f: &FreeParticle) -> ([i64; 3], f64) {
    let n = std::array::from_fn(|a| (lat.grid_coord(a, f.pos[a]) + 0.5).floor() as i64);
    (n, f.pos[2])
}

fn sub(a: Xyz, b: Xyz) -> Xyz {
    std::array::from_fn(|k| a[k] - b[k])
}

fn norm(a: Xyz) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polyline_spaces_segments_evenly_and_shares_vertices() {
        let mut out = Vec::new();
        // 0.65 / 0.1 = 6.5 → 7 intervals; 0.24 / 0.1 = 2.4 → 2.
        polyline(
            &[[0.0; 3], [0.65, 0.0, 0.0], [0.65, 0.0, 0.24]],
            0.1,
            &mut out,
        );
        assert_eq!(out.len(), 1 + 7 + 2);
        assert!((out[1][0] - 0.65 / 7.0).abs() < 1e-15);
        assert_eq!(out[7], [0.65, 0.0, 0.0]);
        assert!((out[8][2] - 0.12).abs() < 1e-15);
        // A degenerate segment adds nothing; a tiny one still ends on its end point.
        let mut out = Vec::new();
        polyline(&[[0.0; 3], [0.0; 3], [0.01, 0.0, 0.0]], 0.1, &mut out);
        assert_eq!(out, vec![[0.0; 3], [0.01, 0.0, 0.0]]);
    }

    fn lattice(pmin: Xyz, pmax: Xyz, dp: f64) -> Lattice {
        let def = crate::case::Definition {
            dp,
            pointref: None,
            pointmin: pmin,
            pointmax: pmax,
            data2d: false,
            data2dposy: 0.0,
        };
        Lattice::new(&def, 1 << 30).unwrap()
    }

    /// A 2D lattice (the plane y = 0) over −half … half in x and z.
    fn lattice_2d(half: f64, dp: f64) -> Lattice {
        let def = crate::case::Definition {
            dp,
            pointref: None,
            pointmin: [-half, 0.0, -half],
            pointmax: [half, 0.0, half],
            data2d: true,
            data2dposy: 0.0,
        };
        Lattice::new(&def, 1 << 30).unwrap()
    }

    /// Whether no two points of `pts` are closer than `min`.
    fn all_apart(pts: &[Xyz], min: f64) -> bool {
        pts.iter()
            .enumerate()
            .all(|(i, a)| pts[i + 1..].iter().all(|b| norm(sub(*a, *b)) >= min))
    }

    #[test]
    fn sweep_puts_rows_on_the_extrusion_both_ends_included() {
        let line = [[0.0; 3], [0.0, 0.1, 0.0]];
        let e = [0.5, 0.0, 0.1];
        let mut out = Vec::new();
        // |E| / dp = 5.099 → 5 intervals, 6 rows of the 2 points.
        sweep(&line, e, 0.1, &mut out);
        assert_eq!(out.len(), 2 * 6);
        assert_eq!(out[0], [0.0; 3]);
        assert_eq!(out[11], [0.5, 0.1, 0.1]);
        for w in out.chunks(2).collect::<Vec<_>>().windows(2) {
            let d = sub(w[1][0], w[0][0]);
            assert!((norm(d) - norm(e) / 5.0).abs() < 1e-12);
        }
    }

    #[test]
    fn open_extrusion_in_3d_is_profile_points_by_rows() {
        let lat = lattice([-1.0; 3], [1.0; 3], 0.1);
        let c = Command::DrawExtrude {
            closed: false,
            points: vec![[0.0, 0.0, 0.5], [0.0, 0.0, 0.0], [0.0, 0.45, 0.0]],
            extrude: [0.3, 0.0, 0.0],
            layers: Vec::new(),
        };
        let pts = points(&lat, &Affine::IDENTITY, &c, &[0.0], DrawMode::Full).unwrap();
        // Profile: 5 + 5 intervals (0.45 / 0.1 = 4.5 rounds up), 11 points; 4 rows.
        assert_eq!(pts.len(), 11 * 4);
        assert!(all_apart(&pts, 0.085));
        assert!(pts.contains(&[0.3, 0.45, 0.0]));
        assert!(pts.iter().all(|p| p[1] == 0.0 || p[2] == 0.0));
    }

    #[test]
    fn solid_box_is_an_even_grid_corner_to_corner() {
        let lat = lattice([-1.0; 3], [1.0; 3], 0.1);
        let c = Command::DrawBox {
            fill: BoxFill {
                solid: true,
                ..Default::default()
            },
            geom: BoxGeom {
                point: [0.0, 0.0, 0.0],
                size: [0.25, 0.34, 0.5],
            },
            layers: Vec::new(),
        };
        let pts = points(&lat, &Affine::IDENTITY, &c, &[0.0], DrawMode::Full).unwrap();
        // 2.5 → 3 intervals, 3.4 → 3, 5 → 5.
        assert_eq!(pts.len(), 4 * 4 * 6);
        assert!(pts.contains(&[0.0; 3]) && pts.contains(&[0.25, 0.34, 0.5]));
        assert!(pts.iter().any(|p| (p[0] - 0.25 / 3.0).abs() < 1e-15));
        assert!(all_apart(&pts, 0.08));
        // A solid box with layers is drawn in face mode only.
        assert!(points(&lat, &Affine::IDENTITY, &c, &[0.0, 1.0], DrawMode::Full).is_err());
    }

    fn face_box_command(faces: Faces, point: Xyz, size: Xyz) -> Command {
        Command::DrawBox {
            fill: BoxFill {
                solid: false,
                faces,
            },
            geom: BoxGeom { point, size },
            layers: Vec::new(),
        }
    }

    #[test]
    fn face_box_layers_are_the_drawn_faces_of_offset_grids() {
        let lat = lattice([-1.0; 3], [1.0; 3], 0.1);
        let open = Faces::BOTTOM | Faces::LEFT | Faces::RIGHT | Faces::FRONT | Faces::BACK;
        let c = face_box_command(open, [0.0; 3], [0.2, 0.3, 0.4]);
        let pts = points(&lat, &Affine::IDENTITY, &c, &[0.0, 1.0], DrawMode::Full).unwrap();
        // Counted by brute force over each layer's whole grid: layer 0 has 2 × 3 × 4 intervals
        // on 0..0.2 × 0..0.3 × 0..0.4; layer 1 moves the five drawn faces out by dp and keeps
        // the top: 4 × 5 × 5 intervals on −0.1..0.3 × −0.1..0.4 × −0.1..0.4.
        let on_open_faces = |n: [usize; 3]| {
            let mut count = 0;
            for i in 0..=n[0] {
                for j in 0..=n[1] {
                    for k in 0..=n[2] {
                        count += usize::from(i == 0 || i == n[0] || j == 0 || j == n[1] || k == 0);
                    }
                }
            }
            count
        };
        assert_eq!(
            pts.len(),
            on_open_faces([2, 3, 4]) + on_open_faces([4, 5, 5])
        );
        let (layer0, layer1) = pts.split_at(on_open_faces([2, 3, 4]));
        assert!(all_apart(layer0, 0.1 - 1e-12) && all_apart(layer1, 0.1 - 1e-12));
        let has = |pts: &[Xyz], x: Xyz| pts.iter().any(|p| norm(sub(*p, x)) < 1e-12);
        assert!(has(layer1, [-0.1, -0.1, -0.1]) && has(layer1, [0.3, 0.4, 0.4]));
        // The open top: its plane holds only the side faces' top edges.
        let on_side = |p: &Xyz| [0.0, 0.2].contains(&p[0]) || [0.0, 0.3].contains(&p[1]);
        assert!(layer0.iter().filter(|p| p[2] == 0.4).all(on_side));
        assert_eq!(layer0.iter().filter(|p| p[2] == 0.4).count(), 2 * (2 + 3));
        // A mirroring scale draws the same faces of the same box.
        let mirror = Affine([
            [-1.0, 0.0, 0.0, 0.2],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ]);
        let c = face_box_command(Faces::LEFT, [0.0; 3], [0.2, 0.3, 0.4]);
        let mirrored = points(&lat, &mirror, &c, &[0.0], DrawMode::Full).unwrap();
        assert!(mirrored.iter().all(|p| p[0] == 0.2) && mirrored.len() == 4 * 5);
    }

    #[test]
    fn face_box_in_2d_is_the_drawn_sides_of_its_rectangle() {
        let lat = lattice_2d(2.0, 0.1);
        let sides = Faces::BOTTOM | Faces::TOP | Faces::LEFT | Faces::RIGHT;
        let c = face_box_command(sides, [0.0, -0.05, 0.0], [0.8, 0.1, 0.6]);
        let pts = points(&lat, &Affine::IDENTITY, &c, &[1.0, 2.0], DrawMode::Full).unwrap();
        // Layer 1: 1.0 × 0.8 (10 and 8 intervals), 36 points round; layer 2: 1.2 × 1.0, 44.
        assert_eq!(pts.len(), 36 + 44);
        assert!(pts.iter().all(|p| p[1] == 0.0));
        let on_rect = |p: &Xyz, d: f64| {
            let near = |x: f64, y: f64| (x - y).abs() < 1e-12;
            (near(p[0], -d) || near(p[0], 0.8 + d))
                && (-d - 1e-12..=0.6 + d + 1e-12).contains(&p[2])
                || (near(p[2], -d) || near(p[2], 0.6 + d))
                    && (-d - 1e-12..=0.8 + d + 1e-12).contains(&p[0])
        };
        assert!(pts[..36].iter().all(|p| on_rect(p, 0.1)));
        assert!(pts[36..].iter().all(|p| on_rect(p, 0.2)));
        assert!(all_apart(&pts[..36], 0.1 - 1e-12));
        // Open at the top: the top keeps its bound, the sides rise to it (0.7: 7 intervals).
        let c = face_box_command(
            Faces::BOTTOM | Faces::LEFT | Faces::RIGHT,
            [0.0, -0.05, 0.0],
            [0.8, 0.1, 0.6],
        );
        let pts = points(&lat, &Affine::IDENTITY, &c, &[1.0], DrawMode::Full).unwrap();
        assert_eq!(pts.len(), 11 + 7 + 7);
        assert!(pts.iter().all(|p| p[2] <= 0.6 + 1e-12));
    }

    #[test]
    fn free_points_lines_quads_and_triangles() {
        let lat = lattice([-1.0; 3], [1.0; 3], 0.1);
        let at = |c: Command| points(&lat, &Affine::IDENTITY, &c, &[0.0], DrawMode::Full).unwrap();
        assert_eq!(
            at(Command::DrawPoint([0.123, 0.2, -0.3])),
            vec![[0.123, 0.2, -0.3]]
        );
        // 0.65 / 0.1 → 7 intervals (the segments' rule), both ends.
        let line = at(Command::DrawLine([[0.0; 3], [0.65, 0.0, 0.0]]));
        assert_eq!(line.len(), 8);
        assert_eq!(line[7], [0.65, 0.0, 0.0]);
        // A 0.3 × 0.2 rectangle: 3 × 2 intervals, 4 × 3 points, an even grid.
        let quad = at(Command::DrawQuadri([
            [0.0; 3],
            [0.3, 0.0, 0.0],
            [0.3, 0.0, 0.2],
            [0.0, 0.0, 0.2],
        ]));
        assert_eq!(quad.len(), 12);
        assert!(all_apart(&quad, 0.1 - 1e-12) && quad.iter().all(|p| p[1] == 0.0));
        // Legs of 0.2, longest side 0.283 → 3 intervals: (3 + 1)(3 + 2)/2 points.
        let tri = at(Command::DrawTriangle([
            [0.0; 3],
            [0.2, 0.0, 0.0],
            [0.0, 0.2, 0.0],
        ]));
        assert_eq!(tri.len(), 10);
        assert!(tri
            .iter()
            .all(|p| p[0] >= 0.0 && p[1] >= 0.0 && p[0] + p[1] <= 0.2 + 1e-12));
        assert!(all_apart(&tri, 0.2 / 3.0 - 1e-12));
        // In 2D, a free particle off the plane is an error naming it.
        let flat = lattice_2d(1.0, 0.1);
        let c = Command::DrawLine([[0.0; 3], [0.5, 0.5, 0.0]]);
        let err = points(&flat, &Affine::IDENTITY, &c, &[0.0], DrawMode::Full).unwrap_err();
        assert!(err.contains("off the 2D case's plane y = 0"), "{err}");
    }

    #[test]
    fn face_sphere_layers_are_shells_and_a_2d_sphere_is_its_disc() {
        let lat = lattice([-1.0; 3], [1.0; 3], 0.1);
        let c = Command::DrawSphere {
            radius: 0.4,
            center: [0.0; 3],
            mask: 0,
            layers: Vec::new(),
        };
        let pts = points(&lat, &Affine::IDENTITY, &c, &[0.0, 1.0], DrawMode::Face).unwrap();
        let r = |p: &Xyz| norm(*p);
        let inner = pts.iter().filter(|p| (r(p) - 0.4).abs() < 1e-12).count();
        let outer = pts.iter().filter(|p| (r(p) - 0.5).abs() < 1e-12).count();
        assert_eq!(inner + outer, pts.len());
        // ⌈π r/dp⌉ latitude steps: 13 and 16, so 12 and 15 rings and the two poles.
        assert!(inner > 12 + 2 && outer > inner);
        let flat = lattice_2d(1.0, 0.1);
        let full = points(&flat, &Affine::IDENTITY, &c, &[0.0], DrawMode::Full).unwrap();
        let mut disc_pts =
            disc(&flat, &Affine::IDENTITY, 0.4, &[[0.0; 3], [0.0, 1.0, 0.0]]).unwrap();
        disc_pts.push([0.0; 3]);
        assert_eq!(full.len(), disc_pts.len());
        assert!(full.iter().all(|p| p[1] == 0.0 && r(p) <= 0.4 + 1e-12));
    }

    #[test]
    fn full_cylinder_caps_only_its_outer_layer_with_a_centre() {
        let lat = lattice([-1.0; 3], [1.0; 3], 0.02);
        let axis = [[0.0, 0.0, 0.01], [0.0, 0.0, 0.7]];
        let vdps = [-0.5, -1.5, -2.5, -3.5, -4.5];
        let full = cylinder_faces(&lat, &Affine::IDENTITY, 0.1, &axis, &vdps, Caps::Outer);
        // CaseWavesFrCylinder's cylinder: 2635 lateral (rows 35, 33, 31, 29, 27 of rings of
        // 29, 22, 16, 10, 4) and two caps of 58 + 1.
        assert_eq!(full.len(), 2753);
        assert!(full.contains(&[0.0, 0.0, 0.02]) && full.contains(&[0.0, 0.0, 0.69]));
        assert!(all_apart(&full, 0.5 * 0.02));
        let r = |p: &Xyz| p[0].hypot(p[1]);
        assert!(full
            .iter()
            .all(|p| r(p) < 0.09 + 1e-12 && (0.02 - 1e-12..0.69 + 1e-12).contains(&p[2])));
        let face = cylinder_faces(&lat, &Affine::IDENTITY, 0.1, &axis, &vdps, Caps::Every);
        assert!(!face.contains(&[0.0, 0.0, 0.02]));
    }

    #[test]
    fn particles_beyond_the_lattice_are_kept_only_near_a_node() {
        let lat = lattice([-1.0; 3], [1.0; 3], 0.1);
        // The last node plane is z = 0.9 (pointmax is not a node), its cells end at 0.95.
        assert!(kept(&lat, [0.0, 0.0, 0.95]));
        // 0.333 dp off in x, 0.667 dp above the plane: 0.745 dp from the node.
        assert!(kept(&lat, [0.0333, 0.0, 0.96667]));
        // 0.43 and 0.686 dp off: 0.81 dp.
        assert!(!kept(&lat, [0.043, 0.0, 0.9686]));
        assert!(!kept(&lat, [0.0, 0.0, 0.98]));
    }
}
