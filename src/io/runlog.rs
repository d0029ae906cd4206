//! The solver's run reports: `Run.out`, `Run.csv`, `RunPARTs.csv`, in DualSPHysics v5.4's layout
//! (the reference runs in `shared/compat-corpus/reference-runs-v5.4/`).
//!
//! - [`RunOut`] appends the log as the run goes: banner, parameters (`Key=Value`), particle
//!   summary, one table line per PART, and the final summary whose key lines
//!   (`Steps of simulation..............: 8,199`) scripts grep. [`parse_run_out`] reads those key
//!   numbers back from any v5.x log, ours or official.
//! - [`write_run_csv`] writes the one-row `Run.csv`; [`read_run_csv`] reads any `Run.csv` by column.
//! - [`RunPartsCsv`] appends one `RunPARTs.csv` row per PART; [`read_run_parts_csv`] reads them.
//!
//! Number formats follow the solver: integers with thousands commas ([`thousands`]), C `%f` and
//! `%g` ([`fmt_g`]), and DualSPHysics' `RealStr` for doubles ([`real_str`]).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use super::partfiles::{BlockKind, RunHeader};
use crate::mklist::format_mk_list;

/// Why a run report could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum RunLogError {
    /// The file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A line does not have the expected layout.
    #[error("{}:{line}: {reason}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

// ---------------------------------------------------------------------------------------------
// Number and date formats
// ---------------------------------------------------------------------------------------------

/// `n` with thousands commas (`17,446`), as the solver prints counts.
pub fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// C's `%.{precision}g`: `precision` significant digits, trailing zeros removed, exponent form
/// (`1.5e-05`) below 1e-4 or from 10^precision on.
pub fn fmt_g(x: f64, precision: usize) -> String {
    let p = precision.max(1);
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return x.to_string().to_lowercase();
    }
    let (mantissa, exp) = sci_parts(x, p);
    if exp < -4 || exp >= p as i32 {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", strip_zeros(&mantissa), exp.abs())
    } else {
        let decimals = (p as i32 - 1 - exp).max(0) as usize;
        strip_zeros(&format!("{x:.decimals$}")).to_string()
    }
}

/// Mantissa and decimal exponent of `x` rounded to `digits` significant digits.
fn sci_parts(x: f64, digits: usize) -> (String, i32) {
    let sci = format!("{:.*e}", digits.max(1) - 1, x);
    match sci.split_once('e') {
        Some((m, e)) => (m.to_string(), e.parse().unwrap_or(0)),
        None => (sci, 0),
    }
}

/// Removes trailing zeros after a decimal point, and the point itself when nothing follows.
fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// DualSPHysics' `RealStr(v, 16, true)` for the doubles of `RunPARTs.csv` and `Run.out`: `%.16g`,
/// except that a value `%.16g` writes with an exponent is written in fixed point (16 significant
/// digits, trailing zeros removed) when that takes at most 21 characters. Derived from the
/// reference runs: `4.739559476716576e-05` but `0.0000472174545001037`, `0.0000118636604539775`.
pub fn real_str(x: f64) -> String {
    const DIGITS: i32 = 16;
    let g = fmt_g(x, DIGITS as usize);
    if !g.contains('e') {
        return g;
    }
    let (_, exp) = sci_parts(x, DIGITS as usize);
    let decimals = (DIGITS - 1 - exp).max(0) as usize;
    let fixed = strip_zeros(&format!("{x:.decimals$}")).to_string();
    if fixed.len() <= DIGITS as usize + 5 {
        fixed
    } else {
        g
    }
}

