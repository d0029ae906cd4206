//! GenCase's `MkCells` files (`-save:vtkcells`, written by default, and the `cellsout`
//! command): the lattice's drawn nodes as rectangles of cells (2D) or of cell faces (3D), one
//! per block of one type and mk, for checking a case's geometry in ParaView before any particle
//! is written.
//!
//! Rules, from GenCase v5.0 (`CaseBowling_out/CaseBowling_MkCells.vtk` and the `…_MkCells.vtk
//! (… shapes:N, points:M)` lines of the reference logs):
//! - each row of nodes (fixed z) is cut into maximal runs of one (type, mk) along x; a run
//!   extends the rectangle of the row below when that rectangle spans the same x range with the
//!   same type and mk, else it starts a new one; void nodes are not drawn. Rectangles are
//!   numbered by their first row, then by x;
//! - a rectangle is the union of its nodes' cells, each node's cell a dp square centred on it
//!   in the x–z plane, lifted dp/1000 off the case's y (CaseBowling's cells at y = 1.00001
//!   with dp 0.01, RedrawComplex's at 0.0001 with dp 0.1); four points per rectangle (none
//!   shared);
//! - each cell carries the global Mk (`SCALARS Mk unsigned_short`) and the DualSPHysics type
//!   code of its block (`FIELD` array `Type`, `unsigned_char`: 0 fixed, 1 moving, 2 floating,
//!   3 fluid).
//!
//! - in 3D, the faces of each (type, mk) region instead: a cell's face is drawn where the cell
//!   beyond it (or the lattice's edge) is not of the same type and mk, and each plane of faces
//!   of one side is merged as the 2D cells are, runs along the first of the two other axes (x,
//!   y, z order). Evidence: CaseShapesInlet3D's solid box is 6 quads; CaseBungieJump's slab
//!   with a 2 × 11 notch taken by its floating cube is 14, plus the cube's 6, GenCase's 20; 33
//!   of the 38 3D reference logs' counts are exact (`tests/gencase_counts.rs`).

use crate::case::commands::NodeType;

use super::lattice::Lattice;

/// A rectangle of cells of one type and mk: node indices `lo..=hi` per axis (one plane of
/// nodes for a face), and which side of the cells it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellRect {
    /// The nodes' type.
    pub kind: NodeType,
    /// Their local mk (mkbound or mkfluid).
    pub mk: u16,
    /// First node index per axis.
    pub lo: [usize; 3],
    /// Last node index per axis.
    pub hi: [usize; 3],
    /// `None` in 2D (the cells themselves); in 3D the face's normal axis and whether it faces
    /// the positive side.
    pub face: Option<(usize, bool)>,
}

/// A cell's (type, mk), `None` where nothing is drawn.
type Cell = Option<(NodeType, u16)>;

/// The (type, mk) runs of a `width` × `height` grid merged into rectangles (see the module
/// comment): `row(v, cells)` fills row `v`'s cells. Returns (type, mk, [u, v] first, [u, v]
/// last), numbered by first row `v`, then by `u`.
fn merge(
    width: usize,
    height: usize,
    mut row: impl FnMut(usize, &mut [Cell]),
) -> Vec<(NodeType, u16, [usize; 2], [usize; 2])> {
    let mut done = Vec::new();
    // The rectangles that reach the previous row.
    let mut open: Vec<(NodeType, u16, [usize; 2], [usize; 2])> = Vec::new();
    let mut cells = vec![None; width];
    for v in 0..height {
        row(v, &mut cells);
        let mut next = Vec::new();
        let mut u = 0;
        while u < width {
            let cell = cells[u];
            let start = u;
            while u + 1 < width && cells[u + 1] == cell {
                u += 1;
            }
            if let Some((kind, mk)) = cell {
                let below = open
                    .iter()
                    .position(|r| (r.0, r.1, r.2[0], r.3[0]) == (kind, mk, start, u));
                match below {
                    Some(i) => {
                        let mut r = open.swap_remove(i);
                        r.3[1] = v;
                        next.push(r);
                    }
                    None => next.push((kind, mk, [start, v], [u, v])),
                }
            }
            u += 1;
        }
        done.append(&mut open);
        open = next;
    }
    done.append(&mut open);
    done.sort_by_key(|r| (r.2[1], r.2[0]));
    done
}

