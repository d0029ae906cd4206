//! Gauges (`<special><gauges>`) and high-rate probes (`--probes`) computed during a run, on a
//! settling 2D hydrostatic tank (inner 0.3 m × 0.2 m of water, dp = 0.01, δ-SPH, DBC,
//! symplectic, 0.5 s): the SWL gauge finds the water surface within dp, the velocity gauge stays
//! near rest, MaxZ finds the top particle row, the force gauge on the tank carries the water's
//! weight, the probes follow ρ0·g·(H − z) and write one row per N steps, each CSV header is
//! DualSPHysics' string, and `savevtkpart` writes `gaugesvtks/Gauges…_<name>_XXXX.vtk` at every
//! PART with the CSV's last measurement (and `CfgGauge_InitPoints.vtk` at the start).
mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::cases::with_special;
use common::run::{parts, run_definition, temp_dir};
use common::tank::tank_xml;

const DP: f64 = 0.01;
const W: f64 = 0.3;
const DEPTH: f64 = 0.2;
const TMAX: f64 = 0.5;
const RHO0: f64 = 1000.0;
const G: f64 = 9.81;
/// The probes are sampled every this many steps.
const EVERY: u64 = 5;
/// The geometric free surface: the top particle row (z = DEPTH) plus half a spacing.
const SURFACE: f64 = DEPTH + 0.5 * DP;

const GAUGES: &str = r#"      <gauges>
        <default>
          <output value="true" />
          <computedt value="0.01" />
          <outputdt value="0" />
          <savevtkpart value="true" />
        </default>
        <velocity name="Vmid"><point x="0.15" y="0" z="0.1" /></velocity>
        <velocity name="Vwindow">
          <savevtkpart value="false" />
          <computedt value="0.02" />
          <computetime start="0.1" end="0.2" />
          <point x="0.15" y="0" z="0.1" />
        </velocity>
        <velocity name="Vsteps">
          <savevtkpart value="false" />
          <computedt value="0" />
          <outputdt value="0.05" />
          <point x="0.15" y="0" z="0.1" />
        </velocity>
        <velocity name="Quiet">
          <output value="false" />
          <savevtkpart value="false" />
          <point x="0.15" y="0" z="0.1" />
        </velocity>
        <swl name="Smid">
          <pointdp coefdp="0.5" />
          <point0 x="0.15" y="0" z="0.05" />
          <point2 x="0.15" y="0" z="0.35" />
        </swl>
        <maxz name="Zmid">
          <point0 x="0.15" y="0" z="0" />
          <height value="0.35" />
          <distlimit coefdp="1" />
        </maxz>
        <force name="Tank"><target mkbound="0" /></force>
      </gauges>"#;

/// The run shared by the tests (made once): its output directory.
fn run() -> &'static Path {
    static OUT: OnceLock<PathBuf> = OnceLock::new();
    OUT.get_or_init(|| {
        let dir = temp_dir("gauges");
        let points = dir.join("probes.txt");
        std::fs::write(&points, "POINTS\n0.15 0 0.05\n0.15 0 0.1\n").expect("points file");
        let xml = with_special(&tank_xml(false, DP, 1.5, W, DEPTH, TMAX, 0.05), GAUGES);
        let every = EVERY.to_string();
        let args = [
            "--probes",
            points.to_str().expect("utf-8 path"),
            "--probe-every",
            &every,
        ];
        run_definition(&dir, "Tank", &xml, &args)
    })
}

/// The rows of a `;` CSV after `skip` header lines.
fn rows(path: &Path, skip: usize) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip(skip)
        .map(|l| {
            l.split(';')
                .map(|v| v.trim().parse::<f64>().expect("a number"))
                .collect()
        })
        .collect()
}

fn first_line(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines().next().unwrap_or_default().to_string()
}

