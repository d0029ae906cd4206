//! `drawellipsoid`, draw mode `wire`, `redrawbox` and `redrawnearbox`, checked against node
//! sets computed here independently of the drawing code.

use super::tests::{bx, count, lattice, prog, SOLID};
use super::*;
use crate::case::commands::{BoxFill, Faces, MkOverride, PolySelect, RedrawNear};

/// The nodes of type `t` (any mk), as node indices.
fn nodes_of(l: &Lattice, t: NodeType) -> Vec<[usize; 3]> {
    (0..l.len())
        .filter(|&i| l.node_type(i) == t)
        .map(|i| l.node(i))
        .collect()
}

/// The semi-axes, in dp, of the test ellipsoid centred on node (15, 15, 15).
const SEMI: Xyz = [12.3, 8.6, 6.2];

/// `drawellipsoid radius="0.1"` at (1.5, 1.5, 1.5) with second point `SEMI` (semi-axes `SEMI`
/// dp at dp 0.1), on nodes 0..=29 per axis.
fn ellipsoid_lattice(mode: DrawMode, pre: Vec<Command>, centre: Xyz) -> Lattice {
    let mut l = lattice([0.0; 3], [3.05; 3], 0.1);
    let mut cmds = vec![Command::SetDrawMode(mode), Command::SetMkBound(1)];
    cmds.extend(pre);
    cmds.push(Command::DrawEllipsoid {
        radius: 0.1,
        points: vec![centre, SEMI],
    });
    run(&mut l, &prog(cmds)).unwrap();
    l
}

fn ellipsoid_nodes(mode: DrawMode) -> Vec<[usize; 3]> {
    nodes_of(
        &ellipsoid_lattice(mode, Vec::new(), [1.5; 3]),
        NodeType::Bound,
    )
}

/// `Σ ((nᵢ − 15)/aᵢ)²` of node `n`.
fn level(n: [usize; 3], a: Xyz) -> f64 {
    (0..3).map(|i| ((n[i] as f64 - 15.0) / a[i]).powi(2)).sum()
}

/// The level bounds of the nodes within 0.6 dp of the surface: `f(q) = √Σ (qᵢ/aᵢ)²` is
/// `1/a_min`-Lipschitz, so such nodes have `1 − 0.6/a_min ≤ f ≤ 1 + 0.6/a_min`.
fn shell_levels(a: Xyz) -> (f64, f64) {
    let w = 0.6 / a.iter().copied().fold(f64::INFINITY, f64::min);
    ((1.0 - w).powi(2), (1.0 + w).powi(2))
}

/// Points of the test ellipsoid's surface (centre on node 15) at most about 0.16 dp apart,
/// sorted by x.
fn surface_samples() -> Vec<Xyz> {
    let (nt, np) = (240, 480);
    let mut out = Vec::with_capacity((nt + 1) * np);
    for i in 0..=nt {
        let th = std::f64::consts::PI * i as f64 / nt as f64;
        for j in 0..np {
            let ph = 2.0 * std::f64::consts::PI * j as f64 / np as f64;
            let u = [th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()];
            out.push(std::array::from_fn(|a| 15.0 + SEMI[a] * u[a]));
        }
    }
    out.sort_by(|p, q| p[0].total_cmp(&q[0]));
    out
}

/// The distance from node `n` to the nearest of `samples` (an upper bound on its distance to
/// the surface, above it by at most about half the samples' spacing), `∞` beyond 1 dp in x.
fn sampled_distance(samples: &[Xyz], n: [usize; 3]) -> f64 {
    let p = n.map(|v| v as f64);
    let from = samples.partition_point(|s| s[0] < p[0] - 1.0);
    samples[from..]
        .iter()
        .take_while(|s| s[0] <= p[0] + 1.0)
        .map(|s| (0..3).map(|a| (s[a] - p[a]).powi(2)).sum::<f64>().sqrt())
        .fold(f64::INFINITY, f64::min)
}

/// Every node of the 30³ lattice.
fn all_nodes() -> impl Iterator<Item = [usize; 3]> {
    (0..30).flat_map(|i| (0..30).flat_map(move |j| (0..30).map(move |k| [i, j, k])))
}

