//! The GPU backend against the CPU backend on the same small cases (dam-break columns in 2D and
//! 3D tanks, one rolling tank, one driven by accinputs), 100 steps each, over the scheme
//! variants: both kernels, both viscosities, every density diffusion, both integrators, moving
//! boundaries, imposed accelerations, particle shifting (each mode), advanced shifting (2D with
//! ALE, 3D without, each with and without the non-conservative pressure), the SPS turbulence term, mDBC (2D in a rolling tank, 3D with the corrector,
//! both integrators), mDBC2 (no-slip in the rolling tank, free-slip in 3D with δ-SPH and
//! shifting); and Verlet's Δt chosen on the device, floored at DtMin as the CPU floors it. By
//! the GPU's layout rule (`CellLayout::for_search`) its 2D tanks search cells of 2h and its
//! denser 3D tanks cells of h (the CPU always cells of 2h), so both GPU neighbour searches are
//! held to the CPU (each run prints the GPU's layout).
//!
//! Tolerances: 1e-4·dp in position and 1e-5·ρ0 in density after 100 steps, and 1e-3 relative in
//! Δt. The GPU computes in f32, the CPU in f64: one f32 rounding of a position relative to the
//! origin is about 1e-6·dp here and of a density 6e-8·ρ0, and each step adds a few such
//! roundings to every update; over 100 steps that stays one to two orders of magnitude below
//! the tolerances, as long as the pair terms, their sums and the integrators are the same
//! algorithm (a wrong term, a missed neighbour or a shifted step shows up at the 1e-3 level at
//! once). For scale, the test also reruns the CPU from the initial state rounded to f32 (the
//! GPU's start) and prints how far that single rounding carries.
mod common;

use common::cases;
use common::gpu::{gpu_context, processed_setup};
use common::run::temp_dir;
use deltasph::backend::cpu::CpuBackend;
use deltasph::backend::gpu::GpuBackend;
use deltasph::backend::Backend;
use deltasph::physics::mdbc::{Mdbc, SlipMode};
use deltasph::physics::scheme::Scheme;
use deltasph::runner::motion::CaseMotion;
use deltasph::solver::state::ParticleState;

const STEPS: usize = 100;

/// The simulation domain (min, max).
type Domain = ([f64; 3], [f64; 3]);

