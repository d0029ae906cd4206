//! `drawbathymetry`: a sea bed given as scattered `x y z` points, resampled on a regular grid,
//! extended, made periodic, triangulated and drawn like a mesh file.
//!
//! # Sources
//! GenCase v5.0 rejects the three corpus cases (CaseBathymetry2D, CaseBathymetryOpen,
//! CaseBathymetryWalls), so there are no reference counts. The public material is the element
//! layout of DualSPHysics v5.4's `GenCase_CaseTemplate.xml` (its comments: the points file is
//! "XYZ or VTK"; `savepoints` "saves VTK with final positions for debug"; `savegrid` "saves VTK
//! with final grid cells for debug") and the three corpus cases. The template does not describe
//! the interpolation, the expansions or the periodic ramps, so the rules below marked
//! *choice* are deltasph's, picked to be simple, exact where they can be and safe to fill.
//!
//! # Rules
//! 1. **Points.** The `<zpoints file>` is text, one point per line: three numbers separated by
//!    blanks, tabs, commas or semicolons; empty lines and lines starting with `#` are skipped.
//!    Any other line is an error naming the file and line. A `.vtk` file is read as legacy VTK
//!    polydata: its `POINTS` are the points (cells ignored), as GenCase's template allows.
//! 2. **Transforms** (*choice*): `<move>`, `<rotate angx angy angz>` (degrees; `x y z` is read
//!    when the `ang…` spelling is absent) and `<scale>` compose as the `drawfile…` children do
//!    ([`super::mesh`]: every scale, then every rotation, then every move), so the corpus'
//!    `move, rotate, scale` scales the file's z before moving it.
//! 3. **Selection.** With `<selection>`, only the points whose transformed `x, y` lie in the
//!    rectangle `point..point+size` (edges included) are kept; none left is an error.
//! 4. **Grid** (*choice* for the spacing): `<grid dp>` is required. Over `<initdomain>` (default:
//!    the bounding box of the kept points) each axis of length `L` has `n = ⌈L/dp⌉` intervals of
//!    `L/n` (≤ dp), so the grid covers the domain exactly.
//! 5. **Heights** (*choice*): the height of a grid node is the weighted least-squares plane
//!    through its [`NEIGHBOURS`] nearest points (weights `1/d²`), evaluated at the node: exact for
//!    a planar bed, second-order accurate for a smooth one. A point on the node gives its height.
//!    The value is clamped to the height range of those points, so sparse or nearly collinear
//!    data (the corpus' survey lines) never overshoot; a plane is still exact wherever the node
//!    lies inside the hull of its neighbours. A node outside the bounding box of all the kept
//!    points takes the height of the nearest point of that box (the bed continues flat past the
//!    data). Collinear neighbours fall back to inverse-distance weighting.
//! 6. **Expansions** (*choice*): `<expands>` adds, side by side in the order xmin, xmax, ymin,
//!    ymax (the y sides across the x-extended grid), a band of width `size` whose height goes
//!    linearly from the edge's height (per row or column) to `z` (flat when `z` is absent), then
//!    a band of width `size2` from there to `z2` (flat when `z2` is absent). Band widths are cut
//!    into intervals as in rule 4. The heights are in the frame of the transformed points,
//!    before `<finalmove>`. A negative `size` (the template's `<ymax size="-2"/>`) crops
//!    instead: the node lines closer than |size| to that edge are removed (a `z` with it is an
//!    error), and a `size2` band then grows from the new edge.
//! 7. **Periodic ramps** (*choice*): `<periodicx|periodicy rampwidth flatwidth>` makes the two
//!    ends of the grid along that axis equal: with `zt` the mean of the two end lines' heights,
//!    a node at distance `d` from the nearer end gets `zt + w·(z − zt)`, `w = 0` for
//!    `d ≤ flatwidth` (default 0), rising linearly to 1 over the next `rampwidth`.
//! 8. **Final move.** `<finalmove>` translates the grid; then the program's matrix (`move`,
//!    `rotate`, … before the command) applies, as for mesh files.
//! 9. **Drawing.** Each grid cell is split into two triangles along its `(i, j)–(i+1, j+1)`
//!    diagonal, wound so that their normal points up (+z). The open surface is drawn with the
//!    mesh rule of [`super::mesh`] in the current draw mode and mk (never auto-filled), so in a
//!    2D case it draws the section of the surface by the lattice plane. The triangles are also
//!    recorded as the command's shape for `shapeout`.
//! 10. **Debug files** (*choice* for the names): `savepoints` writes the kept, transformed points
//!     (before `<finalmove>`, as the grid reads them) as `<Case>_Bathymetry<N>_Points.vtk`;
//!     `savegrid` writes the final grid's cells (quads) as `<Case>_Bathymetry<N>_Grid.vtk`,
//!     `N` counting the program's `drawbathymetry` commands from 1.
//! 11. **Given grid** (*choice*): `<grid file>` (XYZ or VTK, as rule 1) lists the grid's nodes
//!     themselves: their distinct x and y values must form a full rectangular grid, each node
//!     once (else an error naming the file). No `<zpoints>` is read and nothing is resampled;
//!     expansions, ramps and `finalmove` apply as above, their bands cut with `<grid dp>` or,
//!     without it, the grid's smallest spacing.

