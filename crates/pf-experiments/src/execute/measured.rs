//! The measured steps of work-precision (docs/design.md §5.13): a fixed point searched for
//! and certified by the plain map's own residual (`Task::Certify`), and a step whose every
//! outer iteration is measured for accuracy and cost (`Task::Precision`).

use std::ops::ControlFlow;
use std::path::Path;

use crate::error::{Context as _, Result, bail};
use pf_core::observe::{IterateScratch, Observed};
use pf_core::{Solver, Stepper, StopRule, Vec3};
use rayon::prelude::*;

use super::observed_step::{Elapsed, observed_step};
use super::solver::build_solver;
use pf_schema::{PrecisionPoint, TaskOutput, read_positions, write_positions};

/// The plain map with an exact backend, prepared once for the step in progress.
pub(crate) struct Meter {
    exact: Solver,
    inertial: Vec<Vec3>,
    scratch: IterateScratch,
    prepared: bool,
}

impl Meter {
    /// A meter of the backend `spec` (an unaccelerated exact solve) from `registry`.
    pub(crate) fn new(registry: &pf_solvers::Registry, spec: &str) -> Result<Self> {
        let (info, exact) = build_solver(registry, spec).context("the exact backend")?;
        if info.accelerator.is_some() {
            bail!("the exact backend '{spec}' has an accelerator; it must be a plain solve");
        }
        Ok(Self {
            exact,
            inertial: Vec::new(),
            scratch: IterateScratch::default(),
            prepared: false,
        })
    }

    /// The plain map's residual `max_j |G(D)_j - D_j| / d` of the observed iterate (NaN if
    /// not finite); the backend is prepared on the step's first call.
    pub(crate) fn residual(&mut self, o: &Observed) -> Result<f64> {
        if !self.prepared {
            let context = o.step.context(&mut self.inertial);
            let prepared = self.exact.backend_mut().prepare(&context);
            prepared.map_err(pf_core::StepError::from)?;
            self.prepared = true;
        }
        let d = o.iterate;
        o.step
            .plain_map(self.exact.backend_mut(), d, &mut self.scratch)
            .map_err(pf_core::StepError::from)?;
        let largest = largest_distance(self.scratch.image(), d);
        Ok(largest / o.step.spacing())
    }
}

/// `max_j |a_j - b_j|`, NaN when any is not finite.
fn largest_distance(a: &[Vec3], b: &[Vec3]) -> f64 {
    let (max, finite) = a
        .par_iter()
        .zip(b.par_iter())
        .map(|(a, b)| {
            let n = (a - b).norm();
            (n, n.is_finite())
        })
        .reduce(|| (0.0, true), |x, y| (x.0.max(y.0), x.1 && y.1));
    if finite { max } else { f64::NAN }
}

/// `(RMS, max)` of `|a_j - b_j|`.
fn distances(a: &[Vec3], b: &[Vec3]) -> (f64, f64) {
    // A sequential sum: the same on every thread count, and cheap beside the plain map.
    let sum: f64 = a.iter().zip(b).map(|(a, b)| (a - b).norm_squared()).sum();
    let rms = (sum / a.len().max(1) as f64).sqrt();
    (rms, largest_distance(a, b))
}

/// One step iterated with `solver` (at most `max_iterations`) until the plain map's residual
/// is at most `bound_d`; the iterate of least residual is written to `fixed_point`.
pub(crate) fn certify(
    stepper: &mut Stepper,
    solver: &mut Solver,
    meter: &mut Meter,
    (bound_d, max_iterations): (f64, usize),
    fixed_point: &Path,
    pool: &rayon::ThreadPool,
) -> Result<TaskOutput> {
    let stop = StopRule {
        tau: 0.0,
        max_iterations,
        ..stepper.scheme().stop
    };
    let mut best: (f64, Vec<Vec3>) = (f64::INFINITY, Vec::new());
    let mut failure = None;
    let record = observed_step(stepper, solver, stop, pool, |o, _| {
        match meter.residual(o) {
            Ok(r) if r < best.0 => {
                best.0 = r;
                best.1.clear();
                best.1.extend_from_slice(o.iterate);
            }
            Ok(_) => {}
            Err(e) => failure = Some(e),
        }
        match failure.is_some() || best.0 <= bound_d {
            true => ControlFlow::Break(()),
            false => ControlFlow::Continue(()),
        }
    })
    .context("the fixed point's step")?;
    if let Some(e) = failure {
        return Err(e).context("the fixed point's residual");
    }
    write_positions(fixed_point, &best.1)?;
    Ok(TaskOutput::Certified {
        iterations: record.outer_iterations,
        residual_d: best.0,
        certified: best.0 <= bound_d,
        status: record.status.into(),
    })
}

