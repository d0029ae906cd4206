//! RedrawComplex and RedrawComplexPeriodic (GenCase4 v4.0 cases of the corpus): `redraw`,
//! `redrawbox`, `redrawnear` and `redrawnearbox` on 2D letters.
//!
//! RedrawComplex's folder holds GenCase's `cellsout` file of every stage of its program
//! (`RedrawComplex_test_NN_MkCells.vtk`: rectangles of cells, one per run of nodes of one Mk).
//! Each stage of our program, run up to that `cellsout`, must paint exactly the nodes those
//! rectangles cover with the same type and mk; and both cases' per-mk counts must be those of
//! their processed `<particles>`.

mod common;

use std::path::Path;

use deltasph::case::commands::{Command, NodeType};
use deltasph::case::processed::BlockKind;
use deltasph::case::{self, LoadOptions};
use deltasph::gencase::lattice::Lattice;
use deltasph::gencase::{self, draw, GenOptions};

/// The Mk GenCase4 gives the first boundary mk of these cases (`mkboundfirst`); fluids start at
/// 1 (`mkfluidfirst`).
const MK_BOUND_FIRST: i32 = 9;

/// A big-endian reader over a legacy binary VTK file.
struct Vtk<'a>(&'a [u8]);

impl Vtk<'_> {
    /// The bytes after the header line starting with `key`, and the line's numbers.
    fn section(&self, key: &str) -> (&[u8], Vec<usize>) {
        let at = self
            .0
            .windows(key.len())
            .position(|w| w == key.as_bytes())
            .unwrap_or_else(|| panic!("no {key}"));
        let end = at + self.0[at..].iter().position(|&b| b == b'\n').unwrap();
        let line = std::str::from_utf8(&self.0[at..end]).unwrap();
        let nums = line
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        (&self.0[end + 1..], nums)
    }
}

fn be_i32(b: &[u8], i: usize) -> i32 {
    i32::from_be_bytes(b[4 * i..4 * i + 4].try_into().unwrap())
}

fn be_f32(b: &[u8], i: usize) -> f32 {
    f32::from_be_bytes(b[4 * i..4 * i + 4].try_into().unwrap())
}

/// The (type, mk) GenCase gives each node of `lat` in a `MkCells` file (void where no
/// rectangle covers it).
fn cells(path: &Path, lat: &Lattice) -> Vec<(NodeType, u16)> {
    let bytes = std::fs::read(path).unwrap();
    let v = Vtk(&bytes);
    let (pts, n) = v.section("POINTS ");
    let points: Vec<[f32; 3]> = (0..n[0])
        .map(|i| std::array::from_fn(|a| be_f32(pts, 3 * i + a)))
        .collect();
    let (polys, n) = v.section("POLYGONS ");
    let (npoly, size) = (n[0], n[1]);
    let (mks, _) = v.section("LOOKUP_TABLE default");
    let mut out = vec![(NodeType::Void, 0); lat.len()];
    let mut covered = vec![false; lat.len()];
    let mut at = 0;
    for p in 0..npoly {
        let k = be_i32(polys, at) as usize;
        let corners: Vec<[f32; 3]> = (0..k)
            .map(|c| points[be_i32(polys, at + 1 + c) as usize])
            .collect();
        at += k + 1;
        let lo: [f64; 3] =
            std::array::from_fn(|a| corners.iter().map(|c| c[a]).fold(f32::MAX, f32::min).into());
        let hi: [f64; 3] =
            std::array::from_fn(|a| corners.iter().map(|c| c[a]).fold(f32::MIN, f32::max).into());
        let mk = be_i32(mks, p);
        let paint = if mk >= MK_BOUND_FIRST {
            (NodeType::Bound, (mk - MK_BOUND_FIRST) as u16)
        } else {
            (NodeType::Fluid, (mk - 1) as u16)
        };
        for (idx, slot) in out.iter_mut().enumerate() {
            let x = lat.position(lat.node(idx));
            // Cells are centred on the nodes; the plane's y is the rectangles' own.
            if [0, 2].iter().all(|&a| x[a] > lo[a] && x[a] < hi[a]) {
                assert!(!covered[idx], "{}: node {idx} in two cells", path.display());
                covered[idx] = true;
                *slot = paint;
            }
        }
    }
    assert_eq!(at, size, "{}: polygon list size", path.display());
    out
}

/// The case `name` of the corpus, or `None` without the shared folder.
fn load(name: &str) -> Option<case::Case> {
    let shared = common::shared_dir()?;
    let xml = shared.join(format!("compat-corpus/dualsphysics/{name}/{name}.xml"));
    Some(case::load(&xml, &LoadOptions::default()).case.unwrap())
}

/// The (type, mk) of every node after running `program`.
fn run(c: &case::Case, program: &[deltasph::case::commands::CommandAt]) -> Lattice {
    let mut lat = Lattice::new(&c.definition, 1 << 30).unwrap();
    draw::run(&mut lat, program).unwrap();
    lat
}

