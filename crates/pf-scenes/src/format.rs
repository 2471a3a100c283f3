//! The scene file format (docs/design.md §4). Every default lives here, in one place, and README.md's
//! scene table lists the same values. Unknown keys are errors; absent optional parts are
//! not built.

use serde::{Deserialize, Serialize};

/// Default values of every optional key.
pub mod defaults {
    /// `rest_density` (kg/m^3).
    pub const REST_DENSITY: f64 = 1000.0;
    /// `gravity` (m/s^2).
    pub const GRAVITY: [f64; 3] = [0.0, -9.81, 0.0];
    /// `stiffness` (the PD constraint weight is `w = h^2 k`).
    pub const STIFFNESS: f64 = 50_000.0;
    /// `time_step.cfl`.
    pub const CFL: f64 = 0.5;
    /// `time_step.min` (s).
    pub const H_MIN: f64 = 1e-4;
    /// `time_step.max` (s).
    pub const H_MAX: f64 = 5e-3;
    /// `stop.tau`: stop when `max_j |X_j(k+1) - X_j(k)| < tau * d`.
    pub const TAU: f64 = 1e-3;
    /// `stop.max_iterations` (`K_max`).
    pub const MAX_OUTER_ITERATIONS: usize = 100;
    /// `projection.tolerance`: the local projection stops when `C <= tolerance`.
    pub const PROJECTION_TOLERANCE: f64 = 1e-14;
    /// `projection.max_iterations`: updates per constraint per local step.
    pub const PROJECTION_MAX_ITERATIONS: usize = 10;
    /// `projection.epsilon`: regulariser of lambda's denominator (1/m^2).
    pub const PROJECTION_EPSILON: f64 = 1e-6;
    /// `viscosity` (XSPH coefficient; 0 = none).
    pub const VISCOSITY: f64 = 0.0;
    /// `steps`.
    pub const STEPS: usize = 100;
}

fn rest_density() -> f64 {
    defaults::REST_DENSITY
}
fn gravity() -> [f64; 3] {
    defaults::GRAVITY
}
fn stiffness() -> f64 {
    defaults::STIFFNESS
}
fn viscosity() -> f64 {
    defaults::VISCOSITY
}
fn steps() -> usize {
    defaults::STEPS
}
fn zero() -> [f64; 3] {
    [0.0; 3]
}

/// A scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A name for reports.
    pub name: String,
    /// Particle radius `r` (m): spacing `d = 2r`, kernel support `H = 4r`.
    pub particle_radius: f64,
    /// Rest density (kg/m^3).
    #[serde(default = "rest_density")]
    pub rest_density: f64,
    /// Gravity (m/s^2).
    #[serde(default = "gravity")]
    pub gravity: [f64; 3],
    /// The box container, sampled as boundary particles; absent: no walls.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub container: Option<BoxSpec>,
    /// What the container's walls do to fluid that one step carried through them.
    #[serde(default)]
    pub walls: WallsSpec,
    /// How the fluid blocks' particles are placed and weighed (docs/design.md §4): `lattice`
    /// (the default, the paper's and SPlisHSPlasH's) or `volume` (the fluid at rest fills its
    /// blocks with their volume's mass).
    #[serde(default, skip_serializing_if = "MassSpec::is_lattice")]
    pub mass: MassSpec,
    /// Fluid blocks, each filled with a cubic lattice.
    #[serde(default)]
    pub fluid_blocks: Vec<FluidBlock>,
    /// Single fluid particles at rest (m), after the blocks' (they may coincide: degenerate
    /// test cases).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fluid_points: Vec<[f64; 3]>,
    /// Collision objects, sampled as boundary particles; absent: none is built.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub obstacles: Vec<ObstacleSpec>,
    /// Time step control.
    #[serde(default)]
    pub time_step: TimeStepSpec,
    /// Constraint stiffness `k`.
    #[serde(default = "stiffness")]
    pub stiffness: f64,
    /// Global system formulation.
    #[serde(default)]
    pub formulation: FormulationSpec,
    /// Local projection parameters.
    #[serde(default)]
    pub projection: ProjectionSpec,
    /// Outer stop rule.
    #[serde(default)]
    pub stop: StopSpec,
    /// XSPH viscosity coefficient.
    #[serde(default = "viscosity")]
    pub viscosity: f64,
    /// The bound on a particle's correction per step, in units of `d` (docs/design.md eq.
    /// 2.17a); absent: unbounded (the paper's method).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_correction: Option<f64>,
    /// The bound on the speed a step's correction may add to a particle, in units of `d / h`
    /// (docs/design.md eq. 2.18c); absent: unbounded (the paper's method).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed_gain: Option<f64>,
    /// Displaces every block particle at the start by up to `amplitude` d along each axis,
    /// from `seed`: a second start of the same scene (the frontiers' repeats); absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter: Option<JitterSpec>,
    /// Number of steps `pfbench run` does unless `--steps` says otherwise.
    #[serde(default = "steps")]
    pub steps: usize,
    /// The solver spec `pfbench run` uses unless `--solver` says otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<String>,
    /// The directory OBJ paths are relative to (the scene file's; not part of the format).
    #[serde(skip)]
    pub base_dir: Option<std::path::PathBuf>,
    /// Where the scene came from (its file), for errors found while building it (not part of
    /// the format).
    #[serde(skip)]
    pub origin: String,
}

