//! GenCase's outputs end to end: for every reference case we can generate, the files we write
//! read back (our `.bi4` through the BI4 reader, our processed `.xml` through the case reader)
//! with the generated particles, GenCase's constants (now with the depth computed from our own
//! fluid particles), GenCase's blocks, and GenCase's initial densities where it wrote a `.bi4`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use deltasph::case::xml::{Document, Element};
use deltasph::case::{self, LoadOptions};
use deltasph::gencase::output::{write_outputs, SaveFlags};
use deltasph::gencase::{generate, GenOptions};
use deltasph::io::particles;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("deltasph-gen-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Cases whose automatic depth (and so B) GenCase computes differently from the fluid height,
/// with what we know: the difference is not explained yet.
const KNOWN_DEPTH: &[(&str, &str)] = &[
    // Two fluid phases (water and air, <nnphases>-style properties): GenCase reports 0.996, the
    // fluid particles span 0.992 (one dp less). Multiphase is unsupported here.
    ("CaseDambreak_LiquidGas", "multiphase"),
    // Also liquid and gas phases: GenCase's B is 2.6% higher than our fluid height gives.
    ("CaseDEMInteraction_LiquidGas", "multiphase"),
    // Liquid and gas phases again: B 0.4% higher.
    ("CaseSloshingAcc_LiquidGas", "multiphase"),
    // Liquid and gas: GenCase writes B = 0 here (ours 560571), B 0.3% apart on the wet dam break.
    ("CaseSurfaceTension_LiquidGas", "multiphase"),
    ("CaseWetDambreak_LiquidGas", "multiphase"),
    // Tilted gravity (0.855, 0, -9.773): GenCase reports 1.18352; the fluid spans 0.96 in z and
    // 1.654 along gravity. Neither matches.
    ("CaseOpenChannel_Re100", "tilted gravity"),
];

/// Cases whose initial densities differ, with what we know.
const KNOWN_DENSITY: &[(&str, &str)] = &[
    // rhopgradient 3 with a ship floating on the surface: up to 0.46 kg/m^3 apart under the
    // hull. Counting floating nodes in the column top matches CaseFlexibleGate (also
    // rhopgradient 3) exactly but not this hull; counting fluid only breaks both.
    ("CaseShip", "floating hull over the water column"),
];

#[test]
fn generated_outputs_match_gencase_references() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let root = shared.join("compat-corpus/reference-gencase-v5.0");
    let out_dir = temp_dir("refs");
    let (mut checked, mut densities, mut floatings) = (0, 0, 0);
    let mut failures = Vec::new();
    for xml in common::files_under(&root, &|n| n.ends_with(".xml")) {
        let bytes = std::fs::read(&xml).unwrap();
        let (loaded, doc) = case::load_traced(&xml, &bytes, &LoadOptions::default());
        let (Some(c), Some(doc)) = (loaded.case, doc) else {
            continue;
        };
        let Ok(g) = generate(&c, &GenOptions::default()) else {
            continue; // commands not implemented yet: tests/gencase_counts.rs lists them
        };
        let reference = c.processed.clone().unwrap();
        // Floating-body data (mass, centre, inertia) is not computed yet: compare the rest.
        let key = |b: &deltasph::case::processed::ParticleBlock| {
            (b.kind, b.mk_local, b.mk, b.begin, b.count, b.refmotion)
        };
        let ours_keys: Vec<_> = g.blocks.iter().map(key).collect();
        let their_keys: Vec<_> = reference.blocks.iter().map(key).collect();
        if ours_keys != their_keys {
            if g.blocks
                .iter()
                .map(|b| b.count)
                .eq(reference.blocks.iter().map(|b| b.count))
            {
                failures.push(format!(
                    "{}: same counts, different blocks: {ours_keys:?} vs {their_keys:?}",
                    c.name
                ));
            }
            continue; // counts are tested (and known mismatches named) in gencase_counts.rs
        }
        let base = out_dir.join(&c.name);
        let w = write_outputs(
            &c,
            &doc.root,
            &g,
            &base,
            SaveFlags::default(),
            Duration::ZERO,
            &[],
        )
        .unwrap();
        // Constants: GenCase's, computed from our particles' fluid height.
        let rc = reference.constants.clone().unwrap();
        let depth_known = KNOWN_DEPTH.iter().any(|(n, _)| *n == c.name);
        for (what, ours, theirs) in [
            ("h", w.constants.h, rc.h),
            ("b", w.constants.b, rc.b),
            ("massbound", w.constants.massbound, rc.massbound),
            ("massfluid", w.constants.massfluid, rc.massfluid),
        ] {
            if rel(ours, theirs) > 1e-6 && !(depth_known && what == "b") {
                failures.push(format!("{}: {what} ours {ours} GenCase {theirs}", c.name));
            }
        }
        // Our processed file reads back with the same blocks and constants.
        let back = case::load(&base.with_extension("xml"), &LoadOptions::default());
        let b = back.case.unwrap_or_else(|| {
            panic!(
                "{}: our processed xml does not read: {:?}",
                c.name,
                back.diags.errors().next()
            )
        });
        let back_blocks = &b.processed.as_ref().unwrap().blocks;
        assert_eq!(
            back_blocks.iter().map(key).collect::<Vec<_>>(),
            ours_keys,
            "{}",
            c.name
        );
        // Floating bodies: GenCase's mass, centre and inertia.
        for (ob, rb) in back_blocks.iter().zip(&reference.blocks) {
            if let (Some(o), Some(r)) = (&ob.floating, &rb.floating) {
                let scale = r.inertia.iter().flatten().fold(0f64, |m, x| m.max(x.abs()));
                let close = |a: f64, b: f64, s: f64| (a - b).abs() <= 1e-5 * s.max(b.abs());
                let ok = close(o.massbody, r.massbody, 0.0)
                    && close(o.masspart, r.masspart, 0.0)
                    && (0..3).all(|k| close(o.center[k], r.center[k], c.definition.dp))
                    && (0..3)
                        .all(|i| (0..3).all(|j| close(o.inertia[i][j], r.inertia[i][j], scale)));
                if !ok {
                    failures.push(format!(
                        "{}: floating mk {}: ours {o:?} GenCase {r:?}",
                        c.name, ob.mk
                    ));
                }
                floatings += 1;
            }
        }
        // Our bi4 reads back with the generated particles.
        let ours = particles::read(base.with_extension("bi4")).unwrap();
        assert_eq!(ours.idp.len(), g.particles.len(), "{}", c.name);
        for (i, p) in g.particles.iter().enumerate() {
            assert_eq!(ours.pos[i], p.pos, "{}: particle {i}", c.name);
        }
        assert_eq!(ours.b, w.constants.b);
        // Initial density against GenCase's own file, particle by particle.
        let theirs_path = xml.with_extension("bi4");
        let vertical = c.constants_def.gravity[0] == 0.0 && c.constants_def.gravity[1] == 0.0;
        let density_known = KNOWN_DENSITY.iter().any(|(n, _)| *n == c.name);
        if theirs_path.exists()
            && c.constants_def.rhopgradient != 1
            && vertical
            && !depth_known
            && !density_known
        {
            let theirs = particles::read(&theirs_path).unwrap();
            let dp = c.definition.dp;
            let mut by_pos: Vec<(usize, [f64; 3])> =
                theirs.pos.iter().copied().enumerate().collect();
            by_pos.sort_by(|a, b| a.1.partial_cmp(&b.1).unwrap());
            let mut worst = 0f32;
            for (i, p) in ours.pos.iter().enumerate() {
                let k = by_pos.partition_point(|q| q.1 < *p);
                let near = [k.saturating_sub(1), k, (k + 1).min(by_pos.len() - 1)]
                    .into_iter()
                    .filter(|&j| j < by_pos.len())
                    .find(|&j| (0..3).all(|a| (by_pos[j].1[a] - p[a]).abs() < 1e-9 * dp));
                if let Some(j) = near {
                    worst = worst.max((theirs.rhop[by_pos[j].0] - ours.rhop[i]).abs());
                }
            }
            // f32 densities: GenCase and we both round ρ0(1+ρ0 g d/B)^(1/γ) to f32.
            if worst > 2e-3 {
                failures.push(format!(
                    "{}: initial density differs by {worst} kg/m^3",
                    c.name
                ));
            }
            densities += 1;
        }
        checked += 1;
    }
    println!("{checked} cases generated and checked, {densities} density comparisons, {floatings} floating bodies");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(checked >= 40, "only {checked} cases generated and checked");
    assert!(densities >= 3, "only {densities} density comparisons");
    assert!(floatings >= 10, "only {floatings} floating bodies compared");
    let _ = std::fs::remove_dir_all(&out_dir);
}

