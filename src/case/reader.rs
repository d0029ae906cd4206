//! Reads a case file into a `Case`: detects the format, parses the XML leniently, runs the section
//! readers in DualSPHysics' order (variables first, then the geometry program, then the rest) and
//! finally reports everything that no reader interpreted.

use std::path::Path;

use super::constants::{ConstantsDef, Smoothing};
use super::ctx::Ctx;
use super::expr::Value;
use super::xml::{Document, Element};
use super::{commands, definition, domain, motion, parameters, processed, sections, unread};
use super::{Case, CaseFormat};
use crate::diag::{Diagnostics, Level, Pos};

/// Command-line options that change how a case reads.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// `-dp:` override of the particle spacing.
    pub dp: Option<f64>,
    /// `-evars:name=value,…` variables, which take precedence over the case's definitions.
    pub evars: Vec<(String, String)>,
}

/// The outcome of reading a case: the case when no error prevented building it, and every
/// diagnostic found on the way.
#[derive(Debug)]
pub struct Loaded {
    /// The case (also present when only warnings were found).
    pub case: Option<Case>,
    /// All diagnostics, in source order of discovery.
    pub diags: Diagnostics,
}

/// Reads a case file from disk (DualSPHysics XML, processed XML, or SPHysics `CaseN.txt`).
pub fn load(file: &Path, opts: &LoadOptions) -> Loaded {
    match std::fs::read(file) {
        Ok(bytes) => load_bytes(file, &bytes, opts),
        Err(e) => {
            let mut diags = Diagnostics::new();
            diags.push(
                file,
                Pos { line: 0, col: 0 },
                Level::Error,
                "",
                format!("cannot read the case file: {e}"),
            );
            Loaded { case: None, diags }
        }
    }
}

/// Reads a case from bytes already in memory; `file` names it in messages and anchors relative
/// file names.
pub fn load_bytes(file: &Path, bytes: &[u8], opts: &LoadOptions) -> Loaded {
    load_traced(file, bytes, opts).0
}

/// Like [`load_bytes`], also returning the element tree with its "was read" marks (for tests
/// and tools that inspect the reader's vocabulary); `None` for non-XML input or unparsable XML.
pub fn load_traced(file: &Path, bytes: &[u8], opts: &LoadOptions) -> (Loaded, Option<Document>) {
    let body = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let first = body.iter().find(|b| !b.is_ascii_whitespace());
    if first != Some(&b'<') && first.is_some() {
        return (super::sphysics::read_input(file, bytes), None);
    }
    let doc = match Document::parse(file, bytes) {
        Ok(d) => d,
        Err(e) => {
            let mut diags = Diagnostics::new();
            diags.push(file, e.pos, Level::Error, "", e.message);
            return (Loaded { case: None, diags }, None);
        }
    };
    let mut ctx = Ctx::new(file);
    for (pos, name) in &doc.duplicate_attributes {
        ctx.report_at(
            *pos,
            "",
            Level::Warning,
            format!("attribute '{name}' is written twice in one element; the first value is used"),
        );
    }
    let case = read_case(&mut ctx, &doc.root, opts);
    unread::report_unread(&mut ctx, &doc.root);
    let case = if ctx.diags.has_errors() { None } else { case };
    let loaded = Loaded {
        case,
        diags: ctx.diags,
    };
    (loaded, Some(doc))
}

