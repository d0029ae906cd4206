//! Runs the command program on the lattice: the mk and draw-mode state, the transform matrix,
//! and the rasterisation of each primitive (where lattice nodes overlap, the last command wins).
//!
//! The rules are reverse-engineered from GenCase v5.0 outputs; each primitive's module states
//! its rule and the evidence. Commands without an implementation stop the run with
//! [`GenError::Unimplemented`] naming the command and its line.
//!
//! Draw mode `wire` draws the edges of a primitive's faces ([`wire`]); the primitives without
//! a defined edge set stop with an `Unimplemented` error naming the command.
//!
//! In free drawing mode (`setfrdrawmode`, see [`free`]) a drawing command puts its particles on
//! the geometry instead of painting the lattice; only the primitives [`free`] implements are
//! accepted, the others stop with an `Unimplemented` error naming the command.
//!
//! While `drawshapes` is on (the default), drawing commands also record their surfaces for
//! `shapeout` ([`surface`]; boxes and open extrusions here, the other primitives in
//! [`polygons`], meshes as read, bathymetries as triangulated in [`bathymetry`]); a command
//! whose shape is not implemented records why, and only a `shapeout` file that would hold it
//! carries that `Unimplemented` error, with a warning (so cases whose shape files are debugging
//! output still generate).

mod advanced;
pub mod bathymetry;
mod boxes;
mod csvgrid;
mod ellipsoid;
mod fill;
pub mod free;
pub mod matrix;
pub mod mesh;
mod polygons;
mod redraw;
mod shapes;
pub mod surface;
mod wire;

use crate::case::commands::{BoxGeom, BoxLimitMode};
use crate::case::commands::{
    Command, CommandAt, DrawMode, Layer, MkOverride, NodeType, ShapeMode, Xyz,
};
use matrix::Affine;
use surface::{Recorded, ShapeFile, Surface};

use super::lattice::Lattice;
use super::GenError;

/// An inclusive range of node indices on one axis (may reach outside the lattice).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Span {
    lo: i64,
    hi: i64,
}

/// Writes nodes with one type and mk.
pub(crate) struct Painter<'a> {
    lat: &'a mut Lattice,
    paint: (NodeType, u16),
}

impl Painter<'_> {
    /// The nearest node index of world coordinate `x` on axis `a`, ties going up: `⌊g + ½⌋`.
    fn snap(&self, a: usize, x: f64) -> i64 {
        (self.lat.grid_coord(a, x) + 0.5).floor() as i64
    }

    /// The snapped node range of world bounds `lo..hi` on axis `a`.
    fn snap_range(&self, a: usize, lo: f64, hi: f64) -> Span {
        Span {
            lo: self.snap(a, lo),
            hi: self.snap(a, hi),
        }
    }

    /// Paints one node.
    fn paint_index(&mut self, idx: usize) {
        self.lat.set(idx, self.paint.0, self.paint.1);
    }

    /// Paints every node of a box of spans, clipped to the lattice.
    fn paint_span(&mut self, span: [Span; 3]) {
        let d = self.lat.dims;
        let r: [(usize, usize); 3] = std::array::from_fn(|a| {
            let lo = span[a].lo.max(0);
            let hi = span[a].hi.min(d[a] as i64 - 1);
            (lo as usize, (hi + 1).max(lo) as usize)
        });
        for i in r[0].0..r[0].1 {
            for j in r[1].0..r[1].1 {
                let base = self.lat.index([i, j, 0]);
                for k in r[2].0..r[2].1 {
                    self.lat.set(base + k, self.paint.0, self.paint.1);
                }
            }
        }
    }
}

/// The mk state: what drawing writes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MkState {
    current: NodeType,
    mkfluid: u32,
    mkbound: u32,
}

/// Everything `statesave` saves.
#[derive(Debug, Clone, PartialEq)]
struct State {
    mk: MkState,
    mode: DrawMode,
    matrix: Affine,
    drawpoints: bool,
    free: bool,
    boxlimit: BoxLimitMode,
    drawshapes: bool,
    invert: bool,
    shape_mode: ShapeMode,
    sides: polygons::Sides,
}

impl Default for State {
    fn default() -> Self {
        State {
            mk: MkState {
                current: NodeType::Void,
                mkfluid: 0,
                mkbound: 0,
            },
            mode: DrawMode::Solid,
            matrix: Affine::IDENTITY,
            drawpoints: true,
            free: false,
            boxlimit: BoxLimitMode::Inner,
            drawshapes: true,
            invert: false,
            shape_mode: ShapeMode::ACTUAL | ShapeMode::BOUND,
            sides: polygons::Sides::default(),
        }
    }
}