#[test]
fn a_full_ellipsoid_holds_every_node_inside_and_none_beyond_its_0_6_dp_shell() {
    let drawn = ellipsoid_nodes(DrawMode::Full);
    let inside: Vec<[usize; 3]> = all_nodes().filter(|&n| level(n, SEMI) <= 1.0).collect();
    for n in &inside {
        assert!(drawn.contains(n), "{n:?} is inside and not drawn");
    }
    // Every node drawn outside is within 0.6 dp of the surface (0.7 with the sampling).
    let samples = surface_samples();
    for n in drawn.iter().filter(|n| level(**n, SEMI) > 1.0) {
        let d = sampled_distance(&samples, *n);
        assert!(d <= 0.7, "{n:?} is {d} dp off the surface");
    }
    assert!(drawn.len() > inside.len() + 500, "no surface shell outside");
}

#[test]
fn solid_and_full_ellipsoids_average_to_its_volume() {
    let (solid, full) = (
        ellipsoid_nodes(DrawMode::Solid).len() as f64,
        ellipsoid_nodes(DrawMode::Full).len() as f64,
    );
    let exact = 4.0 / 3.0 * std::f64::consts::PI * SEMI[0] * SEMI[1] * SEMI[2];
    // The interior less a 0.6 dp layer and the interior plus one: their mean is the volume
    // to first order in 0.6 / a (2747 dp³; the shell alone holds about 1000 nodes).
    let mean = 0.5 * (solid + full);
    assert!(
        (mean - exact).abs() < 0.02 * exact,
        "{solid} and {full} nodes against {exact} dp³"
    );
    assert!(solid < exact && full > exact);
}

#[test]
fn an_axis_aligned_ellipsoid_is_symmetric_about_its_centre_node() {
    for mode in [DrawMode::Full, DrawMode::Face, DrawMode::Solid] {
        let drawn = ellipsoid_nodes(mode);
        for a in 0..3 {
            for n in &drawn {
                let mut m = *n;
                m[a] = 30 - n[a];
                assert!(
                    drawn.contains(&m),
                    "{mode:?}: {n:?} without its mirror {m:?}"
                );
            }
        }
    }
}

#[test]
fn a_face_ellipsoid_lies_within_0_6_dp_of_its_surface() {
    let face = ellipsoid_nodes(DrawMode::Face);
    let samples = surface_samples();
    let (inner, outer) = shell_levels(SEMI);
    for n in &face {
        let d = sampled_distance(&samples, *n);
        assert!(d <= 0.7, "{n:?} is {d} dp off the surface");
        let l = level(*n, SEMI);
        assert!((inner..=outer).contains(&l), "{n:?} at level {l}");
    }
    let (solid, full) = (
        ellipsoid_nodes(DrawMode::Solid),
        ellipsoid_nodes(DrawMode::Full),
    );
    assert_eq!(face.len() + solid.len(), full.len());
    assert!(solid.iter().all(|n| !face.contains(n)));
    // Every node with the surface passing between it and a neighbour is drawn: the shell is
    // closed (each of the six axis rays from the centre meets it).
    for a in 0..3 {
        for dir in [-1.0, 1.0] {
            let tip = 15.0 + dir * SEMI[a];
            let hit = face
                .iter()
                .any(|n| (0..3).all(|b| b == a || n[b] == 15) && (n[a] as f64 - tip).abs() <= 0.6);
            assert!(hit, "no face node at the tip of axis {a} ({dir})");
        }
    }
}

#[test]
fn a_rotated_ellipsoid_swaps_its_axes() {
    // `move` to the centre then `rotate` 90° about z: local x goes to world y.
    let turned = ellipsoid_lattice(
        DrawMode::Full,
        vec![
            Command::Move([1.5; 3]),
            Command::Rotate {
                ang: 90.0,
                axis: [0.0, 0.0, 1.0],
            },
        ],
        [0.0; 3],
    );
    let turned = nodes_of(&turned, NodeType::Bound);
    let swapped = [SEMI[1], SEMI[0], SEMI[2]];
    let inside = all_nodes().filter(|&n| level(n, swapped) <= 1.0);
    for n in inside {
        assert!(turned.contains(&n), "{n:?}");
    }
    let outer = shell_levels(swapped).1;
    assert!(turned.iter().all(|&n| level(n, swapped) <= outer));
}

