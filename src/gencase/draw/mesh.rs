//! `drawfilestl`, `drawfilevtk`, `drawfileply` and `drawfileobj` (deltasph extension): a
//! triangle mesh drawn on the lattice.
//!
//! # Loading
//! The file (already resolved against the case directory by the reader) is read with
//! [`geometry::read_mesh`]; the transform children are applied with
//! [`geometry::apply_transforms`] in GenCase's fixed order — every `<drawscale>` first, then
//! every `<drawrotate>`, then every `<drawmove>`, whatever their document order (each kind keeps
//! its document order; `<drawcenter>` acts last) — and then the command matrix of the program
//! (`move`, `rotate`, … before the command). Evidence for the fixed order: CasePelamis writes
//! `<drawscale 0.001>` *before* `<drawmove x="2" y="1" z="0.7">` for `Segment.stl` (millimetres,
//! x 3850..5150, y −1150..−850): scaling first puts the segment at y −0.15..0.15, across the 2D
//! plane y = 0, with its centre (6.5, 0, 1.5) where the following `fillbox` seeds, and GenCase
//! gives 655 particles per segment; moving first would put it at y ≈ −1, off the plane (0
//! particles). CaseWaveRunup (`<drawmove>` then `<drawrotate angz="-90">`, rotated first) and
//! CaseDuckling (move, scale, rotate) agree with the same order.
//!
//! The mesh is then repaired where it is safe: vertices within 1e-7 of the bounding-box diagonal
//! are welded, degenerate faces dropped and the orientation made consistent (outwards). The
//! repairs do not change the drawn surface; they make [`InsideTest`] reliable for `autofill`.
//! What was wrong is reported by [`warnings`] (see [`MeshFindings`]).
//!
//! # The surface rule
//! Every vertex is first snapped to its nearest lattice node (`⌊g + ½⌋` per axis, `g` the grid
//! coordinate), as `shapes.rs` does for prisms and beaches; a node is then on the surface
//! when its Euclidean distance to some snapped triangle is at most 0.6 dp (the 0.6 dp slab over
//! the triangle of `shapes.rs`), or to one of the triangle's edges at most 0.67 dp (a wider tube
//! around the edges than around the faces). Against GenCase's per-mk counts
//! (`tests/gencase_mesh_reference.rs`) this is exact for CaseML_CIEM, CaseOWSC3D, CaseImpellersNN's
//! blades and CaseWavemaker2D's ramp, and within 1% on every mk of CaseWaveRunup and CasePump
//! (within 0.6%); CasePelamis and CaseZipLine's small parts are a few nodes short.
//!
//! Evidence for the edge tube: the floating parts of CaseZipLine. The centre and inertia tensor
//! that GenCase writes for each part are its nodes' first and second moments, integers in grid
//! units. For eight of the ten parts they are met exactly by the nodes of the 0.6 dp rule plus
//! none to six further nodes, and a search over the nodes around the part finds one such set
//! only (`tests/gencase_mesh_reference.rs` checks seven of them against the current rule). Those
//! nodes lie 0.65–0.79 dp from the snapped triangles, most of them next to an edge (at its
//! middle, 0.707 dp off a diagonal edge); nodes at the same distances elsewhere are not drawn,
//! so no distance rule gives GenCase's sets. The
//! edge tube's radius comes from the counts: every exact case above stays exact from 0.6 dp to
//! 0.675 dp (CaseWavemaker2D's ramp gains a node at 0.68 dp, CaseOWSC3D at 0.69 dp), while
//! CaseWaveRunup's mkbound 50 goes from −2.4% (0.6 dp) through −1.0% (0.64 dp) to −0.1% (0.67
//! dp) and CasePump's two mks from −1.4% and −1.6% to +0.2% and −0.6%.
//!
//! Tried and dropped (same table): one 0.6 dp distance for faces and edges (CaseWaveRunup's
//! mkbound 50 −2.4%), the dp/2 distance to the unsnapped triangles (ours −4% to −32% on
//! inclined faces), the slab alone, snapped (CaseWaveRunup mkbound 50 −9%) or not (+58% on
//! CaseML_CIEM's beach), the snapped slab joined with the unsnapped dp/2 rule (+1.4% on
//! CaseML_CIEM's beach, +5.7% on a CaseZipLine part), 0.65 dp for faces and edges (+3.8% on
//! CaseWavemaker2D's ramp), and, on CaseZipLine's parts, the nearest nodes of points sampled on
//! the snapped or unsnapped triangles and a mitred (not rounded) offset of the triangles.
//!
//! The surface is watertight on the lattice: snapping maps welded vertices to the same node, so
//! a closed mesh stays a closed (possibly folded) surface; a 6-connected path of nodes that
//! crosses it has two face-neighbour nodes `a`, `b` (dp apart) whose segment meets a snapped
//! triangle, and the meeting point lies within dp/2 < 0.6 dp of `a` or of `b`, so that node is
//! drawn. Seeded fills (`fillbox`, `fillpoint`) therefore never leak through a mesh drawn as a
//! closed shell. The shell bounds the snapped mesh, which is within √3/2 dp of the file's.
//!
//! # Draw modes and `autofill`
//! `full` and `face` draw the surface; `full` and `solid` also draw the inside of the mesh when
//! `autofill="true"`. Without `autofill`, `solid` draws the surface (CasePump never sets a draw
//! mode, so its two VTK meshes are drawn in the default `solid` mode, and GenCase draws their
//! surfaces). The inside is decided by [`InsideTest`] with the generalized winding number
//! (inside where it exceeds ½), so a mesh with small holes or flipped faces is still filled
//! without leaking, an improvement over GenCase. The winding number is used even for closed
//! meshes: the pseudo-normal test misclassifies points of self-intersecting shells (two
//! interpenetrating cubes in one file lose 280 of their 2446 nodes with it).

