//! The reading context shared by every section reader: diagnostics, variables, and typed access to
//! attribute values (numbers, `#` expressions, `$[name]` substitutions, booleans, mk lists).
//!
//! Readers never abort on the first problem: each accessor reports what is wrong (with file, line,
//! column and element path) and returns `None`, so that one `check` lists every problem at once.

use std::path::{Path, PathBuf};

use super::expr::{self, Value, Vars};
use super::xml::{Attribute, Element};
use crate::diag::{Diagnostics, Level, Pos};

/// State carried through the reading of one case file.
#[derive(Debug)]
pub struct Ctx {
    /// The file being read.
    pub file: PathBuf,
    /// The directory relative file names resolve against.
    pub dir: PathBuf,
    /// Everything found so far.
    pub diags: Diagnostics,
    /// Variables of the expression language (predefined, user, `-evars:`).
    pub vars: Vars,
    /// Names set with `-evars:` on the command line: they take precedence over the case's own
    /// `newvar`/`newvarcte` definitions of the same name.
    pub evars: Vec<String>,
    /// Whether the file is a processed GenCase output (it has `<execution><particles>`): its
    /// geometry has already been generated, so missing geometry files no longer matter.
    pub processed: bool,
}

impl Ctx {
    /// A fresh context for `file`.
    pub fn new(file: &Path) -> Self {
        let dir = file
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Self {
            file: file.to_path_buf(),
            dir,
            diags: Diagnostics::new(),
            vars: Vars::default(),
            evars: Vec::new(),
            processed: false,
        }
    }

    /// Reports a message about an element.
    pub fn report(&mut self, el: &Element, level: Level, msg: impl Into<String>) {
        let file = self.file.clone();
        self.diags.push(&file, el.pos, level, &el.path, msg);
    }

    /// Reports a message at a position inside an element (an attribute, say).
    pub fn report_at(&mut self, pos: Pos, path: &str, level: Level, msg: impl Into<String>) {
        let file = self.file.clone();
        self.diags.push(&file, pos, level, path, msg);
    }

    /// Reports an error about an element.
    pub fn error(&mut self, el: &Element, msg: impl Into<String>) {
        self.report(el, Level::Error, msg);
    }

    /// Reports a warning about an element.
    pub fn warn(&mut self, el: &Element, msg: impl Into<String>) {
        self.report(el, Level::Warning, msg);
    }

    /// Reports a note about an element.
    pub fn note(&mut self, el: &Element, msg: impl Into<String>) {
        self.report(el, Level::Note, msg);
    }

    fn attr_error(&mut self, el: &Element, a: &Attribute, msg: String) {
        let path = format!("{}@{}", el.path, a.name);
        self.report_at(a.pos, &path, Level::Error, msg);
    }

    /// The raw string value of an attribute, with `$[name]` replaced by the variable's value.
    pub fn str_attr(&mut self, el: &Element, name: &str) -> Option<String> {
        let a = el.attr(name)?;
        let v = a.value.clone();
        if !v.contains("$[") {
            return Some(v);
        }
        match substitute_dollar(&v, &self.vars) {
            Ok(s) => Some(s),
            Err(msg) => {
                self.attr_error(el, a, msg);
                None
            }
        }
    }

    /// Evaluates a numeric attribute value: a plain number, or `#expr` over the variables.
    pub fn eval_value(&mut self, el: &Element, a: &Attribute) -> Option<f64> {
        let raw = a.value.trim();
        let result = if let Some(e) = raw.strip_prefix('#') {
            expr::eval_num(e, &self.vars).map_err(|err| format!("in expression '{e}': {err}"))
        } else if raw.contains("$[") {
            substitute_dollar(raw, &self.vars).and_then(|s| parse_number(&s))
        } else {
            parse_number(raw)
        };
        match result {
            Ok(x) => Some(x),
            Err(msg) => {
                self.attr_error(el, a, format!("attribute '{}': {msg}", a.name));
                None
            }
        }
    }

    /// An optional numeric attribute (`None` if absent or invalid; invalid is reported).
    pub fn num(&mut self, el: &Element, name: &str) -> Option<f64> {
        let a = el.attr(name)?;
        self.eval_value(el, a)
    }

    /// A numeric attribute with a default when absent.
    pub fn num_or(&mut self, el: &Element, name: &str, default: f64) -> f64 {
        if el.has_attr(name) {
            self.num(el, name).unwrap_or(default)
        } else {
            default
        }
    }

    /// A required numeric attribute: missing is an error.
    pub fn req_num(&mut self, el: &Element, name: &str) -> Option<f64> {
        if !el.has_attr(name) {
            self.error(el, format!("<{}> needs the attribute '{name}'", el.name));
            return None;
        }
        self.num(el, name)
    }

    /// An optional integer attribute (a number with no fractional part).
    pub fn int(&mut self, el: &Element, name: &str) -> Option<i64> {
        let a = el.attr(name)?;
        let x = self.eval_value(el, a)?;
        if x.fract() != 0.0 || x.abs() > 9.0e15 {
            self.attr_error(
                el,
                a,
                format!("attribute '{name}': expected an integer, found {x}"),
            );
            return None;
        }
        Some(x as i64)
    }

