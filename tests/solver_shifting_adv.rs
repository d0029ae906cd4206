//! Advanced shifting (`Shifting=4`, `ShiftAdvCoef`, `ShiftAdvALE`, `ShiftAdvNCPress`) on the CPU
//! backend.
//!
//! - A settled 2D hydrostatic tank with advanced shifting and the ALE terms: the pressure still
//!   follows ρ0·g·(H − z) (every band within 3%), no particle leaves, and the free surface keeps
//!   its particles: none rises above the initial top row and every one still has a neighbour
//!   within 1.5·dp (nothing is shifted off the surface).
//! - The same tank with `ShiftAdvNCPress=1` too passes the same checks.
//! - What the non-conservative pressure is for: on a disordered particle arrangement at rest
//!   under the hydrostatic pressure, the conservative gradient of the interior particles is off
//!   by a zeroth-order error and keeps pushing them, while the corrected non-conservative one is
//!   exact for the linear pressure field: after the first step (conservative either way) the
//!   mean interior speed keeps growing without `ShiftAdvNCPress`, and falls with it (below 0.6
//!   of the conservative run's after six steps).
//! - Shifting is active: a few hundred steps of the same tank with and without it end at
//!   different positions, by less than a spacing.
//! - The corpus case `CaseSloshingAdvALE` (SPHERIC 10 rolling tank, mDBC, Fourtakas full,
//!   `Shifting=4` with ALE) runs its first second at `-dp:0.008` without excluding fluid, the
//!   fluid staying in the tank.
//! - What is not implemented is refused by name: Verlet with `Shifting=4`.
//! - The GPU backend compiles the advanced shifting passes for `Shifting=4` only, the force pass
//!   of the predictor with `ShiftAdvALE` or `ShiftAdvNCPress` (the GPU runs
//!   themselves are held against the CPU in `tests/gpu_vs_cpu.rs`).

mod common;

use common::gpu::processed_setup;
use common::run::{parts, run_definition, temp_dir};
use common::tank::{check_tank_xml, tank_xml};
use deltasph::backend::cpu::CpuBackend;
use deltasph::backend::Backend;
use deltasph::physics::eos::Tait;
use deltasph::runner::motion::CaseMotion;

const DP: f64 = 0.02;
const W: f64 = 0.4;

/// The 2D tank of [`tank_xml`] (0.4 m wide, 0.3 m deep, 1 s) with `extra` parameter lines.
fn tank(extra: &[(&str, &str)]) -> String {
    let lines: String = extra
        .iter()
        .map(|(k, v)| format!("      <parameter key=\"{k}\" value=\"{v}\" />\n"))
        .collect();
    tank_xml(false, DP, 1.5, W, 0.3, 1.0, 0.05).replacen(
        "    </parameters>",
        &format!("{lines}    </parameters>"),
        1,
    )
}

const ADV_ALE: [(&str, &str); 3] = [
    ("Shifting", "4"),
    ("ShiftAdvCoef", "-0.01"),
    ("ShiftAdvALE", "1"),
];

/// [`ADV_ALE`] with the non-conservative pressure.
const ADV_ALE_NC: [(&str, &str); 4] = [
    ("Shifting", "4"),
    ("ShiftAdvCoef", "-0.01"),
    ("ShiftAdvALE", "1"),
    ("ShiftAdvNCPress", "1"),
];

#[test]
fn a_hydrostatic_tank_with_advanced_shifting_keeps_its_pressure_and_its_surface() {
    check_settled_tank(
        "shiftadv-tank",
        &ADV_ALE,
        "ShiftAdvALE=1, ShiftAdvNCPress=0",
    );
}

#[test]
fn a_hydrostatic_tank_with_the_non_conservative_pressure_keeps_its_pressure_and_its_surface() {
    check_settled_tank(
        "shiftadv-nc-tank",
        &ADV_ALE_NC,
        "ShiftAdvALE=1, ShiftAdvNCPress=1",
    );
}