use crate::case::commands::{DrawFile, DrawMode, FileTransform, PolySelect, Xyz};
use crate::case::Case;
use crate::diag::{Diagnostics, Level};
use crate::geometry::{
    self, check_units, closest_point_on_triangle, drop_degenerate_faces, orient_consistently,
    weld_vertices, Aabb, CellKind, InsideMethod, InsideTest, MeshError, MeshReport, TriMesh,
};

use super::matrix::Affine;
use super::Painter;

/// A mesh loaded for drawing, with what was found wrong (and repaired) on the way.
#[derive(Debug, Clone)]
pub struct MeshFindings {
    /// The transformed and repaired mesh, in world coordinates.
    pub mesh: TriMesh,
    /// The transformed mesh before any repair (the file's faces and points; an STL's identical
    /// corners are one point): what GenCase records as the command's shape for `shapeout`
    /// (CaseOWSC3D's two STL files and a box: 602 shapes, 321 points; CaseML_CIEM's three VTK
    /// files and two boxes, whose two nearly equal points stay apart: 5806, 5778).
    pub as_read: TriMesh,
    /// Human-readable problems of the file as read (open edges, flipped faces, …), each with
    /// the repair done, if any.
    pub problems: Vec<String>,
}

/// The transform children in the order [`geometry::apply_transforms`] must get them for
/// GenCase's fixed order (scale, then rotate, then move; centre last): it applies the last one
/// first.
pub(super) fn gencase_order(transforms: &[FileTransform]) -> Vec<FileTransform> {
    let rank = |t: &FileTransform| match t {
        FileTransform::Center(_) => 0,
        FileTransform::Move(_) => 1,
        FileTransform::Rotate(_) => 2,
        FileTransform::Scale(_) => 3,
        FileTransform::ClipDomain { .. } | FileTransform::Depth { .. } => 4,
    };
    let mut out = transforms.to_vec();
    // Within a kind the last written acts first, as `apply_transforms` does.
    out.sort_by_key(rank);
    out
}

/// Reads the mesh of `f`, applies its transform children and then `matrix` (the program's
/// current matrix), and repairs it (weld, drop degenerate faces, orient).
pub fn load(f: &DrawFile, matrix: &Affine) -> Result<MeshFindings, MeshError> {
    let mesh = geometry::read_mesh(&f.file, f.format)?;
    Ok(prepare(f, matrix, mesh))
}

/// The unit scale and up axis `f` asks for on load.
fn import_of(f: &DrawFile) -> geometry::MeshImport {
    geometry::MeshImport {
        scale: f.import_scale,
        up: if f.import_y_up {
            geometry::UpAxis::Y
        } else {
            geometry::UpAxis::Z
        },
    }
}

