//! The GPU backend: wgpu (Vulkan) compute shaders in f32, the particle arrays resident on the
//! device for the whole run.
//!
//! A step is the CPU backend's step (see [`crate::backend::cpu`]) kernel for kernel: the
//! counting sort of [`grid`], pressures, the neighbour passes of `shaders/forces.wgsl` (each pair
//! term a WGSL twin of [`crate::physics::pair`]), the maxima of the dt rule reduced on the
//! device and read back (three floats per force evaluation), Δt chosen on the host with
//! [`crate::physics::integrate::variable_dt`], the update of `shaders/integrate.wgsl` with the
//! exclusion test fused in, and the moving bodies. A Verlet case without moving bodies chooses
//! Δt on the device instead (`verlet_dt`, the same rule in f32) and runs its step in one
//! submission, Δt read back with the excluded count: one wait per step instead of two. Only a step that excluded particles reads the
//! state back, removes them and uploads the rest.
//!
//! Positions are stored relative to the domain origin (the grid's corner), in f32. Which terms
//! exist is fixed per case by WGSL override constants (kernel, viscosity, density diffusion,
//! dimension, integer γ), so a scene's pipelines hold only its own terms; [`GpuBackend::kernels`]
//! lists what was compiled.

pub mod accinput;
pub mod context;
pub mod grid;
pub mod kernels;
mod mdbc;
mod shifting_adv;
pub mod timing;

use std::time::{Duration, Instant};

use anyhow::Context as _;
use bytemuck::{Pod, Zeroable};

use super::{Backend, PoseSource, StepReport};
use crate::backend::cpu::pair_consts;
use crate::physics::integrate;
use crate::physics::kernels::{Dim, Kernel as SphKernel, KernelKind};
use crate::physics::scheme::{Diffusion, Integrator, Scheme, Viscosity};
use crate::physics::shifting::ShiftMode;
use crate::solver::grid::CellLayout;
use crate::solver::state::{Excluded, MovingBody, OutReason, ParticleState};
pub use context::GpuContext;
use grid::{GpuSort, SortInputs};
use kernels::{module, storage, uniform, Access, Kernel, WG};
use timing::Timer;

/// The run's constants as the shaders see them (`Params` of common.wgsl).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct GpuParams {
    n: u32,
    nb: u32,
    ncells: u32,
    nx: u32,
    ny: u32,
    nz: u32,
    two_d: u32,
    nbody_ids: u32,
    inv_cell: f32,
    support2: f32,
    eta2: f32,
    mass_bound: f32,
    mass_fluid: f32,
    visc_fluid: f32,
    visc_bound: f32,
    nu_fluid: f32,
    ddt_2h_cs0: f32,
    ddt_h_cs0: f32,
    rho0: f32,
    inv_gamma: f32,
    gz: f32,
    inv_wdp: f32,
    b_tait: f32,
    gamma: f32,
    k_inv_h: f32,
    k_a: f32,
    k_b: f32,
    move_lim: f32,
    rhop_min: f32,
    rhop_max: f32,
    sps_smag: f32,
    sps_blin: f32,
    reach: u32,
    pad: [u32; 3],
    gravity: [f32; 4],
    domain_hi: [f32; 4],
    peri_inc: [[f32; 4]; 3],
    peri_range: [[f32; 4]; 3],
}

/// The values of one step (`Step` of integrate.wgsl and bodies.wgsl).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct GpuStep {
    dt: f32,
    dt_vel: f32,
    euler: u32,
    pad: u32,
}

/// A body pose for positions relative to the origin (`Pose` of bodies.wgsl).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct GpuPose {
    rows: [[f32; 4]; 3],
    moving: u32,
    pad: [u32; 3],
}

/// Bytes of the result buffer: max |ace|, max |v|, max visc, excluded count (u32 each), padded.
const RED_BYTES: u64 = 32;

/// The particle arrays on the device.
struct Particles {
    posr: wgpu::Buffer,
    velp: wgpu::Buffer,
    oldv: wgpu::Buffer,
    oldp: Option<wgpu::Buffer>,
    idp: wgpu::Buffer,
    ace: wgpu::Buffer,
    visc: wgpu::Buffer,
    grad: wgpu::Buffer,
    shift: wgpu::Buffer,
    tau: wgpu::Buffer,
    flags: wgpu::Buffer,
    red: wgpu::Buffer,
    body_of: wgpu::Buffer,
    pos0: wgpu::Buffer,
    poses: wgpu::Buffer,
    /// mDBC: the current ghost offset of every boundary id (one element under DBC).
    ghost: wgpu::Buffer,
    /// mDBC: the ghost offsets at t = 0.
    ghost0: wgpu::Buffer,
    /// mDBC2: per boundary id, the tangential wall velocity and the pair mass (one element
    /// otherwise).
    wall: wgpu::Buffer,
    /// mDBC2: per boundary id, the motion acceleration (one element otherwise).
    mace: wgpu::Buffer,
    /// mDBC2 `NoPenetration`: per particle, the velocity corrections (one element otherwise).
    nopen: wgpu::Buffer,
    /// Advanced shifting: the surface type of every particle (one element otherwise).
    fstype: wgpu::Buffer,
    /// Advanced shifting: the normal and type after the umbrella test (one element otherwise).
    fsn: wgpu::Buffer,
    /// Advanced shifting: the shifting velocity δu of every particle (one element otherwise).
    adv_vel: wgpu::Buffer,
    params: wgpu::Buffer,
    step: wgpu::Buffer,
    staging: wgpu::Buffer,
}

/// The kernels of a step.
struct Kernels {
    mdbc: Option<Kernel>,
    pressure: Kernel,
    gradient: Option<Kernel>,
    sps: Option<Kernel>,
    fluid: Kernel,
    nopen: Option<Kernel>,
    shift: Option<Kernel>,
    bound: Kernel,
    reduce: Kernel,
    verlet: Option<Kernel>,
    /// Verlet without moving bodies and with a variable Δt: Δt chosen on the device.
    verlet_dt: Option<Kernel>,
    predict: Option<Kernel>,
    correct: Option<Kernel>,
    bodies: Option<Kernel>,
    adv: Option<shifting_adv::AdvPasses>,
}

/// Which force evaluation of a step is recorded: advanced shifting does different work in each
/// (the CPU backend's `Stage`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    /// The symplectic predictor: the free-surface pre-loop and the shifting velocities first.
    Predictor,
    /// The symplectic corrector: the provisional surface types after the forces.
    Corrector,
    /// A Verlet step.
    Other,
}

