//! Turns generated particles into GenCase's output files: the processed `<Case>.xml`, the
//! particle file `<Case>.bi4` (JBinaryData, `Posd`), the log `<Case>.out` and, on request, the
//! `<Case>_All/_Bound/_Fluid.vtk` point clouds, the `shapeout` shape files and, when the case
//! defines `<normals>`, the particles' `BoundNor`. Computes what needs the particles: the automatic
//! depth (fluid height) for the speed of sound, and the initial hydrostatic density.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

use super::draw::surface::Surface;
use super::Generated;
use crate::case::commands::NodeType;
use crate::case::constants::{Constants, Origin};
use crate::case::mk_properties::MkProperties;
use crate::case::processed::{BlockKind, ParticleBlock};
use crate::case::processed_writer::{write_processed, ProcessedInfo, VtkFile};
use crate::case::xml::Element;
use crate::case::Case;
use crate::io::atomic::write_atomic;
use crate::io::particles::{write_gencase_bi4, PartInfo, ParticleData};
use crate::io::vtk::{write_points, Field, FieldData, PointCloud};
use crate::physics::eos::Tait;

/// Which files to write (`-save:` of GenCase).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SaveFlags {
    /// `<Case>.bi4` and `<Case>.xml`.
    pub bi: bool,
    /// `<Case>_All.vtk`.
    pub vtk_all: bool,
    /// `<Case>_Bound.vtk`.
    pub vtk_bound: bool,
    /// `<Case>_Fluid.vtk`.
    pub vtk_fluid: bool,
    /// `<Case>_MkCells.vtk`.
    pub vtk_cells: bool,
}

impl Default for SaveFlags {
    /// GenCase's default, `bi,vtkcells,vtkfreept` (the free-point VTK is not written).
    fn default() -> Self {
        Self {
            bi: true,
            vtk_all: false,
            vtk_bound: false,
            vtk_fluid: false,
            vtk_cells: true,
        }
    }
}

impl SaveFlags {
    /// Parses GenCase's `-save:` list (`all`, `-all`, `+vtkall`, `bi`, `vtkbound`, `vtkfluid`,
    /// `vtkcells`, `vtkfreept`); returns the flags and notes about keys not written.
    pub fn parse(raw: &str) -> Result<(Self, Vec<String>), String> {
        let mut f = Self::default();
        let mut notes = Vec::new();
        for tok in raw.split(',').map(str::trim).filter(|t| !t.is_empty()) {
            let (on, key) = match tok.as_bytes()[0] {
                b'-' => (false, &tok[1..]),
                b'+' => (true, &tok[1..]),
                _ => (true, tok),
            };
            match key.to_ascii_lowercase().as_str() {
                "all" => {
                    f = Self {
                        bi: on,
                        vtk_all: on,
                        vtk_bound: on,
                        vtk_fluid: on,
                        vtk_cells: on,
                    }
                }
                "bi" | "binx" => f.bi = on,
                "vtkall" => f.vtk_all = on,
                "vtkbound" => f.vtk_bound = on,
                "vtkfluid" => f.vtk_fluid = on,
                "vtkcells" => f.vtk_cells = on,
                "vtkfreept" => {
                    if on {
                        notes.push(format!("-save:{key}: this file is not written by deltasph"));
                    }
                }
                other => return Err(format!("-save: unknown key '{other}' (expected all, bi, vtkall, vtkbound, vtkfluid, vtkcells, vtkfreept)")),
            }
        }
        Ok((f, notes))
    }
}

/// What was written, for the caller's report.
#[derive(Debug, Clone)]
pub struct Written {
    /// Files written, in order.
    pub files: Vec<PathBuf>,
    /// The constants computed with the generated particles.
    pub constants: Constants,
    /// The log text (also written to `<Case>.out`).
    pub log: String,
}

/// The name of the application written into output files.
pub fn app_name() -> String {
    format!("deltasph GenCase v{}", env!("CARGO_PKG_VERSION"))
}