    /// An optional non-negative integer attribute.
    pub fn uint(&mut self, el: &Element, name: &str) -> Option<u32> {
        let x = self.int(el, name)?;
        match u32::try_from(x) {
            Ok(v) => Some(v),
            Err(_) => {
                let a = el.attr(name)?;
                self.attr_error(
                    el,
                    a,
                    format!("attribute '{name}': expected a non-negative integer, found {x}"),
                );
                None
            }
        }
    }

    /// A required non-negative integer attribute.
    pub fn req_uint(&mut self, el: &Element, name: &str) -> Option<u32> {
        if !el.has_attr(name) {
            self.error(el, format!("<{}> needs the attribute '{name}'", el.name));
            return None;
        }
        self.uint(el, name)
    }

    /// An optional boolean attribute: `true`/`false` in any case, `1`/`0`, or an expression.
    pub fn bool_attr(&mut self, el: &Element, name: &str) -> Option<bool> {
        let a = el.attr(name)?;
        let raw = a.value.trim();
        if let Some(b) = expr::parse_bool_literal(raw) {
            return Some(b);
        }
        if raw.starts_with('#') {
            return self.eval_value(el, a).map(|x| x != 0.0);
        }
        self.attr_error(
            el,
            a,
            format!("attribute '{name}': expected true/false or 1/0, found '{raw}'"),
        );
        None
    }

    /// A boolean attribute with a default when absent.
    pub fn bool_or(&mut self, el: &Element, name: &str, default: bool) -> bool {
        if el.has_attr(name) {
            self.bool_attr(el, name).unwrap_or(default)
        } else {
            default
        }
    }

    /// A point from the attributes `x`, `y`, `z` (each defaults to 0, as in GenCase).
    pub fn xyz(&mut self, el: &Element) -> [f64; 3] {
        [
            self.num_or(el, "x", 0.0),
            self.num_or(el, "y", 0.0),
            self.num_or(el, "z", 0.0),
        ]
    }

    /// A point from the child element `name` (`<point x y z/>`); `None` (and an error) if missing.
    pub fn req_child_xyz(&mut self, el: &Element, name: &str) -> Option<[f64; 3]> {
        match el.child(name) {
            Some(c) => Some(self.xyz(c)),
            None => {
                self.error(el, format!("<{}> needs a child <{name}>", el.name));
                None
            }
        }
    }

    /// An optional point from the child element `name`.
    pub fn child_xyz(&mut self, el: &Element, name: &str) -> Option<[f64; 3]> {
        let c = el.child(name)?;
        Some(self.xyz(c))
    }

    /// An mk list attribute such as `mkbound="10-15,20"`, expanded to its values.
    pub fn mk_list(&mut self, el: &Element, name: &str) -> Option<Vec<u32>> {
        let a = el.attr(name)?;
        match crate::mklist::parse_mk_list(&a.value) {
            Ok(v) => Some(v),
            Err(msg) => {
                self.attr_error(el, a, format!("attribute '{name}': {msg}"));
                None
            }
        }
    }

    /// Whether an element is switched off with `active="false"` (the attribute is marked read).
    pub fn is_inactive(&mut self, el: &Element) -> bool {
        el.has_attr("active") && !self.bool_or(el, "active", true)
    }

    /// Reports a referenced file that does not exist. In a definition it is an error; in a
    /// processed case a geometry file (`needed_to_run` false) was already consumed by GenCase and
    /// is only noted, while a data file the solver reads (motion, accelerations) is a warning.
    pub fn missing_file(&mut self, el: &Element, msg: String, needed_to_run: bool) {
        if !self.processed {
            self.error(el, msg);
        } else if needed_to_run {
            self.warn(
                el,
                format!("{msg}; the processed case cannot run without it (GenCase copies it next to the case)"),
            );
        } else {
            self.note(el, format!("{msg}; not needed to run the processed case"));
        }
    }

    /// Resolves a file name from the case against the case directory.
    pub fn resolve(&self, name: &str) -> PathBuf {
        let p = Path::new(name);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.dir.join(p)
        }
    }
}

/// Parses a plain decimal number the way the case files write them; non-finite values are refused.
pub fn parse_number(raw: &str) -> Result<f64, String> {
    let t = raw.trim();
    let lower = t.to_ascii_lowercase();
    if lower.contains("inf") || lower.contains("nan") {
        return Err(format!("'{t}' is not a finite number"));
    }
    t.parse::<f64>()
        .map_err(|_| format!("expected a number, found '{t}'"))
}

/// Replaces each `$[name]` by the value of the variable `name`.
pub fn substitute_dollar(raw: &str, vars: &Vars) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = raw;
    while let Some(start) = rest.find("$[") {
        out.push_str(&rest[..start]);
        let after = &rest[start + 2..];
        let end = after
            .find(']')
            .ok_or_else(|| format!("unclosed '$[' in '{raw}'"))?;
        let name = after[..end].trim();
        match vars.get(name) {
            Some(Value::Str(s)) => out.push_str(s),
            Some(Value::Num(x)) => out.push_str(&expr::format_number(*x)),
            None => return Err(format!("unknown variable '{name}' in '$[{name}]'")),
        }
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_refuse_non_finite() {
        assert_eq!(parse_number(" 4.67e+6 ").unwrap(), 4.67e6);
        assert!(parse_number("nan").is_err());
        assert!(parse_number("1.2.3").unwrap_err().contains("1.2.3"));
    }
}