/// Moves `mesh` (as read from `f`, before its import scale and up axis) into world
/// coordinates: the import, the transform children, then `matrix`.
pub fn to_world(f: &DrawFile, matrix: &Affine, mesh: &mut TriMesh) {
    import_of(f).apply(mesh);
    geometry::apply_transforms(mesh, &gencase_order(&f.transforms));
    for v in &mut mesh.vertices {
        *v = matrix.apply(*v);
    }
}

/// The surface cells `sel` selects of a VTK file (a `drawfilevtk` with `<polyselec>`), loaded
/// and repaired as [`load`] does, with the selected vertices and lines in world coordinates:
/// `triangles` takes 3-corner polygons and triangle strips, `quads` 4-corner polygons,
/// `otherpolys` the others, `polygons` every polygon.
pub fn load_selected(
    f: &DrawFile,
    matrix: &Affine,
    sel: PolySelect,
) -> Result<SelectedCells, MeshError> {
    let cells = geometry::read_vtk_cells(&f.file)?;
    let polygons = sel.contains(PolySelect::POLYGONS);
    let surface = cells.surface(|k| match k {
        CellKind::Triangle | CellKind::Strip => polygons || sel.contains(PolySelect::TRIANGLES),
        CellKind::Quad => polygons || sel.contains(PolySelect::QUADS),
        CellKind::OtherPolygon => polygons || sel.contains(PolySelect::OTHERPOLYS),
        CellKind::Vertices | CellKind::Lines => false,
    });
    let findings = prepare(f, matrix, surface);
    let mut world = TriMesh {
        vertices: cells.points.clone(),
        triangles: Vec::new(),
    };
    to_world(f, matrix, &mut world);
    let pick = |kind: CellKind, on: bool| -> Vec<Vec<Xyz>> {
        cells
            .cells
            .iter()
            .filter(|(k, _)| on && *k == kind)
            .map(|(_, c)| c.iter().map(|&i| world.vertices[i as usize]).collect())
            .collect()
    };
    let points = pick(CellKind::Vertices, sel.contains(PolySelect::POINTS)).concat();
    let lines = pick(CellKind::Lines, sel.contains(PolySelect::LINES));
    Ok(SelectedCells {
        surface: findings,
        points,
        lines,
    })
}

/// What a `drawfilevtk` with `<polyselec>` draws ([`load_selected`]), in world coordinates.
#[derive(Debug, Clone)]
pub struct SelectedCells {
    /// The selected polygons as a loaded mesh.
    pub surface: MeshFindings,
    /// The selected vertices.
    pub points: Vec<Xyz>,
    /// The selected lines, each a polyline.
    pub lines: Vec<Vec<Xyz>>,
}

impl SelectedCells {
    /// A whole mesh (no `<polyselec>`): its surface, no vertices or lines.
    pub fn mesh(surface: MeshFindings) -> Self {
        SelectedCells {
            surface,
            points: Vec::new(),
            lines: Vec::new(),
        }
    }
}

/// Moves `mesh` (read from `f`) into world coordinates and repairs it (weld, drop degenerate
/// faces, orient), noting each problem found.
fn prepare(f: &DrawFile, matrix: &Affine, mut mesh: TriMesh) -> MeshFindings {
    to_world(f, matrix, &mut mesh);
    let l = &matrix.0;
    let det = l[0][0] * (l[1][1] * l[2][2] - l[1][2] * l[2][1])
        - l[0][1] * (l[1][0] * l[2][2] - l[1][2] * l[2][0])
        + l[0][2] * (l[1][0] * l[2][1] - l[1][1] * l[2][0]);
    if det < 0.0 {
        mesh.flip();
    }
    let as_read = mesh.clone();
    let report = MeshReport::new(&mesh);
    let mut problems = Vec::new();
    if mesh.triangles.is_empty() {
        problems.push("the mesh has no triangle: nothing is drawn".to_string());
    }
    let tol = report.bbox.map_or(0.0, |b| 1e-7 * geometry::norm(b.size()));
    let welded = weld_vertices(&mut mesh, tol);
    if report.duplicate_vertices > 0 {
        problems.push(format!(
            "{} duplicate vertices (welded {welded})",
            report.duplicate_vertices
        ));
    }
    let dropped = drop_degenerate_faces(&mut mesh);
    if report.degenerate_faces > 0 {
        problems.push(format!(
            "{} degenerate faces (dropped {dropped})",
            report.degenerate_faces
        ));
    }
    let flipped = orient_consistently(&mut mesh);
    // Re-diagnose after welding: unwelded seams are not holes.
    let after = MeshReport::new(&mesh);
    if after.open_edges > 0 {
        problems.push(format!(
            "{} open edges: the mesh is not closed (the inside uses the winding number)",
            after.open_edges
        ));
    }
    if after.non_manifold_edges > 0 {
        problems.push(format!(
            "{} non-manifold edges (shared by more than two faces)",
            after.non_manifold_edges
        ));
    }
    if report.inconsistent_orientation > 0 || (flipped > 0 && report.signed_volume < 0.0) {
        problems.push(format!(
            "{} edges with inconsistent orientation{} (re-oriented {flipped} faces)",
            report.inconsistent_orientation,
            if report.signed_volume < 0.0 {
                ", the faces point inwards"
            } else {
                ""
            }
        ));
    }
    MeshFindings {
        mesh,
        as_read,
        problems,
    }
}

