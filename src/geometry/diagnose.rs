//! Mesh diagnostics ([`MeshReport`]), safe repairs and a units sanity check.

use std::collections::{HashMap, VecDeque};

use super::{cross, norm, sub, Aabb, TriMesh};

/// What is wrong (or right) with a mesh, computed by [`MeshReport::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct MeshReport {
    /// Edges used by one triangle only (holes, borders).
    pub open_edges: usize,
    /// Edges shared by more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges whose two triangles traverse them in the same direction (one of the two is flipped).
    pub inconsistent_orientation: usize,
    /// Triangles with a repeated vertex or (almost) zero area.
    pub degenerate_faces: usize,
    /// Vertices within the weld tolerance of an earlier vertex.
    pub duplicate_vertices: usize,
    /// No open and no non-manifold edge (and at least one triangle).
    pub is_closed: bool,
    /// [`TriMesh::signed_volume`]: positive when closed and oriented outwards.
    pub signed_volume: f64,
    /// Bounding box (`None` without triangles).
    pub bbox: Option<Aabb>,
}

/// The default weld tolerance: 1e-7 of the bounding-box diagonal (single precision noise).
pub(super) fn default_tolerance(mesh: &TriMesh) -> f64 {
    mesh.bbox().map_or(0.0, |b| 1e-7 * norm(b.size()))
}

/// For each undirected edge `(min, max)`: the triangles using it and whether each goes min→max.
fn edge_map(mesh: &TriMesh) -> HashMap<(u32, u32), Vec<(usize, bool)>> {
    let mut map: HashMap<(u32, u32), Vec<(usize, bool)>> = HashMap::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if a != b {
                map.entry((a.min(b), a.max(b)))
                    .or_default()
                    .push((f, a < b));
            }
        }
    }
    map
}

fn is_degenerate(mesh: &TriMesh, t: &[u32; 3], area_tol: f64) -> bool {
    if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
        return true;
    }
    let [a, b, c] = mesh.corners(t);
    0.5 * norm(cross(sub(b, a), sub(c, a))) <= area_tol
}

/// The area below which a face counts as degenerate: (1e-7 · bbox diagonal)².
fn area_tolerance(mesh: &TriMesh) -> f64 {
    default_tolerance(mesh).powi(2)
}

impl MeshReport {
    /// Diagnoses `mesh` with the default weld tolerance (1e-7 of the bbox diagonal).
    pub fn new(mesh: &TriMesh) -> MeshReport {
        Self::with_tolerance(mesh, default_tolerance(mesh))
    }

    /// Diagnoses `mesh`, counting vertices closer than `tol` as duplicates.
    pub fn with_tolerance(mesh: &TriMesh, tol: f64) -> MeshReport {
        let (mut open, mut nonman, mut incons) = (0, 0, 0);
        for faces in edge_map(mesh).values() {
            match faces.as_slice() {
                [_] => open += 1,
                [(_, d1), (_, d2)] => incons += usize::from(d1 == d2),
                _ => nonman += 1,
            }
        }
        let area_tol = area_tolerance(mesh);
        let degenerate = mesh
            .triangles
            .iter()
            .filter(|t| is_degenerate(mesh, t, area_tol))
            .count();
        let (_, unique) = weld_map(&mesh.vertices, tol);
        MeshReport {
            open_edges: open,
            non_manifold_edges: nonman,
            inconsistent_orientation: incons,
            degenerate_faces: degenerate,
            duplicate_vertices: mesh.vertices.len() - unique,
            is_closed: open == 0 && nonman == 0 && !mesh.triangles.is_empty(),
            signed_volume: mesh.signed_volume(),
            bbox: mesh.bbox(),
        }
    }
}

/// Maps each vertex to its representative (the first vertex within `tol`, grid-hashed) and
/// returns the map and the number of representatives.
fn weld_map(vertices: &[[f64; 3]], tol: f64) -> (Vec<u32>, usize) {
    // With no tolerance only identical points weld: any cell size keeps them together, and a
    // tiny one would overflow the keys.
    let cell = if tol > 0.0 { tol } else { 1.0 };
    let key = |v: &[f64; 3]| v.map(|c| (c / cell).floor() as i64);
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut rep = Vec::with_capacity(vertices.len());
    let mut unique = 0;
    for (i, v) in vertices.iter().enumerate() {
        let k = key(v);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let nk = [k[0] + dx, k[1] + dy, k[2] + dz];
                    for &j in grid.get(&nk).into_iter().flatten() {
                        if norm(sub(vertices[j as usize], *v)) <= tol {
                            found = Some(j);
                            break 'search;
                        }
                    }
                }
            }
        }
        match found {
            Some(j) => rep.push(j),
            None => {
                grid.entry(k).or_default().push(i as u32);
                rep.push(i as u32);
                unique += 1;
            }
        }
    }
    (rep, unique)
}

/// Merges vertices closer than `tol` (grid hashing) and drops unreferenced vertices; returns
/// how many vertices were removed. Triangles keep their order.
pub fn weld_vertices(mesh: &mut TriMesh, tol: f64) -> usize {
    let before = mesh.vertices.len();
    let (rep, _) = weld_map(&mesh.vertices, tol);
    for t in &mut mesh.triangles {
        *t = t.map(|i| rep[i as usize]);
    }
    // Compact: keep referenced representatives only, in their original order.
    let mut new_index = vec![u32::MAX; before];
    let mut vertices = Vec::new();
    for t in &mut mesh.triangles {
        for i in t.iter_mut() {
            let slot = &mut new_index[*i as usize];
            if *slot == u32::MAX {
                *slot = vertices.len() as u32;
                vertices.push(mesh.vertices[*i as usize]);
            }
            *i = *slot;
        }
    }
    mesh.vertices = vertices;
    before - mesh.vertices.len()
}

