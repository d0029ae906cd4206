//! The GPU counting sort (shaders/grid.wgsl, shaders/scan.wgsl) against
//! `deltasph::solver::grid::CellGrid::sort` on random particles, in 2D and 3D, with grids small
//! and large enough to need one, two and three levels of the prefix scan, with cells of 2h and of h: the same cell starts
//! for boundaries and fluid, and the same particles in the same order (the GPU's cells are put in
//! old-index order after its atomics, which makes it the CPU's stable sort).
mod common;

use common::gpu::{gpu_context, processed_setup};
use common::run::temp_dir;
use deltasph::backend::gpu::{estimate_bytes, GpuBackend};
use deltasph::backend::Backend;
use deltasph::physics::kernels::{Dim, KernelKind};
use deltasph::physics::scheme::{Diffusion, Integrator, Scheme, Viscosity};
use deltasph::solver::grid::{CellGrid, CellLayout};
use deltasph::solver::state::ParticleState;

/// A valid scheme of smoothing length `h` (the sort only uses h and the dimension).
fn scheme(dim: Dim, h: f64) -> Scheme {
    Scheme {
        dim,
        kernel: KernelKind::Wendland,
        h,
        dp: h / 1.5,
        rho0: 1000.0,
        gamma: 7.0,
        b: 1.6e5,
        cs0: 33.5,
        gravity: [0.0, 0.0, -9.81],
        mass_bound: 1.0,
        mass_fluid: 1.0,
        viscosity: Viscosity::Artificial { alpha: 0.01 },
        visco_bound_factor: 1.0,
        diffusion: Diffusion::None,
        diffusion_delta: 0.1,
        integrator: Integrator::Symplectic,
        cfl: 0.2,
        dt_ini: 1e-4,
        dt_min: 1e-6,
        dt_fixed: None,
        rhop_out: (700.0, 1300.0),
        accinputs: Vec::new(),
        shifting: None,
        shifting_adv: None,
        sps: None,
        mdbc: None,
        dt_table: None,
        periodic: Default::default(),
    }
}

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Sorts `n` random particles (`nb` boundaries) over `cells` cells of the support `size` on both
/// sides and compares; the backends' layout rule gives cells of the support or of half of it
/// (`reach` 1 or 2).
fn check(dim: Dim, cells: [usize; 3], size: f64, reach: usize, n: usize, nb: usize, seed: u64) {
    let Some(ctx) = gpu_context() else {
        return;
    };
    let mut rng = Rng(seed);
    let hi = [0, 1, 2].map(|k| cells[k] as f64 * size - 0.25 * size);
    let mut pos = Vec::with_capacity(n);
    for i in 0..n {
        // Inside a half cell, a margin of 1% of it from its faces (f32 and f64 agree on the
        // cell of either layout); every 50th particle outside the grid, where both clamp.
        let mut p = [0.0; 3];
        for (k, pk) in p.iter_mut().enumerate() {
            let c = (rng.next() * (2 * cells[k]) as f64).floor();
            *pk = (c + 0.01 + 0.98 * rng.next()) * 0.5 * size;
            if i % 50 == 7 {
                *pk = if rng.next() < 0.5 {
                    -0.3 * size
                } else {
                    hi[k] + 2.0 * size
                };
            }
        }
        if dim == Dim::Two {
            p[1] = 0.0;
        }
        pos.push(p);
    }
    let state = ParticleState {
        idp: (0..n as u32).collect(),
        pos: pos.clone(),
        vel: vec![[0.0; 3]; n],
        rho: vec![1000.0; n],
        nb,
    };
    let domain = ([0.0; 3], hi);
    let h = 0.5 * size;
    let layout = CellLayout::for_search(domain.0, domain.1, size, n, dim);
    let mut grid = CellGrid::with_layout(domain.0, layout, dim);
    let mut expected_dims = cells.map(|c| c * reach);
    if dim == Dim::Two {
        expected_dims[1] = 1;
    }
    assert_eq!(layout.reach, reach, "the layout of the test");
    assert_eq!(grid.dims(), expected_dims, "the grid of the test");
    let perm = grid.sort(&pos, nb);
    let mut gpu = GpuBackend::with_context(ctx, scheme(dim, h), state, Vec::new(), domain)
        .expect("the GPU backend starts");
    let (starts, ids) = gpu.sorted_cells().expect("the GPU sorts");
    let nc = grid.ncells();
    let mut expected = grid.bound_starts.clone();
    expected.extend_from_slice(&grid.fluid_starts[1..]);
    assert_eq!(starts.len(), 2 * nc + 1);
    let first_bad = (0..starts.len()).find(|&k| starts[k] != expected[k]);
    assert!(
        first_bad.is_none(),
        "{dim:?}: cell starts differ from key {first_bad:?}"
    );
    // The same particles in the same order: the GPU puts each cell's slice in old-index order,
    // which makes it the CPU's stable counting sort (ids are 0..n in the original order).
    let first_bad = (0..ids.len()).find(|&k| ids[k] != perm[k]);
    assert!(
        first_bad.is_none(),
        "{dim:?}: the sorted order differs from the CPU's from index {first_bad:?}"
    );
    // Sorting again keeps the same cells (the state is now in cell order).
    let (again, _) = gpu.sorted_cells().expect("the GPU sorts");
    assert_eq!(again, starts);
}