/// GenCase's name of a command, for messages.
pub fn command_name(c: &Command) -> &'static str {
    use Command as C;
    match c {
        C::SetMkFluid(_) => "setmkfluid",
        C::SetMkBound(_) => "setmkbound",
        C::SetMkVoid => "setmkvoid",
        C::SetMkNextFluid(_) => "setmknextfluid",
        C::SetMkNextBound(_) => "setmknextbound",
        C::SetMkNextAuto(_) => "setmknextauto",
        C::SetMkBackFluid(_) => "setmkbackfluid",
        C::SetMkBackBound(_) => "setmkbackbound",
        C::SetMkBackVoid => "setmkbackvoid",
        C::SetMkBackClear => "setmkbackclear",
        C::MkSave => "mksave",
        C::MkLoad => "mkload",
        C::SetDrawMode(_) => "setdrawmode",
        C::SetShapeMode(_) => "setshapemode",
        C::SetBoxLimitMode(_) => "setboxlimitmode",
        C::SetFrDrawMode(_) => "setfrdrawmode",
        C::SetNormalInvert(_) => "setnormalinvert",
        C::SetActive { .. } => "setactive",
        C::SetPattern(_) => "setpattern",
        C::SetDpCtes(_) => "setdpctes",
        C::ResetDraw => "resetdraw",
        C::StateSave => "statesave",
        C::StateLoad => "stateload",
        C::MatrixSave => "matrixsave",
        C::MatrixLoad => "matrixload",
        C::MatrixReset => "matrixreset",
        C::DpCtesSave => "dpctessave",
        C::DpCtesLoad => "dpctesload",
        C::DpCtesReset => "dpctesreset",
        C::ClipReset => "clipreset",
        C::ClipDomain { .. } => "clipdomain",
        C::ClipPlane(_) => "clipplane",
        C::ClipBox { .. } => "clipbox",
        C::Move(_) => "move",
        C::Scale(_) => "scale",
        C::Rotate { .. } => "rotate",
        C::RotateLine { .. } => "rotateline",
        C::RotateAdv { .. } => "rotateadv",
        C::DrawPoint(_) => "drawpoint",
        C::DrawPoints(_) => "drawpoints",
        C::SetLineBegin(_) => "setlinebegin",
        C::DrawLineTo(_) => "drawlineto",
        C::DrawLine(_) => "drawline",
        C::DrawLines(_) => "drawlines",
        C::DrawTriangle(_) => "drawtriangle",
        C::DrawTriangles(_) => "drawtriangles",
        C::DrawQuadri(_) => "drawquadri",
        C::DrawTrianglesStrip(_) => "drawtrianglesstrip",
        C::DrawTrianglesFan(_) => "drawtrianglesfan",
        C::DrawPolygon(_) => "drawpolygon",
        C::DrawFigure(_) => "drawfigure",
        C::DrawPyramid { .. } => "drawpyramid",
        C::DrawPrism { .. } => "drawprism",
        C::DrawBox { .. } => "drawbox",
        C::DrawBeach { .. } => "drawbeach",
        C::DrawExtrude { .. } => "drawextrude",
        C::DrawSphere { .. } => "drawsphere",
        C::DrawEllipsoid { .. } => "drawellipsoid",
        C::DrawCylinder { .. } => "drawcylinder",
        C::DrawWave { .. } => "drawwave",
        C::DrawFile(f) => match f.format {
            crate::case::commands::MeshFormat::Stl => "drawfilestl",
            crate::case::commands::MeshFormat::Ply => "drawfileply",
            crate::case::commands::MeshFormat::Vtk => "drawfilevtk",
            crate::case::commands::MeshFormat::Obj => "drawfileobj",
        },
        C::DrawFileVtm { .. } => "drawfilevtm",
        C::DrawFileCsv { .. } => "drawfilecsv",
        C::DrawBathymetry(_) => "drawbathymetry",
        C::FillVoidPoint(_) => "fillvoidpoint",
        C::FillPoint { .. } => "fillpoint",
        C::FillBox { .. } => "fillbox",
        C::FillFigure { .. } => "fillfigure",
        C::FillPrism { .. } => "fillprism",
        C::Redraw(_) => "redraw",
        C::RedrawBox { .. } => "redrawbox",
        C::RedrawNear(_) => "redrawnear",
        C::RedrawNearBox { .. } => "redrawnearbox",
        C::ShapeOut { .. } => "shapeout",
        C::CellsOut { .. } => "cellsout",
        C::PointsMkOut { .. } => "pointsmkout",
        C::DebugOut => "debugout",
        C::Printf(_) => "printf",
    }
}

/// What running a program leaves besides the lattice.
#[derive(Debug, Clone, Default)]
pub struct RunOutput {
    /// Warnings about commands that ran but did nothing useful.
    pub notices: Vec<Notice>,
    /// The files `shapeout` asked for, in order.
    pub shape_files: Vec<ShapeFile>,
    /// The particles of free drawing, in drawing order ([`free`]); the lattice nodes next to
    /// them are void.
    pub free: Vec<free::FreeParticle>,
    /// The debug files `drawbathymetry` asked for ([`bathymetry`]), in order.
    pub debug_files: Vec<bathymetry::DebugFile>,
    /// The `MkCells` files `cellsout` asked for, in order, then the final lattice's (named
    /// `MkCells`, for `-save:vtkcells`).
    pub cells_files: Vec<crate::gencase::mkcells::CellsFile>,
}