#[test]
fn gencase_command_line_writes_the_gencase_layout() {
    let dir = temp_dir("cli");
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/dambreak2d/DamBreak2D_Def");
    let base = dir.join("DamBreak2D");
    let run = Command::new(env!("CARGO_BIN_EXE_deltasph"))
        .arg("gencase")
        .arg(&case)
        .arg(&base)
        .arg("-save:all")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&run.stdout);
    assert_eq!(run.status.code(), Some(0), "{text}");
    for suffix in [
        ".xml",
        ".bi4",
        ".out",
        "_All.vtk",
        "_Bound.vtk",
        "_Fluid.vtk",
    ] {
        let mut p = base.as_os_str().to_os_string();
        p.push(suffix);
        assert!(PathBuf::from(&p).exists(), "missing {p:?}");
    }
    let log = std::fs::read_to_string(base.with_extension("out")).unwrap();
    let total_line = log
        .lines()
        .find(|l| l.starts_with("Total particles: "))
        .expect("log has GenCase's Total particles line");
    let np: usize = total_line["Total particles: ".len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let data = particles::read(base.with_extension("bi4")).unwrap();
    assert_eq!(data.idp.len(), np);
    // The 0.1 m column at dp 0.004 holds 25 x 25 fluid particles (nodes 0.004·k in [0, 0.1]
    // minus the bottom row and the left column taken by the walls drawn after it).
    assert_eq!(data.nfluid, 25 * 25, "{log}");
    assert!(log.contains("particles/s"), "{log}");
}

