//! The polygons a lattice-drawn primitive records for `shapeout` (see [`super::surface`]), in
//! local coordinates before the transform matrix.
//!
//! Rules, from GenCase v5.0's logs (`FileShapes> … shapes:N points:M`, one shape per polygon,
//! points shared within a primitive):
//! - `drawsphere`: a latitude–longitude sphere of [`SPHERE_SIDES`] = 24 meridians and 24
//!   bands, poles on the z axis: triangles at the poles, quads between: 576 shapes, 554 points
//!   (CaseForces' `MiddleSphere`, CaseDemolisher's `WreckingBall`; `mask` does not change it).
//! - `drawellipsoid`: the sphere's mesh scaled along the local axes to the semi-axes (see
//!   [`super::ellipsoid`]; deltasph's choice, no reference draws one), with the sphere's sides.
//! - `drawcylinder`: a tube of [`CYLINDER_SIDES`] = 24 quads and each cap a fan of 24
//!   triangles around its centre: 72 shapes, 50 points (CaseRZ_FlowCylinder3D's cylinder next
//!   to a 3-face box gives 75/58); `mask` bit 1 (2) hides the cap at the first (second) point
//!   with its centre: CaseDemolisher's four rods with `mask="1"` give 192 shapes, 196 points.
//! - `drawprism`, `drawbeach` and closed `drawextrude`: the faces of the node shape
//!   ([`super::shapes::prism`]'s numbering and `mask`), each side one quad and each base a fan
//!   of triangles from its first point; coincident points are one point. A beach's faces are
//!   wound into its profile, towards the water above the slope (CaseBowling's `_Dp.vtk`: its
//!   slope's normal points up). CaseMoorings3D's
//!   5-point prism with `mask="6 | 7"` gives 9 shapes and 10 points (two 3-triangle fans and
//!   three quads); CasePistonBeach_REG's 4-point profile with a repeated point and
//!   `mask="1 | 2 | 6 | 7"` gives 3 shapes and 6 points.
//! - `drawpyramid`: its base a fan, each side a triangle.
//! - `drawtriangle`, `drawquadri`, `drawpolygon`: one polygon; strips, fans and `drawtriangles`
//!   their triangles; `drawline` one segment of 2 points (CasePointline_Fixed: a box, the line
//!   and a one-face box give 8 shapes and 14 points); `drawlines` its segments; `drawpoint(s)`
//!   nothing (CaseFlapBeach_REG's two points next to a box and a 3-face prism: 9 shapes, 14
//!   points).
//!
//! `setdpctes ctespherenumsides`/`ctecylindernumsides` change the 24 (a sphere of `n` sides has
//! `n` meridians and `n` bands), `dpctessave`/`dpctesload`/`dpctesreset` as GenCase's other
//! save/load pairs; nothing in the corpus' references changes them, so that reading is ours.
//!
//! Polygons are wound so that their normals point out of the solid a closed primitive bounds
//! (a sphere's and a cylinder's outwards, a prism's away from its other base on the bases and
//! away from the axis on the sides); `setnormalinvert` reverses them afterwards.

use crate::case::commands::{Command, Xyz};
use crate::geometry::{add, cross, dot, norm, scale, sub};

/// Meridians and latitude bands of a recorded sphere, unless `setdpctes ctespherenumsides`
/// says otherwise.
pub const SPHERE_SIDES: usize = 24;

/// Sides of a recorded cylinder's tube and caps, unless `setdpctes ctecylindernumsides` says
/// otherwise.
pub const CYLINDER_SIDES: usize = 24;

/// How many sides recorded spheres and cylinders have (`setdpctes`, see [`SPHERE_SIDES`] and
/// [`CYLINDER_SIDES`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sides {
    /// Meridians (and latitude bands) of a sphere.
    pub sphere: usize,
    /// Sides of a cylinder.
    pub cylinder: usize,
}

impl Default for Sides {
    fn default() -> Self {
        Sides {
            sphere: SPHERE_SIDES,
            cylinder: CYLINDER_SIDES,
        }
    }
}