/// Runs `program` on `lat`.
pub fn run(lat: &mut Lattice, program: &[CommandAt]) -> Result<RunOutput, GenError> {
    let mut notices = Vec::new();
    let mut shape_files = Vec::new();
    let mut recorded: Vec<Recorded> = Vec::new();
    let mut st = State::default();
    let mut saved_state: Vec<State> = Vec::new();
    let mut saved_matrix: Vec<Affine> = Vec::new();
    let mut saved_mk = st.mk;
    let mut saved_sides: Vec<polygons::Sides> = Vec::new();
    let mut free_particles = free::FreeParticles::new(lat.dp);
    let mut debug_files = Vec::new();
    let mut cells_files = Vec::new();
    let mut bathymetries = 0;
    for at in program {
        if layers_of(&at.command).iter().any(|l| l.star)
            && !notices
                .iter()
                .any(|n: &Notice| n.message.starts_with(STAR_NOTICE))
        {
            notices.push(star_notice(at));
        }
        let unimpl = |why: &str| GenError::Unimplemented {
            command: command_name(&at.command),
            pos: at.pos,
            path: at.path.clone(),
            why: why.to_string(),
        };
        let invalid = |message: &str| GenError::Invalid {
            pos: at.pos,
            path: at.path.clone(),
            message: format!("{}: {message}", command_name(&at.command)),
        };
        if at.command.draws() {
            if st.free {
                free_draw(
                    lat,
                    &st,
                    at,
                    &mut recorded,
                    &mut free_particles,
                    &mut notices,
                )?;
                continue;
            }
            if st.mode == DrawMode::Wire {
                wire::check(&at.command).map_err(|w| unimpl(&w))?;
                if !notices.iter().any(|n| n.message.starts_with(wire::NOTICE)) {
                    notices.push(Notice {
                        pos: at.pos,
                        path: at.path.clone(),
                        message: wire::NOTICE.to_string(),
                    });
                }
            }
        }
        use Command as C;
        match &at.command {
            C::SetMkFluid(m) => st.mk = mk_set(st.mk, NodeType::Fluid, *m),
            C::SetMkBound(m) => st.mk = mk_set(st.mk, NodeType::Bound, *m),
            C::SetMkVoid => st.mk.current = NodeType::Void,
            C::SetMkNextFluid(next) => {
                st.mk = mk_set(st.mk, NodeType::Fluid, st.mk.mkfluid + u32::from(*next))
            }
            C::SetMkNextBound(next) => {
                st.mk = mk_set(st.mk, NodeType::Bound, st.mk.mkbound + u32::from(*next))
            }
            C::SetMkNextAuto(false) | C::SetMkBackClear => {}
            C::MkSave => saved_mk = st.mk,
            C::MkLoad => st.mk = saved_mk,
            C::SetDrawMode(m) => st.mode = *m,
            C::SetFrDrawMode(f) => st.free = *f,
            C::SetBoxLimitMode(m) => st.boxlimit = *m,
            C::SetActive {
                drawpoints,
                drawshapes,
                ..
            } => {
                if let Some(d) = drawpoints {
                    st.drawpoints = *d;
                }
                if let Some(d) = drawshapes {
                    st.drawshapes = *d;
                }
            }
            C::ResetDraw => {
                st.drawpoints = true;
                recorded.clear();
            }
            C::SetShapeMode(m) => st.shape_mode = *m,
            C::SetNormalInvert(b) => st.invert = *b,
            C::ShapeOut {
                file,
                reset,
                format,
                ..
            } => {
                let mut files = surface::shapeout(file, st.shape_mode, &recorded);
                if *format != crate::case::commands::ShapeFormat::Vtk {
                    for f in &mut files {
                        f.surfaces = Err(unimpl("only format=\"vtk\" shape files are written"));
                    }
                }
                for f in &mut files {
                    let why = match &f.surfaces {
                        Err(e) => e.to_string(),
                        Ok(s) if s.iter().all(|s| s.polygons.is_empty()) => {
                            // GenCase: "EMPTY FILE NOT SAVED".
                            f.surfaces = Err(unimpl("no shape was recorded"));
                            "it holds no shape".to_string()
                        }
                        Ok(_) => continue,
                    };
                    notices.push(Notice {
                        pos: at.pos,
                        path: at.path.clone(),
                        message: format!("shapeout: {}.vtk is not written: {why}", f.name),
                    });
                }
                shape_files.extend(files);
                if *reset {
                    recorded.clear();
                }
            }
            C::StateSave => saved_state.push(st.clone()),
            C::StateLoad => {
                if let Some(s) = saved_state.last() {
                    st = s.clone();
                }
            }
            C::MatrixSave => saved_matrix.push(st.matrix),
            C::MatrixLoad => {
                if let Some(m) = saved_matrix.last() {
                    st.matrix = *m;
                }
            }
            C::MatrixReset => st.matrix = Affine::IDENTITY,
            C::Move(v) => st.matrix = st.matrix.then_local(&Affine::translation(*v)),
            C::Scale(s) => st.matrix = st.matrix.then_local(&Affine::scaling(*s)),
            C::Rotate { ang, axis } => {
                st.matrix = st.matrix.then_local(&Affine::rotation(*ang, *axis))
            }
            // GenCase turns `rotateline` clockwise about the line's direction (left hand):
            // the five CasePointline cases rotate a box by 81.47° about +y and GenCase's
            // .bi4 has it above the pivot, where the right-hand rule would put it below.
            C::RotateLine { ang, line } => {
                let [p, q] = *line;
                let axis = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
                let m = Affine::translation(p)
                    .then_local(&Affine::rotation(-*ang, axis))
                    .then_local(&Affine::translation(p.map(|v| -v)));
                st.matrix = st.matrix.then_local(&m);
            }
            C::SetDpCtes(c) => {
                let count = |v: Option<u32>, old: usize| v.map_or(old, |n| (n as usize).max(3));
                st.sides.sphere = count(c.ctespherenumsides, st.sides.sphere);
                st.sides.cylinder = count(c.ctecylindernumsides, st.sides.cylinder);
            }
            C::DpCtesSave => saved_sides.push(st.sides),
            C::DpCtesLoad => {
                if let Some(s) = saved_sides.last() {
                    st.sides = *s;
                }
            }
            C::DpCtesReset => st.sides = polygons::Sides::default(),
            // No effect on the particles: shapes, normals, output files and messages.
            C::CellsOut { file, mk } => {
                let keep = |t: NodeType, m: u16| redraw::selects(mk, t, m);
                let name = format!("{file}_MkCells");
                cells_files.push(crate::gencase::mkcells::CellsFile::of(name, lat, &keep));
            }
            C::ClipReset | C::PointsMkOut { .. } | C::DebugOut | C::Printf(_) => {}
            C::DrawBox { fill, geom, layers } => {
                if st.drawshapes {
                    let s = box_surfaces(&st, lat.dp, *fill, geom, layers);
                    let s = s.map(|v| v.into_iter().map(|s| on_lattice(lat, s)).collect());
                    record(&mut recorded, &st, s, &unimpl);
                }
                let offsets = layer_offsets(layers).map_err(|w| unimpl(&w))?;
                if !st.matrix.is_axis_aligned() {
                    if st.drawpoints {
                        let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                        for v in offsets {
                            let c = rotated_layer_corners(&st.matrix, *fill, geom, v * p.lat.dp)
                                .map(|x| shapes::grid(p.lat, &Affine::IDENTITY, x));
                            let shape = if st.mode == DrawMode::Wire {
                                wire::box_shape(&c, *fill)
                            } else {
                                shapes::box_shape(c, *fill)
                            };
                            shapes::draw(&mut p, &shape, st.mode);
                        }
                    }
                } else if st.drawpoints {
                    let (lo, hi) = world_box(&st.matrix, geom);
                    let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                    for v in offsets {
                        let (lo, hi) = boxes::layer_bounds(*fill, lo, hi, v * p.lat.dp);
                        boxes::draw_box(&mut p, st.mode, *fill, lo, hi);
                    }
                }
            }
            C::FillBox {
                seed,
                mode,
                mk,
                geom,
            } => {
                check_modefill(*mode).map_err(|w| unimpl(&w))?;
                let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                let region = fill::Region::of_box(&p, &st.matrix, geom, st.boxlimit)
                    .map_err(|w| invalid(&w))?;
                rotated_box_notice(&mut notices, at, &region);
                let outcome = fill::flood(&mut p, st.matrix.apply(*seed), *mode, mk, &region);
                notices.extend(fill_notice(at, *seed, outcome, false));
            }
            C::FillPoint { seed, mode, mk } => {
                check_modefill(*mode).map_err(|w| unimpl(&w))?;
                let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                let outcome = fill::flood(
                    &mut p,
                    st.matrix.apply(*seed),
                    *mode,
                    mk,
                    &fill::Region::whole(),
                );
                notices.extend(fill_notice(at, *seed, outcome, true));
            }
            C::FillVoidPoint(seed) => {
                let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                let mode = crate::case::commands::ModeFill::VOID;
                let outcome = fill::flood(
                    &mut p,
                    st.matrix.apply(*seed),
                    mode,
                    &MkOverride::default(),
                    &fill::Region::whole(),
                );
                notices.extend(fill_notice(at, *seed, outcome, true));
            }
            C::Redraw(sel) => {
                let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                redraw::redraw(&mut p, sel, None);
            }
            C::RedrawBox { mk, geom } => {
                let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                let region = fill::Region::of_box(&p, &st.matrix, geom, st.boxlimit)
                    .map_err(|w| invalid(&w))?;
                rotated_box_notice(&mut notices, at, &region);
                redraw::redraw(&mut p, mk, Some(&region));
            }
            C::RedrawNear(r) => {
                let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                redraw::redraw_near(&mut p, r, None);
            }
            C::RedrawNearBox { near, geom } => {
                let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                let region = fill::Region::of_box(&p, &st.matrix, geom, st.boxlimit)
                    .map_err(|w| invalid(&w))?;
                rotated_box_notice(&mut notices, at, &region);
                redraw::redraw_near(&mut p, near, Some(&region));
            }
            C::DrawFile(f) => {
                let clip =
                    |t: &_| matches!(t, crate::case::commands::FileTransform::ClipDomain { .. });
                if f.transforms.iter().any(clip) {
                    return Err(unimpl("<clipdomain> is not implemented"));
                }
                if st.drawpoints || st.drawshapes {
                    let cells = match f.polyselec {
                        Some(sel) => mesh::load_selected(f, &st.matrix, sel),
                        None => mesh::load(f, &st.matrix).map(mesh::SelectedCells::mesh),
                    }
                    .map_err(|e| GenError::Invalid {
                        pos: at.pos,
                        path: at.path.clone(),
                        message: format!(
                            "{}: cannot load the mesh: {e}",
                            command_name(&at.command)
                        ),
                    })?;
                    let loaded = cells.surface;
                    if st.drawpoints && !(cells.points.is_empty() && cells.lines.is_empty()) {
                        // <polyselec>'s vertices and lines, drawn as drawpoints and drawlines
                        // (with `advanced` too: its band is the selected polygons').
                        let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                        let mut cmds = vec![Command::DrawPoints(cells.points)];
                        cmds.extend(cells.lines.into_iter().map(Command::DrawLines));
                        for c in &cmds {
                            let shape = shapes::of_command(p.lat, &Affine::IDENTITY, c)
                                .map_err(|w| unimpl(&w))?;
                            shapes::draw(&mut p, &shape, st.mode);
                        }
                    }
                    if st.drawshapes {
                        recorded.push(on_lattice(lat, mesh_surface(&st, &loaded.as_read)));
                    }
                    if st.drawpoints && f.advanced {
                        let fill = f.autofill && st.mode != DrawMode::Face;
                        let band =
                            advanced::Band::of(&f.transforms, fill, lat.dp).map_err(|m| {
                                GenError::Invalid {
                                    pos: at.pos,
                                    path: at.path.clone(),
                                    message: format!("{} <depth>: {m}", command_name(&at.command)),
                                }
                            })?;
                        if !notices.iter().any(advanced::is_notice) {
                            notices.push(advanced::notice(at));
                        }
                        let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                        advanced::draw(&mut p, &loaded.mesh, band, f.reverse);
                    } else if st.drawpoints && st.mode == DrawMode::Wire {
                        let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                        let shape = wire::mesh_shape(p.lat, &loaded.mesh);
                        shapes::draw(&mut p, &shape, st.mode);
                    } else if st.drawpoints {
                        let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                        mesh::draw(&mut p, &loaded.mesh, st.mode, f.autofill);
                    }
                }
            }
            C::DrawPoint(_)
            | C::DrawPoints(_)
            | C::DrawLine(_)
            | C::DrawLines(_)
            | C::DrawTriangle(_)
            | C::DrawTriangles(_)
            | C::DrawQuadri(_)
            | C::DrawTrianglesStrip(_)
            | C::DrawTrianglesFan(_)
            | C::DrawPolygon(_)
            | C::DrawPyramid { .. }
            | C::DrawPrism { .. }
            | C::DrawBeach { .. }
            | C::DrawExtrude { .. }
            | C::DrawSphere { .. }
            | C::DrawEllipsoid { .. }
            | C::DrawCylinder { .. } => {
                if st.drawshapes {
                    let s = match &at.command {
                        C::DrawExtrude {
                            closed: false,
                            points,
                            extrude,
                            layers,
                        } => extrude_surfaces(&st, lat.dp, points, *extrude, layers, None)
                            .map(|v| v.into_iter().map(|s| on_lattice(lat, s)).collect()),
                        other => lattice_primitive(&st, lat, other),
                    };
                    record(&mut recorded, &st, s, &unimpl);
                }
                if let C::DrawSphere { mask, .. } = &at.command {
                    shapes::check_sphere_mask(*mask, st.mode).map_err(|w| unimpl(&w))?;
                }
                let shape = if st.mode == DrawMode::Wire {
                    wire::of_command(lat, &st.matrix, &at.command)
                } else {
                    shapes::of_command(lat, &st.matrix, &at.command)
                }
                .map_err(|w| unimpl(&w))?;
                if st.drawpoints {
                    let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                    shapes::draw(&mut p, &shape, st.mode);
                }
            }
            C::DrawBathymetry(b) => {
                let built =
                    bathymetry::build(b).map_err(|bathymetry::BathyError::Invalid(m)| {
                        GenError::Invalid {
                            pos: at.pos,
                            path: at.path.clone(),
                            message: format!("drawbathymetry: {m}"),
                        }
                    })?;
                let mesh = built.grid.mesh(&st.matrix);
                if st.drawshapes {
                    recorded.push(on_lattice(lat, mesh_surface(&st, &mesh)));
                }
                if st.drawpoints {
                    let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                    mesh::draw(&mut p, &mesh, st.mode, false);
                }
                bathymetries += 1;
                debug_files.extend(bathymetry_debug(b, &built, bathymetries));
            }
            C::DrawFileCsv { file, transforms } => {
                let text = std::fs::read_to_string(file).map_err(|e| GenError::Invalid {
                    pos: at.pos,
                    path: at.path.clone(),
                    message: format!("drawfilecsv: cannot read {}: {e}", file.display()),
                })?;
                let grid = csvgrid::parse(file, &text).map_err(|m| GenError::Invalid {
                    pos: at.pos,
                    path: at.path.clone(),
                    message: format!("drawfilecsv: {m}"),
                })?;
                let mut mesh = grid.mesh(&Affine::IDENTITY);
                crate::geometry::apply_transforms(&mut mesh, &mesh::gencase_order(transforms));
                for v in &mut mesh.vertices {
                    *v = st.matrix.apply(*v);
                }
                if bathymetry::matrix_flips(&st.matrix) {
                    mesh.flip();
                }
                if st.drawshapes {
                    recorded.push(on_lattice(lat, mesh_surface(&st, &mesh)));
                }
                if st.drawpoints {
                    let mut p = painter(lat, st.mk.current, &st.mk, at)?;
                    mesh::draw(&mut p, &mesh, st.mode, false);
                }
            }
            _ => return Err(unimpl("not implemented yet")),
        }
        if st.drawshapes && at.command.draws() && !shape_recorded(&at.command) {
            let error = unimpl("drawshapes: its shape is not implemented");
            recorded.push(Recorded::Missing {
                kind: st.mk.current,
                error,
            });
        }
    }
    // GenCase's final `MkCells` shows the nodes painted next to free particles (CaseWaveTank,
    // CaseFloatingWaves, CaseFlowFrCylinder_Re200): taken before they are cleared.
    cells_files.push(crate::gencase::mkcells::CellsFile::of(
        "MkCells".into(),
        lat,
        &|_, _| true,
    ));
    free::clear_nodes(lat, free_particles.as_slice());
    Ok(RunOutput {
        notices,
        shape_files,
        free: free_particles.into_vec(),
        debug_files,
        cells_files,
    })
}

