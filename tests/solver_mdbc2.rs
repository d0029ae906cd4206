//! mDBC2 walls (`Boundary=2`, `SlipMode` 2 and 3, `NoPenetration`) on both backends, in the
//! periodic plane channel of `tests/common/channel.rs` (body force g_x, laminar ν), normals from
//! each wall particle to the fluid–wall interface dp/2 beyond the first wall layer.
//!
//! - No-slip (2): the steady profile is the full Poiseuille parabola g_x/(2ν)(z − z0)(z1 − z),
//!   zero at the interfaces to first order in dp/H. DBC walls let the same flow slip by ≈ 13%
//!   of umax (`tests/solver_periodic.rs`), which is what no-slip mDBC exists to remove.
//! - Free-slip (3): the walls exert no shear, so the fluid accelerates as one block, u = g_x·t at
//!   every height.
mod common;

use common::channel::{channel_xml, fit_parabola, row_means, DP, GX, NU, Z0, Z1};
use common::normals::{gencase_with_box_normals, run_processed_with, with_mdbc};
use common::run::{parts, temp_dir};

/// Generates the mDBC channel with `extra` parameters in `dir`, with the normals of its plates;
/// returns the processed case.
fn channel_case(dir: &std::path::Path, tmax: f64, extra: &[(&str, String)]) -> std::path::PathBuf {
    let xml = with_mdbc(&channel_xml(tmax, extra));
    let inf = f64::INFINITY;
    gencase_with_box_normals(
        dir,
        "Channel",
        &xml,
        [-inf, -inf, Z0],
        [inf, inf, Z1],
        4.0 * DP,
    )
}

/// Runs the channel with mDBC `slip` to `tmax` (with the command-line `flags`); returns the
/// PARTs and the boundary count.
fn run_channel(
    tag: &str,
    slip: u8,
    tmax: f64,
    flags: &[&str],
) -> (Vec<deltasph::io::partfiles::SolverPart>, usize) {
    let dir = temp_dir(tag);
    let base = channel_case(&dir, tmax, &[("SlipMode", slip.to_string())]);
    let out = dir.join("out");
    run_processed_with(&base, &out, flags);
    let parts = parts(&out);
    let first = &parts[0].data;
    let nb = (first.nfixed + first.nmoving) as usize;
    let last = parts.last().expect("PARTs");
    assert!(
        (last.stats.timestep - tmax).abs() < 0.01,
        "the run reached t = {}",
        last.stats.timestep
    );
    assert_eq!(last.stats.nout, 0, "no particle may leave the channel");
    let _ = std::fs::remove_dir_all(&dir);
    (parts, nb)
}

#[test]
fn no_slip_walls_bring_the_poiseuille_profile_to_zero_at_the_wall() {
    let (parts, nb) = run_channel("mdbc2-noslip", 2, 3.5, &[]);
    let late = &parts[parts.len() - 2..];
    let pts = row_means(&late.iter().map(|p| &p.data).collect::<Vec<_>>(), nb);
    let umax = common::channel::umax();
    let theory = |z: f64| GX / (2.0 * NU) * (z - Z0) * (Z1 - z);
    let worst = pts
        .iter()
        .map(|&(z, u)| (u - theory(z)).abs())
        .fold(0.0, f64::max);
    let c = fit_parabola(&pts);
    let at = |z: f64| c[0] + c[1] * z + c[2] * z * z;
    let wall = at(Z0).abs().max(at(Z1).abs());
    for &(z, u) in &pts {
        eprintln!("z={z:.4}: u={u:.5} m/s, theory {:.5} m/s", theory(z));
    }
    eprintln!(
        "no-slip: worst row error {:.2}% of umax {umax:.4} m/s, fitted wall velocity {:.2}% of umax",
        100.0 * worst / umax,
        100.0 * wall / umax
    );
    // The full parabola, wall value included. After 3.5 s = 7·H²/(π²ν) the transient is below
    // 0.1% of umax, so what remains is the method's: the ghost velocity is a Shepard average,
    // first-order accurate, whose support is cut by the wall, so it leans to the faster fluid
    // inside and over-sticks by O(dp/H) = 5% of umax (measured: rows within 2.8%, the fitted
    // profile at the interfaces −3.3%; DBC walls slip by +13%). Held: every row within 4% of
    // umax of the theory and the fitted wall value within dp/H·umax.
    assert!(
        worst < 0.04 * umax,
        "a row departs from the no-slip Poiseuille profile by {:.2}% of umax",
        100.0 * worst / umax
    );
    assert!(
        wall < DP / (Z1 - Z0) * umax,
        "the fitted profile slips at the wall by {:.2}% of umax",
        100.0 * wall / umax
    );
}

