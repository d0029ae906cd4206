//! mDBC boundary normals: GenCase's shapes (`drawshapes`, `shapeout`), the `<normals>` geometry
//! file, and the solver's `<special><initialize>` rules. Checked against the geometry the cases
//! describe, not against stored numbers.

mod common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use deltasph::case::{self, Case, LoadOptions};
use deltasph::gencase::output::{write_outputs, SaveFlags};
use deltasph::gencase::{generate, GenOptions, Generated};
use deltasph::geometry::{read_mesh, MeshFormat};
use deltasph::io::particles;
use deltasph::solver::initialize::apply_initialize;

/// Loads and generates `xml` (named `name`), writes the outputs into a fresh folder; returns the
/// case, the generation, the outputs' base `<dir>/<name>` and the result of writing.
fn generate_xml(
    tag: &str,
    name: &str,
    xml: &str,
) -> (Case, Generated, PathBuf, Result<(), String>) {
    let dir = common::run::temp_dir(tag);
    let file = dir.join(format!("{name}_Def.xml"));
    std::fs::write(&file, xml).unwrap();
    generate_file(&file, &dir.join("out").join(name))
}

fn generate_file(file: &Path, base: &Path) -> (Case, Generated, PathBuf, Result<(), String>) {
    let bytes = std::fs::read(file).unwrap();
    let (loaded, doc) = case::load_traced(file, &bytes, &LoadOptions::default());
    let errors: Vec<String> = loaded.diags.errors().map(|d| d.to_string()).collect();
    let (Some(c), Some(doc)) = (loaded.case, doc) else {
        panic!("{} does not load: {errors:?}", file.display());
    };
    let g = generate(&c, &GenOptions::default()).unwrap();
    let w = write_outputs(
        &c,
        &doc.root,
        &g,
        base,
        SaveFlags::default(),
        Duration::ZERO,
        &[],
    )
    .map(|_| ())
    .map_err(|e| e.to_string());
    (c, g, base.to_path_buf(), w)
}

/// The run parameters every definition needs.
fn params() -> String {
    common::cases::params(&[("TimeMax", "1".into()), ("TimeOut", "0.1".into())])
}

fn path_with(base: &Path, suffix: &str) -> PathBuf {
    let mut s = base.as_os_str().to_os_string();
    s.push(suffix);
    PathBuf::from(s)
}

/// CaseSloshingLR at its own dp (0.004: the tank's corners lie on lattice nodes only at this
/// spacing or finer, so the walls sit exactly where the case puts them): every boundary
/// particle's normal goes to the nearest point of the interface rectangle (the tank shrunk by
/// dp/2), or is zero beyond 2h.
#[test]
fn sloshing_tank_normals_reach_the_interface() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let src = shared.join("compat-corpus/dualsphysics/CaseSloshingLR/CaseSloshingLR_Def.xml");
    let dir = common::run::temp_dir("normals-sloshing");
    let base = dir.join("CaseSloshingLR");
    let (c, g, base, w) = generate_file(&src, &base);
    w.unwrap();
    let dp = c.definition.dp;
    let h = c.constants_def.compute(dp, c.is_2d(), None).h;
    assert!((dp - 0.004).abs() < 1e-12);
    // The interface: the tank box -0.45..0.45 × 0..0.512 moved dp/2 inwards (<layers vdp="-0.5">).
    let (x0, x1, z0, z1) = (
        -0.45 + dp / 2.0,
        0.45 - dp / 2.0,
        dp / 2.0,
        0.512 - dp / 2.0,
    );

    // The hdp shape file: the six faces of the shrunk box (y ±0.1 too), wound into the tank.
    let vtk = path_with(&base, "_hdp_Actual.vtk");
    let mesh = read_mesh(&vtk, MeshFormat::Vtk).unwrap();
    assert_eq!(mesh.vertices.len(), 8);
    assert_eq!(mesh.triangles.len(), 12, "6 quads");
    let y1 = 0.1 - dp / 2.0;
    for v in &mesh.vertices {
        assert!((v[0].abs() - x1).abs() < 1e-12, "{v:?}");
        assert!((v[1].abs() - y1).abs() < 1e-12, "{v:?}");
        assert!(
            (v[2] - z0).abs() < 1e-12 || (v[2] - z1).abs() < 1e-12,
            "{v:?}"
        );
    }
    let centre = [0.0, 0.0, (z0 + z1) / 2.0];
    for t in &mesh.triangles {
        let [a, b, cc] = mesh.corners(t);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]];
        let n = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let to_centre = [centre[0] - a[0], centre[1] - a[1], centre[2] - a[2]];
        let d: f64 = (0..3).map(|k| n[k] * to_centre[k]).sum();
        assert!(d > 0.0, "face normal {n:?} points out of the tank");
    }

    // The processed case lists it as GenCase's does.
    let xml = std::fs::read_to_string(path_with(&base, ".xml")).unwrap();
    assert!(
        xml.contains(r#"<vtkfile name="CaseSloshingLR_hdp_Actual.vtk" mk="10" mkbound="0""#),
        "{xml}"
    );

    // The particles' BoundNor, read back from the .bi4.
    let data = particles::read(path_with(&base, ".bi4")).unwrap();
    let bn = data.boundnor.expect("the .bi4 has BoundNor");
    assert_eq!(bn.len(), g.particles.len());
    let nb = g
        .blocks
        .iter()
        .filter(|b| b.kind != deltasph::case::processed::BlockKind::Fluid);
    let nbound: u32 = nb.map(|b| b.count).sum();
    assert_eq!(nbound, 2872);
    let (mut first_layer, mut zero, mut corners) = (0, 0, 0);
    for (i, p) in g.particles.iter().enumerate() {
        let n = bn[i];
        if i as u32 >= nbound {
            assert_eq!(n, [0.0; 3], "fluid particle {i} has a normal");
            continue;
        }
        let q = [p.pos[0].clamp(x0, x1), p.pos[2].clamp(z0, z1)];
        let e = [q[0] - p.pos[0], 0.0, q[1] - p.pos[2]];
        let len = (e[0] * e[0] + e[2] * e[2]).sqrt();
        let expected = if len <= 2.0 * h { e } else { [0.0; 3] };
        for k in 0..3 {
            assert!(
                (f64::from(n[k]) - expected[k]).abs() < 1e-6,
                "particle {i} at {:?}: BoundNor {n:?}, expected {expected:?}",
                p.pos
            );
        }
        let off_x = p.pos[0] < x0 || p.pos[0] > x1;
        let off_z = p.pos[2] < z0 || p.pos[2] > z1;
        if off_x && off_z {
            corners += 1;
        }
        if expected == [0.0; 3] {
            zero += 1;
        }
        if (len - dp / 2.0).abs() < 1e-9 {
            first_layer += 1;
            let m = (n.iter().map(|&c| f64::from(c).powi(2)).sum::<f64>()).sqrt();
            assert!(
                (m - dp / 2.0).abs() < 1e-6,
                "first-layer particle {i}: |BoundNor| = {m}"
            );
        }
    }
    // 4 layers of 706 + 8k particles; the 4 × 4 corner blocks; beyond 2h = 4 dp: the corner
    // particles at (2.5, 3.5), (3.5, 2.5) and (3.5, 3.5) dp from the interface corner.
    assert_eq!(corners, 64);
    assert_eq!(zero, 12);
    // First layer: its 706 nodes but the 4 corners (dp/√2 from the interface corner).
    assert_eq!(first_layer, 702);
}