fn one() -> f64 {
    1.0
}

/// A collision object: a built-in mesh (`sphere`, `box`, `torus`, `statue`) or an OBJ file
/// (a path relative to the scene file), scaled, then rotated (degrees about x, y, z), then
/// moved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    /// A built-in mesh name or a path to a closed OBJ mesh.
    pub mesh: String,
    /// Uniform scale.
    #[serde(default = "one")]
    pub scale: f64,
    /// Rotation in degrees about x, then y, then z.
    #[serde(default = "zero")]
    pub rotate: [f64; 3],
    /// Translation (m).
    #[serde(default = "zero")]
    pub translate: [f64; 3],
}

/// An axis-aligned box (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

/// A block of fluid: lattice points from `min + s` with spacing `s = spacing * 2r`,
/// `round(L / s) - 1` per edge of length `L` (docs/design.md §4; `spacing` below 1 packs the fluid
/// over-dense).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidBlock {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
    /// Initial velocity (m/s).
    #[serde(default = "zero")]
    pub velocity: [f64; 3],
    /// Lattice spacing as a fraction of `2r`, in (0, 4].
    #[serde(default = "one")]
    pub spacing: f64,
}

/// `{ "amplitude": a, "seed": n }`: uniform displacements in [-a d, a d) per axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JitterSpec {
    /// The largest displacement along an axis, in units of `d = 2r`, in [0, 0.5].
    pub amplitude: f64,
    /// The seed of the displacements.
    pub seed: u64,
}

/// `{ "fixed": h }` or `{ "cfl": c, "min": h_min, "max": h_max }` (absent `cfl` keys default).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeStepSpec {
    /// A fixed time step (s); excludes the CFL keys.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed: Option<f64>,
    /// CFL number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cfl: Option<f64>,
    /// Smallest CFL step (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Largest CFL step (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

impl TimeStepSpec {
    /// This spec with the CFL defaults filled in (a fixed step stays as it is).
    pub fn resolved(&self) -> Self {
        if self.fixed.is_some() {
            return *self;
        }
        Self {
            fixed: None,
            cfl: Some(self.cfl.unwrap_or(defaults::CFL)),
            min: Some(self.min.unwrap_or(defaults::H_MIN)),
            max: Some(self.max.unwrap_or(defaults::H_MAX)),
        }
    }
}

/// The global system's formulation (docs/design.md §2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FormulationSpec {
    /// `A_i = B_i = I`: diagonal global matrix (the paper).
    #[default]
    Selection,
    /// `G_i = I - 11^T/m_i` (boundary-aware, docs/design.md §2.8): coupled SPD global matrix.
    Centered,
}

impl FormulationSpec {
    /// The name as the scene format spells it.
    pub fn name(self) -> &'static str {
        match self {
            FormulationSpec::Selection => "selection",
            FormulationSpec::Centered => "centered",
        }
    }
}

/// How a scene's fluid blocks are sampled and what their particles weigh (docs/design.md §2.1,
/// §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MassSpec {
    /// A lattice of spacing `d` starting one spacing in from each block's `min`, each particle
    /// `0.8 rho0 d^3` (eq. 2.1): SPlisHSPlasH's convention, the paper's scenes.
    #[default]
    Lattice,
    /// Cells of about `d` that tile each block to its faces, a particle at each cell's centre,
    /// each particle the blocks' volume over their particles times `rho0` (eq. 2.1a).
    Volume,
}

