//! GenCase reproduction, particle by particle: for each reference case with a `.bi4`
//! (GenCase v5.0's initial particles) whose commands deltasph implements, every generated
//! particle must sit where GenCase put the particle with the same id (within 1e-9·dp).

mod common;

use deltasph::case::{self, LoadOptions};
use deltasph::gencase::{self, GenOptions, Generated};
use deltasph::io::particles;

/// Cases whose particles must match GenCase's id by id.
const MUST_MATCH: &[&str] = &[
    "CaseBowling",
    "CaseBox4Inlet3D",
    "CaseBungieJump",
    "CaseFlexibleGate",
    "CaseHauling",
    "CaseJet2D",
    "CaseLockGateNN",
    "CaseOpenChannel_Re100",
    "CaseOpenFtMove",
    "CasePendulum",
    "CasePointline_AxisLine",
    "CasePointline_AxisLine2",
    "CasePointline_AxisY",
    "CasePointline_Fixed",
    "CasePointline_Spheric",
    "CasePoiseuille",
    "CasePoiseuilleLR",
    "CasePoiseuilleNN",
    "CaseShip",
    "CaseSloshingLR",
    "CaseSloshingMotionNN",
    "CaseStillWedgeHR",
    "CaseStillWedgeLR",
    "CaseTurekHronCSM3",
];

/// Cases with free-drawn (off-lattice) particles, whose order inside their block differs from
/// GenCase's (`deltasph::gencase::draw::free::sort_key`; GenCase's sort is not identified): every
/// block, free ones included, must hold GenCase's positions within 1e-9·dp, and the other blocks
/// must match id by id. CaseWaveTank's do, its fluid listed x descending by its `<mkorientfluid orient="Xyz">`
/// as CaseFlexibleGate's (in [`MUST_MATCH`]). In its free tank GenCase lists the three layers'
/// particles of a row by z, but where the row's x values straddle some boundary (every 7 rows on
/// the floor, spaced 0.2096 m, not a multiple of dp) it lists them in a rotated order; 451 of the
/// 1659 ids differ.
const FREE_ORDER: &[&str] = &["CaseWaveTank"];

/// Number of particles of `g` not at GenCase's position of the same id.
fn off_by_id(g: &Generated, idp: &[u32], pos: &[[f64; 3]], tol: f64) -> usize {
    idp.iter()
        .zip(pos)
        .filter(|(&id, p)| {
            let q = g.particles[id as usize].pos;
            (0..3).any(|k| (q[k] - p[k]).abs() > tol)
        })
        .count()
}

/// Whether every block of `g` holds GenCase's positions within `tol` per axis, in any order.
fn same_sets_within(g: &Generated, idp: &[u32], pos: &[[f64; 3]], tol: f64) -> bool {
    let mut theirs = vec![[0.0; 3]; pos.len()];
    for (&id, p) in idp.iter().zip(pos) {
        theirs[id as usize] = *p;
    }
    g.blocks.iter().all(|b| {
        let r = b.begin as usize..(b.begin + b.count) as usize;
        let mut want: Vec<[f64; 3]> = theirs[r.clone()].to_vec();
        want.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let mut used = vec![false; want.len()];
        g.particles[r].iter().all(|p| {
            let lo = want.partition_point(|q| q[0] < p.pos[0] - tol);
            let hit = (lo..want.len())
                .take_while(|&j| want[j][0] <= p.pos[0] + tol)
                .find(|&j| !used[j] && (0..3).all(|k| (want[j][k] - p.pos[k]).abs() <= tol));
            hit.map(|j| used[j] = true).is_some()
        })
    })
}

/// The lattice origin of `c`: `pointmin`, y = `data2dposy` in 2D.
fn origin_of(c: &deltasph::case::Case) -> [f64; 3] {
    let mut o = c.definition.pointmin;
    if c.definition.data2d {
        o[1] = c.definition.data2dposy;
    }
    o
}

/// The blocks of `g` holding a particle off the lattice nodes (free drawing).
fn free_blocks(g: &Generated, origin: [f64; 3], dp: f64) -> Vec<usize> {
    let on_node = |p: &[f64; 3]| {
        (0..3).all(|k| {
            let q = (p[k] - origin[k]) / dp;
            (q - q.round()).abs() < 1e-6
        })
    };
    g.blocks
        .iter()
        .enumerate()
        .filter(|(_, b)| {
            g.particles[b.begin as usize..(b.begin + b.count) as usize]
                .iter()
                .any(|p| !on_node(&p.pos))
        })
        .map(|(i, _)| i)
        .collect()
}

