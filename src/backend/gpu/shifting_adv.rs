//! Advanced shifting on the GPU (`shaders/shifting_adv.wgsl`), as
//! [`crate::backend::cpu`] runs it (see [`crate::physics::shifting_adv`]): in the symplectic
//! predictor, from the second step, the detection, the umbrella test and the pre-loop with the
//! shifting velocities (after the mDBC fit, before the neighbour passes); after the fluid pass of
//! both stages, the ALE terms (with `ShiftAdvALE`), the non-conservative pressure correction
//! (with `ShiftAdvNCPress`) and, in the corrector, the provisional types from ∇·r. The types (`Particles::fstype`) and the shifting velocities (`Particles::adv_vel`)
//! are per particle and follow the counting sort (`reorder_adv` of `grid.wgsl`); the normals
//! after the umbrella test are a scratch array (`Particles::fsn`) of one pre-loop. A case
//! without `Shifting=4` builds no pass.

use super::grid::GpuSort;
use super::kernels::{self, Access, Kernel, WG};
use super::timing::Timer;
use super::{GpuContext, Particles};
use crate::physics::kernels::{Dim, KernelKind};
use crate::physics::scheme::Scheme;
use crate::physics::shifting_adv::FsType;

/// The passes of advanced shifting.
pub(super) struct AdvPasses {
    detect: Kernel,
    umbrella: Kernel,
    preloop: Kernel,
    /// The ALE and non-conservative pressure terms of the predictor (`None` without
    /// `ShiftAdvALE` and `ShiftAdvNCPress`).
    forces_predictor: Option<Kernel>,
    /// The ALE and non-conservative pressure terms (where enabled) and the provisional types of
    /// the corrector.
    forces_corrector: Kernel,
}

/// The initial types of the particles `0..n` (every one isolated, as on the CPU; one element
/// without advanced shifting, since a binding cannot be empty).
pub(super) fn initial_types(scheme: &Scheme, n: usize) -> Vec<u32> {
    if scheme.shifting_adv.is_some() {
        vec![FsType::Isolated as u32; n.max(1)]
    } else {
        vec![0]
    }
}

/// The passes of a scheme with `Shifting=4` (`None` otherwise), on the particle buffers `b`.
pub(super) fn build(
    ctx: &GpuContext,
    b: &Particles,
    sort: &GpuSort,
    scheme: &Scheme,
) -> anyhow::Result<Option<AdvPasses>> {
    let Some(cfg) = scheme.shifting_adv else {
        return Ok(None);
    };
    let m = kernels::module(
        ctx,
        "shifting_adv.wgsl",
        &[
            kernels::COMMON_WGSL,
            kernels::CELLS_WGSL,
            kernels::PAIR_WGSL,
            kernels::SHIFTING_ADV_WGSL,
        ],
    )?;
    let (kernel, kname) = match scheme.kernel {
        KernelKind::Wendland => (0.0, "Wendland"),
        KernelKind::CubicSpline => (1.0, "cubic"),
    };
    let (dim3, dname) = match scheme.dim {
        Dim::Three => (1.0, "3D"),
        Dim::Two => (0.0, "2D"),
    };
    let walls = super::mdbc::has_walls(scheme);
    let wname = if walls { ",mDBC2 walls" } else { "" };
    let ale = if cfg.ale { ",ALE" } else { "" };
    let nc = if cfg.nc_press { ",NCPress" } else { "" };
    let constants = |corrector: bool| {
        vec![
            ("KERNEL", kernel),
            ("DIM3", dim3),
            ("PERI", scheme.periodic.axes.len() as f64),
            ("WALLS", if walls { 1.0 } else { 0.0 }),
            ("ALE", if cfg.ale { 1.0 } else { 0.0 }),
            ("NCPRESS", if cfg.nc_press { 1.0 } else { 0.0 }),
            ("CORRECTOR", if corrector { 1.0 } else { 0.0 }),
            ("H", scheme.h),
            ("DP", scheme.dp),
            ("COEF", cfg.coef),
        ]
    };
    use Access::{Read, Uniform, Write};
    let common = [
        (0, Uniform, &b.params),
        (1, Read, &b.posr),
        (3, Read, &sort.starts),
        (8, Read, &b.idp),
        (12, Read, &b.wall),
    ];
    let k = |entry: &str, name: String, corrector: bool, extra: &[(u32, Access, &wgpu::Buffer)]| {
        let mut bind = common.to_vec();
        bind.extend_from_slice(extra);
        kernels::kernel(ctx, &m, entry, name, WG, &constants(corrector), &bind)
    };
    let detect = k(
        "fs_detect",
        format!("fs_detect[{kname},{dname}{wname}]"),
        false,
        &[(13, Write, &b.fstype), (14, Write, &b.fsn)],
    )?;
    let umbrella = k(
        "fs_umbrella",
        format!("fs_umbrella[{dname}]"),
        false,
        &[(14, Write, &b.fsn)],
    )?;
    let preloop = k(
        "fs_preloop",
        format!("fs_preloop[{kname},{dname}{ale}{wname}]"),
        false,
        &[
            (13, Write, &b.fstype),
            (14, Write, &b.fsn),
            (15, Write, &b.adv_vel),
            (16, Uniform, &b.step),
        ],
    )?;
    let forces = |corrector: bool, stage: &str| {
        let extra = [
            (2, Read, &b.velp),
            (4, Write, &b.ace),
            (13, Write, &b.fstype),
            (15, Write, &b.adv_vel),
        ];
        k(
            "adv_forces",
            format!("adv_forces[{stage}{ale}{nc},{kname},{dname}{wname}]"),
            corrector,
            &extra,
        )
    };
    let forces_predictor = if cfg.ale || cfg.nc_press {
        Some(forces(false, "predictor")?)
    } else {
        None
    };
    let forces_corrector = forces(true, "corrector")?;
    Ok(Some(AdvPasses {
        detect,
        umbrella,
        preloop,
        forces_predictor,
        forces_corrector,
    }))
}

impl AdvPasses {
    /// The kernels, for the run log and the timer.
    pub(super) fn kernels(&self) -> Vec<&Kernel> {
        let mut v = vec![&self.detect, &self.umbrella, &self.preloop];
        v.extend(self.forces_predictor.as_ref());
        v.push(&self.forces_corrector);
        v
    }

    /// Records the pre-loop of the predictor (`CpuBackend::adv_preloop`) for the `nf` fluid
    /// particles.
    pub(super) fn record_preloop(
        &self,
        enc: &mut wgpu::CommandEncoder,
        t: &mut Timer,
        nf: u32,
        max_dim: u32,
    ) {
        for k in [&self.detect, &self.umbrella, &self.preloop] {
            t.dispatch(enc, k, nf, max_dim);
        }
    }

    /// Records the force additions of a stage (`CpuBackend::adv_forces`) for the `nf` fluid
    /// particles: the corrector's (`corrector`) or the predictor's.
    pub(super) fn record_forces(
        &self,
        enc: &mut wgpu::CommandEncoder,
        t: &mut Timer,
        nf: u32,
        max_dim: u32,
        corrector: bool,
    ) {
        let k = if corrector {
            Some(&self.forces_corrector)
        } else {
            self.forces_predictor.as_ref()
        };
        if let Some(k) = k {
            t.dispatch(enc, k, nf, max_dim);
        }
    }
}
