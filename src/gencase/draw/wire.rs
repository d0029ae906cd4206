//! `setdrawmode mode="wire"`: only the edges of a primitive's faces are drawn.
//!
//! GenCase's template lists the mode and no case of the corpus uses it, so the rules here are
//! deltasph's choice:
//! - The edges are those of the primitive's faces as the user gives them (not of the triangles
//!   GenCase splits them into): a box's 12 edges, a polygon's or quadrilateral's outline, each
//!   triangle of `drawtriangles`/strips/fans, a prism's two base outlines and side quads
//!   (faces numbered as in [`super::shapes`]), a pyramid's base outline and side triangles.
//!   An edge is drawn when one of the faces it bounds is drawn: faces hidden by `mask`, or left
//!   out of a box's `<boxfill>`, give no edge unless a shown face shares it. An open
//!   `drawextrude` has its strips only, as in the other modes.
//! - Each edge is a segment between the snapped vertices, drawn by `drawline`'s rule (nodes
//!   within [`super::shapes::SURFACE_DP`] of it); on an axis-aligned box that is exactly the
//!   lattice nodes on its 12 edges (the edges of the snapped node range), clipped to the
//!   lattice like the box's faces. In 2D only the edges that cross or lie in the lattice's
//!   plane leave nodes (of a box spanning the plane, its four corners).
//! - Points and lines draw as in the other modes.
//! - A cylinder's edges are its two rims (the lateral face, always drawn, bounds both, so a
//!   `mask` hiding a cap does not remove its rim): the nodes within `SURFACE_DP` of either
//!   circle, the radius snapped as in the other modes.
//! - A mesh file's edges are its triangles' edges, each shared edge once, between the snapped
//!   vertices as the mesh's faces are drawn in the other modes; as for a solid box, wire mode
//!   draws the edges only, so `autofill` adds nothing.
//! - Spheres and ellipsoids (a smooth surface has no edge), advanced mesh drawing,
//!   bathymetries, `<layers>` and the other commands have no edge set defined here: they stop
//!   with an `Unimplemented` error naming the command and its line.

use super::shapes::{self, Piece, Shape};
use crate::case::commands::{BoxFill, Command, Faces, Xyz};
use crate::gencase::lattice::Lattice;
use crate::geometry::TriMesh;

use super::matrix::Affine;

/// The notice of the first command drawn in wire mode: the rules are deltasph's.
pub(super) const NOTICE: &str = "draw mode 'wire' follows deltasph's rule (no GenCase reference \
     draws in it): the edges of the faces a primitive shows, a cylinder's two rims, a mesh's \
     triangle edges, each as the nodes within 0.6 dp of the segment or circle";

/// Why `c` cannot be drawn in wire mode, or `Ok` when it can (see the module comment).
pub(super) fn check(c: &Command) -> Result<(), String> {
    use Command as C;
    let has_edges = matches!(
        c,
        C::DrawBox { .. }
            | C::DrawPoint(_)
            | C::DrawPoints(_)
            | C::DrawLine(_)
            | C::DrawLines(_)
            | C::DrawTriangle(_)
            | C::DrawTriangles(_)
            | C::DrawQuadri(_)
            | C::DrawTrianglesStrip(_)
            | C::DrawTrianglesFan(_)
            | C::DrawPolygon(_)
            | C::DrawBeach { .. }
            | C::DrawPyramid { .. }
            | C::DrawPrism { .. }
            | C::DrawExtrude { .. }
            | C::DrawCylinder { .. }
            | C::DrawFile(_)
    );
    if !has_edges {
        return Err(
            "draw mode 'wire' is not implemented for this command (only boxes, cylinders, \
             meshes and primitives made of flat faces have edges here)"
                .into(),
        );
    }
    if matches!(c, C::DrawFile(f) if f.advanced) {
        return Err("draw mode 'wire' with advanced mesh drawing is not implemented".into());
    }
    // A box's layers move its edges like its faces; other layered primitives have none here.
    if !matches!(c, C::DrawBox { .. }) && !super::layers_of(c).is_empty() {
        return Err("draw mode 'wire' with <layers> is not implemented".into());
    }
    Ok(())
}

