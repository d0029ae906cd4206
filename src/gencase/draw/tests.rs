//! Hand-computed node counts of each implemented primitive.

use super::*;
use crate::case::commands::{BoxFill, BoxLimitMode, Faces, ModeFill};
use crate::case::Definition;
use crate::diag::Pos;

/// A lattice from `pmin` to `pmax` at spacing `dp` (2D when the y bounds are equal).
pub(super) fn lattice(pmin: [f64; 3], pmax: [f64; 3], dp: f64) -> Lattice {
    let data2d = pmin[1] == pmax[1];
    let def = Definition {
        dp,
        pointref: None,
        pointmin: pmin,
        pointmax: pmax,
        data2d,
        data2dposy: if data2d { pmin[1] } else { 0.0 },
    };
    Lattice::new(&def, 1 << 30).unwrap()
}

/// `cmds` as a program, command `i` on line `i + 1`.
pub(super) fn prog(cmds: Vec<Command>) -> Vec<CommandAt> {
    cmds.into_iter()
        .enumerate()
        .map(|(i, command)| CommandAt {
            pos: Pos {
                line: i as u32 + 1,
                col: 1,
            },
            path: String::new(),
            command,
        })
        .collect()
}

/// The nodes of type `t` and mk `mk`.
pub(super) fn count(l: &Lattice, t: NodeType, mk: u16) -> usize {
    l.nodes().filter(|&n| n == (t, mk)).count()
}

/// `drawbox` without layers.
pub(super) fn bx(fill: BoxFill, point: Xyz, size: Xyz) -> Command {
    Command::DrawBox {
        fill,
        geom: BoxGeom { point, size },
        layers: Vec::new(),
    }
}

/// `fillbox` of void nodes from `seed`, bounded by the box at `point` of `size`.
pub(super) fn void_fill(seed: Xyz, point: Xyz, size: Xyz) -> Command {
    Command::FillBox {
        seed,
        mode: ModeFill::VOID,
        mk: MkOverride::default(),
        geom: BoxGeom { point, size },
    }
}

/// `<boxfill>solid</boxfill>`.
pub(super) const SOLID: BoxFill = BoxFill {
    solid: true,
    faces: Faces(0),
};

/// The box 0.05..0.95 at dp 0.1 on a lattice from −0.05 covers nodes 1..=10 per axis.
fn cube(mode: DrawMode) -> usize {
    let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
    let p = prog(vec![
        Command::SetDrawMode(mode),
        Command::SetMkBound(3),
        bx(SOLID, [0.05; 3], [0.9; 3]),
    ]);
    run(&mut l, &p).unwrap();
    count(&l, NodeType::Bound, 3)
}

#[test]
fn box_draw_modes() {
    assert_eq!(cube(DrawMode::Full), 1000);
    assert_eq!(cube(DrawMode::Face), 1000 - 512);
    // 8³ interior nodes and the 8 nodes off the edges on each x face's diagonal.
    assert_eq!(cube(DrawMode::Solid), 512 + 2 * 8);
}

/// A solid-mode solid box of `nx × ny × nz` node intervals from node 1 (dp 0.1, lattice from
/// −0.05), in 3D or on the 2D plane y = 0.
fn solid_box_nodes(n: [usize; 3], data2d: bool) -> usize {
    let pmax = [1.5, if data2d { 0.0 } else { 1.5 }, 1.5];
    let mut l = lattice([-0.05, if data2d { 0.0 } else { -0.05 }, -0.05], pmax, 0.1);
    let point = [0.05, if data2d { -0.3 } else { 0.05 }, 0.05];
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Solid),
        Command::SetMkBound(3),
        bx(SOLID, point, n.map(|k| k as f64 * 0.1)),
    ]);
    run(&mut l, &p).unwrap();
    count(&l, NodeType::Bound, 3)
}

#[test]
fn solid_mode_keeps_the_x_face_diagonal_nodes_in_3d_only() {
    // x faces of 7 × 4 nodes: the diagonal (0,0)–(6,3) passes (2,1) and (4,2).
    assert_eq!(solid_box_nodes([4, 6, 3], false), 3 * 5 * 2 + 2 * 2);
    // 6 × 4: the diagonal (0,0)–(5,3) passes no node off the edges.
    assert_eq!(solid_box_nodes([4, 5, 3], false), 3 * 4 * 2);
    // y faces with a diagonal through nodes (7 × 4 in x, z) add nothing.
    assert_eq!(solid_box_nodes([6, 4, 3], false), 5 * 3 * 2);
    // 2D: the y range −3..=3 around the plane, z 1..=5 (its diagonal passes (0, 3)) adds nothing.
    assert_eq!(solid_box_nodes([4, 6, 4], true), 3 * 3);
}

#[test]
fn box_faces_snap_to_the_nearest_node_and_clip() {
    // Open tank 0..1 × 0..1 × 0..1 at dp 0.1 from −0.25: bounds at grid 2.5 (ties up → 3)
    // and 12.5 (→ 13, past the last node 12 of the 13-node lattice, so the right, back and
    // top planes are clipped away).
    let mut l = lattice([-0.25; 3], [1.05; 3], 0.1);
    let tank = BoxFill {
        solid: false,
        faces: Faces::ALL,
    };
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Full),
        Command::SetMkBound(0),
        bx(tank, [0.0; 3], [1.0; 3]),
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(l.dims, [13, 13, 13]);
    // Three planes of 10 × 10 nodes (3..=12) sharing three edges of 10 and one corner.
    assert_eq!(count(&l, NodeType::Bound, 0), 3 * 100 - 3 * 10 + 1);
}

