//! Writes `shapeout`'s shape files as legacy VTK polydata (ASCII): `POINTS` in double precision
//! (so the surface reads back exactly), one cell per shape (`LINES` for segments, `POLYGONS` for
//! faces), and per cell its unit normal (`NORMALS`), the global Mk of what drew it (`SCALARS
//! Mk int`, as GenCase's shape files colour by) and the index of its primitive in the file
//! (`FIELD` array `ObjId`, GenCase's name). The file of
//! `shapeout file="hdp"` is `<Case>_hdp_Actual.vtk` (`file=""` gives `<Case>__Actual.vtk`,
//! GenCase's double underscore).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::draw::surface::Surface;

/// The path of shape file `name` (e.g. `hdp_Actual`) next to the outputs `base` (`<dir>/<Case>`).
pub fn shape_path(base: &Path, name: &str) -> PathBuf {
    let mut s = base.as_os_str().to_os_string();
    s.push(format!("_{name}.vtk"));
    PathBuf::from(s)
}

/// The VTK text of `surfaces`, their vertices concatenated: segments (two-point shapes) as
/// `LINES`, then the faces as `POLYGONS` (VTK's cell order), with a zero normal for the
/// segments; `global_mk` gives each surface's Mk.
pub fn vtk_bytes(
    surfaces: &[Surface],
    title: &str,
    global_mk: &dyn Fn(&Surface) -> u32,
) -> Vec<u8> {
    let npoints: usize = surfaces.iter().map(|s| s.vertices.len()).sum();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET POLYDATA"
    );
    let _ = writeln!(out, "POINTS {npoints} double");
    for v in surfaces.iter().flat_map(|s| &s.vertices) {
        let _ = writeln!(out, "{} {} {}", v[0], v[1], v[2]);
    }
    // (keyword, fewest and most points of its cells)
    let sections = [("LINES", 2, 2), ("POLYGONS", 3, usize::MAX)];
    let mut cell_data = Vec::new();
    for (keyword, fewest, most) in sections {
        let cells: Vec<(usize, usize, &Surface, usize)> = surfaces
            .iter()
            .enumerate()
            .scan(0usize, |first, (obj, s)| {
                let here = *first;
                *first += s.vertices.len();
                Some((here, obj, s))
            })
            .flat_map(|(first, obj, s)| (0..s.polygons.len()).map(move |i| (first, obj, s, i)))
            .filter(|(_, _, s, i)| (fewest..=most).contains(&s.polygons[*i].len()))
            .collect();
        if cells.is_empty() {
            continue;
        }
        let size: usize = cells
            .iter()
            .map(|(_, _, s, i)| s.polygons[*i].len() + 1)
            .sum();
        let _ = writeln!(out, "{keyword} {} {size}", cells.len());
        for (first, obj, s, i) in cells {
            let p = &s.polygons[i];
            out.push_str(&p.len().to_string());
            for &v in p {
                let _ = write!(out, " {}", first + v as usize);
            }
            out.push('\n');
            let normal = if p.len() >= 3 { s.normal(i) } else { [0.0; 3] };
            cell_data.push((normal, global_mk(s), obj));
        }
    }
    let _ = writeln!(out, "CELL_DATA {}\nNORMALS Normals double", cell_data.len());
    for (n, _, _) in &cell_data {
        let _ = writeln!(out, "{} {} {}", n[0], n[1], n[2]);
    }
    let _ = writeln!(out, "SCALARS Mk int 1\nLOOKUP_TABLE default");
    for (_, mk, _) in &cell_data {
        let _ = writeln!(out, "{mk}");
    }
    let _ = writeln!(out, "FIELD FieldData 1\nObjId 1 {} int", cell_data.len());
    for (_, _, obj) in &cell_data {
        let _ = writeln!(out, "{obj}");
    }
    out.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::commands::NodeType;

    fn surface(mk: u32, vertices: Vec<[f64; 3]>, polygons: Vec<Vec<u32>>) -> Surface {
        Surface {
            kind: NodeType::Bound,
            mk,
            vertices,
            polygons,
        }
    }

    /// The cell data follows the cells' order (the segments first, as `LINES`): each cell's
    /// normal, its surface's global Mk and the surface's index in the file.
    #[test]
    fn cells_carry_their_normal_mk_and_object_in_vtk_order() {
        let tri = surface(
            3,
            vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            vec![vec![0, 1, 2], vec![0, 3]],
        );
        let quad = surface(
            5,
            vec![[0.0; 3], [0.0, 1.0, 0.0], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]],
            vec![vec![0, 1, 2, 3]],
        );
        let text = String::from_utf8(vtk_bytes(&[tri, quad], "t", &|s| s.mk + 10)).unwrap();
        let after = |key: &str| -> Vec<&str> {
            let start = text
                .find(key)
                .unwrap_or_else(|| panic!("no {key} in {text}"));
            text[start..].lines().skip(1).take(3).collect()
        };
        assert!(text.contains("POINTS 8 double\n"), "{text}");
        assert_eq!(after("LINES 1 3"), ["2 0 3", "POLYGONS 2 9", "3 0 1 2"]);
        assert_eq!(after("POLYGONS 2 9")[1], "4 4 5 6 7");
        assert_eq!(after("NORMALS Normals double"), ["0 0 0", "0 0 1", "1 0 0"]);
        let mk = text
            .find("SCALARS Mk int 1\nLOOKUP_TABLE default\n")
            .unwrap();
        let values: Vec<&str> = text[mk..].lines().skip(2).take(3).collect();
        assert_eq!(values, ["13", "13", "15"]);
        let obj = text.find("FIELD FieldData 1\nObjId 1 3 int\n").unwrap();
        let values: Vec<&str> = text[obj..].lines().skip(2).collect();
        assert_eq!(values, ["0", "0", "1"]);
    }
}