#[test]
fn an_ellipsoid_records_the_sphere_mesh_scaled_to_its_semi_axes() {
    let mut l = lattice([0.0; 3], [3.05; 3], 0.1);
    let cmds = vec![
        Command::SetMkBound(1),
        Command::DrawEllipsoid {
            radius: 0.1,
            points: vec![[1.5; 3], SEMI],
        },
        Command::ShapeOut {
            file: "e".into(),
            reset: true,
            format: crate::case::commands::ShapeFormat::Vtk,
            savenormal: None,
        },
    ];
    let out = run(&mut l, &prog(cmds)).unwrap();
    let s = out.shape_files[0].surfaces.clone().unwrap();
    assert_eq!(s.len(), 1);
    assert_eq!(s[0].polygons.len(), 24 * 24);
    for v in &s[0].vertices {
        let q: f64 = (0..3)
            .map(|a| ((v[a] - 1.5) / (0.1 * SEMI[a])).powi(2))
            .sum();
        assert!((q - 1.0).abs() < 1e-9, "{v:?} is off the ellipsoid");
    }
}

#[test]
fn a_bad_ellipsoid_is_refused_naming_its_line() {
    let mut l = lattice([0.0; 3], [1.0; 3], 0.1);
    let p = prog(vec![
        Command::SetMkBound(0),
        Command::DrawEllipsoid {
            radius: 0.2,
            points: vec![[0.5; 3], [1.0, 0.0, 1.0]],
        },
    ]);
    let e = run(&mut l, &p).unwrap_err().to_string();
    assert!(e.contains("drawellipsoid") && e.contains("line 2"), "{e}");
}

/// Box nodes 2..=9 × 2..=7 × 2..=12 on a lattice of nodes 0..=14 at dp 0.1 from −0.05.
const LO: [usize; 3] = [2, 2, 2];
const HI: [usize; 3] = [9, 7, 12];

/// The lattice after drawing `cmds` in wire mode with mkbound 1.
fn wire(cmds: Vec<Command>) -> Lattice {
    let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
    let mut all = vec![Command::SetDrawMode(DrawMode::Wire), Command::SetMkBound(1)];
    all.extend(cmds);
    run(&mut l, &prog(all)).unwrap();
    l
}

/// The nodes of the box `LO..=HI` for which `on_edge` holds, sorted like the lattice.
fn box_nodes(on_edge: &dyn Fn([bool; 3], [bool; 3]) -> bool) -> Vec<[usize; 3]> {
    let mut out = Vec::new();
    for i in LO[0]..=HI[0] {
        for j in LO[1]..=HI[1] {
            for k in LO[2]..=HI[2] {
                let n = [i, j, k];
                let lo = std::array::from_fn(|a| n[a] == LO[a]);
                let hi = std::array::from_fn(|a| n[a] == HI[a]);
                if on_edge(lo, hi) {
                    out.push(n);
                }
            }
        }
    }
    out
}

/// The 12 edges: at least two coordinates on a bound.
fn on_12_edges(lo: [bool; 3], hi: [bool; 3]) -> bool {
    (0..3).filter(|&a| lo[a] || hi[a]).count() >= 2
}

#[test]
fn a_wire_box_is_exactly_the_nodes_on_its_12_edges() {
    let l = wire(vec![bx(SOLID, [0.15; 3], [0.7, 0.5, 1.0])]);
    let want = box_nodes(&on_12_edges);
    // 4·(8 + 6 + 11) − 2·8 corners counted thrice.
    assert_eq!(want.len(), 4 * (8 + 6 + 11) - 16);
    assert_eq!(nodes_of(&l, NodeType::Bound), want);
    assert_eq!(count(&l, NodeType::Bound, 1), want.len());
}

