//! The processed-case writer: for every GenCase reference case, writing the processed file from
//! its definition, GenCase's blocks and the computed constants, then reading it back, gives the
//! same blocks, the same constants and the same command program.

mod common;

use deltasph::case::mk_properties::MkProperties;
use deltasph::case::processed_writer::{write_processed, ProcessedInfo};
use deltasph::case::xml::{Document, Element};
use deltasph::case::{self, LoadOptions};
use deltasph::mklist::format_mk_list;

#[test]
fn processed_files_round_trip_through_the_reader() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let root = shared.join("compat-corpus/reference-gencase-v5.0");
    let mut checked = 0;
    for xml in common::files_under(&root, &|n| n.ends_with(".xml")) {
        let bytes = std::fs::read(&xml).unwrap();
        let (loaded, doc) = case::load_traced(&xml, &bytes, &LoadOptions::default());
        let (Some(c), Some(doc)) = (loaded.case, doc) else {
            continue;
        };
        let Some(p) = c.processed.clone() else {
            continue;
        };
        let consts = c
            .constants_def
            .compute(c.definition.dp, c.is_2d(), Some(0.5));
        let info = ProcessedInfo {
            app: "deltasph test",
            date: "01-01-2027 00:00:00",
            blocks: &p.blocks,
            constants: &consts,
            data2dposy: c.definition.data2dposy,
            pos_min: c.definition.pointmin,
            pos_max: c.definition.pointmax,
            vtkfiles: &[],
            mkboundfirst: c.mkconfig.bound_mk(0),
            mkfluidfirst: c.mkconfig.fluid_mk(0),
            properties: &MkProperties::default(),
        };
        let text = write_processed(&doc.root, &info);
        let out = xml.with_file_name(format!(
            "roundtrip_{}",
            xml.file_name().unwrap().to_str().unwrap()
        ));
        let back = case::load_bytes(&out, text.as_bytes(), &LoadOptions::default());
        let errors: Vec<String> = back
            .diags
            .errors()
            // Files next to the reference case are resolved against the same directory.
            .map(|d| d.to_string())
            .collect();
        let b = back
            .case
            .unwrap_or_else(|| panic!("{}: written file does not read: {errors:?}", xml.display()));
        let bp = b.processed.as_ref().unwrap();
        assert_eq!(bp.blocks, p.blocks, "{}", xml.display());
        let bc = bp.constants.as_ref().unwrap();
        assert_eq!(
            (bc.h, bc.b, bc.massbound, bc.massfluid, bc.dp, bc.data2d),
            (
                consts.h,
                consts.b,
                consts.massbound,
                consts.massfluid,
                consts.dp,
                consts.data2d
            ),
            "{}",
            xml.display()
        );
        let strip = |v: &[deltasph::case::commands::CommandAt]| -> Vec<String> {
            v.iter().map(|c| format!("{:?}", c.command)).collect()
        };
        assert_eq!(strip(&b.program), strip(&c.program), "{}", xml.display());
        assert_eq!(b.parameters, c.parameters, "{}", xml.display());
        checked += 1;
    }
    assert!(checked >= 100, "only {checked} cases checked");
}

/// The `property` of each particle block and the `<particles><properties>` section, for every
/// GenCase reference case that has them (29, one of which cannot load: [`CORPUS_LACKS_A_FILE`]):
/// resolved from the case's definition (its links,
/// floating bodies and property files) for GenCase's own blocks, they are GenCase's — the same
/// property list per block, the same `<link mk>` entries in the same order, and the same
/// definitions, in order, with the same values.
#[test]
fn particle_properties_match_gencase_references() {
    let Some(shared) = common::shared_dir() else {
        return;
    };
    let root = shared.join("compat-corpus/reference-gencase-v5.0");
    let mut checked = 0;
    for xml in common::files_under(&root, &|n| n.ends_with(".xml")) {
        let doc = Document::parse(&xml, &std::fs::read(&xml).unwrap()).unwrap();
        let Some(particles) = doc
            .root
            .child("execution")
            .and_then(|e| e.child("particles"))
        else {
            continue;
        };
        let Some(want) = particles.child("properties") else {
            continue;
        };
        let name = xml.file_stem().unwrap().to_str().unwrap();
        if CORPUS_LACKS_A_FILE.contains(&name) {
            continue;
        }
        let def = shared.join(format!("compat-corpus/dualsphysics/{name}/{name}_Def.xml"));
        let loaded = case::load(&def, &LoadOptions::default());
        let errors: Vec<String> = loaded.diags.errors().map(|d| d.to_string()).collect();
        let c = loaded
            .case
            .unwrap_or_else(|| panic!("{name}: definition does not load: {errors:?}"));
        let processed = case::load(&xml, &LoadOptions::default()).case.unwrap();
        let blocks = &processed.processed.as_ref().unwrap().blocks;
        let got = MkProperties::resolve(&c.properties, &c.floatings, blocks);

        let attr = |n: &Element, k: &str| n.attr(k).map(|a| a.value.clone());
        let want_blocks: Vec<Option<String>> = particles
            .children
            .iter()
            .filter(|n| n.has_attr("begin"))
            .map(|n| attr(n, "property"))
            .collect();
        assert_eq!(got.per_block, want_blocks, "{name}: block properties");
        let want_links: Vec<(String, String)> = want
            .child("links")
            .map(|l| l.children_named("link").collect())
            .unwrap_or_else(Vec::new)
            .into_iter()
            .map(|n| (attr(n, "mk").unwrap(), attr(n, "property").unwrap()))
            .collect();
        let got_links: Vec<(String, String)> = got
            .links
            .iter()
            .map(|(mks, l)| (format_mk_list(mks), l.clone()))
            .collect();
        assert_eq!(got_links, want_links, "{name}: links");
        let attrs = |n: &Element| -> Vec<(String, String)> {
            n.attrs
                .iter()
                .filter(|a| a.name != "name")
                .map(|a| (a.name.clone(), a.value.clone()))
                .collect()
        };
        let want_defs: Vec<_> = want
            .children_named("property")
            .map(|p| {
                let values: Vec<_> = p
                    .children
                    .iter()
                    .map(|v| (v.name.clone(), attrs(v)))
                    .collect();
                (attr(p, "name").unwrap(), attrs(p), values)
            })
            .collect();
        let got_defs: Vec<_> = got
            .definitions
            .iter()
            .map(|d| {
                let values: Vec<_> = d
                    .values
                    .iter()
                    .map(|v| (v.name.clone(), v.attrs.clone()))
                    .collect();
                (d.name.clone(), d.attrs.clone(), values)
            })
            .collect();
        assert_eq!(got_defs, want_defs, "{name}: definitions");
        checked += 1;
    }
    assert_eq!(
        checked,
        29 - CORPUS_LACKS_A_FILE.len(),
        "reference cases with properties"
    );
}

/// Reference cases with properties whose definition names a data file the corpus does not hold
/// (CaseSloshingAcc_LiquidGas's acceleration table), so that it does not load.
const CORPUS_LACKS_A_FILE: &[&str] = &["CaseSloshingAcc_LiquidGas"];
