//! `drawbathymetry` ([`deltasph::gencase::draw::bathymetry`]): the resampled heights against
//! known beds, the expansions, ramps and final move, drawing and filling on the lattice, bad
//! points files, and the three corpus cases.

mod common;

use std::path::{Path, PathBuf};

use deltasph::case::commands::{
    BathyGrid, Bathymetry, Command, Expand, FileTransform, Periodic, Rect2, Side, ZPoints,
};
use deltasph::case::processed::BlockKind;
use deltasph::case::{self, LoadOptions};
use deltasph::gencase::draw::bathymetry::{self, BathyError, Grid};
use deltasph::gencase::{self, GenOptions, Generated};

/// Deterministic scattered points in `[0, w] × [0, h]` (a linear congruential generator).
fn scattered(n: usize, w: f64, h: f64) -> Vec<[f64; 2]> {
    let mut s: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n).map(|_| [next() * w, next() * h]).collect()
}

/// Writes the points `(x, y, f(x, y))` as an XYZ file in `dir`.
fn write_xyz(dir: &Path, name: &str, pts: &[[f64; 2]], f: impl Fn(f64, f64) -> f64) -> PathBuf {
    let text: String = pts
        .iter()
        .map(|p| format!("{}\t{}\t{}\n", p[0], p[1], f(p[0], p[1])))
        .collect();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A bathymetry of `file` on a grid of spacing `dp` over `domain`.
fn bathy(file: PathBuf, dp: f64, domain: Rect2) -> Bathymetry {
    Bathymetry {
        zpoints: Some(ZPoints {
            file,
            transforms: Vec::new(),
            selection: None,
        }),
        grid: Some(BathyGrid {
            dp: Some(dp),
            initdomain: Some(domain),
            ..BathyGrid::default()
        }),
        savepoints: false,
        savegrid: false,
    }
}

fn rect(point: [f64; 2], size: [f64; 2]) -> Rect2 {
    Rect2 { point, size }
}

/// The largest |grid height − f| over the grid's nodes.
fn max_error(g: &Grid, f: impl Fn(f64, f64) -> f64) -> f64 {
    let mut worst: f64 = 0.0;
    for (j, &y) in g.ys.iter().enumerate() {
        for (i, &x) in g.xs.iter().enumerate() {
            worst = worst.max((g.at(i, j) - f(x, y)).abs());
        }
    }
    worst
}

fn plane(x: f64, y: f64) -> f64 {
    5.0 + 0.3 * x - 0.2 * y
}

fn bump(x: f64, y: f64) -> f64 {
    (-((x - 5.0).powi(2) + (y - 5.0).powi(2)) / 4.0).exp()
}

#[test]
fn a_planar_bed_is_resampled_exactly() {
    let dir = common::run::temp_dir("bathy-plane");
    let file = write_xyz(&dir, "plane.xyz", &scattered(400, 10.0, 10.0), plane);
    let built = bathymetry::build(&bathy(file, 1.0, rect([1.0, 1.0], [8.0, 8.0]))).unwrap();
    assert_eq!(built.points.len(), 400);
    assert_eq!((built.grid.xs.len(), built.grid.ys.len()), (9, 9));
    let err = max_error(&built.grid, plane);
    assert!(err < 1e-9, "planar bed: max error {err}");
}

#[test]
fn a_smooth_bump_is_resampled_to_second_order() {
    let dir = common::run::temp_dir("bathy-bump");
    let file = write_xyz(&dir, "bump.xyz", &scattered(4000, 10.0, 10.0), bump);
    let built = bathymetry::build(&bathy(file, 0.5, rect([1.0, 1.0], [8.0, 8.0]))).unwrap();
    assert_eq!((built.grid.xs.len(), built.grid.ys.len()), (17, 17));
    // Mean point spacing 0.16: a local plane fit is off by about curvature × spacing² ≈ 0.01
    // (the nearest point alone would be off by slope × spacing ≈ 0.05).
    let err = max_error(&built.grid, bump);
    assert!(err < 0.02, "bump of height 1: max error {err}");
}

#[test]
fn transforms_and_selection_apply_before_the_grid() {
    let dir = common::run::temp_dir("bathy-transform");
    // The plane stored in "file units": x and y offset by 1000, z halved.
    let pts: Vec<[f64; 2]> = scattered(600, 10.0, 10.0)
        .into_iter()
        .map(|p| [p[0] + 1000.0, p[1] + 2000.0])
        .collect();
    let file = write_xyz(&dir, "t.xyz", &pts, |x, y| {
        0.5 * plane(x - 1000.0, y - 2000.0)
    });
    let mut b = bathy(file, 1.0, rect([2.0, 2.0], [4.0, 4.0]));
    let zp = b.zpoints.as_mut().unwrap();
    zp.transforms = vec![
        FileTransform::Move([-1000.0, -2000.0, 0.0]),
        FileTransform::Rotate([0.0, 0.0, 0.0]),
        FileTransform::Scale([1.0, 1.0, 2.0]),
    ];
    zp.selection = Some(rect([1.0, 1.0], [6.0, 6.0]));
    let built = bathymetry::build(&b).unwrap();
    assert!(built.points.len() < 600 && built.points.len() > 100);
    assert!(built
        .points
        .iter()
        .all(|p| (1.0..=7.0).contains(&p[0]) && (1.0..=7.0).contains(&p[1])));
    let err = max_error(&built.grid, plane);
    assert!(err < 1e-9, "max error {err}");

    // A rotation of 90° about z turns (x, y) into (−y, x).
    let zp = b.zpoints.as_mut().unwrap();
    zp.transforms.push(FileTransform::Rotate([0.0, 0.0, 90.0]));
    zp.selection = None;
    let built = bathymetry::build(&b).unwrap();
    // Scale, then rotate, then move: a file point (x, y) lands at (−y − 1000, x − 2000).
    for (p, q) in built.points.iter().zip(&pts) {
        assert!((p[0] - (-q[1] - 1000.0)).abs() < 1e-6, "{p:?} from {q:?}");
        assert!((p[1] - (q[0] - 2000.0)).abs() < 1e-6, "{p:?} from {q:?}");
    }
}

/// A flat bed at z = 0 over `[0, 4] × [0, 2]` on a grid of spacing 1.
fn flat_bed(tag: &str) -> Bathymetry {
    let dir = common::run::temp_dir(tag);
    let file = write_xyz(&dir, "flat.xyz", &scattered(200, 4.0, 2.0), |_, _| 0.0);
    bathy(file, 1.0, rect([0.0, 0.0], [4.0, 2.0]))
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
}

#[test]
fn expands_add_ramped_bands_and_finalmove_translates() {
    let mut b = flat_bed("bathy-expand");
    let g = b.grid.as_mut().unwrap();
    let side = |side, size, z, size2, z2| Expand {
        side,
        size,
        z,
        size2,
        z2,
    };
    g.expands = vec![
        side(Side::XMin, 2.0, Some(1.0), Some(1.0), None),
        side(Side::XMax, 1.5, Some(-3.0), None, None),
        side(Side::YMax, 1.0, None, Some(2.0), Some(4.0)),
    ];
    g.finalmove = Some([10.0, 20.0, 30.0]);
    let grid = bathymetry::build(&b).unwrap().grid;
    // xmin: two intervals to z = 1, then one flat; xmax: 1.5 in two intervals of 0.75.
    let xs = [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0, 4.0, 4.75, 5.5].map(|x| x + 10.0);
    assert!(close(&grid.xs, &xs), "{:?}", grid.xs);
    // ymax: one flat interval, then two intervals to z = 4.
    let ys = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0].map(|y| y + 20.0);
    assert!(close(&grid.ys, &ys), "{:?}", grid.ys);
    let row0: Vec<f64> = (0..xs.len()).map(|i| grid.at(i, 0) - 30.0).collect();
    assert!(
        close(&row0, &[1.0, 1.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, -1.5, -3.0]),
        "{row0:?}"
    );
    // The y band spans the x-extended grid and starts from each column's edge height.
    let col_last: Vec<f64> = (0..ys.len()).map(|j| grid.at(9, j) - 30.0).collect();
    assert!(
        close(&col_last, &[-3.0, -3.0, -3.0, -3.0, 0.5, 4.0]),
        "{col_last:?}"
    );
    let col_mid: Vec<f64> = (0..ys.len()).map(|j| grid.at(4, j) - 30.0).collect();
    assert!(
        close(&col_mid, &[0.0, 0.0, 0.0, 0.0, 2.0, 4.0]),
        "{col_mid:?}"
    );
}

