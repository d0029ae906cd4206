//! The counting sort of [`crate::solver::grid::CellGrid`] on the GPU (`shaders/grid.wgsl`,
//! `shaders/scan.wgsl`): histogram of the cell keys with atomic counts, exclusive prefix scan
//! of the counts into the cell starts, scatter into the permutation, each cell's slice put in
//! old-index order (so the sort is stable, as the CPU's, and a run reproducible whatever order
//! the atomics were taken in), reorder of every particle array through it.
//!
//! The reorder needs no array of its own: each particle array is gathered into a scratch array
//! that is dead while the sort runs (the accelerations for vec4 arrays, which every force
//! evaluation rewrites before reading; the sort keys for u32 arrays, consumed by the scatter)
//! and copied back. That keeps the sort at 12 bytes per particle (keys, ranks, permutation)
//! where a scratch copy of every array took 64 or more.

use super::context::GpuContext;
use super::kernels::{
    self, module, storage, uniform, Access, Kernel, COMMON_WGSL, GRID_WGSL, SCAN_WGSL, WG,
};
use super::timing::Timer;

/// Values scanned per workgroup (`SCAN_BLOCK` of scan.wgsl), by `SCAN_WG` threads.
const SCAN_BLOCK: u32 = 1024;
const SCAN_WG: u32 = 256;

/// The particle arrays the sort reorders, the scratch it reorders them through, and the uniform
/// of the run.
pub struct SortInputs<'a> {
    /// The run's `Params`.
    pub params: &'a wgpu::Buffer,
    /// Positions and densities.
    pub posr: &'a wgpu::Buffer,
    /// Velocities and pressures.
    pub velp: &'a wgpu::Buffer,
    /// Ids.
    pub idp: &'a wgpu::Buffer,
    /// The integrator's v and ρ.
    pub oldv: &'a wgpu::Buffer,
    /// The symplectic predictor's start positions (`None` for Verlet).
    pub oldp: Option<&'a wgpu::Buffer>,
    /// Advanced shifting's shifting velocities and surface types (`None` without `Shifting=4`).
    pub adv: Option<(&'a wgpu::Buffer, &'a wgpu::Buffer)>,
    /// A vec4 array of at least as many elements as particles whose content is dead while the
    /// sort runs (the accelerations).
    pub scratch: &'a wgpu::Buffer,
}

/// The reorder of one particle array: its gather into the scratch, and the copy back.
struct Reorder {
    kernel: Kernel,
    /// The scratch the gather writes.
    from: wgpu::Buffer,
    /// The array copied back into.
    to: wgpu::Buffer,
    /// Bytes per particle.
    size: u64,
}

/// One level of the prefix scan.
struct ScanLevel {
    blocks: u32,
    scan: Kernel,
    /// Adds the scanned block totals of the next level (absent on the last level).
    add: Option<Kernel>,
    /// The level's uniform, block totals and (above level 0) output, kept alive.
    buffers: Vec<wgpu::Buffer>,
}

/// The buffers and kernels of the sort.
pub struct GpuSort {
    /// Cell keys of the two groups (`2·ncells + 1` entries, the last one always 0).
    nkeys: u32,
    keys: wgpu::Buffer,
    rank: wgpu::Buffer,
    counts: wgpu::Buffer,
    /// The cell starts: `starts[k]` = first sorted index of key k (`2·ncells + 1` entries).
    pub starts: wgpu::Buffer,
    perm: wgpu::Buffer,
    levels: Vec<ScanLevel>,
    cell_keys: Kernel,
    scatter: Kernel,
    /// Sorts each key's slice of the permutation by old index (a stable sort).
    stable_cells: Kernel,
    /// One per particle array, in the order they are recorded.
    reorders: Vec<Reorder>,
}

/// Bytes the sort allocates for `cap` particles and `ncells` cells (the reorder borrows its
/// scratch).
pub fn sort_bytes(cap: u64, ncells: u64) -> u64 {
    let nkeys = 2 * ncells + 1;
    let per_particle = 4 * 3;
    let mut scan = 0;
    let mut len = nkeys;
    while len > u64::from(SCAN_BLOCK) {
        len = len.div_ceil(u64::from(SCAN_BLOCK));
        scan += 8 * len;
    }
    cap * per_particle + 8 * nkeys + scan + 16
}

