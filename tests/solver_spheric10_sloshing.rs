//! SPHERIC benchmark 10 (the rolling tank of Souto-Iglesias & Botia-Vera, lateral water impact,
//! 18% fill), as DualSPHysics ships it (`CaseSloshingMotion`: the measured roll angle as an
//! `mvrotfile`, δ = 0.1 Fourtakas full, artificial viscosity 0.05, symplectic), run unchanged
//! for its whole 8.35 s. A violent case: waves break against the walls at every roll.
//!
//! The case file is run as it is, with one command-line override so that the test fits CI:
//! `-dp:0.006` (three times the case's 0.002 m, 2,554 particles instead of about 25,000). The
//! CPU run is made once per test binary and serves both tests.
//!
//! CPU: the run reaches 8.35 s, no fluid particle is excluded (none in PartOut, every fluid
//! particle present in the last PART), and the fluid stays inside the tank, which rolls about
//! the y axis through the bottom centre: in the tank's own frame every fluid particle lies
//! within the inner box of 0.9 × 0.508 m.
//!
//! GPU against CPU: the GPU backend restarts from the CPU run's PART at 2.2 s (`-partbegin`)
//! and runs through the first impact on the left wall to 2.8 s. Both runs' pressure at
//! Sensor 1 is measured as the DualSPHysics reference run measures it (BoundaryVTK carries the
//! probe with the tank, MeasureTool interpolates the fluid with `-kcusedummy:0 -kclimit:0.5`),
//! PART by PART; the RMS of the difference must stay within 5% of the CPU series' peak. The
//! GPU run must keep every fluid particle and every value finite.

mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::run::{parts, run_definition, temp_dir};

/// The PART the GPU restarts from (t = 2.2 s at the case's TimeOut of 0.01 s) and the end of
/// the compared window.
const RESTART_PART: u32 = 220;
const WINDOW_END: f64 = 2.8;

/// Sensor 1 in the tank's initial frame (the reference run's probe).
const SENSOR: &str = "10:-0.4461:0:0.093";

/// The CPU run of the whole case (once per test binary): its output directory.
fn cpu_run() -> Option<&'static Path> {
    static OUT: OnceLock<Option<PathBuf>> = OnceLock::new();
    OUT.get_or_init(|| {
        let shared = common::shared_dir()?;
        let src = shared.join("compat-corpus/dualsphysics/CaseSloshingMotion");
        let dir = temp_dir("spheric10");
        std::fs::copy(
            src.join("CaseSloshingMotionData.dat"),
            dir.join("CaseSloshingMotionData.dat"),
        )
        .expect("copy the roll-angle file");
        let xml = std::fs::read_to_string(src.join("CaseSloshingMotion_Def.xml")).expect("case");
        Some(run_definition(
            &dir,
            "CaseSloshingMotion",
            &xml,
            &["-dp:0.006", "-cpu"],
        ))
    })
    .as_deref()
}

#[test]
fn spheric10_runs_its_8_35_s_without_losing_fluid() {
    let Some(out) = cpu_run() else {
        return;
    };
    let all = parts(out);
    let first = &all[0];
    let last = all.last().expect("PARTs");
    assert!(
        last.stats.timestep >= 8.35 - 1e-6,
        "the run stopped at {}",
        last.stats.timestep
    );
    let nb = (first.data.nfixed + first.data.nmoving) as usize;
    let nfluid = first.data.idp.len() - nb;
    let fluid_last = last
        .data
        .idp
        .iter()
        .filter(|&&id| id as usize >= nb)
        .count();
    assert_eq!(
        fluid_last, nfluid,
        "fluid particles were excluded during the run"
    );
    assert_eq!(last.stats.nout, 0, "PartOut holds excluded particles");
    // The roll angle at the last PART, from the tank's own particles: the bottom row's slope.
    let zmin = first.data.pos[..]
        .iter()
        .zip(&first.data.idp)
        .filter(|(_, &id)| (id as usize) < nb)
        .map(|(p, _)| p[2])
        .fold(f64::INFINITY, f64::min);
    let bottom: Vec<[f64; 3]> = first
        .data
        .idp
        .iter()
        .zip(&first.data.pos)
        .filter(|(&id, p)| (id as usize) < nb && (p[2] - zmin).abs() < 1e-3)
        .map(|(&id, _)| {
            let k = last
                .data
                .idp
                .iter()
                .position(|&j| j == id)
                .expect("wall id");
            last.data.pos[k]
        })
        .collect();
    assert!(bottom.len() > 10, "the bottom wall row is found");
    let (l, r) = bottom.iter().fold(([0.0; 3], [0.0; 3]), |(l, r), p| {
        (
            if p[0] < l[0] { *p } else { l },
            if p[0] > r[0] { *p } else { r },
        )
    });
    let angle = (r[2] - l[2]).atan2(r[0] - l[0]);
    let (c, s) = (angle.cos(), angle.sin());
    let mut worst: f64 = 0.0;
    for (id, p) in last.data.idp.iter().zip(&last.data.pos) {
        if (*id as usize) < nb {
            continue;
        }
        // Into the tank frame (rotation about y through the origin).
        let x = c * p[0] + s * p[2];
        let z = -s * p[0] + c * p[2];
        worst = worst.max(x.abs() - 0.45).max(-z).max(z - 0.508);
    }
    eprintln!(
        "{nfluid} fluid particles kept to t = {:.3} s; tank angle at the end {:.3}°; worst distance outside the inner tank {worst:.4} m",
        last.stats.timestep,
        angle.to_degrees()
    );
    assert!(
        worst < 0.006,
        "a fluid particle is {worst:.4} m outside the tank (more than dp)"
    );
}

