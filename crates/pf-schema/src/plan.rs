//! `plan.json`: an experiment as a list of independent cases (docs/design.md §7). A case is
//! everything needed to run it alone, in any process or on any machine, from a fresh start
//! state of its scene; its id is stable (built from its description) and names its result
//! directory `cases/<id>/`.

use std::path::PathBuf;

use pf_scenes::Scene;
use pf_scenes::format::{
    FormulationSpec, JitterSpec, RelaxationSpec, StopMeasureSpec, TimeStepSpec,
};
use serde::{Deserialize, Serialize};

use super::metadata::Metadata;
use super::real;

/// Where a case's scene comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SceneSource {
    /// The built-in small dam break (bench-scenes/dam_break_small.json, compiled in).
    Builtin,
    /// A scene file.
    File(PathBuf),
    /// A saved start state (`*.state`): the scene it embeds, taken up at that state.
    State(PathBuf),
}

/// The stop rule of a case's steps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// The scene's own `stop`.
    Scene,
    /// The scene's `K_max` with this tolerance tau (in d).
    Tau(#[serde(with = "real")] f64),
    /// Tolerance and `K_max` both given.
    Rule {
        /// tau (in d).
        #[serde(with = "real")]
        tau: f64,
        /// `K_max`.
        max_iterations: usize,
    },
    /// Exactly this many outer passes per step, the stop rule bypassed (`run --passes`).
    Passes(usize),
}

/// What a case does after building its start state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Task {
    /// `steps` time steps; writes `steps.csv`, `summary.json` and, when asked, the final
    /// positions by id (`final_positions.bin`) for a collector to compare runs with.
    Simulate {
        /// Write `final_positions.bin` when the run completes.
        keep_positions: bool,
        /// Water-height gauges read at the start and after every step into `gauges.csv`
        /// (docs/design.md §2.11); none in plans written before they existed.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        gauges: Vec<GaugeSpec>,
    },
    /// `steps` steps, then one step of exactly `iterations` unaccelerated outer iterations;
    /// reports the increment ratios `||e_k|| / ||e_k-1||` (tune-rho's error ratio).
    Probe {
        /// Outer iterations of the test step.
        iterations: usize,
    },
    /// `steps` steps, then one step iterated to `tau` (at most `max_iterations` outer
    /// iterations): its fixed point `X*`, written to `fixed_point.bin` (the convergence
    /// study's reference).
    FixedPoint {
        /// tau of the fixed point's step (d).
        #[serde(with = "real")]
        tau: f64,
        /// `K_max` of the fixed point's step.
        max_iterations: usize,
    },
    /// `steps` steps of `lead_solver`, then exactly `iterations` outer iterations of the
    /// case's solver in the next step, each logged with its wall time and its distance from
    /// the fixed point of the case named in `needs`.
    Iterates {
        /// The solver that leads the fluid to the studied step.
        lead_solver: String,
        /// Outer iterations logged.
        iterations: usize,
    },
    /// `steps` steps (or until the last of `times`), saving the start state of the first
    /// step at or after each of `times` (s) into `states/` (docs/design.md §5.13).
    Bank {
        /// The simulated times (s), ascending.
        #[serde(with = "real::vec")]
        times: Vec<f64>,
    },
    /// `steps` steps, then one step iterated with the case's solver until the plain map's
    /// residual with the backend `exact` is at most `bound_d` (at most `max_iterations`
    /// outer iterations); the iterate of least residual goes to `fixed_point.bin`.
    Certify {
        /// The exact backend's spec (no accelerator).
        exact: String,
        /// The residual that certifies a fixed point (d).
        #[serde(with = "real")]
        bound_d: f64,
        /// `K_max` of the search.
        max_iterations: usize,
    },
    /// `steps` steps, then one step of at most `max_iterations` outer iterations, each
    /// measured (accuracy and cost, docs/design.md §5.13), against the fixed point of the
    /// case named in `needs` where it is certified; the step ends early once the iterate
    /// reaches `distance_target_d` (without a certified fixed point: `density_target`).
    Precision {
        /// The exact backend whose plain map gives the residual.
        exact: String,
        /// `K_max` of the step.
        max_iterations: usize,
        /// The finest mean density error of the targets.
        #[serde(with = "real")]
        density_target: f64,
        /// The finest RMS distance to the fixed point of the targets (d).
        #[serde(with = "real")]
        distance_target_d: f64,
    },
    /// `steps` steps, timed (as `Simulate`), then this machine's memory bandwidth and
    /// floating-point throughput at the case's thread count (docs/design.md §5.14), measured
    /// after the peak memory is read.
    Perf,
}

