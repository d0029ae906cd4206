//! The smaller casedef/execution sections: initials, floatings, properties, normals, special.
//!
//! Each reader marks exactly what it interprets; anything else (unsupported initial kinds, the
//! `<special>` sections other than accinputs, gauges, timeout and savedt) stays unmarked and is
//! reported by the generic pass.

mod floatings;
mod initialize;
mod initials;
mod normals;
mod properties;
mod special;

#[cfg(test)]
mod tests;

pub use floatings::{
    read_floatings, Floating, FloatingMass, Floatings, Inertia, MassPart, TimeSeries, TimedXyz,
};
pub use initialize::{read_initialize, InitKind, InitRule, SpeedProfile};
pub use initials::{read_initials, Initial, Initials, VelocityProfile};
pub use normals::{read_normals, NorGeometry, NormalRule, Normals};
pub use properties::{
    check_floating_properties, find_property, read_properties, split_names, Properties, Property,
    PropertyFile, PropertyLink, PropertyValue,
};
pub use special::{
    read_special, AccData, AccInput, AccPoint, Gauge, GaugeConfig, GaugeKind, Gauges, SaveDt,
    Scaled, Special,
};

use super::ctx::Ctx;
use super::xml::Element;

/// Marks `c` read and returns true unless it is switched off with `active="false"`; switched-off
/// elements stay unmarked, so the generic pass skips them silently (as DualSPHysics does).
fn take_active(ctx: &mut Ctx, c: &Element) -> bool {
    if ctx.is_inactive(c) {
        false
    } else {
        c.mark_used();
        true
    }
}

/// The first active child named `name` (marked read).
fn active_child<'a>(ctx: &mut Ctx, el: &'a Element, name: &str) -> Option<&'a Element> {
    let c = el.children.iter().find(|c| c.name == name)?;
    take_active(ctx, c).then_some(c)
}

/// The active children named `name` (marked read).
fn active_children<'a>(ctx: &mut Ctx, el: &'a Element, name: &str) -> Vec<&'a Element> {
    let mut out = Vec::new();
    for c in el.children.iter().filter(|c| c.name == name) {
        if take_active(ctx, c) {
            out.push(c);
        }
    }
    out
}

/// Which particles a rule applies to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Target {
    /// `mkfluid="…"`.
    Fluid(Vec<u32>),
    /// `mkbound="…"`.
    Bound(Vec<u32>),
    /// `mk="…"` (absolute mk).
    Mk(Vec<u32>),
}

/// Reads the target of `el` from one of the attributes in `allowed` (`mkfluid`, `mkbound`, `mk`);
/// exactly one must be present.
fn read_target(ctx: &mut Ctx, el: &Element, allowed: &[&str]) -> Option<Target> {
    let present: Vec<&str> = allowed.iter().copied().filter(|a| el.has_attr(a)).collect();
    match present.as_slice() {
        [a] => {
            let list = ctx.mk_list(el, a)?;
            Some(match *a {
                "mkfluid" => Target::Fluid(list),
                "mkbound" => Target::Bound(list),
                _ => Target::Mk(list),
            })
        }
        [] => {
            let names: Vec<String> = allowed.iter().map(|a| format!("'{a}'")).collect();
            ctx.error(
                el,
                format!("<{}> needs the attribute {}", el.name, names.join(" or ")),
            );
            None
        }
        _ => {
            for a in &present {
                el.attr(a);
            }
            ctx.error(
                el,
                format!("<{}> must have only one of {}", el.name, present.join(", ")),
            );
            None
        }
    }
}

/// `<onlypos><posmin …/><posmax …/></onlypos>`: a box limiting a rule; missing coordinates are
/// unbounded.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OnlyPos {
    /// Lower corner (`None` = no lower limit on that axis).
    pub min: [Option<f64>; 3],
    /// Upper corner (`None` = no upper limit on that axis).
    pub max: [Option<f64>; 3],
}

fn read_onlypos(ctx: &mut Ctx, el: &Element) -> Option<OnlyPos> {
    let op = el.child("onlypos")?;
    let mut out = OnlyPos::default();
    for (name, target) in [("posmin", &mut out.min), ("posmax", &mut out.max)] {
        if let Some(p) = op.child(name) {
            *target = [ctx.num(p, "x"), ctx.num(p, "y"), ctx.num(p, "z")];
        }
    }
    Some(out)
}

/// The `value` attribute of an optional child (`<name value="…"/>`).
fn child_value(ctx: &mut Ctx, el: &Element, name: &str) -> Option<f64> {
    let c = el.child(name)?;
    ctx.req_num(c, "value")
}

/// The boolean `attr` of an optional child, with a default when the child is absent.
fn child_bool(ctx: &mut Ctx, el: &Element, name: &str, attr: &str, default: bool) -> bool {
    match el.child(name) {
        Some(c) => super::motion::req_bool(ctx, c, attr).unwrap_or(default),
        None => default,
    }
}

/// A 0/1 flag per axis from `x`, `y`, `z` (default 1).
fn xyz_flags(ctx: &mut Ctx, el: &Element) -> [bool; 3] {
    ["x", "y", "z"].map(|a| ctx.num_or(el, a, 1.0) != 0.0)
}