use std::fmt::Write as _;
use std::path::Path;

use crate::case::commands::{
    BathyGrid, Bathymetry, Expand, FileTransform, Periodic, Rect2, Side, Xyz, ZPoints,
};
use crate::geometry::{self, TriMesh};

use super::matrix::Affine;

/// How many nearest points the height of a grid node is fitted to (rule 5).
pub const NEIGHBOURS: usize = 8;

/// Why a bathymetry cannot be built.
#[derive(Debug, Clone, PartialEq)]
pub enum BathyError {
    /// Bad input (a file, a line, an empty selection, a missing attribute).
    Invalid(String),
}

/// A regular grid of heights: `z[j·nx + i]` is the height at `(xs[i], ys[j])`.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Node coordinates along x, increasing.
    pub xs: Vec<f64>,
    /// Node coordinates along y, increasing.
    pub ys: Vec<f64>,
    /// Heights, row by row (y outer, x inner).
    pub z: Vec<f64>,
}

/// A built bathymetry: the points it was resampled from and the final grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Built {
    /// The kept, transformed points (rules 1–3).
    pub points: Vec<Xyz>,
    /// The grid after expansions, ramps and the final move (rules 4–8, without the matrix).
    pub grid: Grid,
}

/// A debug file to write next to the outputs: `<Case>_<name>.vtk`.
#[derive(Debug, Clone, PartialEq)]
pub struct DebugFile {
    /// The name after `<Case>_`, without the extension.
    pub name: String,
    /// The file's bytes.
    pub bytes: Vec<u8>,
}

impl Grid {
    /// The height at node `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.z[j * self.xs.len() + i]
    }

    /// The same grid with x and y swapped.
    fn transposed(&self) -> Grid {
        let (nx, ny) = (self.xs.len(), self.ys.len());
        let mut z = Vec::with_capacity(self.z.len());
        for i in 0..nx {
            z.extend((0..ny).map(|j| self.at(i, j)));
        }
        Grid {
            xs: self.ys.clone(),
            ys: self.xs.clone(),
            z,
        }
    }

    /// The triangulated surface (rule 9), every vertex mapped by `matrix`.
    pub fn mesh(&self, matrix: &Affine) -> TriMesh {
        let nx = self.xs.len();
        let vertices = (0..self.z.len())
            .map(|n| matrix.apply([self.xs[n % nx], self.ys[n / nx], self.z[n]]))
            .collect();
        let mut triangles = Vec::new();
        for j in 0..self.ys.len().saturating_sub(1) {
            for i in 0..nx.saturating_sub(1) {
                let v = |di: usize, dj: usize| ((j + dj) * nx + i + di) as u32;
                triangles.push([v(0, 0), v(1, 0), v(1, 1)]);
                triangles.push([v(0, 0), v(1, 1), v(0, 1)]);
            }
        }
        let mut mesh = TriMesh {
            vertices,
            triangles,
        };
        if matrix_flips(matrix) {
            mesh.flip();
        }
        mesh
    }

    /// The legacy VTK (ASCII polydata) of the grid's cells, one quad each (rule 10).
    pub fn vtk(&self) -> Vec<u8> {
        let nx = self.xs.len();
        let (cx, cy) = (nx.saturating_sub(1), self.ys.len().saturating_sub(1));
        let mut out = vtk_header("deltasph drawbathymetry grid", self.z.len());
        for n in 0..self.z.len() {
            let _ = writeln!(out, "{} {} {}", self.xs[n % nx], self.ys[n / nx], self.z[n]);
        }
        let _ = writeln!(out, "POLYGONS {} {}", cx * cy, cx * cy * 5);
        for j in 0..cy {
            for i in 0..cx {
                let v = |di: usize, dj: usize| (j + dj) * nx + i + di;
                let (a, b, c, d) = (v(0, 0), v(1, 0), v(1, 1), v(0, 1));
                let _ = writeln!(out, "4 {a} {b} {c} {d}");
            }
        }
        out.into_bytes()
    }
}