/// GenCase's automatic depth: from the lowest fluid particle up to the highest fluid or floating
/// particle (floating bodies count: on DamBreak3Cubes and CaseFlexibleGate GenCase's depth reaches
/// the top of the floating bodies), measured at their lattice nodes: on CaseFloating's
/// body-centred boundary GenCase reports 4.9 m, node to node, not the 4.925 m of the particles
/// dp/4 above the floating body's top node.
pub fn fluid_height(g: &Generated) -> Option<f64> {
    let (lo, _) = z_range(g, |k| k == BlockKind::Fluid)?;
    let (_, hi) = z_range(g, |k| matches!(k, BlockKind::Fluid | BlockKind::Floating))?;
    Some(hi - lo)
}

fn z_range(g: &Generated, keep: impl Fn(BlockKind) -> bool) -> Option<(f64, f64)> {
    let mut it = g
        .particles
        .iter()
        .filter(|p| keep(p.kind))
        .map(|p| p.node[2]);
    let first = it.next()?;
    Some(it.fold((first, first), |(lo, hi), z| (lo.min(z), hi.max(z))))
}

/// Initial densities: ρ0 for boundaries; for fluid, ρ0 (rhopgradient 1), or hydrostatic,
/// ρ = ρ0(1 + ρ0|g|(ztop − z)/B)^(1/γ), with GenCase's two tops, checked particle by particle
/// against its `.bi4` files:
/// - 2, "water column": the top of the unbroken run of fluid nodes above the particle in its
///   vertical lattice column (floating bodies are part of the run), or, where a wall node caps
///   the run, that node (fluid under a submerged fixed or moving body takes its underside);
/// - 3, "maximum water height": the highest fluid or floating particle of the column.
///
/// (GenCase v5.0 writes hydrostatic densities even for rhopgradient 1; we follow the documented
/// meaning, ρ0.) Heights are those of the particles' nodes, as for the depth.
pub fn initial_density(case: &Case, g: &Generated, c: &Constants) -> Vec<f32> {
    let tait = Tait {
        rho0: c.rhop0,
        b: c.b,
        gamma: c.gamma,
    };
    let gmag = c.gravity.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut top = vec![None; g.particles.len()];
    let mode = case.constants_def.rhopgradient;
    if mode == 2 || mode == 3 {
        let d = &case.definition;
        let node = |p: [f64; 3], a: usize| ((p[a] - d.pointmin[a]) / d.dp).round() as i64;
        // Particles of each column, by height.
        let mut columns: std::collections::HashMap<(i64, i64), Vec<(i64, usize)>> =
            Default::default();
        for (i, p) in g.particles.iter().enumerate() {
            let counted = match mode {
                // Every node: a solid one above a run of fluid caps it.
                2 => true,
                _ => matches!(p.kind, BlockKind::Fluid | BlockKind::Floating),
            };
            if counted {
                columns
                    .entry((node(p.node, 0), node(p.node, 1)))
                    .or_default()
                    .push((node(p.node, 2), i));
            }
        }
        for col in columns.values_mut() {
            col.sort_unstable();
            if mode == 3 {
                let z = g.particles[col[col.len() - 1].1].node[2];
                for &(_, i) in col.iter() {
                    top[i] = Some(z);
                }
                continue;
            }
            // Walk down the column: a fluid node starts a new run where the node above it is
            // void (top: itself) or a wall (top: the wall node); otherwise it continues the run.
            // Floating bodies do not cap the water: they continue the run like fluid.
            let mut run_top = None;
            for k in (0..col.len()).rev() {
                let (zk, i) = col[k];
                let kind = g.particles[i].kind;
                if matches!(kind, BlockKind::Fixed | BlockKind::Moving) {
                    run_top = None;
                    continue;
                }
                let above = (k + 1 < col.len() && col[k + 1].0 == zk + 1).then(|| col[k + 1].1);
                run_top = match (above, run_top) {
                    (Some(_), Some(t)) => Some(t),
                    (Some(j), None) => Some(g.particles[j].node[2]),
                    (None, _) => Some(g.particles[i].node[2]),
                };
                if kind == BlockKind::Fluid {
                    top[i] = run_top;
                }
            }
        }
    }
    g.particles
        .iter()
        .zip(&top)
        .map(|(p, t)| match (p.kind, t) {
            (BlockKind::Fluid, Some(t)) => tait.hydrostatic_density(gmag, t - p.node[2]) as f32,
            _ => c.rhop0 as f32,
        })
        .collect()
}

