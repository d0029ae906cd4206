//! The gauges of `<special><gauges>` computed during the run, as DualSPHysics' `JGaugeSystem`
//! does: each gauge is measured at its own `computedt` (default `TimeOut`; 0 = every step) within
//! `computetime` (default the whole run), including t = 0, and a measurement is recorded in its
//! CSV when `output` is on (DualSPHysics' default is off) at `outputdt` (default `TimeOut`;
//! 0 = every measurement) within `outputtime`. Rows are appended to
//! `Gauges{Vel|SWL|MaxZ|Force}_<name>.csv` at every PART. `CfgGauge_InitPoints.vtk` is written
//! at the start and, for a gauge with `savevtkpart`, its last measurement in
//! `gaugesvtks/Gauges…_<name>_XXXX.vtk` at every PART XXXX ([`vtk`]).
//!
//! - [`measure`] — what each gauge computes.
//! - [`row`] — the file names, headers and rows.
//! - [`vtk`] — the gauge VTK files.

pub mod measure;
pub mod row;
pub mod vtk;

use std::path::{Path, PathBuf};

use crate::case::sections::{Gauge, GaugeConfig, GaugeKind, Gauges, Scaled};
use crate::io::partfiles::{BlockKind, RunHeader};
use crate::post::dataset::{DataSet, Frame};
use crate::post::forces::ForceOptions;
use crate::post::select::MkSet;

use super::csv_file::CsvFile;
use super::schedule::Timing;
use measure::{Field, Measure, Reading};

/// What the run's timing gives the gauges' defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunTimes {
    /// `TimeMax` [s].
    pub time_max: f64,
    /// `TimeOut` [s].
    pub time_out: f64,
}

/// One gauge of the run.
#[derive(Debug)]
struct Item {
    measure: Measure,
    compute: Timing,
    /// `None` when `output` is off.
    output: Option<Timing>,
    csv: CsvFile,
    name: String,
    /// `savevtkpart`.
    vtk: bool,
    /// A force gauge's mkbound centre at the start (set by [`GaugeSet::start`]).
    center: [f64; 3],
    /// The last measurement, written to the PART's VTK.
    last: Option<Reading>,
}

/// The gauges of a run, their CSVs and VTK files.
#[derive(Debug)]
pub struct GaugeSet {
    items: Vec<Item>,
    out_dir: PathBuf,
    /// The cell size DualSPHysics spaces MaxZ's definition points by: the kernel size 2h.
    cell: f64,
    /// The domain the initial points are checked against.
    domain: vtk::Domain,
}

