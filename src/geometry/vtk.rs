//! Legacy VTK polydata, `ASCII` and `BINARY` (big-endian), as written by DualSPHysics and
//! ParaView: `POINTS` and the `POLYGONS` and `TRIANGLE_STRIPS` cells, in the classic layout
//! (`n size` then `count i0 i1 …` per cell) and the 5.1 layout (`OFFSETS` + `CONNECTIVITY`).
//! As a mesh, `VERTICES` and `LINES` are skipped; [`VtkCells`] keeps every cell with its kind
//! (for `<polyselec>`). Reading stops at `POINT_DATA`/`CELL_DATA`.

use std::path::Path;

use super::{MeshError, TriMesh};

struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
    line: usize,
    binary: bool,
}

impl Reader<'_> {
    /// The next non-empty text line, or `None` at the end.
    fn line(&mut self) -> Option<String> {
        loop {
            if self.pos >= self.data.len() {
                return None;
            }
            let rest = &self.data[self.pos..];
            let len = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
            let s = String::from_utf8_lossy(&rest[..len]).trim().to_string();
            self.pos += (len + 1).min(rest.len());
            self.line += 1;
            if !s.is_empty() {
                return Some(s);
            }
        }
    }

    /// One number of type `ty` (binary: big-endian bytes; ASCII: a token).
    fn number(&mut self, ty: &str) -> Result<f64, String> {
        if !self.binary {
            while let Some(&b) = self.data.get(self.pos) {
                if !b.is_ascii_whitespace() {
                    break;
                }
                if b == b'\n' {
                    self.line += 1;
                }
                self.pos += 1;
            }
            let start = self.pos;
            while self
                .data
                .get(self.pos)
                .is_some_and(|b| !b.is_ascii_whitespace())
            {
                self.pos += 1;
            }
            let tok = String::from_utf8_lossy(&self.data[start..self.pos]);
            if tok.is_empty() {
                return Err("unexpected end of data".into());
            }
            return tok.parse().map_err(|_| format!("bad number {tok:?}"));
        }
        let n = match ty {
            "double" | "long" | "unsigned_long" | "vtktypeint64" | "vtktypeuint64" => 8,
            "float" | "int" | "unsigned_int" => 4,
            "short" | "unsigned_short" => 2,
            "char" | "unsigned_char" | "bit" => 1,
            other => return Err(format!("unsupported data type {other:?}")),
        };
        let b = self
            .data
            .get(self.pos..self.pos + n)
            .ok_or("unexpected end of binary data")?;
        self.pos += n;
        let mut a = [0u8; 8];
        a[..n].copy_from_slice(b);
        Ok(match ty {
            "double" => f64::from_be_bytes(a),
            "float" => f32::from_be_bytes([a[0], a[1], a[2], a[3]]) as f64,
            "int" => i32::from_be_bytes([a[0], a[1], a[2], a[3]]) as f64,
            "unsigned_int" => u32::from_be_bytes([a[0], a[1], a[2], a[3]]) as f64,
            "short" => i16::from_be_bytes([a[0], a[1]]) as f64,
            "unsigned_short" => u16::from_be_bytes([a[0], a[1]]) as f64,
            "char" => a[0] as i8 as f64,
            "unsigned_char" | "bit" => a[0] as f64,
            "vtktypeuint64" | "unsigned_long" => u64::from_be_bytes(a) as f64,
            _ => i64::from_be_bytes(a) as f64,
        })
    }

    /// `n` indices of type `ty`, checked to be non-negative integers.
    fn indices(&mut self, n: usize, ty: &str) -> Result<Vec<u32>, String> {
        let mut out = Vec::with_capacity(n.min(self.data.len()));
        for _ in 0..n {
            let x = self.number(ty)?;
            if !(0.0..u32::MAX as f64).contains(&x) || x.fract() != 0.0 {
                return Err(format!("bad index {x}"));
            }
            out.push(x as u32);
        }
        Ok(out)
    }
}

fn count(word: Option<&&str>) -> Result<usize, String> {
    word.and_then(|w| w.parse::<usize>().ok())
        .ok_or_else(|| "bad or missing count".to_string())
}

/// The kind of a legacy VTK polydata cell (what DualSPHysics' `<polyselec>` selects).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellKind {
    /// A `VERTICES` cell: points.
    Vertices,
    /// A `LINES` cell: a polyline.
    Lines,
    /// A `POLYGONS` cell of three corners.
    Triangle,
    /// A `POLYGONS` cell of four corners.
    Quad,
    /// A `POLYGONS` cell of five corners or more.
    OtherPolygon,
    /// A `TRIANGLE_STRIPS` cell.
    Strip,
}

/// The points of a legacy VTK polydata file and its cells, each with its kind, in file order.
#[derive(Debug, Clone, Default)]
pub struct VtkCells {
    /// Point positions.
    pub points: Vec<[f64; 3]>,
    /// Cells as indices into `points`.
    pub cells: Vec<(CellKind, Vec<u32>)>,
}

impl VtkCells {
    /// The triangles of the surface cells whose kind `keep` accepts (polygons fanned, strips
    /// alternated), over all the points.
    pub fn surface(&self, keep: impl Fn(CellKind) -> bool) -> TriMesh {
        let mut mesh = TriMesh {
            vertices: self.points.clone(),
            triangles: Vec::new(),
        };
        for (kind, c) in self.cells.iter().filter(|(k, _)| keep(*k)) {
            match kind {
                CellKind::Triangle | CellKind::Quad | CellKind::OtherPolygon => {
                    super::fan(c, &mut mesh.triangles)
                }
                CellKind::Strip => strip(c, &mut mesh.triangles),
                CellKind::Vertices | CellKind::Lines => {}
            }
        }
        mesh
    }
}