#[test]
fn last_drawn_wins_and_void_erases() {
    let mut l = lattice([0.0; 3], [1.0; 3], 0.1);
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Full),
        Command::SetMkFluid(0),
        bx(SOLID, [0.0; 3], [0.4; 3]), // nodes 0..=4: 125
        Command::SetMkBound(1),
        bx(SOLID, [0.2; 3], [0.4; 3]), // nodes 2..=6: 125, 27 over the fluid
        Command::SetMkVoid,
        bx(SOLID, [0.6; 3], [0.0; 3]), // node 6,6,6
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(count(&l, NodeType::Fluid, 0), 125 - 27);
    assert_eq!(count(&l, NodeType::Bound, 1), 124);
}

#[test]
fn fillbox_floods_inside_the_box_border_only() {
    // Tank walls at nodes 1 and 9 (x, y) and 1 (z) on a 11-node lattice; the fill box 0.1..0.9
    // has its border on nodes 1 and 9, so the fill covers 2..=8 per axis: 7 × 7 × 7.
    let mut l = lattice([0.0; 3], [1.1; 3], 0.1);
    let walls = BoxFill {
        solid: false,
        faces: Faces::ALL,
    };
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Full),
        Command::SetMkBound(0),
        bx(walls, [0.1; 3], [0.8; 3]),
        Command::SetMkFluid(2),
        void_fill([0.5; 3], [0.1; 3], [0.8; 3]),
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(count(&l, NodeType::Fluid, 2), 343);
    // fillpoint from outside the tank floods every other void node.
    let p = prog(vec![
        Command::SetMkFluid(5),
        Command::FillPoint {
            seed: [0.0; 3],
            mode: ModeFill::VOID,
            mk: MkOverride::default(),
        },
    ]);
    run(&mut l, &p).unwrap();
    let walls = 9usize.pow(3) - 7usize.pow(3);
    assert_eq!(count(&l, NodeType::Fluid, 5), 11usize.pow(3) - 343 - walls);
}

