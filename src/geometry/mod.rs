//! Geometry: triangle meshes from CAD and Blender files, their diagnostics and inside tests.
//!
//! - [`read_mesh`] reads STL (ASCII and binary), OBJ, PLY and legacy VTK polydata into a
//!   [`TriMesh`]; [`import_mesh`] adds the unit scale and up-axis of a [`MeshImport`].
//! - [`apply_transforms`] applies the `<drawmove>`/`<drawrotate>`/`<drawscale>`/`<drawcenter>`
//!   children of a `drawfile…` command the way GenCase composes them.
//! - [`MeshReport`] diagnoses a mesh; [`weld_vertices`], [`drop_degenerate_faces`] and
//!   [`orient_consistently`] repair it; [`check_units`] flags a mesh in the wrong unit.
//! - [`InsideTest`] classifies points as inside or outside a mesh, closed or not.
//! - [`closest_point_on_triangle`] and [`triangle_aabb_overlap`] are the primitives the lattice
//!   code uses near the surface.
//! - [`wall_normals`] gives mDBC boundary normals to analytic planes, spheres and cylinders.

mod diagnose;
mod inside;
mod obj;
mod ply;
mod primitives;
mod stl;
mod transform;
mod vtk;
pub mod wall_normals;

use std::fmt;
use std::path::{Path, PathBuf};

pub use crate::case::commands::MeshFormat;
pub use diagnose::{
    check_units, drop_degenerate_faces, orient_consistently, weld_vertices, MeshReport,
    UnitsWarning,
};
pub use inside::{InsideMethod, InsideTest};
pub use primitives::{closest_point_on_triangle, triangle_aabb_overlap};
pub use transform::{apply_transforms, import_mesh, MeshImport, UpAxis};
pub use vtk::{CellKind, VtkCells};

/// A point or vector `[x, y, z]`.
pub type Xyz = [f64; 3];

/// An indexed triangle mesh: vertex positions and triangles of vertex indices.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<Xyz>,
    /// Triangles as indices into `vertices`, counter-clockwise seen from outside when the mesh
    /// is oriented.
    pub triangles: Vec<[u32; 3]>,
}

/// An axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: Xyz,
    /// Upper corner.
    pub max: Xyz,
}

impl Aabb {
    /// The extent `max − min`.
    pub fn size(&self) -> Xyz {
        [
            self.max[0] - self.min[0],
            self.max[1] - self.min[1],
            self.max[2] - self.min[2],
        ]
    }

    /// Extends the box to contain `p`.
    pub fn grow(&mut self, p: Xyz) {
        for (k, c) in p.into_iter().enumerate() {
            self.min[k] = self.min[k].min(c);
            self.max[k] = self.max[k].max(c);
        }
    }

    /// The centre of the box.
    pub fn center(&self) -> Xyz {
        [
            0.5 * (self.min[0] + self.max[0]),
            0.5 * (self.min[1] + self.max[1]),
            0.5 * (self.min[2] + self.max[2]),
        ]
    }
}

impl TriMesh {
    /// The bounding box of the vertices used by triangles (`None` when there is no triangle).
    pub fn bbox(&self) -> Option<Aabb> {
        let mut it = self.triangles.iter().flatten();
        let first = self.vertices[*it.next()? as usize];
        let mut b = Aabb {
            min: first,
            max: first,
        };
        for &i in it {
            b.grow(self.vertices[i as usize]);
        }
        Some(b)
    }

    /// The signed volume enclosed by the triangles (divergence theorem): positive for a closed
    /// mesh whose triangles are counter-clockwise seen from outside, negative when flipped.
    pub fn signed_volume(&self) -> f64 {
        // Relative to a point near the mesh to limit cancellation far from the origin.
        let o = self.bbox().map_or([0.0; 3], |b| b.center());
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = self.corners(t).map(|p| sub(p, o));
                dot(a, cross(b, c)) / 6.0
            })
            .sum()
    }

    /// The three corner positions of a triangle.
    pub fn corners(&self, t: &[u32; 3]) -> [Xyz; 3] {
        t.map(|i| self.vertices[i as usize])
    }

    /// Appends `other`, offsetting its indices.
    pub fn append(&mut self, other: &TriMesh) {
        let off = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + off)));
    }

    /// Reverses the orientation of every triangle.
    pub fn flip(&mut self) {
        for t in &mut self.triangles {
            t.swap(1, 2);
        }
    }
}

