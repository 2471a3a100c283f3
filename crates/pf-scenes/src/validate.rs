//! Validation of a parsed scene: every check names the field path it concerns.

use crate::error::SceneError;
use crate::format::{BoxSpec, RelaxationSpec, Scene};
use crate::generate::lattice_counts;

/// A validation failure: the field path and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Invalid {
    /// The field path, e.g. `fluid_blocks[0].max`.
    pub field: String,
    /// What is wrong with its value.
    pub message: String,
}

impl Invalid {
    /// The scene error of this failure in the scene from `origin`.
    pub fn in_scene(self, origin: &str) -> SceneError {
        SceneError::Invalid {
            origin: origin.to_string(),
            field: self.field,
            message: self.message,
        }
    }
}

fn fail<T>(field: impl Into<String>, message: impl Into<String>) -> Result<T, Invalid> {
    Err(Invalid {
        field: field.into(),
        message: message.into(),
    })
}

fn positive(field: &str, v: f64) -> Result<(), Invalid> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        fail(field, format!("must be a positive finite number, got {v}"))
    }
}

fn non_negative(field: &str, v: f64) -> Result<(), Invalid> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        fail(field, format!("must be a finite number >= 0, got {v}"))
    }
}

fn finite3(field: &str, v: &[f64; 3]) -> Result<(), Invalid> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        fail(field, format!("must hold finite numbers, got {v:?}"))
    }
}

fn valid_box(field: &str, b: &BoxSpec) -> Result<(), Invalid> {
    finite3(&format!("{field}.min"), &b.min)?;
    finite3(&format!("{field}.max"), &b.max)?;
    if (0..3).any(|a| b.max[a] <= b.min[a]) {
        return fail(
            format!("{field}.max"),
            format!(
                "must exceed min on every axis (min {:?}, max {:?})",
                b.min, b.max
            ),
        );
    }
    Ok(())
}

/// Checks every value of `scene`; the first failure is returned.
pub fn validate(scene: &Scene) -> Result<(), Invalid> {
    positive("particle_radius", scene.particle_radius)?;
    positive("rest_density", scene.rest_density)?;
    let (r, rho0) = (scene.particle_radius, scene.rest_density);
    if !((4.0 * r).is_finite() && (rho0 * 0.8 * (2.0 * r).powi(3)).is_finite()) {
        return fail(
            "particle_radius",
            format!(
                "{r:e} m with rest_density {rho0}: the support 4r or the particle mass is not finite"
            ),
        );
    }
    finite3("gravity", &scene.gravity)?;
    positive("stiffness", scene.stiffness)?;
    non_negative("viscosity", scene.viscosity)?;
    if scene.viscosity > 1.0 {
        return fail(
            "viscosity",
            format!(
                "XSPH coefficient must lie in [0, 1], got {}",
                scene.viscosity
            ),
        );
    }
    if let Some(b) = scene.max_correction {
        positive("max_correction", b)?;
    }
    if let Some(j) = scene.jitter
        && !(0.0..=0.5).contains(&j.amplitude)
    {
        return fail(
            "jitter.amplitude",
            format!(
                "must lie in [0, 0.5] (a fraction of 2r), got {}",
                j.amplitude
            ),
        );
    }
    if let Some(g) = scene.max_speed_gain {
        positive("max_speed_gain", g)?;
    }
    if scene.steps == 0 {
        return fail("steps", "must be at least 1");
    }
    validate_time_step(scene)?;
    positive("stop.tau", scene.stop.tau)?;
    if scene.stop.max_iterations == 0 {
        return fail("stop.max_iterations", "must be at least 1");
    }
    non_negative("projection.tolerance", scene.projection.tolerance)?;
    non_negative("projection.epsilon", scene.projection.epsilon)?;
    if let RelaxationSpec::Damped(gamma) = scene.projection.relaxation
        && !(gamma > 0.0 && gamma <= 1.0)
    {
        return fail("projection.relaxation.damped", "must be in (0, 1]");
    }
    if scene.projection.max_iterations == 0 {
        return fail("projection.max_iterations", "must be at least 1");
    }
    if let Some(c) = &scene.container {
        valid_box("container", c)?;
    }
    for (k, o) in scene.obstacles.iter().enumerate() {
        positive(&format!("obstacles[{k}].scale"), o.scale)?;
        finite3(&format!("obstacles[{k}].rotate"), &o.rotate)?;
        finite3(&format!("obstacles[{k}].translate"), &o.translate)?;
        if o.mesh.trim().is_empty() {
            return fail(
                format!("obstacles[{k}].mesh"),
                "give a built-in mesh name or an OBJ path",
            );
        }
    }
    validate_blocks(scene)
}