/// The segments along the outlines of `faces` (closed vertex loops; a loop of two points is
/// one segment).
fn outlines(faces: &[Vec<Xyz>]) -> Shape {
    let mut pieces = Vec::new();
    for f in faces {
        match f.len() {
            0 | 1 => pieces.extend(f.iter().map(|&p| Piece::Point(p))),
            2 => pieces.push(Piece::Segment([f[0], f[1]])),
            n => pieces.extend((0..n).map(|i| Piece::Segment([f[i], f[(i + 1) % n]]))),
        }
    }
    shapes::open(pieces)
}

/// The faces of the prism between bases `p` and `q` shown by `mask` (1 and 2 the bases,
/// `3 + i` the side from point `i`).
fn prism_faces(p: &[Xyz], q: &[Xyz], mask: u32) -> Vec<Vec<Xyz>> {
    let shown = |face: usize| mask & (1 << face) == 0;
    let mut out = Vec::new();
    if shown(1) {
        out.push(p.to_vec());
    }
    if shown(2) {
        out.push(q.to_vec());
    }
    let n = p.len();
    for i in (0..n).filter(|&i| shown(3 + i)) {
        let j = (i + 1) % n;
        out.push(vec![p[i], p[j], q[j], q[i]]);
    }
    out
}

/// The faces of a box of corners `c` (corner `n` has bit `a` set on the high side of axis `a`)
/// that `fill` draws (all six for a solid fill).
fn box_faces(c: &[Xyz; 8], fill: BoxFill) -> Vec<Vec<Xyz>> {
    let faces = if fill.solid { Faces::ALL } else { fill.faces };
    let mut out = Vec::new();
    for (a, low, high) in [
        (0, Faces::LEFT, Faces::RIGHT),
        (1, Faces::FRONT, Faces::BACK),
        (2, Faces::BOTTOM, Faces::TOP),
    ] {
        let (b, d) = ((a + 1) % 3, (a + 2) % 3);
        for (flag, side) in [(low, 0), (high, 1)] {
            if faces.contains(flag) {
                let at = |sb: usize, sd: usize| c[side << a | sb << b | sd << d];
                out.push(vec![at(0, 0), at(1, 0), at(1, 1), at(0, 1)]);
            }
        }
    }
    out
}

/// The wire shape of a mesh (world coordinates) on `lat`: its triangles' edges between the
/// snapped vertices, each shared edge once.
pub(super) fn mesh_shape(lat: &Lattice, mesh: &TriMesh) -> Shape {
    let g: Vec<Xyz> = mesh
        .vertices
        .iter()
        .map(|&v| shapes::grid(lat, &Affine::IDENTITY, v))
        .collect();
    let mut edges: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    shapes::open(
        edges
            .into_iter()
            .map(|(a, b)| Piece::Segment([g[a as usize], g[b as usize]]))
            .collect(),
    )
}

/// The wire shape of a box of grid corners `c`.
pub(super) fn box_shape(c: &[Xyz; 8], fill: BoxFill) -> Shape {
    outlines(&box_faces(c, fill))
}