/// The `savepoints` / `savegrid` files of the program's `rank`-th `drawbathymetry` (from 1;
/// see [`bathymetry`], rule 10).
fn bathymetry_debug(
    b: &crate::case::commands::Bathymetry,
    built: &bathymetry::Built,
    rank: usize,
) -> Vec<bathymetry::DebugFile> {
    let mut out = Vec::new();
    if b.savepoints {
        out.push(bathymetry::DebugFile {
            name: format!("Bathymetry{rank}_Points"),
            bytes: bathymetry::points_vtk(&built.points),
        });
    }
    if b.savegrid {
        out.push(bathymetry::DebugFile {
            name: format!("Bathymetry{rank}_Grid"),
            bytes: built.grid.vtk(),
        });
    }
    out
}

/// Runs a drawing command in free mode: records its shape like lattice drawing does, then adds
/// its free particles (with the current type and mk) and paints the nodes next to them.
fn free_draw(
    lat: &mut Lattice,
    st: &State,
    at: &CommandAt,
    recorded: &mut Vec<Recorded>,
    out: &mut free::FreeParticles,
    notices: &mut Vec<Notice>,
) -> Result<(), GenError> {
    let unimpl = |why: &str| GenError::Unimplemented {
        command: command_name(&at.command),
        pos: at.pos,
        path: at.path.clone(),
        why: format!("free drawing (setfrdrawmode auto=\"true\"): {why}"),
    };
    use Command as C;
    let (layers, surfaces) = match &at.command {
        C::DrawExtrude {
            closed: false,
            points,
            extrude,
            layers,
        } => (
            layers,
            // GenCase splits a 2D free extrusion's strips at the 2D plane (CaseWaveTank: a
            // box and three layers of a 3-point profile give 18 shapes and 35 points;
            // CaseFloatingWaves' four layers and two boxes 28 and 52).
            extrude_surfaces(
                st,
                lat.dp,
                points,
                *extrude,
                layers,
                lat.data2d.then_some(lat.origin[1]),
            ),
        ),
        C::DrawCylinder {
            radius,
            mask,
            axis,
            layers,
        } => (
            layers,
            free_cylinder_surfaces(st, lat.dp, *radius, *mask, axis, layers),
        ),
        C::DrawBox { fill, geom, layers } => {
            (layers, box_surfaces(st, lat.dp, *fill, geom, layers))
        }
        C::DrawPoint(_)
        | C::DrawPoints(_)
        | C::DrawLine(_)
        | C::DrawLines(_)
        | C::DrawTriangle(_)
        | C::DrawQuadri(_) => (&Vec::new(), primitive_surfaces(st, &at.command)),
        C::DrawSphere { layers, .. } => (layers, primitive_surfaces(st, &at.command)),
        _ => return Err(unimpl("not implemented for this command")),
    };
    let vdps = layer_offsets(layers).map_err(|w| unimpl(&w))?;
    if st.drawshapes {
        // Free particles are not snapped: the shapes they are drawn from are the given ones.
        let drawn = surfaces.map(|v| v.into_iter().map(as_given).collect());
        record(recorded, st, drawn, &unimpl);
    }
    if !st.drawpoints {
        return Ok(());
    }
    if st.mk.current == NodeType::Void {
        return Err(unimpl("drawing void (setmkvoid) is not implemented"));
    }
    let pts = free::points(lat, &st.matrix, &at.command, &vdps, st.mode).map_err(|w| unimpl(&w))?;
    let mut p = painter(lat, st.mk.current, &st.mk, at)?;
    free::paint_near(&mut p, &pts);
    let (kind, mk) = p.paint;
    if let Some(rule) = free::own_rule(&at.command, st.mode, &st.matrix) {
        let kind_of = |m: &str| m.split(" follows").next().map(str::to_owned);
        if !notices.iter().any(|n| kind_of(&n.message) == kind_of(rule)) {
            notices.push(Notice {
                pos: at.pos,
                path: at.path.clone(),
                message: rule.to_string(),
            });
        }
    }
    let reported = |n: &Notice| n.pos == at.pos && n.message.starts_with(OVERLAP_NOTICE);
    // A command run again by a runlist is reported once, for its first overlap.
    if let Some((n, x, f)) = out
        .overlaps(&pts, kind, mk)
        .filter(|_| !notices.iter().any(reported))
    {
        notices.push(Notice {
            pos: at.pos,
            path: at.path.clone(),
            message: format!(
                "{OVERLAP_NOTICE}: {n} of this command's particles ({}) lie closer than {} dp \
                 to particles drawn earlier for {} (the first at ({:.6}, {:.6}, {:.6})); free \
                 drawing does not merge particles, so both are kept",
                block_name(kind, mk),
                free::OVERLAP,
                block_name(f.kind, f.mk),
                x[0],
                x[1],
                x[2]
            ),
        });
    }
    out.extend(pts, kind, mk);
    Ok(())
}