/// A tank of inner size 0.4 × (0.12 in 3D) × 0.3 m with three wall layers and a 0.15 × 0.2 m
/// water column in its corner (coefh 1.2, rhopgradient 2), with extra `<parameter>` lines, the
/// children of `<motion>` and the children of `<special>`.
fn tank_xml(three_d: bool, dp: f64, params: &str, motion: &str, special: &str) -> String {
    let (col, colz) = (0.15, 0.2);
    let t = 3.0 * dp;
    let (w, d, hgt) = (0.4, 0.12, 0.3);
    let (ymin, ymax) = if three_d {
        (-t - dp, d + t + dp)
    } else {
        (0.0, 0.0)
    };
    let commands = cases::walled_tank(three_d, dp, w, d, hgt + 2.0 * t, hgt)
        + "\n"
        + &cases::fluid_box(three_d, [col, d, colz]);
    let params = format!("{params}{}", p(&[("TimeMax", "1"), ("TimeOut", "0.1")]));
    let lo = -t - dp;
    let xml = cases::definition(
        dp,
        1.2,
        [lo, ymin, lo],
        [w + t + dp, ymax, hgt + t + dp],
        &commands,
        motion,
        &params,
    );
    let xml = cases::with_constants(&xml, r#"      <rhopgradient value="2" />"#);
    cases::with_special(&xml, special)
}

/// The largest position and density differences between two states, over the ids both hold.
fn differences(a: &ParticleState, b: &ParticleState) -> (f64, f64) {
    let b = b.sorted_by_id();
    let mut dpos: f64 = 0.0;
    let mut drho: f64 = 0.0;
    for i in 0..a.len() {
        let Ok(j) = b.idp.binary_search(&a.idp[i]) else {
            continue;
        };
        let d2: f64 = (0..3).map(|k| (a.pos[i][k] - b.pos[j][k]).powi(2)).sum();
        dpos = dpos.max(d2.sqrt());
        drho = drho.max((a.rho[i] - b.rho[j]).abs());
    }
    (dpos, drho)
}

/// The ids of a state, sorted.
fn ids(s: &ParticleState) -> Vec<u32> {
    let mut v = s.idp.clone();
    v.sort_unstable();
    v
}

/// The initial state as the GPU holds it: positions relative to `origin` and densities in f32.
fn rounded(s: &ParticleState, origin: [f64; 3]) -> ParticleState {
    let mut r = s.clone();
    for p in &mut r.pos {
        for k in 0..3 {
            p[k] = origin[k] + f64::from((p[k] - origin[k]) as f32);
        }
    }
    for v in &mut r.vel {
        for x in v.iter_mut() {
            *x = f64::from(*x as f32);
        }
    }
    for rho in &mut r.rho {
        *rho = f64::from(*rho as f32);
    }
    r
}

/// Runs both backends (and the CPU from the f32-rounded start) for [`STEPS`] steps and compares
/// them; `edit` changes the generated initial state first. Returns the number of particles
/// excluded, or `None` where the adapter policy skipped the test.
fn run_pair(
    tag: &str,
    three_d: bool,
    dp: f64,
    params: &str,
    motion: &str,
    special: &str,
    edit: &dyn Fn(&mut ParticleState, Domain),
) -> Option<usize> {
    run_pair_with(tag, three_d, dp, params, motion, special, edit, &|_, _| {})
}

/// [`run_pair`] with `scheme_edit` changing the scheme (given the initial state) first.
#[allow(clippy::too_many_arguments)]
fn run_pair_with(
    tag: &str,
    three_d: bool,
    dp: f64,
    params: &str,
    motion: &str,
    special: &str,
    edit: &dyn Fn(&mut ParticleState, Domain),
    scheme_edit: &dyn Fn(&mut Scheme, &ParticleState),
) -> Option<usize> {
    let ctx = gpu_context()?;
    let dir = temp_dir(tag);
    let (case, mut s) = processed_setup(
        &dir,
        "Tank",
        &tank_xml(three_d, dp, params, motion, special),
    );
    edit(&mut s.state, s.domain);
    scheme_edit(&mut s.scheme, &s.state);
    let new_cpu =
        |state: ParticleState| CpuBackend::new(s.scheme.clone(), state, s.bodies.clone(), s.domain);
    let mut cpu = new_cpu(s.state.clone());
    let mut cpu32 = new_cpu(rounded(&s.state, s.domain.0));
    let mut gpu = GpuBackend::with_context(
        ctx,
        s.scheme.clone(),
        s.state.clone(),
        s.bodies.clone(),
        s.domain,
    )
    .expect("the GPU backend starts");
    let motion = || CaseMotion::new(&case, &s.bodies).expect("motion");
    let (mut m_cpu, mut m_cpu32, mut m_gpu) = (motion(), motion(), motion());
    let (mut t_cpu, mut t_cpu32, mut t_gpu) = (0.0, 0.0, 0.0);
    let mut worst_dt: f64 = 0.0;
    let mut excluded = 0;
    for step in 0..STEPS {
        let a = cpu.step(t_cpu, &mut m_cpu).expect("CPU step");
        let b = gpu.step(t_gpu, &mut m_gpu).expect("GPU step");
        t_cpu32 += cpu32.step(t_cpu32, &mut m_cpu32).expect("CPU step").dt;
        worst_dt = worst_dt.max((a.dt - b.dt).abs() / a.dt);
        let out = |r: &deltasph::backend::StepReport| {
            let mut v: Vec<(u32, u8)> = r
                .excluded
                .iter()
                .map(|e| (e.idp, e.reason.motive()))
                .collect();
            v.sort_unstable();
            v
        };
        assert_eq!(out(&a), out(&b), "{tag}: step {step}: different exclusions");
        excluded += a.excluded.len();
        t_cpu += a.dt;
        t_gpu += b.dt;
    }
    let start = s.state.clone();
    let (moved, _) = differences(&start, &cpu.state().expect("state"));
    let reference = cpu.state().expect("state");
    let on_gpu = gpu.state().expect("state");
    assert_eq!(
        ids(&reference),
        ids(&on_gpu),
        "{tag}: the two runs hold different particles"
    );
    let (pos_gpu, rho_gpu) = differences(&reference, &on_gpu);
    let (pos_f32, rho_f32) = differences(&reference, &cpu32.state().expect("state"));
    let rho0 = s.scheme.rho0;
    let cells = gpu.label();
    let cells = cells
        .split(", ")
        .find(|p| p.starts_with("cells of"))
        .unwrap_or("?");
    eprintln!(
        "{tag}: {} particles, {cells}, t = {t_cpu:.5} s, largest move {:.3} dp; GPU vs CPU: position {:.3e} dp, density {:.3e} ρ0, dt {:.2e} (relative); \
         CPU from the f32-rounded start: position {:.3e} dp, density {:.3e} ρ0",
        s.state.len(),
        moved / dp,
        pos_gpu / dp,
        rho_gpu / rho0,
        worst_dt,
        pos_f32 / dp,
        rho_f32 / rho0,
    );
    assert!(
        moved > 0.05 * dp,
        "{tag}: the particles hardly moved ({:.3} dp): the test would prove nothing",
        moved / dp
    );
    assert!(
        pos_gpu <= 1e-4 * dp,
        "{tag}: GPU positions differ by {:.3e} dp",
        pos_gpu / dp
    );
    assert!(
        rho_gpu <= 1e-5 * rho0,
        "{tag}: GPU densities differ by {:.3e} ρ0",
        rho_gpu / rho0
    );
    assert!(
        worst_dt < 1e-3,
        "{tag}: GPU time steps differ by {worst_dt:.2e} (relative)"
    );
    assert!((t_cpu - t_gpu).abs() < 1e-3 * t_cpu);
    let _ = std::fs::remove_dir_all(&dir);
    Some(excluded)
}

/// mDBC with slip mode `slip` on the tank of [`tank_xml`] with the geometric normals: from each
/// wall particle to the nearest point of the fluid region (the inner walls moved dp/2 into the
/// wall), zero beyond 2h.
fn tank_mdbc(
    three_d: bool,
    dp: f64,
    corrector: bool,
    slip: SlipMode,
) -> impl Fn(&mut Scheme, &ParticleState) {
    move |scheme: &mut Scheme, state: &ParticleState| {
        let (w, d) = (0.4, 0.12);
        let half = 0.5 * dp;
        let mut normals = vec![[0.0; 3]; state.nb];
        for i in 0..state.nb {
            let p = state.pos[i];
            let y = if three_d {
                p[1].clamp(-half, d + half)
            } else {
                p[1]
            };
            let q = [p[0].clamp(-half, w + half), y, p[2].max(-half)];
            let n = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
            if (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt() <= 2.0 * scheme.h {
                normals[state.idp[i] as usize] = n;
            }
        }
        scheme.mdbc = Some(Mdbc::from_normals(&normals, corrector, slip));
    }
}

/// [`run_pair`] of the generated state under mDBC with slip mode `slip` and the normals of
/// [`tank_mdbc`].
fn run_mdbc(
    tag: &str,
    three_d: bool,
    dp: f64,
    params: &str,
    motion: &str,
    corrector: bool,
    slip: SlipMode,
) -> Option<usize> {
    let mdbc = tank_mdbc(three_d, dp, corrector, slip);
    run_pair_with(tag, three_d, dp, params, motion, "", &keep, &mdbc)
}

/// [`run_pair`] of the generated state under advanced shifting (`Shifting=4`, `ShiftAdvCoef`
/// −0.01) with or without the ALE terms and the non-conservative pressure: symplectic with
/// artificial viscosity, in 2D the Wendland kernel with Fourtakas diffusion at dp 0.01, in 3D the
/// cubic kernel with Molteni diffusion at dp 0.02.
fn run_adv(tag: &str, three_d: bool, ale: bool, nc_press: bool) {
    let (kernel, visco, ddt, dp) = if three_d {
        (1, "0.05", 1, 0.02)
    } else {
        (2, "0.02", 2, 0.01)
    };
    let mut extra = vec![
        ("Shifting", "4"),
        ("ShiftAdvCoef", "-0.01"),
        ("ShiftAdvALE", if ale { "1" } else { "0" }),
    ];
    if nc_press {
        extra.push(("ShiftAdvNCPress", "1"));
    }
    let params = scheme_params(2, kernel, (1, visco), ddt, &extra);
    run_pair(tag, three_d, dp, &params, "", "", &keep);
}

/// The tank rolling ±6° at 4 Hz about the axis x = 0.2 m, z = 0 (the children of `<motion>`).
const ROLLING: &str = r#"      <objreal ref="0">
        <begin mov="1" start="0" />
        <mvrotsinu id="1" duration="10" anglesunits="degrees">
          <freq v="4" /><ampl v="6" /><phase v="0" />
          <axisp1 x="0.2" y="-1" z="0" /><axisp2 x="0.2" y="1" z="0" />
        </mvrotsinu>
      </objreal>"#;

/// Leaves the generated state as it is.
fn keep(_: &mut ParticleState, _: Domain) {}

/// `<parameter>` lines.
fn p(lines: &[(&str, &str)]) -> String {
    lines
        .iter()
        .map(|(k, v)| format!("      <parameter key=\"{k}\" value=\"{v}\" />\n"))
        .collect()
}

/// The `<parameter>` lines of a scheme: `StepAlgorithm`, `Kernel`, `ViscoTreatment` and `Visco`
/// (`visc`), `DensityDT`, then `extra`.
fn scheme_params(
    step: u32,
    kernel: u32,
    visc: (u32, &str),
    ddt: u32,
    extra: &[(&str, &str)],
) -> String {
    let [step, kernel, treatment, ddt] = [step, kernel, visc.0, ddt].map(|v| v.to_string());
    let mut lines = vec![
        ("StepAlgorithm", step.as_str()),
        ("Kernel", kernel.as_str()),
        ("ViscoTreatment", treatment.as_str()),
        ("Visco", visc.1),
        ("DensityDT", ddt.as_str()),
    ];
    lines.extend_from_slice(extra);
    p(&lines)
}

#[test]
fn gpu_matches_cpu_2d_wendland_artificial_molteni_verlet() {
    let params = scheme_params(1, 2, (1, "0.02"), 1, &[("VerletSteps", "10")]);
    run_pair("gpu2d-wam-v", false, 0.01, &params, "", "", &keep);
}

#[test]
fn gpu_matches_cpu_2d_cubic_laminar_fourtakas_symplectic() {
    let params = scheme_params(2, 1, (3, "1e-6"), 2, &[]);
    run_pair("gpu2d-clf-s", false, 0.01, &params, "", "", &keep);
}

#[test]
fn gpu_matches_cpu_2d_fourtakas_full_and_a_rolling_tank() {
    let params = scheme_params(2, 2, (1, "0.02"), 3, &[]);
    let motion = ROLLING;
    run_pair("gpu2d-wff-roll", false, 0.01, &params, motion, "", &keep);
}

#[test]
fn gpu_matches_cpu_3d_wendland_artificial_renormalised_symplectic() {
    let params = scheme_params(2, 2, (1, "0.02"), 1, &[("DensityDTRenormalised", "1")]);
    run_pair("gpu3d-war-s", true, 0.02, &params, "", "", &keep);
}

#[test]
fn gpu_matches_cpu_3d_cubic_artificial_none_verlet() {
    let params = scheme_params(1, 1, (1, "0.05"), 0, &[]);
    run_pair("gpu3d-can-v", true, 0.02, &params, "", "", &keep);
}

#[test]
fn gpu_matches_cpu_2d_with_linear_and_angular_accinputs() {
    // A linear table and an angular one about an off-tank centre (the α × d, centrifugal and
    // Coriolis terms), so that every term of the frame acceleration is exercised.
    let params = scheme_params(2, 2, (1, "0.02"), 2, &[]);
    let special = r#"
      <accinputs>
        <accinput mkfluid="0">
          <acccentre x="0.3" y="0" z="0.5" />
          <globalgravity value="0" />
          <acctimes>
            <timevalue time="0" linx="0" linz="-9.81" angy="0" />
            <timevalue time="0.01" linx="3" linz="-8" angy="40" />
          </acctimes>
        </accinput>
      </accinputs>
    "#;
    run_pair("gpu2d-acc", false, 0.01, &params, "", special, &keep);
}

#[test]
fn gpu_matches_cpu_2d_with_full_shifting_and_free_surface_detection() {
    let params = scheme_params(
        2,
        2,
        (1, "0.02"),
        2,
        &[("Shifting", "3"), ("ShiftCoef", "-2"), ("ShiftTFS", "1.5")],
    );
    run_pair("gpu2d-shift3", false, 0.01, &params, "", "", &keep);
}

/// Advanced shifting (`Shifting=4`) with the ALE terms: the free-surface detection, the
/// umbrella test, the pre-loop, the shifting velocity and the ALE force terms of
/// `shaders/shifting_adv.wgsl` against `interact`'s passes, with the types and shifting
/// velocities carried through both sorts of every step.
#[test]
fn gpu_matches_cpu_2d_advanced_shifting_with_ale() {
    run_adv("gpu2d-shiftadv", false, true, false);
}

/// Advanced shifting without ALE in 3D (the cone of the umbrella test, the 3×3 moment matrix),
/// cubic kernel.
#[test]
fn gpu_matches_cpu_3d_advanced_shifting_without_ale() {
    run_adv("gpu3d-shiftadv", true, false, false);
}

/// Advanced shifting with the ALE terms and the non-conservative pressure
/// (`ShiftAdvNCPress=1`): the pressure sums, the moment matrix and the Shepard sum of
/// `adv_forces` and the correction of the internal particles against `interact::adv_force_pass`.
#[test]
fn gpu_matches_cpu_2d_advanced_shifting_with_ale_and_non_conservative_pressure() {
    run_adv("gpu2d-shiftadv-nc", false, true, true);
}

/// The non-conservative pressure without ALE in 3D (the predictor's force pass for the pressure
/// alone, the 3×3 moment matrix), cubic kernel (its tensile term in the conservative sum).
#[test]
fn gpu_matches_cpu_3d_advanced_shifting_with_non_conservative_pressure() {
    run_adv("gpu3d-shiftadv-nc", true, false, true);
}

#[test]
fn gpu_matches_cpu_2d_rolling_tank_with_nofixed_shifting() {
    let params = scheme_params(2, 1, (1, "0.02"), 1, &[("Shifting", "2")]);
    let motion = ROLLING;
    run_pair("gpu2d-shift2-roll", false, 0.01, &params, motion, "", &keep);
}

#[test]
fn gpu_matches_cpu_3d_verlet_with_noboundary_shifting() {
    let params = scheme_params(
        1,
        2,
        (1, "0.05"),
        1,
        &[("VerletSteps", "10"), ("Shifting", "1")],
    );
    run_pair("gpu3d-shift1-v", true, 0.02, &params, "", "", &keep);
}

#[test]
fn gpu_matches_cpu_2d_laminar_sps_symplectic() {
    let params = scheme_params(2, 2, (2, "1e-6"), 1, &[]);
    run_pair("gpu2d-sps", false, 0.01, &params, "", "", &keep);
}

#[test]
fn gpu_matches_cpu_3d_laminar_sps_verlet() {
    let params = scheme_params(1, 1, (2, "1e-6"), 2, &[("VerletSteps", "10")]);
    run_pair("gpu3d-sps-v", true, 0.02, &params, "", "", &keep);
}

#[test]
fn gpu_matches_cpu_2d_mdbc_molteni_in_a_rolling_tank() {
    // The ghost offsets turn with the tank: a wrong rotation moves every wall density.
    let params = scheme_params(2, 2, (1, "0.02"), 1, &[]);
    let motion = ROLLING;
    run_mdbc(
        "gpu2d-mdbc-roll",
        false,
        0.01,
        &params,
        motion,
        false,
        SlipMode::Vel0,
    );
}

#[test]
fn gpu_matches_cpu_3d_mdbc_cubic_verlet_with_the_corrector() {
    let params = scheme_params(1, 1, (1, "0.05"), 2, &[("VerletSteps", "10")]);
    run_mdbc(
        "gpu3d-mdbc-v",
        true,
        0.02,
        &params,
        "",
        true,
        SlipMode::Vel0,
    );
}

#[test]
fn gpu_matches_cpu_3d_mdbc_symplectic_with_the_corrector() {
    let params = scheme_params(2, 2, (3, "1e-6"), 1, &[]);
    run_mdbc(
        "gpu3d-mdbc-s",
        true,
        0.02,
        &params,
        "",
        true,
        SlipMode::Vel0,
    );
}

#[test]
fn gpu_matches_cpu_2d_mdbc2_no_slip_in_a_rolling_tank() {
    // mDBC2: the walls' wall slots (mass, tangential velocity) as the fluid and SPS passes see
    // them, and the pressure cloning with the tank's motion acceleration; the tank's upper
    // walls are dry (switched off).
    let params = scheme_params(2, 2, (2, "1e-6"), 3, &[]);
    let motion = ROLLING;
    run_mdbc(
        "gpu2d-mdbc2-roll",
        false,
        0.01,
        &params,
        motion,
        false,
        SlipMode::NoSlip,
    );
}

#[test]
fn gpu_matches_cpu_2d_mdbc2_no_penetration_with_a_particle_inside_the_floor() {
    // NoPenetration=1: one fluid particle starts inside the floor, 0.1·dp above a first-layer
    // wall particle, moving into it; both backends must turn it back alike (the correction
    // replaces the update of the corrected axis), in a rolling tank (moving walls).
    let params = scheme_params(1, 2, (1, "0.02"), 1, &[("VerletSteps", "10")]);
    let motion = ROLLING;
    let dp = 0.01;
    let inside = move |s: &mut ParticleState, _: Domain| {
        let nb = s.nb;
        let wall = (0..nb)
            .filter(|&i| (s.pos[i][2] + dp).abs() < 0.01 * dp)
            .min_by(|&a, &b| {
                (s.pos[a][0] - 0.1)
                    .abs()
                    .total_cmp(&(s.pos[b][0] - 0.1).abs())
            })
            .expect("a first-layer floor particle");
        let f = (nb..s.len())
            .min_by(|&a, &b| {
                let d = |i: usize| (s.pos[i][0] - s.pos[wall][0]).abs() + s.pos[i][2].abs();
                d(a).total_cmp(&d(b))
            })
            .expect("a bottom-row fluid particle");
        s.pos[f] = [s.pos[wall][0], s.pos[wall][1], -0.9 * dp];
        s.vel[f] = [0.0, 0.0, -0.2];
    };
    let mdbc = tank_mdbc(false, dp, false, SlipMode::NoSlip);
    run_pair_with(
        "gpu2d-mdbc2-nopen",
        false,
        dp,
        &params,
        motion,
        "",
        &inside,
        &move |scheme: &mut Scheme, state: &ParticleState| {
            mdbc(scheme, state);
            if let Some(m) = scheme.mdbc.as_mut() {
                m.no_penetration = true;
            }
        },
    );
}

#[test]
fn gpu_matches_cpu_3d_mdbc2_free_slip_with_delta_sph_and_shifting() {
    // mDBC2 free-slip walls as the renormalised density gradient and the shifting sums see
    // them, Verlet with the corrector flag (unused by Verlet).
    let params = p(&[
        ("StepAlgorithm", "1"),
        ("VerletSteps", "10"),
        ("Kernel", "2"),
        ("ViscoTreatment", "3"),
        ("Visco", "1e-6"),
        ("DensityDTRenormalised", "1"),
        ("DensityDTvalue", "0.1"),
        ("Shifting", "3"),
    ]);
    run_mdbc(
        "gpu3d-mdbc2-free",
        true,
        0.02,
        &params,
        "",
        true,
        SlipMode::FreeSlip,
    );
}

#[test]
fn gpu_matches_cpu_when_started_mid_motion_as_a_restart_does() {
    // A restart (-partbegin) hands the backend a state whose moving walls already stand at their
    // pose of the start time. The GPU differences each wall velocity from the pose it last
    // applied, so it must take that first pose from the motion at the start time, not assume
    // the initial pose (which would give the walls a velocity of metres per second).
    let Some(ctx) = gpu_context() else {
        return;
    };
    let params = scheme_params(2, 2, (1, "0.02"), 1, &[]);
    let motion = ROLLING;
    let dp = 0.01;
    let dir = temp_dir("gpu2d-restart");
    let (case, s) = processed_setup(&dir, "Tank", &tank_xml(false, dp, &params, motion, ""));
    let new_motion = || CaseMotion::new(&case, &s.bodies).expect("motion");
    // The first leg, on the CPU: the walls turn away from their initial pose.
    let mut first = CpuBackend::new(
        s.scheme.clone(),
        s.state.clone(),
        s.bodies.clone(),
        s.domain,
    );
    let mut m = new_motion();
    let mut t = 0.0;
    for _ in 0..STEPS / 2 {
        t += first.step(t, &mut m).expect("CPU step").dt;
    }
    let mid = first.state().expect("state");
    // The second leg on both backends from that state and time, with the first leg's next Δt
    // as a restart takes it (SymplecticDtPre).
    let mut scheme = s.scheme.clone();
    scheme.dt_ini = first.symplectic_dt_pre().expect("a symplectic run");
    let mut cpu = CpuBackend::new(scheme.clone(), mid.clone(), s.bodies.clone(), s.domain);
    let mut gpu = GpuBackend::with_context(ctx, scheme, mid, s.bodies.clone(), s.domain)
        .expect("the GPU backend starts");
    let (mut m_cpu, mut m_gpu) = (new_motion(), new_motion());
    let (mut t_cpu, mut t_gpu) = (t, t);
    for _ in 0..STEPS / 2 {
        t_cpu += cpu.step(t_cpu, &mut m_cpu).expect("CPU step").dt;
        t_gpu += gpu.step(t_gpu, &mut m_gpu).expect("GPU step").dt;
    }
    let (pos, rho) = differences(&cpu.state().expect("state"), &gpu.state().expect("state"));
    eprintln!(
        "gpu2d-restart: from t = {t:.5} s: GPU vs CPU position {:.3e} dp, density {:.3e} ρ0",
        pos / dp,
        rho / s.scheme.rho0
    );
    assert!(
        pos <= 1e-4 * dp,
        "GPU positions differ by {:.3e} dp",
        pos / dp
    );
    assert!(
        rho <= 1e-5 * s.scheme.rho0,
        "GPU densities differ by {:.3e} ρ0",
        rho / s.scheme.rho0
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn gpu_and_cpu_exclude_the_same_particles_and_go_on_alike() {
    // One fluid particle too dense (density), one outside the domain (position), in both a
    // Verlet and a symplectic run: both leave in the first step, the rest runs on.
    let edit = |s: &mut ParticleState, domain: Domain| {
        let nb = s.nb;
        s.rho[nb + 3] = 1800.0;
        s.pos[nb + 40][0] = domain.1[0] + 0.01;
    };
    for (tag, step) in [("gpu2d-out-v", 1), ("gpu2d-out-s", 2)] {
        let params = scheme_params(step, 2, (1, "0.02"), 1, &[]);
        if let Some(n) = run_pair(tag, false, 0.01, &params, "", "", &edit) {
            assert_eq!(n, 2, "{tag}: the two particles leave");
        }
    }
}

/// Verlet without moving bodies chooses Δt on the device (`verlet_dt`): the step the GPU reports
/// is the CPU's rule, floored at `DtMin` with the flag set when the rule falls below it, and the
/// rule's own Δt (f32 against f64: 1e-5 relative) when it does not.
#[test]
fn gpu_verlet_chooses_the_cpu_time_step_on_the_device_and_floors_it_at_dtmin() {
    let Some(ctx) = gpu_context() else {
        return;
    };
    let dir = temp_dir("gpu-dt-floor");
    let params = scheme_params(1, 2, (1, "0.02"), 1, &[("VerletSteps", "40")]);
    let (case, s) = processed_setup(&dir, "Tank", &tank_xml(false, 0.01, &params, "", ""));
    let mut ctx = Some(ctx);
    for floor in [false, true] {
        let mut scheme = s.scheme.clone();
        let mut cpu = CpuBackend::new(scheme.clone(), s.state.clone(), Vec::new(), s.domain);
        let mut m = CaseMotion::new(&case, &s.bodies).expect("motion");
        let free = cpu.step(0.0, &mut m).expect("CPU step");
        assert!(!free.dt_floored);
        if floor {
            scheme.dt_min = 3.0 * free.dt;
        }
        let mut cpu = CpuBackend::new(scheme.clone(), s.state.clone(), Vec::new(), s.domain);
        let mut gpu = GpuBackend::with_context(
            ctx.take()
                .unwrap_or_else(|| gpu_context().expect("a second GPU context")),
            scheme.clone(),
            s.state.clone(),
            Vec::new(),
            s.domain,
        )
        .expect("the GPU backend starts");
        assert!(
            gpu.kernels().iter().any(|k| k == "verlet_dt"),
            "{:?}",
            gpu.kernels()
        );
        let (mut m_cpu, mut m_gpu) = (
            CaseMotion::new(&case, &s.bodies).expect("motion"),
            CaseMotion::new(&case, &s.bodies).expect("motion"),
        );
        let (mut t_cpu, mut t_gpu) = (0.0, 0.0);
        for step in 0..5 {
            let a = cpu.step(t_cpu, &mut m_cpu).expect("CPU step");
            let b = gpu.step(t_gpu, &mut m_gpu).expect("GPU step");
            assert_eq!(a.dt_floored, floor, "step {step}: the CPU's flag");
            assert_eq!(b.dt_floored, floor, "step {step}: the GPU's flag");
            if floor {
                assert_eq!(b.dt, f64::from(scheme.dt_min as f32), "step {step}");
            }
            assert!(
                (a.dt - b.dt).abs() <= 1e-5 * a.dt,
                "step {step}: GPU Δt {} against the CPU's {}",
                b.dt,
                a.dt
            );
            t_cpu += a.dt;
            t_gpu += b.dt;
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