#[test]
fn a_periodic_ramp_makes_both_ends_equal() {
    let dir = common::run::temp_dir("bathy-periodic");
    // Points over [−1, 3] × [−1, 11], so that the grid's ends lie inside the data.
    let pts: Vec<[f64; 2]> = scattered(1200, 4.0, 12.0)
        .into_iter()
        .map(|p| [p[0] - 1.0, p[1] - 1.0])
        .collect();
    let file = write_xyz(&dir, "ramp.xyz", &pts, |_, y| y);
    let mut b = bathy(file, 1.0, rect([0.0, 0.0], [2.0, 10.0]));
    b.grid.as_mut().unwrap().periodicy = Some(Periodic {
        rampwidth: 2.0,
        flatwidth: Some(1.0),
    });
    let grid = bathymetry::build(&b).unwrap().grid;
    let col: Vec<f64> = (0..grid.ys.len()).map(|j| grid.at(1, j)).collect();
    // Mean of the ends 5; flat within 1 of either end, then halfway at 2, unchanged from 3.
    let want = [5.0, 5.0, 3.5, 3.0, 4.0, 5.0, 6.0, 7.0, 6.5, 5.0, 5.0];
    assert!(close(&col, &want), "{col:?}");
}

#[test]
fn bad_points_files_are_clear_errors() {
    let dir = common::run::temp_dir("bathy-errors");
    let err = |b: &Bathymetry| match bathymetry::build(b) {
        Err(BathyError::Invalid(m)) => m,
        other => panic!("expected an input error, got {other:?}"),
    };
    let missing = bathy(dir.join("none.xyz"), 1.0, rect([0.0, 0.0], [1.0, 1.0]));
    assert!(err(&missing).contains("none.xyz"));

    let bad = dir.join("bad.xyz");
    std::fs::write(&bad, "# header\n0 0 1\n1 0 1 7\n").unwrap();
    let m = err(&bathy(bad.clone(), 1.0, rect([0.0, 0.0], [1.0, 1.0])));
    assert!(m.contains("bad.xyz:3:"), "{m}");
    std::fs::write(&bad, "0 0 1\n1 x 1\n").unwrap();
    let m = err(&bathy(bad, 1.0, rect([0.0, 0.0], [1.0, 1.0])));
    assert!(m.contains("bad.xyz:2:"), "{m}");

    let mut b = flat_bed("bathy-errors-sel");
    b.zpoints.as_mut().unwrap().selection = Some(rect([50.0, 50.0], [1.0, 1.0]));
    assert!(err(&b).contains("no point left inside <selection>"));

    let mut b = flat_bed("bathy-errors-dp");
    b.grid.as_mut().unwrap().dp = None;
    assert!(err(&b).contains("<grid dp>"));
}