#[test]
fn a_rotated_wire_box_is_drawn_from_its_edge_segments() {
    // The same box built around its centre (5.5, 4.5, 7 in nodes) turned 90° about z: local x
    // along world y. It goes through the segment path, not the axis-aligned spans.
    let l = wire(vec![
        Command::Move([0.5, 0.4, 0.65]),
        Command::Rotate {
            ang: 90.0,
            axis: [0.0, 0.0, 1.0],
        },
        bx(SOLID, [-0.25, -0.35, -0.5], [0.5, 0.7, 1.0]),
    ]);
    assert_eq!(nodes_of(&l, NodeType::Bound), box_nodes(&on_12_edges));
}

#[test]
fn a_wire_box_of_some_faces_draws_their_edges_only() {
    let fill = BoxFill {
        solid: false,
        faces: Faces(Faces::BOTTOM.0 | Faces::LEFT.0),
    };
    let l = wire(vec![bx(fill, [0.15; 3], [0.7, 0.5, 1.0])]);
    let want = box_nodes(&|lo, hi| {
        let bottom_edge = lo[2] && (lo[0] || hi[0] || lo[1] || hi[1]);
        let left_edge = lo[0] && (lo[1] || hi[1] || lo[2] || hi[2]);
        bottom_edge || left_edge
    });
    assert_eq!(nodes_of(&l, NodeType::Bound), want);
}

#[test]
fn wire_faces_are_their_outlines_as_lines() {
    let (a, b, c, d) = (
        [0.15, 0.25, 0.35],
        [1.05, 0.45, 0.35],
        [0.85, 1.15, 0.95],
        [0.25, 0.95, 0.75],
    );
    let outline = |pts: &[Xyz]| {
        let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
        let mut cmds = vec![Command::SetMkBound(1)];
        cmds.extend(pts.windows(2).map(|w| Command::DrawLine([w[0], w[1]])));
        run(&mut l, &prog(cmds)).unwrap();
        nodes_of(&l, NodeType::Bound)
    };
    let quad = wire(vec![Command::DrawQuadri([a, b, c, d])]);
    assert_eq!(nodes_of(&quad, NodeType::Bound), outline(&[a, b, c, d, a]));
    // A triangular prism: both triangles and the three lateral edges.
    let up = |p: Xyz| [p[0], p[1], p[2] + 0.4];
    let prism = wire(vec![Command::DrawPrism {
        mask: 0,
        points: vec![a, b, c, up(a), up(b), up(c)],
        layers: Vec::new(),
    }]);
    let mut edges = outline(&[a, b, c, a, up(a), up(b), up(c), up(a)]);
    edges.extend(outline(&[b, up(b)]));
    edges.extend(outline(&[c, up(c)]));
    edges.sort();
    edges.dedup();
    assert_eq!(nodes_of(&prism, NodeType::Bound), edges);
}

