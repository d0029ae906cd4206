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
//! A 2D full-mode `drawcylinder` (a disc) is drawn as rings ([`disc`]; CaseFlowFrCylinder_Re200's
//! counts, fluid included, match exactly), a 3D face-mode one as rings along its axis and capped
//! ends, one surface per layer ([`cylinder_faces`]; CaseImpellersNN's counts match exactly).
//!
//! Free particles outside the lattice's cells (farther than dp/2 beyond its outer nodes) are
//! dropped; no 2D reference case has any. Other primitives, 3D cylinders, closed extrusions and
//! 3D extrusions are refused by [`points`] with the reason (the caller reports it as not
//! implemented).

use crate::case::commands::{Command, DrawMode, NodeType, Xyz};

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
/// offsets `vdps` (in dp), or why free drawing of it is not implemented.
pub(super) fn points(
    lat: &Lattice,
    m: &Affine,
    c: &Command,
    vdps: &[f64],
    mode: DrawMode,
) -> Result<Vec<Xyz>, String> {
    if let Command::DrawCylinder {
        radius,
        axis,
        layers,
        ..
    } = c
    {
        return match (lat.data2d, mode) {
            (true, DrawMode::Full) if layers.is_empty() => disc(lat, m, *radius, axis),
            (false, DrawMode::Face) => Ok(cylinder_faces(lat, m, *radius, axis, vdps)),
            _ => Err(
                "free drawing of a drawcylinder is implemented for a 2D full-mode disc without \
                 <layers> and a 3D face-mode cylinder only"
                    .into(),
            ),
        };
    }
    let Command::DrawExtrude {
        closed: false,
        points,
        extrude,
        ..
    } = c
    else {
        return Err("free drawing of this command is not implemented".into());
    };
    if !lat.data2d {
        return Err("free drawing of a 3D drawextrude is not implemented".into());
    }
    let p: Vec<Xyz> = points.iter().map(|&x| m.apply(x)).collect();
    let q: Vec<Xyz> = points
        .iter()
        .map(|x| m.apply(std::array::from_fn(|a| x[a] + extrude[a])))
        .collect();
    let e = sub(q[0], p[0]);
    let len = e.iter().map(|v| v * v).sum::<f64>().sqrt();
    if len == 0.0 || e[0].abs() > 1e-9 * len || e[2].abs() > 1e-9 * len {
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
        let profile: Vec<Xyz> = p
            .iter()
            .zip(&shift)
            .map(|(x, s)| [x[0] + s[0], lat.origin[1], x[2] + s[2]])
            .collect();
        polyline(&profile, lat.dp, &mut out);
    }
    out.retain(|x| inside_cells(lat, *x));
    Ok(out)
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
    let len = along.iter().map(|v| v * v).sum::<f64>().sqrt();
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
    out.retain(|x| inside_cells(lat, *x));
    Ok(out)
}

/// The free particles of a 3D face-mode cylinder of radius R over the axis a → b (length H),
/// one surface per layer offset v (in dp, along the outward normal): the lateral surface of
/// radius R + v·dp between the end planes moved by v·dp outward (so a negative layer is inside
/// and shorter), as ⌊H_v/dp + ½⌋ even intervals of rows (both ends included), each row a ring
/// of ⌈2π r/dp⌉ points; and both end caps as the rings of [`disc_rings`] inside that rim. From
/// GenCase v5.0's CaseImpellersNN (R = 25 dp, H = 75 dp, layers 0, −1, −2: 44104 particles,
/// and its three fluid blocks match); the angular start (from the axis' first perpendicular,
/// see [`perpendiculars`]) is an assumption.
fn cylinder_faces(
    lat: &Lattice,
    m: &Affine,
    radius: f64,
    axis: &[Xyz; 2],
    vdps: &[f64],
) -> Vec<Xyz> {
    let a = m.apply(axis[0]);
    let b = m.apply(axis[1]);
    let along = sub(b, a);
    let h = along.iter().map(|v| v * v).sum::<f64>().sqrt();
    let dp = lat.dp;
    let mut out = Vec::new();
    if h == 0.0 {
        return out;
    }
    let u = along.map(|v| v / h);
    let (e1, e2) = perpendiculars(u);
    let at = |c: Xyz, r: f64, t: f64| -> Xyz {
        std::array::from_fn(|k| c[k] + r * (t.cos() * e1[k] + t.sin() * e2[k]))
    };
    let ring = |out: &mut Vec<Xyz>, c: Xyz, r: f64| {
        let n = ((std::f64::consts::TAU * r / dp - 1e-9).ceil() as usize).max(1);
        for i in 0..n {
            out.push(at(c, r, std::f64::consts::TAU * i as f64 / n as f64));
        }
    };
    for &v in vdps {
        let r = radius + v * dp;
        let len = h + 2.0 * v * dp;
        if r <= 0.0 || len <= 0.0 {
            continue;
        }
        let start: Xyz = std::array::from_fn(|k| a[k] - v * dp * u[k]);
        let rows = ((len / dp + 0.5).floor() as usize).max(1);
        for i in 0..=rows {
            let s = len * i as f64 / rows as f64;
            ring(&mut out, std::array::from_fn(|k| start[k] + s * u[k]), r);
        }
        for s in [0.0, len] {
            let c: Xyz = std::array::from_fn(|k| start[k] + s * u[k]);
            for rk in disc_rings(r, dp).into_iter().skip(1) {
                ring(&mut out, c, rk);
            }
        }
    }
    out.retain(|x| inside_cells(lat, *x));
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
        let n = ((len / dp + 0.5).floor() as usize).max(1);
        for i in 1..=n {
            let t = i as f64 / n as f64;
            out.push(std::array::from_fn(|a| w[0][a] + d[a] * t));
        }
    }
}

/// Whether `x` lies within the cells of the lattice's nodes (dp/2 around each).
fn inside_cells(lat: &Lattice, x: Xyz) -> bool {
    (0..3).all(|a| {
        let g = lat.grid_coord(a, x[a]);
        g >= -0.5 && g <= lat.dims[a] as f64 - 0.5
    })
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
}