/// Loads and generates the case file `def`.
fn generate(def: &Path) -> (deltasph::case::Case, Generated) {
    let loaded = case::load(def, &LoadOptions::default());
    assert!(!loaded.diags.has_errors(), "{:?}", loaded.diags.items());
    let c = loaded.case.unwrap();
    let g = gencase::generate(&c, &GenOptions::default()).unwrap();
    (c, g)
}

/// The final grid of the case's first `drawbathymetry`.
fn case_grid(c: &deltasph::case::Case) -> Grid {
    let b = c
        .program
        .iter()
        .find_map(|a| match &a.command {
            Command::DrawBathymetry(b) => Some(b),
            _ => None,
        })
        .expect("a drawbathymetry");
    bathymetry::build(b).unwrap().grid
}

/// The height of the triangulated grid at `(x, y)` (cells split along `(i, j)–(i+1, j+1)`), or
/// `None` outside it.
fn surface_z(g: &Grid, x: f64, y: f64) -> Option<f64> {
    let cell = |v: &[f64], t: f64| {
        (t >= v[0] && t <= v[v.len() - 1]).then(|| v.windows(2).position(|w| t <= w[1]).unwrap())
    };
    let (i, j) = (cell(&g.xs, x)?, cell(&g.ys, y)?);
    let u = (x - g.xs[i]) / (g.xs[i + 1] - g.xs[i]);
    let v = (y - g.ys[j]) / (g.ys[j + 1] - g.ys[j]);
    let (z00, z10) = (g.at(i, j), g.at(i + 1, j));
    let (z01, z11) = (g.at(i, j + 1), g.at(i + 1, j + 1));
    Some(if u >= v {
        z00 + u * (z10 - z00) + v * (z11 - z10)
    } else {
        z00 + u * (z11 - z01) + v * (z01 - z00)
    })
}