fn read_case(ctx: &mut Ctx, root: &Element, opts: &LoadOptions) -> Option<Case> {
    root.mark_used();
    if root.name != "case" {
        ctx.error(
            root,
            format!("the root element must be <case>, found <{}>", root.name),
        );
        return None;
    }
    ctx.str_attr(root, "app");
    ctx.str_attr(root, "date");
    for (name, value) in &opts.evars {
        let v = match super::ctx::parse_number(value) {
            Ok(x) => Value::Num(x),
            Err(_) => Value::Str(value.clone()),
        };
        let res = match v {
            Value::Num(x) => ctx.vars.define_num(name, x, true),
            Value::Str(s) => ctx.vars.define_str(name, &s, true),
        };
        if let Err(e) = res {
            ctx.error(root, format!("-evars: {e}"));
        }
        ctx.evars.push(name.clone());
    }
    ctx.processed = root
        .children
        .iter()
        .filter(|c| c.name == "execution")
        .any(|e| e.children.iter().any(|c| c.name == "particles"));
    let Some(casedef) = root.child("casedef") else {
        ctx.error(root, "missing required element <casedef>");
        return None;
    };
    ctx.str_attr(casedef, "requiredversion");
    let execution = root.child("execution");

    let constants_def = match casedef.child("constantsdef") {
        Some(c) => read_constantsdef(ctx, c),
        None => {
            ctx.error(casedef, "missing required element <constantsdef>");
            ConstantsDef::default()
        }
    };
    let mkconfig = casedef
        .child("mkconfig")
        .map(|m| definition::read_mkconfig(ctx, m))
        .unwrap_or_default();
    let Some(geometry) = casedef.child("geometry") else {
        ctx.error(casedef, "missing required element <geometry>");
        return None;
    };
    set_constants_vars(ctx, &constants_def, &super::case_name(&ctx.file.clone()));
    if let Some(pre) = geometry.child("predefinition") {
        commands::run_predefinition(ctx, pre);
    }
    let Some(def_el) = geometry.child("definition") else {
        ctx.error(geometry, "missing required element <definition>");
        return None;
    };
    let definition = definition::read_definition(ctx, def_el, opts.dp)?;
    set_definition_vars(ctx, &constants_def, &definition);
    let program = match geometry.child("commands") {
        Some(c) => commands::read_program(ctx, c),
        None => Vec::new(),
    };
    let initials = casedef
        .child("initials")
        .map(|e| sections::read_initials(ctx, e))
        .unwrap_or_default();
    let floatings = casedef
        .child("floatings")
        .map(|e| sections::read_floatings(ctx, e))
        .unwrap_or_default();
    let properties = casedef
        .child("properties")
        .map(|e| sections::read_properties(ctx, e))
        .unwrap_or_default();
    if let Some(f) = casedef.child("floatings") {
        sections::check_floating_properties(ctx, f, &properties);
    }
    let motion = casedef
        .child("motion")
        .map(|e| motion::read_motion(ctx, e))
        .unwrap_or_default();
    let normals = casedef
        .child("normals")
        .map(|e| sections::read_normals(ctx, e))
        .unwrap_or_default();
    let packing = casedef
        .child("packing")
        .and_then(|e| super::packing_def::read_packing(ctx, e));
    let special = execution
        .and_then(|ex| ex.child("special"))
        .map(|e| sections::read_special(ctx, e))
        .unwrap_or_default();

    let (parameters, domain, processed) = match execution {
        Some(ex) => {
            let (params, dom) = match ex.child("parameters") {
                Some(p) => (
                    parameters::read_parameters(ctx, p),
                    p.child("simulationdomain")
                        .map(|d| domain::read_domain(ctx, d))
                        .unwrap_or_default(),
                ),
                None => {
                    ctx.error(ex, "missing required element <parameters>");
                    (Default::default(), Default::default())
                }
            };
            (params, dom, processed::read_processed(ctx, ex))
        }
        None => {
            ctx.error(root, "missing required element <execution>");
            (Default::default(), Default::default(), None)
        }
    };
    Some(Case {
        name: super::case_name(&ctx.file),
        file: ctx.file.clone(),
        format: if processed.is_some() {
            CaseFormat::Processed
        } else {
            CaseFormat::Definition
        },
        constants_def,
        mkconfig,
        definition,
        program,
        initials,
        floatings,
        properties,
        normals,
        motion,
        special,
        packing,
        parameters,
        domain,
        processed,
    })
}

/// Reads `<constantsdef>`.
fn read_constantsdef(ctx: &mut Ctx, el: &Element) -> ConstantsDef {
    let mut d = ConstantsDef::default();
    if let Some(l) = el.child("lattice") {
        for (attr, target) in [
            ("bound", &mut d.lattice_bound),
            ("fluid", &mut d.lattice_fluid),
        ] {
            if let Some(v) = ctx.uint(l, attr) {
                if v == 1 || v == 2 {
                    *target = v;
                } else {
                    ctx.error(
                        l,
                        format!("lattice {attr}={v}: must be 1 (cubic) or 2 (body-centred cubic)"),
                    );
                }
            }
        }
    }
    match el.child("gravity") {
        Some(g) => d.gravity = ctx.xyz(g),
        None => ctx.error(el, "missing required element <gravity>"),
    }
    let required = |ctx: &mut Ctx, name: &str| -> Option<f64> {
        match el.child(name) {
            Some(c) => ctx.req_num(c, "value"),
            None => {
                ctx.error(el, format!("missing required element <{name}>"));
                None
            }
        }
    };
    if let Some(r) = required(ctx, "rhop0") {
        if r <= 0.0 {
            ctx.error(el, format!("rhop0 must be positive, found {r}"));
        } else {
            d.rhop0 = r;
        }
    }
    if let Some(g) = required(ctx, "gamma") {
        if g <= 0.0 {
            ctx.error(el, format!("gamma must be positive, found {g}"));
        } else {
            d.gamma = g;
        }
    }
    if let Some(c) = el.child("rhopgradient") {
        match ctx.req_uint(c, "value") {
            Some(v @ 1..=3) => d.rhopgradient = v,
            Some(v) => ctx.error(c, format!("rhopgradient={v}: must be 1, 2 or 3")),
            None => {}
        }
    }
    if let Some(c) = el.child("coefsound") {
        d.coefsound = ctx.req_num(c, "value").unwrap_or(d.coefsound);
    }
    if let Some(c) = required(ctx, "cflnumber") {
        if c <= 0.0 || c > 1.0 {
            ctx.error(el, format!("cflnumber={c}: must lie in (0, 1]"));
        } else {
            d.cflnumber = c;
        }
    }
    d.hswl = auto_value(ctx, el, "hswl");
    d.speedsystem = auto_value(ctx, el, "speedsystem");
    d.speedsound = auto_value(ctx, el, "speedsound");
    d.h = auto_value(ctx, el, "h");
    d.b = auto_value(ctx, el, "b");
    d.massbound = auto_value(ctx, el, "massbound");
    d.massfluid = auto_value(ctx, el, "massfluid");
    let coefh = el
        .child("coefh")
        .or_else(|| el.child("coefficient"))
        .and_then(|c| ctx.req_num(c, "value"));
    let hdp = el.child("hdp").and_then(|c| ctx.req_num(c, "value"));
    d.smoothing = match (coefh, hdp) {
        (Some(c), None) => Smoothing::CoefH(c),
        (None, Some(k)) => Smoothing::Hdp(k),
        (Some(c), Some(_)) => {
            ctx.warn(
                el,
                "both <coefh> and <hdp> are given; <coefh> is used as in GenCase",
            );
            Smoothing::CoefH(c)
        }
        (None, None) => {
            ctx.error(
                el,
                "missing <coefh> (or <hdp>): the smoothing length cannot be computed",
            );
            Smoothing::CoefH(1.0)
        }
    };
    let positive = match d.smoothing {
        Smoothing::CoefH(x) | Smoothing::Hdp(x) => x > 0.0,
    };
    if !positive {
        ctx.error(
            el,
            "the smoothing length coefficient (coefh/hdp) must be positive",
        );
    }
    if let Some(e) = el.child("eps") {
        ctx.num(e, "value");
        ctx.note(
            e,
            "<eps> (XSPH) is obsolete in DualSPHysics and is not used",
        );
    }
    d
}

