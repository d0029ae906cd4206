//! The cell grid of the neighbour search: cells of side 2h (or h) over the simulation domain,
//! particles sorted by cell with a counting sort (histogram, prefix sum, scatter), boundaries and
//! fluid sorted separately so that a pass can visit only the group it needs.
//!
//! Cells are numbered (x, y, z) with z fastest, so the cells z−r..=z+r of one (x, y) column are
//! one contiguous particle range: with cells of 2h (reach r = 1) a neighbour visit is 9 ranges in
//! 3D, 3 in 2D; with cells of h (r = 2) 25 and 5 ranges over a smaller volume (125 h³ against
//! 216 h³ in 3D), so 40% fewer pairs are checked. [`CellLayout::for_search`] picks cells of h
//! where their starts cost little memory: the GPU backend's layout. The CPU backend keeps cells
//! of 2h, where its vectorised candidate filter makes candidates cheap and ranges dear. Both cut
//! each column's range to the z cells within the support of the particle
//! ([`CellGrid::for_neighbour_ranges`], on the GPU `row` of shaders/cells.wgsl), which leaves
//! about 0.6 of the cube's candidates in 3D.

use crate::physics::kernels::Dim;

/// The geometry of a grid: the side of its cells, how many cells either side a search reaches,
/// and the cells per axis. Computed without allocating anything, so that a case too large for a
/// device is refused before its cells exist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellLayout {
    /// Side of a cell [m].
    pub size: f64,
    /// Cells either side of a particle's cell that the neighbour search visits.
    pub reach: usize,
    /// Cells per axis (y is 1 in 2D).
    pub dims: [usize; 3],
}

impl CellLayout {
    /// Cells of side `size` covering [min, max], searched `reach` cells either side.
    pub fn new(min: [f64; 3], max: [f64; 3], size: f64, reach: usize, dim: Dim) -> Self {
        let dims = [0, 1, 2].map(|k| {
            if dim == Dim::Two && k == 1 {
                1
            } else {
                (((max[k] - min[k]) / size).floor() as usize + 1).max(1)
            }
        });
        CellLayout { size, reach, dims }
    }

    /// The GPU backend's layout of a run's neighbour search for `particles` particles and
    /// kernel support `support` (2h): cells of h searched two cells either side when the grid
    /// has at most half as many cells as particles (its starts then cost the GPU at most 8 bytes
    /// per particle), else cells of 2h searched one cell either side (a sparse domain, mostly
    /// air).
    pub fn for_search(
        min: [f64; 3],
        max: [f64; 3],
        support: f64,
        particles: usize,
        dim: Dim,
    ) -> Self {
        let half = CellLayout::new(min, max, 0.5 * support, 2, dim);
        if half.ncells() <= particles as u64 / 2 {
            half
        } else {
            CellLayout::new(min, max, support, 1, dim)
        }
    }

    /// The layout for a run log: "cells of h = 0.02 m" (searched two cells either side) or
    /// "cells of 2h = 0.04 m" (one).
    pub fn label(&self) -> String {
        let side = if self.reach == 1 { "2h" } else { "h" };
        format!("cells of {side} = {:.4e} m", self.size)
    }

    /// Number of cells (saturating: a layout too large for any device still compares).
    pub fn ncells(&self) -> u64 {
        self.dims
            .iter()
            .map(|&d| d as u64)
            .fold(1u64, u64::saturating_mul)
    }
}

/// The grid geometry and, after [`CellGrid::sort`], the first particle of every cell per group.
#[derive(Debug, Clone)]
pub struct CellGrid {
    origin: [f64; 3],
    inv_size: f64,
    n: [usize; 3],
    layout: CellLayout,
    dim: Dim,
    /// First index of each cell among boundary particles (`ncells + 1` entries).
    pub bound_starts: Vec<u32>,
    /// First index of each cell among fluid particles (`ncells + 1` entries, absolute indices).
    pub fluid_starts: Vec<u32>,
    /// The cell of every particle, in sorted order.
    pub cell: Vec<u32>,
}

impl CellGrid {
    /// A grid of cells of side `size` covering [min, max], searched one cell either side (so
    /// `size` must be at least the search radius). In 2D the y axis has one cell.
    pub fn new(min: [f64; 3], max: [f64; 3], size: f64, dim: Dim) -> Self {
        Self::with_layout(min, CellLayout::new(min, max, size, 1, dim), dim)
    }

    /// The grid of `layout` with its corner at `min`.
    pub fn with_layout(min: [f64; 3], layout: CellLayout, dim: Dim) -> Self {
        let n = layout.dims;
        let ncells = n[0] * n[1] * n[2];
        CellGrid {
            origin: min,
            inv_size: 1.0 / layout.size,
            n,
            layout,
            dim,
            bound_starts: vec![0; ncells + 1],
            fluid_starts: vec![0; ncells + 1],
            cell: Vec::new(),
        }
    }