#[test]
fn free_slip_walls_let_the_channel_accelerate_as_one_block() {
    free_slip_block("mdbc2-freeslip", &[]);
}

#[test]
fn free_slip_walls_let_the_channel_accelerate_as_one_block_on_the_gpu() {
    // The adapter policy of the GPU tests (fail under CI without one, skip only when allowed).
    if common::gpu::gpu_context().is_none() {
        return;
    }
    free_slip_block("mdbc2-freeslip-gpu", &["-gpu"]);
}

/// The free-slip channel run to 0.5 s with `flags`, checked against u = g_x·t.
fn free_slip_block(tag: &str, flags: &[&str]) {
    let tmax = 0.5;
    let (parts, nb) = run_channel(tag, 3, tmax, flags);
    let last = parts.last().expect("PARTs");
    let pts = row_means(&[&last.data], nb);
    let expected = GX * last.stats.timestep;
    let worst = pts
        .iter()
        .map(|&(_, u)| (u / expected - 1.0).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "{tag}: free-slip at t = {}: g·t = {expected:.5} m/s, rows {:.5} … {:.5} m/s, worst {:.2}%",
        last.stats.timestep,
        pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
        pts.iter().map(|p| p.1).fold(0.0, f64::max),
        100.0 * worst
    );
    // Every row, those next to the walls included, within 2% of g_x·t (a no-slip wall would
    // hold the first row near zero: ν·t/dp² = 40 diffusion times of one row).
    assert!(
        worst < 0.02,
        "a row departs from the block velocity g·t by {:.2}%",
        100.0 * worst
    );
}

/// The channel with `extra` parameters, generated with normals, through `setup`.
fn setup_channel(
    tag: &str,
    extra: &[(&str, String)],
) -> Result<deltasph::solver::setup::RunSetup, String> {
    let dir = temp_dir(tag);
    let base = channel_case(&dir, 0.01, extra);
    let loaded = deltasph::case::load(
        &base.with_extension("xml"),
        &deltasph::case::LoadOptions::default(),
    );
    let case = loaded.case.expect("the processed case reads");
    let data = deltasph::io::particles::read(base.with_extension("bi4")).expect("the particles");
    let s = deltasph::solver::setup::setup(&case, &data).map_err(|e| e.to_string());
    let _ = std::fs::remove_dir_all(&dir);
    s
}

/// No moving bodies.
struct Still;

impl deltasph::backend::PoseSource for Still {
    fn poses(&mut self, _t: f64) -> Vec<deltasph::solver::state::BodyPose> {
        Vec::new()
    }
}

