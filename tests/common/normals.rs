//! mDBC normals for the tests' box-shaped tanks, computed as GenCase's geometry normals are:
//! from each wall particle to the nearest point of the fluid–wall interface, which lies dp/2
//! inside the first wall layer; zero beyond a reach (GenCase's `distanceh`·h).

use std::path::{Path, PathBuf};

use deltasph::io::particles::{read, write_gencase_file};

/// The normal of the boundary particle at `p` for the fluid region `[lo, hi]` (per axis; use
/// ±∞ for an open side): nearest point of the region − p, zero when farther than `reach`.
pub fn box_normal(p: [f64; 3], lo: [f64; 3], hi: [f64; 3], reach: f64) -> [f64; 3] {
    let n: [f64; 3] = std::array::from_fn(|k| p[k].clamp(lo[k], hi[k]) - p[k]);
    if n.iter().map(|v| v * v).sum::<f64>().sqrt() > reach {
        [0.0; 3]
    } else {
        n
    }
}

/// Writes `<dir>/<name>_Def.xml`, runs `deltasph gencase` on it and adds the [`box_normal`]s
/// of every boundary particle to `<dir>/<name>.bi4` as `BoundNor`. Returns `<dir>/<name>`, the
/// processed case to run.
pub fn gencase_with_box_normals(
    dir: &Path,
    name: &str,
    xml: &str,
    lo: [f64; 3],
    hi: [f64; 3],
    reach: f64,
) -> PathBuf {
    let def = dir.join(format!("{name}_Def.xml"));
    std::fs::write(&def, xml).expect("write the definition");
    let base = dir.join(name);
    let code = deltasph::cli::main(vec![
        "deltasph".into(),
        "gencase".into(),
        def.into_os_string(),
        base.clone().into_os_string(),
    ]);
    assert_eq!(code, 0, "deltasph gencase {name} failed");
    let bi4 = base.with_extension("bi4");
    let mut data = read(&bi4).expect("the generated particles");
    let nb = data.nfixed + data.nmoving + data.nfloat;
    let normals = data
        .idp
        .iter()
        .zip(&data.pos)
        .map(|(&id, &p)| {
            if u64::from(id) >= nb {
                [0.0; 3]
            } else {
                box_normal(p, lo, hi, reach).map(|v| v as f32)
            }
        })
        .collect();
    data.boundnor = Some(normals);
    write_gencase_file(&bi4, &data, "deltasph test normals").expect("rewrite the particles");
    base
}

/// `xml` (a case definition) with `Boundary=2` (mDBC) added to its parameters.
pub fn with_mdbc(xml: &str) -> String {
    xml.replacen(
        "    </parameters>",
        "      <parameter key=\"Boundary\" value=\"2\" />\n    </parameters>",
        1,
    )
}

/// Runs `deltasph run` on the processed case `base` into `out`.
pub fn run_processed(base: &Path, out: &Path) {
    run_processed_with(base, out, &[]);
}

/// [`run_processed`] with extra command-line flags (e.g. `-gpu`).
pub fn run_processed_with(base: &Path, out: &Path, flags: &[&str]) {
    let mut args = vec![
        "deltasph".into(),
        "run".into(),
        base.as_os_str().to_owned(),
        out.as_os_str().to_owned(),
    ];
    args.extend(flags.iter().map(|f| f.into()));
    let code = deltasph::cli::main(args);
    assert_eq!(code, 0, "deltasph run {} {flags:?} failed", base.display());
}