/// A fill's `mkbound`/`mkfluid` limit the boundary/fluid nodes it may spread over to that mk and
/// never change what it paints (the current mk): CasePump's `fillbox mkbound="0"` over void
/// nodes paints fluid, and a fill over void and boundary nodes with `mkbound="1"` crosses the
/// mk 1 wall and stops at the mk 0 wall.
#[test]
fn fill_mk_attributes_select_the_nodes_filled_over_not_the_paint() {
    // Two nested tanks: walls of mk 0 at nodes 1 and 9, of mk 1 at nodes 3 and 7.
    let mut l = lattice([0.0; 3], [1.0; 3], 0.1);
    let walls = BoxFill {
        solid: false,
        faces: Faces::ALL,
    };
    let only_bound = |m: u32| MkOverride {
        mkfluid: None,
        mkbound: Some(m),
    };
    let fill = |mode: ModeFill, mk: MkOverride| Command::FillPoint {
        seed: [0.5; 3],
        mode,
        mk,
    };
    let inner = 3usize.pow(3); // nodes 4..=6
    let ring = 5usize.pow(3) - inner; // the mk 1 walls, nodes 3..=7
    let between = 7usize.pow(3) - 5usize.pow(3); // nodes 2..=8 outside the mk 1 walls
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Full),
        Command::SetMkBound(0),
        bx(walls, [0.1; 3], [0.8; 3]),
        Command::SetMkBound(1),
        bx(walls, [0.3; 3], [0.4; 3]),
        Command::SetMkFluid(2),
        fill(ModeFill::VOID, only_bound(0)),
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(count(&l, NodeType::Fluid, 2), inner);
    assert_eq!(count(&l, NodeType::Bound, 0), 9usize.pow(3) - 7usize.pow(3));
    let p = prog(vec![
        Command::SetMkFluid(3),
        fill(
            ModeFill::VOID | ModeFill::FLUID | ModeFill::BOUND,
            only_bound(1),
        ),
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(count(&l, NodeType::Fluid, 3), inner + ring + between);
    assert_eq!(count(&l, NodeType::Bound, 1), 0);
    assert_eq!(count(&l, NodeType::Bound, 0), 9usize.pow(3) - 7usize.pow(3));
}

/// The lattice's nodes of type `t`, as a set of node coordinates.
fn nodes_of(l: &Lattice, t: NodeType) -> std::collections::BTreeSet<[usize; 3]> {
    (0..l.len())
        .filter(|&i| l.node_type(i) == t)
        .map(|i| l.node(i))
        .collect()
}

#[test]
fn rotated_fillbox_fills_the_nodes_half_a_dp_inside_the_turned_box() {
    // A box turned 30° about (1, 1, 0) and moved to (1, 1, 1), filled from its centre.
    let (dp, point, size) = (0.05, [-0.37, -0.23, -0.18], [0.74, 0.46, 0.36]);
    let (axis, ang, centre) = ([1.0, 1.0, 0.0], 30.0, [1.0; 3]);
    for (limit, margin) in [
        (BoxLimitMode::Inner, 0.5 * dp),
        (BoxLimitMode::Full, -0.5 * dp),
    ] {
        let mut l = lattice([0.0; 3], [2.0; 3], dp);
        let p = prog(vec![
            Command::SetBoxLimitMode(limit),
            Command::SetMkFluid(1),
            Command::Move(centre),
            Command::Rotate { ang, axis },
            Command::FillBox {
                seed: [0.0; 3],
                mode: ModeFill::VOID,
                mk: MkOverride::default(),
                geom: BoxGeom { point, size },
            },
        ]);
        run(&mut l, &p).unwrap();
        let filled = nodes_of(&l, NodeType::Fluid);
        // The box's frame of a node: back by the turn the other way about the same axis.
        let back = Affine::rotation(-ang, axis);
        let depth = |n: [usize; 3]| -> f64 {
            let x = l.position(n);
            let q = back.apply(std::array::from_fn(|k| x[k] - centre[k]));
            (0..3)
                .map(|k| (q[k] - point[k]).min(point[k] + size[k] - q[k]))
                .fold(f64::INFINITY, f64::min)
        };
        for i in 0..l.len() {
            let n = l.node(i);
            let d = depth(n);
            if d > margin + 1e-9 {
                assert!(
                    filled.contains(&n),
                    "{limit:?}: {n:?}, {d} inside, is not filled"
                );
            } else if d < margin - 1e-9 {
                assert!(
                    !filled.contains(&n),
                    "{limit:?}: {n:?}, {d} inside, is filled"
                );
            }
        }
        // About the volume of the box less (inner) or plus (full) half a dp per face.
        let volume: f64 = size.iter().map(|s| s - 2.0 * margin).product();
        let expected = volume / dp.powi(3);
        let ratio = filled.len() as f64 / expected;
        assert!(
            (0.93..1.07).contains(&ratio),
            "{limit:?}: {} nodes against {expected:.0}",
            filled.len()
        );
    }
}

#[test]
fn fill_and_redraw_boxes_turned_a_quarter_turn_are_the_axis_aligned_boxes() {
    // A quarter turn about z is not exactly axis-aligned in floating point (cos 90° ≈ 6e-17),
    // so it takes the rotated rule; the box's bounds are away from half-node ties, so both
    // rules must pick the same nodes. Local box x 0.12..0.53, y 0.23..0.50, z 0.31..0.64; after
    // the turn and the move by +1 in x: x 0.50..0.77, y 0.12..0.53, z 0.31..0.64.
    let turned = |cmd: Command| {
        vec![
            Command::Move([1.0, 0.0, 0.0]),
            Command::Rotate {
                ang: 90.0,
                axis: [0.0, 0.0, 1.0],
            },
            cmd,
            Command::MatrixReset,
        ]
    };
    let local = BoxGeom {
        point: [0.12, 0.23, 0.31],
        size: [0.41, 0.27, 0.33],
    };
    let world = BoxGeom {
        point: [0.5, 0.12, 0.31],
        size: [0.27, 0.41, 0.33],
    };
    let fill = |geom: BoxGeom, seed: Xyz| void_fill(seed, geom.point, geom.size);
    let redraw = |geom: BoxGeom| Command::RedrawBox {
        mk: MkOverride::default(),
        geom,
    };
    for limit in [BoxLimitMode::Inner, BoxLimitMode::Full] {
        let head = vec![Command::SetBoxLimitMode(limit), Command::SetMkFluid(1)];
        // The fill: seeds at the box's centre in its own coordinates.
        let mut a = lattice([0.0; 3], [1.0; 3], 0.05);
        let mut cmds = head.clone();
        cmds.extend(turned(fill(local, [0.325, 0.365, 0.475])));
        cmds.extend(turned(fill(local, [0.325, 0.365, 0.475])));
        let out = run(&mut a, &prog(cmds)).unwrap();
        let own: Vec<_> = out
            .notices
            .iter()
            .filter(|n| {
                n.message
                    .starts_with("fillbox under a rotation follows deltasph's rule")
            })
            .collect();
        assert_eq!(
            own.len(),
            1,
            "one notice for the two turned fills: {:?}",
            out.notices
        );
        assert_eq!(own[0].pos.line, 5);
        let mut b = lattice([0.0; 3], [1.0; 3], 0.05);
        let mut cmds = head.clone();
        cmds.push(fill(world, [0.635, 0.325, 0.475]));
        run(&mut b, &prog(cmds)).unwrap();
        let (fa, fb) = (nodes_of(&a, NodeType::Fluid), nodes_of(&b, NodeType::Fluid));
        assert!(fb.len() >= 192, "{limit:?}: {} nodes", fb.len());
        assert_eq!(fa, fb, "{limit:?}: fillbox");
        // The redraw: bound nodes everywhere, the box's repainted as fluid.
        let repainted = |tail: Vec<Command>| {
            let mut l = lattice([0.0; 3], [1.0; 3], 0.05);
            let mut cmds = head.clone();
            cmds.extend([
                Command::SetMkBound(0),
                Command::Redraw(MkOverride::default()),
                Command::SetMkFluid(1),
            ]);
            cmds.extend(tail);
            run(&mut l, &prog(cmds)).unwrap();
            nodes_of(&l, NodeType::Fluid)
        };
        let ra = repainted(turned(redraw(local)));
        assert_eq!(ra, repainted(vec![redraw(world)]), "{limit:?}: redrawbox");
        assert_eq!(ra, fb, "{limit:?}: redrawbox against fillbox");
    }
}

#[test]
fn a_fillbox_under_a_flattening_scale_is_an_error_naming_it() {
    let mut l = lattice([0.0; 3], [1.0; 3], 0.1);
    let p = prog(vec![
        Command::Rotate {
            ang: 10.0,
            axis: [0.0, 0.0, 1.0],
        },
        Command::Scale([1.0, 0.0, 1.0]),
        void_fill([0.5; 3], [0.1; 3], [0.8; 3]),
    ]);
    let e = run(&mut l, &p).unwrap_err().to_string();
    assert!(
        e.contains("line 3") && e.contains("fillbox") && e.contains("zero scale"),
        "{e}"
    );
}

#[test]
fn transforms_move_boxes() {
    let mut l = lattice([0.0; 3], [1.0; 3], 0.1);
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Full),
        Command::SetMkBound(0),
        Command::Move([0.3, 0.0, 0.0]),
        Command::MatrixSave,
        Command::Move([0.3, 0.0, 0.0]),
        Command::MatrixLoad,
        bx(SOLID, [0.0; 3], [0.0; 3]),
        Command::MatrixReset,
        bx(SOLID, [0.0; 3], [0.0; 3]),
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(l.node_type(l.index([3, 0, 0])), NodeType::Bound);
    assert_eq!(l.node_type(l.index([0, 0, 0])), NodeType::Bound);
    assert_eq!(count(&l, NodeType::Bound, 0), 2);
}