/// A 3D tank with a box obstacle in the style of CaseDamBreak3D: the log's shape and point
/// counts (one quad per drawn face, corners shared within a box), `shapeout file=""` naming and
/// the obstacle's outward normals.
#[test]
fn shapes_count_faces_and_name_files() {
    let commands = r#"
          <setactive drawpoints="0" drawshapes="1" />
          <setshapemode>actual | bound</setshapemode>
          <setmkbound mk="0" />
          <setnormalinvert invert="true" />
          <drawbox><boxfill>all^top^right</boxfill><point x="0" y="0" z="0" /><size x="0.4" y="0.4" z="0.4" /></drawbox>
          <drawbox><boxfill>front|bottom</boxfill><point x="0.4" y="0" z="0" /><size x="0.2" y="0.1" z="0.4" /></drawbox>
          <setnormalinvert invert="false" />
          <drawbox><boxfill>all^bottom</boxfill><point x="0.4" y="0.1" z="0" /><size x="0.2" y="0.2" z="0.2" /><layers vdp="0.5" /></drawbox>
          <shapeout file="" />
          <resetdraw />
          <setmkbound mk="0" />
          <drawbox><boxfill>bottom</boxfill><point x="0" y="0" z="0" /><size x="0.6" y="0.4" z="0.1" /></drawbox>"#;
    let xml = common::cases::definition(
        0.05,
        1.0,
        [-0.1; 3],
        [0.8, 0.5, 0.5],
        commands,
        "",
        &params(),
    );
    let (_, g, base, w) = generate_xml("normals-shapes", "Shapes", &xml);
    w.unwrap();
    assert_eq!(g.shape_files.len(), 1);
    let text = std::fs::read_to_string(path_with(&base, "__Actual.vtk")).unwrap();
    // 4 + 2 + 5 faces; 8 + 6 + 8 corners.
    assert!(text.contains("POINTS 22 double"), "{text}");
    assert!(text.contains("POLYGONS 11 55"), "{text}");
    // The obstacle's top, moved dp/2 up, faces up.
    let mesh = read_mesh(&path_with(&base, "__Actual.vtk"), MeshFormat::Vtk).unwrap();
    let top = mesh
        .triangles
        .iter()
        .map(|t| mesh.corners(t))
        .find(|c| c.iter().all(|v| (v[2] - 0.225).abs() < 1e-12))
        .expect("the obstacle's top at 0.2 + dp/2");
    let u = [top[1][0] - top[0][0], top[1][1] - top[0][1]];
    let v = [top[2][0] - top[0][0], top[2][1] - top[0][1]];
    assert!(
        u[0] * v[1] - u[1] * v[0] > 0.0,
        "the obstacle's top faces down"
    );
    // drawpoints="0": the shapes' boxes drew no particle; only the last box did.
    assert!(g.particles.iter().all(|p| p.pos[2].abs() < 1e-9));
}