impl GaugeSet {
    /// The gauges of `gauges` for a run with header `head` and times `times`, writing into
    /// `out_dir`. Returns them with the warnings about options not modelled; an inconsistent
    /// gauge (a repeated name, a length not positive, an mkbound the case lacks) is an error
    /// naming `file` and the gauge.
    pub fn new(
        gauges: &Gauges,
        head: &RunHeader,
        times: RunTimes,
        out_dir: &Path,
        file: &str,
    ) -> anyhow::Result<(GaugeSet, Vec<String>)> {
        let mut items = Vec::new();
        let mut warnings = Vec::new();
        let mut names: Vec<&str> = Vec::new();
        for g in &gauges.gauges {
            let what = format!("{file}: gauge {:?}", g.name);
            anyhow::ensure!(
                !names.contains(&g.name.as_str()),
                "{what}: the name is used by another gauge"
            );
            anyhow::ensure!(
                !g.name.is_empty() && !g.name.contains(['/', '\\']),
                "{what}: the name must be a file name (it names Gauges…_<name>.csv)"
            );
            names.push(&g.name);
            let c = merge(&gauges.default, &g.config);
            let measure = resolve(g, head).map_err(|m| anyhow::anyhow!("{what}: {m}"))?;
            let output_on = c.output.unwrap_or(false);
            if !output_on {
                warnings.push(format!(
                    "{what}: <output> is off (DualSPHysics' default): it is computed but no CSV \
                     is written; set <output value=\"true\"/> to get one"
                ));
            }
            let window = |(s, e): (Option<f64>, Option<f64>)| {
                (s.unwrap_or(0.0), e.unwrap_or(times.time_max))
            };
            let (cs, ce) = window(c.computetime);
            if c.savevtkpart == Some(true) && cs > 0.0 {
                warnings.push(format!(
                    "{what}: <savevtkpart>: no gauge VTK file is written for the PARTs before its \
                     first measurement (computetime start {cs} s); DualSPHysics writes one with \
                     zeroed results"
                ));
            }
            let (os, oe) = window(c.outputtime);
            let computedt = c.computedt.unwrap_or(times.time_out);
            let outputdt = c.outputdt.unwrap_or(times.time_out);
            anyhow::ensure!(
                computedt >= 0.0 && outputdt >= 0.0,
                "{what}: <computedt> ({computedt}) and <outputdt> ({outputdt}) must not be negative"
            );
            let csv = CsvFile::new(
                out_dir.join(row::file_name(&measure, &g.name)),
                row::header(&measure),
            );
            items.push(Item {
                compute: Timing::new(computedt, cs, ce),
                output: output_on.then(|| Timing::new(outputdt, os, oe)),
                measure,
                csv,
                name: g.name.clone(),
                vtk: c.savevtkpart.unwrap_or(false),
                center: [0.0; 3],
                last: None,
            });
        }
        let set = GaugeSet {
            items,
            out_dir: out_dir.to_path_buf(),
            cell: 2.0 * head.h,
            domain: vtk::Domain {
                min: head.map_posmin,
                max: head.map_posmax,
                planar: head.data2d,
            },
        };
        Ok((set, warnings))
    }

    /// At the start, with the first state `frame`: takes the force gauges' mkbound centres (the
    /// middle of their particles' bounding box) and writes `CfgGauge_InitPoints.vtk`.
    pub fn start(&mut self, ds: &DataSet, frame: &Frame) -> anyhow::Result<()> {
        for item in &mut self.items {
            if let Measure::Force { options } = &item.measure {
                let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                for (p, &b) in frame.pos.iter().zip(&frame.block) {
                    if options.mks.contains(ds.block(b).mk) {
                        for c in 0..3 {
                            lo[c] = lo[c].min(p[c]);
                            hi[c] = hi[c].max(p[c]);
                        }
                    }
                }
                if lo[0] <= hi[0] {
                    item.center = [0, 1, 2].map(|c| (lo[c] + hi[c]) / 2.0);
                }
            }
        }
        let gauges: Vec<vtk::InitGauge> = self
            .items
            .iter()
            .map(|i| vtk::InitGauge {
                measure: &i.measure,
                center: i.center,
            })
            .collect();
        let cloud = vtk::init_points(&gauges, self.cell, self.domain);
        vtk::write(&self.out_dir.join(vtk::INIT_POINTS), &cloud)
    }

    /// At PART `cpart`: appends the recorded rows to the CSVs and writes the VTK file of each
    /// gauge with `savevtkpart` that has measured something.
    pub fn save_part(&mut self, cpart: u32) -> anyhow::Result<()> {
        self.flush()?;
        let dir = self.out_dir.join(vtk::DIR);
        for item in self.items.iter().filter(|i| i.vtk) {
            if let Some(r) = &item.last {
                let path = dir.join(vtk::file_name(&item.measure, &item.name, cpart));
                vtk::write(&path, &vtk::reading_cloud(r, item.center))?;
            }
        }
        Ok(())
    }

    /// Whether some gauge is to be measured at time `t`.
    pub fn due(&self, t: f64) -> bool {
        self.items.iter().any(|i| i.compute.due(t))
    }