/// Why a mesh file could not be read.
#[derive(Debug)]
pub enum MeshError {
    /// The file could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The content is malformed or unsupported.
    Parse {
        /// The file.
        path: PathBuf,
        /// The 1-based line for text formats (and text headers), when known.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
}

impl MeshError {
    /// A parse error at `line` (when known) of `path`.
    pub(crate) fn parse(path: &Path, line: Option<usize>, message: impl Into<String>) -> Self {
        MeshError::Parse {
            path: path.to_path_buf(),
            line,
            message: message.into(),
        }
    }
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            MeshError::Parse {
                path,
                line: Some(l),
                message,
            } => write!(f, "{}:{l}: {message}", path.display()),
            MeshError::Parse {
                path,
                line: None,
                message,
            } => write!(f, "{}: {message}", path.display()),
        }
    }
}

impl std::error::Error for MeshError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            MeshError::Io { source, .. } => Some(source),
            MeshError::Parse { .. } => None,
        }
    }
}

/// Reads a mesh file of the given format. Polygons are fan-triangulated; points, lines and
/// other non-surface cells are skipped. Never panics on corrupt input.
pub fn read_mesh(path: &Path, format: MeshFormat) -> Result<TriMesh, MeshError> {
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_mesh(&bytes, format, path)
}

/// Parses the bytes of a mesh file (`path` only names it in errors).
pub fn parse_mesh(bytes: &[u8], format: MeshFormat, path: &Path) -> Result<TriMesh, MeshError> {
    let mesh = match format {
        MeshFormat::Stl => stl::parse(bytes, path)?,
        MeshFormat::Obj => obj::parse(bytes, path)?,
        MeshFormat::Ply => ply::parse(bytes, path)?,
        MeshFormat::Vtk => vtk::parse(bytes, path)?,
    };
    validate(&mesh, path)?;
    Ok(mesh)
}

/// The points of a legacy VTK polydata file (its `POINTS`; cells are read and ignored): a
/// point cloud such as a bathymetry survey. A non-finite coordinate is an error naming the point.
pub fn read_vtk_points(path: &Path) -> Result<Vec<Xyz>, MeshError> {
    Ok(read_vtk_cells(path)?.points)
}

/// The points and the cells (with their kinds) of a legacy VTK polydata file; a non-finite
/// coordinate or a cell naming a missing point is an error.
pub fn read_vtk_cells(path: &Path) -> Result<VtkCells, MeshError> {
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let cells = vtk::parse_cells(&bytes, path)?;
    check_finite(&cells.points, path, "point")?;
    let n = cells.points.len();
    if let Some((k, _)) = cells
        .cells
        .iter()
        .enumerate()
        .find(|(_, (_, c))| c.iter().any(|&i| i as usize >= n))
    {
        return Err(MeshError::parse(
            path,
            None,
            format!("cell {k} refers to a point beyond the {n} points"),
        ));
    }
    Ok(cells)
}

/// An error naming the first of `points` (each a `what` of `path`) with a non-finite coordinate.
fn check_finite(points: &[Xyz], path: &Path, what: &str) -> Result<(), MeshError> {
    match points.iter().position(|v| v.iter().any(|c| !c.is_finite())) {
        Some(k) => Err(MeshError::parse(
            path,
            None,
            format!("{what} {k} has a non-finite coordinate"),
        )),
        None => Ok(()),
    }
}

/// The format a file name suggests (`.stl`, `.obj`, `.ply`, `.vtk`), case-insensitive.
pub fn format_from_path(path: &Path) -> Option<MeshFormat> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "stl" => Some(MeshFormat::Stl),
        "obj" => Some(MeshFormat::Obj),
        "ply" => Some(MeshFormat::Ply),
        "vtk" => Some(MeshFormat::Vtk),
        _ => None,
    }
}

/// Checks indices and coordinates so that later stages can index without checks.
fn validate(mesh: &TriMesh, path: &Path) -> Result<(), MeshError> {
    let n = mesh.vertices.len();
    if let Some((k, t)) = mesh
        .triangles
        .iter()
        .enumerate()
        .find(|(_, t)| t.iter().any(|&i| i as usize >= n))
    {
        return Err(MeshError::parse(
            path,
            None,
            format!("face {k} refers to vertex {t:?} but there are {n} vertices"),
        ));
    }
    check_finite(&mesh.vertices, path, "vertex")?;
    Ok(())
}

/// Fan-triangulates a polygon given by vertex indices (fewer than 3 gives nothing).
pub(crate) fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 1..poly.len().saturating_sub(1) {
        out.push([poly[0], poly[k], poly[k + 1]]);
    }
}

pub(crate) fn sub(a: Xyz, b: Xyz) -> Xyz {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn add(a: Xyz, b: Xyz) -> Xyz {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn scale(a: Xyz, s: f64) -> Xyz {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub(crate) fn dot(a: Xyz, b: Xyz) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: Xyz, b: Xyz) -> Xyz {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn norm(a: Xyz) -> f64 {
    dot(a, a).sqrt()
}