/// `<normals>` in a small 2D tank drawn in the corpus' way, the geometry list inlined.
fn tank_with_normals(normals: &str, shape_commands: &str) -> String {
    let commands = format!(
        r#"          <setactive drawpoints="0" drawshapes="1" />
          <setshapemode>actual | bound</setshapemode>
          <setnormalinvert invert="true" />
          <setmkbound mk="0" />
{shape_commands}
          <shapeout file="hdp" />
          <resetdraw />
          <setmkbound mk="0" />
          <drawbox><boxfill>all^top</boxfill><point x="0" y="-0.1" z="0" /><size x="0.4" y="0.2" z="0.3" /><layers vdp="0,1,2" /></drawbox>
          <setmkfluid mk="0" />
          <fillbox x="0.2" y="0" z="0.1"><modefill>void</modefill><point x="0" y="-0.1" z="0" /><size x="0.4" y="0.2" z="0.15" /></fillbox>"#
    );
    let xml = common::cases::definition(
        0.02,
        1.0,
        [-0.1, 0.0, -0.1],
        [0.5, 0.0, 0.4],
        &commands,
        "",
        &params(),
    );
    xml.replacen(
        "  </casedef>",
        &format!("    <normals>\n{normals}\n    </normals>\n  </casedef>"),
        1,
    )
}

const TANK_SHAPE: &str = r#"          <drawbox><boxfill>all^top</boxfill><point x="0" y="-0.1" z="0" /><size x="0.4" y="0.2" z="0.3" /><layers vdp="-0.5" /></drawbox>"#;

/// The 5.4 form: `<norgeometry>` then `<norplane>` overriding the bottom layer of mk 0 (within
/// `<onlypos>`); an open tank's top layer has no face above it.
#[test]
fn norgeometry_then_norplane() {
    let normals = r#"      <norgeometry><geometryfile file="[CaseName]_hdp_Actual.vtk" /><distanceh v="2" /></norgeometry>
      <norplane mkbound="0"><onlypos><posmax z="-0.01" /></onlypos><point auto="true" /><normal x="0" y="0" z="1" /><maxdisth v="0" /></norplane>"#;
    let xml = tank_with_normals(normals, TANK_SHAPE);
    let (_, g, base, w) = generate_xml("normals-54", "Tank54", &xml);
    w.unwrap();
    let bn = particles::read(path_with(&base, ".bi4"))
        .unwrap()
        .boundnor
        .unwrap();
    let dp = 0.02;
    for (i, p) in g.particles.iter().enumerate() {
        let n = bn[i].map(f64::from);
        let below = p.pos[2] < -0.01;
        let inner_x = p.pos[0] > 1e-9 && p.pos[0] < 0.4 - 1e-9;
        if p.kind == deltasph::case::processed::BlockKind::Fluid {
            assert_eq!(n, [0.0; 3]);
        } else if below {
            // The plane dp/2 above the highest particle below z = -0.01 (z = -0.02): z = -0.01.
            assert!(
                (n[2] - (-0.01 - p.pos[2])).abs() < 1e-6 && n[0] == 0.0,
                "{i} {:?} {n:?}",
                p.pos
            );
        } else if inner_x && p.pos[2].abs() < 1e-9 {
            assert!((n[2] - dp / 2.0).abs() < 1e-6, "bottom layer {i}: {n:?}");
        }
    }
}

#[test]
fn missing_geometry_file_is_named() {
    let normals = r#"      <distanceh value="2" />
      <geometryfile file="[CaseName]_nowhere_Actual.vtk" />"#;
    let xml = tank_with_normals(normals, TANK_SHAPE);
    let (_, _, _, w) = generate_xml("normals-missing", "TankMissing", &xml);
    let e = w.unwrap_err();
    assert!(e.contains("TankMissing_nowhere_Actual.vtk"), "{e}");
}

#[test]
fn unimplemented_shape_is_named_when_its_file_is_needed() {
    let normals = r#"      <distanceh value="2" />
      <geometryfile file="[CaseName]_hdp_Actual.vtk" />"#;
    // A free-drawn face-mode sphere with <layers> draws its particles but records no shape.
    let shape = r#"          <setfrdrawmode auto="true" />
          <setdrawmode mode="face" />
          <drawsphere radius="0.05"><point x="0.15" y="0" z="0.15" /><layers vdp="0,1" /></drawsphere>
          <setdrawmode mode="full" />
          <setfrdrawmode auto="false" />"#;
    let xml = tank_with_normals(normals, shape);
    let (_, g, _, w) = generate_xml("normals-frsphere", "TankFrSphere", &xml);
    assert!(g.shape_files[0].surfaces.is_err());
    let e = w.unwrap_err();
    assert!(
        e.contains("TankFrSphere_hdp_Actual.vtk") && e.contains("drawsphere"),
        "{e}"
    );
}

