//! The counting sort of [`crate::solver::grid::CellGrid`] on the GPU (`shaders/grid.wgsl`,
//! `shaders/scan.wgsl`): histogram of the cell keys with atomic counts, exclusive prefix scan
//! of the counts into the cell starts, scatter into the permutation, reorder of every particle
//! array through it.

use super::context::GpuContext;
use super::kernels::{
    self, module, storage, uniform, Access, Kernel, COMMON_WGSL, GRID_WGSL, SCAN_WGSL, WG,
};
use super::timing::Timer;

/// Values scanned per workgroup (`SCAN_BLOCK` of scan.wgsl), by `SCAN_WG` threads.
const SCAN_BLOCK: u32 = 1024;
const SCAN_WG: u32 = 256;

/// The particle arrays the sort reorders, and the uniform of the run.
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
    tmp: Vec<wgpu::Buffer>,
    levels: Vec<ScanLevel>,
    cell_keys: Kernel,
    scatter: Kernel,
    reorder_state: Kernel,
    reorder_aux: Kernel,
    reorder_oldp: Option<Kernel>,
    reorder_adv: Option<Kernel>,
}

/// Bytes the sort allocates for `cap` particles and `ncells` cells (`adv`: with advanced
/// shifting's state).
pub fn sort_bytes(cap: u64, ncells: u64, symplectic: bool, adv: bool) -> u64 {
    let nkeys = 2 * ncells + 1;
    let per_particle =
        4 * 3 + 16 + 16 + 4 + 16 + if symplectic { 16 } else { 0 } + if adv { 20 } else { 0 };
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
        let tmp_posr = storage(ctx, "reorder posr", 16 * n);
        let tmp_velp = storage(ctx, "reorder velp", 16 * n);
        let tmp_idp = storage(ctx, "reorder idp", 4 * n);
        let tmp_oldv = storage(ctx, "reorder oldv", 16 * n);
        let tmp_oldp = storage(
            ctx,
            "reorder oldp",
            if inp.oldp.is_some() { 16 * n } else { 16 },
        );
        let adv_bytes = |b: u64| if inp.adv.is_some() { b * n } else { 16 };
        let tmp_adv_vel = storage(ctx, "reorder shifting velocities", adv_bytes(16));
        let tmp_fstype = storage(ctx, "reorder surface types", adv_bytes(4));
        let grid = module(ctx, "grid.wgsl", &[COMMON_WGSL, GRID_WGSL])?;
        let p = inp.params;
        let k = |entry: &str, b: &[(u32, Access, &wgpu::Buffer)]| {
            kernels::kernel(ctx, &grid, entry, entry.to_string(), WG, &[], b)
        };
        use Access::{Read, Uniform, Write};
        let cell_keys = k(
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
            &[
                (0, Uniform, p),
                (2, Write, &keys),
                (3, Write, &rank),
                (5, Read, &starts),
                (6, Write, &perm),
            ],
        )?;
        let reorder_state = k(
            "reorder_state",
            &[
                (0, Uniform, p),
                (1, Read, inp.posr),
                (6, Write, &perm),
                (7, Read, inp.velp),
                (8, Read, inp.idp),
                (9, Write, &tmp_posr),
                (10, Write, &tmp_velp),
                (11, Write, &tmp_idp),
            ],
        )?;
        let reorder_aux = k(
            "reorder_aux",
            &[
                (0, Uniform, p),
                (6, Write, &perm),
                (12, Read, inp.oldv),
                (14, Write, &tmp_oldv),
            ],
        )?;
        let reorder_oldp = match inp.oldp {
            Some(oldp) => Some(k(
                "reorder_oldp",
                &[
                    (0, Uniform, p),
                    (6, Write, &perm),
                    (13, Read, oldp),
                    (15, Write, &tmp_oldp),
                ],
            )?),
            None => None,
        };
        let reorder_adv = match inp.adv {
            Some((vel, types)) => Some(k(
                "reorder_adv",
                &[
                    (0, Uniform, p),
                    (6, Write, &perm),
                    (16, Read, vel),
                    (17, Read, types),
                    (18, Write, &tmp_adv_vel),
                    (19, Write, &tmp_fstype),
                ],
            )?),
            None => None,
        };
        let levels = scan_levels(ctx, &counts, &starts, nkeys)?;
        Ok(GpuSort {
            nkeys,
            keys,
            rank,
            counts,
            starts,
            perm,
            tmp: vec![
                tmp_posr,
                tmp_velp,
                tmp_idp,
                tmp_oldv,
                tmp_oldp,
                tmp_adv_vel,
                tmp_fstype,
            ],
            levels,
            cell_keys,
            scatter,
            reorder_state,
            reorder_aux,
            reorder_oldp,
            reorder_adv,
        })
    }

    /// The names of the kernels, for the run log and the timer.
    pub fn kernel_names(&self) -> Vec<&str> {
        let mut v = vec![self.cell_keys.name.as_str(), "scan_blocks", "add_offsets"];
        v.extend([
            self.scatter.name.as_str(),
            self.reorder_state.name.as_str(),
            self.reorder_aux.name.as_str(),
        ]);
        if let Some(k) = &self.reorder_oldp {
            v.push(k.name.as_str());
        }
        if let Some(k) = &self.reorder_adv {
            v.push(k.name.as_str());
        }
        v
    }

    /// Records the sort of `n` particles: afterwards the particle arrays of `inp` are in cell
    /// order and [`GpuSort::starts`] holds the cell starts.
    pub fn record(
        &self,
        enc: &mut wgpu::CommandEncoder,
        timer: &mut Timer,
        n: u32,
        max_dim: u32,
        inp: &SortInputs,
    ) {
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
        timer.dispatch(enc, &self.reorder_state, n, max_dim);
        timer.dispatch(enc, &self.reorder_aux, n, max_dim);
        let n = u64::from(n);
        enc.copy_buffer_to_buffer(&self.tmp[0], 0, inp.posr, 0, 16 * n);
        enc.copy_buffer_to_buffer(&self.tmp[1], 0, inp.velp, 0, 16 * n);
        enc.copy_buffer_to_buffer(&self.tmp[2], 0, inp.idp, 0, (4 * n).next_multiple_of(4));
        enc.copy_buffer_to_buffer(&self.tmp[3], 0, inp.oldv, 0, 16 * n);
        if let (Some(k), Some(oldp)) = (&self.reorder_oldp, inp.oldp) {
            timer.dispatch(enc, k, n as u32, max_dim);
            enc.copy_buffer_to_buffer(&self.tmp[4], 0, oldp, 0, 16 * n);
        }
        if let (Some(k), Some((vel, types))) = (&self.reorder_adv, inp.adv) {
            timer.dispatch(enc, k, n as u32, max_dim);
            enc.copy_buffer_to_buffer(&self.tmp[5], 0, vel, 0, 16 * n);
            enc.copy_buffer_to_buffer(&self.tmp[6], 0, types, 0, (4 * n).next_multiple_of(4));
        }
    }

    /// Number of keys (`2·ncells + 1`): the length of [`GpuSort::starts`].
    pub fn nkeys(&self) -> u32 {
        self.nkeys
    }

    /// Bytes of the sort's buffers.
    pub fn bytes(&self) -> u64 {
        let mut b = self.keys.size()
            + self.rank.size()
            + self.counts.size()
            + self.starts.size()
            + self.perm.size();
        b += self.tmp.iter().map(|t| t.size()).sum::<u64>();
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