    /// Number of cells.
    pub fn ncells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Cells per axis.
    pub fn dims(&self) -> [usize; 3] {
        self.n
    }

    /// The layout the grid was built with.
    pub fn layout(&self) -> CellLayout {
        self.layout
    }

    /// Cell coordinates of a position (clamped into the grid).
    #[inline(always)]
    pub fn coords(&self, p: [f64; 3]) -> [usize; 3] {
        let mut c = [0usize; 3];
        for k in 0..3 {
            let v = ((p[k] - self.origin[k]) * self.inv_size).floor();
            c[k] = if v <= 0.0 {
                0
            } else {
                (v as usize).min(self.n[k] - 1)
            };
        }
        if self.dim == Dim::Two {
            c[1] = 0;
        }
        c
    }

    /// Linear cell number of cell coordinates.
    #[inline(always)]
    pub fn key(&self, c: [usize; 3]) -> usize {
        (c[0] * self.n[1] + c[1]) * self.n[2] + c[2]
    }

    /// Sorts the particles of each group (`0..nb`, `nb..`) by cell. Returns the permutation
    /// (new index → old index) and fills the cell starts.
    pub fn sort(&mut self, pos: &[[f64; 3]], nb: usize) -> Vec<u32> {
        let keys: Vec<u32> = pos
            .iter()
            .map(|&p| self.key(self.coords(p)) as u32)
            .collect();
        let ncells = self.ncells();
        let mut perm = vec![0u32; pos.len()];
        let mut starts = std::mem::take(&mut self.bound_starts);
        counting_sort(&keys, 0, nb, ncells, &mut starts, &mut perm);
        self.bound_starts = starts;
        let mut starts = std::mem::take(&mut self.fluid_starts);
        counting_sort(&keys, nb, pos.len(), ncells, &mut starts, &mut perm);
        self.fluid_starts = starts;
        self.cell = perm.iter().map(|&i| keys[i as usize]).collect();
        perm
    }

    /// Calls `f(begin, end)` for each contiguous particle range of `starts` that may hold
    /// neighbours of a particle at `p`, within the search radius (cell side × reach): the
    /// columns of the `reach` cells either side of p's cell, each cut to the z cells the radius
    /// reaches across the column's horizontal gap d (half-height √(radius² − d²), widened by
    /// 1e-5 of the radius against rounding; a column beyond the radius is skipped). The first
    /// and last cells of an axis reach to infinity, since positions beyond the grid are clamped
    /// into them. The GPU's `row` (shaders/cells.wgsl) is the same cut.
    #[inline(always)]
    pub fn for_neighbour_ranges(
        &self,
        p: [f64; 3],
        starts: &[u32],
        mut f: impl FnMut(usize, usize),
    ) {
        let c = self.coords(p);
        let r = self.layout.reach;
        let size = self.layout.size;
        let reach = size * r as f64 * 1.00001;
        let x0 = c[0].saturating_sub(r);
        let x1 = (c[0] + r).min(self.n[0] - 1);
        let (y0, y1) = if self.dim == Dim::Two {
            (0, 0)
        } else {
            (c[1].saturating_sub(r), (c[1] + r).min(self.n[1] - 1))
        };
        let local: [f64; 3] = std::array::from_fn(|a| p[a] - self.origin[a]);
        let gap = |v: f64, k: usize, n: usize| {
            let mut g: f64 = 0.0;
            if k > 0 {
                g = g.max(k as f64 * size - v);
            }
            if k + 1 < n {
                g = g.max(v - (k + 1) as f64 * size);
            }
            g
        };
        let top = (self.n[2] - 1) as f64;
        let zcell = |z: f64| (z * self.inv_size).floor().clamp(0.0, top) as usize;
        for x in x0..=x1 {
            let gx = gap(local[0], x, self.n[0]);
            for y in y0..=y1 {
                let gy = if self.dim == Dim::Two {
                    0.0
                } else {
                    gap(local[1], y, self.n[1])
                };
                let d2 = gx * gx + gy * gy;
                if d2 >= reach * reach {
                    continue;
                }
                let half = (reach * reach - d2).sqrt();
                let z0 = c[2].saturating_sub(r).max(zcell(local[2] - half));
                let z1 = (c[2] + r).min(self.n[2] - 1).min(zcell(local[2] + half));
                if z0 > z1 {
                    continue;
                }
                let b = starts[self.key([x, y, z0])] as usize;
                let e = starts[self.key([x, y, z1]) + 1] as usize;
                if e > b {
                    f(b, e);
                }
            }
        }
    }
}