/// The start of the notice about free particles that overlap another block's.
const OVERLAP_NOTICE: &str = "free drawing: particles overlap";

/// "mkbound 3" or "mkfluid 0": a block as the case names it.
fn block_name(kind: NodeType, mk: u16) -> String {
    match kind {
        NodeType::Fluid => format!("mkfluid {mk}"),
        _ => format!("mkbound {mk}"),
    }
}

/// Whether the arm of `c` in [`run`] records its own shape (or why it has none).
fn shape_recorded(c: &Command) -> bool {
    use Command as C;
    matches!(
        c,
        C::DrawBox { .. }
            | C::DrawBathymetry(_)
            | C::DrawPoint(_)
            | C::DrawPoints(_)
            | C::DrawLine(_)
            | C::DrawLines(_)
            | C::DrawTriangle(_)
            | C::DrawTriangles(_)
            | C::DrawQuadri(_)
            | C::DrawTrianglesStrip(_)
            | C::DrawTrianglesFan(_)
            | C::DrawPolygon(_)
            | C::DrawPyramid { .. }
            | C::DrawPrism { .. }
            | C::DrawBeach { .. }
            | C::DrawExtrude { .. }
            | C::DrawSphere { .. }
            | C::DrawEllipsoid { .. }
            | C::DrawCylinder { .. }
            | C::DrawFile(_)
            | C::DrawFileCsv { .. }
    )
}