#[test]
fn gauge_csv_headers_are_dualsphysics_strings() {
    let out = run();
    for (file, header) in [
        (
            "GaugesVel_Vmid.csv",
            "time [s];velx [m/s];vely [m/s];velz [m/s];posx [m];posy [m];posz [m]",
        ),
        (
            "GaugesSWL_Smid.csv",
            "time [s];swlx [m];swly [m];swlz [m];pos0x [m];pos0y [m];pos0z [m];pos2x [m];pos2y [m];pos2z [m]",
        ),
        (
            "GaugesMaxZ_Zmid.csv",
            "time [s];zmax [m];posx [m];posy [m];posz [m]",
        ),
        (
            "GaugesForce_Tank.csv",
            "time [s];force [N];forcex [N];forcey [N];forcez [N]",
        ),
    ] {
        assert_eq!(first_line(&out.join(file)), header, "{file}");
    }
    // `<output>` off (DualSPHysics' default): no file, and a warning says so.
    assert!(!out.join("GaugesVel_Quiet.csv").exists());
    let log = std::fs::read_to_string(out.join("Run.out")).expect("Run.out");
    assert!(
        log.contains("*** Warning:") && log.contains("\"Quiet\": <output> is off"),
        "Run.out does not warn about the gauge without output"
    );
}

#[test]
fn gauges_follow_computedt_computetime_and_outputdt() {
    let out = run();
    // computedt 0.01 over [0, TimeMax]: t = 0 and the first step past each multiple (the last
    // step may end past TimeMax, outside the window).
    let mid = rows(&out.join("GaugesVel_Vmid.csv"), 1);
    assert!(
        (50..=51).contains(&mid.len()),
        "Vmid: {} rows, not those at 0, 0.01, …, 0.5",
        mid.len()
    );
    assert_eq!(mid[0][0], 0.0);
    for (k, r) in mid.iter().enumerate().skip(1) {
        let t = r[0];
        assert!(
            t >= 0.01 * k as f64 - 1e-6 && t < 0.01 * k as f64 + 1e-3,
            "Vmid row {k} at t={t}"
        );
    }
    // computetime [0.1, 0.2] at 0.02: 0.1 (or the step after it), …, up to 0.2.
    let window = rows(&out.join("GaugesVel_Vwindow.csv"), 1);
    assert!(
        (5..=6).contains(&window.len()),
        "Vwindow: {} rows",
        window.len()
    );
    assert!(window.iter().all(|r| (0.1..=0.2).contains(&r[0])));
    // computedt 0 (every step) with outputdt 0.05: one row per 0.05 s.
    let steps = rows(&out.join("GaugesVel_Vsteps.csv"), 1);
    assert!(
        (10..=11).contains(&steps.len()),
        "Vsteps: {} rows, not those at 0, 0.05, …, 0.5",
        steps.len()
    );
    for w in steps.windows(2) {
        let gap = w[1][0] - w[0][0];
        assert!((gap - 0.05).abs() < 1e-3, "Vsteps: gap {gap}");
    }
}

#[test]
fn swl_gauge_finds_the_water_surface_within_dp() {
    let swl = rows(&run().join("GaugesSWL_Smid.csv"), 1);
    let worst = swl
        .iter()
        .map(|r| (r[3] - SURFACE).abs())
        .fold(0.0, f64::max);
    eprintln!("SWL: worst |z − {SURFACE}| = {worst:.5} m");
    assert!(
        worst < DP,
        "SWL is {worst:.4} m from the surface (tolerance dp)"
    );
    assert!(swl.iter().all(|r| (r[1] - 0.15).abs() < 1e-9));
}

#[test]
fn velocity_gauge_stays_near_rest() {
    let vel = rows(&run().join("GaugesVel_Vmid.csv"), 1);
    // The start-up wave of a tank released from the hydrostatic state moves at a few cm/s at
    // most; a still tank reads 0.
    let speed = |r: &Vec<f64>| (r[1] * r[1] + r[2] * r[2] + r[3] * r[3]).sqrt();
    let worst = vel.iter().map(speed).fold(0.0, f64::max);
    let late = vel[25..].iter().map(speed).fold(0.0, f64::max);
    eprintln!("velocity gauge: max |v| {worst:.4} m/s, after 0.25 s {late:.4} m/s");
    assert!(worst < 0.05, "max |v| = {worst} m/s ≥ 0.05 m/s");
    assert!(late < 0.02, "|v| after 0.25 s = {late} m/s ≥ 0.02 m/s");
}