/// The generated blocks with GenCase's floating-body data filled in: body mass (`massbody`, or
/// `rhopbody`/`relativeweight` times the particles' volume), particle mass (`masspart`, default
/// the mass of a boundary node), centre (mean position) and inertia tensor about it, computed with
/// the body mass spread evenly over its particles — GenCase's numbers on its reference cases.
/// A `<floating mkbound="61-75">` list makes one body per mk, each with the same settings.
/// On a body-centred boundary lattice GenCase takes the nodes, not the particles: CaseFloating's
/// 21³-node cube gives masspart 1 (ρ0·dp³, the mass of a node, where massbound is 0.5) and the
/// inertia 7333.33 of the nodes, where the particles at ∓dp/4 would give 7345.83.
pub fn with_floating_data(case: &Case, g: &Generated, c: &Constants) -> Vec<ParticleBlock> {
    use crate::case::processed::FloatingData;
    use crate::case::sections::{FloatingMass, Inertia, MassPart};
    let per_node = super::bcc::NodeLayout::from_code(case.constants_def.lattice_bound)
        .map_or(1, super::bcc::NodeLayout::per_node);
    let mut blocks = g.blocks.clone();
    for (i, block) in g.blocks.iter().enumerate() {
        let Some(body) = case
            .floatings
            .bodies
            .iter()
            .find(|f| block.kind == BlockKind::Floating && f.mkbound.contains(&block.mk_local))
        else {
            continue;
        };
        let range = block.begin as usize..(block.begin + block.count) as usize;
        let pts: Vec<[f64; 3]> = g.particles[range].iter().map(|p| p.node).collect();
        if pts.is_empty() {
            continue;
        }
        let n = pts.len() as f64;
        let massbody = match body.mass {
            FloatingMass::MassBody(m) => m,
            FloatingMass::RhopBody(r) => n * c.massbound * r / c.rhop0,
            FloatingMass::RelativeWeight(w) => n * c.massbound * w,
        };
        let masspart = match body.masspart {
            Some(MassPart::Value(m)) => m,
            Some(MassPart::DistributedBodyMass) => massbody / n,
            None => c.massbound * f64::from(per_node),
        };
        let center = body.center.unwrap_or_else(|| {
            let mut m = [0.0; 3];
            for p in &pts {
                for a in 0..3 {
                    m[a] += p[a] / n;
                }
            }
            m
        });
        let inertia = match body.inertia {
            Some(Inertia::Diagonal(d)) => [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]],
            Some(Inertia::Full(m)) => m,
            None => {
                let mp = massbody / n;
                let mut t = [[0.0; 3]; 3];
                for p in &pts {
                    let r = [p[0] - center[0], p[1] - center[1], p[2] - center[2]];
                    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                    for (i, row) in t.iter_mut().enumerate() {
                        for (j, cell) in row.iter_mut().enumerate() {
                            let delta = if i == j { r2 } else { 0.0 };
                            *cell += mp * (delta - r[i] * r[j]);
                        }
                    }
                }
                t
            }
        };
        blocks[i].floating = Some(FloatingData {
            massbody,
            masspart,
            center,
            inertia,
        });
    }
    blocks
}