/// Adds one command's surfaces (or the reason it has none) to the recorded shapes.
fn record(
    recorded: &mut Vec<Recorded>,
    st: &State,
    surfaces: Result<Vec<Recorded>, String>,
    unimpl: &dyn Fn(&str) -> GenError,
) {
    match surfaces {
        Ok(v) => recorded.extend(v),
        Err(why) => recorded.push(Recorded::Missing {
            kind: st.mk.current,
            error: unimpl(&format!("drawshapes: {why}")),
        }),
    }
}

/// The surface of a lattice-drawn primitive other than a box or an open extrusion (see
/// [`polygons`]), in world coordinates.
fn primitive_surfaces(st: &State, c: &Command) -> Result<Vec<Surface>, String> {
    let has_layers = match c {
        Command::DrawPyramid { layers, .. }
        | Command::DrawPrism { layers, .. }
        | Command::DrawSphere { layers, .. }
        | Command::DrawCylinder { layers, .. }
        | Command::DrawExtrude { layers, .. } => !layers.is_empty(),
        _ => false,
    };
    if has_layers {
        return Err("<layers> shapes of this command are not implemented".into());
    }
    let polys: Vec<Vec<Xyz>> = polygons::of_command(c, st.sides)?
        .into_iter()
        .map(|p| p.into_iter().map(|v| st.matrix.apply(v)).collect())
        .collect();
    Ok(vec![surface_of(st, &polys)])
}

/// A lattice-drawn surface with its drawn (`setshapemode dp`) form: its vertices snapped to the
/// nodes they are drawn at ([`Surface::on_lattice`]).
fn on_lattice(lat: &Lattice, actual: Surface) -> Recorded {
    let dp = actual.on_lattice(|p| lat.nearest_node(p));
    Recorded::Surface { actual, dp }
}

/// A surface whose drawn form is itself (free drawing, whose particles are not snapped).
fn as_given(actual: Surface) -> Recorded {
    Recorded::Surface {
        dp: actual.clone(),
        actual,
    }
}

/// The recorded surfaces of a lattice-drawn primitive other than a box or an open extrusion:
/// [`primitive_surfaces`] as given, and as drawn. The drawn form of a sphere, an ellipsoid or a
/// cylinder is the surface that bounds its drawn nodes: its centre (axis points) snapped, its
/// radius (each semi-axis) the drawn one plus [`shapes::SURFACE_DP`] dp, the caps of a cylinder
/// kept at its snapped axis points. Evidence: CaseBowling's `_Dp.vtk` (the one GenCase shape
/// file of the corpus) has its cylinder of radius 25 dp at 25.6 dp, the caps at the axis
/// points; spheres and ellipsoids follow the cylinder (deltasph's reading, no reference draws
/// one in `dp` mode). Every other primitive's drawn form has its vertices snapped.
fn lattice_primitive(st: &State, lat: &Lattice, c: &Command) -> Result<Vec<Recorded>, String> {
    let actual = primitive_surfaces(st, c)?;
    let Some(polys) = round_drawn_polygons(st, lat, c)? else {
        return Ok(actual.into_iter().map(|s| on_lattice(lat, s)).collect());
    };
    let polys: Vec<Vec<Xyz>> = polys
        .into_iter()
        .map(|p| p.into_iter().map(|v| st.matrix.apply(v)).collect())
        .collect();
    let dp = surface_of(st, &polys);
    Ok(actual
        .into_iter()
        .map(|actual| Recorded::Surface {
            actual,
            dp: dp.clone(),
        })
        .collect())
}

/// The drawn polygons (local coordinates) of a sphere, an ellipsoid or a cylinder, as
/// [`lattice_primitive`] describes them; `None` for other commands.
fn round_drawn_polygons(
    st: &State,
    lat: &Lattice,
    c: &Command,
) -> Result<Option<Vec<Vec<Xyz>>>, String> {
    if !matches!(
        c,
        Command::DrawSphere { .. } | Command::DrawEllipsoid { .. } | Command::DrawCylinder { .. }
    ) {
        return Ok(None);
    }
    let m = &st.matrix;
    let inverse = m
        .inverse()
        .ok_or("the transform matrix has a zero scale, so the shape has no drawn form")?;
    let snapped = |p: Xyz| inverse.apply(lat.nearest_node(m.apply(p)));
    // A length of `grid` dp in the local frame (the matrix' mean scale, as drawing takes it).
    let local = |grid: f64| grid / shapes::grid_len(lat, m, 1.0);
    let grow = shapes::SURFACE_DP;
    Ok(match c {
        Command::DrawSphere { radius, center, .. } => {
            let r = local(shapes::grid_len(lat, m, *radius) + grow);
            Some(polygons::sphere(snapped(*center), r, st.sides.sphere))
        }
        Command::DrawEllipsoid { radius, points } => {
            let (centre, r) = ellipsoid::semi_axes(*radius, points)?;
            let r: Xyz = std::array::from_fn(|k| r[k] + grow * lat.dp / m.axis_scale(k));
            Some(polygons::ellipsoid(snapped(centre), r, st.sides.sphere))
        }
        Command::DrawCylinder {
            radius, mask, axis, ..
        } => {
            let r = shapes::cylinder_grid_radius(shapes::grid_len(lat, m, *radius)) + grow;
            let caps = [mask & (1 << 1) == 0, mask & (1 << 2) == 0];
            Some(polygons::cylinder(
                snapped(axis[0]),
                snapped(axis[1]),
                local(r),
                caps,
                st.sides.cylinder,
            ))
        }
        _ => None,
    })
}

