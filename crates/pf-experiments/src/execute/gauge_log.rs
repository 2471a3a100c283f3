//! The water-height gauges of a `Simulate` case (`Task::Simulate::gauges`): read at the
//! start and after every step (docs/design.md eq. 2.21) into `gauges.csv`, beside whatever
//! else watches the case.

use std::path::Path;

use pf_core::gauge::Gauge;
use pf_core::{CubicSpline, StepRecord, Stepper};

use super::observer::Observer;
use crate::error::Result;
use pf_schema::GaugeSpec;
use pf_schema::{GAUGES_CSV, GaugesCsv};

/// Reads the gauges after each step, then hands the step to `inner`.
pub(crate) struct GaugeLog<'a> {
    inner: &'a mut dyn Observer,
    specs: Vec<GaugeSpec>,
    gauges: Vec<Gauge>,
    csv: GaugesCsv,
    heights: Vec<f64>,
}

impl<'a> GaugeLog<'a> {
    /// Writes `dir/gauges.csv` for `specs`, passing every event on to `inner`.
    pub(crate) fn create(
        dir: &Path,
        specs: &[GaugeSpec],
        inner: &'a mut dyn Observer,
    ) -> Result<Self> {
        let names: Vec<String> = specs.iter().map(|g| g.name.clone()).collect();
        Ok(Self {
            inner,
            specs: specs.to_vec(),
            gauges: Vec::new(),
            csv: GaugesCsv::create(&dir.join(GAUGES_CSV), &names)?,
            heights: vec![0.0; specs.len()],
        })
    }

    fn read(&mut self, stepper: &Stepper) -> Result<()> {
        let scheme = stepper.scheme();
        let kernel = CubicSpline::new(scheme.support());
        let volume = scheme.particle_mass() / scheme.rest_density;
        let x = stepper.fluid().positions();
        for (h, gauge) in self.heights.iter_mut().zip(&self.gauges) {
            *h = gauge.height(x, &kernel, volume);
        }
        Ok(self.csv.push(stepper.time(), &self.heights)?)
    }
}

impl Observer for GaugeLog<'_> {
    fn built(&mut self, stepper: &Stepper, build_s: f64) -> Result<()> {
        // The line reaches the container's top, else the top of the neighbour grid.
        let top = stepper
            .scheme()
            .container
            .as_ref()
            .map_or(stepper.grid_domain().max.y, |c| c.max.y);
        self.gauges = self
            .specs
            .iter()
            .map(|g| Gauge {
                x: g.x,
                z: g.z,
                top,
            })
            .collect();
        self.read(stepper)?;
        self.inner.built(stepper, build_s)
    }

    fn step(&mut self, record: &StepRecord, stepper: &Stepper) -> Result<()> {
        self.read(stepper)?;
        self.inner.step(record, stepper)
    }
}