/// The signed heights above the bed of the particles of `kind` (and `mk_local`, when given)
/// that lie over the grid.
fn heights(g: &Generated, grid: &Grid, kind: BlockKind, mk: Option<u32>) -> Vec<f64> {
    g.particles
        .iter()
        .filter(|p| p.kind == kind && mk.is_none_or(|m| p.mk_local == m))
        .filter_map(|p| surface_z(grid, p.pos[0], p.pos[1]).map(|z| p.pos[2] - z))
        .collect()
}

fn range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

/// The commands after a bed is drawn: two layers added under it (`redrawnear` straight down)
/// and the 6 × 2 m tank filled with water from a seed at height `seed_z`.
fn thicken_and_fill(seed_z: f64) -> String {
    format!(
        r#"
        <redrawnear targettp="void" bordertp="bound" times="2">
            <dirfilter>bottom</dirfilter>
        </redrawnear>
        <setmkfluid mk="0" />
        <fillbox x="1" y="1.1" z="{seed_z}">
            <modefill>void</modefill>
            <point x="0" y="0" z="-1" />
            <size x="6" y="2" z="2" />
        </fillbox>"#
    )
}

/// A synthetic sloping bed in a 3D tank (or its 2D section), thickened downwards by
/// `redrawnear <dirfilter>bottom` and filled with water above.
fn synthetic_case(dir: &Path, two_d: bool) -> PathBuf {
    let pts = scattered(3000, 6.0, 2.0);
    write_xyz(dir, "bed.xyz", &pts, |x, y| {
        0.2 + 0.1 * x + 0.05 * (3.0 * y).sin()
    });
    let commands = r#"
        <setdrawmode mode="full" />
        <setmkbound mk="0" />
        <drawbathymetry>
            <zpoints file="bed.xyz" />
            <grid dp="0.25">
                <initdomain><point x="0" y="0" /><size x="6" y="2" /></initdomain>
            </grid>
            <savepoints value="true" />
            <savegrid value="true" />
        </drawbathymetry>
"#
    .to_string()
        + &thicken_and_fill(0.8);
    let mut xml = common::case_2d_xml([0.0, -0.5], [6.0, 1.0], 0.05, &commands, "");
    if two_d {
        xml = xml.replace("<pointmin x=\"0\" y=\"0\"", "<pointmin x=\"0\" y=\"1.1\"");
        xml = xml.replace("<pointmax x=\"6\" y=\"0\"", "<pointmax x=\"6\" y=\"1.1\"");
    } else {
        xml = xml.replace("<pointmax x=\"6\" y=\"0\"", "<pointmax x=\"6\" y=\"2\"");
    }
    let def = dir.join(if two_d {
        "Bed2D_Def.xml"
    } else {
        "Bed3D_Def.xml"
    });
    std::fs::write(&def, xml).unwrap();
    def
}