/// Writes every output of one generation under `base` (`<dir>/<Case>`: `base.xml`, `base.bi4`, …).
pub fn write_outputs(
    case: &Case,
    definition_root: &Element,
    g: &Generated,
    base: &Path,
    save: SaveFlags,
    elapsed: Duration,
    notes: &[String],
) -> std::io::Result<Written> {
    let dp = case.definition.dp;
    let constants = case
        .constants_def
        .compute(dp, case.is_2d(), fluid_height(g));
    let rhop = initial_density(case, g, &constants);
    let blocks = with_floating_data(case, g, &constants);
    let (pos_min, pos_max) = bbox(g);
    let app = app_name();
    let date = date_string();
    let mut files = Vec::new();
    let with_ext = |ext: &str| -> PathBuf {
        let mut s = base.as_os_str().to_os_string();
        s.push(ext);
        PathBuf::from(s)
    };
    if let Some(dir) = base.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let mut vtkfiles = Vec::new();
    for f in &g.shape_files {
        // A file whose shapes are not implemented is not written; the normals that need it
        // report why.
        if let Ok(surfaces) = &f.surfaces {
            let path = super::shapeout::shape_path(base, &f.name);
            let global_mk = |s: &Surface| match s.kind {
                NodeType::Bound => case.mkconfig.bound_mk(s.mk),
                NodeType::Fluid => case.mkconfig.fluid_mk(s.mk),
                NodeType::Void => 0,
            };
            write_atomic(
                &path,
                &super::shapeout::vtk_bytes(surfaces, &app, &global_mk),
            )?;
            vtkfiles.push(vtk_entry(case, &path, surfaces));
            files.push(path);
        }
    }
    let origin = [
        case.definition.pointmin[0],
        if case.is_2d() {
            case.definition.data2dposy
        } else {
            case.definition.pointmin[1]
        },
        case.definition.pointmin[2],
    ];
    for f in &g.cells_files {
        if f.name == "MkCells" && !save.vtk_cells {
            continue;
        }
        let path = super::shapeout::shape_path(base, &f.name);
        let code = |t, mk| cell_code(case, g, t, mk);
        write_atomic(
            &path,
            &super::mkcells::vtk_bytes(origin, dp, &f.rects, &code),
        )?;
        files.push(path);
    }
    for f in &g.debug_files {
        let path = super::shapeout::shape_path(base, &f.name);
        write_atomic(&path, &f.bytes)?;
        files.push(path);
    }
    let boundnor = super::normals::boundary_normals(case, g, constants.h, base)
        .map_err(std::io::Error::other)?;
    if save.bi {
        let properties = MkProperties::resolve(&case.properties, &case.floatings, &blocks);
        let info = ProcessedInfo {
            app: &app,
            date: &date,
            blocks: &blocks,
            constants: &constants,
            data2dposy: case.definition.data2dposy,
            pos_min,
            pos_max,
            vtkfiles: &vtkfiles,
            mkboundfirst: case.mkconfig.bound_mk(0),
            mkfluidfirst: case.mkconfig.fluid_mk(0),
            properties: &properties,
        };
        let xml = with_ext(".xml");
        write_atomic(&xml, write_processed(definition_root, &info).as_bytes())?;
        files.push(xml);
        let bi4 = with_ext(".bi4");
        let mut data = particle_data(case, g, &constants, &rhop, pos_min, pos_max, &app);
        data.boundnor = boundnor;
        write_atomic(&bi4, &write_gencase_bi4(&data, &app))?;
        files.push(bi4);
    }
    let vtks = [
        (save.vtk_all, "_All.vtk", None),
        (save.vtk_bound, "_Bound.vtk", Some(false)),
        (save.vtk_fluid, "_Fluid.vtk", Some(true)),
    ];
    for (wanted, suffix, fluid) in vtks {
        if !wanted {
            continue;
        }
        let path = with_ext(suffix);
        let cloud = point_cloud(g, &rhop, fluid);
        let bytes = write_points(&cloud)
            .map_err(|e| std::io::Error::other(format!("{}: {e}", path.display())))?;
        write_atomic(&path, &bytes)?;
        files.push(path);
    }
    files.extend(copy_data_files(case, base)?);
    let mut log = log_text(case, g, &constants, elapsed, &files);
    for n in notes {
        log.push_str(n);
        log.push('\n');
    }
    let out = with_ext(".out");
    write_atomic(&out, log.as_bytes())?;
    files.push(out);
    Ok(Written {
        files,
        constants,
        log,
    })
}

