//! Writes GenCase's processed `<Case>.xml`: the definition as read, plus what GenCase adds under
//! `<execution>` — `<particles>` (blocks per mk with begin and count), `<constants>`, the motion
//! renumbered to motion indices, and `<vtkout>` — so that DualSPHysics (and our solver) can run it.

use super::constants::Constants;
use super::mk_properties::MkProperties;
use super::processed::{BlockKind, ParticleBlock};
use super::xml::{to_xml, Element};
use crate::mklist::format_mk_list;

/// A shape file written by `shapeout`, with the global and local mks it contains.
#[derive(Debug, Clone, PartialEq)]
pub struct VtkFile {
    /// File name relative to the output directory.
    pub name: String,
    /// Global Mk values in the file.
    pub mk: Vec<u32>,
    /// The same as mkbound values.
    pub mkbound: Vec<u32>,
}

/// What generation produced, to be recorded in the processed file.
#[derive(Debug, Clone)]
pub struct ProcessedInfo<'a> {
    /// Application name and version for `<case app>`.
    pub app: &'a str,
    /// Date for `<case date>` (`dd-mm-yyyy hh:mm:ss`).
    pub date: &'a str,
    /// Particle blocks in id order.
    pub blocks: &'a [ParticleBlock],
    /// The computed constants.
    pub constants: &'a Constants,
    /// The y of the 2D plane (written for 2D cases).
    pub data2dposy: f64,
    /// Bounding box of all particles.
    pub pos_min: [f64; 3],
    /// Bounding box of all particles.
    pub pos_max: [f64; 3],
    /// Shape files written.
    pub vtkfiles: &'a [VtkFile],
    /// Global Mk of the first boundary mk (mkbound 0).
    pub mkboundfirst: u32,
    /// Global Mk of the first fluid mk (mkfluid 0).
    pub mkfluidfirst: u32,
    /// The blocks' properties (`blocks` order).
    pub properties: &'a MkProperties,
}

/// The processed case file for the definition `root` (as read) and the generation result.
pub fn write_processed(root: &Element, info: &ProcessedInfo) -> String {
    let mut root = root.clone();
    root.set_attr("app", info.app);
    root.set_attr("date", info.date);
    let motion = root
        .children
        .iter()
        .find(|c| c.name == "casedef")
        .and_then(|cd| cd.children.iter().find(|c| c.name == "motion"))
        .map(|m| renumber_motion(m, info.blocks));
    if !root.children.iter().any(|c| c.name == "execution") {
        root.children.push(Element::new("execution"));
    }
    if let Some(ex) = root.children.iter_mut().find(|c| c.name == "execution") {
        let generated = ["particles", "constants", "motion", "vtkout", "uservars"];
        ex.children
            .retain(|c| !generated.contains(&c.name.as_str()));
        ex.children.push(particles(info));
        ex.children.push(constants(info.constants, info.data2dposy));
        ex.children
            .push(motion.unwrap_or_else(|| Element::new("motion")));
        ex.children.push(vtkout(info));
    }
    to_xml(&root)
}

/// Formats a number the way it must read back exactly.
fn num(x: f64) -> String {
    format!("{x}")
}

fn xyz(name: &str, v: [f64; 3]) -> Element {
    Element::new(name)
        .with_attr("x", num(v[0]))
        .with_attr("y", num(v[1]))
        .with_attr("z", num(v[2]))
}

fn value(name: &str, v: f64) -> Element {
    Element::new(name).with_attr("value", num(v))
}

fn kind_name(k: BlockKind) -> &'static str {
    match k {
        BlockKind::Fixed => "fixed",
        BlockKind::Moving => "moving",
        BlockKind::Floating => "floating",
        BlockKind::Fluid => "fluid",
    }
}