fn unit(a: Xyz) -> Xyz {
    let n = norm(a);
    if n > 0.0 {
        scale(a, 1.0 / n)
    } else {
        a
    }
}

fn centroid(p: &[Xyz]) -> Xyz {
    let s = p.iter().fold([0.0; 3], |s, &v| add(s, v));
    scale(s, 1.0 / p.len().max(1) as f64)
}

/// Twice the vector area of polygon `p` (Newell's method): its normal, counter-clockwise.
fn area_normal(p: &[Xyz]) -> Xyz {
    let mut n = [0.0; 3];
    for (k, &u) in p.iter().enumerate() {
        n = add(n, cross(u, p[(k + 1) % p.len()]));
    }
    n
}

/// The triangles of polygon `p`, a fan from its first point.
fn fan(p: &[Xyz]) -> Vec<Vec<Xyz>> {
    (1..p.len().saturating_sub(1))
        .map(|i| vec![p[0], p[i], p[i + 1]])
        .collect()
}

/// The ellipsoid of centre `c` and semi-axes `r` along x, y and z: the unit sphere of
/// [`sphere`] with `n` sides, scaled (the winding stays outwards).
pub fn ellipsoid(c: Xyz, r: Xyz, n: usize) -> Vec<Vec<Xyz>> {
    sphere([0.0; 3], 1.0, n)
        .into_iter()
        .map(|p| {
            p.into_iter()
                .map(|v| add(c, std::array::from_fn(|a| v[a] * r[a])))
                .collect()
        })
        .collect()
}

/// The sphere of centre `c` and radius `r` with `n` meridians and bands (see the module
/// comment).
pub fn sphere(c: Xyz, r: f64, n: usize) -> Vec<Vec<Xyz>> {
    let at = |band: usize, k: usize| -> Xyz {
        let theta = std::f64::consts::PI * band as f64 / n as f64;
        let phi = 2.0 * std::f64::consts::PI * (k % n) as f64 / n as f64;
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        add(c, scale([st * cp, st * sp, ct], r))
    };
    let (north, south) = (add(c, [0.0, 0.0, r]), add(c, [0.0, 0.0, -r]));
    let mut out = Vec::with_capacity(n * n);
    for k in 0..n {
        out.push(vec![north, at(1, k), at(1, k + 1)]);
        for band in 1..n - 1 {
            out.push(vec![
                at(band, k),
                at(band + 1, k),
                at(band + 1, k + 1),
                at(band, k + 1),
            ]);
        }
        out.push(vec![south, at(n - 1, k + 1), at(n - 1, k)]);
    }
    out
}

