//! The output sink of a run on disk: the `data/` files (Part, PartInfo, PartOut; `-sv:` chooses
//! Part and PartInfo), the `-sv:vtk` and `-sv:csv` copies, the PART table of `Run.out`,
//! `RunPARTs.csv`, the progress bar, the `TERMINATE` file, and the gauges and probes sampled
//! between PARTs ([`super::sampling`]).

use std::path::PathBuf;
use std::time::{Duration, SystemTime};

use indicatif::{ProgressBar, ProgressStyle};

use super::sampling::Sampling;
use crate::backend::Backend;
use crate::io::partfiles::{DataDir, ExcludedParticle, OutMotive, PartCounters, PartStats};
use crate::io::runlog::{datetime_string, PartLine, RunOut, RunPartRow, RunPartsCsv};
use crate::solver::state::OutReason;
use crate::solver::{PartEvent, RunSink};

use super::part_exports;
use super::save_formats::SaveFormats;

/// Counts of excluded particles by reason over the whole run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OutCounts {
    /// Out of the domain.
    pub pos: u64,
    /// Density out of range.
    pub rho: u64,
    /// Moved too far or non-finite.
    pub mov: u64,
}

/// Where and what a [`FileSink`] writes besides its data directory and logs.
#[derive(Debug, Clone)]
pub struct SinkOptions {
    /// The file whose appearance ends the run early (`<outdir>/TERMINATE`).
    pub terminate: PathBuf,
    /// `TimeMax` [s], for the progress bar and the finish time.
    pub time_max: f64,
    /// Draw a progress bar.
    pub progress: bool,
    /// The particle files written at every PART (`-sv:`).
    pub formats: SaveFormats,
    /// The directory of the `-sv:vtk` files (`<outdir>/vtks`).
    pub vtk_dir: PathBuf,
}

/// Writes a run's outputs as PARTs arrive.
pub struct FileSink {
    data: DataDir,
    log: RunOut,
    parts_csv: RunPartsCsv,
    terminate: PathBuf,
    time_max: f64,
    formats: SaveFormats,
    vtk_dir: PathBuf,
    progress: Option<ProgressBar>,
    last_elapsed: Duration,
    last_time: f64,
    sampling: Option<Sampling>,
    /// The time of the first PART (the run's start).
    start_time: Option<f64>,
    /// Excluded particles by reason, so far.
    pub out: OutCounts,
    /// Largest number of particles simulated.
    pub max_particles: u64,
}