/// A water-height gauge of a case: a name and a vertical line at `(x, z)` (docs/design.md
/// §2.11).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaugeSpec {
    /// The column name in `gauges.csv`.
    pub name: String,
    /// Position along x (m).
    #[serde(with = "real")]
    pub x: f64,
    /// Position along z (m).
    #[serde(with = "real")]
    pub z: f64,
}

/// What a case changes in its scene (none: the scene as written).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SceneOverrides {
    /// The global system's formulation.
    pub formulation: Option<FormulationSpec>,
    /// The time-step control (`{ "fixed": h }` or `{ "cfl": c, ... }`).
    pub time_step: Option<TimeStepSpec>,
    /// The local projection's relaxation.
    pub relaxation: Option<RelaxationSpec>,
    /// What the outer stop rule measures.
    pub stop_measure: Option<StopMeasureSpec>,
    /// The bound on a particle's correction per step (in d).
    pub max_correction: Option<f64>,
    /// The bound on the speed a step's correction adds (in d / h; absent in plans written
    /// before it existed).
    #[serde(default)]
    pub max_speed_gain: Option<f64>,
    /// The particle radius (m; a resolution study).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub particle_radius: Option<f64>,
    /// The constraint stiffness `k` (a stability frontier).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<f64>,
    /// The speed (m/s) of every moving block, in its own direction (an impact frontier).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub block_speed: Option<f64>,
    /// The lattice spacing of every block, a fraction of 2r (an over-density frontier).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub block_spacing: Option<f64>,
    /// The start's jitter (a frontier's repeat).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter: Option<JitterSpec>,
}

impl SceneOverrides {
    /// `scene` with these overrides applied.
    pub fn apply(&self, scene: &mut Scene) {
        if let Some(f) = self.formulation {
            scene.formulation = f;
        }
        if let Some(t) = self.time_step {
            scene.time_step = t;
        }
        if let Some(r) = self.relaxation {
            scene.projection.relaxation = r;
        }
        if let Some(m) = self.stop_measure {
            scene.stop.measure = m;
        }
        if self.max_correction.is_some() {
            scene.max_correction = self.max_correction;
        }
        if self.max_speed_gain.is_some() {
            scene.max_speed_gain = self.max_speed_gain;
        }
        if let Some(r) = self.particle_radius {
            scene.particle_radius = r;
        }
        if let Some(k) = self.stiffness {
            scene.stiffness = k;
        }
        for block in &mut scene.fluid_blocks {
            if let Some(speed) = self.block_speed {
                let v = block.velocity;
                let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                if norm > 0.0 {
                    block.velocity = v.map(|c| c * speed / norm);
                }
            }
            if let Some(spacing) = self.block_spacing {
                block.spacing = spacing;
            }
        }
        if self.jitter.is_some() {
            scene.jitter = self.jitter;
        }
    }
}

/// One independent case of an experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// Stable id, unique in its plan, safe as a directory name.
    pub id: String,
    /// A short description for progress lines.
    pub label: String,
    /// The scene.
    pub scene: SceneSource,
    /// What it changes in the scene.
    #[serde(default)]
    pub overrides: SceneOverrides,
    /// The solver spec.
    pub solver: String,
    /// Time steps before the task's last part (all of them for `Simulate`; at most this
    /// many when `until_time_s` is set).
    pub steps: usize,
    /// Stop the steps once the simulated time reaches this (s); none: after `steps`.
    #[serde(default, with = "real::option")]
    pub until_time_s: Option<f64>,
    /// End the steps as diverged once a step's fastest particle is faster than this (m/s;
    /// a frontier's probe, whose verdict is decided then); none: run on.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "real::option"
    )]
    pub blow_up_speed_m_s: Option<f64>,
    /// Steps left out of the timing figures.
    pub warmup: usize,
    /// The stop rule of the `steps` steps.
    pub stop: Stop,
    /// Worker threads.
    pub threads: usize,
    /// Repeat index (0 for the first trial of a configuration).
    pub repeat: usize,
    /// Run in a process of its own (for a clean peak memory figure).
    pub isolated: bool,
    /// Cases whose results this one reads (they run first).
    pub needs: Vec<String>,
    /// What it does.
    pub task: Task,
}