/// Two unit vectors perpendicular to `axis` and to each other, `u × v` along `axis`.
fn perpendiculars(axis: Xyz) -> (Xyz, Xyz) {
    let w = unit(axis);
    let seed = if w[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = unit(cross(w, seed));
    (u, cross(w, u))
}

/// The cylinder of axis `a`–`b` and radius `r` with `n` sides, with the caps `caps` (at `a`,
/// at `b`) drawn (see the module comment).
pub fn cylinder(a: Xyz, b: Xyz, r: f64, caps: [bool; 2], n: usize) -> Vec<Vec<Xyz>> {
    let (u, v) = perpendiculars(sub(b, a));
    let ring = |o: Xyz| -> Vec<Xyz> {
        (0..n)
            .map(|k| {
                let phi = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                let (s, c) = phi.sin_cos();
                add(o, add(scale(u, r * c), scale(v, r * s)))
            })
            .collect()
    };
    let (ra, rb) = (ring(a), ring(b));
    let mut out: Vec<Vec<Xyz>> = (0..n)
        .map(|k| vec![ra[k], ra[(k + 1) % n], rb[(k + 1) % n], rb[k]])
        .collect();
    if caps[0] {
        out.extend((0..n).map(|k| vec![a, ra[(k + 1) % n], ra[k]]));
    }
    if caps[1] {
        out.extend((0..n).map(|k| vec![b, rb[k], rb[(k + 1) % n]]));
    }
    out
}

/// The faces of the prism between bases `p` and `q` not hidden by `mask` (faces 1 and 2 the
/// bases, `3 + i` the side from point `i`), wound outwards.
pub fn prism(p: &[Xyz], q: &[Xyz], mask: u32) -> Vec<Vec<Xyz>> {
    let n = p.len();
    let shown = |face: usize| mask & (1 << face) == 0;
    // Counter-clockwise around the direction from `p` to `q`: the sides wind outwards.
    let ccw = dot(area_normal(p), sub(centroid(q), centroid(p))) >= 0.0;
    let mut out = Vec::new();
    if shown(1) {
        let mut base = fan(p);
        if ccw {
            base.iter_mut().for_each(|t| t.reverse());
        }
        out.extend(base);
    }
    if shown(2) {
        let mut base = fan(q);
        if !ccw {
            base.iter_mut().for_each(|t| t.reverse());
        }
        out.extend(base);
    }
    for i in (0..n).filter(|i| shown(3 + i)) {
        let j = (i + 1) % n;
        let mut side = vec![p[i], p[j], q[j], q[i]];
        if !ccw {
            side.reverse();
        }
        out.push(side);
    }
    out
}

/// The faces of the pyramid of apex `apex` over `base` not hidden by `mask` (face 1 the base,
/// `2 + i` the side over base edge `i`), wound outwards.
pub fn pyramid(apex: Xyz, base: &[Xyz], mask: u32) -> Vec<Vec<Xyz>> {
    let n = base.len();
    let shown = |face: usize| mask & (1 << face) == 0;
    let ccw = dot(area_normal(base), sub(apex, centroid(base))) >= 0.0;
    let mut out = Vec::new();
    if shown(1) {
        let mut b = fan(base);
        if ccw {
            b.iter_mut().for_each(|t| t.reverse());
        }
        out.extend(b);
    }
    for i in (0..n).filter(|i| shown(2 + i)) {
        let mut side = vec![base[i], base[(i + 1) % n], apex];
        if !ccw {
            side.reverse();
        }
        out.push(side);
    }
    out
}

/// The polygons `c` records in local coordinates, spheres and cylinders with `sides`, or why it
/// records none (commands handled elsewhere: boxes, open extrusions, meshes).
pub fn of_command(c: &Command, sides: Sides) -> Result<Vec<Vec<Xyz>>, String> {
    use Command as C;
    Ok(match c {
        C::DrawPoint(_) | C::DrawPoints(_) => Vec::new(),
        C::DrawLine([a, b]) => vec![vec![*a, *b]],
        C::DrawLines(v) => v.windows(2).map(|w| w.to_vec()).collect(),
        C::DrawTriangle(t) => vec![t.to_vec()],
        C::DrawQuadri(q) => vec![q.to_vec()],
        C::DrawPolygon(v) => vec![v.clone()],
        C::DrawTrianglesFan(v) => fan(v),
        C::DrawTrianglesStrip(v) => v
            .windows(3)
            .enumerate()
            .map(|(i, w)| {
                // Alternate triangles reversed, so that all wind the same way.
                if i % 2 == 0 {
                    w.to_vec()
                } else {
                    vec![w[1], w[0], w[2]]
                }
            })
            .collect(),
        C::DrawTriangles(mesh) => mesh
            .triangles
            .iter()
            .map(|t| {
                t.iter()
                    .map(|&i| mesh.points.get(i as usize).copied())
                    .collect::<Option<Vec<_>>>()
                    .ok_or_else(|| format!("triangle {t:?} names a missing point"))
            })
            .collect::<Result<_, _>>()?,
        C::DrawPyramid { mask, points, .. } if !points.is_empty() => {
            pyramid(points[0], &points[1..], *mask)
        }
        C::DrawPrism { mask, points, .. } if points.len() % 2 == 0 => {
            let (a, b) = points.split_at(points.len() / 2);
            prism(a, b, *mask)
        }
        C::DrawBeach { mask, points } => {
            let mut faces = prism(points, &super::shapes::beach_mirror(points), *mask);
            faces.iter_mut().for_each(|f| f.reverse());
            faces
        }
        C::DrawExtrude {
            closed: true,
            points,
            extrude,
            layers,
        } if layers.is_empty() => {
            let far: Vec<Xyz> = points.iter().map(|&p| add(p, *extrude)).collect();
            prism(points, &far, 0)
        }
        C::DrawSphere { radius, center, .. } => sphere(*center, *radius, sides.sphere),
        C::DrawEllipsoid { radius, points } => {
            let (c, r) = super::ellipsoid::semi_axes(*radius, points)?;
            ellipsoid(c, r, sides.sphere)
        }
        C::DrawCylinder {
            radius, mask, axis, ..
        } => cylinder(
            axis[0],
            axis[1],
            *radius,
            [mask & (1 << 1) == 0, mask & (1 << 2) == 0],
            sides.cylinder,
        ),
        _ => return Err("its shape is not implemented".to_string()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vector area of a closed surface vanishes and its outward flux gives the volume.
    fn volume(polys: &[Vec<Xyz>]) -> f64 {
        polys
            .iter()
            .map(|p| dot(centroid(p), area_normal(p)) / 6.0)
            .sum()
    }

    #[test]
    fn the_sphere_has_gencase_counts_and_encloses_its_volume_outwards() {
        let s = sphere([1.0, 2.0, 3.0], 0.5, SPHERE_SIDES);
        assert_eq!(s.len(), 576);
        let v = volume(&s);
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 0.125;
        // A 24×24 polyhedron inscribed in the sphere: a little under the sphere's volume.
        assert!(v > 0.97 * exact && v < exact, "{v} vs {exact}");
        assert_eq!(sphere([0.0; 3], 1.0, 12).len(), 144);
    }

    #[test]
    fn the_ellipsoid_keeps_the_sphere_counts_and_encloses_its_volume_outwards() {
        let e = ellipsoid([1.0, 2.0, 3.0], [0.5, 1.0, 2.0], SPHERE_SIDES);
        assert_eq!(e.len(), 576);
        let v = volume(&e);
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 0.5 * 1.0 * 2.0;
        assert!(v > 0.97 * exact && v < exact, "{v} vs {exact}");
    }

    #[test]
    fn the_cylinder_winds_outwards_and_masks_its_caps() {
        let full = cylinder([0.0, 0.0, 0.0], [0.0, 0.0, 2.0], 1.0, [true, true], 24);
        assert_eq!(full.len(), 72);
        let v = volume(&full);
        let exact = std::f64::consts::PI * 2.0;
        assert!(v > 0.98 * exact && v < exact, "{v} vs {exact}");
        let one_cap = cylinder([0.0, 0.0, 0.0], [1.0, 1.0, 0.0], 1.0, [false, true], 24);
        assert_eq!(one_cap.len(), 48);
        assert_eq!(
            cylinder([0.0; 3], [0.0, 0.0, 1.0], 1.0, [true; 2], 12).len(),
            36
        );
    }

    #[test]
    fn a_prism_is_closed_and_outwards_for_either_winding_of_its_base() {
        let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        for base in [p.to_vec(), p.iter().rev().copied().collect::<Vec<_>>()] {
            let q: Vec<Xyz> = base.iter().map(|&x| add(x, [0.0, 0.0, 2.0])).collect();
            let f = prism(&base, &q, 0);
            assert_eq!(f.len(), 5);
            assert!((volume(&f) - 1.0).abs() < 1e-12, "{}", volume(&f));
        }
        let masked = prism(&p, &p.map(|x| add(x, [0.0, 0.0, 1.0])), (1 << 1) | (1 << 2));
        assert_eq!(masked.len(), 3);
    }

    #[test]
    fn a_pyramid_is_closed_and_outwards() {
        let base = [
            [0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
        ];
        let f = pyramid([0.5, 0.5, 3.0], &base, 0);
        assert_eq!(f.len(), 6);
        assert!((volume(&f) - 1.0).abs() < 1e-12, "{}", volume(&f));
    }
}