/// Whether `matrix` mirrors (negative determinant), so triangles must be flipped to keep +z up.
pub(super) fn matrix_flips(m: &Affine) -> bool {
    let l = &m.0;
    let det = l[0][0] * (l[1][1] * l[2][2] - l[1][2] * l[2][1])
        - l[0][1] * (l[1][0] * l[2][2] - l[1][2] * l[2][0])
        + l[0][2] * (l[1][0] * l[2][1] - l[1][1] * l[2][0]);
    det < 0.0
}

fn vtk_header(title: &str, npoints: usize) -> String {
    format!(
        "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET POLYDATA\nPOINTS {npoints} double\n"
    )
}

/// The legacy VTK (ASCII polydata) of `points`, one vertex cell each (rule 10).
pub fn points_vtk(points: &[Xyz]) -> Vec<u8> {
    let mut out = vtk_header("deltasph drawbathymetry points", points.len());
    for p in points {
        let _ = writeln!(out, "{} {} {}", p[0], p[1], p[2]);
    }
    let _ = writeln!(out, "VERTICES {} {}", points.len(), points.len() * 2);
    for i in 0..points.len() {
        let _ = writeln!(out, "1 {i}");
    }
    out.into_bytes()
}

/// Builds the bathymetry of `b` (rules 1–8).
pub fn build(b: &Bathymetry) -> Result<Built, BathyError> {
    let grid_def = b.grid.clone().unwrap_or_default();
    let (points, mut grid, dp) = if let Some(file) = &grid_def.file {
        if b.zpoints.is_some() || grid_def.initdomain.is_some() {
            return Err(BathyError::Invalid(
                "<grid file> gives the grid itself: it takes no <zpoints> and no <initdomain>"
                    .into(),
            ));
        }
        let points = read_points(file)?;
        let grid = given_grid(file, &points)?;
        let spacing = |v: &[f64]| {
            v.windows(2)
                .map(|w| w[1] - w[0])
                .fold(f64::INFINITY, f64::min)
        };
        let dp = grid_def
            .dp
            .filter(|d| *d > 0.0)
            .unwrap_or(spacing(&grid.xs).min(spacing(&grid.ys)));
        (points, grid, dp)
    } else {
        let Some(zp) = &b.zpoints else {
            return Err(BathyError::Invalid(
                "<zpoints file> or <grid file> is required".into(),
            ));
        };
        let points = load_points(zp)?;
        let dp = grid_def.dp.filter(|d| *d > 0.0).ok_or_else(|| {
            BathyError::Invalid("<grid dp> is required and must be positive".into())
        })?;
        let grid = resample(&points, &grid_def, dp);
        (points, grid, dp)
    };
    for e in &grid_def.expands {
        expand(&mut grid, e, dp)?;
    }
    if let Some(p) = &grid_def.periodicx {
        grid = periodic(&grid, p);
    }
    if let Some(p) = &grid_def.periodicy {
        grid = periodic(&grid.transposed(), p).transposed();
    }
    if let Some(m) = grid_def.finalmove {
        grid.xs.iter_mut().for_each(|x| *x += m[0]);
        grid.ys.iter_mut().for_each(|y| *y += m[1]);
        grid.z.iter_mut().for_each(|z| *z += m[2]);
    }
    Ok(Built { points, grid })
}

/// The points of an XYZ text or (by its `.vtk` extension) a legacy VTK file (rule 1).
fn read_points(file: &Path) -> Result<Vec<Xyz>, BathyError> {
    if file
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("vtk"))
    {
        return crate::geometry::read_vtk_points(file)
            .map_err(|e| BathyError::Invalid(e.to_string()));
    }
    let text = std::fs::read_to_string(file)
        .map_err(|e| BathyError::Invalid(format!("{}: {e}", file.display())))?;
    parse_xyz(file, &text)
}

