//! Shapes: the surfaces that draw commands record while `setactive drawshapes` is on (GenCase's
//! default: CaseDambreak writes `_Actual.vtk` files without ever setting it), for `shapeout`.
//!
//! Rules, from GenCase v5.0's logs (`FileShapes> … shapes:N points:M`):
//! - every drawn face is one shape (a box face is one quad: CaseDamBreak3D's boxes
//!   `all^top^right`, `all^top^left`, `front|bottom`, `back|bottom`, `all^bottom` give 17
//!   shapes), and a primitive's faces share their corners (the same boxes give 36 points, the
//!   corners each box uses); each `<layers>` value is one more copy (CaseDamBreak3D's main list,
//!   three layers of the same boxes: 51 shapes, 108 points);
//! - `resetdraw` and `shapeout` (unless `reset="false"`) clear the shapes; neither switches
//!   `drawshapes` off (CaseDamBreak3D records its main list after `resetdraw`);
//! - fills record nothing (CaseDamBreak3D's `fillbox` adds no shape).
//!
//! A polygon is wound counter-clockwise seen from the side its normal points to: outwards for a
//! box (inwards after `setnormalinvert invert="true"`, as mDBC tanks ask), `segment × extrude`
//! for an open extrusion's strips (the side its positive `<layers>` go to).
//! `<layers vdp>` moves a surface as it moves the particles: a box's drawn faces by `vdp·dp`
//! along their outward normal, an extrusion's strips along `segment × extrude`.

use super::shapes::BOX_FACES;
use super::GenError;
use crate::case::commands::{BoxFill, NodeType, ShapeMode, Xyz};

/// One drawn primitive's surface: polygons (triangles or quads) over shared vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// What the primitive drew.
    pub kind: NodeType,
    /// Its mkbound or mkfluid (0 for void).
    pub mk: u32,
    /// Vertex positions [m].
    pub vertices: Vec<Xyz>,
    /// Polygons as indices into `vertices`, counter-clockwise around their normal.
    pub polygons: Vec<Vec<u32>>,
}

impl Surface {
    /// The surface of `polygons` (vertex positions) drawn as `kind` with `mk`, shared corners
    /// merged, each polygon reversed when `invert`.
    pub fn from_polygons(kind: NodeType, mk: u32, polygons: &[Vec<Xyz>], invert: bool) -> Surface {
        let mut vertices: Vec<Xyz> = Vec::new();
        let mut out = Vec::with_capacity(polygons.len());
        for poly in polygons {
            let mut idx: Vec<u32> = poly
                .iter()
                .map(|v| match vertices.iter().position(|w| w == v) {
                    Some(i) => i as u32,
                    None => {
                        vertices.push(*v);
                        (vertices.len() - 1) as u32
                    }
                })
                .collect();
            if invert {
                idx.reverse();
            }
            out.push(idx);
        }
        Surface {
            kind,
            mk,
            vertices,
            polygons: out,
        }
    }

    /// The surface as drawn on the lattice (`setshapemode dp`): every vertex moved by `snap`
    /// (to its nearest node), vertices that meet merged, and polygons whose corners all meet
    /// dropped with the vertices only they used; a polygon with some corners left apart keeps
    /// its cell, repeated corners included. Evidence: GenCase's `_Dp` logs keep every shape and
    /// point count of the primitives whose vertices are nodes; CaseOWSC3D loses 89 of its 602
    /// shapes (321 → 70 points) and CaseImpellersNN 40 of its 936 (516 → 352), while
    /// CaseML_CIEM (5778 → 3066 points) and CaseZipLine (137 → 129) keep all their shapes.
    pub fn on_lattice(&self, snap: impl Fn(Xyz) -> Xyz) -> Surface {
        let moved: Vec<Xyz> = self.vertices.iter().map(|&v| snap(v)).collect();
        let mut vertices: Vec<Xyz> = Vec::new();
        let mut index: std::collections::HashMap<[u64; 3], u32> = Default::default();
        let mut polygons = Vec::with_capacity(self.polygons.len());
        for poly in &self.polygons {
            let corners: Vec<Xyz> = poly.iter().map(|&i| moved[i as usize]).collect();
            if corners.iter().all(|c| *c == corners[0]) {
                continue;
            }
            let idx = corners
                .into_iter()
                .map(|v| {
                    *index
                        .entry(v.map(|c| (c + 0.0).to_bits()))
                        .or_insert_with(|| {
                            vertices.push(v);
                            (vertices.len() - 1) as u32
                        })
                })
                .collect();
            polygons.push(idx);
        }
        Surface {
            kind: self.kind,
            mk: self.mk,
            vertices,
            polygons,
        }
    }

    /// The unit normal of polygon `i` (Newell's method; zero for a degenerate polygon).
    pub fn normal(&self, i: usize) -> Xyz {
        let p = &self.polygons[i];
        let mut n = [0.0; 3];
        for (k, &a) in p.iter().enumerate() {
            let u = self.vertices[a as usize];
            let v = self.vertices[p[(k + 1) % p.len()] as usize];
            n[0] += (u[1] - v[1]) * (u[2] + v[2]);
            n[1] += (u[2] - v[2]) * (u[0] + v[0]);
            n[2] += (u[0] - v[0]) * (u[1] + v[1]);
        }
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len > 0.0 {
            n.map(|c| c / len)
        } else {
            n
        }
    }
}