/// Removes triangles with a repeated vertex or an area below (1e-7 · bbox diagonal)²; returns
/// how many were removed.
pub fn drop_degenerate_faces(mesh: &mut TriMesh) -> usize {
    let tol = area_tolerance(mesh);
    let before = mesh.triangles.len();
    let keep: Vec<[u32; 3]> = mesh
        .triangles
        .iter()
        .filter(|t| !is_degenerate(mesh, t, tol))
        .copied()
        .collect();
    mesh.triangles = keep;
    before - mesh.triangles.len()
}

/// Makes the orientation consistent on each edge-connected component (breadth-first search
/// across manifold edges, flipping a neighbour that traverses the shared edge in the same
/// direction), then flips a component whose signed volume is negative: always for a closed
/// component, and for an open one (an open-topped tank) when its volume is not negligible
/// (above 1e-3 of its bounding-box volume). Returns how many triangles were flipped.
///
/// Weld duplicate vertices first: unwelded seams split components.
pub fn orient_consistently(mesh: &mut TriMesh) -> usize {
    let edges = edge_map(mesh);
    let nt = mesh.triangles.len();
    let mut flipped = vec![false; nt];
    let mut comp = vec![usize::MAX; nt];
    let mut ncomp = 0;
    let edge_of = |t: &[u32; 3], k: usize| {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        (a.min(b), a.max(b))
    };
    // Whether triangle t goes a→b along the (a,b) edge with a < b.
    let forward =
        |t: &[u32; 3], e: (u32, u32)| (0..3).any(|k| t[k] == e.0 && t[(k + 1) % 3] == e.1);
    for seed in 0..nt {
        if comp[seed] != usize::MAX {
            continue;
        }
        comp[seed] = ncomp;
        let mut queue = VecDeque::from([seed]);
        while let Some(f) = queue.pop_front() {
            let tf = mesh.triangles[f];
            for k in 0..3 {
                let e = edge_of(&tf, k);
                let Some([(g0, _), (g1, _)]) = edges
                    .get(&e)
                    .map(Vec::as_slice)
                    .and_then(|s| <&[(usize, bool); 2]>::try_from(s).ok().copied())
                else {
                    continue;
                };
                let g = if g0 == f { g1 } else { g0 };
                if comp[g] != usize::MAX {
                    continue;
                }
                comp[g] = ncomp;
                if forward(&mesh.triangles[g], e) == forward(&tf, e) {
                    mesh.triangles[g].swap(1, 2);
                    flipped[g] = !flipped[g];
                }
                queue.push_back(g);
            }
        }
        ncomp += 1;
    }
    // Per-component closedness, volume and bbox.
    let mut open = vec![false; ncomp];
    for faces in edges.values() {
        if faces.len() != 2 {
            open[comp[faces[0].0]] = true;
        }
    }
    let mut parts: Vec<TriMesh> = vec![TriMesh::default(); ncomp];
    for (f, t) in mesh.triangles.iter().enumerate() {
        let p = &mut parts[comp[f]];
        let base = p.vertices.len() as u32;
        p.vertices.extend(mesh.corners(t));
        p.triangles.push([base, base + 1, base + 2]);
    }
    let flip_comp: Vec<bool> = parts
        .iter()
        .zip(&open)
        .map(|(p, &is_open)| {
            let v = p.signed_volume();
            let bvol = p.bbox().map_or(0.0, |b| b.size().iter().product::<f64>());
            v < 0.0 && (!is_open || -v > 1e-3 * bvol)
        })
        .collect();
    for (f, t) in mesh.triangles.iter_mut().enumerate() {
        if flip_comp[comp[f]] {
            t.swap(1, 2);
            flipped[f] = !flipped[f];
        }
    }
    flipped.iter().filter(|&&x| x).count()
}

/// A mesh whose size does not match the case domain: probably exported in another unit.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitsWarning {
    /// Largest mesh extent / largest domain extent.
    pub ratio: f64,
    /// The power-of-ten import scale that would bring the mesh to the domain's size
    /// (0.001 for a mesh in millimetres in a domain in metres).
    pub suggested_scale: f64,
    /// A human-readable explanation.
    pub message: String,
}

/// Compares the mesh bounding box with the case domain and warns when the mesh is more than 20
/// times larger (×1000: millimetres) or smaller than the domain.
pub fn check_units(mesh: &Aabb, domain: &Aabb) -> Option<UnitsWarning> {
    let extent = |b: &Aabb| b.size().into_iter().fold(0.0, f64::max);
    let (m, d) = (extent(mesh), extent(domain));
    if m <= 0.0 || d <= 0.0 {
        return None;
    }
    let ratio = m / d;
    if (1.0 / 20.0..=20.0).contains(&ratio) {
        return None;
    }
    let suggested_scale = 10f64.powf(-ratio.log10().round());
    let what = if ratio > 1.0 {
        if (200.0..5000.0).contains(&ratio) {
            "larger than the domain: is it in millimetres?"
        } else {
            "larger than the domain"
        }
    } else {
        "smaller than the domain"
    };
    Some(UnitsWarning {
        ratio,
        suggested_scale,
        message: format!(
            "the mesh ({m:.4}) is {ratio:.3} times the domain ({d:.4}), {what} \
             (try an import scale of {suggested_scale:e})"
        ),
    })
}