/// The grid a `<grid file>` gives node by node (rule 11): its points' distinct x and y values
/// (within 1e-9 of the extent) must form a full rectangular grid, each node given once.
fn given_grid(file: &Path, points: &[Xyz]) -> Result<Grid, BathyError> {
    let fail = |m: String| BathyError::Invalid(format!("{}: <grid file>: {m}", file.display()));
    if points.is_empty() {
        return Err(fail("no point".into()));
    }
    let distinct = |a: usize| -> Vec<f64> {
        let mut v: Vec<f64> = points.iter().map(|p| p[a]).collect();
        v.sort_by(f64::total_cmp);
        let tol = 1e-9 * (v[v.len() - 1] - v[0]).abs().max(1.0);
        v.dedup_by(|b, a| (*b - *a).abs() <= tol);
        v
    };
    let (xs, ys) = (distinct(0), distinct(1));
    if xs.len() < 2 || ys.len() < 2 || xs.len() * ys.len() != points.len() {
        return Err(fail(format!(
            "{} points do not form a regular grid ({} distinct x by {} distinct y)",
            points.len(),
            xs.len(),
            ys.len()
        )));
    }
    let index = |v: &[f64], x: f64| {
        let i = v.partition_point(|&a| a < x);
        [i.saturating_sub(1), i.min(v.len() - 1)]
            .into_iter()
            .min_by(|&a, &b| (v[a] - x).abs().total_cmp(&(v[b] - x).abs()))
            .unwrap_or(0)
    };
    let mut z = vec![f64::NAN; points.len()];
    for p in points {
        let k = index(&ys, p[1]) * xs.len() + index(&xs, p[0]);
        if !z[k].is_nan() {
            return Err(fail(format!(
                "the node ({}, {}) is given twice",
                p[0], p[1]
            )));
        }
        z[k] = p[2];
    }
    Ok(Grid { xs, ys, z })
}

/// Reads, transforms and selects the points of `zp` (rules 1–3).
fn load_points(zp: &ZPoints) -> Result<Vec<Xyz>, BathyError> {
    let mut points = read_points(&zp.file)?;
    transform_points(&mut points, &zp.transforms);
    if let Some(r) = &zp.selection {
        points.retain(|p| inside(r, p));
    }
    if points.is_empty() {
        return Err(BathyError::Invalid(format!(
            "{}: no point left{}",
            zp.file.display(),
            if zp.selection.is_some() {
                " inside <selection>"
            } else {
                ""
            }
        )));
    }
    Ok(points)
}

/// Whether the `x, y` of `p` lie in `r` (edges included).
fn inside(r: &Rect2, p: &Xyz) -> bool {
    (0..2).all(|a| {
        let (lo, hi) = (r.point[a], r.point[a] + r.size[a]);
        p[a] >= lo.min(hi) && p[a] <= lo.max(hi)
    })
}

/// The points of an XYZ text (rule 1); `file` names it in errors.
pub fn parse_xyz(file: &Path, text: &str) -> Result<Vec<Xyz>, BathyError> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
            .filter(|f| !f.is_empty())
            .collect();
        let nums: Vec<f64> = fields.iter().filter_map(|f| f.parse().ok()).collect();
        if fields.len() != 3 || nums.len() != 3 || nums.iter().any(|v| !v.is_finite()) {
            return Err(BathyError::Invalid(format!(
                "{}:{}: expected three numbers 'x y z', found '{line}'",
                file.display(),
                n + 1
            )));
        }
        out.push([nums[0], nums[1], nums[2]]);
    }
    Ok(out)
}

/// `n = ⌈len/dp⌉` (at least 1) intervals of `len/n` (rule 4).
fn intervals(len: f64, dp: f64) -> usize {
    ((len / dp - 1e-9).ceil() as usize).max(1)
}

/// The node coordinates of `lo..lo+len` at spacing ≤ dp (rule 4).
fn axis_nodes(lo: f64, len: f64, dp: f64) -> Vec<f64> {
    if len <= 0.0 {
        return vec![lo];
    }
    let n = intervals(len, dp);
    (0..=n).map(|k| lo + len * k as f64 / n as f64).collect()
}