/// The normals of a cylinder's particles from its recorded shape (a 24-sided tube): a 2D tank
/// with a cylinder of radius R across it, its geometry drawn at R, its particles (full mode)
/// inside R − dp/2. Each boundary particle of the cylinder within reach gets the vector to the
/// tube: radial, of length R − ρ up to the polygon's sagitta R·(1 − cos 7.5°) = 0.0086·R
/// (particles within dp/4 of the tube, whose vector nearly vanishes, are not checked).
#[test]
fn cylinder_normals_come_from_its_recorded_shape() {
    let (r, c) = (0.06, [0.2, 0.0, 0.2]);
    let normals = r#"      <norgeometry><geometryfile file="[CaseName]_hdp_Actual.vtk" /><distanceh v="2" /></norgeometry>"#;
    let cylinder = |radius: f64| {
        format!(
            r#"          <drawcylinder radius="{radius}"><point x="{x}" y="-0.1" z="{z}" /><point x="{x}" y="0.1" z="{z}" /></drawcylinder>"#,
            x = c[0],
            z = c[2]
        )
    };
    // The tank's faces point into it (`setnormalinvert`), the cylinder's out of it.
    let shapes = format!(
        "{TANK_SHAPE}\n          <setnormalinvert invert=\"false\" />\n{}",
        cylinder(r)
    );
    let mut xml = tank_with_normals(normals, &shapes);
    let particles = format!(
        "          <setmkbound mk=\"1\" />\n          <setdrawmode mode=\"full\" />\n{}\n          <setmkfluid mk=\"0\" />",
        cylinder(r - 0.01)
    );
    xml = xml.replacen("          <setmkfluid mk=\"0\" />", &particles, 1);
    let (_, g, base, w) = generate_xml("normals-cyl", "TankCyl", &xml);
    w.unwrap();
    let hdp = std::fs::read_to_string(path_with(&base, "_hdp_Actual.vtk")).unwrap();
    // The tank's five faces and the cylinder's 72 polygons.
    assert!(hdp.contains("POLYGONS 77 "), "{}", &hdp[..200]);
    let bn = particles::read(path_with(&base, ".bi4"))
        .unwrap()
        .boundnor
        .unwrap();
    let mut checked = 0;
    for (i, p) in g.particles.iter().enumerate() {
        let d = [p.pos[0] - c[0], p.pos[2] - c[2]];
        let rho = d[0].hypot(d[1]);
        if p.kind != deltasph::case::processed::BlockKind::Fixed
            || rho > r - 0.005
            || rho < r - 0.04
        {
            continue;
        }
        let n = bn[i].map(f64::from);
        let len = n[0].hypot(n[2]);
        assert!(
            (len - (r - rho)).abs() <= 0.0087 * r + 1e-6,
            "particle {i} at ρ = {rho}: |n| = {len}"
        );
        let cos = (n[0] * d[0] + n[2] * d[1]) / (len * rho);
        assert!(cos > 0.99, "particle {i}: normal {n:?} not radial ({cos})");
        checked += 1;
    }
    assert!(checked >= 12, "only {checked} cylinder particles checked");
}