/// What a measured step is compared with and when it may end.
pub(crate) struct Measure<'a> {
    /// The meter of the plain map's residual.
    pub meter: &'a mut Meter,
    /// The certified fixed point, if there is one.
    pub fixed: Option<Vec<Vec3>>,
    /// `K_max`.
    pub max_iterations: usize,
    /// The finest density target.
    pub density_target: f64,
    /// The finest distance target (d).
    pub distance_target_d: f64,
}

/// The fixed point at `path` if `certified`, checked against the fluid's size.
pub(crate) fn certified_fixed_point(
    path: &Path,
    certified: bool,
    particles: usize,
) -> Result<Option<Vec<Vec3>>> {
    if !certified {
        return Ok(None);
    }
    let fixed = read_positions(path)?;
    if fixed.len() != particles {
        bail!(
            "{}: the fixed point has {} particles, the fluid {particles}",
            path.display(),
            fixed.len()
        );
    }
    Ok(Some(fixed))
}

/// One step of at most `K_max` outer iterations, each measured: its cost (wall, CPU,
/// counted work) and its accuracy (density error, residual, distance to the fixed point);
/// ends early once the finest distance target is reached (without a fixed point: the finest
/// density target). A solver failure ends the log there.
pub(crate) fn precision(
    stepper: &mut Stepper,
    solver: &mut Solver,
    measure: Measure,
    pool: &rayon::ThreadPool,
) -> Result<TaskOutput> {
    let Measure {
        meter,
        fixed,
        max_iterations,
        density_target,
        distance_target_d,
    } = measure;
    let stop = StopRule {
        tau: 0.0,
        max_iterations,
        ..stepper.scheme().stop
    };
    let mut scratch = IterateScratch::default();
    let mut points = Vec::with_capacity(max_iterations);
    let mut failure = None;
    let result = observed_step(stepper, solver, stop, pool, |o, t| {
        match point(o, t, meter, fixed.as_deref(), &mut scratch) {
            Ok(p) => {
                // With a fixed point, its distance decides: the fixed point's own density
                // error may lie above the finest density target.
                let reached = match p.distance_rms_d {
                    Some(r) => r <= distance_target_d,
                    None => p.density_mean <= density_target,
                };
                points.push(p);
                match reached {
                    true => ControlFlow::Break(()),
                    false => ControlFlow::Continue(()),
                }
            }
            Err(e) => {
                failure = Some(e);
                ControlFlow::Break(())
            }
        }
    });
    if let Some(e) = failure {
        return Err(e).context("measuring an iterate");
    }
    Ok(TaskOutput::Precision {
        points,
        certified: fixed.is_some(),
        message: result.err().map(|e| e.chain()),
    })
}

/// The measurement of one observed iterate.
fn point(
    o: &Observed,
    t: Elapsed,
    meter: &mut Meter,
    fixed: Option<&[Vec3]>,
    scratch: &mut IterateScratch,
) -> Result<PrecisionPoint> {
    let density = o.step.density_error(o.iterate, scratch);
    let residual_d = meter.residual(o)?;
    let d = o.step.spacing();
    let distance = fixed.map(|x| distances(o.iterate, x));
    Ok(PrecisionPoint {
        iteration: o.iteration,
        wall_ms: t.wall.as_secs_f64() * 1e3,
        cpu_ms: t.cpu.as_secs_f64() * 1e3,
        work: o.work.into(),
        density_mean: density.mean,
        density_p99: density.p99,
        density_max: density.max,
        residual_d,
        distance_rms_d: distance.map(|(rms, _)| rms / d),
        distance_max_d: distance.map(|(_, max)| max / d),
    })
}
