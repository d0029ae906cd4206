use std::f64::consts::PI;
use std::path::Path;

use super::*;
use crate::case::motion::AngleUnits;
use crate::case::xml::Document;

fn parse(src: &str) -> Document {
    Document::parse(Path::new("t.xml"), src.as_bytes()).unwrap()
}

fn errors(ctx: &Ctx) -> String {
    ctx.diags
        .errors()
        .map(|d| d.message.clone())
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn initials_kinds() {
    let doc = parse(
        r#"<initials>
        <velocity mkfluid="0" x="0.1" y="0.4" z="0.2"/>
        <velocity mkfluid="9" x="6"><onlypos><posmin x="1"/><posmax z="30"/></onlypos></velocity>
        <velocity mkfluid="0"><direction x="1"/><velocity v="2"/></velocity>
        <velocity mkfluid="0"><direction x="1"/><velocity2 v="1" v2="3" z="1" z2="1.8"/></velocity>
        <velocity mkfluid="0"><direction x="1"/><velocity3 v="1" v2="0.6" v3="3" z="2" z2="2.4" z3="2.8"/></velocity>
        <velwave mkfluid="3" depth="4" hmaxwave="3" x0="26" negative="false"/>
        <densityuniform mkfluid="0" rhop="1000.5"/>
        <densitygradient mkfluid="0"><pos1 z="0" rhop="1000"/><pos2 z="-10" rhop="1002"/></densitygradient>
        <densitydepth mkfluid="2"><posswl z="10"/><rhop0 value="1100"/></densitydepth>
        <move mkbound="0" x="0.1"/>
        <moverandom mkfluid="10" randomseed="2810" dpxyz="0.01"/>
        <rotateaxis mkbound="0" angle="45"><axisp1 x="0"/><axisp2 y="1"/></rotateaxis>
        <velocity mkfluid="1" x="1" active="false"/>
        <velmesh mkfluid="0"/>
        </initials>"#,
    );
    let mut ctx = Ctx::new(Path::new("case.xml"));
    let i = read_initials(&mut ctx, &doc.root);
    assert_eq!(errors(&ctx), "");
    assert_eq!(i.items.len(), 12);
    assert!(
        matches!(&i.items[0], Initial::Velocity { profile: VelocityProfile::Uniform(v), .. } if v[1] == 0.4)
    );
    let Initial::Velocity {
        onlypos: Some(op), ..
    } = &i.items[1]
    else {
        panic!()
    };
    assert_eq!(
        (op.min[0], op.min[1], op.max[2]),
        (Some(1.0), None, Some(30.0))
    );
    assert!(matches!(
        &i.items[3],
        Initial::Velocity {
            profile: VelocityProfile::Linear { v: [1.0, 3.0], .. },
            ..
        }
    ));
    assert!(matches!(
        &i.items[4],
        Initial::Velocity {
            profile: VelocityProfile::Parabolic { .. },
            ..
        }
    ));
    assert!(
        matches!(&i.items[8], Initial::DensityDepth { rhop0: Some(r), posswl: Some(_), gravity: None, .. } if *r == 1100.0)
    );
    assert!(
        matches!(&i.items[10], Initial::MoveRandom { amplitude: [a, b, _], seed: 2810, .. } if a == b)
    );
    let Initial::RotateAxis {
        angle,
        units,
        target,
        ..
    } = &i.items[11]
    else {
        panic!()
    };
    assert!((angle - PI / 4.0).abs() < 1e-12 && *units == AngleUnits::Degrees);
    assert_eq!(*target, Target::Bound(vec![0]));
    assert!(!doc.root.children[13].is_used(), "<velmesh> stays unread");
}

#[test]
fn initials_errors() {
    let doc = parse(
        r#"<initials><velocity x="1"/><velocity mkfluid="0"><direction/><velocity v="1"/></velocity>
        <move mkfluid="1" mkbound="2"/><rotateaxis mkfluid="0" angle="1" anglesunits="grad">
        <axisp1/><axisp2/></rotateaxis><densityuniform mkfluid="0" rhop="-1"/></initials>"#,
    );
    let mut ctx = Ctx::new(Path::new("case.xml"));
    read_initials(&mut ctx, &doc.root);
    let e = errors(&ctx);
    for want in [
        "<velocity> needs the attribute 'mkfluid'",
        "<direction> must not be the zero vector",
        "must have only one of mkfluid, mkbound",
        "anglesunits=\"grad\"",
        "rhop=-1: must be positive",
    ] {
        assert!(e.contains(want), "missing '{want}' in:\n{e}");
    }
}

#[test]
fn floatings_read() {
    let doc = parse(
        r#"<floatings>
        <floating mkbound="0" rhopbody="1300" property="Material_1"/>
        <floating mkbound="2-3"><massbody value="1.3"/><masspart value="0.15"/><center x="11"/><inertia x="20" y="22" z="24"/></floating>
        <floating mkbound="5" rhopbody="0"><massbody value="1.3"/><masspart value="distributed_bodymass"/>
          <inertiafull><values v11="11" v12="0" v13="0"/><values v21="0" v22="22" v23="0"/><values v31="0" v32="0" v33="33"/></inertiafull></floating>
        <floating mkbound="6" relativeweight="1.5"><translationDOF x="0" y="0" z="1"/>
          <linearvelini x="1"/><linearvel><vel time="0" x="0"/><vel time="1" x="none" y="1"/></linearvel></floating>
        <floating mkbound="7"/>
        </floatings>"#,
    );
    let mut ctx = Ctx::new(Path::new("case.xml"));
    let f = read_floatings(&mut ctx, &doc.root);
    assert_eq!(
        errors(&ctx),
        "<floating> needs its mass: 'rhopbody', 'relativeweight' or <massbody>"
    );
    assert_eq!(f.bodies.len(), 4);
    assert_eq!(f.bodies[0].mass, FloatingMass::RhopBody(1300.0));
    assert_eq!(f.bodies[0].property.as_deref(), Some("Material_1"));
    let b = &f.bodies[1];
    assert_eq!(b.mkbound, vec![2, 3]);
    assert_eq!(
        (b.mass, b.masspart),
        (FloatingMass::MassBody(1.3), Some(MassPart::Value(0.15)))
    );
    assert_eq!(b.inertia, Some(Inertia::Diagonal([20.0, 22.0, 24.0])));
    let b = &f.bodies[2];
    assert_eq!(b.masspart, Some(MassPart::DistributedBodyMass));
    assert!(matches!(b.inertia, Some(Inertia::Full(m)) if m[2][2] == 33.0 && m[0][1] == 0.0));
    let b = &f.bodies[3];
    assert_eq!(b.translation_dof, [false, false, true]);
    assert_eq!(b.rotation_dof, [true; 3]);
    let Some(TimeSeries::Points(p)) = &b.linear_vel else {
        panic!()
    };
    assert_eq!(p[1].value, [None, Some(1.0), Some(0.0)]);
}

#[test]
fn properties_read() {
    let doc = parse(
        r#"<properties><links><link mkbound="0,2-3" property="Material_1"/>
        <link mkfluid="1" property="ExtraData+Material_3"/><link mk="4" property="M"/></links>
        <propertyfile file="nothere.xml" path="materials"/>
        <property name="steel" color="black"><Young_Modulus value="2.1e11" comment="x"/></property>
        </properties>"#,
    );
    let mut ctx = Ctx::new(Path::new("case.xml"));
    let p = read_properties(&mut ctx, &doc.root);
    assert!(errors(&ctx).contains("property file 'nothere.xml' does not exist"));
    assert_eq!(p.links[0].target, Target::Bound(vec![0, 2, 3]));
    assert_eq!(p.links[1].properties, vec!["ExtraData", "Material_3"]);
    assert_eq!(p.links[2].target, Target::Mk(vec![4]));
    assert_eq!(p.files[0].path, "materials");
    assert_eq!(
        p.properties[0].attrs,
        vec![("color".to_string(), "black".to_string())]
    );
    assert_eq!(p.properties[0].value("Young_Modulus"), Some("2.1e11"));
}

#[test]
fn normals_both_forms() {
    let doc = parse(
        r#"<normals><distanceh value="2.5"/><geometryfile file="[CaseName]_hdp_Actual.vtk"/></normals>"#,
    );
    let mut ctx = Ctx::new(Path::new("case.xml"));
    let n = read_normals(&mut ctx, &doc.root);
    assert_eq!(errors(&ctx), "");
    assert_eq!(n.geometry.unwrap().distanceh, 2.5);
    let doc = parse(
        r#"<normals active="true"><norgeometry><geometryfile file="g.vtk"/><distanceh v="2"/><svshapes v="true"/></norgeometry>
        <norset mkbound="0" active="false"><normal x="1"/></norset>
        <norset mkbound="0,2-4"><onlypos><posmin x="1"/></onlypos><normal y="1"/></norset>
        <norplane mkbound="6"><point auto="true"/><limitdist vdp="0.5"/><normal z="1"/><clear v="false"/></norplane>
        <norsphere mkbound="7"><center/><radius v="0.2"/><inside v="true"/></norsphere>
        <norcylinder mkbound="8-9"><center1/><center2 z="0.5"/><radius v="0.2"/><limit1 v="false"/></norcylinder>
        <norparts mkbound="5"><maxdisth v="2.1"/></norparts></normals>"#,
    );
    let mut ctx = Ctx::new(Path::new("case.xml"));
    let n = read_normals(&mut ctx, &doc.root);
    assert_eq!(errors(&ctx), "");
    assert!(n.active && n.geometry.as_ref().unwrap().svshapes);
    assert_eq!(n.rules.len(), 5);
    assert!(matches!(
        &n.rules[1],
        NormalRule::Plane {
            point: None,
            clear: false,
            ..
        }
    ));
    assert!(matches!(
        &n.rules[3],
        NormalRule::Cylinder {
            limits: [false, true],
            ..
        }
    ));
    assert!(matches!(&n.rules[4], NormalRule::Parts { maxdisth, .. } if *maxdisth == 2.1));
}

#[test]
fn special_accinputs_gauges_timeout_savedt() {
    let doc = parse(
        r#"<special>
        <accinputs><accinput mkfluid="0"><time start="0" end="10"/><acccentre x="0"/><globalgravity value="0"/>
          <acctimes><timevalue time="0" linz="1"/><timevalue time="0.5" angy="5"/></acctimes></accinput>
        <accinput><mkfluid value="2"/><acccentre x="0.45"/><globalgravity value="1"/><datafile value="nothere.csv"/></accinput>
        </accinputs>
        <gauges><default><savevtkpart value="false"/><computedt value="0.001"/><computetime start="0.1" end="0.2"/></default>
          <velocity name="V0"><output value="true"/><point x="1" z="0.1"/></velocity>
          <swl name="S"><pointdp coefdp="0.5"/><point0/><point2 z="2"/><masslimit coef="0.45"/></swl>
          <maxz name="M"><point0/><height value="2.1"/><distlimit coefh="0.1"/></maxz>
          <force name="F"><target mkbound="1"/></force>
          <mesh name="Z"/>
        </gauges>
        <timeout><tout time="0" timeout="0.01"/><tout time="0.1" timeout="0.5"/></timeout>
        <savedt><start value="0"/><interval value="0.01"/><alldt value="1"/></savedt>
        <wavepaddles/>
        </special>"#,
    );
    let mut ctx = Ctx::new(Path::new("case.xml"));
    let s = read_special(&mut ctx, &doc.root);
    assert_eq!(errors(&ctx).lines().count(), 1);
    assert!(errors(&ctx).contains("data file 'nothere.csv' does not exist"));
    assert_eq!(s.accinputs.len(), 2);
    let a = &s.accinputs[0];
    assert_eq!((a.start, a.end, a.global_gravity), (0.0, Some(10.0), false));
    let AccData::Inline(rows) = &a.data else {
        panic!()
    };
    assert_eq!((rows[0].linear[2], rows[1].angular[1]), (1.0, 5.0));
    assert_eq!(s.accinputs[1].target, Target::Fluid(vec![2]));
    let g = s.gauges.unwrap();
    assert_eq!(g.default.computetime, (Some(0.1), Some(0.2)));
    assert_eq!(g.gauges.len(), 4);
    assert_eq!(g.gauges[0].config.output, Some(true));
    assert!(matches!(
        g.gauges[1].kind,
        GaugeKind::Swl {
            pointdp: Scaled::CoefDp(_),
            masslimit: Some(Scaled::Coef(_)),
            ..
        }
    ));
    assert!(matches!(
        g.gauges[2].kind,
        GaugeKind::MaxZ {
            distlimit: Scaled::CoefH(_),
            ..
        }
    ));
    assert!(matches!(&g.gauges[3].kind, GaugeKind::Force { mkbound } if mkbound == &[1]));
    assert_eq!(s.timeout, vec![(0.0, 0.01), (0.1, 0.5)]);
    let sd = s.savedt.unwrap();
    assert!(sd.alldt && !sd.fullinfo && sd.interval == Some(0.01));
    let gauges_el = &doc.root.children[1];
    assert!(
        !gauges_el.children[5].is_used(),
        "<mesh> gauges stay unread"
    );
    assert!(
        !doc.root.children[4].is_used(),
        "<wavepaddles> stays unread"
    );
}

/// A property file's definitions join the section's in document order (a name defined again
/// merges), a link to an undefined name is an error naming it, and so is a floating body's.
#[test]
fn property_files_load_in_document_order_and_undefined_names_are_errors() {
    let dir = std::env::temp_dir().join(format!("deltasph-props-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("mat.xml"),
        r#"<root><materials><property name="soft wood"><Kfric Value="0.7"/></property>
        <property name="steel"><Kfric value="0.4" comment="c"/></property></materials></root>"#,
    )
    .unwrap();
    let doc = parse(
        r#"<properties><property name="air" rhop0="1.2"/>
        <propertyfile file="mat.xml" path="root.materials"/>
        <property name="Steel"><Young_Modulus value="2e11"/></property>
        <links><link mkbound="0" property="steel + softwood"/><link mk="3" property="oak"/></links>
        </properties>"#,
    );
    let mut ctx = Ctx::new(&dir.join("case.xml"));
    let p = read_properties(&mut ctx, &doc.root);
    let names: Vec<&str> = p.properties.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, ["air", "softwood", "steel"]);
    assert_eq!(
        p.properties[0].attrs,
        [("rhop0".to_string(), "1.2".to_string())]
    );
    assert_eq!(
        p.properties[1].values[0].attrs,
        [("value".into(), "0.7".into())]
    );
    assert_eq!(p.properties[2].value("Young_Modulus"), Some("2e11"));
    assert_eq!(p.links[0].properties, ["steel", "softwood"]);
    let e = errors(&ctx);
    assert!(e.contains("property 'oak' is not defined"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");

    let floatings =
        parse(r#"<floatings><floating mkbound="1" property="steel+pine"/></floatings>"#);
    check_floating_properties(&mut ctx, &floatings.root, &p);
    assert!(errors(&ctx).contains("property 'pine' is not defined"));

    let wrong_path =
        parse(r#"<properties><propertyfile file="mat.xml" path="materials"/></properties>"#);
    let mut ctx = Ctx::new(&dir.join("case.xml"));
    let p = read_properties(&mut ctx, &wrong_path.root);
    assert!(p.unread_files);
    assert!(
        errors(&ctx)
            .contains("property file 'mat.xml' has no element 'materials' (its root is <root>)"),
        "{}",
        errors(&ctx)
    );
    std::fs::write(dir.join("bad.xml"), "<materials><property name=").unwrap();
    let broken =
        parse(r#"<properties><propertyfile file="bad.xml" path="materials"/></properties>"#);
    let mut ctx = Ctx::new(&dir.join("case.xml"));
    read_properties(&mut ctx, &broken.root);
    assert!(
        errors(&ctx).contains("property file 'bad.xml'"),
        "{}",
        errors(&ctx)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