/// The steepest slopes of the grid along x and along y.
fn slopes(g: &Grid) -> (f64, f64) {
    let (mut sx, mut sy): (f64, f64) = (0.0, 0.0);
    for j in 0..g.ys.len() {
        for i in 0..g.xs.len() {
            if i + 1 < g.xs.len() {
                sx = sx.max((g.at(i + 1, j) - g.at(i, j)).abs() / (g.xs[i + 1] - g.xs[i]));
            }
            if j + 1 < g.ys.len() {
                sy = sy.max((g.at(i, j + 1) - g.at(i, j)).abs() / (g.ys[j + 1] - g.ys[j]));
            }
        }
    }
    (sx, sy)
}

/// Checks the particles against the bed, with the tolerances of the mesh rule: the vertices
/// snap to nodes, which moves the drawn surface vertically by up to `e = ½(1 + sx + sy)` dp, and
/// the surface band reaches 0.6 dp from it (`0.6·√(1 + sx² + sy²)` dp vertically). So the
/// boundary lies within `e + band` above the surface and `e + band + layers·(1 + sx + sy)` under
/// it (a `dirfilter bottom` pass goes one node straight down; the undirected `redrawnear` of
/// the walls case may also step across a slope), and the fluid, outside the band, lies higher
/// than `0.6 − e` dp above the surface: none under the bed.
fn check_bed(g: &Generated, grid: &Grid, dp: f64, layers: f64) -> (usize, usize) {
    let (sx, sy) = slopes(grid);
    let e = 0.5 * (1.0 + sx + sy);
    let band = 0.6 * (1.0 + sx * sx + sy * sy).sqrt();
    let bound = heights(g, grid, BlockKind::Fixed, Some(0));
    let fluid = heights(g, grid, BlockKind::Fluid, None);
    let (blo, bhi) = range(&bound);
    let eps = 1e-6;
    assert!(
        bhi <= (e + band) * dp + eps,
        "boundary {bhi} above the surface"
    );
    let deepest = (e + band + layers * (1.0 + sx + sy)) * dp;
    assert!(
        blo >= -deepest - eps,
        "boundary {blo} under the thickened bed"
    );
    let (flo, _) = range(&fluid);
    assert!(flo > (0.6 - e) * dp - eps, "fluid {flo} under the surface");
    (bound.len(), fluid.len())
}

#[test]
fn a_bed_is_drawn_thickened_and_filled_in_3d_and_2d() {
    let dir = common::run::temp_dir("bathy-draw");
    let dp = 0.05;
    let def3 = synthetic_case(&dir, false);
    let (c3, g3) = generate(&def3);
    let grid = case_grid(&c3);
    let (b3, f3) = check_bed(&g3, &grid, dp, 2.0);
    // The bed is a 6 × 2 m sheet, three nodes thick (surface + 2 layers): about 3·(6/dp)·(2/dp).
    let sheet = (6.0 / dp + 1.0) * (2.0 / dp + 1.0);
    assert!(
        (b3 as f64) > 2.5 * sheet && (b3 as f64) < 4.0 * sheet,
        "{b3} boundary nodes for a sheet of {sheet}"
    );
    assert!(f3 > 0);
    let names: Vec<String> = g3.debug_files.iter().map(|f| f.name.clone()).collect();
    assert_eq!(names, ["Bathymetry1_Points", "Bathymetry1_Grid"]);

    let def2 = synthetic_case(&dir, true);
    let (c2, g2) = generate(&def2);
    assert!(c2.is_2d());
    let (b2, f2) = check_bed(&g2, &case_grid(&c2), dp, 2.0);
    let line = 6.0 / dp + 1.0;
    assert!(
        (b2 as f64) > 2.5 * line && (b2 as f64) < 4.0 * line,
        "{b2} boundary nodes for a section of {line}"
    );
    // The 2D section holds about one lattice row of the 3D fluid: the fill box spans y 0..2,
    // whose 2/dp − 1 inner rows are filled.
    let rows = 2.0 / dp - 1.0;
    let ratio = f3 as f64 / f2 as f64;
    assert!(
        (ratio - rows).abs() < 0.1 * rows,
        "3D/2D fluid {ratio} for {rows} rows"
    );
}