pub(super) fn parse(bytes: &[u8], path: &Path) -> Result<TriMesh, MeshError> {
    Ok(parse_cells(bytes, path)?.surface(|_| true))
}

/// The points and cells of a legacy VTK polydata file (see the module comment).
pub(super) fn parse_cells(bytes: &[u8], path: &Path) -> Result<VtkCells, MeshError> {
    let mut r = Reader {
        data: bytes,
        pos: 0,
        line: 0,
        binary: false,
    };
    let head = r.line().unwrap_or_default();
    if !head.starts_with("# vtk DataFile") {
        return Err(MeshError::parse(path, Some(1), "not a legacy VTK file"));
    }
    // The title line may be empty, so skip it raw rather than with `line()`.
    let rest = &bytes[r.pos..];
    let len = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
    r.pos += (len + 1).min(rest.len());
    r.line += 1;
    let enc = r.line().unwrap_or_default();
    match enc.to_ascii_uppercase().as_str() {
        "ASCII" => r.binary = false,
        "BINARY" => r.binary = true,
        other => {
            return Err(MeshError::parse(
                path,
                Some(r.line),
                format!("expected ASCII or BINARY, found {other:?}"),
            ))
        }
    }
    let ds = r.line().unwrap_or_default();
    if !ds.to_ascii_uppercase().starts_with("DATASET POLYDATA") {
        return Err(MeshError::parse(
            path,
            Some(r.line),
            format!("only POLYDATA is supported, found {ds:?}"),
        ));
    }
    let mut mesh = VtkCells::default();
    while let Some(l) = r.line() {
        let at = r.line;
        let fail = |m: String| MeshError::parse(path, Some(at), format!("{l:?}: {m}"));
        let w: Vec<&str> = l.split_whitespace().collect();
        match w[0].to_ascii_uppercase().as_str() {
            "POINTS" => {
                let n = count(w.get(1)).map_err(fail)?;
                let ty = w.get(2).copied().unwrap_or("float");
                for _ in 0..n {
                    let mut v = [0.0; 3];
                    for c in &mut v {
                        *c = r.number(ty).map_err(fail)?;
                    }
                    mesh.points.push(v);
                }
            }
            kw @ ("POLYGONS" | "TRIANGLE_STRIPS" | "VERTICES" | "LINES") => {
                let n = count(w.get(1)).map_err(fail)?;
                let size = count(w.get(2)).map_err(fail)?;
                let cells = read_cells(&mut r, n, size).map_err(fail)?;
                for c in cells {
                    let kind = match (kw, c.len()) {
                        ("VERTICES", _) => CellKind::Vertices,
                        ("LINES", _) => CellKind::Lines,
                        ("TRIANGLE_STRIPS", _) => CellKind::Strip,
                        (_, 3) => CellKind::Triangle,
                        (_, 4) => CellKind::Quad,
                        _ => CellKind::OtherPolygon,
                    };
                    mesh.cells.push((kind, c));
                }
            }
            "METADATA" | "FIELD" => {
                // Dataset-level field data before the cells is not produced by DualSPHysics.
                return Err(fail("dataset-level metadata is not supported".into()));
            }
            "POINT_DATA" | "CELL_DATA" => break,
            other => return Err(fail(format!("unexpected keyword {other:?}"))),
        }
    }
    Ok(mesh)
}

/// Cells in either layout: classic (`size` ints: count then indices per cell) or 5.1
/// (`OFFSETS type` with `n` offsets, then `CONNECTIVITY type` with `size` indices).
fn read_cells(r: &mut Reader, n: usize, size: usize) -> Result<Vec<Vec<u32>>, String> {
    let save = (r.pos, r.line);
    let next = r.line();
    if let Some(off) = next.as_deref().filter(|l| l.starts_with("OFFSETS")) {
        let ty = off
            .split_whitespace()
            .nth(1)
            .unwrap_or("vtktypeint64")
            .to_string();
        let offsets = r.indices(n, &ty)?;
        let conn_line = r.line().unwrap_or_default();
        if !conn_line.starts_with("CONNECTIVITY") {
            return Err("OFFSETS without CONNECTIVITY".into());
        }
        let ty = conn_line
            .split_whitespace()
            .nth(1)
            .unwrap_or("vtktypeint64")
            .to_string();
        let conn = r.indices(size, &ty)?;
        return offsets
            .windows(2)
            .map(|w| {
                conn.get(w[0] as usize..w[1] as usize)
                    .map(<[u32]>::to_vec)
                    .ok_or_else(|| "offsets out of range".to_string())
            })
            .collect();
    }
    (r.pos, r.line) = save;
    let flat = r.indices(size, "int")?;
    let mut cells = Vec::with_capacity(n.min(flat.len()));
    let mut k = 0;
    for _ in 0..n {
        let m = *flat.get(k).ok_or("cell list shorter than its count")? as usize;
        let c = flat
            .get(k + 1..k + 1 + m)
            .ok_or("cell list shorter than its count")?;
        cells.push(c.to_vec());
        k += 1 + m;
    }
    Ok(cells)
}

/// Triangles of a strip, alternating so that all keep the orientation of the first.
fn strip(c: &[u32], out: &mut Vec<[u32; 3]>) {
    for i in 0..c.len().saturating_sub(2) {
        if i % 2 == 0 {
            out.push([c[i], c[i + 1], c[i + 2]]);
        } else {
            out.push([c[i + 1], c[i], c[i + 2]]);
        }
    }
}
