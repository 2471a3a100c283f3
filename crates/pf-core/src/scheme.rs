//! The parameters of a time step (docs/design.md §2.5, §5.1): the stop rule of the outer
//! iterations, the time-step control and the scheme that holds them with the local
//! projection's and the walls' settings, each checked before a stepper takes it; and the
//! correction bound every outer iteration applies (eq. 2.17a).

use rayon::prelude::*;

use crate::constraint::LocalProjection;
use crate::setup::SetupError;
use crate::system::Formulation;
use crate::walls::Walls;
use crate::{Aabb, Vec3};

/// The common stop rule of the outer iterations (docs/design.md §5.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StopRule {
    /// Stop when the measured change of an outer iteration is below `tau * d`.
    pub tau: f64,
    /// `K_max`, the cap on outer iterations per step.
    pub max_iterations: usize,
    /// Which change the rule measures.
    pub measure: StopMeasure,
}

/// The quantity the stop rule bounds (docs/design.md §5.1, eq. 5.1a and 5.1b).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StopMeasure {
    /// The paper's: `max_j |X_j(k+1) - X_j(k)|`, the increment of the (accelerated) iterates.
    #[default]
    Increment,
    /// The fixed-point residual `max_j |G(X(k))_j - X_j(k)|` of the plain local/global map;
    /// the step then ends on `G(X(k))`, unaccelerated. The same as `Increment` without an
    /// accelerator; with one, it bounds the same quantity for every accelerator.
    Residual,
}

impl StopRule {
    /// Exactly `passes` outer local/global iterations per step: `tau = 0` never stops early,
    /// so `K_max = passes` ends every step (a fixed cost per step, as in a reference setting).
    pub fn fixed_passes(passes: usize) -> Self {
        Self {
            tau: 0.0,
            max_iterations: passes,
            measure: StopMeasure::Increment,
        }
    }
}

/// How the time step size is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStepControl {
    /// A fixed `h` (s).
    Fixed(f64),
    /// `h = clamp(cfl * 0.4 * d / max|v|, min, max)` (docs/design.md §2.10).
    Cfl {
        /// The CFL number.
        cfl: f64,
        /// Smallest h (s).
        min: f64,
        /// Largest h (s), also used while nothing moves.
        max: f64,
    },
}

/// The physical and numerical parameters of a simulation (resolved from a scene).
#[derive(Clone, Debug, PartialEq)]
pub struct Scheme {
    /// Particle radius `r` (m); spacing `d = 2r`, support `H = 4r`.
    pub particle_radius: f64,
    /// Rest density `rho0` (kg/m^3).
    pub rest_density: f64,
    /// Gravity (m/s^2).
    pub gravity: Vec3,
    /// Constraint stiffness `k`; the constraint weight is `w = h^2 k`.
    pub stiffness: f64,
    /// The global system's formulation.
    pub formulation: Formulation,
    /// The local projection.
    pub projection: LocalProjection,
    /// The outer stop rule.
    pub stop: StopRule,
    /// The time step control.
    pub time_step: TimeStepControl,
    /// XSPH viscosity coefficient (0 for none).
    pub viscosity: f64,
    /// The container; fluid outside it counts as escaped.
    pub container: Option<Aabb>,
    /// What the container's walls do to fluid that crosses them.
    pub walls: Walls,
    /// The bound on a particle's correction per step, `|D_j - (s_j - x_j)| <= b d`, as `b`
    /// (docs/design.md eq. 2.17a); none: unbounded (the paper's method).
    pub max_correction: Option<f64>,
    /// The bound on the speed a step's correction may add to a particle,
    /// `|v_j| <= |s_j - x_j| / h + g d / h`, as `g` (docs/design.md eq. 2.18c); the rest of the
    /// correction moves it without velocity. None: unbounded (the paper's method).
    pub max_speed_gain: Option<f64>,
    /// The volume each fluid particle stands for (m^3): none for the lattice convention's
    /// `0.8 d^3` (docs/design.md eq. 2.1), else the fluid blocks' volume over their particles
    /// (the `volume` convention, eq. 2.1a).
    pub particle_volume: Option<f64>,
}

impl Scheme {
    /// Lattice spacing `d = 2r`.
    pub fn spacing(&self) -> f64 {
        2.0 * self.particle_radius
    }

    /// Kernel support `H = 4r`.
    pub fn support(&self) -> f64 {
        4.0 * self.particle_radius
    }