/// The faces of `fill` (all six for a solid fill) of the box with corners `c[x + 2y + 4z]`, one
/// quad each, wound outwards.
pub fn box_polygons(c: &[Xyz; 8], fill: BoxFill) -> Vec<Vec<Xyz>> {
    BOX_FACES
        .iter()
        .filter(|(f, _)| fill.solid || fill.faces.contains(*f))
        .map(|(_, q)| q.iter().map(|&i| c[i]).collect())
        .collect()
}

/// The corners `c[x + 2y + 4z]` of the axis-aligned box `lo..hi`.
pub fn box_corners(lo: Xyz, hi: Xyz) -> [Xyz; 8] {
    std::array::from_fn(|n| std::array::from_fn(|a| if n >> a & 1 == 1 { hi[a] } else { lo[a] }))
}

/// The strips `p_i p_{i+1} q_{i+1} q_i` of an open extrusion of profile `p` to `q`.
pub fn strip_polygons(p: &[Xyz], q: &[Xyz]) -> Vec<Vec<Xyz>> {
    (0..p.len().saturating_sub(1))
        .map(|i| vec![p[i], p[i + 1], q[i + 1], q[i]])
        .collect()
}

/// The row where the segments `p_i`–`q_i` cross the plane `y`, when every one crosses it
/// strictly between its ends.
pub fn row_at_y(p: &[Xyz], q: &[Xyz], y: f64) -> Option<Vec<Xyz>> {
    p.iter()
        .zip(q)
        .map(|(a, b)| {
            let t = (y - a[1]) / (b[1] - a[1]);
            (t > 0.0 && t < 1.0).then(|| std::array::from_fn(|k| a[k] + t * (b[k] - a[k])))
        })
        .collect()
}

/// What one draw command left for `shapeout`: its surfaces, or why they could not be recorded.
#[derive(Debug, Clone, PartialEq)]
pub enum Recorded {
    /// The surface of one primitive (or one layer of it), as given and as drawn on the lattice.
    Surface {
        /// The surface with the case's dimensions (`setshapemode actual`).
        actual: Surface,
        /// The surface the particles were drawn from (`setshapemode dp`, see [`Surface::on_lattice`]).
        dp: Surface,
    },
    /// A command whose surface is not implemented.
    Missing {
        /// What the command drew.
        kind: NodeType,
        /// The error a `shapeout` that needs it reports.
        error: GenError,
    },
}

impl Recorded {
    fn kind(&self) -> NodeType {
        match self {
            Recorded::Surface { actual, .. } => actual.kind,
            Recorded::Missing { kind, .. } => *kind,
        }
    }
}

/// One file a `shapeout` asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeFile {
    /// The name after `<Case>_`, without the extension: `hdp_Actual`, `_Dp` for `file=""`.
    pub name: String,
    /// The surfaces it holds, or why it cannot be written.
    pub surfaces: Result<Vec<Surface>, GenError>,
}

/// The files of `shapeout file` under `mode`: `<file>_Actual` for `actual` (or `real`) with the
/// recorded surfaces as given, and `<file>_Dp` for `dp` with them as drawn, each holding the
/// shapes of the kinds `mode` selects.
pub fn shapeout(file: &str, mode: ShapeMode, recorded: &[Recorded]) -> Vec<ShapeFile> {
    let wanted = |k: NodeType| match k {
        NodeType::Bound => mode.contains(ShapeMode::BOUND),
        NodeType::Fluid => mode.contains(ShapeMode::FLUID),
        NodeType::Void => mode.contains(ShapeMode::VOID),
    };
    let actual = mode.contains(ShapeMode::ACTUAL) || mode.contains(ShapeMode::REAL);
    let variants = [
        (actual, "_Actual", false),
        (mode.contains(ShapeMode::DP), "_Dp", true),
    ];
    let mut out = Vec::new();
    for (_, suffix, drawn) in variants.into_iter().filter(|v| v.0) {
        let mut surfaces = Ok(Vec::new());
        for r in recorded.iter().filter(|r| wanted(r.kind())) {
            match (r, &mut surfaces) {
                (Recorded::Surface { actual, dp }, Ok(v)) => {
                    v.push(if drawn { dp.clone() } else { actual.clone() })
                }
                (Recorded::Missing { error, .. }, Ok(_)) => surfaces = Err(error.clone()),
                (_, Err(_)) => {}
            }
        }
        out.push(ShapeFile {
            name: format!("{file}{suffix}"),
            surfaces,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Snapping to a unit lattice merges corners that meet, keeps a polygon with two corners
    /// left apart as it is, and drops one (and the point only it used) that shrinks to a point.
    #[test]
    fn on_lattice_merges_met_corners_and_drops_collapsed_polygons() {
        let s = Surface {
            kind: NodeType::Bound,
            mk: 1,
            vertices: vec![
                [0.1, 0.0, 0.0],
                [-0.2, 0.0, 0.0],
                [1.1, 0.0, 0.0],
                [1.0, 1.2, 0.0],
                [5.2, 5.0, 5.0],
                [4.9, 5.1, 5.0],
                [5.0, 5.0, 4.8],
            ],
            polygons: vec![vec![0, 2, 3], vec![0, 1, 2], vec![4, 5, 6]],
        };
        let d = s.on_lattice(|p| p.map(|c: f64| (c + 0.5).floor()));
        assert_eq!(d.vertices, vec![[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]]);
        // The second triangle keeps two distinct corners, the third collapses.
        assert_eq!(d.polygons, vec![vec![0, 1, 2], vec![0, 0, 1]]);
        assert_eq!((d.kind, d.mk), (NodeType::Bound, 1));
    }
}