/// The settled-tank checks of advanced shifting with the parameters `params`, whose run log
/// names the shifting with `named`.
fn check_settled_tank(tag: &str, params: &[(&str, &str)], named: &str) {
    let c = check_tank_xml(tag, false, DP, W, &tank(params), &["-cpu"]);
    eprintln!("worst band error {:.2}%", 100.0 * c.worst_pressure_error);
    assert!(
        c.run_out
            .contains(&format!("Advanced (ShiftAdvCoef=-0.01, {named})")),
        "the run log names the shifting"
    );
    assert!(
        c.worst_pressure_error < 0.03,
        "pressure off ρ0·g·(H − z) by {:.2}%",
        100.0 * c.worst_pressure_error
    );
    let top = c.final_fluid.iter().map(|p| p[2]).fold(f64::MIN, f64::max);
    eprintln!(
        "top fluid particle: {:.4} m at the start, {top:.4} m at 1 s",
        c.initial_top
    );
    assert!(
        top <= c.initial_top + 0.25 * DP,
        "a particle rose off the surface: {top:.4} m against {:.4} m",
        c.initial_top
    );
    let loners: Vec<&[f64; 3]> = c
        .final_fluid
        .iter()
        .filter(|p| {
            !c.final_fluid.iter().any(|q| {
                q != *p && (p[0] - q[0]).powi(2) + (p[2] - q[2]).powi(2) < (1.5 * DP).powi(2)
            })
        })
        .collect();
    assert!(
        loners.is_empty(),
        "particles detached from the fluid: {loners:?}"
    );
}

/// The mean speed of the interior fluid particles (more than 2h + dp from the walls and the
/// surface) at the end of steps 1 and 6 of the tank at rest with its fluid displaced by up to
/// ±0.1·dp per axis and the hydrostatic density at each displaced depth, with advanced shifting
/// (no ALE) and `ShiftAdvNCPress=nc`. The first step (no pre-loop yet, every particle isolated)
/// uses the conservative term either way; later the start-up wave of the tank takes over.
fn interior_speeds(nc: bool) -> (f64, f64) {
    let dir = temp_dir(if nc {
        "shiftadv-nc-rest"
    } else {
        "shiftadv-rest"
    });
    let flag = if nc { "1" } else { "0" };
    let params = [("Shifting", "4"), ("ShiftAdvNCPress", flag)];
    let (case, s) = processed_setup(&dir, "Tank", &tank(&params));
    assert_eq!(s.scheme.shifting_adv.map(|a| a.nc_press), Some(nc));
    let sc = &s.scheme;
    let eos = Tait {
        rho0: sc.rho0,
        b: sc.b,
        gamma: sc.gamma,
    };
    let mut state = s.state.clone();
    let nb = state.nb;
    let surface = state.pos[nb..]
        .iter()
        .map(|p| p[2])
        .fold(f64::MIN, f64::max)
        + 0.5 * DP;
    let mut seed = 2024u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 0.2 * DP
    };
    for i in nb..state.len() {
        state.pos[i][0] += rnd();
        state.pos[i][2] += rnd();
        state.rho[i] = eos.hydrostatic_density(-sc.gravity[2], surface - state.pos[i][2]);
    }
    let margin = 2.0 * sc.h + DP;
    let interior: Vec<usize> = (nb..state.len())
        .filter(|&i| {
            let p = state.pos[i];
            p[0] > margin && p[0] < W - margin && p[2] > margin && p[2] < surface - margin
        })
        .map(|i| state.idp[i] as usize)
        .collect();
    assert!(interior.len() > 20, "{} interior particles", interior.len());
    let mut motion = CaseMotion::new(&case, &s.bodies).expect("motion");
    let mut b = CpuBackend::new(sc.clone(), state, s.bodies.clone(), s.domain);
    let mut t = 0.0;
    let mut speeds = Vec::new();
    for _ in 0..6 {
        t += b.step(t, &mut motion).expect("step").dt;
        let st = b.state().expect("state").sorted_by_id();
        let speed = |&id: &usize| st.vel[id][0].hypot(st.vel[id][2]);
        speeds.push(interior.iter().map(speed).sum::<f64>() / interior.len() as f64);
    }
    let _ = std::fs::remove_dir_all(&dir);
    (speeds[0], speeds[5])
}

#[test]
fn the_non_conservative_pressure_stops_pushing_a_disordered_hydrostatic_interior() {
    let (first, conservative) = interior_speeds(false);
    let (first_nc, corrected) = interior_speeds(true);
    eprintln!(
        "mean interior speed after step 1: {first:.3e} m/s; after step 6: {conservative:.3e} m/s \
         conservative, {corrected:.3e} m/s with ShiftAdvNCPress=1"
    );
    assert_eq!(first, first_nc, "step 1 is conservative either way");
    assert!(
        conservative > first,
        "the conservative gradient of the disordered interior keeps pushing it"
    );
    assert!(
        corrected < first && corrected < 0.6 * conservative,
        "the corrected gradient does not stop the push: {corrected:.3e} m/s against \
         {conservative:.3e} m/s (conservative), {first:.3e} m/s after step 1"
    );
}