#[test]
fn unimplemented_commands_name_themselves() {
    let mut l = lattice([0.0; 3], [1.0; 3], 0.1);
    let p = prog(vec![
        Command::SetMkBound(0),
        Command::DrawWave {
            depth: 0.2,
            hmaxwave: 0.1,
            x0: 0.0,
            z0: 0.0,
            geom: BoxGeom {
                point: [0.0; 3],
                size: [0.5; 3],
            },
        },
    ]);
    let e = run(&mut l, &p).unwrap_err();
    assert!(
        e.to_string().contains("drawwave") && e.to_string().contains("line 2"),
        "{e}"
    );
}

#[test]
fn lines_are_drawn_within_0_6_dp() {
    // The segment (0, 0, 0)–(10, 0, 2) at dp 1 on nodes 0..=10 × 0 × 0..=2: node (x, z) is
    // drawn when its distance to the line is at most 0.6.
    let mut l = lattice([0.0; 3], [11.0, 0.0, 3.0], 1.0);
    run(
        &mut l,
        &prog(vec![
            Command::SetMkBound(1),
            Command::DrawLine([[0.0; 3], [10.0, 0.0, 2.0]]),
        ]),
    )
    .unwrap();
    let want = (0..=10)
        .flat_map(|x| (0..=2).map(move |z| (x as f64, z as f64)))
        .filter(|&(x, z)| (z - 0.2 * x).abs() / (1.0f64 + 0.04).sqrt() <= 0.6)
        .count();
    assert_eq!(count(&l, NodeType::Bound, 1), want);
}

#[test]
fn masked_prism_draws_no_interior() {
    // A 2D square prism 0..4 × 0..4 (dp 1): full mode fills its 25 nodes; hiding its top side
    // (face 3 + 2 for points 2 → 3) leaves the three other sides, 13 nodes.
    let sq = |y: f64| vec![[0.0, y, 0.0], [4.0, y, 0.0], [4.0, y, 4.0], [0.0, y, 4.0]];
    for (mask, want) in [(0u32, 25usize), (1 << 5, 13)] {
        let mut l = lattice([0.0; 3], [6.0, 0.0, 6.0], 1.0);
        let mut points = sq(-1.0);
        points.extend(sq(1.0));
        run(
            &mut l,
            &prog(vec![
                Command::SetDrawMode(DrawMode::Full),
                Command::SetMkBound(2),
                Command::DrawPrism {
                    mask,
                    points,
                    layers: Vec::new(),
                },
            ]),
        )
        .unwrap();
        assert_eq!(count(&l, NodeType::Bound, 2), want, "mask {mask}");
    }
}

#[test]
fn box_layers_move_the_drawn_faces_only() {
    // 2D, dp 0.1 from −1: the box 0..1 (grid 10..20) without its top, layers 0, 1, 2. Layer k
    // has its left and right columns at 10 − k and 20 + k over z 10 − k..=20 (the top bound
    // stays) and its bottom row at 10 − k: 3·11 + 4k − 2 nodes, 31 + 35 + 39 in all.
    let mut l = lattice([-1.0, 0.0, -1.0], [2.0, 0.0, 2.0], 0.1);
    let open = BoxFill {
        solid: false,
        faces: Faces(Faces::ALL.0 & !Faces::TOP.0),
    };
    let layers = [0.0, 1.0, 2.0]
        .map(|vdp| crate::case::commands::Layer { vdp, star: false })
        .to_vec();
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Full),
        Command::SetMkBound(0),
        Command::DrawBox {
            fill: open,
            geom: BoxGeom {
                point: [0.0, -1.0, 0.0],
                size: [1.0, 2.0, 1.0],
            },
            layers,
        },
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(count(&l, NodeType::Bound, 0), 105);
}

