//! The stress axes of the stability frontiers (docs/design.md §5.5.1): what each changes in
//! which suite scene, from an easy end every solver should survive to a hard end.

use pf_scenes::Scene;
use pf_scenes::format::{MassSpec, TimeStepSpec};
use pf_schema::{SceneOverrides, Stop};

use super::frontier_search::{Scale, Span};
use super::verdict::KmaxRule;

/// A stress axis.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Axis {
    /// Its name on the command line and in reports.
    pub(crate) name: &'static str,
    /// What its value is, with the unit.
    pub(crate) what: &'static str,
    /// The suite scene it changes (its file stem).
    pub(crate) scene: &'static str,
    /// Its ends and spacing.
    pub(crate) span: Span,
    /// Whether the share of steps at `K_max` judges a probe.
    pub(crate) kmax: KmaxRule,
}

/// Every axis, in report order.
pub(crate) const AXES: [Axis; 7] = [
    axis(
        "time_step",
        "fixed time step (s)",
        "base",
        1e-3,
        2e-2,
        Scale::Log,
    ),
    axis(
        "cfl",
        "CFL number (eq. 2.20)",
        "base",
        0.25,
        8.0,
        Scale::Log,
    ),
    axis(
        "stiffness_soft",
        "stiffness over the scene's",
        "base",
        1.0,
        0.01,
        Scale::Log,
    ),
    axis(
        "stiffness_stiff",
        "stiffness over the scene's",
        "base",
        1.0,
        1e4,
        Scale::Log,
    ),
    axis(
        "impact_speed",
        "speed of each block (m/s)",
        "impact",
        1.0,
        50.0,
        Scale::Log,
    ),
    axis(
        "over_density",
        "start density (rho0)",
        "frontier/floating_block",
        1.0,
        2.0,
        Scale::Linear,
    ),
    Axis {
        kmax: KmaxRule::Ignored,
        ..axis(
            "max_iterations",
            "outer-iteration budget K_max",
            "base",
            100.0,
            1.0,
            Scale::Integer,
        )
    },
];

const fn axis(
    name: &'static str,
    what: &'static str,
    scene: &'static str,
    easy: f64,
    hard: f64,
    scale: Scale,
) -> Axis {
    Axis {
        name,
        what,
        scene,
        span: Span { easy, hard, scale },
        kmax: KmaxRule::Counted,
    }
}

/// The axis called `name`.
pub(crate) fn find_axis(name: &str) -> Option<Axis> {
    AXES.iter().find(|a| a.name == name).copied()
}

/// The smallest CFL step of the `cfl` axis (s).
const CFL_MIN_STEP: f64 = 1e-4;
/// The largest CFL step of the `cfl` axis (s), the `time_step` axis's hard end.
const CFL_MAX_STEP: f64 = 2e-2;
/// The lattice convention's particle volume over `d^3` (eq. 2.1).
const LATTICE_VOLUME: f64 = 0.8;

impl Axis {
    /// Why this axis cannot change `scene`, if it cannot.
    pub(crate) fn refusal(&self, scene: &Scene) -> Option<String> {
        match self.name {
            "impact_speed" if scene.fluid_blocks.iter().all(|b| b.velocity == [0.0; 3]) => {
                Some("no block of the scene moves".into())
            }
            "over_density" if scene.mass != MassSpec::Lattice => Some(
                "the start density is set by the lattice's spacing: needs mass: lattice".into(),
            ),
            _ => None,
        }
    }

    /// What a probe at `value` changes in `scene`, and its stop rule.
    pub(crate) fn apply(&self, value: f64, scene: &Scene) -> (SceneOverrides, Stop) {
        let mut o = SceneOverrides::default();
        let mut stop = Stop::Scene;
        match self.name {
            "time_step" => {
                o.time_step = Some(TimeStepSpec {
                    fixed: Some(value),
                    ..TimeStepSpec::default()
                })
            }
            "cfl" => {
                o.time_step = Some(TimeStepSpec {
                    fixed: None,
                    cfl: Some(value),
                    min: Some(CFL_MIN_STEP),
                    max: Some(CFL_MAX_STEP),
                })
            }
            "stiffness_soft" | "stiffness_stiff" => o.stiffness = Some(value * scene.stiffness),
            "impact_speed" => o.block_speed = Some(value),
            // Under eq. 2.1 a lattice of spacing s d starts at 0.8 rho0 / s^3.
            "over_density" => o.block_spacing = Some((LATTICE_VOLUME / value).cbrt()),
            "max_iterations" => {
                stop = Stop::Rule {
                    tau: scene.stop.tau,
                    max_iterations: value as usize,
                }
            }
            other => unreachable!("axis {other} has no rule"),
        }
        (o, stop)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_axis_changes_what_it_names_and_nothing_else() {
        let scene = pf_scenes::parse(
            r#"{"name": "s", "particle_radius": 0.025, "stiffness": 2000,
                "fluid_blocks": [{"min": [0, 0, 0], "max": [0.5, 0.5, 0.5], "velocity": [3, 4, 0]}]}"#,
            "s.json",
        )
        .unwrap();
        for axis in AXES {
            let value = axis.span.value(0.5);
            let (o, stop) = axis.apply(value, &scene);
            let mut changed = scene.clone();
            o.apply(&mut changed);
            assert_eq!(axis.refusal(&scene), None, "{}", axis.name);
            match axis.name {
                "stiffness_soft" | "stiffness_stiff" => {
                    assert!((changed.stiffness / 2000.0 - value).abs() < 1e-12)
                }
                "impact_speed" => {
                    let v = changed.fluid_blocks[0].velocity;
                    assert!(
                        (v[0] / value - 0.6).abs() < 1e-12 && (v[1] / value - 0.8).abs() < 1e-12
                    )
                }
                "over_density" => {
                    let s = changed.fluid_blocks[0].spacing;
                    assert!((0.8 / s.powi(3) - 1.5).abs() < 1e-12)
                }
                "max_iterations" => assert_eq!(
                    stop,
                    Stop::Rule {
                        tau: scene.stop.tau,
                        max_iterations: 51
                    }
                ),
                "time_step" | "cfl" => assert!(o.time_step.is_some()),
                other => panic!("untested axis {other}"),
            }
        }
    }
}