/// The grid over `<initdomain>` (or the points' box) with heights from `points` (rules 4, 5).
fn resample(points: &[Xyz], g: &BathyGrid, dp: f64) -> Grid {
    let domain = g.initdomain.unwrap_or_else(|| {
        let lo: [f64; 2] =
            std::array::from_fn(|a| points.iter().map(|p| p[a]).fold(f64::INFINITY, f64::min));
        let hi: [f64; 2] = std::array::from_fn(|a| {
            points
                .iter()
                .map(|p| p[a])
                .fold(f64::NEG_INFINITY, f64::max)
        });
        Rect2 {
            point: lo,
            size: [hi[0] - lo[0], hi[1] - lo[1]],
        }
    });
    let xs = axis_nodes(domain.point[0], domain.size[0], dp);
    let ys = axis_nodes(domain.point[1], domain.size[1], dp);
    let index = PointIndex::new(points);
    let mut z = Vec::with_capacity(xs.len() * ys.len());
    for &y in &ys {
        z.extend(xs.iter().map(|&x| index.height(x, y)));
    }
    Grid { xs, ys, z }
}

/// Applies one `<expands>` side (rule 6): the `size`/`z` band, then the `size2`/`z2` band.
fn expand(grid: &mut Grid, e: &Expand, dp: f64) -> Result<(), BathyError> {
    let bands = [(Some(e.size), e.z), (e.size2, e.z2)];
    for (size, z) in bands {
        let Some(size) = size else { continue };
        if size < 0.0 {
            if z.is_some() {
                return Err(BathyError::Invalid(format!(
                    "<expands> {:?} size=\"{size}\": a negative size crops the grid and takes no z",
                    e.side
                )));
            }
            crop(grid, e.side, -size)?;
        } else if size > 0.0 {
            band(grid, e.side, size, z, dp);
        }
    }
    Ok(())
}

/// The grid with `side`'s axis as x (transposed for the y sides), whether it was transposed,
/// and whether `side` is the high end of its axis.
fn side_frame(grid: &Grid, side: Side) -> (Grid, bool, bool) {
    let along_y = matches!(side, Side::YMin | Side::YMax);
    let at_max = matches!(side, Side::XMax | Side::YMax);
    let g = if along_y {
        grid.transposed()
    } else {
        grid.clone()
    };
    (g, along_y, at_max)
}

/// Removes the node lines of `side` closer than `size` to its edge (rule 6's negative sizes),
/// keeping at least two lines.
fn crop(grid: &mut Grid, side: Side, size: f64) -> Result<(), BathyError> {
    let (mut g, along_y, at_max) = side_frame(grid, side);
    let nx = g.xs.len();
    let tol = 1e-9 * size.max(1.0);
    let keep: Vec<bool> = if at_max {
        let limit = g.xs[nx - 1] - size;
        g.xs.iter().map(|&x| x <= limit + tol).collect()
    } else {
        let limit = g.xs[0] + size;
        g.xs.iter().map(|&x| x >= limit - tol).collect()
    };
    if keep.iter().filter(|&&k| k).count() < 2 {
        return Err(BathyError::Invalid(format!(
            "<expands> {side:?} size=\"-{size}\": the crop leaves fewer than two node lines"
        )));
    }
    g.xs =
        g.xs.iter()
            .zip(&keep)
            .filter(|p| *p.1)
            .map(|p| *p.0)
            .collect();
    g.z =
        g.z.chunks(nx)
            .flat_map(|row| row.iter().zip(&keep).filter(|p| *p.1).map(|p| *p.0))
            .collect();
    *grid = if along_y { g.transposed() } else { g };
    Ok(())
}