/// The rectangles of the lattice's drawn nodes (see the module comment): the cells in 2D, the
/// faces of each (type, mk) region in 3D.
pub fn rectangles(lat: &Lattice) -> Vec<CellRect> {
    let cell = |idx: usize| -> Cell {
        let t = lat.node_type(idx);
        (t != NodeType::Void).then(|| (t, lat.mk(idx)))
    };
    let d = lat.dims;
    // Linear index strides of x, y and z.
    let stride = [d[1] * d[2], d[2], 1];
    if lat.data2d {
        let rows = merge(d[0], d[2], |z, cells| {
            for (x, c) in cells.iter_mut().enumerate() {
                *c = cell(x * stride[0] + z);
            }
        });
        return rows
            .into_iter()
            .map(|(kind, mk, lo, hi)| CellRect {
                kind,
                mk,
                lo: [lo[0], 0, lo[1]],
                hi: [hi[0], 0, hi[1]],
                face: None,
            })
            .collect();
    }
    let mut out = Vec::new();
    for axis in 0..3 {
        // The face's plane axes: the other two, in x, y, z order.
        let (u, v) = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        for positive in [false, true] {
            for k in 0..d[axis] {
                // Whether the cell beyond the face is in the lattice.
                let inside = if positive { k + 1 < d[axis] } else { k > 0 };
                let faces = merge(d[u], d[v], |b, cells| {
                    let base = k * stride[axis] + b * stride[v];
                    for (a, c) in cells.iter_mut().enumerate() {
                        let idx = base + a * stride[u];
                        let next = if positive {
                            idx + stride[axis]
                        } else {
                            idx.wrapping_sub(stride[axis])
                        };
                        *c = cell(idx).filter(|&here| !inside || cell(next) != Some(here));
                    }
                });
                let node = |a: usize, b: usize| {
                    let mut n = [0; 3];
                    n[axis] = k;
                    n[u] = a;
                    n[v] = b;
                    n
                };
                out.extend(faces.into_iter().map(|(kind, mk, lo, hi)| CellRect {
                    kind,
                    mk,
                    lo: node(lo[0], lo[1]),
                    hi: node(hi[0], hi[1]),
                    face: Some((axis, positive)),
                }));
            }
        }
    }
    out
}

/// One `MkCells` file to write: `<Case>_<name>.vtk`.
#[derive(Debug, Clone, PartialEq)]
pub struct CellsFile {
    /// The name after `<Case>_`: `MkCells`, or `<file>_MkCells` for `cellsout file`.
    pub name: String,
    /// Its rectangles.
    pub rects: Vec<CellRect>,
}

impl CellsFile {
    /// The file `name` of the lattice as it is now, its rectangles limited to the type and mk
    /// `keep` accepts.
    pub fn of(name: String, lat: &Lattice, keep: &dyn Fn(NodeType, u16) -> bool) -> CellsFile {
        let rects = rectangles(lat)
            .into_iter()
            .filter(|r| keep(r.kind, r.mk))
            .collect();
        CellsFile { name, rects }
    }
}