#[test]
fn gpu_sort_matches_the_cell_grid_2d() {
    check(Dim::Two, [23, 1, 17], 0.1, 1, 3000, 700, 1);
}

#[test]
fn gpu_sort_matches_the_cell_grid_of_half_cells_2d() {
    check(Dim::Two, [10, 1, 8], 0.1, 2, 3000, 700, 4);
}

#[test]
fn gpu_sort_matches_the_cell_grid_of_half_cells_3d() {
    check(Dim::Three, [6, 5, 4], 0.05, 2, 6000, 1500, 5);
}

#[test]
fn gpu_sort_matches_the_cell_grid_3d() {
    check(Dim::Three, [13, 11, 9], 0.05, 1, 6000, 1500, 2);
}

#[test]
fn gpu_sort_matches_the_cell_grid_with_a_three_level_scan() {
    // 2·ncells + 1 = 1 404 001 keys: 1372 blocks of 1024, then 2, then 1.
    check(Dim::Three, [130, 60, 90], 0.02, 1, 40_000, 9_000, 3);
}

#[test]
fn gpu_refuses_a_case_too_large_for_the_adapter_before_allocating_it() {
    let Some(ctx) = gpu_context() else {
        return;
    };
    // 10 m cube with h = 0.1 mm: 1.25·10¹⁴ cells, far beyond any buffer.
    let state = ParticleState {
        idp: vec![0, 1],
        pos: vec![[1.0; 3], [2.0; 3]],
        vel: vec![[0.0; 3]; 2],
        rho: vec![1000.0; 2],
        nb: 1,
    };
    let err = match GpuBackend::with_context(
        ctx,
        scheme(Dim::Three, 1e-4),
        state,
        Vec::new(),
        ([0.0; 3], [10.0; 3]),
    ) {
        Ok(_) => panic!("a case of 10¹⁴ cells was accepted"),
        Err(e) => format!("{e:#}"),
    };
    assert!(
        err.contains("does not fit the GPU") && err.contains("MiB") && err.contains("cells"),
        "{err}"
    );
}

/// The issue's memory target on the anchor configuration (the bundled SPHERIC-2 dam break: DBC,
/// Verlet, Wendland, artificial viscosity, Molteni), here at dp = 0.04 m: at most 120 bytes per
/// particle on the device, cells and all, because the sort reorders through arrays that are dead
/// while it runs instead of a scratch copy of each. And the estimate that decides whether a case
/// fits the adapter is an upper bound of what is allocated, within 4 KiB.
#[test]
fn gpu_memory_per_particle_is_within_120_bytes_and_the_estimate_bounds_it() {
    let Some(ctx) = gpu_context() else {
        return;
    };
    let xml = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("cases/spheric2_dambreak3d/Spheric2_Def.xml"),
    )
    .expect("the bundled SPHERIC-2 case")
    .replacen(r#"dp="0.02""#, r#"dp="0.04""#, 1);
    let dir = temp_dir("gpu-memory");
    let (_, s) = processed_setup(&dir, "Spheric2", &xml);
    let n = s.state.len() as u64;
    let layout = CellLayout::for_search(
        s.domain.0,
        s.domain.1,
        2.0 * s.scheme.h,
        s.state.len(),
        s.scheme.dim,
    );
    assert_eq!(
        layout.reach, 2,
        "the dam break's grid is dense enough for cells of h"
    );
    let ncells = layout.ncells();
    let estimate = estimate_bytes(&s.scheme, n, ncells, 0, 0);
    let backend = GpuBackend::with_context(ctx, s.scheme, s.state, s.bodies, s.domain)
        .expect("the GPU backend starts");
    let bytes = backend.memory_bytes();
    let per = bytes as f64 / n as f64;
    eprintln!(
        "{n} particles, {ncells} cells: {bytes} bytes ({per:.1} per particle), estimate {estimate}"
    );
    assert!(n > 10_000, "{n} particles");
    assert!(per <= 120.0, "{per:.1} bytes per particle");
    assert!(
        bytes <= estimate && estimate <= bytes + 4096,
        "estimate {estimate} against {bytes} allocated"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