#[test]
fn an_impossibly_fine_case_is_refused_with_its_memory_estimate() {
    let dir = temp_dir("huge");
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/dambreak2d/DamBreak2D_Def.xml");
    let run = Command::new(env!("CARGO_BIN_EXE_deltasph"))
        .arg("gencase")
        .arg(&case)
        .arg(dir.join("Huge"))
        .arg("-dp:0.0000001")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&run.stdout);
    assert_eq!(run.status.code(), Some(2), "{text}");
    assert!(text.contains("GiB") || text.contains("bytes"), "{text}");
    assert!(!dir.join("Huge.bi4").exists());
}

/// A legacy VTK polydata shape file as GenCase writes it (`BINARY`, big-endian `float` points)
/// or as we do (`ASCII`, `double`): its polygons as vertex positions, with each cell's `Mk`.
fn shape_polygons(path: &Path) -> Vec<(u32, Vec<[f64; 3]>)> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let binary = bytes.windows(7).any(|w| w == b"BINARY\n");
    let mut at = 0;
    // The next header line (a keyword and its numbers) at or after `at`.
    let header = |at: &mut usize, keyword: &str| -> Vec<String> {
        let start = *at
            + bytes[*at..]
                .windows(keyword.len())
                .position(|w| w == keyword.as_bytes())
                .unwrap_or_else(|| panic!("{}: no {keyword}", path.display()));
        let end = start + bytes[start..].iter().position(|&b| b == b'\n').unwrap();
        *at = end + 1;
        String::from_utf8_lossy(&bytes[start..end])
            .split_whitespace()
            .map(str::to_owned)
            .collect()
    };
    let h = header(&mut at, "POINTS");
    let (npoints, double) = (h[1].parse::<usize>().unwrap(), h[2] == "double");
    // `n` numbers from `at`: big-endian words when binary, else text tokens.
    let numbers = |at: &mut usize, n: usize, float: bool| -> Vec<f64> {
        if binary {
            let width = if float && double { 8 } else { 4 };
            let out = (0..n)
                .map(|k| {
                    let w = &bytes[*at + k * width..*at + (k + 1) * width];
                    match (float, width) {
                        (true, 8) => f64::from_be_bytes(w.try_into().unwrap()),
                        (true, _) => f32::from_be_bytes(w.try_into().unwrap()) as f64,
                        (false, _) => i32::from_be_bytes(w.try_into().unwrap()) as f64,
                    }
                })
                .collect();
            *at += n * width;
            out
        } else {
            let text = String::from_utf8_lossy(&bytes[*at..]).into_owned();
            let mut out = Vec::with_capacity(n);
            let mut offset = 0;
            for token in text.split_ascii_whitespace().take(n) {
                out.push(token.parse().unwrap());
                offset = text[offset..].find(token).unwrap() + offset + token.len();
            }
            *at += offset;
            out
        }
    };
    let xyz = numbers(&mut at, 3 * npoints, true);
    let h = header(&mut at, "POLYGONS");
    let (ncells, size) = (h[1].parse().unwrap(), h[2].parse().unwrap());
    let ints = numbers(&mut at, size, false);
    header(&mut at, "SCALARS Mk");
    header(&mut at, "LOOKUP_TABLE");
    let mks = numbers(&mut at, ncells, false);
    let mut polygons = Vec::with_capacity(ncells);
    let mut k = 0;
    for mk in mks {
        let n = ints[k] as usize;
        let corners = ints[k + 1..=k + n]
            .iter()
            .map(|&i| std::array::from_fn(|a| xyz[3 * i as usize + a]))
            .collect();
        polygons.push((mk as u32, corners));
        k += n + 1;
    }
    polygons
}