/// The legacy VTK (BINARY, big-endian, as GenCase writes it) of `rects` on the lattice of node
/// (0, 0, 0) at `origin` and spacing `dp`, each cell's global Mk and type code given by `code`.
pub fn vtk_bytes(
    origin: [f64; 3],
    dp: f64,
    rects: &[CellRect],
    code: &dyn Fn(NodeType, u16) -> (u16, u8),
) -> Vec<u8> {
    let n = rects.len();
    let mut out = Vec::with_capacity(128 + 70 * n);
    out.extend_from_slice(b"# vtk DataFile Version 3.0\nvtk output\nBINARY\nDATASET POLYDATA\n");
    out.extend_from_slice(format!("POINTS {} float\n", 4 * n).as_bytes());
    let half = 0.5 * dp;
    for r in rects {
        let lo = |a: usize| origin[a] + r.lo[a] as f64 * dp - half;
        let hi = |a: usize| origin[a] + r.hi[a] as f64 * dp + half;
        let (axis, w, outward) = match r.face {
            // GenCase's order in 2D: (x, z) = lo-lo, lo-hi, hi-hi, hi-lo.
            None => (1, origin[1] + 1e-3 * dp, true),
            Some((axis, positive)) => (axis, if positive { hi(axis) } else { lo(axis) }, positive),
        };
        let (u, v) = match axis {
            0 => (1, 2),
            1 => (0, 2),
            _ => (0, 1),
        };
        // u × v points along +axis except for axis y: wind each face outwards.
        let along = (axis != 1) == outward;
        let mut corners = [
            (lo(u), lo(v)),
            (hi(u), lo(v)),
            (hi(u), hi(v)),
            (lo(u), hi(v)),
        ];
        if !along {
            corners.reverse();
            corners.rotate_right(1);
        }
        for (a, b) in corners {
            let mut p = [0.0; 3];
            p[axis] = w;
            p[u] = a;
            p[v] = b;
            for c in p {
                out.extend_from_slice(&(c as f32).to_be_bytes());
            }
        }
    }
    out.extend_from_slice(format!("\nPOLYGONS {n} {}\n", 5 * n).as_bytes());
    for i in 0..n as u32 {
        for v in [4, 4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3] {
            out.extend_from_slice(&v.to_be_bytes());
        }
    }
    out.extend_from_slice(
        format!("\nCELL_DATA {n}\nSCALARS Mk unsigned_short\nLOOKUP_TABLE default\n").as_bytes(),
    );
    let codes: Vec<(u16, u8)> = rects.iter().map(|r| code(r.kind, r.mk)).collect();
    for (mk, _) in &codes {
        out.extend_from_slice(&mk.to_be_bytes());
    }
    out.push(b'\n');
    let types = crate::io::vtk::Field {
        name: "Type".into(),
        data: crate::io::vtk::FieldData::Uchar(codes.iter().map(|c| c.1).collect()),
    };
    crate::io::vtk::write_field_block(&mut out, &[types], n);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Definition;

    /// In 3D, a box of one mk is its six faces, each wound outwards; a second box of another
    /// mk against it adds its own six (the shared plane twice, once per side).
    #[test]
    fn a_3d_box_is_six_outward_faces() {
        let def = Definition {
            dp: 1.0,
            pointmin: [0.0; 3],
            pointmax: [6.0, 5.0, 5.0],
            pointref: None,
            data2d: false,
            data2dposy: 0.0,
        };
        let mut lat = Lattice::new(&def, 1 << 20).unwrap();
        let fill = |lat: &mut Lattice, x: std::ops::Range<usize>, mk: u16| {
            for i in x {
                for j in 1..3 {
                    for k in 1..4 {
                        let idx = lat.index([i, j, k]);
                        lat.set(idx, NodeType::Bound, mk);
                    }
                }
            }
        };
        fill(&mut lat, 1..3, 0);
        let r = rectangles(&lat);
        assert_eq!(r.len(), 6);
        assert!(r.iter().all(|r| r.mk == 0));
        let top = r.iter().find(|r| r.face == Some((2, true))).unwrap();
        assert_eq!((top.lo, top.hi), ([1, 1, 3], [2, 2, 3]));
        // Each face's Newell normal points out of the box (its centre at 1.5, 1.5, 2).
        let bytes = vtk_bytes([0.0; 3], 1.0, &r, &|_, _| (1, 0));
        let p = bytes
            .windows(16)
            .position(|w| w == b"POINTS 24 float\n")
            .unwrap()
            + 16;
        let f = |k: usize| {
            f32::from_be_bytes(bytes[p + 4 * k..p + 4 * k + 4].try_into().unwrap()) as f64
        };
        for q in 0..6 {
            let c: Vec<[f64; 3]> = (0..4)
                .map(|i| std::array::from_fn(|a| f(12 * q + 3 * i + a)))
                .collect();
            let mut n = [0.0; 3];
            for i in 0..4 {
                let (a, b) = (c[i], c[(i + 1) % 4]);
                n[0] += (a[1] - b[1]) * (a[2] + b[2]);
                n[1] += (a[2] - b[2]) * (a[0] + b[0]);
                n[2] += (a[0] - b[0]) * (a[1] + b[1]);
            }
            let centre: Vec<f64> = (0..3)
                .map(|a| c.iter().map(|p| p[a]).sum::<f64>() / 4.0)
                .collect();
            let out: f64 = (0..3)
                .map(|a| n[a] * (centre[a] - [1.5, 1.5, 2.0][a]))
                .sum();
            assert!(out > 0.0, "face {q} winds inwards: {c:?}");
        }
        fill(&mut lat, 3..4, 1);
        assert_eq!(rectangles(&lat).len(), 12);
    }

    /// A 2D lattice of 6 × 4 nodes with a bound L (mk 0) and a fluid square (mk 1) beside it.
    #[test]
    fn runs_merge_upwards_only_over_the_same_span_type_and_mk() {
        let def = Definition {
            dp: 1.0,
            pointmin: [0.0, 0.0, 0.0],
            pointmax: [6.0, 0.0, 4.0],
            pointref: None,
            data2d: true,
            data2dposy: 0.0,
        };
        let mut lat = Lattice::new(&def, 1 << 20).unwrap();
        let paint = |lat: &mut Lattice, x: usize, z: usize, t, mk| {
            let i = lat.index([x, 0, z]);
            lat.set(i, t, mk);
        };
        for x in 0..6 {
            paint(&mut lat, x, 0, NodeType::Bound, 0);
        }
        for z in 1..4 {
            paint(&mut lat, 0, z, NodeType::Bound, 0);
        }
        for x in 2..4 {
            for z in 1..3 {
                paint(&mut lat, x, z, NodeType::Fluid, 1);
            }
        }
        let r = rectangles(&lat);
        let got: Vec<_> = r
            .iter()
            .map(|r| (r.kind, r.mk, r.lo, r.hi, r.face))
            .collect();
        assert_eq!(
            got,
            [
                (NodeType::Bound, 0, [0, 0, 0], [5, 0, 0], None),
                (NodeType::Bound, 0, [0, 0, 1], [0, 0, 3], None),
                (NodeType::Fluid, 1, [2, 0, 1], [3, 0, 2], None),
            ]
        );
        let bytes = vtk_bytes(lat.origin, lat.dp, &r, &|t, mk| match t {
            NodeType::Fluid => (mk + 1, 3),
            _ => (mk + 3, 0),
        });
        let text = String::from_utf8_lossy(&bytes);
        assert!(text.contains("POINTS 12 float\n") && text.contains("\nPOLYGONS 3 15\n"));
        let mk = bytes
            .windows(21)
            .position(|w| w == b"LOOKUP_TABLE default\n")
            .unwrap()
            + 21;
        assert_eq!(&bytes[mk..mk + 7], &[0, 3, 0, 3, 0, 2, b'\n']);
        assert!(text.ends_with("Type 1 3 unsigned_char\n\u{0}\u{0}\u{3}\n"));
        // The first rectangle's corners: cells of 1 centred on x 0..5, z 0.
        let p = bytes
            .windows(16)
            .position(|w| w == b"POINTS 12 float\n")
            .unwrap()
            + 16;
        let f = |k: usize| f32::from_be_bytes(bytes[p + 4 * k..p + 4 * k + 4].try_into().unwrap());
        assert_eq!([f(0), f(2), f(6), f(8)], [-0.5, -0.5, 5.5, 0.5]);
        // The plane, lifted dp/1000.
        assert_eq!(f(1), 1e-3);
    }
}