/// The GPU backend.
pub struct GpuBackend {
    ctx: GpuContext,
    scheme: Scheme,
    params: GpuParams,
    origin: [f64; 3],
    n: u32,
    nb: u32,
    nbodies: usize,
    /// The pose last applied to each body (rows of x = R·x0 + t relative to the origin, in f64),
    /// from which the velocity pose of the next step is differenced.
    applied: Vec<[[f64; 4]; 3]>,
    /// Whether `applied` holds the poses the particles stand at (set on the first step).
    applied_known: bool,
    buf: Particles,
    sort: GpuSort,
    k: Kernels,
    acc: Option<accinput::AccPass>,
    forces_module: wgpu::ShaderModule,
    constants: Vec<(&'static str, f64)>,
    timer: Timer,
    verlet_step: u32,
    symplectic_dt: f64,
    /// Advanced shifting: whether a corrector has set the provisional types (no pre-loop in the
    /// first step).
    adv_primed: bool,
    max_dim: u32,
    bytes: u64,
    /// The cells of the neighbour search.
    layout: CellLayout,
}

/// What the backend needs per particle and per cell on the device, in bytes.
pub fn estimate_bytes(
    scheme: &Scheme,
    particles: u64,
    ncells: u64,
    body_ids: u64,
    bodies: u64,
) -> u64 {
    let symplectic = scheme.integrator == Integrator::Symplectic;
    let renorm = scheme.diffusion == Diffusion::Renormalised;
    let per = 16
        + 16
        + 16
        + 4
        + 16
        + 4
        + 4
        + if symplectic { 16 } else { 0 }
        + if renorm { 16 } else { 0 }
        + if scheme.shifting.is_some() { 16 } else { 0 }
        + if scheme.sps.is_some() { 32 } else { 0 }
        + if no_penetration(scheme) { 16 } else { 0 }
        + if scheme.shifting_adv.is_some() { 36 } else { 0 };
    let walls = scheme.mdbc.as_ref().map_or(0, |m| {
        let slots = if m.is_mdbc2() { 64 } else { 32 };
        slots * m.ghost0.len() as u64
    });
    particles * per
        + walls
        + grid::sort_bytes(particles, ncells)
        + body_ids * 20
        + bodies * 64
        + 512
}

fn mib(b: u64) -> f64 {
    b as f64 / (1024.0 * 1024.0)
}

/// The WGSL override constants of a scheme, and the names of its choices.
fn scheme_constants(s: &Scheme) -> (Vec<(&'static str, f64)>, [String; 4]) {
    let kernel = match s.kernel {
        KernelKind::Wendland => 0.0,
        KernelKind::CubicSpline => 1.0,
    };
    let visc = match s.viscosity {
        Viscosity::Artificial { .. } => 0.0,
        Viscosity::Laminar { .. } if s.sps.is_some() => 2.0,
        Viscosity::Laminar { .. } => 1.0,
    };
    let ddt = match s.diffusion {
        Diffusion::None => 0.0,
        Diffusion::Molteni if s.mdbc.is_some() => 5.0,
        Diffusion::Molteni => 1.0,
        Diffusion::Fourtakas => 2.0,
        Diffusion::FourtakasFull => 3.0,
        Diffusion::Renormalised => 4.0,
    };
    let gamma_int = if (s.gamma - s.gamma.round()).abs() < 1e-12 && (1.0..=12.0).contains(&s.gamma)
    {
        s.gamma.round()
    } else {
        0.0
    };
    let dim3 = if s.dim == Dim::Three { 1.0 } else { 0.0 };
    let names = [
        match s.kernel {
            KernelKind::Wendland => "Wendland".to_string(),
            KernelKind::CubicSpline => "cubic".to_string(),
        },
        match s.viscosity {
            Viscosity::Artificial { .. } => "artificial".to_string(),
            Viscosity::Laminar { .. } if s.sps.is_some() => "laminar+SPS".to_string(),
            Viscosity::Laminar { .. } => "laminar".to_string(),
        },
        match s.diffusion {
            Diffusion::None => "no DDT".to_string(),
            Diffusion::Molteni if s.mdbc.is_some() => "Molteni with walls".to_string(),
            Diffusion::Molteni => "Molteni".to_string(),
            Diffusion::Fourtakas => "Fourtakas".to_string(),
            Diffusion::FourtakasFull => "Fourtakas full".to_string(),
            Diffusion::Renormalised => "renormalised".to_string(),
        },
        if dim3 > 0.0 {
            "3D".to_string()
        } else {
            "2D".to_string()
        },
    ];
    (
        vec![
            ("KERNEL", kernel),
            ("VISC", visc),
            ("DDT", ddt),
            ("DIM3", dim3),
            ("GAMMA_INT", gamma_int),
            ("PERI", s.periodic.axes.len() as f64),
            ("NOPEN_DP", s.dp),
            ("WALLS", if mdbc::has_walls(s) { 1.0 } else { 0.0 }),
            (
                "SHIFT",
                match s.shifting.map(|x| x.mode) {
                    None => 0.0,
                    Some(ShiftMode::NoBound) => 1.0,
                    Some(ShiftMode::NoFixed) => 2.0,
                    Some(ShiftMode::Full) => 3.0,
                },
            ),
        ],
        names,
    )
}

/// The override constants of integrate.wgsl: the periodic axes (wrapped after the update), the
/// shifting displacement (off without shifting) and mDBC2's no-penetration correction.
fn integrate_constants(s: &Scheme) -> Vec<(&'static str, f64)> {
    let mut v = shift_constants(s);
    v.push(("PERI", s.periodic.axes.len() as f64));
    v.push(("NOPEN", if no_penetration(s) { 1.0 } else { 0.0 }));
    v
}

/// Whether the scheme has mDBC2's no-penetration correction (`NoPenetration=1`).
fn no_penetration(s: &Scheme) -> bool {
    s.mdbc.as_ref().is_some_and(|m| m.no_penetration)
}

/// The shifting part of [`integrate_constants`] (with advanced shifting, the corrector's δu·Δt).
fn shift_constants(s: &Scheme) -> Vec<(&'static str, f64)> {
    if s.shifting_adv.is_some() {
        return vec![("ADV_SHIFT", 1.0)];
    }
    match s.shifting {
        Some(sh) => vec![
            ("SHIFT_ON", 1.0),
            ("SHIFT_AH", sh.coef * s.h),
            ("SHIFT_TFS", sh.tfs),
            ("SHIFT_NDIM", if s.dim == Dim::Three { 3.0 } else { 2.0 }),
            ("SHIFT_CAP", 0.1 * s.dp),
        ],
        None => Vec::new(),
    }
}

/// The advanced shifting arrays the sort permutes (`None` without `Shifting=4`).
fn adv_of<'a>(scheme: &Scheme, b: &'a Particles) -> Option<(&'a wgpu::Buffer, &'a wgpu::Buffer)> {
    scheme
        .shifting_adv
        .is_some()
        .then_some((&b.adv_vel, &b.fstype))
}

fn vec4(v: [f64; 3], w: f64) -> [f32; 4] {
    [v[0] as f32, v[1] as f32, v[2] as f32, w as f32]
}

impl GpuBackend {
    /// A backend for `state` under `scheme` on the machine's best GPU adapter; errors when there
    /// is none or when the case does not fit it.
    pub fn new(
        scheme: Scheme,
        state: ParticleState,
        bodies: Vec<MovingBody>,
        domain: ([f64; 3], [f64; 3]),
    ) -> anyhow::Result<Self> {
        let ctx = GpuContext::new()?;
        Self::with_context(ctx, scheme, state, bodies, domain)
    }