#[test]
fn starred_layers_draw_every_layer_and_record_only_the_starred_shapes() {
    // The open box of `box_layers_move_the_drawn_faces_only` with layers 0, 1*, 2: the same
    // 105 particles as without the star, one recorded surface (layer 1: the box grown by one
    // dp outwards, so x from −0.1 to 1.1), and one warning naming the interpretation.
    let open = BoxFill {
        solid: false,
        faces: Faces(Faces::ALL.0 & !Faces::TOP.0),
    };
    let layers = [(0.0, false), (1.0, true), (2.0, false)]
        .map(|(vdp, star)| crate::case::commands::Layer { vdp, star })
        .to_vec();
    let draw = Command::DrawBox {
        fill: open,
        geom: BoxGeom {
            point: [0.0, -1.0, 0.0],
            size: [1.0, 2.0, 1.0],
        },
        layers,
    };
    let mut l = lattice([-1.0, 0.0, -1.0], [2.0, 0.0, 2.0], 0.1);
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Full),
        Command::SetMkBound(0),
        draw.clone(),
    ]);
    let out = run(&mut l, &p).unwrap();
    assert_eq!(count(&l, NodeType::Bound, 0), 105);
    let stars: Vec<_> = out
        .notices
        .iter()
        .filter(|n| n.message.contains("marked with '*'"))
        .collect();
    assert_eq!(stars.len(), 1, "{:?}", out.notices);
    let s = shapes_of(vec![Command::SetMkBound(0), draw]);
    assert_eq!(s.len(), 1, "only the starred layer's surface");
    let xs: Vec<f64> = s[0].vertices.iter().map(|v| v[0]).collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(
        (lo + 0.1).abs() < 1e-12 && (hi - 1.1).abs() < 1e-12,
        "x {lo}..{hi}"
    );
}

#[test]
fn redraw_repaints_the_selected_nodes_with_the_current_mk() {
    let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Full),
        Command::SetMkBound(1),
        bx(SOLID, [0.05; 3], [0.2; 3]),
        Command::SetMkBound(2),
        bx(SOLID, [0.55; 3], [0.2; 3]),
        Command::SetMkFluid(4),
        Command::Redraw(MkOverride {
            mkfluid: None,
            mkbound: Some(2),
        }),
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(count(&l, NodeType::Bound, 1), 27);
    assert_eq!(count(&l, NodeType::Bound, 2), 0);
    assert_eq!(count(&l, NodeType::Fluid, 4), 27);
    // `setmkvoid` + `redraw`: everything drawn so far is erased.
    let p = prog(vec![
        Command::SetMkVoid,
        Command::Redraw(MkOverride::default()),
    ]);
    run(&mut l, &p).unwrap();
    assert_eq!(count(&l, NodeType::Void, 0), l.len());
}

fn sphere(mask: u32) -> Command {
    Command::DrawSphere {
        radius: 0.4,
        center: [0.75; 3],
        mask,
        layers: Vec::new(),
    }
}

#[test]
fn sphere_mask_1_in_full_mode_draws_the_whole_sphere() {
    let drawn = |mask| {
        let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
        let p = prog(vec![
            Command::SetDrawMode(DrawMode::Full),
            Command::SetMkBound(0),
            sphere(mask),
        ]);
        run(&mut l, &p).unwrap();
        count(&l, NodeType::Bound, 0)
    };
    assert!(drawn(0) > 0);
    assert_eq!(drawn(1 << 1), drawn(0));
}

#[test]
fn other_sphere_masks_are_refused() {
    for (mode, mask) in [(DrawMode::Face, 1 << 1), (DrawMode::Full, 1 << 2)] {
        let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
        let p = prog(vec![
            Command::SetDrawMode(mode),
            Command::SetMkBound(0),
            sphere(mask),
        ]);
        let e = run(&mut l, &p).unwrap_err().to_string();
        assert!(e.contains("drawsphere") && e.contains("mask"), "{e}");
    }
}

/// The nodes a `drawcylinder` of `radius` along x from 0.25 to 1.25 through y = z = 0.75 draws
/// (dp 0.1: axis nodes 3..=13 on the lattice line (8, 8)) under `mask` in face mode.
fn cylinder_nodes(radius: f64, mask: u32) -> usize {
    let mut l = lattice([-0.05; 3], [1.5; 3], 0.1);
    let p = prog(vec![
        Command::SetDrawMode(DrawMode::Face),
        Command::SetMkBound(0),
        Command::DrawCylinder {
            radius,
            mask,
            axis: [[0.25, 0.75, 0.75], [1.25, 0.75, 0.75]],
            layers: Vec::new(),
        },
    ]);
    run(&mut l, &p).unwrap();
    count(&l, NodeType::Bound, 0)
}

#[test]
fn cylinder_radii_are_rounded_to_whole_dp() {
    // Radius 1 dp with the first cap hidden: the 8 nodes around the axis (ρ = 1 and √2) in
    // each of the 11 slices, and the axis node of the second cap.
    assert_eq!(cylinder_nodes(0.1, 1 << 1), 11 * 8 + 1);
    // 0.5 dp is drawn as 1 dp (the exact radius would give 5 nodes per slice, ρ = 0 and 1).
    assert_eq!(cylinder_nodes(0.05, 1 << 1), 11 * 8 + 1);
    assert_eq!(cylinder_nodes(0.375, 0), cylinder_nodes(0.4, 0));
    assert_ne!(cylinder_nodes(0.375, 0), cylinder_nodes(0.33, 0));
}

