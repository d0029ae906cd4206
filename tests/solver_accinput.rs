//! `<accinputs>`: accelerations imposed on fluid blocks (sloshing by a moving frame), run end to
//! end through `deltasph run`.
//!
//! - Free blocks without gravity or walls: nothing but the table acts on them, so a targeted block
//!   moves as the double integral of the table inside the input's time window, and a block the
//!   input does not target stays exactly where it is.
//! - A tank under a constant sideways acceleration a (ramped in over one sloshing period, so
//!   that hardly any sloshing is left): its free surface tilts to slope s = a/g, which moves the
//!   horizontal centre of mass by s·W²/(12·H), to first order in dp.
//! - An input naming a fluid block the case lacks is refused with the input and the mk named.

mod common;

use std::process::Command;

use common::cases::{definition, params, walled_tank_2d, with_special};
use common::run::{parts, run_definition, temp_dir};

/// The imposed acceleration a_x(t) of the free-block test: a ramp to 2 m/s² at 0.1 s, held to
/// 0.2 s, back to 0 at 0.3 s (the table's rows).
fn ax(t: f64) -> f64 {
    if t <= 0.1 {
        20.0 * t
    } else if t <= 0.2 {
        2.0
    } else if t <= 0.3 {
        2.0 - 20.0 * (t - 0.2)
    } else {
        0.0
    }
}

/// x(t) − x(0) of a particle at rest at t = 0 under a_x inside the window [start, end]: the
/// double integral by the trapezoidal rule on a fine grid (exact enough: a_x is piecewise
/// linear).
fn displacement_x(t: f64, start: f64, end: f64) -> f64 {
    let n = 200_000;
    let h = t / n as f64;
    let (mut v, mut x) = (0.0, 0.0);
    let a = |s: f64| if s >= start && s <= end { ax(s) } else { 0.0 };
    for i in 0..n {
        let (s0, s1) = (i as f64 * h, (i + 1) as f64 * h);
        let v1 = v + 0.5 * h * (a(s0) + a(s1));
        x += 0.5 * h * (v + v1);
        v = v1;
    }
    x
}

/// The table as `<acctimes>` rows (`inline`) or as an `<acctimesfile>` CSV beside the
/// definition, which a run into another directory must find there (GenCase copies it).
#[test]
fn free_blocks_follow_the_table_inside_its_window_and_untargeted_blocks_stay() {
    free_blocks_follow_the_table(true);
}

#[test]
fn an_acctimesfile_beside_the_definition_runs_into_another_directory() {
    free_blocks_follow_the_table(false);
}