    /// As [`GpuBackend::new`] on a given device.
    pub fn with_context(
        ctx: GpuContext,
        scheme: Scheme,
        state: ParticleState,
        bodies: Vec<MovingBody>,
        domain: ([f64; 3], [f64; 3]),
    ) -> anyhow::Result<Self> {
        let np = state.len();
        anyhow::ensure!(
            state.pos.len() == np && state.vel.len() == np && state.rho.len() == np && state.nb <= np,
            "the particle state is inconsistent ({} ids, {} positions, {} velocities, {} densities, {} boundaries)",
            np,
            state.pos.len(),
            state.vel.len(),
            state.rho.len(),
            state.nb
        );
        anyhow::ensure!(
            scheme.shifting_adv.is_none() || scheme.integrator == Integrator::Symplectic,
            "advanced shifting (Shifting=4) needs the symplectic integrator (StepAlgorithm=2)"
        );
        let layout = CellLayout::for_search(domain.0, domain.1, 2.0 * scheme.h, np, scheme.dim);
        let dims = layout.dims;
        let ncells = layout.ncells();
        let nmax = bodies
            .iter()
            .map(|b| b.idp_begin as usize + b.pos0.len())
            .max()
            .unwrap_or(0);
        let symplectic = scheme.integrator == Integrator::Symplectic;
        let renorm = scheme.diffusion == Diffusion::Renormalised;
        // Does the case fit the adapter?
        let need = estimate_bytes(&scheme, np as u64, ncells, nmax as u64, bodies.len() as u64);
        let largest = [
            (16 * np as u64, "a particle array"),
            (4 * (2 * ncells + 1), "the cell starts"),
        ]
        .into_iter()
        .max_by_key(|x| x.0)
        .unwrap_or((0, ""));
        let fits_u32 =
            (np as u64) < u64::from(u32::MAX) / 2 && 2 * ncells + 1 < u64::from(u32::MAX);
        let groups = (np as u64)
            .div_ceil(u64::from(WG))
            .max((2 * ncells + 1).div_ceil(1024));
        if !fits_u32 || largest.0 > ctx.max_binding() || groups > ctx.max_workgroups() {
            anyhow::bail!(
                "the case does not fit the GPU {}: it needs about {:.1} MiB ({} particles, {} cells of {} m = {} × {} × {}); \
                 {} takes {:.1} MiB where the adapter allows {:.1} MiB per buffer (max_storage_buffer_binding_size {}, max_buffer_size {}) \
                 and {} workgroups per dispatch; run it on the CPU (-cpu) or with a larger dp",
                ctx.adapter_name(),
                mib(need),
                np,
                ncells,
                layout.size,
                dims[0],
                dims[1],
                dims[2],
                largest.1,
                mib(largest.0),
                mib(ctx.max_binding()),
                ctx.limits.max_storage_buffer_binding_size,
                ctx.limits.max_buffer_size,
                ctx.max_workgroups()
            );
        }
        let n = np as u32;
        let origin = domain.0;
        let c = pair_consts(&scheme);
        let kern = SphKernel::new(scheme.kernel, scheme.dim, scheme.h);
        let a = kern.norm();
        let k_b = match scheme.kernel {
            KernelKind::Wendland => -5.0 * a / (scheme.h * scheme.h),
            KernelKind::CubicSpline => a / (scheme.h * scheme.h),
        };
        let hi = [0, 1, 2].map(|k| domain.1[k] - domain.0[k]);
        let params = GpuParams {
            n,
            nb: state.nb as u32,
            ncells: ncells as u32,
            nx: dims[0] as u32,
            ny: dims[1] as u32,
            nz: dims[2] as u32,
            two_d: u32::from(scheme.dim == Dim::Two),
            nbody_ids: nmax as u32,
            inv_cell: (1.0 / layout.size) as f32,
            support2: c.support2 as f32,
            eta2: c.eta2 as f32,
            mass_bound: c.mass_bound as f32,
            mass_fluid: c.mass_fluid as f32,
            visc_fluid: c.visc_fluid as f32,
            visc_bound: c.visc_bound as f32,
            nu_fluid: c.nu_fluid as f32,
            ddt_2h_cs0: c.ddt_2h_cs0 as f32,
            ddt_h_cs0: c.ddt_h_cs0 as f32,
            rho0: c.rho0 as f32,
            inv_gamma: c.inv_gamma as f32,
            gz: c.gz as f32,
            inv_wdp: c.inv_wdp as f32,
            b_tait: scheme.b as f32,
            gamma: scheme.gamma as f32,
            k_inv_h: (1.0 / scheme.h) as f32,
            k_a: a as f32,
            k_b: k_b as f32,
            move_lim: scheme.move_limit() as f32,
            rhop_min: scheme.rhop_out.0 as f32,
            rhop_max: scheme.rhop_out.1 as f32,
            sps_smag: scheme.sps.map_or(0.0, |s| s.smag) as f32,
            sps_blin: scheme.sps.map_or(0.0, |s| s.blin) as f32,
            reach: layout.reach as u32,
            pad: [0; 3],
            gravity: vec4(c.gravity, 0.0),
            domain_hi: vec4(hi, 0.0),
            peri_inc: [[0.0; 4]; 3],
            peri_range: [[0.0; 4]; 3],
        };
        let mut params = params;
        for (k, a) in scheme.periodic.axes.iter().enumerate().take(3) {
            params.peri_inc[k] = vec4(a.inc, 2.0 * scheme.h);
            params.peri_range[k] = [
                (a.lo - origin[a.axis]) as f32,
                (a.hi - origin[a.axis]) as f32,
                a.axis as f32,
                0.0,
            ];
        }
        let scope = ctx.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let cap = np as u64;
        let posr_host: Vec<[f32; 4]> = (0..np)
            .map(|i| vec4([0, 1, 2].map(|k| state.pos[i][k] - origin[k]), state.rho[i]))
            .collect();
        let velp_host: Vec<[f32; 4]> = (0..np).map(|i| vec4(state.vel[i], 0.0)).collect();
        let oldv_host: Vec<[f32; 4]> = (0..np).map(|i| vec4(state.vel[i], state.rho[i])).collect();
        let mut body_of = vec![u32::MAX; nmax];
        let mut pos0 = vec![[0f32; 4]; nmax];
        for (k, b) in bodies.iter().enumerate() {
            for (i, p) in b.pos0.iter().enumerate() {
                let id = b.idp_begin as usize + i;
                body_of[id] = k as u32;
                pos0[id] = vec4([0, 1, 2].map(|a| p[a] - origin[a]), 0.0);
            }
        }
        let ghost_host = mdbc::initial_ghosts(&scheme, state.nb);
        let ghost_bytes = 16 * ghost_host.len() as u64;
        let wall_host = mdbc::initial_walls(&scheme, state.nb, c.mass_bound);
        let wall_bytes = 16 * wall_host.len() as u64;
        let types_host = shifting_adv::initial_types(&scheme, np);
        let adv_len = types_host.len() as u64;
        let buf = Particles {
            posr: storage(&ctx, "posr", 16 * cap),
            velp: storage(&ctx, "velp", 16 * cap),
            oldv: storage(&ctx, "oldv", 16 * cap),
            oldp: symplectic.then(|| storage(&ctx, "oldp", 16 * cap)),
            idp: storage(&ctx, "idp", 4 * cap),
            ace: storage(&ctx, "ace", 16 * cap),
            visc: storage(&ctx, "visc", 4 * cap),
            grad: storage(&ctx, "grad", if renorm { 16 * cap } else { 16 }),
            shift: storage(
                &ctx,
                "shifting sums",
                if scheme.shifting.is_some() {
                    16 * cap
                } else {
                    16
                },
            ),
            tau: storage(
                &ctx,
                "SPS stress",
                if scheme.sps.is_some() { 32 * cap } else { 16 },
            ),
            flags: storage(&ctx, "flags", 4 * cap),
            red: storage(&ctx, "reductions", RED_BYTES),
            body_of: storage(&ctx, "body of id", 4 * nmax as u64),
            pos0: storage(&ctx, "body initial positions", 16 * nmax as u64),
            poses: storage(&ctx, "body poses", 2 * 64 * bodies.len() as u64),
            ghost: storage(&ctx, "mDBC ghost offsets", ghost_bytes),
            ghost0: storage(&ctx, "mDBC initial ghost offsets", ghost_bytes),
            wall: storage(&ctx, "mDBC2 walls", wall_bytes),
            mace: storage(&ctx, "mDBC2 motion accelerations", wall_bytes),
            nopen: storage(
                &ctx,
                "no-penetration corrections",
                if no_penetration(&scheme) {
                    16 * cap
                } else {
                    16
                },
            ),
            fstype: storage(&ctx, "surface types", 4 * adv_len),
            fsn: storage(&ctx, "surface normals", 16 * adv_len),
            adv_vel: storage(&ctx, "shifting velocities", 16 * adv_len),
            params: uniform(&ctx, "params", bytemuck::bytes_of(&params)),
            step: ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("step"),
                size: std::mem::size_of::<GpuStep>() as u64,
                usage: wgpu::BufferUsages::UNIFORM
                    | wgpu::BufferUsages::STORAGE
                    | wgpu::BufferUsages::COPY_DST
                    | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            }),
            staging: ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("step readback"),
                size: 3 * RED_BYTES,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
        };
        if let Some(e) = pollster::block_on(scope.pop()) {
            anyhow::bail!(
                "the GPU {} cannot hold the case ({} particles, about {:.1} MiB): {e}",
                ctx.adapter_name(),
                np,
                mib(need)
            );
        }
        let q = &ctx.queue;
        q.write_buffer(&buf.posr, 0, bytemuck::cast_slice(&posr_host));
        q.write_buffer(&buf.velp, 0, bytemuck::cast_slice(&velp_host));
        q.write_buffer(&buf.oldv, 0, bytemuck::cast_slice(&oldv_host));
        if let Some(oldp) = &buf.oldp {
            q.write_buffer(oldp, 0, bytemuck::cast_slice(&posr_host));
        }
        if np > 0 {
            q.write_buffer(&buf.idp, 0, bytemuck::cast_slice(&state.idp));
        }
        q.write_buffer(&buf.ghost, 0, bytemuck::cast_slice(&ghost_host));
        q.write_buffer(&buf.ghost0, 0, bytemuck::cast_slice(&ghost_host));
        q.write_buffer(&buf.wall, 0, bytemuck::cast_slice(&wall_host));
        q.write_buffer(&buf.fstype, 0, bytemuck::cast_slice(&types_host));
        if nmax > 0 {
            q.write_buffer(&buf.body_of, 0, bytemuck::cast_slice(&body_of));
            q.write_buffer(&buf.pos0, 0, bytemuck::cast_slice(&pos0));
        }
        let sort = GpuSort::new(
            &ctx,
            n,
            ncells as u32,
            &SortInputs {
                params: &buf.params,
                posr: &buf.posr,
                velp: &buf.velp,
                idp: &buf.idp,
                oldv: &buf.oldv,
                oldp: buf.oldp.as_ref(),
                adv: adv_of(&scheme, &buf),
                scratch: &buf.ace,
            },
        )?;
        let (constants, _) = scheme_constants(&scheme);
        let forces_module = module(&ctx, "forces.wgsl", &forces_parts())?;
        let k = build_kernels(
            &ctx,
            &forces_module,
            &buf,
            &sort,
            &scheme,
            !bodies.is_empty(),
        )?;
        let acc = accinput::AccPass::new(&ctx, &buf, &scheme.accinputs, scheme.gravity, origin)?;
        let mut kernel_names: Vec<String> =
            sort.kernel_names().iter().map(|s| s.to_string()).collect();
        kernel_names.extend(k.names());
        kernel_names.extend(acc.iter().map(|a| a.kernel().name.clone()));
        let refs: Vec<&str> = kernel_names.iter().map(String::as_str).collect();
        let timer = Timer::new(&ctx, &refs, &["forces", "update", "step", "exclusion"]);
        let bytes = [
            &buf.posr,
            &buf.velp,
            &buf.oldv,
            &buf.idp,
            &buf.ace,
            &buf.visc,
            &buf.grad,
            &buf.shift,
            &buf.tau,
            &buf.flags,
            &buf.red,
            &buf.body_of,
            &buf.pos0,
            &buf.poses,
            &buf.ghost,
            &buf.ghost0,
            &buf.wall,
            &buf.mace,
            &buf.nopen,
            &buf.fstype,
            &buf.fsn,
            &buf.adv_vel,
        ]
        .iter()
        .map(|b| b.size())
        .sum::<u64>()
            + buf.oldp.as_ref().map_or(0, |b| b.size())
            + sort.bytes();
        let max_dim = ctx.limits.max_compute_workgroups_per_dimension;
        let symplectic_dt = scheme.fixed_dt(0.0).unwrap_or(scheme.dt_ini);
        Ok(GpuBackend {
            ctx,
            scheme,
            params,
            origin,
            n,
            nb: state.nb as u32,
            nbodies: bodies.len(),
            applied_known: false,
            applied: vec![
                [
                    [1.0, 0.0, 0.0, 0.0],
                    [0.0, 1.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0]
                ];
                bodies.len()
            ],
            buf,
            sort,
            k,
            acc,
            forces_module,
            constants,
            timer,
            verlet_step: 0,
            symplectic_dt,
            adv_primed: false,
            max_dim,
            bytes,
            layout,
        })
    }

    /// The compiled kernels, with the terms each was specialised for.
    pub fn kernels(&self) -> Vec<String> {
        let mut v: Vec<String> = self
            .sort
            .kernel_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(self.k.names());
        v.extend(self.acc.iter().map(|a| a.kernel().name.clone()));
        v
    }

    /// Sorts the current state by cell and returns the cell starts (`2·ncells + 1` entries:
    /// `CellGrid::bound_starts` followed by `CellGrid::fluid_starts[1..]`) and the ids in sorted
    /// order (the test of the GPU sort against [`crate::solver::grid::CellGrid::sort`]).
    pub fn sorted_cells(&mut self) -> anyhow::Result<(Vec<u32>, Vec<u32>)> {
        let mut enc = self.encoder();
        self.record_sort(&mut enc);
        self.timer.resolve(&mut enc);
        self.ctx.queue.submit([enc.finish()]);
        let data = kernels::read_buffers(
            &self.ctx,
            &[
                (&self.sort.starts, 4 * u64::from(self.sort.nkeys())),
                (&self.buf.idp, 4 * u64::from(self.n)),
            ],
        )?;
        self.timer.collect(&self.ctx)?;
        Ok((
            bytemuck::pod_collect_to_vec(&data[0]),
            bytemuck::pod_collect_to_vec(&data[1]),
        ))
    }

    fn encoder(&self) -> wgpu::CommandEncoder {
        self.ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("step"),
            })
    }

    fn record_sort(&mut self, enc: &mut wgpu::CommandEncoder) {
        self.sort.record(enc, &mut self.timer, self.n, self.max_dim);
    }

    /// Records one force evaluation and its reduction, copied to `staging` at `slot`;
    /// `correct_walls`: the mDBC correction first (when the scheme has mDBC); `stage`: which
    /// evaluation of the step this is (advanced shifting's passes depend on it).
    fn record_forces(
        &mut self,
        enc: &mut wgpu::CommandEncoder,
        slot: u64,
        correct_walls: bool,
        stage: Stage,
    ) {
        let (n, nb, md) = (self.n, self.nb, self.max_dim);
        let nf = n - nb;
        let t = &mut self.timer;
        enc.clear_buffer(&self.buf.red, 0, Some(16));
        if let (true, Some(m)) = (correct_walls, &self.k.mdbc) {
            t.dispatch(enc, m, nb, md);
        }
        t.dispatch(enc, &self.k.pressure, n, md);
        if let (Some(a), Stage::Predictor, true) = (&self.k.adv, stage, self.adv_primed) {
            a.record_preloop(enc, t, nf, md);
        }
        if let Some(g) = &self.k.gradient {
            t.dispatch(enc, g, nf, md);
        }
        if let Some(s) = &self.k.sps {
            t.dispatch(enc, s, nf, md);
        }
        t.dispatch(enc, &self.k.fluid, nf, md);
        if let Some(k) = &self.k.nopen {
            t.dispatch(enc, k, nf, md);
        }
        if let Some(s) = &self.k.shift {
            t.dispatch(enc, s, nf, md);
        }
        if let (Some(a), true) = (&self.k.adv, stage != Stage::Other) {
            a.record_forces(enc, t, nf, md, stage == Stage::Corrector);
        }
        if let Some(a) = &self.acc {
            a.record(enc, t, nf, md);
        }
        t.dispatch(enc, &self.k.bound, nb, md);
        t.dispatch(enc, &self.k.reduce, n, md);
        self.record_result_copy(enc, slot);
    }

    /// Records the copy of the reduction results into result slot `slot` of the staging buffer.
    fn record_result_copy(&self, enc: &mut wgpu::CommandEncoder, slot: u64) {
        enc.copy_buffer_to_buffer(
            &self.buf.red,
            0,
            &self.buf.staging,
            slot * RED_BYTES,
            RED_BYTES,
        );
    }

    /// Submits `enc` and returns the three result slots of the staging buffer.
    fn submit_and_read(
        &mut self,
        mut enc: wgpu::CommandEncoder,
        phase: &str,
    ) -> anyhow::Result<[[u32; 8]; 3]> {
        let t0 = Instant::now();
        self.timer.resolve(&mut enc);
        self.ctx.queue.submit([enc.finish()]);
        let data = kernels::map_read(&self.ctx, &self.buf.staging, 3 * RED_BYTES)?;
        self.timer.collect(&self.ctx)?;
        self.timer.add_host(phase, t0.elapsed());
        let words: Vec<u32> = bytemuck::pod_collect_to_vec(&data);
        let mut out = [[0u32; 8]; 3];
        for (s, o) in out.iter_mut().enumerate() {
            o.copy_from_slice(&words[8 * s..8 * s + 8]);
        }
        Ok(out)
    }

    /// Δt of a step starting at `time` from a reduction slot (or the prescribed Δt), as
    /// CpuBackend::dt.
    fn dt_from(&self, red: &[u32; 8], time: f64) -> (f64, bool) {
        if let Some(dt) = self.scheme.fixed_dt(time) {
            return (dt, false);
        }
        let f = |b: u32| f64::from(f32::from_bits(b));
        let sc = &self.scheme;
        integrate::variable_dt(
            sc.cfl,
            sc.h,
            sc.cs0,
            f(red[0]),
            f(red[1]),
            f(red[2]),
            sc.dt_min,
        )
    }

    /// Writes the step uniform and the body poses at `t` = the step's end (relative to the
    /// origin), each followed by its velocity pose: the change of the pose over the step's `dt`,
    /// differenced in f64 so that a wall's velocity (and mDBC2's motion acceleration from it)
    /// carries no f32 cancellation of two nearby positions.
    fn write_step(&mut self, step: GpuStep, t: f64, dt: f64, motion: &mut dyn PoseSource) {
        self.ctx
            .queue
            .write_buffer(&self.buf.step, 0, bytemuck::bytes_of(&step));
        if self.nbodies == 0 {
            return;
        }
        if !self.applied_known {
            // The first step (of a run or of a restart): the bodies stand at their poses at the
            // step's start, where the run placed them.
            for p in motion.poses(t - dt) {
                if p.body < self.nbodies {
                    self.applied[p.body] = self.relative_rows(&p);
                }
            }
            self.applied_known = true;
        }
        let mut poses = vec![GpuPose::zeroed(); 2 * self.nbodies];
        let f32_rows = |r: [[f64; 4]; 3]| r.map(|row| row.map(|v| v as f32));
        for p in motion.poses(t) {
            if p.body >= self.nbodies {
                continue;
            }
            let rows = self.relative_rows(&p);
            let old = self.applied[p.body];
            let vrows = [0, 1, 2].map(|k| [0, 1, 2, 3].map(|c| (rows[k][c] - old[k][c]) / dt));
            self.applied[p.body] = rows;
            poses[p.body] = GpuPose {
                rows: f32_rows(rows),
                moving: 1,
                pad: [0; 3],
            };
            poses[self.nbodies + p.body] = GpuPose {
                rows: f32_rows(vrows),
                moving: 1,
                pad: [0; 3],
            };
        }
        self.ctx
            .queue
            .write_buffer(&self.buf.poses, 0, bytemuck::cast_slice(&poses));
    }

    /// The rows of x = R·x0 + t for positions relative to the origin:
    /// x = R(x0 + O) + T − O = R·x0 + (R·O + T − O).
    fn relative_rows(&self, p: &crate::solver::state::BodyPose) -> [[f64; 4]; 3] {
        let o = self.origin;
        let mut rows = [[0f64; 4]; 3];
        for (k, row) in rows.iter_mut().enumerate() {
            let r = p.rotation[k];
            let tk = r[0] * o[0] + r[1] * o[1] + r[2] * o[2] + p.translation[k] - o[k];
            *row = [r[0], r[1], r[2], tk];
        }
        rows
    }

    /// Writes the accinput terms of a step starting at `time`.
    fn write_accinputs(&self, time: f64) {
        if let Some(a) = &self.acc {
            a.write(&self.ctx, time);
        }
    }

    fn record_bodies(&mut self, enc: &mut wgpu::CommandEncoder) {
        if let Some(b) = &self.k.bodies {
            self.timer.dispatch(enc, b, self.nb, self.max_dim);
        }
    }

    /// A Verlet step in one submission, for a case without moving bodies (whose poses at the
    /// step's end need Δt on the host before the update): Δt is chosen on the device by
    /// `verlet_dt` from the reduction (or written by the host when prescribed) and read back
    /// with the excluded count, one wait per step instead of two.
    fn step_verlet_fused(&mut self, time: f64, steps: u32) -> anyhow::Result<(f64, bool, u32)> {
        self.write_accinputs(time);
        let fixed = self.scheme.fixed_dt(time);
        let dt0 = fixed.unwrap_or(0.0);
        let (euler, dt_vel) = super::verlet_substep(&mut self.verlet_step, steps, dt0);
        let step = GpuStep {
            dt: dt0 as f32,
            dt_vel: dt_vel as f32,
            euler: u32::from(euler),
            pad: 0,
        };
        self.ctx
            .queue
            .write_buffer(&self.buf.step, 0, bytemuck::bytes_of(&step));
        let mut enc = self.encoder();
        enc.clear_buffer(&self.buf.red, 0, None);
        self.record_sort(&mut enc);
        self.record_forces(&mut enc, 0, true, Stage::Other);
        if fixed.is_none() {
            let k = self.k.verlet_dt.as_ref().context("the Δt kernel")?;
            self.timer.dispatch(&mut enc, k, 1, self.max_dim);
        }
        let verlet = self.k.verlet.as_ref().context("the Verlet kernel")?;
        self.timer.dispatch(&mut enc, verlet, self.n, self.max_dim);
        let bytes = std::mem::size_of::<GpuStep>() as u64;
        enc.copy_buffer_to_buffer(&self.buf.step, 0, &self.buf.staging, RED_BYTES, bytes);
        self.record_result_copy(&mut enc, 2);
        let red = self.submit_and_read(enc, "step")?;
        let (dt, floored) = match fixed {
            Some(dt) => (dt, false),
            None => (f64::from(f32::from_bits(red[1][0])), red[1][3] != 0),
        };
        Ok((dt, floored, red[2][3]))
    }

    fn step_verlet(
        &mut self,
        time: f64,
        steps: u32,
        motion: &mut dyn PoseSource,
    ) -> anyhow::Result<(f64, bool, u32)> {
        if self.nbodies == 0 {
            return self.step_verlet_fused(time, steps);
        }
        self.write_accinputs(time);
        let mut enc = self.encoder();
        enc.clear_buffer(&self.buf.red, 0, None);
        self.record_sort(&mut enc);
        self.record_forces(&mut enc, 0, true, Stage::Other);
        let red = self.submit_and_read(enc, "forces")?;
        let (dt, floored) = self.dt_from(&red[0], time);
        let (euler, dt_vel) = super::verlet_substep(&mut self.verlet_step, steps, dt);
        self.write_step(
            GpuStep {
                dt: dt as f32,
                dt_vel: dt_vel as f32,
                euler: u32::from(euler),
                pad: 0,
            },
            time + dt,
            dt,
            motion,
        );
        let mut enc = self.encoder();
        let verlet = self.k.verlet.as_ref().context("the Verlet kernel")?;
        self.timer.dispatch(&mut enc, verlet, self.n, self.max_dim);
        self.record_bodies(&mut enc);
        self.record_result_copy(&mut enc, 2);
        let red = self.submit_and_read(enc, "update")?;
        Ok((dt, floored, red[2][3]))
    }

    fn step_symplectic(
        &mut self,
        time: f64,
        motion: &mut dyn PoseSource,
    ) -> anyhow::Result<(f64, bool, u32)> {
        let dt = self.symplectic_dt;
        self.write_step(
            GpuStep {
                dt: dt as f32,
                dt_vel: (0.5 * dt) as f32,
                euler: 0,
                pad: 0,
            },
            time + dt,
            dt,
            motion,
        );
        self.write_accinputs(time);
        let mut enc = self.encoder();
        enc.clear_buffer(&self.buf.red, 0, None);
        self.record_sort(&mut enc);
        self.record_forces(&mut enc, 0, true, Stage::Predictor);
        let predict = self.k.predict.as_ref().context("the predictor kernel")?;
        self.timer.dispatch(&mut enc, predict, self.n, self.max_dim);
        self.record_sort(&mut enc);
        let corrector_walls = self.scheme.mdbc.as_ref().is_some_and(|m| m.corrector);
        self.record_forces(&mut enc, 1, corrector_walls, Stage::Corrector);
        let correct = self.k.correct.as_ref().context("the corrector kernel")?;
        self.timer.dispatch(&mut enc, correct, self.n, self.max_dim);
        self.record_bodies(&mut enc);
        self.record_result_copy(&mut enc, 2);
        let red = self.submit_and_read(enc, "step")?;
        self.adv_primed = self.k.adv.is_some();
        let (dt_p, floored_p) = self.dt_from(&red[0], time);
        let (dt_c, floored_c) = self.dt_from(&red[1], time);
        self.symplectic_dt = self.scheme.fixed_dt(time).unwrap_or(dt_p.min(dt_c));
        Ok((dt, floored_p || floored_c, red[2][3]))
    }

    /// Reads the state back, removes the flagged fluid particles and uploads the rest.
    fn remove_excluded(&mut self) -> anyhow::Result<Vec<Excluded>> {
        let t0 = Instant::now();
        let n = u64::from(self.n);
        let mut parts: Vec<(&wgpu::Buffer, u64)> = vec![
            (&self.buf.posr, 16 * n),
            (&self.buf.velp, 16 * n),
            (&self.buf.oldv, 16 * n),
            (&self.buf.idp, 4 * n),
            (&self.buf.flags, 4 * n),
        ];
        if let Some(oldp) = &self.buf.oldp {
            parts.push((oldp, 16 * n));
        }
        let adv = self.k.adv.is_some();
        if adv {
            parts.push((&self.buf.adv_vel, 16 * n));
            parts.push((&self.buf.fstype, 4 * n));
        }
        let data = kernels::read_buffers(&self.ctx, &parts)?;
        let posr: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&data[0]);
        let velp: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&data[1]);
        let oldv: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&data[2]);
        let idp: Vec<u32> = bytemuck::pod_collect_to_vec(&data[3]);
        let flags: Vec<u32> = bytemuck::pod_collect_to_vec(&data[4]);
        let oldp: Vec<[f32; 4]> = data
            .get(5)
            .map(|d| bytemuck::pod_collect_to_vec(d))
            .unwrap_or_default();
        // Advanced shifting runs symplectic only: its arrays follow oldp.
        let (adv_vel, fstype): (Vec<[f32; 4]>, Vec<u32>) = if adv {
            (
                bytemuck::pod_collect_to_vec(&data[6]),
                bytemuck::pod_collect_to_vec(&data[7]),
            )
        } else {
            (Vec::new(), Vec::new())
        };
        let nb = self.nb as usize;
        let keep: Vec<bool> = (0..n as usize).map(|i| i < nb || flags[i] == 0).collect();
        let mut out = Vec::new();
        for i in nb..n as usize {
            let reason = match flags[i] {
                0 => continue,
                1 => OutReason::Position,
                2 => OutReason::Density,
                _ => OutReason::Movement,
            };
            out.push(Excluded {
                idp: idp[i],
                pos: self.absolute(posr[i]),
                vel: [0, 1, 2].map(|k| f64::from(velp[i][k])),
                rho: f64::from(posr[i][3]),
                reason,
            });
        }
        fn retain<T: Copy>(v: &[T], keep: &[bool]) -> Vec<T> {
            v.iter()
                .zip(keep)
                .filter(|(_, &k)| k)
                .map(|(x, _)| *x)
                .collect()
        }
        let q = &self.ctx.queue;
        let write = |b: &wgpu::Buffer, data: &[u8]| {
            if !data.is_empty() {
                q.write_buffer(b, 0, data);
            }
        };
        let ids = retain(&idp, &keep);
        write(&self.buf.posr, bytemuck::cast_slice(&retain(&posr, &keep)));
        write(&self.buf.velp, bytemuck::cast_slice(&retain(&velp, &keep)));
        write(&self.buf.oldv, bytemuck::cast_slice(&retain(&oldv, &keep)));
        write(&self.buf.idp, bytemuck::cast_slice(&ids));
        if let Some(b) = &self.buf.oldp {
            write(b, bytemuck::cast_slice(&retain(&oldp, &keep)));
        }
        if adv {
            let vel = retain(&adv_vel, &keep);
            write(&self.buf.adv_vel, bytemuck::cast_slice(&vel));
            write(
                &self.buf.fstype,
                bytemuck::cast_slice(&retain(&fstype, &keep)),
            );
        }
        self.n = ids.len() as u32;
        self.params.n = self.n;
        q.write_buffer(&self.buf.params, 0, bytemuck::bytes_of(&self.params));
        self.timer.add_host("exclusion", t0.elapsed());
        Ok(out)
    }

    fn absolute(&self, p: [f32; 4]) -> [f64; 3] {
        [0, 1, 2].map(|k| self.origin[k] + f64::from(p[k]))
    }

    /// One step, with errors.
    pub fn try_step(
        &mut self,
        time: f64,
        motion: &mut dyn PoseSource,
    ) -> anyhow::Result<StepReport> {
        let (dt, dt_floored, nout) = match self.scheme.integrator {
            Integrator::Verlet { steps } => self.step_verlet(time, steps, motion)?,
            Integrator::Symplectic => self.step_symplectic(time, motion)?,
        };
        let excluded = if nout > 0 {
            self.remove_excluded()?
        } else {
            Vec::new()
        };
        Ok(StepReport {
            dt,
            dt_floored,
            excluded,
        })
    }

    /// The current state, with errors.
    pub fn try_state(&mut self) -> anyhow::Result<ParticleState> {
        let n = u64::from(self.n);
        let data = kernels::read_buffers(
            &self.ctx,
            &[
                (&self.buf.posr, 16 * n),
                (&self.buf.velp, 16 * n),
                (&self.buf.idp, 4 * n),
            ],
        )?;
        let posr: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&data[0]);
        let velp: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&data[1]);
        Ok(ParticleState {
            idp: bytemuck::pod_collect_to_vec(&data[2]),
            pos: posr.iter().map(|&p| self.absolute(p)).collect(),
            vel: velp
                .iter()
                .map(|v| [0, 1, 2].map(|k| f64::from(v[k])))
                .collect(),
            rho: posr.iter().map(|p| f64::from(p[3])).collect(),
            nb: self.nb as usize,
        })
    }

    /// (candidate, real) neighbour pairs of the fluid particles, with errors.
    pub fn try_pair_counts(&mut self) -> anyhow::Result<(u64, u64)> {
        let nf = self.n - self.nb;
        let pairs = storage(&self.ctx, "pair counts", 8 * u64::from(nf));
        let b = &self.buf;
        let count = kernels::kernel(
            &self.ctx,
            &self.forces_module,
            "count_pairs",
            "count_pairs".into(),
            WG,
            &self.constants,
            &[
                (0, Access::Uniform, &b.params),
                (1, Access::Read, &b.posr),
                (3, Access::Read, &self.sort.starts),
                (7, Access::Write, &pairs),
            ],
        )?;
        let mut enc = self.encoder();
        self.record_sort(&mut enc);
        count.dispatch(&mut enc, nf, self.max_dim, None);
        self.timer.resolve(&mut enc);
        self.ctx.queue.submit([enc.finish()]);
        let data = kernels::read_buffers(&self.ctx, &[(&pairs, 8 * u64::from(nf))])?;
        self.timer.collect(&self.ctx)?;
        let counts: Vec<[u32; 2]> = bytemuck::pod_collect_to_vec(&data[0]);
        Ok(counts.iter().fold((0u64, 0u64), |a, c| {
            (a.0 + u64::from(c[0]), a.1 + u64::from(c[1]))
        }))
    }
}

