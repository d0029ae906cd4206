//! `<properties>`: named property sets (DEM materials, multiphase constants, anything the user
//! adds), property files, and the links that assign them to mks. Property contents are free-form
//! in DualSPHysics, so they are kept as written (strings).

use super::{read_target, Target};
use crate::case::ctx::Ctx;
use crate::case::motion::datafile::DataFile;
use crate::case::motion::req_str;
use crate::case::xml::{Document, Element};

/// `<properties>`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Properties {
    /// `<links><link>` entries.
    pub links: Vec<PropertyLink>,
    /// `<propertyfile>` entries.
    pub files: Vec<PropertyFile>,
    /// Every property definition, from the section and its property files, in GenCase's load
    /// order (see [`read_properties`]).
    pub properties: Vec<Property>,
    /// Whether a property file could not be read (then undefined names are not reported: they
    /// may be in it).
    pub unread_files: bool,
}

/// `<link mk|mkbound|mkfluid property>`.
#[derive(Debug, Clone, PartialEq)]
pub struct PropertyLink {
    /// The mks.
    pub target: Target,
    /// The property names (`A+B` combines several), spaces removed.
    pub properties: Vec<String>,
}

/// `<propertyfile file path>`: properties read from another XML file.
#[derive(Debug, Clone, PartialEq)]
pub struct PropertyFile {
    /// The file.
    pub file: DataFile,
    /// The element path inside it (e.g. `materials`).
    pub path: String,
}

/// `<property name …>`: its attributes and child values, as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Property {
    /// `name`.
    pub name: String,
    /// The other attributes (inline values such as `Restitution_Coefficient_User`, and
    /// `comment`) in document order.
    pub attrs: Vec<(String, String)>,
    /// Child elements such as `<Young_Modulus value>`.
    pub values: Vec<PropertyValue>,
}

/// One child of a `<property>`.
#[derive(Debug, Clone, PartialEq)]
pub struct PropertyValue {
    /// Element name.
    pub name: String,
    /// Its attributes (`value`, `comment`, …), names lowercased.
    pub attrs: Vec<(String, String)>,
}

impl Property {
    /// The `value` of the child `name`, if any.
    pub fn value(&self, name: &str) -> Option<&str> {
        let v = self.values.iter().find(|v| v.name == name)?;
        v.attrs
            .iter()
            .find(|(k, _)| k == "value")
            .map(|(_, v)| v.as_str())
    }
}

/// Reads `<properties>`. Property definitions are collected in GenCase's load order: the
/// section's `<property>` and `<propertyfile>` children in document order, a file contributing
/// the `<property>` children of its `path` element. Names lose their spaces, as in GenCase, and a
/// name defined twice (letter case aside) is one property with the values of both.
pub fn read_properties(ctx: &mut Ctx, el: &Element) -> Properties {
    let mut out = Properties::default();
    let mut link_elements = Vec::new();
    for links in el.children_named("links") {
        for l in links.children_named("link") {
            let target = read_target(ctx, l, &["mkbound", "mkfluid", "mk"]);
            let props = req_str(ctx, l, "property");
            let (Some(target), Some(props)) = (target, props) else {
                continue;
            };
            let properties = split_names(&props);
            if properties.is_empty() {
                ctx.error(l, "<link>: empty 'property'");
                continue;
            }
            out.links.push(PropertyLink { target, properties });
            link_elements.push(l);
        }
    }
    for child in &el.children {
        if matches!(child.name.as_str(), "property" | "propertyfile") {
            child.mark_used();
        }
        match child.name.as_str() {
            "property" => {
                if let Some(p) = inline_property(ctx, child) {
                    add_property(ctx, child, &mut out.properties, p);
                }
            }
            "propertyfile" => {
                let Some(file) = property_file(ctx, child) else {
                    out.unread_files = true;
                    continue;
                };
                if !file.file.path.is_file() {
                    out.unread_files = true;
                    out.files.push(file);
                    continue;
                }
                match read_property_file(&file) {
                    Ok(found) => {
                        for p in found {
                            add_property(ctx, child, &mut out.properties, p);
                        }
                    }
                    Err(msg) => {
                        out.unread_files = true;
                        ctx.error(child, msg);
                    }
                }
                out.files.push(file);
            }
            _ => {}
        }
    }
    if !out.unread_files && !ctx.processed {
        check_links(ctx, &link_elements, &out);
    }
    out
}

/// The names of a `property` list `A + B`: split at `+`, spaces removed (GenCase's reading).
pub fn split_names(list: &str) -> Vec<String> {
    list.split('+')
        .map(|s| s.replace(' ', ""))
        .filter(|s| !s.is_empty())
        .collect()
}

/// The definition named `name` (letter case aside), as GenCase looks properties up.
pub fn find_property<'a>(defs: &'a [Property], name: &str) -> Option<&'a Property> {
    defs.iter().find(|p| p.name.eq_ignore_ascii_case(name))
}