    /// Fluid particle mass `m = rho0 V`, `V = 0.8 d^3` or the particle volume of the `volume`
    /// convention (docs/design.md eqs. 2.1, 2.1a).
    pub fn particle_mass(&self) -> f64 {
        // `(rho0 * 0.8) * d^3`, the order the committed banks were written with: another
        // order changes the mass's last bit, and with it every state after the first step.
        match self.particle_volume {
            Some(volume) => self.rest_density * volume,
            None => self.rest_density * 0.8 * self.spacing().powi(3),
        }
    }

    /// Checks every parameter against its range (a hand-built scheme with, say, zero
    /// stiffness would make the global system singular).
    pub fn validate(&self) -> Result<(), SetupError> {
        positive("particle_radius", self.particle_radius)?;
        positive("rest_density", self.rest_density)?;
        if !(self.support().is_finite() && self.particle_mass().is_finite()) {
            let r = self.particle_radius;
            return Err(out_of_range(
                "particle_radius",
                r,
                "small enough for a finite support and mass",
            ));
        }
        if !self.gravity.iter().all(|g| g.is_finite()) {
            return Err(out_of_range("gravity", self.gravity.as_slice(), FINITE));
        }
        if let Some(v) = self.particle_volume {
            positive("particle_volume", v)?;
        }
        positive("stiffness", self.stiffness)?;
        let p = &self.projection;
        non_negative("projection.tolerance", p.tolerance)?;
        at_least_one("projection.max_iterations", p.max_iterations)?;
        non_negative("projection.epsilon", p.epsilon)?;
        self.stop.validate()?;
        match self.time_step {
            TimeStepControl::Fixed(h) => positive("time_step.fixed", h)?,
            TimeStepControl::Cfl { cfl, min, max } => {
                positive("time_step.cfl", cfl)?;
                positive("time_step.min", min)?;
                positive("time_step.max", max)?;
                if min > max {
                    return Err(out_of_range("time_step.min", min, "at most time_step.max"));
                }
            }
        }
        if let Some(b) = self.max_correction {
            positive("max_correction", b)?;
        }
        if let Some(g) = self.max_speed_gain {
            positive("max_speed_gain", g)?;
        }
        if !(self.viscosity.is_finite() && (0.0..=1.0).contains(&self.viscosity)) {
            return Err(out_of_range("viscosity", self.viscosity, "in [0, 1]"));
        }
        if let Some(c) = &self.container {
            let finite = c.min.iter().chain(c.max.iter()).all(|v| v.is_finite());
            if !finite || (0..3).any(|a| c.min[a] > c.max[a]) {
                let corners = format!("{:?}..{:?}", c.min.as_slice(), c.max.as_slice());
                return Err(out_of_range(
                    "container",
                    corners,
                    "a box of finite corners with min <= max",
                ));
            }
        }
        Ok(())
    }
}

impl StopRule {
    /// Checks `tau >= 0` (finite) and `K_max >= 1`.
    pub fn validate(&self) -> Result<(), SetupError> {
        non_negative("stop.tau", self.tau)?;
        at_least_one("stop.max_iterations", self.max_iterations)
    }
}

const FINITE: &str = "finite";

fn out_of_range(
    field: &'static str,
    value: impl std::fmt::Debug,
    expected: &'static str,
) -> SetupError {
    SetupError::Scheme {
        field,
        value: format!("{value:?}"),
        expected,
    }
}

fn positive(field: &'static str, v: f64) -> Result<(), SetupError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(out_of_range(field, v, "a positive finite number"))
    }
}

fn non_negative(field: &'static str, v: f64) -> Result<(), SetupError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(out_of_range(field, v, "a finite number >= 0"))
    }
}

fn at_least_one(field: &'static str, v: usize) -> Result<(), SetupError> {
    if v >= 1 {
        Ok(())
    } else {
        Err(out_of_range(field, v, "at least 1"))
    }
}

/// Moves every `D_j` farther than `bound` from its inertial target `T_j = s_j - x_j` back
/// onto that ball (docs/design.md eq. 2.17a); returns how many it moved. A NaN is left for
/// the stop test.
pub(crate) fn bound_corrections(target: &[Vec3], d: &mut [Vec3], bound: f64) -> usize {
    d.par_iter_mut()
        .zip(target.par_iter())
        .map(|(d, t)| {
            let correction = *d - t;
            let length = correction.norm();
            if length > bound {
                *d = t + correction * (bound / length);
                1
            } else {
                0
            }
        })
        .sum()
}