#[test]
fn a_wire_cylinder_is_the_nodes_near_its_two_rims() {
    // Axis (0.72, 0.68, 0.32)–(0.72, 0.68, 1.12), radius 0.3: in grid units (origin −0.05, dp 0.1)
    // the rims are circles of radius 3 about (8, 7, 4) and (8, 7, 12) in planes z = 4 and 12.
    let cyl = |mask: u32| Command::DrawCylinder {
        radius: 0.3,
        mask,
        axis: [[0.72, 0.68, 0.32], [0.72, 0.68, 1.12]],
        layers: Vec::new(),
    };
    let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
    let cmds = vec![Command::SetDrawMode(DrawMode::Wire), cyl(0), cyl(0)];
    let out = run(&mut l, &prog(cmds)).unwrap();
    let notices: Vec<_> = out
        .notices
        .iter()
        .filter(|n| {
            n.message
                .starts_with("draw mode 'wire' follows deltasph's rule")
        })
        .collect();
    assert_eq!(notices.len(), 1, "{:?}", out.notices);
    assert_eq!(notices[0].pos.line, 2);
    let l = wire(vec![cyl(0)]);
    let drawn = nodes_of(&l, NodeType::Bound);
    let rim_distance = |n: &[usize; 3], z: f64| {
        let (dx, dy) = (n[0] as f64 - 8.0, n[1] as f64 - 7.0);
        (n[2] as f64 - z).hypot(dx.hypot(dy) - 3.0)
    };
    let near = |n: &[usize; 3]| rim_distance(n, 4.0).min(rim_distance(n, 12.0));
    assert!(drawn.len() >= 2 * 12, "{} nodes", drawn.len());
    for n in &drawn {
        assert!(near(n) <= 0.6 + 1e-9, "{n:?} is {} from the rims", near(n));
    }
    // The rims have no gap: every point of both has a drawn node within one dp.
    for z in [4.0, 12.0] {
        for k in 0..48 {
            let a = k as f64 * std::f64::consts::TAU / 48.0;
            let q = [8.0 + 3.0 * a.cos(), 7.0 + 3.0 * a.sin(), z];
            let d = drawn
                .iter()
                .map(|n| {
                    (0..3)
                        .map(|i| (n[i] as f64 - q[i]).powi(2))
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(d <= 1.0, "the rim at z = {z} has no node near {q:?} ({d})");
        }
    }
    // A cap hidden by the mask keeps its rim: the lateral face bounds it.
    assert_eq!(nodes_of(&wire(vec![cyl(2)]), NodeType::Bound), drawn);
}

#[test]
fn a_wire_mesh_is_the_lines_of_its_triangle_edges() {
    // A cube of 12 triangles: its 12 edges and one diagonal per face, 18 segments, each the
    // nodes `drawline` draws between the same snapped vertices; autofill adds nothing.
    let dir = std::env::temp_dir().join(format!("deltasph-wire-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("cube.stl");
    let c =
        |i: usize| -> Xyz { std::array::from_fn(|a| if i >> a & 1 == 1 { 1.12 } else { 0.32 }) };
    let mut stl = String::from("solid cube\n");
    let mut tris = Vec::new();
    for (_, q) in shapes::BOX_FACES {
        tris.push([q[0], q[1], q[2]]);
        tris.push([q[0], q[2], q[3]]);
    }
    for t in &tris {
        stl.push_str("facet normal 0 0 0\nouter loop\n");
        for &v in t {
            let p = c(v);
            stl.push_str(&format!("vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        stl.push_str("endloop\nendfacet\n");
    }
    stl.push_str("endsolid cube\n");
    std::fs::write(&file, stl).unwrap();
    let mesh = |autofill: bool| {
        Command::DrawFile(crate::case::commands::DrawFile {
            format: crate::case::commands::MeshFormat::Stl,
            file: file.clone(),
            autofill,
            advanced: false,
            reverse: false,
            polyselec: None,
            transforms: Vec::new(),
            import_scale: 1.0,
            import_y_up: false,
        })
    };
    let mut edges: Vec<(usize, usize)> = tris
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    assert_eq!(edges.len(), 18);
    let mut lines = vec![Command::SetDrawMode(DrawMode::Full), Command::SetMkBound(1)];
    lines.extend(edges.iter().map(|&(a, b)| Command::DrawLine([c(a), c(b)])));
    let mut want = lattice([-0.05; 3], [1.5; 3], 0.1);
    run(&mut want, &prog(lines)).unwrap();
    let want = nodes_of(&want, NodeType::Bound);
    assert_eq!(nodes_of(&wire(vec![mesh(false)]), NodeType::Bound), want);
    assert_eq!(nodes_of(&wire(vec![mesh(true)]), NodeType::Bound), want);
    // Advanced drawing has no edge rule: an error naming the command.
    let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
    let Command::DrawFile(mut f) = mesh(false) else {
        unreachable!()
    };
    f.advanced = true;
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Wire),
        Command::DrawFile(f),
    ]);
    let e = run(&mut l, &p).unwrap_err().to_string();
    assert!(
        e.contains("drawfilestl") && e.contains("line 2") && e.contains("advanced"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn wire_curved_primitives_are_refused_naming_the_command_and_line() {
    let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Wire),
        Command::SetMkBound(1),
        Command::DrawSphere {
            radius: 0.3,
            center: [0.7; 3],
            mask: 0,
            layers: Vec::new(),
        },
    ]);
    let e = run(&mut l, &p).unwrap_err().to_string();
    assert!(
        e.contains("drawsphere") && e.contains("line 3") && e.contains("wire"),
        "{e}"
    );
}

/// A fluid cube (mkfluid 0) with a boundary cube (mkbound 1) inside it, nodes 0..=14.
fn fluid_around_bound() -> Vec<Command> {
    vec![
        Command::SetDrawMode(DrawMode::Full),
        Command::SetMkFluid(0),
        bx(SOLID, [-0.05; 3], [1.5; 3]),
        Command::SetMkBound(1),
        bx(SOLID, [0.45; 3], [0.4; 3]),
        Command::SetMkBound(2),
    ]
}

fn near(times: u32) -> RedrawNear {
    RedrawNear {
        times,
        target: NodeType::Fluid,
        targetmk: Some(0),
        border: NodeType::Bound,
        bordermk: None,
        dirfilter: None,
    }
}

/// The lattice after `fluid_around_bound` and `then`.
fn after(then: Vec<Command>) -> Lattice {
    let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
    let mut cmds = fluid_around_bound();
    cmds.extend(then);
    run(&mut l, &prog(cmds)).unwrap();
    l
}

fn near_box(times: u32, point: Xyz, size: Xyz) -> Command {
    Command::RedrawNearBox {
        near: near(times),
        geom: BoxGeom { point, size },
    }
}

/// The (type, mk) of every node.
fn state(l: &Lattice) -> Vec<(NodeType, u16)> {
    l.nodes().collect()
}

#[test]
fn redrawnearbox_over_everything_is_redrawnear_and_over_nothing_changes_nothing() {
    let plain = after(vec![Command::RedrawNear(near(2))]);
    let everything = after(vec![near_box(2, [-1.0; 3], [4.0; 3])]);
    assert_eq!(state(&everything), state(&plain));
    // Two rings of 7³ − 5³ and 9³ − 7³ nodes around the 5³ cube (26 neighbours a pass).
    assert_eq!(count(&plain, NodeType::Bound, 2), 9 * 9 * 9 - 5 * 5 * 5);
    let before = after(Vec::new());
    let nothing = after(vec![near_box(2, [2.0; 3], [1.0; 3])]);
    assert_eq!(state(&nothing), state(&before));
}

#[test]
fn redrawnearbox_changes_only_target_nodes_inside_its_box() {
    // `setboxlimitmode full`: the region is the snapped range x 7..=14 (0.65..2 from −0.05).
    let cut = |n: [usize; 3]| n[0] >= 7;
    let plain = after(vec![Command::RedrawNear(near(1))]);
    let boxed = after(vec![
        Command::SetBoxLimitMode(BoxLimitMode::Full),
        near_box(1, [0.65, -1.0, -1.0], [2.0, 4.0, 4.0]),
    ]);
    let before = after(Vec::new());
    let mut changed = 0;
    for idx in 0..before.len() {
        let n = before.node(idx);
        let (b, p, x) = (
            (before.node_type(idx), before.mk(idx)),
            (plain.node_type(idx), plain.mk(idx)),
            (boxed.node_type(idx), boxed.mk(idx)),
        );
        // One pass: the box keeps redrawnear's change inside and nothing outside.
        assert_eq!(x, if cut(n) { p } else { b }, "{n:?}");
        changed += usize::from(x != b);
    }
    // The ring's part x = 7..=10 (the cube is 5..=9): 4 slabs, the x = 10 one full.
    assert_eq!(
        changed,
        7 * 7 - 5 * 5 + 7 * 7 - 5 * 5 + 7 * 7 - 5 * 5 + 7 * 7
    );
    // Under `inner` (the default) the box's border plane x = 7 is left out.
    let inner = after(vec![near_box(1, [0.65, -1.0, -1.0], [2.0, 4.0, 4.0])]);
    assert_eq!(
        count(&inner, NodeType::Bound, 2),
        7 * 7 - 5 * 5 + 7 * 7 - 5 * 5 + 7 * 7
    );
}

#[test]
fn redrawbox_repaints_the_selected_nodes_inside_its_box_only() {
    let l = after(vec![
        Command::SetBoxLimitMode(BoxLimitMode::Full),
        Command::RedrawBox {
            mk: MkOverride {
                mkfluid: Some(0),
                mkbound: None,
            },
            geom: BoxGeom {
                point: [-1.0, -1.0, -1.0],
                size: [1.45, 4.0, 4.0],
            },
        },
    ]);
    // x 0..=5 of the fluid, less the cube's x = 5 slab (5³ bound nodes from x = 5).
    assert_eq!(count(&l, NodeType::Bound, 2), 6 * 15 * 15 - 5 * 5);
    assert_eq!(count(&l, NodeType::Bound, 1), 125);
}

#[test]
fn redraw_without_mk_repaints_void_nodes_too() {
    let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
    let p = prog(vec![
        Command::SetMkBound(3),
        Command::Redraw(MkOverride::default()),
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(count(&l, NodeType::Bound, 3), l.len());
}

/// A rotated box with `<layers vdp="0,1,2">` paints the union of the rotated boxes whose drawn
/// faces are moved out by 0, 1 and 2 dp (the faces not drawn keep their bounds), each drawn
/// alone; under a scale, the offsets stay v·dp in world units.
#[test]
fn rotated_box_layers_are_the_boxes_with_faces_moved_out() {
    let open = BoxFill {
        solid: false,
        faces: Faces::BOTTOM | Faces::LEFT | Faces::RIGHT | Faces::FRONT | Faces::BACK,
    };
    let frame = |scale: f64| {
        vec![
            Command::SetDrawMode(DrawMode::Full),
            Command::SetMkBound(1),
            Command::Move([1.5, 1.5, 1.5]),
            Command::Rotate {
                ang: 30.0,
                axis: [0.2, 1.0, 0.3],
            },
            Command::Scale([scale, 1.0, 1.0]),
        ]
    };
    for scale in [1.0, 2.0] {
        let (p, size) = ([-0.4 / scale, -0.3, -0.5], [0.8 / scale, 0.6, 0.7]);
        let mut cmds = frame(scale);
        cmds.push(Command::DrawBox {
            fill: open,
            geom: BoxGeom { point: p, size },
            layers: [0.0, 1.0, 2.0]
                .map(|vdp| Layer { vdp, star: false })
                .to_vec(),
        });
        let mut layered = lattice([0.0; 3], [3.05; 3], 0.1);
        run(&mut layered, &prog(cmds)).unwrap();
        let mut cmds = frame(scale);
        for v in [0.0, 1.0, 2.0] {
            // The layer by hand, in the box's own coordinates: x offsets scaled back.
            let d = [0.1 * v / scale, 0.1 * v, 0.1 * v];
            cmds.push(bx(
                open,
                [p[0] - d[0], p[1] - d[1], p[2] - d[2]],
                [size[0] + 2.0 * d[0], size[1] + 2.0 * d[1], size[2] + d[2]],
            ));
        }
        let mut by_hand = lattice([0.0; 3], [3.05; 3], 0.1);
        run(&mut by_hand, &prog(cmds)).unwrap();
        let nodes = nodes_of(&layered, NodeType::Bound);
        assert!(nodes.len() > 1000, "scale {scale}: {} nodes", nodes.len());
        assert_eq!(nodes, nodes_of(&by_hand, NodeType::Bound), "scale {scale}");
    }
}

/// `<polyselec>` on a VTK file holding a triangle, a quad and a pentagon (each in its own
/// region of the plane z = 0.5), two vertices and a line: each keyword draws the nodes of its
/// cells only, `polygons` the three polygons' together.
#[test]
fn polyselec_draws_the_selected_vtk_cells_only() {
    let dir = std::env::temp_dir().join(format!("deltasph-polyselec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("cells.vtk");
    std::fs::write(
        &file,
        "# vtk DataFile Version 3.0\ncells\nASCII\nDATASET POLYDATA\nPOINTS 15 float\n\
         0.5 0.5 0.5  1.0 0.5 0.5  0.5 1.0 0.5\n\
         1.5 0.5 0.5  2.0 0.5 0.5  2.0 1.0 0.5  1.5 1.0 0.5\n\
         0.5 1.5 0.5  1.0 1.5 0.5  1.1 1.8 0.5  0.75 2.0 0.5  0.4 1.8 0.5\n\
         2.5 2.5 2.5  2.5 2.5 2.0  1.5 1.5 1.5\n\
         VERTICES 2 4\n1 12\n1 13\nLINES 1 3\n2 14 4\n\
         POLYGONS 3 15\n3 0 1 2\n4 3 4 5 6\n5 7 8 9 10 11\n",
    )
    .unwrap();
    let draw_file = |file: &std::path::Path, sel: Option<PolySelect>, advanced: bool| {
        let mut l = lattice([0.0; 3], [3.05; 3], 0.1);
        let f = crate::case::commands::DrawFile {
            format: crate::case::commands::MeshFormat::Vtk,
            file: file.to_path_buf(),
            autofill: false,
            advanced,
            reverse: false,
            polyselec: sel,
            transforms: Vec::new(),
            import_scale: 1.0,
            import_y_up: false,
        };
        let cmds = vec![
            Command::SetDrawMode(DrawMode::Full),
            Command::SetMkBound(1),
            Command::DrawFile(f),
        ];
        run(&mut l, &prog(cmds)).unwrap();
        nodes_of(&l, NodeType::Bound)
    };
    let draw = |sel: PolySelect| draw_file(&file, Some(sel), false);
    let within = |n: &[usize; 3], x: (usize, usize), y: (usize, usize)| {
        (x.0..=x.1).contains(&n[0]) && (y.0..=y.1).contains(&n[1]) && n[2] == 5
    };
    let tri = draw(PolySelect::TRIANGLES);
    let quad = draw(PolySelect::QUADS);
    let other = draw(PolySelect::OTHERPOLYS);
    assert!(!tri.is_empty() && tri.iter().all(|n| within(n, (5, 10), (5, 10))));
    assert!(!quad.is_empty() && quad.iter().all(|n| within(n, (15, 20), (5, 10))));
    assert!(!other.is_empty() && other.iter().all(|n| within(n, (4, 11), (15, 20))));
    let mut union: Vec<[usize; 3]> = [tri, quad, other].concat();
    union.sort_unstable();
    let mut all = draw(PolySelect::POLYGONS);
    all.sort_unstable();
    assert_eq!(all, union);
    let mut points = draw(PolySelect::POINTS);
    points.sort_unstable();
    assert_eq!(points, vec![[25, 25, 20], [25, 25, 25]]);
    // The line from (1.5, 1.5, 1.5) to (2, 0.5, 0.5): every node within 0.6 dp of it, its two
    // end nodes among them, nothing on the plane of the polygons but its end.
    let line = draw(PolySelect::LINES);
    assert!(line.contains(&[15, 15, 15]) && line.contains(&[20, 5, 5]));
    let off_line = |n: &[usize; 3]| {
        let (a, b) = ([15.0, 15.0, 15.0], [20.0, 5.0, 5.0]);
        let d: Vec<f64> = (0..3).map(|k| b[k] - a[k]).collect();
        let t = (0..3).map(|k| (n[k] as f64 - a[k]) * d[k]).sum::<f64>()
            / d.iter().map(|v| v * v).sum::<f64>();
        let t = t.clamp(0.0, 1.0);
        (0..3)
            .map(|k| (n[k] as f64 - a[k] - t * d[k]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    assert!(line.iter().all(|n| off_line(n) <= 0.6 + 1e-9), "{line:?}");
    assert!(line.iter().filter(|n| n[2] == 5).count() == 1);
    // With `advanced`, the band is the selected polygons' (the same nodes as the polygons
    // alone in a file drawn with `advanced`), and the selected points are drawn as points.
    let polygons_only = dir.join("polygons.vtk");
    let text = std::fs::read_to_string(&file).unwrap();
    let cut = text.find("VERTICES").unwrap();
    let tail = &text[text.find("POLYGONS").unwrap()..];
    std::fs::write(&polygons_only, format!("{}{tail}", &text[..cut])).unwrap();
    let banded = draw_file(&polygons_only, None, true);
    assert!(banded.len() > all.len() / 2, "{} nodes", banded.len());
    let selected = draw_file(&file, Some(PolySelect::POLYGONS), true);
    assert_eq!(selected, banded);
    let points = draw_file(&file, Some(PolySelect::POINTS), true);
    assert_eq!(points, vec![[25, 25, 20], [25, 25, 25]]);
    let _ = std::fs::remove_dir_all(&dir);
}