/// The rectangles of a GenCase v5 `MkCells` file (BINARY: `float` points, four per polygon,
/// `SCALARS Mk unsigned_short`, `FIELD` array `Type unsigned_char`), each as (Mk, type,
/// [x min, x max, z min, z max], y).
fn mk_cells(path: &Path) -> Vec<(u16, u8, [f32; 4], f32)> {
    let b = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let after = |key: &str| -> (usize, Vec<usize>) {
        let at = b
            .windows(key.len())
            .position(|w| w == key.as_bytes())
            .unwrap_or_else(|| panic!("{}: no {key}", path.display()));
        let end = at + b[at..].iter().position(|&c| c == b'\n').unwrap();
        let nums = String::from_utf8_lossy(&b[at..end])
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        (end + 1, nums)
    };
    let f32_at = |i: usize| f32::from_be_bytes(b[i..i + 4].try_into().unwrap());
    let (points, n) = after("POINTS ");
    let (polygons, m) = after("POLYGONS ");
    assert_eq!(m[1], 5 * m[0], "four corners per rectangle");
    assert_eq!(n[0], 4 * m[0], "four points per rectangle");
    after("SCALARS Mk unsigned_short");
    let (mks, _) = after("LOOKUP_TABLE default");
    let (types, _) = after("Type 1 ");
    (0..m[0])
        .map(|k| {
            let corner = |c: usize| {
                let i = u32::from_be_bytes(
                    b[polygons + 20 * k + 4 * (c + 1)..][..4]
                        .try_into()
                        .unwrap(),
                );
                let p = points + 12 * i as usize;
                [f32_at(p), f32_at(p + 4), f32_at(p + 8)]
            };
            let c: Vec<[f32; 3]> = (0..4).map(corner).collect();
            let bounds = [
                c.iter().map(|p| p[0]).fold(f32::MAX, f32::min),
                c.iter().map(|p| p[0]).fold(f32::MIN, f32::max),
                c.iter().map(|p| p[2]).fold(f32::MAX, f32::min),
                c.iter().map(|p| p[2]).fold(f32::MIN, f32::max),
            ];
            let mk = u16::from_be_bytes(b[mks + 2 * k..][..2].try_into().unwrap());
            (mk, b[types + k], bounds, c[0][1])
        })
        .collect()
}