/// How `pfbench plan` made a plan (docs/design.md §7.4): what `pfbench collect` parses again
/// to write the report, and the build every `pfbench work` of it must be.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanOrigin {
    /// The experiment's command line after `pfbench plan`, its thread count written out.
    pub invocation: Vec<String>,
    /// The experiment's options as its library takes them, from which `pfbench collect`
    /// builds the report (none in plans written before they were recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub options: Option<serde_json::Value>,
    /// The binary that planned it: commit, version, compiler, profile and flags (its machine
    /// and date too).
    pub built_by: Metadata,
    /// The input files copied into `inputs/` (scenes, meshes, records), as the plan names
    /// them; work and collect run with `inputs/` as their working directory.
    pub inputs: Vec<PathBuf>,
}

/// `plan.json`: an experiment's cases, in the order they run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// The schema version of this file.
    pub schema_version: u32,
    /// The experiment (`compare`, `sweep-rho`, ...).
    pub experiment: String,
    /// The cases.
    pub cases: Vec<Case>,
    /// Written by `pfbench plan` only: a plan run elsewhere by `pfbench work`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<PlanOrigin>,
}

impl Plan {
    /// A plan of `cases` for `experiment`.
    pub fn new(experiment: &str, cases: Vec<Case>) -> Self {
        Self {
            schema_version: super::SCHEMA_VERSION,
            experiment: experiment.to_string(),
            cases,
            origin: None,
        }
    }

    /// The case with this id.
    pub fn case(&self, id: &str) -> Option<&Case> {
        self.cases.iter().find(|c| c.id == id)
    }
}

impl Case {
    /// A `Simulate` case of `steps` steps of `solver` on `scene` under the scene's stop rule,
    /// on `threads` threads, no warm-up, no positions kept; the builders below change that.
    pub fn simulate(
        id: String,
        label: String,
        scene: SceneSource,
        solver: &str,
        steps: usize,
        threads: usize,
    ) -> Self {
        Self {
            id,
            label,
            scene,
            overrides: SceneOverrides::default(),
            solver: solver.to_string(),
            steps,
            until_time_s: None,
            blow_up_speed_m_s: None,
            warmup: 0,
            stop: Stop::Scene,
            threads,
            repeat: 0,
            isolated: false,
            needs: Vec::new(),
            task: Task::Simulate {
                keep_positions: false,
                gauges: Vec::new(),
            },
        }
    }

    /// The same, with these scene overrides.
    pub fn with_overrides(self, overrides: SceneOverrides) -> Self {
        Self { overrides, ..self }
    }

    /// The same, stopping once the simulated time reaches `t` (s), after at most `steps`.
    pub fn until(self, t: Option<f64>) -> Self {
        Self {
            until_time_s: t,
            ..self
        }
    }

    /// The same, ending as diverged at the first step faster than `speed` (m/s).
    pub fn stop_at_blow_up(self, speed: f64) -> Self {
        Self {
            blow_up_speed_m_s: Some(speed),
            ..self
        }
    }

    /// The same, as trial `repeat` of its configuration.
    pub fn with_repeat(self, repeat: usize) -> Self {
        Self { repeat, ..self }
    }

    /// The same, leaving `warmup` steps out of the timings.
    pub fn with_warmup(self, warmup: usize) -> Self {
        Self { warmup, ..self }
    }

    /// The same, under another stop rule.
    pub fn with_stop(self, stop: Stop) -> Self {
        Self { stop, ..self }
    }

    /// The same, with another task.
    pub fn with_task(self, task: Task) -> Self {
        Self { task, ..self }
    }

    /// The same, reading the results of `needs`.
    pub fn with_needs(self, needs: Vec<String>) -> Self {
        Self { needs, ..self }
    }

    /// The same, run in a process of its own.
    pub fn isolated(self) -> Self {
        Self {
            isolated: true,
            ..self
        }
    }
}
