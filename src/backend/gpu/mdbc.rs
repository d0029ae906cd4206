//! The mDBC pass of the GPU backend (`shaders/mdbc.wgsl`): before the pressures of a force
//! evaluation, every boundary particle with a ghost node refits its density from the fluid
//! around it, as [`crate::backend::cpu::interact::mdbc_pass`] (SlipMode 1) and
//! [`crate::backend::cpu::interact::mdbc2_pass`] (SlipMode 2, 3) do on the CPU. The ghost offsets
//! live per boundary id in `Particles::ghost` (rotated with their body by `move_bodies`), their
//! t = 0 values in `Particles::ghost0`. mDBC2 also writes, per boundary id, the mass and the
//! tangential velocity the fluid passes see (`Particles::wall`, read there by id so that the
//! symplectic corrector's re-sort keeps them valid), from the motion accelerations that
//! `move_bodies` leaves in `Particles::mace`. A DBC case builds no pass.

use super::grid::GpuSort;
use super::kernels::{self, Access, Kernel, WG};
use super::{GpuContext, Particles};
use crate::physics::kernels::{Dim, KernelKind};
use crate::physics::mdbc::SlipMode;
use crate::physics::scheme::Scheme;

/// The ghost offsets of the boundary ids `0..nb` at t = 0, as the shader reads them (one
/// element when the scheme has no mDBC, since a binding cannot be empty).
pub(super) fn initial_ghosts(scheme: &Scheme, nb: usize) -> Vec<[f32; 4]> {
    match &scheme.mdbc {
        Some(m) => (0..nb.max(1))
            .map(|id| {
                let g = m.ghost0.get(id).copied().unwrap_or([0.0; 3]);
                [g[0] as f32, g[1] as f32, g[2] as f32, 0.0]
            })
            .collect(),
        None => vec![[0.0; 4]],
    }
}

/// Whether the scheme has mDBC2 walls (SlipMode 2 or 3).
pub(super) fn has_walls(scheme: &Scheme) -> bool {
    scheme.mdbc.as_ref().is_some_and(|m| m.is_mdbc2())
}

/// The initial wall slots of the boundary ids `0..nb` (the boundary mass, at rest; one element
/// without mDBC2).
pub(super) fn initial_walls(scheme: &Scheme, nb: usize, mass_bound: f64) -> Vec<[f32; 4]> {
    if has_walls(scheme) {
        vec![[0.0, 0.0, 0.0, mass_bound as f32]; nb.max(1)]
    } else {
        vec![[0.0; 4]]
    }
}

/// The pass of a scheme with mDBC (`None` under DBC), on the particle buffers `b`.
pub(super) fn build(
    ctx: &GpuContext,
    b: &Particles,
    sort: &GpuSort,
    scheme: &Scheme,
) -> anyhow::Result<Option<Kernel>> {
    let Some(mdbc) = &scheme.mdbc else {
        return Ok(None);
    };
    let m = kernels::module(
        ctx,
        "mdbc.wgsl",
        &[
            kernels::COMMON_WGSL,
            kernels::CELLS_WGSL,
            kernels::PAIR_WGSL,
            kernels::MDBC_WGSL,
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
    let mut constants = vec![
        ("KERNEL", kernel),
        ("DIM3", dim3),
        ("PERI", scheme.periodic.axes.len() as f64),
    ];
    let mut bindings = vec![
        (0, Access::Uniform, &b.params),
        (1, Access::Write, &b.posr),
        (2, Access::Read, &b.velp),
        (3, Access::Read, &sort.starts),
        (8, Access::Read, &b.idp),
        (12, Access::Read, &b.ghost),
    ];
    let (entry, slip) = match mdbc.slip {
        SlipMode::Vel0 => ("mdbc_pass", 1.0),
        SlipMode::NoSlip => ("mdbc2_pass", 2.0),
        SlipMode::FreeSlip => ("mdbc2_pass", 3.0),
    };
    if mdbc.is_mdbc2() {
        constants.extend([("SLIP", slip), ("CS0", scheme.cs0), ("DP", scheme.dp)]);
        bindings.extend([(13, Access::Write, &b.wall), (14, Access::Read, &b.mace)]);
    }
    Ok(Some(kernels::kernel(
        ctx,
        &m,
        entry,
        format!("mdbc[SlipMode={slip},{kname},{dname}]"),
        WG,
        &constants,
        &bindings,
    )?))
}