/// Runs `deltasph gencase` on the corpus CaseBowling into a fresh folder tagged `tag`: returns
/// the corpus folder, ours, and the command's output (it must succeed).
fn gencase_bowling(shared: &Path, tag: &str) -> (PathBuf, PathBuf, String) {
    let corpus = shared.join("compat-corpus/dualsphysics/CaseBowling");
    let dir = temp_dir(tag);
    let run = Command::new(env!("CARGO_BIN_EXE_deltasph"))
        .arg("gencase")
        .arg(corpus.join("CaseBowling_Def.xml"))
        .arg(dir.join("CaseBowling"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&run.stdout).into_owned();
    assert_eq!(run.status.code(), Some(0), "{text}");
    (corpus, dir, text)
}

/// CaseBowling's `MkCells.vtk` (GenCase v5's default `-save:vtkcells`, in the corpus' official
/// output tree): our file holds the same 200 rectangles in the same order, each with the same
/// Mk, type code and corners within 1e-6 m (GenCase writes `float`s).
#[test]
fn mk_cells_file_matches_gencase_rectangle_for_rectangle() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let (corpus, dir, _) = gencase_bowling(&shared, "mkcells");
    let ours = mk_cells(&dir.join("CaseBowling_MkCells.vtk"));
    let theirs = mk_cells(&corpus.join("CaseBowling_out/CaseBowling_MkCells.vtk"));
    assert_eq!(ours.len(), theirs.len());
    for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        let near = (0..4).all(|i| (a.2[i] - b.2[i]).abs() <= 1e-6) && (a.3 - b.3).abs() <= 1e-6;
        assert!(
            a.0 == b.0 && a.1 == b.1 && near,
            "rectangle {k}: ours {a:?}, GenCase {b:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// CaseBowling's `_Dp.vtk` (`setshapemode dp | bound`, the one GenCase shape file in the
/// corpus' official output tree): our file from the corpus `_Def.xml` holds the same 494
/// polygons with the same Mk, corner for corner within 1e-6 m (GenCase writes `float`s; dp is
/// 0.01): the beach's two quads and the 70 blocks' boxes at their nodes, and the cylinder of
/// radius 25 dp as its 24-sided tube at 25.6 dp with its two fans, each polygon wound as
/// GenCase's (the beach's slope facing up, to the water).
#[test]
fn dp_shape_file_matches_gencase_corner_for_corner() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let (corpus, dir, text) = gencase_bowling(&shared, "dpshape");
    assert!(!text.contains("_Dp.vtk is not written"), "{text}");
    let ours = shape_polygons(&dir.join("CaseBowling__Dp.vtk"));
    let theirs = shape_polygons(&corpus.join("CaseBowling_out/CaseBowling__Dp.vtk"));
    assert_eq!(ours.len(), theirs.len(), "polygon count");
    let close = |a: &[[f64; 3]], b: &[[f64; 3]]| {
        let near = |p: &[f64; 3], q: &[f64; 3]| (0..3).all(|k| (p[k] - q[k]).abs() <= 1e-6);
        a.len() == b.len() && a.iter().all(|p| b.iter().any(|q| near(p, q)))
    };
    let mut unmatched: Vec<&(u32, Vec<[f64; 3]>)> = ours.iter().collect();
    let mut same_winding = 0;
    for (mk, corners) in &theirs {
        let found = unmatched
            .iter()
            .position(|(m, c)| m == mk && close(c, corners))
            .unwrap_or_else(|| panic!("GenCase's Mk {mk} polygon {corners:?} is not ours"));
        let n = |c: &[[f64; 3]]| {
            let (a, b, d) = (c[0], c[1], c[2]);
            let (u, v) = (
                [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
                [d[0] - a[0], d[1] - a[1], d[2] - a[2]],
            );
            [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ]
        };
        let (p, q) = (n(corners), n(&unmatched[found].1));
        if p[0] * q[0] + p[1] * q[1] + p[2] * q[2] > 0.0 {
            same_winding += 1;
        }
        unmatched.swap_remove(found);
    }
    assert_eq!(same_winding, theirs.len(), "polygons wound as GenCase's");
    let radii: Vec<f64> = theirs
        .iter()
        .filter(|(mk, _)| *mk == 19)
        .flat_map(|(_, c)| c.iter().map(|p| (p[0] - 0.3).hypot(p[2] - 1.4)))
        .filter(|&r| r > 0.01)
        .collect();
    assert!(radii.iter().all(|r| (r - 0.256).abs() < 1e-6), "{radii:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The processed `CaseBowling.xml` that `deltasph gencase` writes from the corpus definition
/// carries GenCase's material data (DualSPHysics' DEM reads it there): each block's `property`
/// (the tank's link `steel + userdef01`, the floating balls' and pins' own) and the
/// `<particles><properties>` section — links by global mk and the three definitions used, with
/// the property file's values — element for element as in GenCase's reference file; and the
/// property file is copied beside it, as GenCase copies it.
#[test]
fn processed_file_carries_gencase_properties() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let (_, dir, _) = gencase_bowling(&shared, "properties");
    let particles = |path: &Path| {
        let doc = Document::parse(path, &std::fs::read(path).unwrap()).unwrap();
        let p = doc
            .root
            .child("execution")
            .unwrap()
            .child("particles")
            .unwrap();
        let blocks: Vec<Option<String>> = p
            .children
            .iter()
            .filter(|b| b.has_attr("begin"))
            .map(|b| b.attr("property").map(|a| a.value.clone()))
            .collect();
        (
            blocks,
            flatten(p.child("properties").expect("a <properties> section")),
        )
    };
    let ours = particles(&dir.join("CaseBowling.xml"));
    let theirs =
        particles(&shared.join("compat-corpus/reference-gencase-v5.0/CaseBowling/CaseBowling.xml"));
    assert_eq!(ours.0.len(), 72, "blocks");
    assert_eq!(ours.0, theirs.0, "block properties");
    assert_eq!(ours.1, theirs.1, "<properties>");
    assert!(dir.join("Floating_Materials.xml").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

/// One element of a flattened tree: its depth, name and attributes.
type FlatElement = (usize, String, Vec<(String, String)>);

/// An element and its descendants in document order.
fn flatten(e: &Element) -> Vec<FlatElement> {
    fn walk(e: &Element, depth: usize, out: &mut Vec<FlatElement>) {
        let attrs = e
            .attrs
            .iter()
            .map(|a| (a.name.clone(), a.value.clone()))
            .collect();
        out.push((depth, e.name.clone(), attrs));
        for c in &e.children {
            walk(c, depth + 1, out);
        }
    }
    let mut out = Vec::new();
    walk(e, 0, &mut out);
    out
}