/// The pieces of the forces module.
fn forces_parts() -> [&'static str; 4] {
    [
        kernels::COMMON_WGSL,
        kernels::CELLS_WGSL,
        kernels::PAIR_WGSL,
        kernels::FORCES_WGSL,
    ]
}

impl Kernels {
    fn names(&self) -> Vec<String> {
        let all = [
            self.mdbc.as_ref(),
            Some(&self.pressure),
            self.gradient.as_ref(),
            self.sps.as_ref(),
            Some(&self.fluid),
            self.nopen.as_ref(),
            self.shift.as_ref(),
            Some(&self.bound),
            Some(&self.reduce),
            self.verlet.as_ref(),
            self.verlet_dt.as_ref(),
            self.predict.as_ref(),
            self.correct.as_ref(),
            self.bodies.as_ref(),
        ];
        let adv = self.adv.iter().flat_map(|a| a.kernels());
        all.into_iter()
            .flatten()
            .chain(adv)
            .map(|k| k.name.clone())
            .collect()
    }
}

fn build_kernels(
    ctx: &GpuContext,
    forces: &wgpu::ShaderModule,
    b: &Particles,
    sort: &GpuSort,
    scheme: &Scheme,
    with_bodies: bool,
) -> anyhow::Result<Kernels> {
    use Access::{Read, Uniform, Write};
    let (constants, names) = scheme_constants(scheme);
    let constants = &constants[..];
    let [kernel, visc, ddt, dim] = &names;
    let gamma = if constants.iter().any(|c| c.0 == "GAMMA_INT" && c.1 > 0.0) {
        format!("γ={} expanded", scheme.gamma)
    } else {
        format!("γ={} pow", scheme.gamma)
    };
    // Every neighbour pass reads a boundary neighbour's mass through its id (the mDBC2 wall
    // slot; unused, and folded away, without mDBC2).
    let walls = if mdbc::has_walls(scheme) {
        ",mDBC2 walls"
    } else {
        ""
    };
    let fk = |entry: &str, name: String, bind: &[(u32, Access, &wgpu::Buffer)]| {
        let mut bind = bind.to_vec();
        for extra in [(8, Read, &b.idp), (12, Read, &b.wall)] {
            if !bind.iter().any(|x| x.0 == extra.0) {
                bind.push(extra);
            }
        }
        kernels::kernel(ctx, forces, entry, name, WG, constants, &bind)
    };
    let pressure = fk(
        "pressure_pass",
        format!("pressure[{gamma}]"),
        &[
            (0, Uniform, &b.params),
            (1, Read, &b.posr),
            (2, Write, &b.velp),
        ],
    )?;
    let gradient = if scheme.diffusion == Diffusion::Renormalised {
        Some(fk(
            "gradient_pass",
            format!("gradient[{kernel},{dim}{walls}]"),
            &[
                (0, Uniform, &b.params),
                (1, Read, &b.posr),
                (3, Read, &sort.starts),
                (6, Write, &b.grad),
            ],
        )?)
    } else {
        None
    };
    let fluid = fk(
        "fluid_pass",
        format!("fluid[{kernel},{visc},{ddt},{dim}{walls}]"),
        &[
            (0, Uniform, &b.params),
            (1, Read, &b.posr),
            (2, Write, &b.velp),
            (3, Read, &sort.starts),
            (4, Write, &b.ace),
            (5, Write, &b.visc),
            (6, Write, &b.grad),
            (11, Write, &b.tau),
        ],
    )?;
    let nopen = if no_penetration(scheme) {
        Some(fk(
            "nopen_pass",
            format!("no_penetration[{dim}]"),
            &[
                (0, Uniform, &b.params),
                (1, Read, &b.posr),
                (2, Write, &b.velp),
                (3, Read, &sort.starts),
                (13, Read, &b.ghost),
                (14, Write, &b.nopen),
            ],
        )?)
    } else {
        None
    };
    let sps = if scheme.sps.is_some() {
        Some(fk(
            "sps_pass",
            format!("sps[{kernel},{dim}{walls}]"),
            &[
                (0, Uniform, &b.params),
                (1, Read, &b.posr),
                (2, Write, &b.velp),
                (3, Read, &sort.starts),
                (11, Write, &b.tau),
            ],
        )?)
    } else {
        None
    };
    let shift = match scheme.shifting {
        Some(s) => Some(fk(
            "shift_pass",
            format!("shifting[{:?},{kernel},{dim}{walls}]", s.mode),
            &[
                (0, Uniform, &b.params),
                (1, Read, &b.posr),
                (3, Read, &sort.starts),
                (8, Read, &b.idp),
                (9, Read, &b.body_of),
                (10, Write, &b.shift),
            ],
        )?),
        None => None,
    };
    let bound = fk(
        "bound_pass",
        format!("bound[{kernel},{dim}]"),
        &[
            (0, Uniform, &b.params),
            (1, Read, &b.posr),
            (2, Write, &b.velp),
            (3, Read, &sort.starts),
            (4, Write, &b.ace),
            (5, Write, &b.visc),
        ],
    )?;
    let reduce_m = module(
        ctx,
        "reduce.wgsl",
        &[kernels::COMMON_WGSL, kernels::REDUCE_WGSL],
    )?;
    let reduce = kernels::kernel(
        ctx,
        &reduce_m,
        "reduce_max",
        "reduce_max".into(),
        WG,
        &[],
        &[
            (0, Uniform, &b.params),
            (1, Read, &b.ace),
            (2, Read, &b.velp),
            (3, Read, &b.visc),
            (7, Write, &b.red),
        ],
    )?;
    let integ = module(
        ctx,
        "integrate.wgsl",
        &[kernels::COMMON_WGSL, kernels::INTEGRATE_WGSL],
    )?;
    let oldp = b.oldp.as_ref().unwrap_or(&b.grad);
    let integrate_constants = integrate_constants(scheme);
    let ik = |entry: &str| {
        kernels::kernel(
            ctx,
            &integ,
            entry,
            entry.to_string(),
            WG,
            &integrate_constants,
            &[
                (0, Uniform, &b.params),
                (1, Write, &b.posr),
                (2, Write, &b.velp),
                (3, Write, &b.oldv),
                (4, Write, oldp),
                (5, Read, &b.ace),
                (6, Write, &b.flags),
                (7, Write, &b.red),
                (8, Uniform, &b.step),
                (9, Read, &b.shift),
                (10, Read, &b.nopen),
                (11, Read, &b.adv_vel),
            ],
        )
    };
    let (verlet, predict, correct) = match scheme.integrator {
        Integrator::Verlet { .. } => (Some(ik("verlet_update")?), None, None),
        Integrator::Symplectic => (
            None,
            Some(ik("symplectic_predict")?),
            Some(ik("symplectic_correct")?),
        ),
    };
    let device_dt = matches!(scheme.integrator, Integrator::Verlet { .. })
        && !with_bodies
        && scheme.fixed_dt(0.0).is_none();
    let verlet_dt = if device_dt {
        Some(kernels::kernel(
            ctx,
            &integ,
            "verlet_dt",
            "verlet_dt".into(),
            1,
            &[
                ("DT_CFL", scheme.cfl),
                ("DT_H", scheme.h),
                ("DT_CS0", scheme.cs0),
                ("DT_MIN", scheme.dt_min),
            ],
            &[(7, Write, &b.red), (12, Write, &b.step)],
        )?)
    } else {
        None
    };
    let bodies = if with_bodies {
        let m = module(
            ctx,
            "bodies.wgsl",
            &[kernels::COMMON_WGSL, kernels::BODIES_WGSL],
        )?;
        Some(kernels::kernel(
            ctx,
            &m,
            "move_bodies",
            match &scheme.mdbc {
                Some(m) if m.is_mdbc2() => "move_bodies[mDBC normals,motion accelerations]".into(),
                Some(_) => "move_bodies[mDBC normals]".into(),
                None => "move_bodies".into(),
            },
            WG,
            &[
                ("MDBC", if scheme.mdbc.is_some() { 1.0 } else { 0.0 }),
                ("MDBC2", if mdbc::has_walls(scheme) { 1.0 } else { 0.0 }),
            ],
            &[
                (0, Uniform, &b.params),
                (1, Write, &b.posr),
                (2, Write, &b.velp),
                (3, Read, &b.idp),
                (4, Read, &b.body_of),
                (5, Read, &b.pos0),
                (6, Read, &b.poses),
                (7, Write, &b.ghost),
                (8, Uniform, &b.step),
                (9, Read, &b.ghost0),
                (10, Write, &b.mace),
            ],
        )?)
    } else {
        None
    };
    Ok(Kernels {
        mdbc: mdbc::build(ctx, b, sort, scheme)?,
        adv: shifting_adv::build(ctx, b, sort, scheme)?,
        pressure,
        gradient,
        sps,
        fluid,
        nopen,
        shift,
        bound,
        reduce,
        verlet,
        verlet_dt,
        predict,
        correct,
        bodies,
    })
}

impl Backend for GpuBackend {
    fn label(&self) -> String {
        format!(
            "GPU (wgpu Vulkan, {}, f32, {}; kernels: {})",
            self.ctx.adapter_name(),
            self.layout.label(),
            self.kernels().join(", ")
        )
    }

    fn step(&mut self, time: f64, motion: &mut dyn PoseSource) -> anyhow::Result<StepReport> {
        self.try_step(time, motion).context("the GPU step failed")
    }

    fn state(&mut self) -> anyhow::Result<ParticleState> {
        self.try_state().context("reading the GPU state failed")
    }

    fn symplectic_dt_pre(&self) -> Option<f64> {
        (self.scheme.integrator == Integrator::Symplectic).then_some(self.symplectic_dt)
    }

    fn phase_times(&self) -> Vec<(String, Duration)> {
        self.timer.phases()
    }

    fn memory_bytes(&self) -> u64 {
        self.bytes
    }

    fn pair_counts(&mut self) -> anyhow::Result<(u64, u64)> {
        self.try_pair_counts()
            .context("counting pairs on the GPU failed")
    }
}