/// The normals of an ellipsoid's particles from its recorded shape (the sphere's 24 × 24 mesh
/// scaled to the semi-axes): a 2D tank with an ellipsoid of semi-axes a = (0.1, 0.2, 0.06)
/// centred on the plane, its geometry drawn at a, its particles (full mode) at a − dp/2. Every
/// particle inside the ellipse whose normal is set must end on the ellipse (`Σ (xᵢ/aᵢ)² = 1`
/// up to the mesh's chords, 2 % at 24 sides) and point outwards.
#[test]
fn ellipsoid_normals_come_from_its_recorded_shape() {
    let (a, c) = ([0.1, 0.2, 0.06], [0.2, 0.0, 0.15]);
    let normals = r#"      <norgeometry><geometryfile file="[CaseName]_hdp_Actual.vtk" /><distanceh v="2" /></norgeometry>"#;
    let ellipsoid = |shrink: f64| {
        format!(
            r#"          <drawellipsoid radius="0.01"><point x="{x}" y="0" z="{z}" /><point x="{sx}" y="{sy}" z="{sz}" /></drawellipsoid>"#,
            x = c[0],
            z = c[2],
            sx = (a[0] - shrink) * 100.0,
            sy = (a[1] - shrink) * 100.0,
            sz = (a[2] - shrink) * 100.0,
        )
    };
    let shapes = format!(
        "{TANK_SHAPE}\n          <setnormalinvert invert=\"false\" />\n{}",
        ellipsoid(0.0)
    );
    let mut xml = tank_with_normals(normals, &shapes);
    let particles = format!(
        "          <setmkbound mk=\"1\" />\n          <setdrawmode mode=\"full\" />\n{}\n          <setmkfluid mk=\"0\" />",
        ellipsoid(0.01)
    );
    xml = xml.replacen("          <setmkfluid mk=\"0\" />", &particles, 1);
    let (_, g, base, w) = generate_xml("normals-ellipsoid", "TankEllipsoid", &xml);
    w.unwrap();
    let hdp = std::fs::read_to_string(path_with(&base, "_hdp_Actual.vtk")).unwrap();
    // The tank's five faces and the ellipsoid's 576 polygons.
    assert!(hdp.contains("POLYGONS 581 "), "{}", &hdp[..200]);
    let bn = particles::read(path_with(&base, ".bi4"))
        .unwrap()
        .boundnor
        .unwrap();
    let level = |x: [f64; 3]| ((x[0] - c[0]) / a[0]).powi(2) + ((x[2] - c[2]) / a[2]).powi(2);
    let mut checked = 0;
    for (i, p) in g.particles.iter().enumerate() {
        let n = bn[i].map(f64::from);
        if level(p.pos) >= 1.0 || n[0].hypot(n[2]) < 0.002 {
            continue;
        }
        let end = [p.pos[0] + n[0], 0.0, p.pos[2] + n[2]];
        assert!(
            (level(end) - 1.0).abs() < 0.02,
            "particle {i} at {:?}: its normal {n:?} ends off the ellipse ({})",
            p.pos,
            level(end)
        );
        let out = [
            (p.pos[0] - c[0]) / a[0].powi(2),
            (p.pos[2] - c[2]) / a[2].powi(2),
        ];
        assert!(
            n[0] * out[0] + n[2] * out[1] > 0.0,
            "particle {i}: {n:?} points inwards"
        );
        checked += 1;
    }
    assert!(checked >= 12, "only {checked} ellipsoid particles checked");
}

#[test]
fn normal_rule_on_a_missing_mk_is_named() {
    let normals = r#"      <norplane mkbound="7"><point x="0" y="0" z="0" /><normal x="0" y="0" z="1" /></norplane>"#;
    let xml = tank_with_normals(normals, TANK_SHAPE);
    let (_, _, _, w) = generate_xml("normals-mk", "TankMk", &xml);
    let e = w.unwrap_err();
    assert!(e.contains("norplane") && e.contains("mkbound=7"), "{e}");
}

/// A 2D channel in the style of CasePoiseuilleLR (plates of three layers, mkbound 0 on top,
/// 1 below) with a cylinder (mkbound 2) in the flow, run through GenCase, read back as the
/// solver does, then `<initialize>` applied.
fn channel(tag: &str, initialize: &str) -> (Case, particles::ParticleData) {
    let dp = 0.01;
    let commands = r#"          <setmkbound mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="-1" z="0.2" /><size x="0.5" y="2" z="0.02" /></drawbox>
          <setmkbound mk="1" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="-1" z="-0.02" /><size x="0.5" y="2" z="0.02" /></drawbox>
          <setmkbound mk="2" />
          <drawcylinder radius="0.04"><point x="0.25" y="-1" z="0.1" /><point x="0.25" y="1" z="0.1" /></drawcylinder>
          <setmkfluid mk="0" />
          <fillbox x="0.05" y="0" z="0.05"><modefill>void</modefill><point x="0" y="-1" z="0.005" /><size x="0.5" y="2" z="0.19" /></fillbox>"#;
    let xml = common::cases::definition(
        dp,
        1.0,
        [0.0, 0.0, -0.05],
        [0.5, 0.0, 0.25],
        commands,
        "",
        &params(),
    );
    let xml = common::cases::with_special(
        &xml,
        &format!("      <initialize>\n{initialize}\n      </initialize>"),
    );
    let (_, _, base, w) = generate_xml(tag, "Channel", &xml);
    w.unwrap();
    let loaded = case::load(&path_with(&base, ".xml"), &LoadOptions::default());
    let errors: Vec<String> = loaded.diags.errors().map(|d| d.to_string()).collect();
    let c = loaded
        .case
        .unwrap_or_else(|| panic!("processed case: {errors:?}"));
    let data = particles::read(path_with(&base, ".bi4")).unwrap();
    (c, data)
}

fn mk_of(c: &Case, id: u32) -> (deltasph::case::processed::BlockKind, u32) {
    let b = c
        .processed
        .as_ref()
        .unwrap()
        .blocks
        .iter()
        .find(|b| (b.begin..b.begin + b.count).contains(&id))
        .unwrap();
    (b.kind, b.mk_local)
}