impl FileSink {
    /// A sink writing into `data`, `log` and `parts_csv`, as `opts` says.
    pub fn new(data: DataDir, log: RunOut, parts_csv: RunPartsCsv, opts: SinkOptions) -> Self {
        let progress = opts.progress.then(|| {
            let bar = ProgressBar::new(1000);
            bar.set_style(
                ProgressStyle::with_template("{bar:40} {percent:>3}% t={msg} ETA {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar
        });
        FileSink {
            data,
            log,
            parts_csv,
            terminate: opts.terminate,
            time_max: opts.time_max,
            formats: opts.formats,
            vtk_dir: opts.vtk_dir,
            progress,
            last_elapsed: Duration::ZERO,
            last_time: 0.0,
            sampling: None,
            start_time: None,
            out: OutCounts::default(),
            max_particles: 0,
        }
    }

    /// Also samples the gauges and probes of `sampling` during the run.
    pub fn with_sampling(mut self, sampling: Sampling) -> Self {
        self.sampling = Some(sampling);
        self
    }

    /// The Run.out writer (for the final summary).
    pub fn log(&mut self) -> &mut RunOut {
        &mut self.log
    }

    /// Closes `RunPARTs.csv`, the gauge and probe CSVs and the progress bar.
    pub fn finish(mut self) -> anyhow::Result<(RunOut, OutCounts, u64)> {
        if let Some(s) = self.sampling.as_mut() {
            s.flush()?;
        }
        if let Some(bar) = &self.progress {
            bar.finish_and_clear();
        }
        self.parts_csv.finish()?;
        Ok((self.log, self.out, self.max_particles))
    }
}

impl RunSink for FileSink {
    fn part(&mut self, e: &PartEvent) -> anyhow::Result<()> {
        if let Some(s) = self.sampling.as_mut() {
            // The first PART (0, or the restart's) is the state the sampling starts from.
            if self.start_time.is_none() {
                s.initial(e.state)?;
            }
            s.part(e.cpart)?;
        }
        let st = e.state.sorted_by_id();
        let t0 = *self.start_time.get_or_insert(e.time);
        let n = st.len() as u32;
        self.max_particles = self.max_particles.max(u64::from(n));
        let (mut npos, mut nrho, mut nmov) = (0u32, 0u32, 0u32);
        let excluded: Vec<ExcludedParticle> = e
            .excluded
            .iter()
            .map(|x| {
                let motive = match x.reason {
                    OutReason::Position => {
                        npos += 1;
                        OutMotive::Position
                    }
                    OutReason::Density => {
                        nrho += 1;
                        OutMotive::Rhop
                    }
                    OutReason::Movement => {
                        nmov += 1;
                        OutMotive::Movement
                    }
                };
                ExcludedParticle {
                    idp: x.idp,
                    pos: x.pos,
                    vel: x.vel.map(|v| v as f32),
                    rhop: x.rho as f32,
                    motive,
                }
            })
            .collect();
        self.out.pos += u64::from(npos);
        self.out.rho += u64::from(nrho);
        self.out.mov += u64::from(nmov);
        let part_runtime = (e.elapsed - self.last_elapsed).as_secs_f64();
        let info = PartCounters {
            dtmean: e.dt.mean(),
            dtmin: if e.dt.steps > 0 { e.dt.min } else { 0.0 },
            dtmax: e.dt.max,
            npsim: n,
            npnormal: n,
            npsave: n,
            noutpos: npos,
            noutrho: nrho,
            noutmov: nmov,
            npbin: st.nb as u32,
            npf: (st.len() - st.nb) as u32,
            ..PartCounters::default()
        };
        let stats = PartStats {
            cpart: e.cpart,
            timestep: e.time,
            npok: n,
            nout: e.nout_total as u32,
            step: e.total_steps as u32,
            runtime: part_runtime,
            domain_min: self.data.header().map_posmin,
            domain_max: self.data.header().map_posmax,
            np_total: self.data.header().counts().np,
            symplectic_dt_pre: e.symplectic_dt_pre,
            info: Some(info),
            ..PartStats::default()
        };
        let vel: Vec<[f32; 3]> = st.vel.iter().map(|v| v.map(|x| x as f32)).collect();
        let rho: Vec<f32> = st.rho.iter().map(|&r| r as f32).collect();
        if self.formats.binx {
            self.data
                .write_part_file(&stats, &st.idp, &st.pos, &vel, &rho)?;
        }
        if self.formats.info {
            self.data.append_info(&stats)?;
        }
        if self.formats.vtk || self.formats.csv {
            let counts = self.data.header().counts();
            let cloud = part_exports::cloud(&counts, &st.idp, &st.pos, &vel, &rho);
            if self.formats.vtk {
                let path = self.vtk_dir.join(part_exports::vtk_file_name(e.cpart));
                part_exports::write_vtk(&path, &cloud)?;
            }
            if self.formats.csv {
                let path = self.data.dir().join(part_exports::csv_file_name(e.cpart));
                part_exports::write_csv(&path, &cloud)?;
            }
        }
        self.data.write_excluded(e.cpart, e.time, &excluded)?;
        let dtime = e.time - self.last_time;
        let time_per_sec = if dtime > 0.0 {
            part_runtime / dtime
        } else {
            0.0
        };
        let remaining = if e.time > t0 {
            e.elapsed.as_secs_f64() / (e.time - t0) * (self.time_max - e.time).max(0.0)
        } else {
            0.0
        };
        let finish = datetime_string(SystemTime::now() + Duration::from_secs_f64(remaining));
        // The starting PART (t = 0 or a restart's) has no table line.
        if e.total_steps > 0 {
            self.log.part(&PartLine {
                cpart: e.cpart,
                part_time: e.time,
                total_steps: e.total_steps,
                steps: e.dt.steps,
                particles: Some(u64::from(n)),
                cells: None,
                time_per_sec,
                finish,
            })?;
        }
        self.parts_csv.append(&RunPartRow {
            part: e.cpart,
            timestep: e.time,
            steps: e.dt.steps,
            dts_min: e.dt.floored,
            part_runtime,
            np_save: u64::from(n),
            np_sim: u64::from(n),
            np_new: 0,
            np_out: e.excluded.len() as u64,
            nct_sim: 0,
            np_alloc_ratio: 1.0,
            nct_alloc_ratio: 1.0,
            sim_runtime: e.elapsed.as_secs_f64(),
            npb_sim: st.nb as u64,
            npf_sim: (st.len() - st.nb) as u64,
            np_normal: u64::from(n),
            np_out_pos: u64::from(npos),
            np_out_rho: u64::from(nrho),
            np_out_mov: u64::from(nmov),
            dt_min: if e.dt.steps > 0 { e.dt.min } else { 0.0 },
            dt_max: e.dt.max,
            mem_cpu_mib: 0.0,
            mem_gpu_mib: 0.0,
            mem_gpu_cells_mib: 0.0,
            np_alloc: u64::from(n),
            nct_alloc: 0,
        })?;
        self.last_elapsed = e.elapsed;
        self.last_time = e.time;
        if let Some(bar) = &self.progress {
            let span = (self.time_max - t0).max(f64::MIN_POSITIVE);
            bar.set_position((1000.0 * (e.time - t0) / span).clamp(0.0, 1000.0) as u64);
            bar.set_message(format!("{:.4} s", e.time));
        }
        Ok(())
    }

    fn after_step(&mut self, time: f64, _dt: f64, backend: &mut dyn Backend) -> anyhow::Result<()> {
        match self.sampling.as_mut() {
            Some(s) => s.after_step(time, backend),
            None => Ok(()),
        }
    }

    fn new_time_max(&mut self) -> Option<f64> {
        if !self.terminate.exists() {
            return None;
        }
        let text = std::fs::read_to_string(&self.terminate).unwrap_or_default();
        let t = text.trim().parse::<f64>().ok().unwrap_or(self.last_time);
        let _ = self
            .log
            .line(&format!("TERMINATE file found: TimeMax changed to {t} s"));
        self.time_max = t;
        Some(t)
    }
}
