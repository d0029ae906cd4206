//! Mesh drawing against GenCase v5.0: every reference case that draws a mesh file
//! (`drawfilestl`/`drawfilevtk`) is generated from its `_Def.xml` (which sits beside the mesh
//! files) and the per-mk counts of the mesh-drawn mks are compared with the processed
//! `<Case>.xml` blocks.
//!
//! deltasph's surface rule (vertices snapped to their nearest nodes, then nodes within 0.6 dp of
//! a snapped triangle, see `src/gencase/draw/mesh.rs`) is not known to be GenCase's exact rule.
//! The table below records, per mesh mk, GenCase's count and ours; the test fails when ours
//! drifts from the recorded value, and prints the relative difference to GenCase. Differences
//! (ours − GenCase) and what explains them:
//! - exact: CaseML_CIEM's structure and beach, CaseOWSC3D's tank and flap (with the interior
//!   its `fillbox` adds), CaseImpellersNN's blades, CaseWavemaker2D's ramp, CaseZipLine mk 4;
//! - inclined faces (CaseWaveRunup's slope and blocks, CasePump's two parts): +0.3%, −2.4%,
//!   −1.4% and −1.6%; GenCase still draws a few more nodes on some inclined faces (the cause is
//!   not known: 0.65 dp overshoots to +4.4% on CaseWaveRunup and breaks CaseWavemaker2D).
//!   CasePump's fluid, filled inside both parts, is 758344 against GenCase's 758180 (+0.02%);
//! - small ragdoll parts of CaseZipLine (26–204 nodes): −15% to 0%, a few nodes (1 to 7) short
//!   on each, where a few nodes are a large share;
//! - CasePelamis' segments include their interior (filled by the `fillbox` seeded inside each
//!   segment): 3 nodes short each (−0.5%).
//!
//! Before the snapped rule (nodes within dp/2 of the unsnapped triangles) the same rows were:
//! CaseImpellersNN −1.8%, CaseML_CIEM 40 +0.1%, CaseOWSC3D 0 −3.3%, CasePump 2 −7.7%,
//! CaseWaveRunup 40 −4.0% and 50 −19.9%, CaseWavemaker2D −7.5%, CaseZipLine −32% to +6%;
//! CasePelamis and the other rows unchanged.

mod common;

use deltasph::case::commands::Command;
use deltasph::case::processed::BlockKind;
use deltasph::case::{self, LoadOptions};
use deltasph::gencase::{self, GenOptions};

/// (case, mkbound, GenCase's count, ours).
#[rustfmt::skip]
const TABLE: &[(&str, u32, u32, u32)] = &[
    ("CaseImpellersNN", 22, 1712, 1712), // +0.0%
    ("CaseML_CIEM", 20, 3514, 3514), // +0.0%
    ("CaseML_CIEM", 30, 0, 0), // +0.0%
    ("CaseML_CIEM", 40, 3214, 3214), // +0.0%
    ("CaseOWSC3D", 0, 25926, 25926), // +0.0%
    ("CaseOWSC3D", 5, 2436, 2436), // +0.0%
    ("CasePelamis", 0, 655, 652), // -0.5%
    ("CasePelamis", 1, 655, 652), // -0.5%
    ("CasePelamis", 2, 655, 652), // -0.5%
    ("CasePelamis", 3, 660, 657), // -0.5%
    ("CasePump", 0, 224797, 221565), // -1.4%
    ("CasePump", 2, 26630, 26196), // -1.6%
    ("CaseWaveRunup", 40, 17337, 17387), // +0.3%
    ("CaseWaveRunup", 50, 20636, 20150), // -2.4%
    ("CaseWavemaker2D", 50, 1099, 1099), // +0.0%
    ("CaseZipLine", 2, 111, 105), // -5.4%
    ("CaseZipLine", 3, 204, 200), // -2.0%
    ("CaseZipLine", 4, 35, 35), // +0.0%
    ("CaseZipLine", 5, 47, 40), // -14.9%
    ("CaseZipLine", 6, 32, 29), // -9.4%
    ("CaseZipLine", 7, 26, 25), // -3.8%
    ("CaseZipLine", 8, 69, 65), // -5.8%
    ("CaseZipLine", 9, 71, 69), // -2.8%
    ("CaseZipLine", 10, 40, 37), // -7.5%
    ("CaseZipLine", 11, 43, 42), // -2.3%
];

#[test]
fn mesh_counts_against_gencase() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let corpus = shared.join("compat-corpus");
    let cases = [
        "CaseImpellersNN",
        "CaseML_CIEM",
        "CaseOWSC3D",
        "CasePelamis",
        "CasePump",
        "CaseWaveRunup",
        "CaseWavemaker2D",
        "CaseZipLine",
    ];
    let mut rows = Vec::new();
    for name in cases {
        let def = corpus.join(format!("dualsphysics/{name}/{name}_Def.xml"));
        let reference = corpus.join(format!("reference-gencase-v5.0/{name}/{name}.xml"));
        let c = case::load(&def, &LoadOptions::default()).case.unwrap();
        let want = case::load(&reference, &LoadOptions::default())
            .case
            .unwrap()
            .processed
            .unwrap()
            .blocks;
        let mut mesh_mks = Vec::new();
        let mut mk = None;
        for at in &c.program {
            match at.command {
                Command::SetMkBound(m) => mk = Some(m),
                Command::SetMkFluid(_) | Command::SetMkVoid => mk = None,
                Command::DrawFile(_) => mesh_mks.extend(mk),
                _ => {}
            }
        }
        let g = gencase::generate(&c, &GenOptions::default()).unwrap();
        for m in mesh_mks {
            let count = |blocks: &[deltasph::case::processed::ParticleBlock]| {
                blocks
                    .iter()
                    .find(|b| b.kind != BlockKind::Fluid && b.mk_local == m)
                    .map_or(0, |b| b.count)
            };
            let (theirs, ours) = (count(&want), count(&g.blocks));
            if !rows
                .iter()
                .any(|r: &(&str, u32, u32, u32)| r.0 == name && r.1 == m)
            {
                rows.push((name, m, theirs, ours));
            }
        }
    }
    for &(name, m, theirs, ours) in &rows {
        let rel = if theirs == 0 {
            0.0
        } else {
            100.0 * (f64::from(ours) - f64::from(theirs)) / f64::from(theirs)
        };
        println!("(\"{name}\", {m}, {theirs}, {ours}), // {rel:+.1}%");
    }
    for &(name, m, theirs, ours) in TABLE {
        let got = rows.iter().find(|r| r.0 == name && r.1 == m).unwrap();
        assert_eq!((got.2, got.3), (theirs, ours), "{name} mkbound {m}");
    }
    assert_eq!(rows.len(), TABLE.len(), "recorded rows");
}