fn particles(info: &ProcessedInfo) -> Element {
    let count = |f: &dyn Fn(&ParticleBlock) -> bool| -> u64 {
        info.blocks
            .iter()
            .filter(|b| f(b))
            .map(|b| u64::from(b.count))
            .sum()
    };
    let np = count(&|_| true);
    let nb = count(&|b| b.kind != BlockKind::Fluid);
    let nbf = count(&|b| b.kind == BlockKind::Fixed);
    let mut summary = Element::new("_summary").with_child(
        Element::new("positions")
            .with_child(xyz("posmin", info.pos_min))
            .with_child(xyz("posmax", info.pos_max)),
    );
    for kind in [
        BlockKind::Fixed,
        BlockKind::Moving,
        BlockKind::Floating,
        BlockKind::Fluid,
    ] {
        let blocks: Vec<&ParticleBlock> = info.blocks.iter().filter(|b| b.kind == kind).collect();
        if blocks.is_empty() {
            continue;
        }
        let first = blocks[0].begin;
        let n: u32 = blocks.iter().map(|b| b.count).sum();
        let mks: Vec<u32> = blocks.iter().map(|b| b.mk).collect();
        summary.children.push(
            Element::new(kind_name(kind))
                .with_attr("count", n.to_string())
                .with_attr("id", format!("{}-{}", first, first + n.saturating_sub(1)))
                .with_attr("mkcount", mks.len().to_string())
                .with_attr("mkvalues", format_mk_list(&mks)),
        );
    }
    let mut el = Element::new("particles")
        .with_attr("np", np.to_string())
        .with_attr("nb", nb.to_string())
        .with_attr("nbf", nbf.to_string())
        .with_attr("mkboundfirst", info.mkboundfirst.to_string())
        .with_attr("mkfluidfirst", info.mkfluidfirst.to_string())
        .with_child(summary);
    for (i, b) in info.blocks.iter().enumerate() {
        let local = if b.kind == BlockKind::Fluid {
            "mkfluid"
        } else {
            "mkbound"
        };
        let mut e = Element::new(kind_name(b.kind))
            .with_attr(local, b.mk_local.to_string())
            .with_attr("mk", b.mk.to_string())
            .with_attr("begin", b.begin.to_string())
            .with_attr("count", b.count.to_string());
        if let Some(Some(p)) = info.properties.per_block.get(i) {
            e.set_attr("property", p.as_str());
        }
        if let Some(r) = b.refmotion {
            e.set_attr("refmotion", r.to_string());
        }
        if let Some(f) = &b.floating {
            e.children.push(value("massbody", f.massbody));
            e.children.push(value("masspart", f.masspart));
            e.children.push(xyz("center", f.center));
            let mut inertia = Element::new("inertia");
            for (r, row) in f.inertia.iter().enumerate() {
                let mut v = Element::new("values");
                for (c, x) in row.iter().enumerate() {
                    v.set_attr(&format!("v{}{}", r + 1, c + 1), num(*x));
                }
                inertia.children.push(v);
            }
            e.children.push(inertia);
        }
        el.children.push(e);
    }
    if !info.properties.links.is_empty() {
        el.children.push(properties(info.properties));
    }
    el
}

/// `<particles><properties>`: one `<link mk>` per property list, then the definitions used.
fn properties(p: &MkProperties) -> Element {
    let mut links = Element::new("links");
    for (mks, list) in &p.links {
        links.children.push(
            Element::new("link")
                .with_attr("mk", format_mk_list(mks))
                .with_attr("property", list.as_str()),
        );
    }
    let mut el = Element::new("properties").with_child(links);
    for d in &p.definitions {
        let mut prop = Element::new("property").with_attr("name", d.name.as_str());
        for (k, v) in &d.attrs {
            prop.set_attr(k, v.as_str());
        }
        for v in &d.values {
            let mut child = Element::new(&v.name);
            for (k, x) in &v.attrs {
                child.set_attr(k, x.as_str());
            }
            prop.children.push(child);
        }
        el.children.push(prop);
    }
    el
}

fn constants(c: &Constants, data2dposy: f64) -> Element {
    let mut el = Element::new("constants").with_child(
        Element::new("data2d").with_attr("value", if c.data2d { "true" } else { "false" }),
    );
    if c.data2d {
        el.children.push(value("data2dposy", data2dposy));
    }
    el.children.push(xyz("gravity", c.gravity));
    for (name, v) in [
        ("cflnumber", c.cflnumber),
        ("gamma", c.gamma),
        ("rhop0", c.rhop0),
        ("dp", c.dp),
        ("h", c.h),
        ("b", c.b),
        ("massbound", c.massbound),
        ("massfluid", c.massfluid),
    ] {
        el.children.push(value(name, v));
    }
    el
}

/// The casedef motion with each `objreal ref` (a mkbound) replaced by its motion index, the
/// position of its block among the moving blocks (`refmotion`).
fn renumber_motion(motion: &Element, blocks: &[ParticleBlock]) -> Element {
    let mut m = motion.clone();
    fn walk(el: &mut Element, blocks: &[ParticleBlock]) {
        if el.name == "objreal" {
            let mkbound = el
                .attrs
                .iter()
                .find(|a| a.name == "ref")
                .and_then(|a| a.value.trim().parse::<u32>().ok());
            let index = mkbound.and_then(|mk| {
                blocks
                    .iter()
                    .find(|b| b.kind == BlockKind::Moving && b.mk_local == mk)
                    .and_then(|b| b.refmotion)
            });
            if let Some(i) = index {
                el.set_attr("ref", i.to_string());
            }
        }
        for c in &mut el.children {
            walk(c, blocks);
        }
    }
    walk(&mut m, blocks);
    m
}

fn vtkout(info: &ProcessedInfo) -> Element {
    let mut el = Element::new("vtkout")
        .with_attr("mkboundfirst", info.mkboundfirst.to_string())
        .with_attr("mkfluidfirst", info.mkfluidfirst.to_string());
    for f in info.vtkfiles {
        el.children.push(
            Element::new("vtkfile")
                .with_attr("name", f.name.clone())
                .with_attr("mk", format_mk_list(&f.mk))
                .with_attr("mkbound", format_mk_list(&f.mkbound)),
        );
    }
    el
}