/// The surfaces of the one `shapeout` of `cmds` (which must end with it).
fn shapes_of(cmds: Vec<Command>) -> Vec<surface::Surface> {
    let mut l = lattice([-0.5; 3], [1.5; 3], 0.1);
    let mut cmds = cmds;
    cmds.push(Command::ShapeOut {
        file: "s".into(),
        reset: true,
        format: crate::case::commands::ShapeFormat::Vtk,
        savenormal: None,
    });
    let out = run(&mut l, &prog(cmds)).unwrap();
    assert_eq!(out.shape_files.len(), 1);
    assert_eq!(out.shape_files[0].name, "s_Actual");
    out.shape_files[0].surfaces.clone().unwrap()
}

#[test]
fn box_shape_faces_point_out_unless_inverted() {
    let fill = BoxFill {
        solid: false,
        faces: Faces::BOTTOM | Faces::LEFT,
    };
    for (invert, sign) in [(false, -1.0), (true, 1.0)] {
        let s = shapes_of(vec![
            Command::SetMkBound(2),
            Command::SetNormalInvert(invert),
            bx(fill, [0.0; 3], [1.0; 3]),
        ]);
        assert_eq!(s.len(), 1);
        assert_eq!((s[0].kind, s[0].mk), (NodeType::Bound, 2));
        assert_eq!(s[0].polygons.len(), 2);
        assert_eq!(s[0].vertices.len(), 6);
        let normals: Vec<Xyz> = (0..2).map(|i| s[0].normal(i)).collect();
        assert!(normals.contains(&[sign, 0.0, 0.0]), "{normals:?}");
        assert!(normals.contains(&[0.0, 0.0, sign]), "{normals:?}");
    }
}

#[test]
fn extrusion_layers_move_the_strips_along_segment_cross_extrude() {
    let s = shapes_of(vec![
        Command::SetMkBound(0),
        Command::DrawExtrude {
            closed: false,
            points: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
            extrude: [0.0, 1.0, 0.0],
            layers: vec![Layer {
                vdp: -0.5,
                star: false,
            }],
        },
    ]);
    // x̂ × ŷ = ẑ: the strip faces up and the layer -0.5 moves it dp/2 down.
    assert_eq!(s[0].normal(0), [0.0, 0.0, 1.0]);
    assert!(s[0].vertices.iter().all(|v| (v[2] + 0.05).abs() < 1e-12));
}

/// A sphere of radius 0.2 at (0.5, 0.5, 0.5), the shape tests' primitive.
fn small_sphere() -> Command {
    Command::DrawSphere {
        radius: 0.2,
        center: [0.5; 3],
        mask: 0,
        layers: Vec::new(),
    }
}

#[test]
fn a_sphere_records_its_shape_and_an_empty_shapeout_is_not_written() {
    let mut l = lattice([-0.5; 3], [1.5; 3], 0.1);
    let sphere = small_sphere();
    let p = prog(vec![
        Command::SetMkFluid(0),
        sphere,
        Command::SetShapeMode(ShapeMode::ACTUAL | ShapeMode::BOUND),
        Command::ShapeOut {
            file: "b".into(),
            reset: false,
            format: crate::case::commands::ShapeFormat::Vtk,
            savenormal: None,
        },
        Command::SetShapeMode(ShapeMode::ACTUAL | ShapeMode::FLUID),
        Command::ShapeOut {
            file: "f".into(),
            reset: false,
            format: crate::case::commands::ShapeFormat::Vtk,
            savenormal: None,
        },
    ]);
    let r = run(&mut l, &p).unwrap();
    let e = r.shape_files[0].surfaces.clone().unwrap_err().to_string();
    assert!(e.contains("no shape"), "no boundary shape: {e}");
    assert!(r.notices[0].message.contains("b_Actual.vtk is not written"));
    let s = r.shape_files[1].surfaces.as_ref().unwrap();
    assert_eq!((s[0].polygons.len(), s[0].vertices.len()), (576, 554));
}

#[test]
fn setdpctes_sets_the_sides_of_recorded_spheres_and_cylinders() {
    let mut l = lattice([-0.5; 3], [1.5; 3], 0.1);
    let sphere = small_sphere();
    let cylinder = Command::DrawCylinder {
        radius: 0.2,
        mask: 0,
        axis: [[0.5, 0.5, 0.0], [0.5, 0.5, 1.0]],
        layers: Vec::new(),
    };
    let shapeout = |file: &str| Command::ShapeOut {
        file: file.into(),
        reset: true,
        format: crate::case::commands::ShapeFormat::Vtk,
        savenormal: None,
    };
    let ctes = crate::case::commands::DpCtes {
        ctespherenumsides: Some(12),
        ctecylindernumsides: Some(8),
        ..Default::default()
    };
    let p = prog(vec![
        Command::SetMkBound(0),
        Command::DpCtesSave,
        Command::SetDpCtes(ctes),
        sphere.clone(),
        cylinder.clone(),
        shapeout("a"),
        Command::DpCtesLoad,
        sphere.clone(),
        shapeout("b"),
        Command::SetDpCtes(ctes),
        Command::DpCtesReset,
        cylinder,
        shapeout("c"),
    ]);
    let r = run(&mut l, &p).unwrap();
    let counts: Vec<Vec<usize>> = r
        .shape_files
        .iter()
        .map(|f| {
            f.surfaces
                .as_ref()
                .unwrap()
                .iter()
                .map(|s| s.polygons.len())
                .collect()
        })
        .collect();
    // 12 × 12 sphere faces, 8 + 2·8 cylinder faces; then GenCase's 24 again.
    assert_eq!(counts, [vec![144, 24], vec![576], vec![72]]);
}