#[test]
fn initialize_plane_and_cylinder_normals() {
    let rules = r#"        <boundnormal_plane mkbound="0"><point auto="true" /><normal x="0" y="0" z="-1" /><maxdisth v="2" /></boundnormal_plane>
        <boundnormal_plane mkbound="1"><point auto="true" /><limitdist vdp="0.5" /><normal x="0" y="0" z="1" /><maxdisth v="2" /></boundnormal_plane>
        <boundnormal_cylinder mkbound="2"><center1 x="0.25" y="-1" z="0.1" /><center2 x="0.25" y="1" z="0.1" /><radius v="0.045" /><inside v="true" /><maxdisth v="2" /></boundnormal_cylinder>
        <fluidvelocity mkfluid="0"><direction x="2" y="0" z="0" /><velocity v="0.5" /></fluidvelocity>"#;
    let (c, mut data) = channel("normals-init", rules);
    assert!(
        data.boundnor.is_none(),
        "no <normals>: GenCase writes no BoundNor"
    );
    let lines = apply_initialize(&c, &mut data).unwrap();
    assert_eq!(lines.len(), 4, "{lines:?}");
    let (dp, h) = (data.dp, data.h);
    let bn = data.boundnor.clone().unwrap();
    let (mut plane, mut cyl) = (0, 0);
    for (i, p) in data.pos.iter().enumerate() {
        let n = bn[i].map(f64::from);
        let (kind, mk) = mk_of(&c, data.idp[i]);
        match (kind, mk) {
            (deltasph::case::processed::BlockKind::Fluid, _) => {
                assert_eq!(n, [0.0; 3]);
                assert!((f64::from(data.vel[i][0]) - 0.5).abs() < 1e-6 && data.vel[i][2] == 0.0);
            }
            (_, 0 | 1) => {
                // Top plate: lowest layer z = 0.2, plane at 0.195; bottom: highest 0.0, plane 0.005.
                let plane_z = if mk == 0 { 0.2 - dp / 2.0 } else { dp / 2.0 };
                let d = plane_z - p[2];
                let expected = if d.abs() < 2.0 * h { d } else { 0.0 };
                assert!(
                    (n[2] - expected).abs() < 1e-6 && n[0] == 0.0 && n[1] == 0.0,
                    "{i} {p:?} {n:?}"
                );
                plane += 1;
            }
            _ => {
                let (rx, rz) = (p[0] - 0.25, p[2] - 0.1);
                let rho = (rx * rx + rz * rz).sqrt();
                let m = (n[0] * n[0] + n[2] * n[2]).sqrt();
                if rho < 0.045 && 0.045 - rho <= 2.0 * h && rho > 0.0 {
                    // p + n lies on the cylinder surface, radially out.
                    assert!((m - (0.045 - rho)).abs() < 1e-6, "{i} {p:?} {n:?}");
                    let (qx, qz) = (rx + n[0], rz + n[2]);
                    assert!(((qx * qx + qz * qz).sqrt() - 0.045).abs() < 1e-6);
                    cyl += 1;
                } else {
                    assert_eq!(m, 0.0, "{i} {p:?}");
                }
            }
        }
    }
    assert!(plane > 0 && cyl > 0);
}

#[test]
fn initialize_rule_on_a_missing_mk_is_named() {
    let rules = r#"        <boundnormal_plane mkbound="9"><point auto="true" /><normal x="0" y="0" z="1" /></boundnormal_plane>"#;
    let (c, mut data) = channel("normals-init-mk", rules);
    let e = apply_initialize(&c, &mut data).unwrap_err().to_string();
    assert!(
        e.contains("boundnormal_plane") && e.contains("mkbound=\"9\""),
        "{e}"
    );
}

/// A shape file's suffix after `<Case>`, its shapes and points as GenCase logs them.
type ShapeCount = (&'static str, usize, usize);

/// `POINTS n` and `POLYGONS n` of a shape file.
fn shape_counts(path: &Path) -> (usize, usize) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let count = |key: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(key))
            .and_then(|r| r.split_whitespace().next()?.parse().ok())
            .unwrap_or_else(|| panic!("{}: no {key}", path.display()))
    };
    (count("POINTS "), count("POLYGONS "))
}

/// The shape and point counts GenCase v5.0 logs (`FileShapes> … shapes:N points:M` in the
/// reference `.out` files) for the corpus' mDBC geometry lists: boxes with `<layers>`, open
/// extrusions, `shapeout file=""`.
#[test]
fn corpus_shape_counts_match_gencase_logs() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let cases: [(&str, Option<f64>, &[ShapeCount]); 3] = [
        ("CaseSloshingLR", None, &[("_hdp_Actual.vtk", 6, 8)]),
        ("CaseStillWedgeLR", None, &[("_hdp_Actual.vtk", 6, 14)]),
        (
            "CaseDamBreak3D",
            Some(0.04),
            &[("_hdp_Actual.vtk", 17, 36), ("__Actual.vtk", 51, 108)],
        ),
    ];
    for (name, dp, files) in cases {
        let src = shared.join(format!("compat-corpus/dualsphysics/{name}/{name}_Def.xml"));
        let bytes = std::fs::read(&src).unwrap();
        let opts = LoadOptions {
            dp,
            ..LoadOptions::default()
        };
        let (loaded, doc) = case::load_traced(&src, &bytes, &opts);
        let (c, doc) = (loaded.case.unwrap(), doc.unwrap());
        let g = generate(&c, &GenOptions::default()).unwrap();
        let base = common::run::temp_dir(&format!("normals-counts-{name}")).join(name);
        write_outputs(
            &c,
            &doc.root,
            &g,
            &base,
            SaveFlags::default(),
            Duration::ZERO,
            &[],
        )
        .unwrap();
        let xml = std::fs::read_to_string(path_with(&base, ".xml")).unwrap();
        for &(suffix, shapes, points) in files {
            let got = shape_counts(&path_with(&base, suffix));
            assert_eq!(got, (points, shapes), "{name}{suffix}: (points, shapes)");
            let listed = format!("<vtkfile name=\"{name}{suffix}\"");
            assert!(xml.contains(&listed), "{name}: no {listed} in <vtkout>");
        }
        if name == "CaseDamBreak3D" {
            // GenCase's <vtkout>: both files hold the tank (mkbound 0) and the obstacle (1).
            assert_eq!(
                xml.matches(r#"mk="10-11" mkbound="0-1""#).count(),
                2,
                "{xml}"
            );
        }
    }
}

