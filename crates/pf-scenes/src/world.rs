//! Building a scene into particles and the core's parameters: the fluid, the boundary
//! particles, and a [`pf_core::step::Scheme`] ready for a [`pf_core::Stepper`].

use pf_core::step::Scheme;
use pf_core::{
    Aabb, Fluid, Formulation, LocalProjection, Relaxation, Stepper, StopRule, TimeStepControl, Vec3,
};

use crate::format::{FormulationSpec, RelaxationSpec, Scene};
use crate::generate::{fill_block, sample_box_walls};

/// A built scene: particles and parameters.
#[derive(Clone, Debug)]
pub struct World {
    /// The core parameters.
    pub scheme: Scheme,
    /// The fluid particles (stable ids in block order).
    pub fluid: Fluid,
    /// Boundary particle positions (the core computes their `psi`).
    pub boundary: Vec<Vec3>,
}

impl World {
    /// Generates the particles of a validated scene; only what the scene holds is built.
    pub fn build(scene: &Scene) -> Self {
        let r = scene.particle_radius;
        let (mut x, mut v) = (Vec::new(), Vec::new());
        for block in &scene.fluid_blocks {
            let points = fill_block(block, r);
            v.extend(std::iter::repeat_n(
                Vec3::from(block.velocity),
                points.len(),
            ));
            x.extend(points);
        }
        let boundary = scene
            .container
            .as_ref()
            .map(|c| sample_box_walls(c, r))
            .unwrap_or_default();
        Self {
            scheme: scheme_of(scene),
            fluid: Fluid::new(x, v),
            boundary,
        }
    }

    /// The simulation of this world.
    pub fn into_stepper(self) -> Stepper {
        Stepper::new(self.scheme, self.fluid, self.boundary)
    }
}

/// The core parameters of a validated scene.
pub fn scheme_of(scene: &Scene) -> Scheme {
    let t = scene.time_step.resolved();
    let time_step = match t.fixed {
        Some(h) => TimeStepControl::Fixed(h),
        None => TimeStepControl::Cfl {
            cfl: t.cfl.unwrap_or_default(),
            min: t.min.unwrap_or_default(),
            max: t.max.unwrap_or_default(),
        },
    };
    Scheme {
        particle_radius: scene.particle_radius,
        rest_density: scene.rest_density,
        gravity: Vec3::from(scene.gravity),
        stiffness: scene.stiffness,
        formulation: match scene.formulation {
            FormulationSpec::Selection => Formulation::Selection,
            FormulationSpec::Centered => Formulation::Centered,
        },
        projection: LocalProjection {
            relaxation: match scene.projection.relaxation {
                RelaxationSpec::None => Relaxation::None,
                RelaxationSpec::NeighborCount => Relaxation::NeighborCount,
            },
            tolerance: scene.projection.tolerance,
            max_iterations: scene.projection.max_iterations,
            epsilon: scene.projection.epsilon,
        },
        stop: StopRule {
            tau: scene.stop.tau,
            max_iterations: scene.stop.max_iterations,
        },
        time_step,
        viscosity: scene.viscosity,
        reorder_interval: scene.reorder_interval,
        container: scene
            .container
            .map(|c| Aabb::new(Vec3::from(c.min), Vec3::from(c.max))),
    }
}