/// A `<name value auto>` constant: `None` when automatic.
fn auto_value(ctx: &mut Ctx, parent: &Element, name: &str) -> Option<f64> {
    let el = parent.child(name)?;
    let auto = ctx.bool_or(el, "auto", false);
    let v = ctx.num(el, "value");
    if auto {
        None
    } else {
        if v.is_none() && !el.has_attr("value") {
            ctx.error(el, format!("<{name}> needs 'value' unless auto=\"true\""));
        }
        if let Some(x) = v {
            if x < 0.0 {
                ctx.error(el, format!("<{name}> must not be negative, found {x}"));
            }
        }
        v
    }
}

/// Defines the predefined variables known before `<predefinition>` runs: gravity, ρ0 and the
/// case name (GenCase's `Gravity_x`, `Rhop0`, `CaseName`).
fn set_constants_vars(ctx: &mut Ctx, def: &ConstantsDef, name: &str) {
    let nums = [
        ("Gravity_x", def.gravity[0]),
        ("Gravity_y", def.gravity[1]),
        ("Gravity_z", def.gravity[2]),
        ("Rhop0", def.rhop0),
    ];
    for (n, v) in nums {
        define_predefined(ctx, n, Value::Num(v));
    }
    define_predefined(ctx, "CaseName", Value::Str(name.to_string()));
}

/// Defines the predefined variables that follow from `<definition>` (`Dp`, `PosMin_x`, `H`, …).
fn set_definition_vars(ctx: &mut Ctx, def: &ConstantsDef, d: &definition::Definition) {
    let c = def.compute(d.dp, d.data2d, None);
    let nums = [
        ("Dp", d.dp),
        ("PosMin_x", d.pointmin[0]),
        ("PosMin_y", d.pointmin[1]),
        ("PosMin_z", d.pointmin[2]),
        ("PosMax_x", d.pointmax[0]),
        ("PosMax_y", d.pointmax[1]),
        ("PosMax_z", d.pointmax[2]),
        ("Data2D", if d.data2d { 1.0 } else { 0.0 }),
        ("Data2DPosy", d.data2dposy),
        ("H", c.h),
        ("MassBound", c.massbound),
        ("MassFluid", c.massfluid),
    ];
    for (n, v) in nums {
        // `Dp` is already defined by the definition reader.
        if ctx.vars.get(n).is_none() {
            define_predefined(ctx, n, Value::Num(v));
        }
    }
}

/// Defines one predefined variable; a case that defined the name itself is told so.
fn define_predefined(ctx: &mut Ctx, name: &str, v: Value) {
    let res = match &v {
        Value::Num(x) => ctx.vars.define_num(name, *x, true),
        Value::Str(s) => ctx.vars.define_str(name, s, true),
    };
    if let Err(e) = res {
        let file = ctx.file.clone();
        ctx.diags.push(
            &file,
            Pos::default(),
            Level::Warning,
            "",
            format!("predefined variable '{name}' could not be set: {e}"),
        );
    }
}