#[test]
fn every_stage_of_redraw_complex_matches_gencase_cellsout_files() {
    let Some(c) = load("RedrawComplex") else {
        return;
    };
    let shared = common::shared_dir().unwrap();
    let dir = shared.join("compat-corpus/dualsphysics/RedrawComplex");
    let stages: Vec<(usize, String)> = c
        .program
        .iter()
        .enumerate()
        .filter_map(|(i, at)| match &at.command {
            Command::CellsOut { file, .. } => Some((i, file.clone())),
            _ => None,
        })
        .collect();
    assert_eq!(stages.len(), 15, "the case's cellsout stages");
    let mut compared = 0;
    for (i, file) in &stages {
        let lat = run(&c, &c.program[..=*i]);
        let want = cells(&dir.join(format!("RedrawComplex_{file}_MkCells.vtk")), &lat);
        let got: Vec<(NodeType, u16)> = lat.nodes().collect();
        let wrong: Vec<_> = (0..lat.len())
            .filter(|&k| got[k] != want[k])
            .map(|k| (lat.node(k), got[k], want[k]))
            .take(5)
            .collect();
        assert!(
            wrong.is_empty(),
            "{file}: (node, ours, GenCase's) {wrong:?}"
        );
        compared += 1;
    }
    assert_eq!(compared, 15);
}

/// Our `cellsout` files of RedrawComplex hold GenCase's rectangles: as many per stage as its
/// `RedrawComplex_<file>_MkCells.vtk` (GenCase4 merges runs of cells as GenCase v5 does).
#[test]
fn cellsout_files_hold_gencase_rectangle_counts() {
    let Some(c) = load("RedrawComplex") else {
        return;
    };
    let dir = common::shared_dir()
        .unwrap()
        .join("compat-corpus/dualsphysics/RedrawComplex");
    let mut lat = Lattice::new(&c.definition, 1 << 30).unwrap();
    let out = draw::run(&mut lat, &c.program).unwrap();
    let stages: Vec<_> = out
        .cells_files
        .iter()
        .filter(|f| f.name != "MkCells")
        .collect();
    assert_eq!(stages.len(), 15, "the case's cellsout stages");
    for f in stages {
        let bytes = std::fs::read(dir.join(format!("RedrawComplex_{}.vtk", f.name))).unwrap();
        let (_, n) = Vtk(&bytes).section("POLYGONS ");
        let ours = f.rects.len();
        assert_eq!(ours, n[0], "{}: rectangles", f.name);
    }
}

/// The last command, `redrawnearbox`, repaints (as void) only boundary nodes of mk 0 next to
/// void nodes, all inside its box.
#[test]
fn redraw_complex_redrawnearbox_repaints_boundary_nodes_inside_its_box() {
    let Some(c) = load("RedrawComplex") else {
        return;
    };
    let last = c.program.len() - 1;
    let k = (0..c.program.len())
        .rev()
        .find(|&i| matches!(c.program[i].command, Command::RedrawNearBox { .. }))
        .unwrap();
    let Command::RedrawNearBox { geom, .. } = &c.program[k].command else {
        unreachable!()
    };
    let before = run(&c, &c.program[..k]);
    let after = run(&c, &c.program[..=last]);
    let mut changed = 0;
    for idx in 0..before.len() {
        let (b, a) = (
            (before.node_type(idx), before.mk(idx)),
            (after.node_type(idx), after.mk(idx)),
        );
        if a != b {
            changed += 1;
            assert_eq!((b, a.0), ((NodeType::Bound, 0), NodeType::Void));
            let x = before.position(before.node(idx));
            let inside =
                (0..3).all(|a| x[a] >= geom.point[a] && x[a] <= geom.point[a] + geom.size[a]);
            assert!(inside, "node {x:?} redrawn outside the box");
        }
    }
    assert!(changed > 100, "only {changed} nodes redrawn");
}

/// Per-mk blocks as (kind, mk, count).
type Blocks = Vec<(BlockKind, u32, u32)>;

/// The blocks of `c` generated here and those of its processed `<particles>`.
fn blocks(c: &case::Case) -> (Blocks, Blocks) {
    let want = c.processed.as_ref().unwrap().blocks.iter();
    let g = gencase::generate(c, &GenOptions::default()).expect("the case generates");
    let got = g.blocks.iter().map(|b| (b.kind, b.mk, b.count)).collect();
    (got, want.map(|b| (b.kind, b.mk, b.count)).collect())
}

#[test]
fn redraw_complex_generates_with_gencase_counts() {
    let Some(c) = load("RedrawComplex") else {
        return;
    };
    let (got, want) = blocks(&c);
    assert_eq!(got, want, "RedrawComplex: per-mk counts against GenCase");
}

/// RedrawComplexPeriodic is RedrawComplex on a lattice 5 columns narrower whose program goes on
/// renaming every mk (`redraw mkfluid="5"` as mkfluid 7, …, `redraw mkbound="0"` as mkfluid 1)
/// and turning the void next to the fluid into mkfluid 0 (`redrawnear times="2"`). Its
/// processed `<particles>` still list a boundary block and mkfluid 0..5 only, so they come
/// from an earlier version of its definition and are not compared. What is checked: every
/// node ends fluid, and the renamed letters keep RedrawComplex's GenCase counts (the narrower
/// lattice only cuts the boundary background).
#[test]
fn redraw_complex_periodic_renames_every_letter_and_fills_the_lattice() {
    let (Some(c), Some(plain)) = (load("RedrawComplexPeriodic"), load("RedrawComplex")) else {
        return;
    };
    let (got, _) = blocks(&c);
    let (_, gencase) = blocks(&plain);
    let nodes: u64 = gencase::lattice::node_counts(&c.definition)
        .iter()
        .product();
    assert!(got.iter().all(|b| b.0 == BlockKind::Fluid), "{got:?}");
    assert_eq!(got.iter().map(|b| u64::from(b.2)).sum::<u64>(), nodes);
    for &(kind, mk, count) in &gencase {
        if kind == BlockKind::Fluid {
            let renamed = got.iter().find(|b| b.1 == mk + 2).map(|b| b.2);
            assert_eq!(renamed, Some(count), "mkfluid {mk} renamed as {}", mk + 2);
        }
    }
}