/// Copies the data files the case names (motion files, `DtFixedFile`, `<accinput>` tables,
/// property files) into the output directory, as GenCase does, so that the processed
/// `<Case>.xml` (which keeps the names as written) runs from there. Absolute names and files already in place are left alone.
fn copy_data_files(case: &Case, base: &Path) -> std::io::Result<Vec<PathBuf>> {
    let dir = base.parent().unwrap_or(Path::new("."));
    let mut out = Vec::new();
    let mut files: Vec<(String, PathBuf)> = case
        .motion
        .data_files()
        .into_iter()
        .map(|f| (f.name.clone(), f.path.clone()))
        .collect();
    if let Some(name) = case.parameters.file("DtFixedFile") {
        files.push((name.to_string(), case.dir().join(name)));
    }
    for input in &case.special.accinputs {
        if let crate::case::sections::AccData::File(f) = &input.data {
            files.push((f.name.clone(), f.path.clone()));
        }
    }
    for f in &case.properties.files {
        files.push((f.file.name.clone(), f.file.path.clone()));
    }
    for (name, path) in &files {
        let name = Path::new(name);
        if name.is_absolute() || !path.is_file() {
            continue;
        }
        let target = dir.join(name);
        let same = match (path.canonicalize(), target.canonicalize()) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        };
        if same || out.contains(&target) {
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)?;
        }
        std::fs::copy(path, &target).map_err(|e| {
            std::io::Error::other(format!(
                "copying {} to {}: {e}",
                path.display(),
                target.display()
            ))
        })?;
        out.push(target);
    }
    Ok(out)
}

/// The `<vtkout><vtkfile>` entry of a shape file: its name and the boundary mks it holds
/// (GenCase lists the mkbound values and their global Mk).
/// The global Mk and DualSPHysics type code of the nodes of type `t` and local mk `mk`: their
/// block's, or for a mk no block holds (a `cellsout` of nodes drawn over later) fixed boundary
/// or fluid.
fn cell_code(case: &Case, g: &Generated, t: NodeType, mk: u16) -> (u16, u8) {
    let fluid = t == NodeType::Fluid;
    let block = g
        .blocks
        .iter()
        .find(|b| (b.kind == BlockKind::Fluid) == fluid && b.mk_local == u32::from(mk));
    let (global, kind) = match block {
        Some(b) => (b.mk, b.kind),
        None if fluid => (case.mkconfig.fluid_mk(mk.into()), BlockKind::Fluid),
        None => (case.mkconfig.bound_mk(mk.into()), BlockKind::Fixed),
    };
    (u16::try_from(global).unwrap_or(u16::MAX), type_code(kind))
}

/// DualSPHysics' `Type` code of a block kind: 0 fixed, 1 moving, 2 floating, 3 fluid.
fn type_code(k: BlockKind) -> u8 {
    match k {
        BlockKind::Fixed => 0,
        BlockKind::Moving => 1,
        BlockKind::Floating => 2,
        BlockKind::Fluid => 3,
    }
}

fn vtk_entry(case: &Case, path: &Path, surfaces: &[Surface]) -> VtkFile {
    let mut mkbound: Vec<u32> = surfaces
        .iter()
        .filter(|s| s.kind == NodeType::Bound)
        .map(|s| s.mk)
        .collect();
    mkbound.sort_unstable();
    mkbound.dedup();
    VtkFile {
        name: path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
        mk: mkbound.iter().map(|&m| case.mkconfig.bound_mk(m)).collect(),
        mkbound,
    }
}

fn bbox(g: &Generated) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in &g.particles {
        for a in 0..3 {
            lo[a] = lo[a].min(p.pos[a]);
            hi[a] = hi[a].max(p.pos[a]);
        }
    }
    if g.particles.is_empty() {
        ([0.0; 3], [0.0; 3])
    } else {
        (lo, hi)
    }
}

fn count(g: &Generated, k: BlockKind) -> u64 {
    g.blocks
        .iter()
        .filter(|b| b.kind == k)
        .map(|b| u64::from(b.count))
        .sum()
}