#[test]
fn advanced_shifting_moves_the_particles_by_less_than_a_spacing() {
    let dir = temp_dir("shiftadv-active");
    let (case, s) = processed_setup(&dir, "Tank", &tank(&ADV_ALE));
    assert!(s.scheme.shifting_adv.is_some_and(|a| a.ale));
    let mut motion = CaseMotion::new(&case, &s.bodies).expect("motion");
    let mut run = |scheme| {
        let mut b = CpuBackend::new(scheme, s.state.clone(), s.bodies.clone(), s.domain);
        let mut t = 0.0;
        for _ in 0..300 {
            t += b.step(t, &mut motion).expect("step").dt;
        }
        b.state().expect("state").sorted_by_id()
    };
    let plain = deltasph::physics::scheme::Scheme {
        shifting_adv: None,
        ..s.scheme.clone()
    };
    let a = run(s.scheme.clone());
    let b = run(plain);
    let nb = a.nb;
    let d: Vec<f64> = (nb..a.len())
        .map(|i| ((a.pos[i][0] - b.pos[i][0]).powi(2) + (a.pos[i][2] - b.pos[i][2]).powi(2)).sqrt())
        .collect();
    let (mean, max) = (
        d.iter().sum::<f64>() / d.len() as f64,
        d.iter().cloned().fold(0.0, f64::max),
    );
    eprintln!("shifted against unshifted after 300 steps: mean {mean:.3e} m, max {max:.3e} m");
    assert_eq!(a.len(), b.len(), "no particle left either run");
    assert!(
        mean > 1e-7,
        "advanced shifting changed nothing (mean {mean:.3e} m)"
    );
    assert!(max < DP, "a particle moved a spacing or more ({max:.3e} m)");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_corpus_sloshing_case_with_advanced_shifting_runs_without_losing_fluid() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let corpus = shared.join("compat-corpus/dualsphysics");
    let dir = temp_dir("shiftadv-sloshing");
    // The case names the roll-angle file of the SPHERIC 10 sloshing cases.
    std::fs::copy(
        corpus.join("CaseSloshingMotion/CaseSloshingMotionData.dat"),
        dir.join("SloshingMotionData.dat"),
    )
    .expect("copy the roll-angle file");
    let xml = std::fs::read_to_string(corpus.join("CaseSloshingAdvALE/CaseSloshingAdvALE_Def.xml"))
        .expect("case");
    let out = run_definition(
        &dir,
        "CaseSloshingAdvALE",
        &xml,
        &["-dp:0.008", "-tout:0.1", "-tmax:1", "-cpu"],
    );
    let all = parts(&out);
    let (first, last) = (&all[0], all.last().expect("PARTs"));
    assert!(
        last.stats.timestep >= 1.0 - 1e-6,
        "stopped at {}",
        last.stats.timestep
    );
    let nb = (first.data.nfixed + first.data.nmoving) as usize;
    let nfluid = first.data.idp.len() - nb;
    let fluid_last: Vec<usize> = (0..last.data.idp.len())
        .filter(|&i| last.data.idp[i] as usize >= nb)
        .collect();
    assert_eq!(fluid_last.len(), nfluid, "fluid particles were excluded");
    assert_eq!(last.stats.nout, 0, "PartOut holds excluded particles");
    // In the tank's frame (roll about y through the origin; the bottom row gives the angle)
    // every fluid particle lies inside the inner box of 0.9 × 0.512 m.
    let is_wall = |id: u32| (id as usize) < nb;
    let zmin = (0..first.data.idp.len())
        .filter(|&i| is_wall(first.data.idp[i]))
        .map(|i| first.data.pos[i][2])
        .fold(f64::INFINITY, f64::min);
    let bottom: Vec<[f64; 3]> = (0..first.data.idp.len())
        .filter(|&i| is_wall(first.data.idp[i]) && (first.data.pos[i][2] - zmin).abs() < 1e-3)
        .map(|i| {
            let id = first.data.idp[i];
            let j = last
                .data
                .idp
                .iter()
                .position(|&x| x == id)
                .expect("wall particle");
            last.data.pos[j]
        })
        .collect();
    assert!(bottom.len() > 10, "the bottom wall row is found");
    let (l, r) = bottom.iter().fold((bottom[0], bottom[0]), |(l, r), p| {
        (
            if p[0] < l[0] { *p } else { l },
            if p[0] > r[0] { *p } else { r },
        )
    });
    let angle = (r[2] - l[2]).atan2(r[0] - l[0]);
    let (c, s) = (angle.cos(), angle.sin());
    let mut worst: f64 = 0.0;
    for &i in &fluid_last {
        let p = last.data.pos[i];
        let (x, z) = (c * p[0] + s * p[2], -s * p[0] + c * p[2]);
        worst = worst.max(x.abs() - 0.45).max(-z).max(z - 0.512);
    }
    eprintln!(
        "roll angle at 1 s {:.2}°, fluid beyond the inner box by at most {worst:.4} m",
        angle.to_degrees()
    );
    assert!(
        worst < 0.5 * 0.008,
        "fluid outside the tank by {worst:.4} m"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn what_advanced_shifting_does_not_implement_is_refused_by_name() {
    let dir = temp_dir("shiftadv-refused");
    let refused = |name: &str, xml: String, key: &str| {
        let def = dir.join(format!("{name}_Def.xml"));
        std::fs::write(&def, xml).expect("write");
        let base = dir.join(name);
        let code = deltasph::cli::main(vec![
            "deltasph".into(),
            "gencase".into(),
            def.into_os_string(),
            base.clone().into_os_string(),
        ]);
        assert_eq!(code, 0);
        let loaded = deltasph::case::load(&base.with_extension("xml"), &Default::default());
        let case = loaded.case.expect("case");
        let data = deltasph::io::particles::read(base.with_extension("bi4")).expect("bi4");
        let err = deltasph::solver::setup::setup(&case, &data)
            .err()
            .unwrap_or_else(|| panic!("{name}: the case should be refused"))
            .to_string();
        assert!(err.contains(key), "{name}: the message names {key}: {err}");
    };
    refused(
        "Verlet",
        tank(&[("Shifting", "4")]).replacen(
            r#"key="StepAlgorithm" value="2""#,
            r#"key="StepAlgorithm" value="1""#,
            1,
        ),
        "StepAlgorithm=2",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_gpu_backend_compiles_the_advanced_shifting_passes_only_for_shifting_4() {
    let Some(ctx) = common::gpu::gpu_context() else {
        return;
    };
    let dir = temp_dir("shiftadv-gpu");
    let kernels = |name: &str, xml: &str, ctx| {
        let sub = dir.join(name);
        std::fs::create_dir_all(&sub).expect("a case directory");
        let (_, s) = processed_setup(&sub, "Tank", xml);
        deltasph::backend::gpu::GpuBackend::with_context(ctx, s.scheme, s.state, s.bodies, s.domain)
            .expect("the GPU backend starts")
            .kernels()
    };
    let with = kernels("with", &tank(&ADV_ALE), ctx);
    for k in [
        "fs_detect[",
        "fs_umbrella[",
        "fs_preloop[",
        "adv_forces[predictor,ALE",
        "adv_forces[corrector,ALE",
        "reorder_adv",
    ] {
        assert!(
            with.iter().any(|n| n.starts_with(k)),
            "{k} is compiled for Shifting=4: {with:?}"
        );
    }
    let nc = kernels(
        "nc",
        &tank(&[("Shifting", "4"), ("ShiftAdvNCPress", "1")]),
        common::gpu::gpu_context().expect("a second GPU context"),
    );
    for k in [
        "adv_forces[predictor,NCPress",
        "adv_forces[corrector,NCPress",
    ] {
        assert!(
            nc.iter().any(|n| n.starts_with(k)),
            "{k} is compiled for ShiftAdvNCPress=1: {nc:?}"
        );
    }
    let third = common::gpu::gpu_context().expect("a third GPU context");
    let without = kernels("without", &tank(&[]), third);
    assert!(
        !without
            .iter()
            .any(|n| n.starts_with("fs_") || n.starts_with("adv_") || n.starts_with("reorder_adv")),
        "a case without Shifting=4 compiles none of its passes: {without:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