/// The corpus case `name` (under `compat-corpus/dualsphysics`), generated at `dp`.
fn corpus_case(shared: &Path, name: &str, dp: f64) -> (deltasph::case::Case, Generated) {
    let def = shared
        .join("compat-corpus/dualsphysics")
        .join(name)
        .join(format!("{name}_Def.xml"));
    let opts = LoadOptions {
        dp: Some(dp),
        ..LoadOptions::default()
    };
    let loaded = case::load(&def, &opts);
    assert!(!loaded.diags.has_errors(), "{:?}", loaded.diags.items());
    let c = loaded.case.unwrap();
    let g = gencase::generate(&c, &GenOptions::default()).unwrap();
    (c, g)
}

fn count(g: &Generated, kind: BlockKind, mk: u32) -> usize {
    g.particles
        .iter()
        .filter(|p| p.kind == kind && p.mk_local == mk)
        .count()
}

/// The three corpus cases (GenCase v5.0 rejects them: no reference counts), the 2D one at its
/// own dp and the 3D ones at twice theirs (8× fewer particles): only the bed, the piston and
/// the water, the bed under the water and at most three layers thick.
#[test]
fn the_corpus_bathymetry_cases_generate_with_the_bed_under_the_water() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    for (name, dp) in [
        ("CaseBathymetry2D", 0.2),
        ("CaseBathymetryOpen", 0.4),
        ("CaseBathymetryWalls", 0.4),
    ] {
        let (c, g) = corpus_case(&shared, name, dp);
        let grid = case_grid(&c);
        let bed = count(&g, BlockKind::Fixed, 0);
        let piston = count(&g, BlockKind::Moving, 10);
        let fluid = count(&g, BlockKind::Fluid, 0);
        // The bed thickened three layers down (by redrawnear, or by the mk 1 layer of the walls
        // case), the water above it only.
        check_bed(&g, &grid, dp, 3.0);
        assert!(
            bed > 0 && piston > 0 && fluid > bed,
            "{name}: {bed} {piston} {fluid}"
        );
        assert_eq!(
            g.particles.len(),
            bed + piston + fluid,
            "{name}: other blocks"
        );
    }
}