/// Runs a subcommand of `deltasph` in-process and asserts that it succeeds.
fn deltasph(args: &[&str]) {
    let mut argv: Vec<std::ffi::OsString> = vec!["deltasph".into()];
    argv.extend(args.iter().map(|a| a.into()));
    assert_eq!(deltasph::cli::main(argv), 0, "deltasph {args:?} failed");
}

/// Sensor 1's path, one row per PART of the whole CPU run: BoundaryVTK from PART 0, where the
/// probe's coordinates are given (a directory that starts at a later PART would take them there).
fn sensor_path(cpu_data: &Path, work: &Path) -> PathBuf {
    let base = work.join("Sensor");
    deltasph(&[
        "boundaryvtk",
        "-motiondata",
        cpu_data.to_str().unwrap(),
        &format!("-saveposmotion:{SENSOR}"),
        base.to_str().unwrap(),
    ]);
    work.join("Sensor_mk0010.csv")
}

/// Sensor 1's pressure of every PART of `data` from `first` on, as (PART, time, pressure):
/// MeasureTool on the probe path with the reference run's options.
fn sensor_pressure(data: &Path, path: &Path, work: &Path, first: u32) -> Vec<(u32, f64, f64)> {
    let base = work.join("_Pressure");
    deltasph(&[
        "measuretool",
        "-dirin",
        data.to_str().unwrap(),
        &format!("-first:{first}"),
        "-pointspos",
        path.to_str().unwrap(),
        "-onlytype:-all,+fluid",
        "-vars:-all,+press",
        "-kcusedummy:0",
        "-kclimit:0.5",
        "-savecsv",
        base.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(work.join("_Pressure_Press.csv")).expect("pressure CSV");
    text.lines()
        .skip(4)
        .map(|l| {
            let f: Vec<&str> = l.split(';').collect();
            let v = |i: usize| f[i].trim().parse::<f64>().expect("a number");
            (v(0) as u32, v(1), v(2))
        })
        .collect()
}

#[test]
fn spheric10_sensor_pressure_on_the_gpu_follows_the_cpu_through_the_first_impact() {
    let Some(cpu) = cpu_run() else {
        return;
    };
    if common::gpu::gpu_context().is_none() {
        return;
    }
    let dir = temp_dir("spheric10-gpu");
    let gpu = dir.join("gpu");
    deltasph(&[
        "run",
        cpu.join("CaseSloshingMotion.xml").to_str().unwrap(),
        gpu.to_str().unwrap(),
        "-gpu",
        &format!("-partbegin:{RESTART_PART}"),
        cpu.join("data").to_str().unwrap(),
        &format!("-tmax:{WINDOW_END}"),
    ]);

    let gpu_parts = parts(&gpu);
    let last = gpu_parts.last().expect("GPU PARTs");
    assert!(
        last.stats.timestep >= WINDOW_END - 1e-6,
        "the GPU run stopped at {}",
        last.stats.timestep
    );
    assert_eq!(last.stats.nout, 0, "the GPU run excluded particles");
    assert_eq!(last.data.idp.len(), gpu_parts[0].data.idp.len());
    for p in &gpu_parts {
        let finite = p.data.pos.iter().flatten().all(|v| v.is_finite())
            && p.data.vel.iter().flatten().all(|v| v.is_finite())
            && p.data.rhop.iter().all(|v| v.is_finite());
        assert!(finite, "PART {} holds a non-finite value", p.stats.cpart);
    }

    let work_cpu = dir.join("post-cpu");
    let work_gpu = dir.join("post-gpu");
    for d in [&work_cpu, &work_gpu] {
        std::fs::create_dir_all(d).unwrap();
    }
    let path = sensor_path(&cpu.join("data"), &work_cpu);
    let on_cpu = sensor_pressure(&cpu.join("data"), &path, &work_cpu, RESTART_PART);
    let on_gpu = sensor_pressure(&gpu.join("data"), &path, &work_gpu, RESTART_PART);
    let pairs: Vec<(f64, f64, f64)> = on_gpu
        .iter()
        .filter_map(|&(part, t, pg)| {
            on_cpu.iter().find(|c| c.0 == part).map(|&(_, tc, pc)| {
                assert!((t - tc).abs() < 1e-3, "PART {part}: t {t} against {tc}");
                (t, pc, pg)
            })
        })
        .collect();
    let expected = ((WINDOW_END - 2.2) / 0.01).round() as usize;
    assert!(
        pairs.len() >= expected,
        "{} PARTs compared, {expected} expected",
        pairs.len()
    );
    let peak = pairs.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let rms = (pairs.iter().map(|p| (p.2 - p.1).powi(2)).sum::<f64>() / pairs.len() as f64).sqrt();
    let (tpeak, _, gpu_at_peak) = pairs.iter().copied().fold(
        (0.0, 0.0, 0.0),
        |a: (f64, f64, f64), b| {
            if b.1.abs() > a.1.abs() {
                b
            } else {
                a
            }
        },
    );
    eprintln!(
        "Sensor 1, {} PARTs from t = 2.2 s: CPU peak {peak:.1} Pa at {tpeak:.2} s (GPU there {gpu_at_peak:.1} Pa); RMS of GPU − CPU {rms:.2} Pa = {:.2}% of the peak",
        pairs.len(),
        100.0 * rms / peak
    );
    assert!(
        peak > 10.0,
        "the window holds no impact on Sensor 1 (peak {peak} Pa)"
    );
    assert!(
        rms <= 0.05 * peak,
        "the GPU's Sensor-1 pressure differs from the CPU's by {rms:.2} Pa RMS, more than 5% of the {peak:.1} Pa peak"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