impl MassSpec {
    /// Whether this is the default, `lattice` (left out of a written scene).
    pub fn is_lattice(&self) -> bool {
        *self == MassSpec::Lattice
    }
}

/// The container walls' collision (docs/design.md §2.9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallsSpec {
    /// Put back on the wall, the velocity into it removed.
    #[default]
    Collide,
    /// Held by the boundary particles alone (fluid may leave; counted as escaped).
    Pass,
}

/// The local projection's step scale (docs/design.md §2).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RelaxationSpec {
    /// `s_j = 1`.
    None,
    /// `s_j = n_j` (SPlisHSPlasH).
    #[default]
    NeighborCount,
    /// `s_j = gamma n_j`, `0 < gamma <= 1` (`{"damped": gamma}`).
    Damped(f64),
}

impl RelaxationSpec {
    /// The name as the command line spells it: `none`, `neighbor_count`, `damped:GAMMA`.
    pub fn name(self) -> String {
        match self {
            RelaxationSpec::None => "none".into(),
            RelaxationSpec::NeighborCount => "neighbor_count".into(),
            RelaxationSpec::Damped(gamma) => format!("damped:{gamma}"),
        }
    }
}

fn projection_tolerance() -> f64 {
    defaults::PROJECTION_TOLERANCE
}
fn projection_max_iterations() -> usize {
    defaults::PROJECTION_MAX_ITERATIONS
}
fn projection_epsilon() -> f64 {
    defaults::PROJECTION_EPSILON
}

/// Local projection parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProjectionSpec {
    /// `none` (`s_j = 1`) or `neighbor_count` (`s_j = n_j`).
    #[serde(default)]
    pub relaxation: RelaxationSpec,
    /// Stop projecting a constraint when `C <= tolerance`.
    #[serde(default = "projection_tolerance")]
    pub tolerance: f64,
    /// At most this many updates per constraint and local step.
    #[serde(default = "projection_max_iterations")]
    pub max_iterations: usize,
    /// Regulariser of lambda's denominator (1/m^2).
    #[serde(default = "projection_epsilon")]
    pub epsilon: f64,
}

impl Default for ProjectionSpec {
    fn default() -> Self {
        Self {
            relaxation: RelaxationSpec::default(),
            tolerance: defaults::PROJECTION_TOLERANCE,
            max_iterations: defaults::PROJECTION_MAX_ITERATIONS,
            epsilon: defaults::PROJECTION_EPSILON,
        }
    }
}

fn tau() -> f64 {
    defaults::TAU
}
fn max_outer_iterations() -> usize {
    defaults::MAX_OUTER_ITERATIONS
}

/// The outer stop rule.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopSpec {
    /// Stop when the measured change is below `tau * d`.
    #[serde(default = "tau")]
    pub tau: f64,
    /// `K_max`.
    #[serde(default = "max_outer_iterations")]
    pub max_iterations: usize,
    /// What the rule measures: `increment` (the paper's) or `residual`.
    #[serde(default, skip_serializing_if = "StopMeasureSpec::is_increment")]
    pub measure: StopMeasureSpec,
}

/// The quantity the outer stop rule bounds (docs/design.md §5.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopMeasureSpec {
    /// `max_j |X_j(k+1) - X_j(k)|` of the accelerated iterates (eq. 5.1a, the paper's).
    #[default]
    Increment,
    /// `max_j |G(X(k))_j - X_j(k)|` of the plain map (eq. 5.1b); the step ends on `G(X(k))`.
    Residual,
}

impl StopMeasureSpec {
    /// Whether this is the default, the paper's increment.
    pub fn is_increment(&self) -> bool {
        *self == Self::Increment
    }
}

impl Default for StopSpec {
    fn default() -> Self {
        Self {
            tau: defaults::TAU,
            max_iterations: defaults::MAX_OUTER_ITERATIONS,
            measure: StopMeasureSpec::Increment,
        }
    }
}

impl Scene {
    /// The scene with every default written out (what reports record).
    pub fn resolved(&self) -> Self {
        Self {
            time_step: self.time_step.resolved(),
            ..self.clone()
        }
    }
}