/// Counting sort of `keys[lo..hi]` into `perm[lo..hi]`; `starts[c]` = first absolute index of
/// cell c, `starts[ncells]` = `hi`.
fn counting_sort(
    keys: &[u32],
    lo: usize,
    hi: usize,
    ncells: usize,
    starts: &mut [u32],
    perm: &mut [u32],
) {
    starts.iter_mut().for_each(|s| *s = 0);
    for &k in &keys[lo..hi] {
        starts[k as usize + 1] += 1;
    }
    starts[0] = lo as u32;
    for c in 0..ncells {
        starts[c + 1] += starts[c];
    }
    let mut next: Vec<u32> = starts[..ncells].to_vec();
    for (i, &key) in keys.iter().enumerate().take(hi).skip(lo) {
        let k = key as usize;
        perm[next[k] as usize] = i as u32;
        next[k] += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbour_ranges_contain_every_particle_within_the_search_radius() {
        // Pseudo-random points; brute force vs grid for the 3D and 2D layouts, with cells of the
        // radius searched one cell either side and cells of half of it searched two.
        for (dim, size, reach) in [
            (Dim::Three, 0.1, 1),
            (Dim::Two, 0.1, 1),
            (Dim::Three, 0.05, 2),
            (Dim::Two, 0.05, 2),
        ] {
            let radius = size * reach as f64;
            let mut pos = Vec::new();
            let mut s = 12345u64;
            let mut rnd = || {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64
            };
            for _ in 0..600 {
                let y = if dim == Dim::Two { 0.0 } else { rnd() };
                pos.push([rnd(), y, rnd() * 0.5]);
            }
            let nb = 200;
            let (lo, hi) = ([0.0; 3], [1.0, 1.0, 0.5]);
            let mut g = CellGrid::with_layout(lo, CellLayout::new(lo, hi, size, reach, dim), dim);
            let perm = g.sort(&pos, nb);
            let sorted: Vec<[f64; 3]> = perm.iter().map(|&i| pos[i as usize]).collect();
            assert!(
                perm[..nb].iter().all(|&i| (i as usize) < nb),
                "groups stay apart"
            );
            let (mut visited, mut within) = (0, 0);
            for i in 0..sorted.len() {
                let mut found = Vec::new();
                for starts in [&g.bound_starts, &g.fluid_starts] {
                    g.for_neighbour_ranges(sorted[i], starts, |b, e| found.extend(b..e));
                }
                visited += found.len();
                for j in 0..sorted.len() {
                    let d2: f64 = (0..3).map(|k| (sorted[i][k] - sorted[j][k]).powi(2)).sum();
                    if d2 < radius * radius {
                        within += 1;
                        assert!(found.contains(&j), "{dim:?} reach {reach}: {i} misses {j}");
                    }
                }
            }
            // The cut to the radius: the (2r + 1)-cell cube holds (2r + 1)³/(4π r³/3) times the
            // particles within the radius (6.4 for r = 1, 3.7 for r = 2; in 2D (2r + 1)²/(π r²):
            // 2.9 and 2.0); cutting each column to the radius leaves about 0.6 of that in 3D and
            // 0.8 in 2D (uniform points), asserted with slack.
            let r = reach as f64;
            let (cube, cut) = match dim {
                Dim::Three => (
                    (2.0 * r + 1.0).powi(3) / (4.0 / 3.0 * std::f64::consts::PI * r.powi(3)),
                    0.7,
                ),
                Dim::Two => (
                    (2.0 * r + 1.0).powi(2) / (std::f64::consts::PI * r * r),
                    0.9,
                ),
            };
            let ratio = visited as f64 / within as f64;
            assert!(
                ratio < cut * cube,
                "{dim:?} reach {reach}: {visited} visits for {within} within the radius ({ratio:.2}, the cube {cube:.2})"
            );
        }
    }

    #[test]
    fn half_cells_are_chosen_only_where_the_grid_is_dense() {
        let (lo, hi) = ([0.0; 3], [1.0, 0.5, 0.5]);
        // 0.1 m support: 21 × 11 × 11 = 2541 cells of h, 11 × 6 × 6 of 2h.
        let dense = CellLayout::for_search(lo, hi, 0.1, 2 * 2541, Dim::Three);
        assert_eq!(
            (dense.reach, dense.dims, dense.size),
            (2, [21, 11, 11], 0.05)
        );
        let sparse = CellLayout::for_search(lo, hi, 0.1, 2 * 2541 - 2, Dim::Three);
        assert_eq!(
            (sparse.reach, sparse.dims, sparse.size),
            (1, [11, 6, 6], 0.1)
        );
        let plane = CellLayout::for_search(lo, hi, 0.1, 2 * 21 * 11, Dim::Two);
        assert_eq!((plane.reach, plane.dims), (2, [21, 1, 11]));
    }
}