/// The surface of a mesh (already in world coordinates): its triangles.
fn mesh_surface(st: &State, mesh: &crate::geometry::TriMesh) -> Surface {
    let mut polygons: Vec<Vec<u32>> = mesh.triangles.iter().map(|t| t.to_vec()).collect();
    if st.invert {
        polygons.iter_mut().for_each(|p| p.reverse());
    }
    Surface {
        kind: st.mk.current,
        mk: current_mk(&st.mk),
        vertices: mesh.vertices.clone(),
        polygons,
    }
}

/// The surfaces of a free-drawn cylinder: the lattice cylinder's shape ([`polygons`]) once per
/// `<layers>` value, its radius and both ends moved out by `vdp·dp` as its particles are
/// ([`free`]). Evidence: CaseImpellersNN's three layers and its STL (720 faces, 366 points)
/// give GenCase's 936 shapes and 516 points; CaseFlowFrCylinder_Re200's disc and two boxes
/// its 84 and 66.
fn free_cylinder_surfaces(
    st: &State,
    dp: f64,
    radius: f64,
    mask: u32,
    axis: &[Xyz; 2],
    layers: &[Layer],
) -> Result<Vec<Surface>, String> {
    let [a, b] = *axis;
    let d: Xyz = std::array::from_fn(|i| b[i] - a[i]);
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let caps = [mask & (1 << 1) == 0, mask & (1 << 2) == 0];
    let mut out = Vec::new();
    for v in shape_offsets(layers)? {
        let shift: Xyz = d.map(|c| c / len * v * dp);
        let ends = (
            std::array::from_fn(|i| a[i] - shift[i]),
            std::array::from_fn(|i| b[i] + shift[i]),
        );
        let polys: Vec<Vec<Xyz>> =
            polygons::cylinder(ends.0, ends.1, radius + v * dp, caps, st.sides.cylinder)
                .into_iter()
                .map(|p| p.into_iter().map(|x| st.matrix.apply(x)).collect())
                .collect();
        out.push(surface_of(st, &polys));
    }
    Ok(out)
}

/// The surface of `polys` (world coordinates) drawn with the current type, mk and
/// `setnormalinvert`.
fn surface_of(st: &State, polys: &[Vec<Xyz>]) -> Surface {
    Surface::from_polygons(st.mk.current, current_mk(&st.mk), polys, st.invert)
}

/// The surfaces of a `drawbox`, one per `<layers>` value (see [`surface`]).
fn box_surfaces(
    st: &State,
    dp: f64,
    fill: crate::case::commands::BoxFill,
    geom: &BoxGeom,
    layers: &[Layer],
) -> Result<Vec<Surface>, String> {
    let mut out = Vec::new();
    for v in shape_offsets(layers)? {
        let corners = if st.matrix.is_axis_aligned() {
            let (lo, hi) = world_box(&st.matrix, geom);
            let (lo, hi) = boxes::layer_bounds(fill, lo, hi, v * dp);
            surface::box_corners(lo, hi)
        } else {
            rotated_layer_corners(&st.matrix, fill, geom, v * dp)
        };
        let polys = surface::box_polygons(&corners, fill);
        out.push(surface_of(st, &polys));
    }
    Ok(out)
}

/// The surfaces of an open `drawextrude`, one per `<layers>` value (see [`surface`]), each
/// strip split in two at `y = split_at_y` when given and strictly inside it.
fn extrude_surfaces(
    st: &State,
    dp: f64,
    points: &[Xyz],
    extrude: Xyz,
    layers: &[Layer],
    split_at_y: Option<f64>,
) -> Result<Vec<Surface>, String> {
    let p: Vec<Xyz> = points.iter().map(|&x| st.matrix.apply(x)).collect();
    let q: Vec<Xyz> = points
        .iter()
        .map(|x| st.matrix.apply(std::array::from_fn(|a| x[a] + extrude[a])))
        .collect();
    let mut out = Vec::new();
    for v in shape_offsets(layers)? {
        let (pv, qv) = if v == 0.0 {
            (p.clone(), q.clone())
        } else {
            let shift = shapes::open_offsets(&p, &q, v * dp)?;
            let moved = |b: &[Xyz]| -> Vec<Xyz> {
                b.iter()
                    .zip(&shift)
                    .map(|(x, s)| std::array::from_fn(|a| x[a] + s[a]))
                    .collect()
            };
            (moved(&p), moved(&q))
        };
        let polys = match split_at_y.and_then(|y| surface::row_at_y(&pv, &qv, y)) {
            Some(mid) => [
                surface::strip_polygons(&pv, &mid),
                surface::strip_polygons(&mid, &qv),
            ]
            .concat(),
            None => surface::strip_polygons(&pv, &qv),
        };
        out.push(surface_of(st, &polys));
    }
    Ok(out)
}

/// The offsets, in dp, of a primitive's `<layers vdp="…">`: one drawing per value, `[0]` when
/// there is no `<layers>`. Particles are drawn at every value, starred or not (see
/// [`shape_offsets`]).
fn layer_offsets(layers: &[Layer]) -> Result<Vec<f64>, String> {
    if layers.is_empty() {
        return Ok(vec![0.0]);
    }
    Ok(layers.iter().map(|l| l.vdp).collect())
}

/// The offsets whose surfaces a primitive records for `shapeout`: the values written with a
/// trailing `*` when there are any, else every layer.
///
/// deltasph's interpretation, not a documented GenCase rule: the corpus cases that star a layer
/// (CaseFlexibleObstacle's `1*,2,3`, CaseDuckling's `0*,1,2`) draw a tank whose starred layer is
/// the one beside the fluid, and CaseFlexibleObstacle's own normals geometry (`shapeout
/// file="hdp"`, drawn at 0.5 dp) puts the fluid–wall interface half a dp inside that layer, so
/// the star cannot remove the layer's particles; it selects the layer that stands for the wall.
/// A run that meets a star says so once ([`star_notice`]).
fn shape_offsets(layers: &[Layer]) -> Result<Vec<f64>, String> {
    if layers.iter().any(|l| l.star) {
        return Ok(layers.iter().filter(|l| l.star).map(|l| l.vdp).collect());
    }
    layer_offsets(layers)
}

/// The `<layers>` of a command that has them.
fn layers_of(c: &Command) -> &[Layer] {
    use Command as C;
    match c {
        C::DrawPyramid { layers, .. }
        | C::DrawPrism { layers, .. }
        | C::DrawBox { layers, .. }
        | C::DrawExtrude { layers, .. }
        | C::DrawSphere { layers, .. }
        | C::DrawCylinder { layers, .. } => layers,
        _ => &[],
    }
}