/// A 2D open extrusion along y of the profile (0, 0.75) → (0, 0) → (0.875, 0) (x, z).
fn l_profile(layers: Vec<Layer>) -> Command {
    Command::DrawExtrude {
        closed: false,
        points: vec![[0.0, -1.0, 0.75], [0.0, -1.0, 0.0], [0.875, -1.0, 0.0]],
        extrude: [0.0, 2.0, 0.0],
        layers,
    }
}

fn near(p: Xyz, q: Xyz) -> bool {
    p.iter().zip(q).all(|(a, b)| (a - b).abs() < 1e-12)
}

#[test]
fn free_extrusion_puts_particles_on_the_profile_and_frees_the_nodes_near_them() {
    // dp 0.125, nodes at −0.0625 + 0.125 i (x: 8 nodes to 0.8125, z: 4 to 0.3125), never on
    // the profile; the lattice's cells reach x = 0.875 and z = 0.375.
    let mut l = lattice([-0.0625, 0.0, -0.0625], [1.0, 0.0, 0.5], 0.125);
    assert_eq!(l.dims, [8, 1, 4]);
    let p = prog(vec![
        Command::SetFrDrawMode(true),
        Command::SetMkBound(4),
        l_profile(Vec::new()),
        Command::SetFrDrawMode(false),
        Command::SetMkFluid(1),
        Command::FillPoint {
            seed: [0.5, 0.0, 0.25],
            mode: ModeFill::VOID,
            mk: MkOverride::default(),
        },
    ]);
    let out = run(&mut l, &p).unwrap();
    // Wall 6 intervals (its points from 0.5 up lie above the cells and are dropped), floor 7:
    // 4 + 7 points, the corner once.
    let at = |i: usize| out.free[i].pos;
    assert_eq!(out.free.len(), 11);
    assert!(out
        .free
        .iter()
        .all(|f| (f.kind, f.mk) == (NodeType::Bound, 4)));
    assert!(near(at(0), [0.0, 0.0, 0.375]) && near(at(3), [0.0; 3]));
    assert!(near(at(4), [0.125, 0.0, 0.0]) && near(at(10), [0.875, 0.0, 0.0]));
    // The nodes the free particles painted are void again, none is left within 0.75 dp of a
    // free particle, and the fill, stopped by the painted nodes, stayed inside the profile.
    assert_eq!(count(&l, NodeType::Bound, 4), 0);
    for idx in 0..l.len() {
        if l.node_type(idx) == NodeType::Void {
            continue;
        }
        let at = l.position(l.node(idx));
        for f in &out.free {
            let d = ((at[0] - f.pos[0]).powi(2) + (at[2] - f.pos[2]).powi(2)).sqrt();
            assert!(d >= 0.75 * 0.125, "node {at:?} is {d} from {:?}", f.pos);
        }
        assert!(at[0] > 0.0 && at[2] > 0.0, "the fill leaked to {at:?}");
    }
    // x from 0.1875 (0.0625 is 0.71 dp from the wall) to 0.8125, z 0.1875 and 0.3125.
    assert_eq!(count(&l, NodeType::Fluid, 1), 6 * 2);
}

#[test]
fn free_extrusion_layers_are_offset_along_the_strip_normals() {
    let mut l = lattice([-0.5625, 0.0, -0.5625], [1.0, 0.0, 0.5], 0.125);
    let layers = vec![
        Layer {
            vdp: 0.0,
            star: false,
        },
        Layer {
            vdp: -1.0,
            star: false,
        },
    ];
    let p = prog(vec![
        Command::SetFrDrawMode(true),
        Command::SetMkBound(0),
        l_profile(layers),
    ]);
    let out = run(&mut l, &p).unwrap();
    // Layer −1 (the strips' normals are +x and +z): the wall at x = −0.125 from z = 0.75 to the
    // mitred corner (−0.125, −0.125), 7 intervals (three points above the cells, which end at
    // z = 0.375), the floor at z = −0.125 to x = 0.875, 8 intervals.
    assert_eq!(out.free.len(), 11 + 13);
    let at = |i: usize| out.free[11 + i].pos;
    assert!(near(at(0), [-0.125, 0.0, 0.375]), "{:?}", at(0));
    assert!(near(at(4), [-0.125, 0.0, -0.125]), "{:?}", at(4));
    assert!(near(at(12), [0.875, 0.0, -0.125]), "{:?}", at(12));
}