#[test]
fn maxz_gauge_finds_the_top_particle_row() {
    let zmax = rows(&run().join("GaugesMaxZ_Zmid.csv"), 1);
    let worst = zmax
        .iter()
        .map(|r| (r[1] - DEPTH).abs())
        .fold(0.0, f64::max);
    eprintln!("MaxZ: worst |z − {DEPTH}| = {worst:.5} m");
    assert!(
        worst < 0.5 * DP,
        "MaxZ {worst:.4} m from the top row (tolerance dp/2)"
    );
}

#[test]
fn force_gauge_on_the_tank_carries_the_water_weight() {
    let out = run();
    let part0 = &parts(out)[0].data;
    let nf = part0.nfluid as f64;
    // Each particle stands for dp² of water: the column is (W + dp) × (DEPTH + dp).
    let (h, l) = (DEPTH + DP, W + DP);
    assert!((nf - (h / DP).round() * (l / DP).round()).abs() < 0.5);
    let weight = RHO0 * G * h * l;
    let force = rows(&out.join("GaugesForce_Tank.csv"), 1);
    let late: Vec<&Vec<f64>> = force.iter().filter(|r| r[0] >= 0.25).collect();
    let mean_z = late.iter().map(|r| r[4]).sum::<f64>() / late.len() as f64;
    let mean_x = late.iter().map(|r| r[2]).sum::<f64>() / late.len() as f64;
    let err = (-mean_z - weight).abs() / weight;
    eprintln!(
        "force gauge: mean Fz after 0.25 s {mean_z:.2} N/m, ρ0·g·H·L = {weight:.2} N/m ({:.2}%), mean Fx {mean_x:.3} N/m",
        100.0 * err
    );
    assert!(
        err < 0.02,
        "Fz is {:.2}% off the weight (tolerance 2%)",
        100.0 * err
    );
    assert!(
        mean_x.abs() < 0.01 * weight,
        "Fx = {mean_x} N/m is not balanced"
    );
    // The start-up acoustic wave has not died out by 0.5 s: samples swing about the mean.
    for r in &late {
        let e = (r[1] - weight).abs() / weight;
        assert!(
            e < 0.25,
            "t={}: |F| {:.2} N/m is {:.1}% off (tolerance 25%)",
            r[0],
            r[1],
            100.0 * e
        );
    }
}

#[test]
fn probes_write_one_row_per_n_steps_and_follow_hydrostatics() {
    let out = run();
    let csv = out.join("Probes_Press.csv");
    let text = std::fs::read_to_string(&csv).expect("Probes_Press.csv");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], " ;PosX [m]:;0.15;0.15");
    assert_eq!(lines[2], " ;PosZ [m]:;0.05;0.1");
    assert_eq!(lines[3], "Part;Time [s];Press_0 [Pa];Press_1 [Pa]");
    let info = deltasph::io::runlog::parse_run_out(out.join("Run.out")).expect("Run.out");
    let steps = info.steps.expect("Steps of simulation");
    let data = rows(&csv, 4);
    assert_eq!(
        data.len() as u64,
        1 + steps / EVERY,
        "{steps} steps sampled every {EVERY}: rows"
    );
    for (k, r) in data.iter().enumerate() {
        assert_eq!(r[0], (k as u64 * EVERY) as f64, "row {k}: step number");
    }
    // `compare` reads it as a MeasureTool CSV: one series per probe.
    let table = deltasph::validate::read::read_table(&csv, None).expect("read as a table");
    assert_eq!(table.format, deltasph::validate::read::Format::MeasureTool);
    assert_eq!(table.columns.len(), 2);
    // The initial row is MeasureTool's `-onlytype:-all,+fluid -vars:-all,+press` on PART 0 (the
    // Part file stores positions in f32: 1e-4 relative).
    let mt = out.join("measuretool");
    let code = deltasph::cli::main(
        [
            "deltasph",
            "measuretool",
            "-dirdata",
            out.join("data").to_str().expect("utf-8"),
            "-points",
            out.parent()
                .expect("run dir")
                .join("probes.txt")
                .to_str()
                .expect("utf-8"),
            "-onlytype:-all,+fluid",
            "-vars:-all,+press",
            "-last:0",
            "-savecsv",
            mt.join("_P").to_str().expect("utf-8"),
        ]
        .map(std::ffi::OsString::from)
        .to_vec(),
    );
    assert_eq!(code, 0, "measuretool");
    let reference = rows(&mt.join("_P_Press.csv"), 4);
    for i in 0..2 {
        let (ours, tool) = (data[0][2 + i], reference[0][2 + i]);
        assert!(
            (ours - tool).abs() <= 1e-4 * tool.abs(),
            "probe {i} at t=0: {ours} Pa, MeasureTool {tool} Pa"
        );
    }
    // Time-averaged over the second half, each probe is within 3% of ρ0·g·(H − z); every late
    // sample is within 25% (the start-up acoustic wave still swings the pressure at 0.5 s).
    let late: Vec<&Vec<f64>> = data.iter().filter(|r| r[1] >= 0.25).collect();
    for (i, z) in [0.05, 0.1].into_iter().enumerate() {
        let theory = RHO0 * G * (SURFACE - z);
        let mean = late.iter().map(|r| r[2 + i]).sum::<f64>() / late.len() as f64;
        let err = (mean - theory).abs() / theory;
        let worst = late
            .iter()
            .map(|r| (r[2 + i] - theory).abs() / theory)
            .fold(0.0, f64::max);
        eprintln!(
            "probe z={z}: mean {mean:.1} Pa, ρ0·g·(H − z) = {theory:.1} Pa ({:.2}%), worst sample {:.2}%",
            100.0 * err,
            100.0 * worst
        );
        assert!(
            err < 0.03,
            "probe z={z}: mean {:.2}% off (tolerance 3%)",
            100.0 * err
        );
        assert!(
            worst < 0.25,
            "probe z={z}: a sample {:.2}% off (tolerance 25%)",
            100.0 * worst
        );
    }
}