/// `<grid file>`: the nodes of a 5 × 3 grid listed in any order (XYZ text) are the grid, heights
/// exact; a node missing, a node twice, or `<zpoints>` beside it are errors naming the problem.
#[test]
fn a_grid_file_is_the_grid_itself() {
    let dir = common::run::temp_dir("bathy-gridfile");
    let height = |x: f64, y: f64| 0.1 * x * x - 0.3 * y;
    let mut nodes: Vec<[f64; 2]> = Vec::new();
    for j in 0..3 {
        for i in 0..5 {
            nodes.push([0.5 * i as f64, 0.25 * j as f64]);
        }
    }
    nodes.reverse();
    nodes.swap(2, 9);
    let file = write_xyz(&dir, "grid.xyz", &nodes, height);
    let mut b = Bathymetry {
        grid: Some(BathyGrid {
            file: Some(file.clone()),
            ..Default::default()
        }),
        ..Default::default()
    };
    let grid = bathymetry::build(&b).unwrap().grid;
    assert!(close(&grid.xs, &[0.0, 0.5, 1.0, 1.5, 2.0]), "{:?}", grid.xs);
    assert!(close(&grid.ys, &[0.0, 0.25, 0.5]), "{:?}", grid.ys);
    for (j, &y) in grid.ys.iter().enumerate() {
        for (i, &x) in grid.xs.iter().enumerate() {
            assert!((grid.z[j * 5 + i] - height(x, y)).abs() < 1e-12);
        }
    }
    let invalid = |b: &Bathymetry| match bathymetry::build(b) {
        Err(BathyError::Invalid(m)) => m,
        other => panic!("expected an error, got {other:?}"),
    };
    let file = write_xyz(&dir, "gap.xyz", &nodes[1..], height);
    b.grid.as_mut().unwrap().file = Some(file);
    assert!(invalid(&b).contains("do not form a regular grid"));
    let mut twice = nodes.clone();
    twice[0] = twice[1];
    let file = write_xyz(&dir, "twice.xyz", &twice, height);
    b.grid.as_mut().unwrap().file = Some(file);
    let m = invalid(&b);
    assert!(m.contains("twice.xyz") && m.contains("given twice"), "{m}");
    b.zpoints = flat_bed("bathy-gridfile-zp").zpoints;
    assert!(invalid(&b).contains("takes no <zpoints>"));
}

/// A negative expand size crops: `<xmax size="-1.2"/>` on the 0 … 4 grid of dp 1 removes the
/// lines x = 4 and x = 3 (closer than 1.2 to the edge), `<ymin size="-1">` the line y = 0 (the
/// line y = 1, exactly 1 from the edge, stays); a crop that leaves one line, or one with a z,
/// is an error.
#[test]
fn negative_expands_crop_the_grid() {
    let crop = |side, size, z| Expand {
        side,
        size,
        z,
        size2: None,
        z2: None,
    };
    let mut b = flat_bed("bathy-crop");
    b.grid.as_mut().unwrap().expands =
        vec![crop(Side::XMax, -1.2, None), crop(Side::YMin, -1.0, None)];
    let grid = bathymetry::build(&b).unwrap().grid;
    assert!(close(&grid.xs, &[0.0, 1.0, 2.0]), "{:?}", grid.xs);
    assert!(close(&grid.ys, &[1.0, 2.0]), "{:?}", grid.ys);
    assert_eq!(grid.z.len(), 3 * 2);
    let invalid = |b: &Bathymetry| match bathymetry::build(b) {
        Err(BathyError::Invalid(m)) => m,
        other => panic!("expected an error, got {other:?}"),
    };
    b.grid.as_mut().unwrap().expands = vec![crop(Side::XMin, -3.5, None)];
    assert!(invalid(&b).contains("fewer than two"));
    b.grid.as_mut().unwrap().expands = vec![crop(Side::YMax, -1.0, Some(2.0))];
    assert!(invalid(&b).contains("takes no z"));
}

/// A `<zpoints file>` in legacy VTK: the points of a bumpy survey saved as VTK (by
/// `savepoints`' writer) give the same grid as the XYZ text they came from; a broken VTK file is
/// an error naming it.
#[test]
fn vtk_points_files_read_like_xyz() {
    let dir = common::run::temp_dir("bathy-vtk");
    let bump = |x: f64, y: f64| 0.3 * (-(x - 2.0).powi(2) - (y - 1.0).powi(2)).exp();
    let file = write_xyz(&dir, "bump.xyz", &scattered(300, 4.0, 2.0), bump);
    let from_xyz = bathy(file, 0.5, rect([0.0, 0.0], [4.0, 2.0]));
    let built = bathymetry::build(&from_xyz).unwrap();
    let vtk = dir.join("bump.vtk");
    let mut raw = from_xyz.clone();
    raw.zpoints.as_mut().unwrap().selection = None;
    std::fs::write(
        &vtk,
        bathymetry::points_vtk(&bathymetry::build(&raw).unwrap().points),
    )
    .unwrap();
    let mut from_vtk = from_xyz.clone();
    from_vtk.zpoints.as_mut().unwrap().file = vtk.clone();
    let again = bathymetry::build(&from_vtk).unwrap();
    assert!(close(&again.grid.xs, &built.grid.xs) && close(&again.grid.ys, &built.grid.ys));
    assert!(
        again
            .grid
            .z
            .iter()
            .zip(&built.grid.z)
            .all(|(a, b)| (a - b).abs() < 1e-12),
        "the VTK points give another bed"
    );
    std::fs::write(
        &vtk,
        "# vtk DataFile Version 3.0\nsurvey\nASCII\nDATASET POLYDATA\nPOINTS 2 float\n0 0 0\n1 1\n",
    )
    .unwrap();
    match bathymetry::build(&from_vtk) {
        Err(BathyError::Invalid(m)) => assert!(m.contains("bump.vtk"), "{m}"),
        other => panic!("expected a read error, got {other:?}"),
    }
}

