//! GenCase's `MkCells` files (`-save:vtkcells`, written by default, and the `cellsout`
//! command): the lattice's drawn nodes as rectangles of cells, one per block of nodes of one
//! type and mk, for checking a case's geometry in ParaView before any particle is written.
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
//! Only 2D cases are written: GenCase's 3D files hold as few shapes as a 2D one (CaseDambreak:
//! 50 quads for a tank, a column and an obstacle), a layout no corpus file shows.

use crate::case::commands::NodeType;

use super::lattice::Lattice;

/// A rectangle of nodes of one type and mk: node indices `lo..=hi` along x and z (y is the
/// case's plane).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellRect {
    /// The nodes' type.
    pub kind: NodeType,
    /// Their local mk (mkbound or mkfluid).
    pub mk: u16,
    /// First node index along x and z.
    pub lo: [usize; 2],
    /// Last node index along x and z.
    pub hi: [usize; 2],
}

/// The rectangles of the lattice's drawn nodes (see the module comment), or `None` for a 3D
/// lattice.
pub fn rectangles(lat: &Lattice) -> Option<Vec<CellRect>> {
    if !lat.data2d {
        return None;
    }
    let [nx, _, nz] = lat.dims;
    let mut done: Vec<CellRect> = Vec::new();
    // The rectangles that reach the previous row, in x order.
    let mut open: Vec<CellRect> = Vec::new();
    for z in 0..nz {
        let mut next = Vec::new();
        let mut x = 0;
        while x < nx {
            let at = |x: usize| {
                let idx = lat.index([x, 0, z]);
                (lat.node_type(idx), lat.mk(idx))
            };
            let (kind, mk) = at(x);
            let start = x;
            while x + 1 < nx && at(x + 1) == (kind, mk) {
                x += 1;
            }
            if kind != NodeType::Void {
                let below = open.iter().position(|r| {
                    (r.kind, r.mk, r.lo[0], r.hi[0]) == (kind, mk, start, x) && r.hi[1] + 1 == z
                });
                match below {
                    Some(i) => {
                        let mut r = open.swap_remove(i);
                        r.hi[1] = z;
                        next.push(r);
                    }
                    None => next.push(CellRect {
                        kind,
                        mk,
                        lo: [start, z],
                        hi: [x, z],
                    }),
                }
            }
            x += 1;
        }
        done.append(&mut open);
        open = next;
    }
    done.append(&mut open);
    done.sort_by_key(|r| (r.lo[1], r.lo[0]));
    Some(done)
}

/// One `MkCells` file to write: `<Case>_<name>.vtk`.
#[derive(Debug, Clone, PartialEq)]
pub struct CellsFile {
    /// The name after `<Case>_`: `MkCells`, or `<file>_MkCells` for `cellsout file`.
    pub name: String,
    /// Its rectangles, or why it is not written.
    pub rects: Result<Vec<CellRect>, String>,
}

impl CellsFile {
    /// The file `name` of the lattice as it is now, its rectangles limited to the type and mk
    /// `keep` accepts (a 3D lattice gives the reason it is not written).
    pub fn of(name: String, lat: &Lattice, keep: &dyn Fn(NodeType, u16) -> bool) -> CellsFile {
        let rects = rectangles(lat)
            .map(|v| v.into_iter().filter(|r| keep(r.kind, r.mk)).collect())
            .ok_or_else(|| "MkCells files are written for 2D cases only".to_string());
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
    let y = origin[1] + 1e-3 * dp;
    for r in rects {
        let at = |a: usize, i: usize| origin[a] + i as f64 * dp;
        let (x0, x1) = (at(0, r.lo[0]) - half, at(0, r.hi[0]) + half);
        let (z0, z1) = (at(2, r.lo[1]) - half, at(2, r.hi[1]) + half);
        for (x, z) in [(x0, z0), (x0, z1), (x1, z1), (x1, z0)] {
            for c in [x, y, z] {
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
        let r = rectangles(&lat).unwrap();
        let got: Vec<_> = r.iter().map(|r| (r.kind, r.mk, r.lo, r.hi)).collect();
        assert_eq!(
            got,
            [
                (NodeType::Bound, 0, [0, 0], [5, 0]),
                (NodeType::Bound, 0, [0, 1], [0, 3]),
                (NodeType::Fluid, 1, [2, 1], [3, 2]),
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