/// Draws `mesh` (world coordinates) with the painter's paint under `mode` (see the module
/// documentation for the surface rule, the modes and `autofill`).
pub(super) fn draw(p: &mut Painter<'_>, mesh: &TriMesh, mode: DrawMode, autofill: bool) {
    let surface = surface_nodes(p, mesh);
    if mode != DrawMode::Solid || !autofill {
        for &idx in &surface {
            p.paint_index(idx);
        }
    }
    if autofill && mode != DrawMode::Face {
        for idx in inside_nodes(p, mesh, &surface) {
            p.paint_index(idx);
        }
    }
}

/// Largest Euclidean distance, in dp, from a drawn node to its (snapped) triangle: the
/// `shapes.rs` surface distance (see the module documentation).
const SURFACE_DP: f64 = 0.6;

/// Largest Euclidean distance, in dp, from a drawn node to an edge of its (snapped) triangle
/// (see the module documentation).
const EDGE_DP: f64 = 0.67;

/// Tolerance on the squared distance, in dp², so that nodes exactly [`SURFACE_DP`] from a
/// snapped triangle (frequent: its vertices are nodes) are drawn despite rounding.
const DIST_TOL: f64 = 1e-9;

/// The node range `[lo, hi]` (clipped) of grid coordinates `lo..hi` grown by `pad` on axis `a`,
/// or `None` when it misses the lattice.
fn node_range(p: &Painter<'_>, a: usize, lo: f64, hi: f64, pad: f64) -> Option<(usize, usize)> {
    let g0 = (lo - pad).ceil().max(0.0);
    let g1 = (hi + pad).floor().min(p.lat.dims[a] as f64 - 1.0);
    (g0 <= g1).then_some((g0 as usize, g1 as usize))
}

/// The node ranges, per axis, of the bounding box of the grid points `pts` grown by `pad` (see
/// [`node_range`]).
pub(super) fn box_range(
    p: &Painter<'_>,
    pts: &[[f64; 3]],
    pad: f64,
) -> Option<Vec<(usize, usize)>> {
    (0..3)
        .map(|a| {
            let lo = pts.iter().map(|v| v[a]).fold(f64::INFINITY, f64::min);
            let hi = pts.iter().map(|v| v[a]).fold(f64::NEG_INFINITY, f64::max);
            node_range(p, a, lo, hi, pad)
        })
        .collect()
}

/// Linear indices of the nodes within [`SURFACE_DP`] (Euclidean, in dp) of a triangle whose
/// vertices are snapped to their nearest nodes, or within [`EDGE_DP`] of one of its edges,
/// sorted, each once.
fn surface_nodes(p: &Painter<'_>, mesh: &TriMesh) -> Vec<usize> {
    let r2 = SURFACE_DP * SURFACE_DP + DIST_TOL;
    let e2 = EDGE_DP * EDGE_DP + DIST_TOL;
    let mut marked = vec![0u64; p.lat.len().div_ceil(64)];
    for t in &mesh.triangles {
        let tri = mesh.corners(t);
        let g: [[f64; 3]; 3] = std::array::from_fn(|v| {
            std::array::from_fn(|a| (p.lat.grid_coord(a, tri[v][a]) + 0.5).floor())
        });
        let Some(r) = box_range(p, &g, EDGE_DP) else {
            continue;
        };
        for i in r[0].0..=r[0].1 {
            for j in r[1].0..=r[1].1 {
                for k in r[2].0..=r[2].1 {
                    let x = [i as f64, j as f64, k as f64];
                    let c = closest_point_on_triangle(x, &g);
                    let d2: f64 = (0..3).map(|a| (c[a] - x[a]).powi(2)).sum();
                    if d2 <= r2 || (d2 <= e2 && edge_distance2(x, &g) <= e2) {
                        let idx = p.lat.index([i, j, k]);
                        marked[idx / 64] |= 1 << (idx % 64);
                    }
                }
            }
        }
    }
    bits(&marked)
}