#[test]
fn a_bad_probe_file_is_an_error_naming_the_file_and_line() {
    let dir = temp_dir("badprobes");
    let points = dir.join("bad_points.txt");
    std::fs::write(&points, "POINTS\n0.1 0 0.1\n0.2 zero 0.1\n").expect("points file");
    let opts = deltasph::runner::probes::ProbeOptions {
        file: points.clone(),
        every: deltasph::runner::probes::ProbeEvery::Steps(1),
    };
    let err = deltasph::runner::probes::ProbeSet::new(&opts, &dir)
        .expect_err("a malformed points file")
        .to_string();
    assert_eq!(
        err,
        format!("{}:3: \"zero\" is not a number", points.display())
    );
    // Through the command line: the run stops before writing Run.out.
    let xml = tank_xml(false, 0.02, 1.5, 0.2, 0.1, 0.01, 0.01);
    let def = dir.join("Tiny_Def.xml");
    std::fs::write(&def, xml).expect("definition");
    let out = dir.join("Tiny_out");
    let code = deltasph::cli::main(
        [
            "deltasph",
            "run",
            def.to_str().expect("utf-8"),
            out.to_str().expect("utf-8"),
            "--probes",
            points.to_str().expect("utf-8"),
        ]
        .map(std::ffi::OsString::from)
        .to_vec(),
    );
    assert_eq!(code, 2, "a bad probe file fails the run");
    assert!(!out.join("Run.out").exists(), "no run was started");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_force_gauge_on_a_missing_mkbound_is_an_error_naming_the_gauge() {
    let dir = temp_dir("badgauge");
    let special = r#"      <gauges>
        <force name="Bad"><target mkbound="7" /></force>
      </gauges>"#;
    let xml = with_special(&tank_xml(false, 0.02, 1.5, 0.2, 0.1, 0.01, 0.01), special);
    let def = dir.join("Tiny_Def.xml");
    std::fs::write(&def, xml).expect("definition");
    let out = dir.join("Tiny_out");
    let code = deltasph::cli::main(
        [
            "deltasph",
            "gencase",
            def.to_str().expect("utf-8"),
            out.join("Tiny").to_str().expect("utf-8"),
        ]
        .map(std::ffi::OsString::from)
        .to_vec(),
    );
    assert_eq!(code, 0, "gencase");
    let err = deltasph::runner::run_case(&deltasph::runner::RunOptions {
        case: out.join("Tiny"),
        out_dir: out.clone(),
        data_dir: "data".into(),
        time_max: None,
        time_out: None,
        progress: false,
        backend: deltasph::runner::BackendChoice::Cpu,
        ..Default::default()
    })
    .expect_err("an mkbound the case lacks")
    .to_string();
    assert!(
        err.contains("Tiny.xml: gauge \"Bad\": <target mkbound=\"7\">: the case has no such boundary (mkbound: 0)"),
        "{err}"
    );
    assert!(!out.join("Run.out").exists(), "no run was started");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `a` and `b` agree to the CSV's 6 significant digits (`%g`) and the VTK's f32.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-5 * a.abs().max(b.abs()) + 1e-9
}

#[test]
fn savevtkpart_writes_one_vtk_per_part_with_the_csv_values() {
    use deltasph::io::vtk::{read_points_file, FieldData};
    let out = run();
    let ps = parts(out);
    assert!(ps.len() >= 10, "{} PARTs", ps.len());
    // Exactly the gauges with savevtkpart (from <default>) at every PART; none of those set false.
    let dir = out.join("gaugesvtks");
    let mut found: Vec<String> = std::fs::read_dir(&dir)
        .expect("gaugesvtks/")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    found.sort();
    let gauges = [
        ("Force", "Tank"),
        ("MaxZ", "Zmid"),
        ("SWL", "Smid"),
        ("Vel", "Vmid"),
    ];
    let mut expected: Vec<String> = gauges
        .iter()
        .flat_map(|(ty, name)| {
            ps.iter()
                .map(move |p| format!("Gauges{ty}_{name}_{:04}.vtk", p.stats.cpart))
        })
        .collect();
    expected.sort();
    assert_eq!(found, expected);
    // The force gauge's point: the centre of the tank's particles' bounding box at the start.
    let part0 = &ps[0].data;
    let nb = part0.nfixed as usize;
    let mut center = [0.0; 3];
    for (c, v) in center.iter_mut().enumerate() {
        let (lo, hi) = part0.pos[..nb]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p[c]), h.max(p[c]))
            });
        *v = (lo + hi) / 2.0;
    }
    let csv = |ty: &str, name: &str| rows(&out.join(format!("Gauges{ty}_{name}.csv")), 1);
    let (vel, swl, maxz, force) = (
        csv("Vel", "Vmid"),
        csv("SWL", "Smid"),
        csv("MaxZ", "Zmid"),
        csv("Force", "Tank"),
    );
    // The last CSV row at or before the PART's time is the measurement its VTK holds.
    let at = |r: &[Vec<f64>], t: f64| -> Vec<f64> {
        r.iter()
            .rfind(|row| row[0] <= t + 1e-6)
            .unwrap_or_else(|| panic!("no row by t={t}"))
            .clone()
    };
    let f3 = |d: &FieldData| match d {
        FieldData::Float3(v) => v[0].map(f64::from),
        other => panic!("not float3: {other:?}"),
    };
    let names = |c: &deltasph::io::vtk::PointCloud| -> Vec<String> {
        c.fields.iter().map(|f| f.name.clone()).collect()
    };
    for p in &ps {
        let (cpart, t) = (p.stats.cpart, p.stats.timestep);
        let read = |ty: &str, name: &str| {
            let c = read_points_file(dir.join(format!("Gauges{ty}_{name}_{cpart:04}.vtk")))
                .expect("a gauge VTK");
            assert_eq!(c.points.len(), 1, "{ty} {name} PART {cpart}: one point");
            c
        };
        let pt = |c: &deltasph::io::vtk::PointCloud| c.points[0].map(f64::from);
        let what = format!("PART {cpart} (t={t})");
        // Vel: the configured point with the velocity of the row.
        let c = read("Vel", "Vmid");
        assert_eq!(names(&c), ["Vel"]);
        let row = at(&vel, t);
        let (v, q) = (f3(&c.fields[0].data), pt(&c));
        for k in 0..3 {
            assert!(close(q[k], [0.15, 0.0, 0.1][k]), "{what}: Vel point {q:?}");
            assert!(close(v[k], row[1 + k]), "{what}: Vel {v:?} vs CSV {row:?}");
        }
        // SWL: the surface point, no arrays.
        let c = read("SWL", "Smid");
        assert!(c.fields.is_empty());
        let row = at(&swl, t);
        let q = pt(&c);
        assert!(
            (0..3).all(|k| close(q[k], row[1 + k])),
            "{what}: SWL {q:?} vs {row:?}"
        );
        // MaxZ: (point0.x, point0.y, zmax) and Height = zmax − point0.z.
        let c = read("MaxZ", "Zmid");
        assert_eq!(names(&c), ["Height"]);
        let row = at(&maxz, t);
        let q = pt(&c);
        assert!(
            close(q[0], 0.15) && q[1].abs() < 1e-9 && close(q[2], row[1]),
            "{what}: {q:?}"
        );
        let FieldData::Float(hgt) = &c.fields[0].data else {
            panic!("Height is not float")
        };
        assert!(
            (f64::from(hgt[0]) - (row[1] - row[4])).abs() < 1e-6,
            "{what}: Height {hgt:?}"
        );
        // Force: the mkbound centre with the force of the row.
        let c = read("Force", "Tank");
        assert_eq!(names(&c), ["Force"]);
        let row = at(&force, t);
        let (f, q) = (f3(&c.fields[0].data), pt(&c));
        for k in 0..3 {
            assert!(
                (q[k] - center[k]).abs() < 1e-6,
                "{what}: Force point {q:?} vs {center:?}"
            );
            assert!(
                (f[k] - row[2 + k]).abs() <= 1e-5 * row[1].abs() + 1e-9,
                "{what}: Force {f:?} vs CSV {row:?}"
            );
        }
    }
}

