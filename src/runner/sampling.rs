//! Measurements taken during a run, between PARTs: the case's gauges ([`super::gauges`]) and
//! the high-rate probes ([`super::probes`]). After each step it asks them whether they are due
//! and, only then, reads the state from the backend once and turns it into the
//! [`crate::post::dataset::Frame`] the post-processing math works on. The initial state is
//! sampled at PART 0; the CSVs are appended to at every PART and at the end, and the gauge VTK
//! files written at every PART.

use crate::backend::Backend;
use crate::post::dataset::DataSet;
use crate::solver::state::ParticleState;

use super::gauges::GaugeSet;
use super::probes::ProbeSet;

/// The gauges and probes of a run.
#[derive(Debug)]
pub struct Sampling {
    ds: DataSet,
    gauges: Option<GaugeSet>,
    probes: Option<ProbeSet>,
    steps: u64,
}

impl Sampling {
    /// Samples `gauges` and `probes` (either may be absent) with the run header of `ds`.
    pub fn new(ds: DataSet, gauges: Option<GaugeSet>, probes: Option<ProbeSet>) -> Self {
        Sampling {
            ds,
            gauges,
            probes,
            steps: 0,
        }
    }

    fn due(&self, t: f64) -> (bool, bool) {
        (
            self.gauges.as_ref().is_some_and(|g| g.due(t)),
            self.probes.as_ref().is_some_and(|p| p.due(self.steps, t)),
        )
    }

    fn sample(&mut self, state: &ParticleState, t: f64, due: (bool, bool)) -> anyhow::Result<()> {
        let frame = self.ds.frame_of(state, 0, t)?;
        if let Some(g) = self.gauges.as_mut().filter(|_| due.0) {
            g.sample(&self.ds, &frame)?;
        }
        if let Some(p) = self.probes.as_mut().filter(|_| due.1) {
            p.sample(self.steps, &self.ds, &frame);
        }
        Ok(())
    }

    /// The initial state, at t = 0: starts the gauges (`CfgGauge_InitPoints.vtk`) and samples
    /// what is due.
    pub fn initial(&mut self, state: &ParticleState) -> anyhow::Result<()> {
        if let Some(g) = self.gauges.as_mut() {
            let frame = self.ds.frame_of(state, 0, 0.0)?;
            g.start(&self.ds, &frame)?;
        }
        let due = self.due(0.0);
        if due.0 || due.1 {
            self.sample(state, 0.0, due)?;
        }
        Ok(())
    }

    /// At PART `cpart`: appends what was sampled to the CSVs and writes the gauge VTK files.
    pub fn part(&mut self, cpart: u32) -> anyhow::Result<()> {
        if let Some(g) = self.gauges.as_mut() {
            g.save_part(cpart)?;
        }
        if let Some(p) = self.probes.as_mut() {
            p.flush()?;
        }
        Ok(())
    }

    /// After each step, at time `t`: samples what is due.
    pub fn after_step(&mut self, t: f64, backend: &mut dyn Backend) -> anyhow::Result<()> {
        self.steps += 1;
        let due = self.due(t);
        if due.0 || due.1 {
            let state = backend.state()?;
            self.sample(&state, t, due)?;
        }
        Ok(())
    }

    /// Appends what was sampled to the CSVs (at the end).
    pub fn flush(&mut self) -> anyhow::Result<()> {
        if let Some(g) = self.gauges.as_mut() {
            g.flush()?;
        }
        if let Some(p) = self.probes.as_mut() {
            p.flush()?;
        }
        Ok(())
    }
}