#[test]
fn debug_files_hold_the_points_and_the_grid_cells() {
    let b = flat_bed("bathy-debug");
    let built = bathymetry::build(&b).unwrap();
    let points = String::from_utf8(bathymetry::points_vtk(&built.points)).unwrap();
    assert!(points.contains("POINTS 200 double") && points.contains("VERTICES 200 400"));
    let grid = String::from_utf8(built.grid.vtk()).unwrap();
    // 5 × 3 nodes, 4 × 2 quads.
    assert!(
        grid.contains("POINTS 15 double") && grid.contains("POLYGONS 8 40"),
        "{grid}"
    );
}

/// `<drawfilecsv mode="bathymetry">`: a table of heights (DualSPHysics' CSV layout), moved up
/// by `<drawmove>`, drawn, thickened and filled like a bathymetry: the bed lies on the table's
/// triangulated surface and the water above it.
#[test]
fn a_csv_height_table_is_drawn_as_a_bed() {
    let dir = common::run::temp_dir("bathy-csv");
    let (xs, ys) = ([0.0, 1.5, 3.0, 4.5, 6.0], [0.0, 1.0, 2.0]);
    let bed = |x: f64, y: f64| 0.2 + 0.08 * x + 0.05 * y;
    let mut csv = String::from("# heights\nY \\ X => Z");
    for x in xs {
        csv += &format!(";{x}");
    }
    for y in ys {
        csv += &format!("\n{y}");
        for x in xs {
            csv += &format!(";{}", bed(x, y));
        }
    }
    std::fs::write(dir.join("bed.csv"), csv + "\n").unwrap();
    let commands = r#"
        <setdrawmode mode="full" />
        <setmkbound mk="0" />
        <drawfilecsv file="bed.csv" mode="bathymetry">
            <drawmove x="0" y="0" z="0.1" />
        </drawfilecsv>
"#
    .to_string()
        + &thicken_and_fill(0.9);
    let xml = common::case_2d_xml([0.0, -0.5], [6.0, 1.0], 0.05, &commands, "")
        .replace("<pointmax x=\"6\" y=\"0\"", "<pointmax x=\"6\" y=\"2\"");
    let def = dir.join("BedCsv_Def.xml");
    std::fs::write(&def, xml).unwrap();
    let (_, g) = generate(&def);
    let grid = Grid {
        xs: xs.to_vec(),
        ys: ys.to_vec(),
        z: ys
            .iter()
            .flat_map(|&y| xs.iter().map(move |&x| bed(x, y) + 0.1))
            .collect(),
    };
    let (b, f) = check_bed(&g, &grid, 0.05, 2.0);
    let sheet = (6.0 / 0.05 + 1.0) * (2.0 / 0.05 + 1.0);
    assert!(
        (b as f64) > 2.5 * sheet && (b as f64) < 4.0 * sheet && f > 0,
        "{b} boundary nodes for a sheet of {sheet}, {f} fluid"
    );
}