#[test]
fn the_initial_gauge_points_vtk_lists_every_gauge() {
    use deltasph::io::vtk::{read_points_file, FieldData};
    let out = run();
    let c = read_points_file(out.join("CfgGauge_InitPoints.vtk")).expect("CfgGauge_InitPoints.vtk");
    let names: Vec<&str> = c.fields.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["Idx", "Type", "Out"]);
    let (FieldData::Uint(idx), FieldData::Uint(ty), FieldData::Uchar(outside)) =
        (&c.fields[0].data, &c.fields[1].data, &c.fields[2].data)
    else {
        panic!("Idx/Type must be unsigned_int and Out unsigned_char")
    };
    let part0 = &parts(out)[0].data;
    // SWL: 0.3 m at 0.5·dp → 60 steps, 61 points; MaxZ: 0.35 m at half a cell (h).
    let h = part0.h;
    let mut nz = (0.35 / h).floor() as usize;
    if 0.35 - h * nz as f64 >= 0.1 * h {
        nz += 1;
    }
    // Gauges in case order: 4 velocity, Smid, Zmid, Tank.
    let counts = [1, 1, 1, 1, 61, nz.max(1) + 1, 1];
    let types = [0, 0, 0, 0, 1, 2, 4];
    let want_idx: Vec<u32> = (0..7u32)
        .flat_map(|g| std::iter::repeat_n(g, counts[g as usize]))
        .collect();
    let want_ty: Vec<u32> = (0..7)
        .flat_map(|g| std::iter::repeat_n(types[g], counts[g]))
        .collect();
    assert_eq!(idx, &want_idx);
    assert_eq!(ty, &want_ty);
    let p = |i: usize| c.points[i].map(f64::from);
    assert!(close(p(0)[2], 0.1) && close(p(0)[0], 0.15));
    // SWL's check points run from point0 to point2.
    assert!(
        close(p(4)[2], 0.05) && close(p(64)[2], 0.35),
        "{:?} {:?}",
        p(4),
        p(64)
    );
    // MaxZ's from point0 to point0 + height.
    let (z0, z1) = (65, 65 + nz.max(1));
    assert!(
        p(z0)[2].abs() < 1e-9 && close(p(z1)[2], 0.35),
        "{:?} {:?}",
        p(z0),
        p(z1)
    );
    // Out: 1 exactly for the points outside the domain (y not checked in 2D).
    assert!(part0.data2d);
    for (i, &o) in outside.iter().enumerate() {
        let q = p(i);
        let inside = [0, 2]
            .iter()
            .all(|&k| q[k] >= part0.map_posmin[k] && q[k] < part0.map_posmax[k]);
        assert_eq!(o, u8::from(!inside), "point {i} {q:?}");
    }
}