/// `t` as the solver prints dates, `dd-mm-yyyy HH:MM:SS` (in UTC; the solver uses local time).
pub fn datetime_string(t: SystemTime) -> String {
    let secs = t
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or_else(|e| -(e.duration().as_secs() as i64));
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let (y, m, d) = civil_from_days(days);
    format!(
        "{d:02}-{m:02}-{y:04} {:02}:{:02}:{:02}",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// Year, month, day of a day count since 1970-01-01 (proleptic Gregorian calendar).
fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// An 8-character run code of digits and lowercase letters (like `5cthvnum`) derived from `seed`,
/// for `RunCode` and the `Run.csv` `Rcode` column.
pub fn run_code(seed: u64) -> String {
    const ALPHABET: &[u8; 36] = b"0123456789abcdefghijklmnopqrstuvwxyz";
    let mut x = seed;
    (0..8)
        .map(|_| {
            // splitmix64 step: every seed bit affects every character.
            x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            char::from(ALPHABET[((z ^ (z >> 31)) % 36) as usize])
        })
        .collect()
}

/// `key` padded with dots to 33 characters, then `: value` (`Steps of simulation.....: 8,199`).
fn key_line(key: &str, value: &str) -> String {
    format!("{key:.<33}: {value}")
}

/// A runtime as the summaries print it: `0` for zero, else `%f`.
fn seconds(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        format!("{v:.6}")
    }
}

fn parse_count(s: &str) -> Option<u64> {
    s.replace(',', "").parse().ok()
}

fn parse_real(s: &str) -> Option<f64> {
    s.replace(',', "").parse().ok()
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> RunLogError + '_ {
    move |source| RunLogError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn read_text(path: &Path) -> Result<String, RunLogError> {
    let bytes = std::fs::read(path).map_err(io_error(path))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Appends `text` to `path` and syncs it, so the file is complete after every call.
fn append(path: &Path, text: &str) -> Result<(), RunLogError> {
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(io_error(path))?;
    f.write_all(text.as_bytes()).map_err(io_error(path))?;
    f.sync_data().map_err(io_error(path))
}

/// Creates (or truncates) `path` with `text`.
fn create(path: &Path, text: &str) -> Result<(), RunLogError> {
    std::fs::write(path, text).map_err(io_error(path))
}

// ---------------------------------------------------------------------------------------------
// Run.out
// ---------------------------------------------------------------------------------------------

/// First line of the PART table (v5.4).
pub const PART_TABLE_HEAD: &str =
    "PART   PartTime   TotalSteps   Steps    Particles    Cells        Time/Sec   Finish time        ";
/// Underline of the PART table (v5.4).
pub const PART_TABLE_RULE: &str =
    "=====  =========  ===========  =======  ===========  ===========  =========  ===================";

/// One line of the PART table of `Run.out`.
#[derive(Debug, Clone, PartialEq)]
pub struct PartLine {
    /// PART number.
    pub cpart: u32,
    /// Physical time of the PART in seconds.
    pub part_time: f64,
    /// Steps since the start.
    pub total_steps: u64,
    /// Steps since the previous PART.
    pub steps: u64,
    /// Particles simulated (`None` in v5.0/5.2 logs, which lack the column; written as `-`).
    pub particles: Option<u64>,
    /// Cells used (`None` in v5.0/5.2 logs; written as `-`).
    pub cells: Option<u64>,
    /// Runtime per physical second of this PART.
    pub time_per_sec: f64,
    /// Estimated finish time, `dd-mm-yyyy HH:MM:SS`.
    pub finish: String,
}

/// `line` in the v5.4 table layout: `00001   0.010201           49 ...`.
pub fn format_part_line(line: &PartLine) -> String {
    let opt = |v: Option<u64>| v.map_or_else(|| "-".into(), thousands);
    format!(
        "{:05}  {:>9.6}  {:>11}  {:>7}  {:>11}  {:>11}  {:>9.2}  {}",
        line.cpart,
        line.part_time,
        thousands(line.total_steps),
        thousands(line.steps),
        opt(line.particles),
        opt(line.cells),
        line.time_per_sec,
        line.finish
    )
}

/// The final summary of `Run.out`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutSummary {
    /// The run stopped early (`[Simulation INTERRUPTED ...]`).
    pub interrupted: bool,
    /// End date, `dd-mm-yyyy HH:MM:SS`.
    pub date: String,
    /// Particles at the start.
    pub particles: u64,
    /// Particles ever created, for runs whose particle count changes (inlets).
    pub particles_total: Option<u64>,
    /// Time steps clamped to DtMin.
    pub dts_min: u64,
    /// Particles excluded, all motives.
    pub excluded: u64,
    /// Of them, excluded for their density.
    pub excluded_rhop: u64,
    /// Of them, excluded for their velocity.
    pub excluded_vel: u64,
    /// Wall time of the whole run, seconds.
    pub total_runtime: f64,
    /// Wall time of the simulation loop, seconds.
    pub sim_runtime: f64,
    /// Simulation runtime per physical second.
    pub runtime_per_physical_second: f64,
    /// Steps per second of runtime.
    pub steps_per_second: f64,
    /// Steps of the whole run.
    pub steps: u64,
    /// PART files saved.
    pub part_files: u64,
    /// Most particles at any time.
    pub max_particles: u64,
    /// Most cells at any time.
    pub max_cells: u64,
    /// CPU memory allocated, bytes.
    pub cpu_memory: u64,
    /// `[CPU Timers]` block: name and seconds (empty: no block).
    pub timers: Vec<(String, f64)>,
}

/// The lines of the final summary, from `[Simulation finished ...]` to the timers.
pub fn summary_lines(s: &RunOutSummary) -> Vec<String> {
    let state = if s.interrupted {
        "INTERRUPTED"
    } else {
        "finished"
    };
    let mut out = vec![
        format!("[Simulation {state}  {}]", s.date),
        key_line("Particles of simulation (initial)", &thousands(s.particles)),
    ];
    if let Some(n) = s.particles_total {
        out.push(key_line("Particles of simulation (total)", &thousands(n)));
    }
    out.push(key_line("DTs adjusted to DtMin", &thousands(s.dts_min)));
    out.push(key_line("Excluded particles", &thousands(s.excluded)));
    if s.excluded_rhop > 0 {
        out.push(format!(
            "Excluded particles due to RhopOut: {}",
            thousands(s.excluded_rhop)
        ));
    }
    if s.excluded_vel > 0 {
        out.push(format!(
            "Excluded particles due to Velocity: {}",
            thousands(s.excluded_vel)
        ));
    }
    let sec = |v: f64| format!("{v:.6} sec.");
    out.extend([
        key_line("Total Runtime", &sec(s.total_runtime)),
        key_line("Simulation Runtime", &sec(s.sim_runtime)),
        key_line(
            "Runtime per physical second",
            &sec(s.runtime_per_physical_second),
        ),
        key_line("Steps per second", &format!("{:.6}", s.steps_per_second)),
        key_line("Steps of simulation", &thousands(s.steps)),
        key_line("PART files", &thousands(s.part_files)),
        key_line("Maximum number of particles", &thousands(s.max_particles)),
        key_line("Maximum number of cells", &thousands(s.max_cells)),
        key_line(
            "CPU Memory",
            &format!(
                "{} ({:.2} MiB)",
                thousands(s.cpu_memory),
                s.cpu_memory as f64 / (1024.0 * 1024.0)
            ),
        ),
    ]);
    if !s.timers.is_empty() {
        out.push(" ".into());
        out.push("[CPU Timers]".into());
        for (name, v) in &s.timers {
            out.push(key_line(name, &format!("{} sec.", seconds(*v))));
        }
    }
    out
}

/// The case lines of the parameter block, formatted as the solver prints them
/// (`CaseName="CaseDambreak"`, `CaseNp=17,446`, `CteB=156960`, `Gravity=(0,0,-9.81)`, ...).
pub fn case_parameters(h: &RunHeader) -> Vec<(String, String)> {
    let c = h.counts();
    let g = |x: f64| fmt_g(x, 7);
    let [gx, gy, gz] = h.gravity.map(|x| g(f64::from(x)));
    [
        ("CaseName", format!("\"{}\"", h.case_name)),
        ("CaseNp", thousands(c.np)),
        ("CaseNbound", thousands(c.np - c.fluid)),
        ("CaseNfixed", thousands(c.fixed)),
        ("CaseNmoving", thousands(c.moving)),
        ("CaseNfloat", thousands(c.floating)),
        ("CaseNfluid", thousands(c.fluid)),
        ("Dp", real_str(h.dp)),
        ("CteB", g(h.b)),
        ("Gamma", g(h.gamma)),
        ("RhopZero", g(h.rhop0)),
        ("MassFluid", g(h.massfluid)),
        ("MassBound", g(h.massbound)),
        ("Gravity", format!("({gx},{gy},{gz})")),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

/// The `Particle summary:` block and the `Total particles`/`Total MK blocks` lines.
pub fn particle_summary_lines(h: &RunHeader) -> Vec<String> {
    let kinds = [
        (BlockKind::Fixed, "Fixed...."),
        (BlockKind::Moving, "Moving..."),
        (BlockKind::Floating, "Floating."),
        (BlockKind::Fluid, "Fluid...."),
    ];
    let mut out = vec!["Particle summary:".to_string()];
    let mut begin = 0u64;
    let mut nblocks = [0usize; 4];
    for (i, (kind, label)) in kinds.iter().enumerate() {
        let blocks: Vec<_> = h.mk_blocks.iter().filter(|b| b.kind == *kind).collect();
        nblocks[i] = blocks.len();
        let n: u64 = blocks.iter().map(|b| u64::from(b.count)).sum();
        if n == 0 {
            out.push(format!("  {label}: 0"));
            continue;
        }
        let mks: Vec<u32> = blocks.iter().map(|b| b.mk).collect();
        out.push(format!(
            "  {label}: {}  id:({begin}-{})   MKs:{} ({})",
            thousands(n),
            begin + n - 1,
            blocks.len(),
            format_mk_list(&mks)
        ));
        begin += n;
    }
    let c = h.counts();
    let [fx, mv, ft, fl] = nblocks;
    out.push(String::new());
    out.push(format!(
        "Total particles: {} (bound={} (fx={} mv={} ft={}) fluid={})",
        thousands(c.np),
        c.np - c.fluid,
        c.fixed,
        c.moving,
        c.floating,
        c.fluid
    ));
    out.push(format!(
        "Total MK blocks: {} (bound={} (fx={fx} mv={mv} ft={ft}) fluid={fl})",
        h.mk_blocks.len(),
        fx + mv + ft
    ));
    out
}

/// The `Run.out` log, appended line by line as the run goes (each call reaches the disk, so an
/// interrupted run keeps its log).
#[derive(Debug)]
pub struct RunOut {
    path: PathBuf,
}

impl RunOut {
    /// Creates (or truncates) the log with the banner: two empty lines, `app_name` and its
    /// underline, as the solver starts its log.
    pub fn create(path: impl Into<PathBuf>, app_name: &str) -> Result<Self, RunLogError> {
        let path = path.into();
        let rule = "=".repeat(app_name.len() + 1);
        create(&path, &format!("\n\n{app_name}\n{rule}\n"))?;
        Ok(Self { path })
    }

    /// The log file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends one line of free text (notes, warnings).
    pub fn line(&mut self, text: &str) -> Result<(), RunLogError> {
        append(&self.path, &format!("{text}\n"))
    }

    /// Appends the `**3D-Simulation parameters:` (or 2D) block of `Key=Value` lines.
    pub fn parameters(
        &mut self,
        data2d: bool,
        params: &[(String, String)],
    ) -> Result<(), RunLogError> {
        let mut text = format!("**{}D-Simulation parameters:\n", if data2d { 2 } else { 3 });
        for (k, v) in params {
            text.push_str(&format!("{k}={v}\n"));
        }
        append(&self.path, &text)
    }

    /// Appends the particle summary of the case.
    pub fn particle_summary(&mut self, header: &RunHeader) -> Result<(), RunLogError> {
        self.lines(&particle_summary_lines(header))
    }

    /// Appends `[Initialising simulation (code)  date]` and the PART table head.
    pub fn part_table_head(&mut self, run_code: &str, date: &str) -> Result<(), RunLogError> {
        self.lines(&[
            String::new(),
            format!("[Initialising simulation ({run_code})  {date}]"),
            PART_TABLE_HEAD.into(),
            PART_TABLE_RULE.into(),
        ])
    }

    /// Appends one PART table line.
    pub fn part(&mut self, line: &PartLine) -> Result<(), RunLogError> {
        self.line(&format_part_line(line))
    }

    /// Appends the final summary and `Finished execution (code=0).`.
    pub fn finish(&mut self, summary: &RunOutSummary) -> Result<(), RunLogError> {
        let mut lines = vec![String::new()];
        lines.extend(summary_lines(summary));
        lines.extend([" ".into(), "Finished execution (code=0).".into()]);
        self.lines(&lines)
    }

    fn lines(&mut self, lines: &[String]) -> Result<(), RunLogError> {
        let mut text = lines.join("\n");
        text.push('\n');
        append(&self.path, &text)
    }
}

/// The key numbers of a `Run.out` (ours or any official v5.x log). Values missing from the log
/// (an interrupted run has no summary) are `None`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunOutInfo {
    /// The summary says `[Simulation finished ...]`.
    pub finished: bool,
    /// `Particles of simulation (initial)`.
    pub particles: Option<u64>,
    /// `Steps of simulation`.
    pub steps: Option<u64>,
    /// `Steps per second`.
    pub steps_per_second: Option<f64>,
    /// `Total Runtime`, seconds.
    pub total_runtime: Option<f64>,
    /// `Simulation Runtime`, seconds.
    pub sim_runtime: Option<f64>,
    /// `Runtime per physical second` (`Time per second of simulation` in older logs).
    pub runtime_per_physical_second: Option<f64>,
    /// `Excluded particles`.
    pub excluded: Option<u64>,
    /// `PART files`.
    pub part_files: Option<u64>,
    /// `Maximum number of particles`.
    pub max_particles: Option<u64>,
    /// `Maximum number of cells`.
    pub max_cells: Option<u64>,
    /// The PART table, in log order.
    pub parts: Vec<PartLine>,
}

impl RunOutInfo {
    /// Physical time reached: the time of the last PART line.
    pub fn physical_time(&self) -> Option<f64> {
        self.parts.last().map(|p| p.part_time)
    }
}

/// Reads the key numbers and the PART table of a `Run.out`.
pub fn parse_run_out(path: impl AsRef<Path>) -> Result<RunOutInfo, RunLogError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_run_out_text(&text).map_err(|(line, reason)| RunLogError::Parse {
        path: path.to_path_buf(),
        line,
        reason,
    })
}

/// [`parse_run_out`] on text; errors are (1-based line, reason).
pub fn parse_run_out_text(text: &str) -> Result<RunOutInfo, (usize, String)> {
    let mut info = RunOutInfo::default();
    let mut in_table = false;
    let mut prev = "";
    for (i, line) in text.lines().enumerate() {
        let bad = |reason: String| (i + 1, reason);
        if line.starts_with("=====") && prev.starts_with("PART ") {
            in_table = true;
        } else if line.starts_with("[Simulation ") {
            in_table = false;
            info.finished = line.starts_with("[Simulation finished");
        } else if in_table && is_part_row(line) {
            info.parts.push(parse_part_line(line).map_err(bad)?);
        } else if let Some((key, value)) = line.split_once(": ") {
            summary_key(&mut info, key.trim_end_matches('.'), value.trim()).map_err(bad)?;
        }
        prev = line;
    }
    Ok(info)
}

/// True for a PART table line: `00001 ...` (v5.4) or `Part_0001 ...` (v5.0/5.2).
fn is_part_row(line: &str) -> bool {
    let first = line.split_whitespace().next().unwrap_or("");
    let digits = first.strip_prefix("Part_").unwrap_or(first);
    digits.len() >= 4 && digits.bytes().all(|b| b.is_ascii_digit())
}

/// A PART table line, in the v5.4 (8 columns) or v5.0/5.2 (6 columns) layout.
fn parse_part_line(line: &str) -> Result<PartLine, String> {
    let t: Vec<&str> = line.split_whitespace().collect();
    let v54 = !t.first().is_some_and(|f| f.starts_with("Part_"));
    let ncols = if v54 { 9 } else { 7 };
    if t.len() != ncols {
        return Err(format!(
            "PART line has {} fields, expected {ncols}",
            t.len()
        ));
    }
    let bad = |what: &str, s: &str| format!("PART line: {what} {s:?} is not a number");
    let count = |what: &str, s: &str| parse_count(s).ok_or_else(|| bad(what, s));
    let real = |what: &str, s: &str| parse_real(s).ok_or_else(|| bad(what, s));
    let opt = |what: &str, s: &str| {
        if s == "-" {
            Ok(None)
        } else {
            count(what, s).map(Some)
        }
    };
    let cpart_text = t[0].trim_start_matches("Part_");
    let (particles, cells, rest) = if v54 {
        (opt("particles", t[4])?, opt("cells", t[5])?, 6)
    } else {
        (None, None, 4)
    };
    Ok(PartLine {
        cpart: cpart_text.parse().map_err(|_| bad("PART", t[0]))?,
        part_time: real("time", t[1])?,
        total_steps: count("total steps", t[2])?,
        steps: count("steps", t[3])?,
        particles,
        cells,
        time_per_sec: real("time/sec", t[rest])?,
        finish: format!("{} {}", t[rest + 1], t[rest + 2]),
    })
}

/// Stores the value of one summary key line; unknown keys are left alone.
fn summary_key(info: &mut RunOutInfo, key: &str, value: &str) -> Result<(), String> {
    let first = value.split_whitespace().next().unwrap_or("");
    let count = || {
        parse_count(first)
            .map(Some)
            .ok_or_else(|| format!("{key}: {first:?} is not a count"))
    };
    let real = || {
        parse_real(first)
            .map(Some)
            .ok_or_else(|| format!("{key}: {first:?} is not a number"))
    };
    match key {
        "Particles of simulation (initial)" => info.particles = count()?,
        "Steps of simulation" => info.steps = count()?,
        "Steps per second" => info.steps_per_second = real()?,
        "Total Runtime" => info.total_runtime = real()?,
        "Simulation Runtime" => info.sim_runtime = real()?,
        "Runtime per physical second" | "Time per second of simulation" => {
            info.runtime_per_physical_second = real()?
        }
        "Excluded particles" => info.excluded = count()?,
        "PART files" => info.part_files = count()?,
        "Maximum number of particles" => info.max_particles = count()?,
        "Maximum number of cells" => info.max_cells = count()?,
        _ => {}
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Run.csv
// ---------------------------------------------------------------------------------------------

/// The fixed columns of the v5.4 `Run.csv` header, before the timers.
pub const RUN_CSV_COLUMNS: [&str; 26] = [
    "RunName",
    "Rcode-VersionInfo",
    "DateTime",
    "Np",
    "TSimul",
    "TSeg",
    "TTotal",
    "MemCpu",
    "MemGpu",
    "MemGpuCells",
    "Steps",
    "GPIPS",
    "PhysicalTime",
    "PartFiles",
    "PartsOut",
    "MaxParticles",
    "MaxCells",
    "Hardware",
    "RunMode",
    "Configuration",
    "Nbound",
    "Nfixed",
    "Dp",
    "H",
    "PartsOutRho",
    "PartsOutVel",
];

/// The timer columns of the v5.4 CPU solver, in header order.
pub const V54_TIMERS: [&str; 20] = [
    "VA-Init",
    "NL-Limits",
    "NL-MakeSort",
    "NL-SortData",
    "NL-OutCheck",
    "CF-PreForces",
    "CF-PreMDBC",
    "CF-Forces",
    "SU-Shifting",
    "SU-ComputeStep",
    "SU-Floating",
    "SU-Motion",
    "SU-Periodic",
    "SU-ResizeNp",
    "SU-SavePart",
    "SU-Chrono",
    "SU-Moorings",
    "SU-InOut",
    "SU-Gauges",
    "SU-FlexStruc",
];

/// The content of `Run.csv`: one row summarising a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// `RunName` (the case name by default).
    pub run_name: String,
    /// Run code, first half of `Rcode-VersionInfo`.
    pub run_code: String,
    /// Program and version, second half of `Rcode-VersionInfo`.
    pub app_name: String,
    /// `DateTime`: start of the run.
    pub date: String,
    /// `Np`: particles at the start.
    pub np: u64,
    /// `TSimul`: simulation runtime, seconds.
    pub sim_runtime: f64,
    /// `TSeg`: runtime per physical second.
    pub runtime_per_physical_second: f64,
    /// `TTotal`: total runtime, seconds.
    pub total_runtime: f64,
    /// `MemCpu`: CPU memory, bytes.
    pub mem_cpu: u64,
    /// `MemGpu`: GPU memory, bytes.
    pub mem_gpu: u64,
    /// `MemGpuCells`: GPU memory for cells, bytes.
    pub mem_gpu_cells: u64,
    /// `Steps`.
    pub steps: u64,
    /// `GPIPS` (GPU runs; empty on the CPU).
    pub gpips: Option<f64>,
    /// `PhysicalTime`: physical time reached, seconds.
    pub physical_time: f64,
    /// `PartFiles`: PART files saved.
    pub part_files: u64,
    /// `PartsOut`: particles excluded.
    pub parts_out: u64,
    /// `MaxParticles`.
    pub max_particles: u64,
    /// `MaxCells`.
    pub max_cells: u64,
    /// `Hardware` (`CPU`, or the GPU name).
    pub hardware: String,
    /// `RunMode` (`CellsFull - Pos-Double - OpenMP(Threads:2)`).
    pub run_mode: String,
    /// `Configuration` (`CaseDambreak - 3D - DBC - Verlet - ...`).
    pub configuration: String,
    /// `Nbound`: boundary particles.
    pub nbound: u64,
    /// `Nfixed`: fixed boundary particles.
    pub nfixed: u64,
    /// `Dp`.
    pub dp: f64,
    /// `H`.
    pub h: f64,
    /// `PartsOutRho`: excluded for their density.
    pub parts_out_rho: u64,
    /// `PartsOutVel`: excluded for their velocity.
    pub parts_out_vel: u64,
    /// Timer columns: name and seconds ([`V54_TIMERS`] gives the official set).
    pub timers: Vec<(String, f64)>,
}

/// The header line of `Run.csv` for `s` (`#RunName;...` plus its timer names).
pub fn run_csv_header(s: &RunSummary) -> String {
    let names = RUN_CSV_COLUMNS
        .iter()
        .copied()
        .chain(s.timers.iter().map(|(n, _)| n.as_str()));
    format!("#{}", names.collect::<Vec<_>>().join(";"))
}

/// The data line of `Run.csv` for `s`.
pub fn run_csv_row(s: &RunSummary) -> String {
    let f = |v: f64| format!("{v:.6}");
    let mut cols = vec![
        s.run_name.clone(),
        format!("{}-{}", s.run_code, s.app_name),
        s.date.clone(),
        thousands(s.np),
        f(s.sim_runtime),
        f(s.runtime_per_physical_second),
        f(s.total_runtime),
        thousands(s.mem_cpu),
        thousands(s.mem_gpu),
        thousands(s.mem_gpu_cells),
        thousands(s.steps),
        s.gpips.map(f).unwrap_or_default(),
        f(s.physical_time),
        thousands(s.part_files),
        thousands(s.parts_out),
        thousands(s.max_particles),
        thousands(s.max_cells),
        s.hardware.clone(),
        s.run_mode.clone(),
        s.configuration.clone(),
        thousands(s.nbound),
        thousands(s.nfixed),
        f(s.dp),
        f(s.h),
        thousands(s.parts_out_rho),
        thousands(s.parts_out_vel),
    ];
    cols.extend(s.timers.iter().map(|(_, v)| fmt_g(*v, 6)));
    cols.join(";")
}

/// Writes `Run.csv` (header and one row) atomically.
pub fn write_run_csv(path: impl AsRef<Path>, s: &RunSummary) -> Result<(), RunLogError> {
    let path = path.as_ref();
    let text = format!("{}\n{}\n", run_csv_header(s), run_csv_row(s));
    super::atomic::write_atomic(path, text.as_bytes()).map_err(io_error(path))
}

/// A `Run.csv` read by column name (any version: columns differ between v5.2 and v5.4).
#[derive(Debug, Clone, PartialEq)]
pub struct RunCsv {
    /// Column names, without the leading `#`.
    pub columns: Vec<String>,
    /// The row's values, one per column.
    pub values: Vec<String>,
}

impl RunCsv {
    /// The text of column `name`.
    pub fn get(&self, name: &str) -> Option<&str> {
        let i = self.columns.iter().position(|c| c == name)?;
        self.values.get(i).map(String::as_str)
    }

    /// Column `name` as a number (thousands commas removed); `None` when absent, empty or not
    /// a number.
    pub fn number(&self, name: &str) -> Option<f64> {
        self.get(name).and_then(parse_real)
    }
}

/// Reads a `Run.csv`: the `#`-prefixed header and the first data row, which must have as many
/// values as the header has columns.
pub fn read_run_csv(path: impl AsRef<Path>) -> Result<RunCsv, RunLogError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    let bad = |line: usize, reason: String| RunLogError::Parse {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut lines = text.lines();
    let header = lines
        .next()
        .and_then(|l| l.strip_prefix('#'))
        .ok_or_else(|| bad(1, "the header does not start with '#'".into()))?;
    let row = lines
        .next()
        .ok_or_else(|| bad(2, "the data row is missing".into()))?;
    let columns: Vec<String> = header.split(';').map(str::to_string).collect();
    let values: Vec<String> = row.split(';').map(str::to_string).collect();
    if values.len() != columns.len() {
        return Err(bad(
            2,
            format!("{} values for {} columns", values.len(), columns.len()),
        ));
    }
    Ok(RunCsv { columns, values })
}

// ---------------------------------------------------------------------------------------------
// RunPARTs.csv
// ---------------------------------------------------------------------------------------------

/// The header of `RunPARTs.csv` (v5.4).
pub const RUN_PARTS_HEADER: &str = "Part;TimeStep [s];Steps;DTsMin;PartRuntime [s];NpSave;NpSim;NpNew;NpOut;NctSim;NpAlloc [X];NctAlloc [X];SimRuntime [s];NpbSim;NpfSim;NpNormal;NpOutPos;NpOutRho;NpOutMov;DtMin [s];DtMax [s];MemCPU [MiB];MemGPU [MiB];MemGPU_Cells [MiB];NpAlloc;NctAlloc";

/// The column legend the solver appends to `RunPARTs.csv` when the run ends.
pub const RUN_PARTS_FOOTER: [&str; 26] = [
    "# Part:  Number of output file with particles data.",
    "# TimeStep [s]:  Physical time of simulation.",
    "# Steps:  Number of calculation steps since the previous PART.",
    "# DTsMin:  Number of times the Dt is updated with the minimum allowed value (can be 2 times per step when Symplectic is used).",
    "# PartRuntime [s]:  Runtime of last PART simulation.",
    "# NpSave:  Number of selected particles to save.",
    "# NpSim:  Number of particles used in simulation (normal + periodic particles).",
    "# NpNew:  Number of new fluid particles created by inlet conditions since the previous PART.",
    "# NpOut:  Number of excluded fluid particles since the previous PART.",
    "# NctSim:  Number of cells used in simulation for particle search.",
    "# NpAlloc [X]:  Over-allocation memory for particles NpAlloc/NpSim.",
    "# NctAlloc [X]:  Over-allocation memory for cells NctAlloc/NctSim.",
    "# SimRuntime [s]:  Total runtime of simulation (initialisation tasks not included).",
    "# NpbSim:  Number of fixed and moving particles (includes periodic particles).",
    "# NpfSim:  Number of fluid and floating particles (includes periodic particles).",
    "# NpNormal:  Total number of particles without periodic particles.",
    "# NpOutPos:  Number of excluded particles due to invalid position.",
    "# NpOutRho:  Number of excluded particles due to invalid density.",
    "# NpOutMov:  Number of excluded particles due to invalid movement.",
    "# DtMin [s]:  Minimum value of Dt since the previous PART.",
    "# DtMax [s]:  Maximum value of Dt since the previous PART.",
    "# MemCPU [MiB]:  Current CPU memory allocated (only includes the most memory intensive objects).",
    "# MemGPU [MiB]:  Current GPU memory allocated (only includes the most memory intensive objects).",
    "# MemGPU_Cells [MiB]:  Current GPU memory allocated for cells according to NctAlloc.",
    "# NpAlloc:  Number of supported particles with memory allocated.",
    "# NctAlloc:  Number of supported cells with memory allocated.",
];

/// One row of `RunPARTs.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunPartRow {
    /// `Part`.
    pub part: u32,
    /// `TimeStep [s]`.
    pub timestep: f64,
    /// `Steps` since the previous PART.
    pub steps: u64,
    /// `DTsMin`: time steps clamped to DtMin since the previous PART.
    pub dts_min: u64,
    /// `PartRuntime [s]`.
    pub part_runtime: f64,
    /// `NpSave`.
    pub np_save: u64,
    /// `NpSim`.
    pub np_sim: u64,
    /// `NpNew`.
    pub np_new: u64,
    /// `NpOut`.
    pub np_out: u64,
    /// `NctSim`.
    pub nct_sim: u64,
    /// `NpAlloc [X]`: NpAlloc / NpSim.
    pub np_alloc_ratio: f64,
    /// `NctAlloc [X]`: NctAlloc / NctSim.
    pub nct_alloc_ratio: f64,
    /// `SimRuntime [s]`.
    pub sim_runtime: f64,
    /// `NpbSim`.
    pub npb_sim: u64,
    /// `NpfSim`.
    pub npf_sim: u64,
    /// `NpNormal`.
    pub np_normal: u64,
    /// `NpOutPos`.
    pub np_out_pos: u64,
    /// `NpOutRho`.
    pub np_out_rho: u64,
    /// `NpOutMov`.
    pub np_out_mov: u64,
    /// `DtMin [s]`.
    pub dt_min: f64,
    /// `DtMax [s]`.
    pub dt_max: f64,
    /// `MemCPU [MiB]`.
    pub mem_cpu_mib: f64,
    /// `MemGPU [MiB]`.
    pub mem_gpu_mib: f64,
    /// `MemGPU_Cells [MiB]`.
    pub mem_gpu_cells_mib: f64,
    /// `NpAlloc`.
    pub np_alloc: u64,
    /// `NctAlloc`.
    pub nct_alloc: u64,
}

/// `row` as a `RunPARTs.csv` line: counts with thousands commas (the PART number without),
/// times and dts as `RealStr`, runtimes, ratios and memory as `%f`.
pub fn format_run_part_row(r: &RunPartRow) -> String {
    let f = |v: f64| format!("{v:.6}");
    let k = thousands;
    [
        r.part.to_string(),
        real_str(r.timestep),
        k(r.steps),
        k(r.dts_min),
        f(r.part_runtime),
        k(r.np_save),
        k(r.np_sim),
        k(r.np_new),
        k(r.np_out),
        k(r.nct_sim),
        f(r.np_alloc_ratio),
        f(r.nct_alloc_ratio),
        f(r.sim_runtime),
        k(r.npb_sim),
        k(r.npf_sim),
        k(r.np_normal),
        k(r.np_out_pos),
        k(r.np_out_rho),
        k(r.np_out_mov),
        real_str(r.dt_min),
        real_str(r.dt_max),
        f(r.mem_cpu_mib),
        f(r.mem_gpu_mib),
        f(r.mem_gpu_cells_mib),
        k(r.np_alloc),
        k(r.nct_alloc),
    ]
    .join(";")
}

/// A `RunPARTs.csv` row from its fields.
fn parse_run_part_row(line: &str) -> Result<RunPartRow, String> {
    let t: Vec<&str> = line.split(';').collect();
    if t.len() != 26 {
        return Err(format!("{} fields, expected 26", t.len()));
    }
    let name = |i: usize| RUN_PARTS_HEADER.split(';').nth(i).unwrap_or("?");
    let c = |i: usize| {
        parse_count(t[i]).ok_or_else(|| format!("{}: {:?} is not a count", name(i), t[i]))
    };
    let r = |i: usize| {
        parse_real(t[i]).ok_or_else(|| format!("{}: {:?} is not a number", name(i), t[i]))
    };
    Ok(RunPartRow {
        part: t[0]
            .parse()
            .map_err(|_| format!("Part: {:?} is not a PART number", t[0]))?,
        timestep: r(1)?,
        steps: c(2)?,
        dts_min: c(3)?,
        part_runtime: r(4)?,
        np_save: c(5)?,
        np_sim: c(6)?,
        np_new: c(7)?,
        np_out: c(8)?,
        nct_sim: c(9)?,
        np_alloc_ratio: r(10)?,
        nct_alloc_ratio: r(11)?,
        sim_runtime: r(12)?,
        npb_sim: c(13)?,
        npf_sim: c(14)?,
        np_normal: c(15)?,
        np_out_pos: c(16)?,
        np_out_rho: c(17)?,
        np_out_mov: c(18)?,
        dt_min: r(19)?,
        dt_max: r(20)?,
        mem_cpu_mib: r(21)?,
        mem_gpu_mib: r(22)?,
        mem_gpu_cells_mib: r(23)?,
        np_alloc: c(24)?,
        nct_alloc: c(25)?,
    })
}

/// `RunPARTs.csv`, one row appended per PART (each reaching the disk), and the legend at the end.
#[derive(Debug)]
pub struct RunPartsCsv {
    path: PathBuf,
}

impl RunPartsCsv {
    /// Creates (or truncates) the file with the official header.
    pub fn create(path: impl Into<PathBuf>) -> Result<Self, RunLogError> {
        let path = path.into();
        create(&path, &format!("{RUN_PARTS_HEADER}\n"))?;
        Ok(Self { path })
    }

    /// Appends the row of one PART.
    pub fn append(&mut self, row: &RunPartRow) -> Result<(), RunLogError> {
        append(&self.path, &format!("{}\n", format_run_part_row(row)))
    }

    /// Appends the empty line and the column legend the solver writes when the run ends.
    pub fn finish(self) -> Result<(), RunLogError> {
        append(&self.path, &format!("\n{}\n", RUN_PARTS_FOOTER.join("\n")))
    }
}

/// Reads the rows of a `RunPARTs.csv`, skipping empty lines and `#` comments. The header must be
/// [`RUN_PARTS_HEADER`].
pub fn read_run_parts_csv(path: impl AsRef<Path>) -> Result<Vec<RunPartRow>, RunLogError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    let bad = |line: usize, reason: String| RunLogError::Parse {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h == RUN_PARTS_HEADER => {}
        _ => {
            return Err(bad(
                1,
                "the header is not the v5.4 RunPARTs.csv header".into(),
            ))
        }
    }
    lines
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|(i, l)| parse_run_part_row(l).map_err(|reason| bad(i + 1, reason)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands_inserts_commas_every_three_digits() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(1000), "1,000");
        assert_eq!(thousands(17446), "17,446");
        assert_eq!(thousands(2_752_016), "2,752,016");
    }

    #[test]
    fn fmt_g_matches_c_printf() {
        assert_eq!(fmt_g(530.111, 6), "530.111");
        assert_eq!(fmt_g(0.852120, 6), "0.85212");
        assert_eq!(fmt_g(0.0, 6), "0");
        assert_eq!(fmt_g(107209.2890625, 7), "107209.3");
        assert_eq!(fmt_g(-1.560273e9, 7), "-1.560273e+09");
        assert_eq!(fmt_g(1.5e-5, 6), "1.5e-05");
        assert_eq!(fmt_g(123456.0, 6), "123456");
        assert_eq!(fmt_g(1234567.0, 6), "1.23457e+06");
        assert_eq!(fmt_g(0.0001, 6), "0.0001");
        assert_eq!(fmt_g(9.9999996, 6), "10");
        assert_eq!(fmt_g(f64::NAN, 6), "nan");
        assert_eq!(fmt_g(f64::NEG_INFINITY, 6), "-inf");
    }

    #[test]
    fn real_str_follows_the_reference_runs() {
        assert_eq!(real_str(0.0), "0");
        assert_eq!(real_str(0.010201310177137185), "0.01020131017713719");
        assert_eq!(real_str(4.739559476716576e-05), "4.739559476716576e-05");
        assert_eq!(real_str(4.72174545001037e-05), "0.0000472174545001037");
        assert_eq!(real_str(1.18636604539775e-05), "0.0000118636604539775");
        // 16 significant digits, not the shortest round-trip form (0.30000000000000004).
        assert_eq!(real_str(0.1 + 0.2), "0.3");
    }

    #[test]
    fn dates_are_day_month_year() {
        let t = |s: u64| UNIX_EPOCH + std::time::Duration::from_secs(s);
        assert_eq!(datetime_string(t(0)), "01-01-1970 00:00:00");
        assert_eq!(datetime_string(t(951_782_400)), "29-02-2000 00:00:00");
        assert_eq!(datetime_string(t(1_765_633_153)), "13-12-2025 13:39:13");
    }

    #[test]
    fn run_codes_are_eight_base36_characters_and_vary() {
        let a = run_code(1);
        assert_eq!(a.len(), 8);
        assert!(a
            .bytes()
            .all(|b| b.is_ascii_digit() || b.is_ascii_lowercase()));
        assert_ne!(a, run_code(2));
        assert_eq!(a, run_code(1));
    }
}