impl GpuSort {
    /// The sort of up to `cap` particles over `ncells` cells per group.
    pub fn new(ctx: &GpuContext, cap: u32, ncells: u32, inp: &SortInputs) -> anyhow::Result<Self> {
        let nkeys = 2 * ncells + 1;
        let n = u64::from(cap);
        let keys = storage(ctx, "sort keys", 4 * n);
        let rank = storage(ctx, "sort ranks", 4 * n);
        let counts = storage(ctx, "cell counts", 4 * u64::from(nkeys));
        let starts = storage(ctx, "cell starts", 4 * u64::from(nkeys));
        let perm = storage(ctx, "permutation", 4 * n);
        let grid = module(ctx, "grid.wgsl", &[COMMON_WGSL, GRID_WGSL])?;
        let p = inp.params;
        let k = |entry: &str, name: &str, b: &[(u32, Access, &wgpu::Buffer)]| {
            kernels::kernel(ctx, &grid, entry, name.to_string(), WG, &[], b)
        };
        use Access::{Read, Uniform, Write};
        let cell_keys = k(
            "cell_keys",
            "cell_keys",
            &[
                (0, Uniform, p),
                (1, Read, inp.posr),
                (2, Write, &keys),
                (3, Write, &rank),
                (4, Write, &counts),
            ],
        )?;
        let scatter = k(
            "scatter",
            "scatter",
            &[
                (0, Uniform, p),
                (2, Write, &keys),
                (3, Write, &rank),
                (5, Read, &starts),
                (6, Write, &perm),
            ],
        )?;
        let stable_cells = k(
            "stable_cells",
            "stable_cells",
            &[(0, Uniform, p), (5, Read, &starts), (6, Write, &perm)],
        )?;
        let mut arrays: Vec<(&str, &wgpu::Buffer, u64)> = vec![
            ("reorder_posr", inp.posr, 16),
            ("reorder_velp", inp.velp, 16),
            ("reorder_idp", inp.idp, 4),
            ("reorder_oldv", inp.oldv, 16),
        ];
        if let Some(oldp) = inp.oldp {
            arrays.push(("reorder_oldp", oldp, 16));
        }
        if let Some((vel, types)) = inp.adv {
            arrays.push(("reorder_adv_vel", vel, 16));
            arrays.push(("reorder_adv_types", types, 4));
        }
        anyhow::ensure!(
            inp.scratch.size() >= 16 * n,
            "the sort's scratch holds {} bytes, {} particles need {}",
            inp.scratch.size(),
            n,
            16 * n
        );
        let reorders = arrays
            .into_iter()
            .map(|(name, array, size)| {
                let (entry, from) = if size == 16 {
                    ("gather4", inp.scratch)
                } else {
                    ("gather1", &keys)
                };
                let dst = if size == 16 { 8 } else { 2 };
                let src = if size == 16 { 7 } else { 9 };
                let kernel = k(
                    entry,
                    name,
                    &[
                        (0, Uniform, p),
                        (6, Write, &perm),
                        (src, Read, array),
                        (dst, Write, from),
                    ],
                )?;
                Ok(Reorder {
                    kernel,
                    from: from.clone(),
                    to: array.clone(),
                    size,
                })
            })
            .collect::<anyhow::Result<Vec<_>>>()?;
        let levels = scan_levels(ctx, &counts, &starts, nkeys)?;
        Ok(GpuSort {
            nkeys,
            keys,
            rank,
            counts,
            starts,
            perm,
            levels,
            cell_keys,
            scatter,
            stable_cells,
            reorders,
        })
    }

    /// The names of the kernels, for the run log and the timer.
    pub fn kernel_names(&self) -> Vec<&str> {
        let mut v = vec![
            self.cell_keys.name.as_str(),
            "scan_blocks",
            "add_offsets",
            self.scatter.name.as_str(),
            self.stable_cells.name.as_str(),
        ];
        v.extend(self.reorders.iter().map(|r| r.kernel.name.as_str()));
        v
    }