    /// Measures the gauges due at `frame`'s time, recording those whose output is due.
    pub fn sample(&mut self, ds: &DataSet, frame: &Frame) -> anyhow::Result<()> {
        let t = frame.time;
        if !self.due(t) {
            return Ok(());
        }
        let field = Field::new(ds, frame);
        for item in self.items.iter_mut().filter(|i| i.compute.due(t)) {
            item.compute.taken(t);
            let reading = field.measure(&item.measure)?;
            item.last = Some(reading);
            if let Some(out) = item.output.as_mut().filter(|o| o.due(t)) {
                out.taken(t);
                item.csv.push(&row::row(t, &reading));
            }
        }
        Ok(())
    }

    /// Appends the recorded rows to the CSVs.
    pub fn flush(&mut self) -> anyhow::Result<()> {
        self.items.iter_mut().try_for_each(|i| i.csv.flush())
    }
}

/// A gauge's options over the `<default>` ones.
fn merge(d: &GaugeConfig, g: &GaugeConfig) -> GaugeConfig {
    GaugeConfig {
        savevtkpart: g.savevtkpart.or(d.savevtkpart),
        computedt: g.computedt.or(d.computedt),
        computetime: (
            g.computetime.0.or(d.computetime.0),
            g.computetime.1.or(d.computetime.1),
        ),
        output: g.output.or(d.output),
        outputdt: g.outputdt.or(d.outputdt),
        outputtime: (
            g.outputtime.0.or(d.outputtime.0),
            g.outputtime.1.or(d.outputtime.1),
        ),
    }
}

/// A length in metres: `value`, `coefdp`·dp, `coefh`·h, or `coef`·`unit`.
fn length(s: Scaled, head: &RunHeader, unit: f64) -> f64 {
    match s {
        Scaled::Value(v) => v,
        Scaled::CoefDp(c) => c * head.dp,
        Scaled::CoefH(c) => c * head.h,
        Scaled::Coef(c) => c * unit,
    }
}

/// The measurement of `g` with its lengths in metres.
fn resolve(g: &Gauge, head: &RunHeader) -> Result<Measure, String> {
    let positive = |what: &str, v: f64| {
        if v > 0.0 {
            Ok(v)
        } else {
            Err(format!("<{what}> is {v}; it must be positive"))
        }
    };
    Ok(match &g.kind {
        GaugeKind::Velocity { point } => Measure::Velocity { point: *point },
        GaugeKind::Swl {
            point0,
            point2,
            pointdp,
            masslimit,
        } => {
            let default = head.massfluid * if head.data2d { 0.4 } else { 0.5 };
            let mass = masslimit.map_or(default, |m| length(m, head, head.massfluid));
            Measure::swl(
                *point0,
                *point2,
                positive("pointdp", length(*pointdp, head, head.dp))?,
                positive("masslimit", mass)?,
            )
        }
        GaugeKind::MaxZ {
            point0,
            height,
            distlimit,
        } => Measure::MaxZ {
            point0: *point0,
            height: *height,
            distlimit: positive("distlimit", length(*distlimit, head, head.h))?,
        },
        GaugeKind::Force { mkbound } => {
            let bound = |b: &&crate::io::partfiles::MkBlock| b.kind != BlockKind::Fluid;
            let mks: Vec<u32> = head
                .mk_blocks
                .iter()
                .filter(bound)
                .filter(|b| mkbound.contains(&b.mktype))
                .map(|b| b.mk)
                .collect();
            if let Some(missing) = mkbound
                .iter()
                .find(|&&m| !head.mk_blocks.iter().filter(bound).any(|b| b.mktype == m))
            {
                let have: Vec<String> = head
                    .mk_blocks
                    .iter()
                    .filter(bound)
                    .map(|b| b.mktype.to_string())
                    .collect();
                return Err(format!(
                    "<target mkbound=\"{missing}\">: the case has no such boundary (mkbound: {})",
                    have.join(", ")
                ));
            }
            Measure::Force {
                options: ForceOptions {
                    mks: MkSet::of(&mks),
                    viscoart: 0.0,
                    moment_axis: None,
                    savecsv: None,
                    sep: ';',
                },
            }
        }
    })
}