fn particle_data(
    case: &Case,
    g: &Generated,
    c: &Constants,
    rhop: &[f32],
    posmin: [f64; 3],
    posmax: [f64; 3],
    app: &str,
) -> ParticleData {
    let d = &case.definition;
    let np = g.particles.len() as u64;
    ParticleData {
        app_name: app.to_string(),
        case_name: case.name.clone(),
        data2d: d.data2d,
        data2dposy: d.data2dposy,
        map_posmin: d.pointmin,
        map_posmax: d.pointmax,
        peri_mode: 96,
        peri_xinc: [0.0; 3],
        peri_yinc: [0.0; 3],
        peri_zinc: [0.0; 3],
        axis_div: 99,
        casenp: np,
        nfixed: count(g, BlockKind::Fixed),
        nmoving: count(g, BlockKind::Moving),
        nfloat: count(g, BlockKind::Floating),
        nfluid: count(g, BlockKind::Fluid),
        posmin,
        posmax,
        np_dynamic: false,
        reuse_ids: false,
        dp: c.dp,
        h: c.h,
        b: c.b,
        rhop0: c.rhop0,
        gamma: c.gamma,
        massbound: c.massbound,
        massfluid: c.massfluid,
        symmetry: None,
        splitting: None,
        part: PartInfo {
            name: "PART_0000".to_string(),
            cpart: 0,
            timestep: 0.0,
            step: None,
            npok: None,
            nout: None,
        },
        idp: (0..np as u32).collect(),
        pos: g.particles.iter().map(|p| p.pos).collect(),
        vel: vec![[0.0; 3]; g.particles.len()],
        rhop: rhop.to_vec(),
        boundnor: None,
    }
}

/// The particles (all, boundary only, or fluid only) as a PartVTK-style point cloud.
fn point_cloud(g: &Generated, rhop: &[f32], fluid: Option<bool>) -> PointCloud {
    let keep = |k: BlockKind| match fluid {
        None => true,
        Some(f) => (k == BlockKind::Fluid) == f,
    };
    let sel: Vec<usize> = (0..g.particles.len())
        .filter(|&i| keep(g.particles[i].kind))
        .collect();
    PointCloud {
        points: sel
            .iter()
            .map(|&i| g.particles[i].pos.map(|x| x as f32))
            .collect(),
        fields: vec![
            Field {
                name: "Idp".into(),
                data: FieldData::Uint(sel.iter().map(|&i| i as u32).collect()),
            },
            Field {
                name: "Vel".into(),
                data: FieldData::Float3(vec![[0.0; 3]; sel.len()]),
            },
            Field {
                name: "Rhop".into(),
                data: FieldData::Float(sel.iter().map(|&i| rhop[i]).collect()),
            },
            Field {
                name: "Type".into(),
                data: FieldData::Uchar(
                    sel.iter()
                        .map(|&i| type_code(g.particles[i].kind))
                        .collect(),
                ),
            },
            Field {
                name: "Mk".into(),
                data: FieldData::Ushort(
                    sel.iter()
                        .map(|&i| g.particles[i].mk.min(u32::from(u16::MAX)) as u16)
                        .collect(),
                ),
            },
        ],
    }
}

fn origin(o: Origin) -> &'static str {
    match o {
        Origin::Fixed => "fixed",
        Origin::Automatic => "automatic",
    }
}