#[test]
fn reference_positions_match_by_id() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let root = shared.join("compat-corpus/reference-gencase-v5.0");
    let mut matched = Vec::new();
    let mut failures = Vec::new();
    for bi4 in common::files_under(&root, &|n| n.ends_with(".bi4")) {
        let xml = bi4.with_extension("xml");
        let name = case::case_name(&xml);
        let c = case::load(&xml, &LoadOptions::default()).case.unwrap();
        let g = match gencase::generate(&c, &GenOptions::default()) {
            Ok(g) => g,
            Err(e) => {
                println!("skipped {name}: {e}");
                continue;
            }
        };
        let data = particles::read(&bi4).unwrap();
        if data.idp.len() != g.particles.len() {
            failures.push(format!(
                "{name}: {} particles, GenCase {}",
                g.particles.len(),
                data.idp.len()
            ));
            continue;
        }
        let dp = c.definition.dp;
        let bad = off_by_id(&g, &data.idp, &data.pos, 1e-9 * dp);
        if bad == 0 {
            matched.push(name);
        } else if FREE_ORDER.contains(&name.as_str()) {
            let free = free_blocks(&g, origin_of(&c), dp);
            let in_free = |id: u32| {
                free.iter().any(|&b| {
                    let b = &g.blocks[b];
                    (b.begin..b.begin + b.count).contains(&id)
                })
            };
            let lattice_bad = data
                .idp
                .iter()
                .zip(&data.pos)
                .filter(|(&id, p)| {
                    let q = g.particles[id as usize].pos;
                    !in_free(id) && (0..3).any(|k| (q[k] - p[k]).abs() > 1e-9 * dp)
                })
                .count();
            if !free.is_empty()
                && lattice_bad == 0
                && same_sets_within(&g, &data.idp, &data.pos, 1e-9 * dp)
            {
                matched.push(name.clone());
                println!(
                    "{name}: every block holds GenCase's positions, id by id but in the free \
                     blocks {free:?}, where {bad} ids are in another order"
                );
            } else {
                failures.push(format!(
                    "{name}: {bad} particles off (free blocks {free:?})"
                ));
            }
        } else {
            failures.push(format!("{name}: {bad} particles off"));
        }
    }
    println!("positions matched {}: {}", matched.len(), matched.join(" "));
    for m in MUST_MATCH.iter().chain(FREE_ORDER) {
        assert!(
            matched.iter().any(|n| n == m),
            "{m} must match: {failures:?}"
        );
    }
    assert!(failures.is_empty(), "{failures:?}");
}

/// `<mkorientfluid>` and `<mkorientbound>` reorder their block, node by node: the first letter
/// of `orient` is the outermost key and an upper-case letter sorts its axis downwards. On a
/// 3 × 3 × 3 fluid box with `orient="Xyz"` the ids run x = 2, 1, 0 (y, then z ascending inside
/// each), and on a boundary box with `zYx` they run z ascending, y descending, x fastest
/// ascending; a block without an orientation keeps GenCase's x, y, z order.
#[test]
fn mk_orientation_sorts_the_block_by_its_axes() {
    let commands = r#"          <setmkfluid mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0" /><size x="2" y="2" z="2" /></drawbox>
          <setmkbound mk="0" />
          <drawbox><boxfill>solid</boxfill><point x="4" y="0" z="0" /><size x="2" y="2" z="2" /></drawbox>
          <setmkbound mk="1" />
          <drawbox><boxfill>solid</boxfill><point x="8" y="0" z="0" /><size x="2" y="2" z="2" /></drawbox>"#;
    let xml = common::cases::definition(
        1.0,
        1.0,
        [-1.0; 3],
        [11.0, 3.0, 3.0],
        commands,
        "",
        &common::cases::params(&[("TimeMax", "1".into()), ("TimeOut", "1".into())]),
    )
        .replace(
            r#"<mkconfig boundcount="240" fluidcount="9" />"#,
            r#"<mkconfig boundcount="240" fluidcount="9"><mkorientfluid mk="0" orient="Xyz" /><mkorientbound mk="0" orient="zYx" /></mkconfig>"#,
        );
    let loaded = case::load_bytes(
        std::path::Path::new("Orient_Def.xml"),
        xml.as_bytes(),
        &LoadOptions::default(),
    );
    let errors: Vec<String> = loaded.diags.errors().map(|d| d.to_string()).collect();
    let c = loaded
        .case
        .unwrap_or_else(|| panic!("the case reads: {errors:?}"));
    let g = gencase::generate(&c, &GenOptions::default()).unwrap();
    let grid = |kind, mk: u32| -> Vec<[i64; 3]> {
        g.particles
            .iter()
            .filter(|p| p.kind == kind && p.mk_local == mk)
            .map(|p| p.pos.map(|v| v.round() as i64))
            .collect()
    };
    let cube = |o: i64| -> Vec<[i64; 3]> {
        let mut v = Vec::new();
        for x in 0..3 {
            for y in 0..3 {
                for z in 0..3 {
                    v.push([o + x, y, z]);
                }
            }
        }
        v
    };
    use deltasph::case::processed::BlockKind;
    let mut fluid = cube(0);
    fluid.sort_by_key(|p| (-p[0], p[1], p[2]));
    assert_eq!(grid(BlockKind::Fluid, 0), fluid);
    let mut bound = cube(4);
    bound.sort_by_key(|p| (p[2], -p[1], p[0]));
    assert_eq!(grid(BlockKind::Fixed, 0), bound);
    assert_eq!(grid(BlockKind::Fixed, 1), cube(8));
}