/// The squared distance from `x` to the nearest edge of the triangle `t`.
fn edge_distance2(x: [f64; 3], t: &[[f64; 3]; 3]) -> f64 {
    (0..3)
        .map(|e| {
            let (a, b) = (t[e], t[(e + 1) % 3]);
            let ab: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
            let len2: f64 = ab.iter().map(|v| v * v).sum();
            let along: f64 = (0..3).map(|k| (x[k] - a[k]) * ab[k]).sum();
            let s = if len2 > 0.0 {
                (along / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (0..3)
                .map(|k| (a[k] + s * ab[k] - x[k]).powi(2))
                .sum::<f64>()
        })
        .fold(f64::INFINITY, f64::min)
}

fn bits(words: &[u64]) -> Vec<usize> {
    let mut out = Vec::new();
    for (w, &word) in words.iter().enumerate() {
        let mut v = word;
        while v != 0 {
            out.push(w * 64 + v.trailing_zeros() as usize);
            v &= v - 1;
        }
    }
    out
}

/// Linear indices of the nodes inside the mesh (by [`InsideTest`]) that are not on its surface.
fn inside_nodes(p: &Painter<'_>, mesh: &TriMesh, surface: &[usize]) -> Vec<usize> {
    let Some(b) = mesh.bbox() else {
        return Vec::new();
    };
    let corners = [b.min, b.max].map(|w| std::array::from_fn(|a| p.lat.grid_coord(a, w[a])));
    let Some(r) = box_range(p, &corners, 0.0) else {
        return Vec::new();
    };
    let mut candidates = Vec::new();
    for i in r[0].0..=r[0].1 {
        for j in r[1].0..=r[1].1 {
            for k in r[2].0..=r[2].1 {
                let idx = p.lat.index([i, j, k]);
                if surface.binary_search(&idx).is_err() {
                    candidates.push(idx);
                }
            }
        }
    }
    let points: Vec<[f64; 3]> = candidates
        .iter()
        .map(|&idx| p.lat.position(p.lat.node(idx)))
        .collect();
    let test = InsideTest::with_method(mesh, InsideMethod::WindingNumber);
    test.contains_all(&points)
        .into_iter()
        .zip(candidates)
        .filter_map(|(inside, idx)| inside.then_some(idx))
        .collect()
}

/// The `<definition>` box of a case (`pointmin..pointmax`).
fn domain_box(case: &Case) -> Aabb {
    Aabb {
        min: case.definition.pointmin,
        max: case.definition.pointmax,
    }
}

/// Diagnoses every mesh the program of `case` draws, as GenCase would load it (transform
/// children applied; the program's own `move`/`scale` commands are not, so a mesh scaled by a
/// `<scale>` command is judged at its file size): one warning per problem of [`load`] and per
/// suspicious unit ([`check_units`] against the `<definition>` box), and an error per file that
/// cannot be read, each at the command's line.
pub fn warnings(case: &Case) -> Diagnostics {
    let mut d = Diagnostics::new();
    let domain = domain_box(case);
    for at in &case.program {
        let crate::case::commands::Command::DrawFile(f) = &at.command else {
            continue;
        };
        let name = super::command_name(&at.command);
        match load(f, &Affine::IDENTITY) {
            Ok(found) => {
                for problem in &found.problems {
                    let msg = format!("{name} '{}': {problem}", f.file.display());
                    d.push(&case.file, at.pos, Level::Warning, &at.path, msg);
                }
                let units = found.mesh.bbox().and_then(|b| check_units(&b, &domain));
                if let Some(u) = units {
                    let msg = format!("{name} '{}': {}", f.file.display(), u.message);
                    d.push(&case.file, at.pos, Level::Warning, &at.path, msg);
                }
            }
            Err(e) => {
                let msg = format!("{name}: cannot load the mesh: {e}");
                d.push(&case.file, at.pos, Level::Error, &at.path, msg);
            }
        }
    }
    d
}