    /// Records the sort of `n` particles: afterwards the particle arrays are in cell order and
    /// [`GpuSort::starts`] holds the cell starts.
    pub fn record(&self, enc: &mut wgpu::CommandEncoder, timer: &mut Timer, n: u32, max_dim: u32) {
        if n == 0 {
            return;
        }
        enc.clear_buffer(&self.counts, 0, None);
        timer.dispatch(enc, &self.cell_keys, n, max_dim);
        for l in &self.levels {
            timer.dispatch(enc, &l.scan, l.blocks * SCAN_WG, max_dim);
        }
        for l in self.levels.iter().rev() {
            if let Some(add) = &l.add {
                timer.dispatch(enc, add, l.blocks * SCAN_WG, max_dim);
            }
        }
        timer.dispatch(enc, &self.scatter, n, max_dim);
        timer.dispatch(enc, &self.stable_cells, self.nkeys - 1, max_dim);
        for r in &self.reorders {
            timer.dispatch(enc, &r.kernel, n, max_dim);
            let bytes = (r.size * u64::from(n)).next_multiple_of(4);
            enc.copy_buffer_to_buffer(&r.from, 0, &r.to, 0, bytes);
        }
    }

    /// Number of keys (`2·ncells + 1`): the length of [`GpuSort::starts`].
    pub fn nkeys(&self) -> u32 {
        self.nkeys
    }

    /// Bytes of the sort's buffers.
    pub fn bytes(&self) -> u64 {
        let b = self.keys.size()
            + self.rank.size()
            + self.counts.size()
            + self.starts.size()
            + self.perm.size();
        b + self
            .levels
            .iter()
            .flat_map(|l| l.buffers.iter())
            .map(|t| t.size())
            .sum::<u64>()
    }
}

/// The levels of the exclusive scan of `counts` (`len` values) into `starts`.
fn scan_levels(
    ctx: &GpuContext,
    counts: &wgpu::Buffer,
    starts: &wgpu::Buffer,
    len: u32,
) -> anyhow::Result<Vec<ScanLevel>> {
    let scan = module(ctx, "scan.wgsl", &[SCAN_WGSL])?;
    // Level l scans `input` (len values) into `output`, block totals into `sums`.
    struct Plan {
        blocks: u32,
        uniform: wgpu::Buffer,
        sums: wgpu::Buffer,
        output: Option<wgpu::Buffer>,
    }
    let mut plans: Vec<Plan> = Vec::new();
    let mut l = len;
    loop {
        let blocks = l.div_ceil(SCAN_BLOCK).max(1);
        let params = [l, 0, 0, 0];
        plans.push(Plan {
            blocks,
            uniform: uniform(ctx, "scan level", bytemuck::cast_slice(&params)),
            sums: storage(ctx, "scan sums", 4 * u64::from(blocks)),
            output: (!plans.is_empty()).then(|| storage(ctx, "scan output", 4 * u64::from(l))),
        });
        if blocks == 1 {
            break;
        }
        l = blocks;
    }
    let mut levels = Vec::new();
    for i in 0..plans.len() {
        let input = if i == 0 { counts } else { &plans[i - 1].sums };
        let output = plans[i].output.as_ref().unwrap_or(starts);
        let p = &plans[i];
        let scan_k = kernels::kernel(
            ctx,
            &scan,
            "scan_blocks",
            "scan_blocks".into(),
            SCAN_WG,
            &[],
            &[
                (0, Access::Uniform, &p.uniform),
                (1, Access::Read, input),
                (2, Access::Write, output),
                (3, Access::Write, &p.sums),
            ],
        )?;
        let add = match plans.get(i + 1) {
            Some(next) => Some(kernels::kernel(
                ctx,
                &scan,
                "add_offsets",
                "add_offsets".into(),
                SCAN_WG,
                &[],
                &[
                    (0, Access::Uniform, &p.uniform),
                    (2, Access::Write, output),
                    (4, Access::Read, next.output.as_ref().unwrap_or(starts)),
                ],
            )?),
            None => None,
        };
        levels.push(ScanLevel {
            blocks: p.blocks,
            scan: scan_k,
            add,
            buffers: Vec::new(),
        });
    }
    // Keep every level's buffers alive with the levels.
    for (lvl, p) in levels.iter_mut().zip(plans) {
        lvl.buffers.push(p.uniform);
        lvl.buffers.push(p.sums);
        if let Some(o) = p.output {
            lvl.buffers.push(o);
        }
    }
    Ok(levels)
}