/// Every `<link>` (`elements`, one per link read) must name defined properties: GenCase stops
/// on the first that is not.
fn check_links(ctx: &mut Ctx, elements: &[&Element], props: &Properties) {
    for (link, &l) in props.links.iter().zip(elements) {
        for name in &link.properties {
            if find_property(&props.properties, name).is_none() {
                let known: Vec<&str> = props.properties.iter().map(|p| p.name.as_str()).collect();
                ctx.error(
                    l,
                    format!(
                        "<link>: property '{name}' is not defined here or in a property file \
                         (defined: {})",
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                );
            }
        }
    }
}

/// Every `property` of a `<floating>` in `floatings` must be defined in `props` (GenCase stops
/// on the first that is not); nothing is checked in a processed case or when a property file
/// was not read.
pub fn check_floating_properties(ctx: &mut Ctx, floatings: &Element, props: &Properties) {
    if props.unread_files || ctx.processed {
        return;
    }
    for f in floatings.children_named("floating") {
        let Some(list) = f.attr("property").map(|a| a.value.clone()) else {
            continue;
        };
        for name in split_names(&list) {
            if find_property(&props.properties, &name).is_none() {
                ctx.error(
                    f,
                    format!(
                        "<floating>: property '{name}' is not defined in <properties> or its \
                         property files"
                    ),
                );
            }
        }
    }
}

/// `<propertyfile file path>`, resolved (a missing file is reported); `None` when an attribute
/// is missing.
fn property_file(ctx: &mut Ctx, f: &Element) -> Option<PropertyFile> {
    let file = req_str(ctx, f, "file");
    let path = req_str(ctx, f, "path");
    let (file, path) = (file?, path?);
    let resolved = ctx.resolve(&file);
    if !resolved.is_file() {
        let msg = format!(
            "property file '{file}' does not exist (looked for {})",
            resolved.display()
        );
        // A processed case holds the resolved properties in `<particles>`: the file is not
        // needed to run it.
        ctx.missing_file(f, msg, false);
    }
    Some(PropertyFile {
        file: DataFile {
            name: file,
            path: resolved,
        },
        path,
    })
}

/// The `<property>` children of the element at `path` (names separated by `.`, from the root)
/// of a property file, as written there.
fn read_property_file(f: &PropertyFile) -> Result<Vec<Property>, String> {
    let name = &f.file.name;
    let bytes = std::fs::read(&f.file.path)
        .map_err(|e| format!("property file '{name}' cannot be read: {e}"))?;
    let doc = Document::parse(&f.file.path, &bytes)
        .map_err(|e| format!("property file '{name}': {e}"))?;
    let mut steps = f.path.split('.').filter(|s| !s.is_empty());
    let mut node = Some(&doc.root).filter(|r| steps.next() == Some(r.name.as_str()));
    for step in steps {
        node = node.and_then(|n| n.child(step));
    }
    let node = node.ok_or_else(|| {
        format!(
            "property file '{name}' has no element '{}' (its root is <{}>)",
            f.path, doc.root.name
        )
    })?;
    node.children_named("property")
        .map(|p| {
            let raw = |e: &Element, a: &str| e.attr(a).map(|a| a.value.clone());
            let name_attr = raw(p, "name").ok_or_else(|| {
                format!(
                    "property file '{name}' line {}: <property> without 'name'",
                    p.pos.line
                )
            })?;
            Ok(property_from(p, name_attr, &mut |e, a| raw(e, a)))
        })
        .collect()
}

/// An inline `<property>`, with `$[…]` substituted in its values.
fn inline_property(ctx: &mut Ctx, p: &Element) -> Option<Property> {
    let name = req_str(ctx, p, "name")?;
    for c in p.children.iter().filter(|c| !c.name.starts_with('_')) {
        c.mark_used();
    }
    Some(property_from(p, name, &mut |e, a| ctx.str_attr(e, a)))
}

/// A property as GenCase keeps it: every attribute but `name` and the `_`-prefixed ones as
/// inline values, and every child element (but `_`-prefixed ones) with its attributes, whose
/// names GenCase lowercases.
fn property_from(
    p: &Element,
    name: String,
    value: &mut dyn FnMut(&Element, &str) -> Option<String>,
) -> Property {
    let mut attrs_of = |e: &Element, lower: bool| -> Vec<(String, String)> {
        e.attrs
            .iter()
            .filter(|a| a.name != "name" || lower)
            .filter(|a| !a.name.starts_with('_'))
            .filter_map(|a| {
                let v = value(e, &a.name)?;
                let n = if lower {
                    a.name.to_lowercase()
                } else {
                    a.name.clone()
                };
                Some((n, v))
            })
            .collect()
    };
    let attrs = attrs_of(p, false);
    let values = p
        .children
        .iter()
        .filter(|c| !c.name.starts_with('_'))
        .map(|c| PropertyValue {
            name: c.name.clone(),
            attrs: attrs_of(c, true),
        })
        .collect();
    Property {
        name: name.replace(' ', ""),
        attrs,
        values,
    }
}

/// Adds `p` to `defs`, merging it into a property of the same name; a value defined twice is an
/// error (as in GenCase).
fn add_property(ctx: &mut Ctx, at: &Element, defs: &mut Vec<Property>, p: Property) {
    let Some(i) = defs
        .iter()
        .position(|d| d.name.eq_ignore_ascii_case(&p.name))
    else {
        defs.push(p);
        return;
    };
    let d = &mut defs[i];
    let twice = |a: &str, b: &str| a.eq_ignore_ascii_case(b);
    for (k, v) in p.attrs {
        if d.attrs.iter().any(|(n, _)| twice(n, &k)) || d.values.iter().any(|x| twice(&x.name, &k))
        {
            ctx.error(at, format!("property '{}' defines '{k}' twice", d.name));
        } else {
            d.attrs.push((k, v));
        }
    }
    for v in p.values {
        if d.attrs.iter().any(|(n, _)| twice(n, &v.name))
            || d.values.iter().any(|x| twice(&x.name, &v.name))
        {
            ctx.error(
                at,
                format!("property '{}' defines '{}' twice", d.name, v.name),
            );
        } else {
            d.values.push(v);
        }
    }
}