/// GenCase's log, with the same key lines ("Total particles: …") so that scripts parsing it work.
fn log_text(
    case: &Case,
    g: &Generated,
    c: &Constants,
    elapsed: Duration,
    files: &[PathBuf],
) -> String {
    let mut s = String::new();
    let d = &case.definition;
    let n = d.node_counts();
    let _ = writeln!(s, "{}", app_name());
    let _ = writeln!(s, "Case: {} ({})\n", case.name, case.file.display());
    let _ = writeln!(
        s,
        "Case limits: ({},{},{}) - ({},{},{})",
        d.pointmin[0], d.pointmin[1], d.pointmin[2], d.pointmax[0], d.pointmax[1], d.pointmax[2]
    );
    let _ = writeln!(s, "Distance between points (Dp): {}", d.dp);
    let _ = writeln!(
        s,
        "Domain points: {} x {} x {} = {}\n",
        n[0],
        n[1],
        n[2],
        n[0] * n[1] * n[2]
    );
    let _ = writeln!(s, "List of Points:");
    let headings = [
        (BlockKind::Fixed, "Fixed-Boundary"),
        (BlockKind::Moving, "Moving-Boundary"),
        (BlockKind::Floating, "Floating-Boundary"),
        (BlockKind::Fluid, "Fluid"),
    ];
    for (kind, title) in headings {
        if !g.blocks.iter().any(|b| b.kind == kind) {
            continue;
        }
        let _ = writeln!(s, "Points -> {title} particles:");
        for (i, b) in g.blocks.iter().enumerate().filter(|(_, b)| b.kind == kind) {
            let _ = writeln!(s, "  block[{i:3}] (mk: {:2}): {:6}", b.mk, b.count);
        }
    }
    let _ = writeln!(s, "\nParticle summary:");
    for (kind, label) in [
        (BlockKind::Fixed, "Fixed...."),
        (BlockKind::Moving, "Moving..."),
        (BlockKind::Floating, "Floating."),
        (BlockKind::Fluid, "Fluid...."),
    ] {
        let blocks: Vec<_> = g.blocks.iter().filter(|b| b.kind == kind).collect();
        let total = count(g, kind);
        if blocks.is_empty() {
            let _ = writeln!(s, "  {label}: 0");
        } else {
            let first = blocks[0].begin;
            let mks: Vec<String> = blocks.iter().map(|b| b.mk.to_string()).collect();
            let _ = writeln!(
                s,
                "  {label}: {total}  id:({}-{})   MKs:{} ({})",
                first,
                u64::from(first) + total - 1,
                blocks.len(),
                mks.join(",")
            );
        }
    }
    let (fx, mv, ft, fl) = (
        count(g, BlockKind::Fixed),
        count(g, BlockKind::Moving),
        count(g, BlockKind::Floating),
        count(g, BlockKind::Fluid),
    );
    let nblocks = |k: BlockKind| g.blocks.iter().filter(|b| b.kind == k).count();
    let _ = writeln!(
        s,
        "\nTotal particles: {} (bound={} (fx={fx} mv={mv} ft={ft}) fluid={fl})",
        fx + mv + ft + fl,
        fx + mv + ft
    );
    let _ = writeln!(
        s,
        "Total MK blocks: {} (bound={} (fx={} mv={} ft={}) fluid={})\n",
        g.blocks.len(),
        g.blocks.len() - nblocks(BlockKind::Fluid),
        nblocks(BlockKind::Fixed),
        nblocks(BlockKind::Moving),
        nblocks(BlockKind::Floating),
        nblocks(BlockKind::Fluid)
    );
    let _ = writeln!(s, "Maximum depth: {} ({})", c.depth.0, origin(c.depth.1));
    let _ = writeln!(
        s,
        "Speed of system: {} ({})",
        c.speedsystem.0,
        origin(c.speedsystem.1)
    );
    let _ = writeln!(s, "Speed of sound: {} ({})", c.cs.0, origin(c.cs.1));
    let _ = writeln!(s, "Coefh:{:.6} (hdp:{:.6})\n", c.coefh, c.hdp);
    for f in files {
        let _ = writeln!(s, "{}", f.display());
    }
    let secs = elapsed.as_secs_f64();
    let np = g.particles.len() as f64;
    let _ = writeln!(
        s,
        "\nGeneration: {} particles in {:.3} s ({:.3e} particles/s)",
        g.particles.len(),
        secs,
        if secs > 0.0 { np / secs } else { 0.0 }
    );
    s
}

/// Local date and time as GenCase writes it (`dd-mm-yyyy hh:mm:ss`, UTC here).
fn date_string() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let (days, rem) = (secs / 86_400, secs % 86_400);
    let (y, m, d) = civil_from_days(days as i64);
    format!(
        "{d:02}-{m:02}-{y:04} {:02}:{:02}:{:02}",
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}

/// Gregorian date of a day count since 1970-01-01 (Howard Hinnant's algorithm).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn save_flags_parse_gencase_keys() {
        let (f, notes) = SaveFlags::parse("all").unwrap();
        assert!(f.bi && f.vtk_all && f.vtk_bound && f.vtk_fluid);
        assert!(notes.is_empty());
        let (f, notes) = SaveFlags::parse("-all,+vtkfluid,vtkcells,vtkfreept").unwrap();
        assert!(!f.bi && f.vtk_fluid && !f.vtk_all && f.vtk_cells);
        assert_eq!(notes.len(), 1);
        assert!(SaveFlags::default().vtk_cells);
        assert!(SaveFlags::parse("vtkeverything")
            .unwrap_err()
            .contains("vtkeverything"));
    }

    #[test]
    fn civil_dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(20_800), (2026, 12, 13));
    }
}