/// Adds a band of width `size` on `side`, heights going linearly from the edge to `target`.
fn band(grid: &mut Grid, side: Side, size: f64, target: Option<f64>, dp: f64) {
    let (mut g, along_y, at_max) = side_frame(grid, side);
    let nx = g.xs.len();
    let n = intervals(size, dp);
    let edge = if at_max { nx - 1 } else { 0 };
    let sign = if at_max { 1.0 } else { -1.0 };
    let frac = |k: usize| k as f64 / n as f64;
    let x_edge = g.xs[edge];
    let new_x = (1..=n).map(|k| x_edge + sign * size * frac(k));
    let mut z = Vec::with_capacity((nx + n) * g.ys.len());
    for row in g.z.chunks(nx) {
        let ze = row[edge];
        let zt = target.unwrap_or(ze);
        let ext = (1..=n).map(|k| ze + (zt - ze) * frac(k));
        if at_max {
            z.extend_from_slice(row);
            z.extend(ext);
        } else {
            z.extend(ext.rev());
            z.extend_from_slice(row);
        }
    }
    if at_max {
        g.xs.extend(new_x);
    } else {
        let mut xs: Vec<f64> = new_x.rev().collect();
        xs.extend_from_slice(&g.xs);
        g.xs = xs;
    }
    g.z = z;
    *grid = if along_y { g.transposed() } else { g };
}

/// The grid with its two x ends made equal (rule 7).
fn periodic(grid: &Grid, p: &Periodic) -> Grid {
    let nx = grid.xs.len();
    let (x0, x1) = (grid.xs[0], grid.xs[nx - 1]);
    let flat = p.flatwidth.unwrap_or(0.0).max(0.0);
    let ramp = p.rampwidth.max(0.0);
    let weight = |x: f64| {
        let d = (x - x0).min(x1 - x);
        if d <= flat {
            0.0
        } else if ramp > 0.0 && d < flat + ramp {
            (d - flat) / ramp
        } else {
            1.0
        }
    };
    let mut out = grid.clone();
    for (row_out, row) in out.z.chunks_mut(nx).zip(grid.z.chunks(nx)) {
        let zt = 0.5 * (row[0] + row[nx - 1]);
        for (i, v) in row_out.iter_mut().enumerate() {
            *v = zt + weight(grid.xs[i]) * (row[i] - zt);
        }
    }
    out
}

/// The most buckets of a [`PointIndex`] along one axis.
const MAX_BUCKETS: usize = 4096;

/// The points bucketed on a square grid, for nearest-point queries.
struct PointIndex<'a> {
    points: &'a [Xyz],
    lo: [f64; 2],
    hi: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    buckets: Vec<Vec<u32>>,
}