#[test]
fn free_boxes_under_a_rotation_are_their_own_grid_turned() {
    // The same boxes drawn untransformed, then under a move and a turn about (1, 2, 3): the
    // turned particles are the untransformed ones turned, one for one (a turn keeps every edge's
    // length, so its grid, and each layer's offset).
    let geom = ([0.3, 0.2, 0.25], [0.52, 0.33, 0.41]);
    let faces = BoxFill {
        solid: false,
        faces: Faces::LEFT | Faces::TOP | Faces::BACK,
    };
    let layered = |fill: BoxFill| Command::DrawBox {
        fill,
        geom: BoxGeom {
            point: geom.0,
            size: geom.1,
        },
        layers: [0.0, 1.0, -2.0]
            .iter()
            .map(|&vdp| Layer { vdp, star: false })
            .collect(),
    };
    let m = Affine::translation([1.0; 3]).then_local(&Affine::rotation(25.0, [1.0, 2.0, 3.0]));
    for (what, cmd) in [
        ("solid", bx(SOLID, geom.0, geom.1)),
        ("faces with layers", layered(faces)),
    ] {
        let draw = |turn: bool| {
            let mut l = lattice([-1.0; 3], [3.0; 3], 0.1);
            let mut cmds = vec![Command::SetFrDrawMode(true), Command::SetMkBound(0)];
            if turn {
                cmds.push(Command::Move([1.0; 3]));
                cmds.push(Command::Rotate {
                    ang: 25.0,
                    axis: [1.0, 2.0, 3.0],
                });
            }
            cmds.push(cmd.clone());
            let out = run(&mut l, &prog(cmds)).unwrap();
            let own = out.notices.iter().any(|n| {
                n.message
                    .contains("drawbox under a rotation follows deltasph's rule")
            });
            assert_eq!(own, turn, "{what}: {:?}", out.notices);
            out.free.iter().map(|f| f.pos).collect::<Vec<Xyz>>()
        };
        let (plain, turned) = (draw(false), draw(true));
        // 6 × 4 × 5 nodes (0.52, 0.33, 0.41 at dp 0.1); the faces: three layers of three faces.
        if what == "solid" {
            assert_eq!(plain.len(), 6 * 4 * 5, "{what}");
        } else {
            assert!(plain.len() > 3 * 40, "{what}: {}", plain.len());
        }
        assert_eq!(turned.len(), plain.len(), "{what}");
        for (a, b) in plain.iter().zip(&turned) {
            let want = m.apply(*a);
            assert!(
                (0..3).all(|k| (want[k] - b[k]).abs() < 1e-12),
                "{what}: {a:?} turns to {want:?}, drawn at {b:?}"
            );
        }
    }
}

#[test]
fn a_free_box_of_a_2d_case_turns_in_its_plane() {
    // A quarter of the way round y: the x–z rectangle 0.4 × 0.3 turned 30°, its 5 × 4 grid
    // (faces: the 14 points of its outline) on the plane y = 0.
    let mut l = lattice([-1.0, 0.0, -1.0], [1.0, 0.0, 1.0], 0.1);
    let faces = BoxFill {
        solid: false,
        faces: Faces::ALL,
    };
    for (fill, n) in [(SOLID, 20), (faces, 14)] {
        let p = prog(vec![
            Command::SetFrDrawMode(true),
            Command::SetMkBound(0),
            Command::Rotate {
                ang: 30.0,
                axis: [0.0, 1.0, 0.0],
            },
            bx(fill, [0.0, -0.5, 0.0], [0.4, 1.0, 0.3]),
        ]);
        let out = run(&mut l, &p).unwrap();
        let pts: Vec<Xyz> = out.free.iter().map(|f| f.pos).collect();
        assert_eq!(pts.len(), n, "{fill:?}");
        let back = Affine::rotation(-30.0, [0.0, 1.0, 0.0]);
        for x in &pts {
            assert_eq!(x[1], 0.0);
            let q = back.apply(*x);
            assert!(
                (-1e-12..=0.4 + 1e-12).contains(&q[0]) && (-1e-12..=0.3 + 1e-12).contains(&q[2]),
                "{fill:?}: {x:?} is off the rectangle"
            );
        }
    }
}

#[test]
fn free_drawing_of_other_primitives_is_refused_naming_the_command() {
    let faces = BoxFill {
        solid: false,
        faces: Faces::ALL,
    };
    // A face box of a 2D case turned out of its plane.
    let mut plane = lattice([0.0, 0.0, 0.0], [1.0, 0.0, 1.0], 0.1);
    let p = prog(vec![
        Command::SetFrDrawMode(true),
        Command::SetMkBound(0),
        Command::Rotate {
            ang: 20.0,
            axis: [0.0, 0.0, 1.0],
        },
        bx(faces, [0.1; 3], [0.5; 3]),
    ]);
    let e = run(&mut plane, &p).unwrap_err().to_string();
    assert!(
        e.contains("drawbox") && e.contains("line 4") && e.contains("out of the x-z plane"),
        "{e}"
    );
    let mut l = lattice([0.0; 3], [1.0; 3], 0.1);
    // A sphere in the default (solid) draw mode.
    let p = prog(vec![
        Command::SetFrDrawMode(true),
        Command::SetMkBound(0),
        Command::DrawSphere {
            radius: 0.3,
            center: [0.5; 3],
            mask: 0,
            layers: Vec::new(),
        },
    ]);
    let e = run(&mut l, &p).unwrap_err().to_string();
    assert!(
        e.contains("drawsphere") && e.contains("free drawing"),
        "{e}"
    );
}