/// The wire shape of `c` (not a box) under the matrix `m`, in grid coordinates of `lat`, or
/// what is not implemented about it.
pub(super) fn of_command(lat: &Lattice, m: &Affine, c: &Command) -> Result<Shape, String> {
    check(c)?;
    use Command as C;
    let gs = |v: &[Xyz]| {
        v.iter()
            .map(|p| shapes::grid(lat, m, *p))
            .collect::<Vec<_>>()
    };
    let faces: Vec<Vec<Xyz>> = match c {
        C::DrawPoint(_) | C::DrawPoints(_) | C::DrawLine(_) | C::DrawLines(_) => {
            return shapes::of_command(lat, m, c)
        }
        C::DrawCylinder { radius, axis, .. } => {
            let (a, b) = (shapes::grid(lat, m, axis[0]), shapes::grid(lat, m, axis[1]));
            let r = shapes::cylinder_grid_radius(shapes::grid_len(lat, m, *radius));
            let d: Xyz = std::array::from_fn(|k| b[k] - a[k]);
            let len = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            if len == 0.0 {
                return Err("a cylinder of zero length has no rims".into());
            }
            let n = d.map(|v| v / len);
            return Ok(shapes::open(vec![
                Piece::Circle { c: a, n, r },
                Piece::Circle { c: b, n, r },
            ]));
        }
        C::DrawTriangle(t) => vec![gs(t)],
        C::DrawQuadri(q) => vec![gs(q)],
        C::DrawPolygon(v) => vec![gs(v)],
        C::DrawTrianglesFan(v) => {
            let p = gs(v);
            shapes::fan(&p).into_iter().map(|t| t.to_vec()).collect()
        }
        C::DrawTrianglesStrip(v) => gs(v).windows(3).map(|w| w.to_vec()).collect(),
        C::DrawTriangles(mesh) => {
            let p = gs(&mesh.points);
            let mut out = Vec::new();
            for t in &mesh.triangles {
                let v: Option<Vec<Xyz>> = t.iter().map(|&i| p.get(i as usize).copied()).collect();
                out.push(v.ok_or_else(|| format!("triangle {t:?} names a missing point"))?);
            }
            out
        }
        C::DrawPyramid { mask, points, .. } => {
            let p = gs(points);
            let (apex, base) = (p[0], &p[1..]);
            let shown = |face: usize| mask & (1 << face) == 0;
            let mut out = Vec::new();
            if shown(1) {
                out.push(base.to_vec());
            }
            let n = base.len();
            out.extend(
                (0..n)
                    .filter(|&i| shown(2 + i))
                    .map(|i| vec![base[i], base[(i + 1) % n], apex]),
            );
            out
        }
        C::DrawPrism { mask, points, .. } => {
            let (a, b) = shapes::prism_bases(points)?;
            prism_faces(&gs(a), &gs(b), *mask)
        }
        C::DrawBeach { mask, points } => {
            prism_faces(&gs(points), &gs(&shapes::beach_mirror(points)), *mask)
        }
        C::DrawExtrude {
            closed,
            points,
            extrude,
            ..
        } => {
            let (p, q) = (gs(points), gs(&shapes::extruded(points, *extrude)));
            // An open extrusion: its strips only (the closing side and both ends hidden).
            let hide = if *closed {
                0
            } else {
                (1 << 1) | (1 << 2) | (1 << (2 + p.len()))
            };
            prism_faces(&p, &q, hide)
        }
        other => return Err(format!("{other:?} has no wire shape")),
    };
    Ok(outlines(&faces))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_solid_box_has_six_faces_of_four_corners_and_each_edge_twice() {
        let c: [Xyz; 8] = std::array::from_fn(|n| {
            std::array::from_fn(|a| if n >> a & 1 == 1 { 1.0 } else { 0.0 })
        });
        let all = BoxFill {
            solid: true,
            faces: Faces::default(),
        };
        let faces = box_faces(&c, all);
        assert_eq!(faces.len(), 6);
        let mut edges: Vec<[[i64; 3]; 2]> = Vec::new();
        for f in &faces {
            for i in 0..4 {
                let mut e = [f[i], f[(i + 1) % 4]].map(|p| p.map(|v| v as i64));
                e.sort();
                // Every edge is axis-aligned and of length 1.
                let d: i64 = (0..3).map(|a| (e[1][a] - e[0][a]).abs()).sum();
                assert_eq!(d, 1, "{e:?}");
                edges.push(e);
            }
        }
        edges.sort();
        edges.dedup();
        assert_eq!(edges.len(), 12);
        let bottom = BoxFill {
            solid: false,
            faces: Faces::BOTTOM,
        };
        let f = box_faces(&c, bottom);
        assert_eq!(f.len(), 1);
        assert!(f[0].iter().all(|p| p[2] == 0.0));
    }
}