impl<'a> PointIndex<'a> {
    /// Buckets of about four points each over the points' bounding box.
    fn new(points: &'a [Xyz]) -> PointIndex<'a> {
        let lo: [f64; 2] =
            std::array::from_fn(|a| points.iter().map(|p| p[a]).fold(f64::INFINITY, f64::min));
        let hi: [f64; 2] = std::array::from_fn(|a| {
            points
                .iter()
                .map(|p| p[a])
                .fold(f64::NEG_INFINITY, f64::max)
        });
        let area = ((hi[0] - lo[0]) * (hi[1] - lo[1])).max(0.0);
        let span = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let cell = (4.0 * area / points.len() as f64).sqrt();
        let cell = if cell > 0.0 {
            cell
        } else {
            span.max(1.0) / points.len() as f64
        };
        // At most MAX_BUCKETS buckets per axis.
        let cell = cell.max(span / MAX_BUCKETS as f64);
        let dims: [usize; 2] =
            std::array::from_fn(|a| (((hi[a] - lo[a]) / cell) as usize + 1).min(MAX_BUCKETS));
        let mut buckets = vec![Vec::new(); dims[0] * dims[1]];
        let mut index = PointIndex {
            points,
            lo,
            hi,
            cell,
            dims,
            buckets: Vec::new(),
        };
        for (n, p) in points.iter().enumerate() {
            let [i, j] = index.bucket(p[0], p[1]);
            buckets[j * dims[0] + i].push(n as u32);
        }
        index.buckets = buckets;
        index
    }

    /// The bucket of `(x, y)`, clamped to the grid.
    fn bucket(&self, x: f64, y: f64) -> [usize; 2] {
        let c = [x, y];
        std::array::from_fn(|a| {
            let g = ((c[a] - self.lo[a]) / self.cell).floor();
            (g.max(0.0) as usize).min(self.dims[a] - 1)
        })
    }

    /// The (squared distance, index) of the [`NEIGHBOURS`] points nearest to `(x, y)`, nearest
    /// first (fewer when there are fewer points).
    fn nearest(&self, x: f64, y: f64) -> Vec<(f64, u32)> {
        let k = NEIGHBOURS.min(self.points.len());
        let [ci, cj] = self.bucket(x, y);
        let mut found: Vec<(f64, u32)> = Vec::new();
        for r in 0.. {
            for (i, j) in ring(ci, cj, r, self.dims) {
                for &n in &self.buckets[j * self.dims[0] + i] {
                    let p = self.points[n as usize];
                    found.push(((p[0] - x).powi(2) + (p[1] - y).powi(2), n));
                }
            }
            let covered = r >= self.dims[0].max(self.dims[1]);
            if found.len() >= k {
                found.sort_by(|a, b| a.0.total_cmp(&b.0));
                // Points beyond ring r are at least (r·cell) away from the query's bucket edge.
                let reach = r as f64 * self.cell;
                if covered || found[k - 1].0 <= reach * reach {
                    found.truncate(k);
                    return found;
                }
            } else if covered {
                found.sort_by(|a, b| a.0.total_cmp(&b.0));
                return found;
            }
        }
        unreachable!("the rings cover the grid")
    }

    /// The height at `(x, y)` (rule 5), evaluated at the nearest point of the points' box.
    fn height(&self, x: f64, y: f64) -> f64 {
        let (x, y) = (
            x.clamp(self.lo[0], self.hi[0]),
            y.clamp(self.lo[1], self.hi[1]),
        );
        let near = self.nearest(x, y);
        let pts: Vec<Xyz> = near.iter().map(|&(_, n)| self.points[n as usize]).collect();
        if near[0].0 == 0.0 {
            return pts[0][2];
        }
        let fit = plane_fit(&pts, &near, x, y).unwrap_or_else(|| idw(&pts, &near));
        let lo = pts.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
        let hi = pts.iter().map(|p| p[2]).fold(f64::NEG_INFINITY, f64::max);
        fit.clamp(lo, hi)
    }
}

/// The buckets at Chebyshev distance exactly `r` from `(ci, cj)`, inside `dims`.
fn ring(ci: usize, cj: usize, r: usize, dims: [usize; 2]) -> Vec<(usize, usize)> {
    let (ci, cj, r) = (ci as i64, cj as i64, r as i64);
    let mut out = Vec::new();
    for j in cj - r..=cj + r {
        for i in ci - r..=ci + r {
            let on_ring = (i - ci).abs() == r || (j - cj).abs() == r;
            let inside = i >= 0 && j >= 0 && i < dims[0] as i64 && j < dims[1] as i64;
            if on_ring && inside {
                out.push((i as usize, j as usize));
            }
        }
    }
    out
}

/// The weighted least-squares plane through `pts` (weights `1/d²`) at `(x, y)`, or `None` when
/// the points are (nearly) collinear.
fn plane_fit(pts: &[Xyz], near: &[(f64, u32)], x: f64, y: f64) -> Option<f64> {
    // Unknowns (c, a, b) of z = c + a·(px − x) + b·(py − y); the value at the node is c.
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for (p, &(d2, _)) in pts.iter().zip(near) {
        let w = 1.0 / d2;
        let v = [1.0, p[0] - x, p[1] - y];
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += w * v[a] * v[b];
            }
            r[a] += w * v[a] * p[2];
        }
    }
    let det = det3(&m);
    let scale = m[0][0] * m[1][1] * m[2][2];
    if !det.is_finite() || det.abs() <= 1e-10 * scale.abs() {
        return None;
    }
    // Cramer's rule for the first unknown.
    let mut m0 = m;
    for a in 0..3 {
        m0[a][0] = r[a];
    }
    Some(det3(&m0) / det)
}

fn det3(m: &[[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// Inverse-distance-weighted height (weights `1/d²`).
fn idw(pts: &[Xyz], near: &[(f64, u32)]) -> f64 {
    let (num, den) = pts
        .iter()
        .zip(near)
        .fold((0.0, 0.0), |(n, d), (p, &(d2, _))| {
            (n + p[2] / d2, d + 1.0 / d2)
        });
    num / den
}

/// The transform children of `<zpoints>` as the `drawfile…` commands apply them (rule 2).
fn transform_points(points: &mut [Xyz], transforms: &[FileTransform]) {
    let mut mesh = TriMesh {
        vertices: points.to_vec(),
        triangles: Vec::new(),
    };
    geometry::apply_transforms(&mut mesh, &super::mesh::gencase_order(transforms));
    points.copy_from_slice(&mesh.vertices);
}