const STAR_NOTICE: &str = "a <layers> value marked with '*' follows deltasph's interpretation";

/// The warning, once per run, that starred layers follow [`shape_offsets`]' interpretation.
fn star_notice(at: &CommandAt) -> Notice {
    Notice {
        pos: at.pos,
        path: at.path.clone(),
        message: format!(
            "{STAR_NOTICE}: particles are drawn at every layer, and only the starred layers' surfaces are recorded for shapeout"
        ),
    }
}

/// A region covering any lattice.
fn check_modefill(mode: crate::case::commands::ModeFill) -> Result<(), String> {
    if mode.contains(crate::case::commands::ModeFill::BORDER) {
        return Err("<modefill>border</modefill> is not implemented".into());
    }
    Ok(())
}

/// The mkbound or mkfluid that drawing writes now (0 for void).
fn current_mk(s: &MkState) -> u32 {
    match s.current {
        NodeType::Void => 0,
        NodeType::Fluid => s.mkfluid,
        NodeType::Bound => s.mkbound,
    }
}

fn mk_set(mut s: MkState, t: NodeType, mk: u32) -> MkState {
    s.current = t;
    match t {
        NodeType::Fluid => s.mkfluid = mk,
        NodeType::Bound => s.mkbound = mk,
        NodeType::Void => {}
    }
    s
}

/// A warning about a command that ran but probably not as the user meant (a fill that filled
/// nothing, or leaked out of the geometry).
#[derive(Debug, Clone, PartialEq)]
pub struct Notice {
    /// Where the command is written.
    pub pos: crate::diag::Pos,
    /// Its element path.
    pub path: String,
    /// What happened.
    pub message: String,
}

/// The notice a fill's outcome deserves, if any; `whole_lattice` fills (`fillpoint`,
/// `fillvoidpoint`) that reach the lattice's edge are not enclosed by the geometry.
/// The notice owed, once per run and command kind, to a fill or redraw box under a rotation:
/// its region is deltasph's rule ([`fill::Region::of_box`]).
fn rotated_box_notice(notices: &mut Vec<Notice>, at: &CommandAt, region: &fill::Region) {
    let name = command_name(&at.command);
    let head = format!("{name} under a rotation follows deltasph's rule");
    if !region.is_rotated() || notices.iter().any(|n| n.message.starts_with(&head)) {
        return;
    }
    notices.push(Notice {
        pos: at.pos,
        path: at.path.clone(),
        message: format!(
            "{head} (no GenCase reference turns one): the nodes whose coordinates in the box's \
             frame lie more than half a dp inside each face (setboxlimitmode inner, the default) \
             or at most half a dp outside (full)"
        ),
    });
}

fn fill_notice(
    at: &CommandAt,
    seed: [f64; 3],
    outcome: fill::FloodOutcome,
    whole_lattice: bool,
) -> Option<Notice> {
    let name = command_name(&at.command);
    let s = format!("({}, {}, {})", seed[0], seed[1], seed[2]);
    let message = match outcome {
        fill::FloodOutcome::SeedOutside => {
            format!("{name}: the seed {s} lies outside the fill region: nothing is filled")
        }
        fill::FloodOutcome::SeedNotFillable(t) => format!(
            "{name}: the seed {s} lies on a {} node, which <modefill> does not fill: nothing is filled",
            match t {
                NodeType::Void => "void",
                NodeType::Fluid => "fluid",
                NodeType::Bound => "boundary",
            }
        ),
        fill::FloodOutcome::Filled {
            nodes,
            reached_edge: true,
        } if whole_lattice => format!(
            "{name}: the seed {s} is not inside any closed region: the fill reached the edge of \
             the domain ({nodes} nodes filled); look for a hole in the walls, or bound the fill \
             with fillbox"
        ),
        fill::FloodOutcome::Filled { .. } => return None,
    };
    Some(Notice {
        pos: at.pos,
        path: at.path.clone(),
        message,
    })
}

fn painter<'a>(
    lat: &'a mut Lattice,
    t: NodeType,
    s: &MkState,
    at: &CommandAt,
) -> Result<Painter<'a>, GenError> {
    let mk = match t {
        NodeType::Void => 0,
        NodeType::Fluid => s.mkfluid,
        NodeType::Bound => s.mkbound,
    };
    let mk = u16::try_from(mk).map_err(|_| GenError::Invalid {
        pos: at.pos,
        path: at.path.clone(),
        message: format!("mk {mk} is above the largest supported mk ({})", u16::MAX),
    })?;
    Ok(Painter {
        lat,
        paint: (t, mk),
    })
}

/// The world corners (corner n takes the high bound on axis a when bit a of n is set) of a
/// box's layer at world offset `d` under any matrix `m`: the layer is taken in the box's own
/// coordinates ([`boxes::layer_bounds_by_axis`], `d` over `m`'s scale along each axis, so a
/// pure rotation moves each drawn face `d` along its normal), then transformed.
fn rotated_layer_corners(
    m: &Affine,
    fill: crate::case::commands::BoxFill,
    g: &BoxGeom,
    d: f64,
) -> [Xyz; 8] {
    let far: Xyz = std::array::from_fn(|k| g.point[k] + g.size[k]);
    let lo: Xyz = std::array::from_fn(|k| g.point[k].min(far[k]));
    let hi: Xyz = std::array::from_fn(|k| g.point[k].max(far[k]));
    let local: Xyz = std::array::from_fn(|k| {
        let scale = m.axis_scale(k);
        if scale > 0.0 {
            d / scale
        } else {
            0.0
        }
    });
    let (lo, hi) = boxes::layer_bounds_by_axis(fill, lo, hi, local);
    std::array::from_fn(|n| {
        m.apply(std::array::from_fn(|a| {
            if n >> a & 1 == 1 {
                hi[a]
            } else {
                lo[a]
            }
        }))
    })
}

/// The world bounds of a box under an axis-aligned matrix.
fn world_box(m: &Affine, g: &BoxGeom) -> (Xyz, Xyz) {
    let a = m.apply(g.point);
    let b = m.apply(std::array::from_fn(|k| g.point[k] + g.size[k]));
    (
        std::array::from_fn(|k| a[k].min(b[k])),
        std::array::from_fn(|k| a[k].max(b[k])),
    )
}

#[cfg(test)]
mod prim_tests;
#[cfg(test)]
mod tests;