/// CaseStillWedgeLR's open extrusion: every normal ends on the hdp profile (the tank and the
/// wedge drawn dp/2 inside the particles), in the x–z plane, within 2h; the flat bottom's first
/// layer gets (0, 0, dp/2).
#[test]
fn still_wedge_normals_end_on_the_profile() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let src = shared.join("compat-corpus/dualsphysics/CaseStillWedgeLR/CaseStillWedgeLR_Def.xml");
    let base = common::run::temp_dir("normals-wedge").join("CaseStillWedgeLR");
    let (c, g, base, w) = generate_file(&src, &base);
    w.unwrap();
    let dp = c.definition.dp;
    let h = c.constants_def.compute(dp, c.is_2d(), None).h;
    let profile = [
        [0.01, 0.71],
        [0.01, 0.01],
        [0.84, 0.01],
        [1.1, 0.27],
        [1.36, 0.01],
        [2.19, 0.01],
        [2.19, 0.71],
    ];
    let dist_to_profile = |x: f64, z: f64| {
        profile
            .windows(2)
            .map(|s| {
                let (a, b) = (s[0], s[1]);
                let d = [b[0] - a[0], b[1] - a[1]];
                let t = (((x - a[0]) * d[0] + (z - a[1]) * d[1]) / (d[0] * d[0] + d[1] * d[1]))
                    .clamp(0.0, 1.0);
                ((x - a[0] - t * d[0]).powi(2) + (z - a[1] - t * d[1]).powi(2)).sqrt()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let bn = particles::read(path_with(&base, ".bi4"))
        .unwrap()
        .boundnor
        .unwrap();
    let (mut with_normal, mut bottom) = (0, 0);
    for (i, p) in g.particles.iter().enumerate() {
        if p.kind == deltasph::case::processed::BlockKind::Fluid {
            continue;
        }
        let n = bn[i].map(f64::from);
        let len = (n[0] * n[0] + n[2] * n[2]).sqrt();
        if len == 0.0 {
            assert!(
                dist_to_profile(p.pos[0], p.pos[2]) > 2.0 * h - 1e-6,
                "{i} {:?}",
                p.pos
            );
            continue;
        }
        with_normal += 1;
        assert_eq!(n[1], 0.0);
        assert!(len <= 2.0 * h + 1e-6);
        let end = dist_to_profile(p.pos[0] + n[0], p.pos[2] + n[2]);
        assert!(
            end < 1e-6,
            "particle {i} at {:?}: BoundNor {n:?} ends {end} off",
            p.pos
        );
        // Nearest: no point of the profile is closer than the normal's end.
        assert!(len <= dist_to_profile(p.pos[0], p.pos[2]) + 1e-6);
        if p.pos[2].abs() < 1e-9 && p.pos[0] > 0.1 && p.pos[0] < 0.7 {
            assert!(
                (n[2] - dp / 2.0).abs() < 1e-6 && n[0].abs() < 1e-9,
                "{i}: {n:?}"
            );
            bottom += 1;
        }
    }
    assert!(with_normal > 500 && bottom > 20, "{with_normal} {bottom}");
}

/// Later rules override earlier ones; `boundnormal_set` writes its vector as given;
/// `boundnormal_sphere` with `maxdisth 0` reaches every particle inside; untargeted particles
/// keep zero.
#[test]
fn initialize_rules_apply_in_document_order() {
    let rules = r#"        <boundnormal_plane mkbound="1"><point auto="true" /><normal x="0" y="0" z="1" /></boundnormal_plane>
        <boundnormal_set mkbound="1"><normal x="0" y="0" z="0.5" /></boundnormal_set>
        <boundnormal_sphere mkbound="2"><center x="0.25" y="0" z="0.1" /><radius v="0.045" /><inside v="true" /><maxdisth v="0" /></boundnormal_sphere>"#;
    let (c, mut data) = channel("normals-init-order", rules);
    apply_initialize(&c, &mut data).unwrap();
    let bn = data.boundnor.clone().unwrap();
    let mut sphere = 0;
    for (i, p) in data.pos.iter().enumerate() {
        let n = bn[i].map(f64::from);
        match mk_of(&c, data.idp[i]) {
            (deltasph::case::processed::BlockKind::Fluid, _) | (_, 0) => assert_eq!(n, [0.0; 3]),
            (_, 1) => assert_eq!(n, [0.0, 0.0, 0.5]),
            _ => {
                let r = [p[0] - 0.25, p[1], p[2] - 0.1];
                let rho = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
                let m = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                if rho > 0.0 {
                    assert!((m - (0.045 - rho)).abs() < 1e-6, "{i} {p:?} {n:?}");
                    sphere += 1;
                } else {
                    assert_eq!(m, 0.0);
                }
            }
        }
    }
    assert!(sphere > 60, "{sphere}");
}

/// CaseDamBreak3D at dp 0.04 (its tank and obstacle are placed with `roundpos…`, so any dp keeps
/// them on the lattice): the tank floor's first layer, next to the obstacle too, and the
/// obstacle's top get (0, 0, dp/2); the obstacle's second layer (0, 0, 3dp/2).
#[test]
fn dambreak3d_floor_and_obstacle_normals() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    use deltasph::case::processed::BlockKind;
    let src = shared.join("compat-corpus/dualsphysics/CaseDamBreak3D/CaseDamBreak3D_Def.xml");
    let bytes = std::fs::read(&src).unwrap();
    let opts = LoadOptions {
        dp: Some(0.04),
        ..LoadOptions::default()
    };
    let (loaded, doc) = case::load_traced(&src, &bytes, &opts);
    let (c, doc) = (loaded.case.unwrap(), doc.unwrap());
    let g = generate(&c, &GenOptions::default()).unwrap();
    let base = common::run::temp_dir("normals-db3d").join("CaseDamBreak3D");
    write_outputs(
        &c,
        &doc.root,
        &g,
        &base,
        SaveFlags::default(),
        Duration::ZERO,
        &[],
    )
    .unwrap();
    let bn = particles::read(path_with(&base, ".bi4"))
        .unwrap()
        .boundnor
        .unwrap();
    let dp = 0.04;
    let bound = |mk: u32| {
        g.particles
            .iter()
            .enumerate()
            .filter(move |(_, p)| p.kind != BlockKind::Fluid && p.mk_local == mk)
    };
    let range = |mk: u32, a: usize| {
        bound(mk).fold((f64::MAX, f64::MIN), |(lo, hi), (_, p)| {
            (lo.min(p.pos[a]), hi.max(p.pos[a]))
        })
    };
    let (ox, oy, oz) = (range(1, 0), range(1, 1), range(1, 2));
    let inside = |v: f64, (lo, hi): (f64, f64)| v > lo + 1e-9 && v < hi - 1e-9;
    // Inside the tank's walls (three layers outside its box), off the obstacle's footprint.
    let (tx, ty) = (range(0, 0), range(0, 1));
    let interior = |p: [f64; 3]| {
        inside(p[0], (tx.0 + 2.0 * dp, tx.1 - 2.0 * dp))
            && inside(p[1], (ty.0 + 2.0 * dp, ty.1 - 2.0 * dp))
            && !(p[0] > ox.0 - 1e-9
                && p[0] < ox.1 + 1e-9
                && p[1] > oy.0 - 1e-9
                && p[1] < oy.1 + 1e-9)
    };
    // The floor's first layer: the highest tank particles there.
    let floor = bound(0)
        .filter(|(_, p)| interior(p.pos))
        .map(|(_, p)| p.pos[2])
        .fold(f64::MIN, f64::max);
    let close = |n: [f32; 3], e: [f64; 3]| (0..3).all(|k| (f64::from(n[k]) - e[k]).abs() < 1e-6);
    let (mut floor_n, mut beside, mut top, mut second) = (0, 0, 0, 0);
    for (i, p) in bound(0) {
        if (p.pos[2] - floor).abs() < 1e-9 && interior(p.pos) {
            assert!(
                close(bn[i], [0.0, 0.0, dp / 2.0]),
                "floor {i} {:?}: {:?}",
                p.pos,
                bn[i]
            );
            floor_n += 1;
            if (p.pos[0] - (ox.0 - dp)).abs() < 1e-9 && inside(p.pos[1], oy) {
                beside += 1;
            }
        }
    }
    for (i, p) in bound(1) {
        if inside(p.pos[0], ox) && inside(p.pos[1], oy) {
            if (p.pos[2] - oz.1).abs() < 1e-9 {
                assert!(close(bn[i], [0.0, 0.0, dp / 2.0]), "top {i}: {:?}", bn[i]);
                top += 1;
            } else if (p.pos[2] - (oz.1 - dp)).abs() < 1e-9 {
                assert!(
                    close(bn[i], [0.0, 0.0, 1.5 * dp]),
                    "second {i}: {:?}",
                    bn[i]
                );
                second += 1;
            }
        }
    }
    assert!(
        floor_n > 1000 && beside > 0 && top > 0 && second > 0,
        "{floor_n} {beside} {top} {second}"
    );
}