/// One step of the no-slip channel (`StepAlgorithm` `step`, `NoPenetration` `nopen`, on the GPU
/// backend when `gpu` holds a device) after one bottom-row fluid particle is put inside the
/// floor, 0.1·dp above a first-layer wall particle, moving down at 0.2 m/s; returns its vertical
/// velocity after the step.
fn velocity_after_penetrating(
    tag: &str,
    step: &str,
    nopen: &str,
    gpu: Option<deltasph::backend::gpu::GpuContext>,
) -> f64 {
    use deltasph::backend::Backend;
    let extra = [
        ("SlipMode", "2".into()),
        ("NoPenetration", nopen.into()),
        ("StepAlgorithm", step.into()),
    ];
    let mut s = setup_channel(tag, &extra).expect("the case sets up");
    let st = &mut s.state;
    let nb = st.nb;
    let wall = (0..nb)
        .filter(|&i| (st.pos[i][2] + DP).abs() < 0.01 * DP)
        .min_by(|&a, &b| st.pos[a][0].abs().total_cmp(&st.pos[b][0].abs()))
        .expect("a first-layer floor particle");
    let fluid = (nb..st.len())
        .min_by(|&a, &b| {
            let d = |i: usize| (st.pos[i][0] - st.pos[wall][0]).abs() + st.pos[i][2].abs();
            d(a).total_cmp(&d(b))
        })
        .expect("a bottom-row fluid particle");
    let id = st.idp[fluid];
    st.pos[fluid] = [st.pos[wall][0], st.pos[wall][1], -0.9 * DP];
    st.vel[fluid] = [0.0, 0.0, -0.2];
    let mut backend: Box<dyn Backend> = match gpu {
        Some(ctx) => Box::new(
            deltasph::backend::gpu::GpuBackend::with_context(
                ctx, s.scheme, s.state, s.bodies, s.domain,
            )
            .expect("the GPU backend starts"),
        ),
        None => Box::new(deltasph::backend::cpu::CpuBackend::new(
            s.scheme, s.state, s.bodies, s.domain,
        )),
    };
    backend.step(0.0, &mut Still).expect("the step runs");
    let after = backend.state().expect("the state");
    let k = after
        .idp
        .iter()
        .position(|&i| i == id)
        .expect("the particle stays");
    after.vel[k][2]
}

#[test]
fn no_penetration_turns_back_a_particle_that_crossed_the_wall() {
    check_no_penetration(|| None, 1e-9);
}

#[test]
fn no_penetration_turns_back_a_particle_that_crossed_the_wall_on_the_gpu() {
    // The adapter policy of the GPU tests (fail under CI without one, skip only when allowed).
    if common::gpu::gpu_context().is_none() {
        return;
    }
    // f32: the mirrored velocity to a few ulp of 0.2 m/s.
    check_no_penetration(common::gpu::gpu_context, 1e-6);
}

/// The no-penetration checks on the backend that `ctx` gives (the CPU for `None`), the Verlet
/// mirror within `tol` [m/s].
fn check_no_penetration(ctx: impl Fn() -> Option<deltasph::backend::gpu::GpuContext>, tol: f64) {
    // DualSPHysics' correction mirrors the normal velocity of a particle that has crossed the
    // wall surface while moving into the wall, replacing the update of that axis. Verlet: the
    // forces see vⁿ, so v_z = vⁿ_z + 2·(0.2 m/s) = +0.2 m/s exactly (none of its wall neighbours
    // moves). Symplectic: the corrector's forces see the predicted velocity, already slowed by
    // half a step of the wall's pressure, and the change is added to vⁿ: the particle is turned
    // back, by less. Without the correction the particle still sinks after the step (its
    // pressure push over one Δt ≈ 1e-4 s does not reverse 0.2 m/s), checked so that the test
    // could fail.
    for (step, name) in [("1", "Verlet"), ("2", "symplectic")] {
        let with = velocity_after_penetrating(&format!("mdbc2-nopen-{step}"), step, "1", ctx());
        let without = velocity_after_penetrating(&format!("mdbc2-pen-{step}"), step, "0", ctx());
        eprintln!(
            "{name}: v_z after one step {with:.6} m/s with NoPenetration, {without:.4} without"
        );
        assert!(
            without < 0.0,
            "{name}: without the correction v_z = {without}"
        );
        if step == "1" {
            assert!(
                (with - 0.2).abs() < tol,
                "{name}: the correction should mirror −0.2 m/s to +0.2 m/s, got {with}"
            );
        } else {
            assert!(
                with > 0.0,
                "{name}: the particle is not turned back: v_z = {with}"
            );
        }
    }
}