fn validate_time_step(scene: &Scene) -> Result<(), Invalid> {
    let t = &scene.time_step;
    if let Some(h) = t.fixed {
        if t.cfl.is_some() || t.min.is_some() || t.max.is_some() {
            return fail(
                "time_step",
                "give either 'fixed' or the CFL keys 'cfl', 'min', 'max', not both",
            );
        }
        return positive("time_step.fixed", h);
    }
    let r = t.resolved();
    let (cfl, min, max) = (
        r.cfl.unwrap_or(0.0),
        r.min.unwrap_or(0.0),
        r.max.unwrap_or(0.0),
    );
    positive("time_step.cfl", cfl)?;
    positive("time_step.min", min)?;
    positive("time_step.max", max)?;
    if min > max {
        return fail(
            "time_step.min",
            format!("must not exceed time_step.max ({min} > {max})"),
        );
    }
    Ok(())
}

fn validate_blocks(scene: &Scene) -> Result<(), Invalid> {
    if scene.fluid_blocks.is_empty() && scene.fluid_points.is_empty() {
        return fail(
            "fluid_blocks",
            "the scene has no fluid: give at least one block (or fluid_points)",
        );
    }
    for (k, p) in scene.fluid_points.iter().enumerate() {
        let field = format!("fluid_points[{k}]");
        finite3(&field, p)?;
        if let Some(c) = &scene.container
            && (0..3).any(|a| p[a] < c.min[a] || p[a] > c.max[a])
        {
            return fail(field, format!("lies outside the container ({p:?})"));
        }
    }
    const SLACK: f64 = 1e-9;
    for (k, block) in scene.fluid_blocks.iter().enumerate() {
        let field = format!("fluid_blocks[{k}]");
        let as_box = BoxSpec {
            min: block.min,
            max: block.max,
        };
        valid_box(&field, &as_box)?;
        finite3(&format!("{field}.velocity"), &block.velocity)?;
        if !(block.spacing > 0.0 && block.spacing <= 4.0) {
            return fail(
                format!("{field}.spacing"),
                format!("must lie in (0, 4], got {}", block.spacing),
            );
        }
        let counts = lattice_counts(block, scene.particle_radius);
        if scene.mass.is_lattice() && counts.contains(&0) {
            return fail(
                field,
                format!(
                    "holds no lattice point: every edge must be at least 4r = {} long (lattice {counts:?})",
                    4.0 * scene.particle_radius
                ),
            );
        }
        if let Some(c) = &scene.container {
            for a in 0..3 {
                if block.min[a] < c.min[a] - SLACK || block.max[a] > c.max[a] + SLACK {
                    return fail(
                        field,
                        format!(
                            "lies outside the container (block {:?}..{:?}, container {:?}..{:?})",
                            block.min, block.max, c.min, c.max
                        ),
                    );
                }
            }
        }
        for (l, other) in scene.fluid_blocks[..k].iter().enumerate() {
            let overlap = (0..3)
                .all(|a| block.min[a].max(other.min[a]) < block.max[a].min(other.max[a]) - SLACK);
            if overlap {
                return fail(field, format!("overlaps fluid_blocks[{l}]"));
            }
        }
    }
    Ok(())
}