fn free_blocks_follow_the_table(inline: bool) {
    let dp = 0.01;
    let (start, end, tmax) = (0.05, 0.25, 0.3);
    let commands = r#"          <setmkfluid mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="-1" z="0" /><size x="0.1" y="2" z="0.1" /></drawbox>
          <setmkfluid mk="1" />
          <drawbox><boxfill>solid</boxfill><point x="0.3" y="-1" z="0" /><size x="0.1" y="2" z="0.1" /></drawbox>"#;
    let prm = params(&[
        ("StepAlgorithm", "2".into()),
        ("Kernel", "2".into()),
        ("ViscoTreatment", "1".into()),
        ("Visco", "0.05".into()),
        ("DensityDT", "2".into()),
        ("TimeMax", tmax.to_string()),
        ("TimeOut", "0.05".into()),
    ]) + r#"
      <simulationdomain>
        <posmin x="default - 1" y="default" z="default - 1" />
        <posmax x="default + 1" y="default" z="default + 1" />
      </simulationdomain>"#;
    // No gravity: the speed of sound is given, since it cannot come from g·H.
    let xml = definition(
        dp,
        1.2,
        [-0.05, 0.0, -0.05],
        [0.45, 0.0, 0.15],
        commands,
        "",
        &prm,
    )
    .replace(
        r#"<gravity x="0" y="0" z="-9.81" />"#,
        r#"<gravity x="0" y="0" z="0" />"#,
    )
    .replace(
        r#"<speedsystem value="0" auto="true" />"#,
        r#"<speedsystem value="1" auto="false" />"#,
    );
    let rows = [(0.0, 0.0), (0.1, 2.0), (0.2, 2.0), (0.3, 0.0)];
    let table = if inline {
        let rows: String = rows
            .iter()
            .map(|(t, a)| format!("\n            <timevalue time=\"{t}\" linx=\"{a}\" />"))
            .collect();
        format!("<acctimes>{rows}\n          </acctimes>")
    } else {
        r#"<acctimesfile value="acc.csv" />"#.to_string()
    };
    let special = format!(
        r#"      <accinputs>
        <accinput mkfluid="0">
          <time start="{start}" end="{end}" />
          <acccentre x="0" y="0" z="0" />
          <globalgravity value="1" />
          {table}
        </accinput>
      </accinputs>"#
    );
    let dir = temp_dir(if inline {
        "accinput-free"
    } else {
        "accinput-file"
    });
    let csv: String = rows
        .iter()
        .map(|(t, a)| format!("{t};{a};0;0;0;0;0\n"))
        .collect();
    std::fs::write(
        dir.join("acc.csv"),
        format!(
            "#Time;LinearAccX;LinearAccY;LinearAccZ;AngularAccX;AngularAccY;AngularAccZ\n{csv}"
        ),
    )
    .expect("write the table");
    let out = run_definition(&dir, "Free", &with_special(&xml, &special), &["-cpu"]);
    let all = parts(&out);
    let by_id = |d: &deltasph::io::particles::ParticleData| {
        let mut v: Vec<(u32, [f64; 3])> =
            d.idp.iter().copied().zip(d.pos.iter().copied()).collect();
        v.sort_by_key(|e| e.0);
        v
    };
    let first = by_id(&all[0].data);
    let last = all.last().expect("PARTs");
    let fin = by_id(&last.data);
    assert_eq!(fin.len(), first.len(), "no particle may leave the run");
    let time = last.stats.timestep;
    let expected = displacement_x(time, start, end);
    let mut worst_moved: f64 = 0.0;
    let mut worst_still: f64 = 0.0;
    for i in 0..first.len() {
        assert_eq!(fin[i].0, first[i].0);
        let dx = fin[i].1[0] - first[i].1[0];
        let dz = fin[i].1[2] - first[i].1[2];
        if first[i].1[0] < 0.2 {
            worst_moved = worst_moved.max((dx - expected).abs()).max(dz.abs());
        } else {
            worst_still = worst_still.max(dx.abs()).max(dz.abs());
        }
    }
    eprintln!(
        "t = {time:.4} s: expected shift {expected:.6} m, targeted block off by at most {worst_moved:.3e} m, untargeted block moved {worst_still:.3e} m"
    );
    assert!(expected > 0.04, "the test would prove little: {expected}");
    // The table is sampled at the start of every step (DualSPHysics' convention), a first-order
    // error of at most |da/dt|·Δt·T/2 + a·Δt at the window edges: 20 m/s³ · 1e-3 s · 0.3 s / 2
    // + 2 m/s² · 1e-3 s · 0.3 s ≈ 4e-3 m for any Δt ≤ 1 ms; here Δt is far smaller, so 5e-4 m
    // (1.2% of the shift) is a strict bound that a table read at the wrong time or outside its
    // window exceeds many times over.
    assert!(
        worst_moved < 5e-4,
        "the targeted block is {worst_moved:.3e} m off the analytic path"
    );
    assert!(
        worst_still < 1e-9,
        "the untargeted block moved by {worst_still:.3e} m"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The relative error of the centre-of-mass shift of the tilt test at spacing `dp`.
fn tilt_error(dp: f64) -> f64 {
    // Fluid particles x = 0 … L0, z = 0 … D0: width W = L0 + dp, depth H = D0 + dp.
    let (l0, d0) = (0.4 - dp, 0.1 - dp);
    let (w, h) = (l0 + dp, d0 + dp);
    let g = 9.81;
    let a = 0.1 * g;
    let k = std::f64::consts::PI / w;
    let period = 2.0 * std::f64::consts::PI / (g * k * (k * h).tanh()).sqrt();
    // A linear ramp over one period leaves (ideally) no oscillation of the first mode.
    let ramp = period;
    let tmax = ramp + period;
    let t = 3.0 * dp;
    let commands = format!(
        r#"{tank}
          <setmkfluid mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="-1" z="0" /><size x="{l0}" y="2" z="{d0}" /></drawbox>"#,
        tank = walled_tank_2d(dp, l0, 0.2),
    );
    let prm = params(&[
        ("StepAlgorithm", "2".into()),
        ("Kernel", "2".into()),
        ("ViscoTreatment", "1".into()),
        ("Visco", "0.05".into()),
        ("DensityDT", "1".into()),
        ("DensityDTRenormalised", "1".into()),
        ("TimeMax", format!("{tmax:.4}")),
        ("TimeOut", "0.02".into()),
    ]);
    let xml = definition(
        dp,
        1.2,
        [-t - dp, 0.0, -t - dp],
        [l0 + t + dp, 0.0, 0.25],
        &commands,
        "",
        &prm,
    );
    let special = format!(
        r#"      <accinputs>
        <accinput mkfluid="0">
          <acccentre x="0" y="0" z="0" />
          <globalgravity value="1" />
          <acctimes>
            <timevalue time="0" linx="0" />
            <timevalue time="{ramp:.6}" linx="{a:.6}" />
          </acctimes>
        </accinput>
      </accinputs>"#
    );
    let dir = temp_dir(&format!("accinput-tilt-{dp}"));
    let out = run_definition(&dir, "Tilt", &with_special(&xml, &special), &["-cpu"]);
    let all = parts(&out);
    let xcm = |d: &deltasph::io::particles::ParticleData| {
        let nb = (d.nfixed + d.nmoving + d.nfloat) as u32;
        let f: Vec<f64> = d
            .idp
            .iter()
            .zip(&d.pos)
            .filter(|(&id, _)| id >= nb)
            .map(|(_, p)| p[0])
            .collect();
        f.iter().sum::<f64>() / f.len() as f64
    };
    let x0 = xcm(&all[0].data);
    // The mean over the last period (after the ramp).
    let tail: Vec<f64> = all
        .iter()
        .filter(|p| p.stats.timestep > ramp + 1e-9)
        .map(|p| xcm(&p.data) - x0)
        .collect();
    assert!(tail.len() > 20, "too few PARTs after the ramp");
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    let swing = tail.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - tail.iter().cloned().fold(f64::INFINITY, f64::min);
    let theory = (a / g) * w * w / (12.0 * h);
    let err = mean / theory - 1.0;
    eprintln!(
        "period {period:.4} s: centre-of-mass shift {mean:.5} m (theory {theory:.5} m, {:+.2}%), swing after the ramp {swing:.5} m",
        100.0 * err
    );
    assert!(
        swing < 0.2 * theory,
        "dp {dp}: the surface still sloshes ({swing:.5} m swing against a {theory:.5} m shift)"
    );
    let _ = std::fs::remove_dir_all(&dir);
    err
}

#[test]
fn a_constant_sideways_acceleration_tilts_the_surface_to_a_over_g() {
    // The error comes from the walls: DBC keeps the fluid a fraction of dp off each wall, so the
    // tank is effectively narrower by O(dp) and the shift (∝ W²) is short by O(dp/W): −7.9% at
    // dp = 0.01 and −4.2% at dp = 0.005 when this test was written, first order, extrapolating
    // to −0.5%. The test holds the finer run within 6%, the halving of the error with dp (ratio
    // below 0.65), and the first-order extrapolation to dp → 0, 2·e(dp/2) − e(dp), within 2%.
    let coarse = tilt_error(0.01);
    let fine = tilt_error(0.005);
    let extrapolated = 2.0 * fine - coarse;
    eprintln!(
        "errors: {:+.2}% at dp 0.01, {:+.2}% at dp 0.005, extrapolated {:+.2}%",
        100.0 * coarse,
        100.0 * fine,
        100.0 * extrapolated
    );
    assert!(fine.abs() < 0.06, "error {:+.2}% at dp 0.005", 100.0 * fine);
    assert!(
        fine.abs() < 0.65 * coarse.abs(),
        "the error does not converge: {:+.2}% → {:+.2}%",
        100.0 * coarse,
        100.0 * fine
    );
    assert!(
        extrapolated.abs() < 0.02,
        "the extrapolated shift is {:+.2}% off a/g",
        100.0 * extrapolated
    );
}

#[test]
fn an_accinput_on_a_missing_fluid_block_is_refused_with_its_mk() {
    let dp = 0.02;
    let commands = format!(
        r#"{tank}
          <setmkfluid mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="-1" z="0" /><size x="0.2" y="2" z="0.1" /></drawbox>"#,
        tank = walled_tank_2d(dp, 0.2, 0.2),
    );
    let prm = params(&[
        ("Visco", "0.05".into()),
        ("TimeMax", "0.01".into()),
        ("TimeOut", "0.01".into()),
    ]);
    let xml = definition(
        dp,
        1.2,
        [-0.1, 0.0, -0.1],
        [0.3, 0.0, 0.3],
        &commands,
        "",
        &prm,
    );
    let special = r#"      <accinputs>
        <accinput mkfluid="5">
          <acccentre x="0" y="0" z="0" />
          <globalgravity value="1" />
          <acctimes><timevalue time="0" linx="1" /></acctimes>
        </accinput>
      </accinputs>"#;
    let dir = temp_dir("accinput-missing");
    let def = dir.join("Missing_Def.xml");
    std::fs::write(&def, with_special(&xml, special)).expect("write");
    let run = Command::new(env!("CARGO_BIN_EXE_deltasph"))
        .arg("run")
        .arg(&def)
        .arg(dir.join("out"))
        .output()
        .expect("run deltasph");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "the run must fail");
    assert!(
        stderr.contains("<accinput> 1") && stderr.contains("mkfluid=5"),
        "the message names the input and the block: {stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
