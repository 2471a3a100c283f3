//! Building a scene into particles and the core's parameters: the fluid, the boundary
//! particles (container walls and obstacle surfaces), the obstacles' solids, and a
//! [`pf_core::Scheme`] ready for a [`pf_core::Stepper`].

use std::path::PathBuf;
use std::sync::Arc;

use pf_core::Scheme;
use pf_core::random::Sequence;
use pf_core::{
    Aabb, Fluid, Formulation, LocalProjection, Region, Relaxation, SetupError, StartState, Stepper,
    StopMeasure, StopRule, TimeStepControl, Vec3, Walls,
};

use crate::error::SceneError;
use crate::format::{
    BoxSpec, FluidBlock, FormulationSpec, MassSpec, ObstacleSpec, RelaxationSpec, Scene,
    StopMeasureSpec, WallsSpec,
};
use crate::generate::{
    box_wall_count, fill_block, lattice_counts, sample_box_walls, tile_block, volume_cells,
    volume_per_particle,
};
use crate::mesh::TriangleMesh;
use crate::procedural;
use crate::sampling::poisson_disk;
use crate::solid::{Obstacle, Solid};
use crate::wall_standoff::wall_standoff;

/// A built scene: particles, obstacles and parameters.
#[derive(Clone, Debug)]
pub struct World {
    /// The core parameters.
    pub scheme: Scheme,
    /// The fluid particles (stable ids in block order).
    pub fluid: Fluid,
    /// Boundary particle positions: the container's, then each obstacle's (the core computes
    /// their `psi`).
    pub boundary: Vec<Vec3>,
    /// The obstacles as solids.
    pub obstacles: Vec<Arc<Obstacle>>,
}

/// Where an obstacle's mesh comes from, for error messages.
fn mesh_origin(scene: &Scene, spec: &ObstacleSpec) -> (String, Option<PathBuf>) {
    if procedural::NAMES.contains(&spec.mesh.as_str()) {
        return (format!("built-in mesh '{}'", spec.mesh), None);
    }
    let path = match &scene.base_dir {
        Some(dir) => dir.join(&spec.mesh),
        None => PathBuf::from(&spec.mesh),
    };
    (path.display().to_string(), Some(path))
}

/// The OBJ files the scene's obstacles read (built-in meshes read none), in obstacle order.
pub fn mesh_files(scene: &Scene) -> Vec<PathBuf> {
    scene
        .obstacles
        .iter()
        .filter_map(|spec| mesh_origin(scene, spec).1)
        .collect()
}

/// The closed parts of obstacle `index`, transformed.
fn obstacle_parts(scene: &Scene, index: usize) -> Result<Vec<TriangleMesh>, SceneError> {
    let spec = &scene.obstacles[index];
    let (file, path) = mesh_origin(scene, spec);
    let error = |message: String| SceneError::Mesh {
        file: file.clone(),
        index,
        message,
    };
    let parts = match path {
        None => procedural::parts(&spec.mesh).unwrap_or_default(),
        Some(p) => {
            let mesh = TriangleMesh::read_obj(&p).map_err(|e| {
                error(format!(
                    "cannot read the OBJ file ({e}); built-in meshes: {}",
                    procedural::NAMES.join(", ")
                ))
            })?;
            vec![mesh]
        }
    };
    parts
        .into_iter()
        .map(|m| {
            m.check_closed().map_err(&error)?;
            Ok(m.transformed(spec.scale, spec.rotate, spec.translate))
        })
        .collect()
}

/// The scene's obstacles as solids, in obstacle order.
fn obstacle_solids(scene: &Scene) -> Result<Vec<Arc<Obstacle>>, SceneError> {
    let r = scene.particle_radius;
    (0..scene.obstacles.len())
        .map(|index| {
            let parts = obstacle_parts(scene, index)?
                .into_iter()
                .map(|m| Solid::new(m, 4.0 * r))
                .collect();
            Ok(Arc::new(Obstacle { parts }))
        })
        .collect()
}

/// The core's refusal to set up `scene`, naming the scene.
fn setup_error(scene: &Scene) -> impl Fn(SetupError) -> SceneError + '_ {
    |reason| SceneError::Setup {
        origin: scene.origin.clone(),
        reason,
    }
}

/// The simulation of `scene` taken up at a saved start state (docs/design.md §5.13): the
/// scene gives the scheme and the obstacles' solids, the state the particles, the grid and
/// the time, so that the next step is the one the state was saved before, bit for bit. The
/// memory check counts the state's particles and `solver_bytes` per fluid particle of the
/// solver's own ([`pf_core::Solver::bytes_per_unknown`]).
pub fn resume(scene: &Scene, state: StartState, solver_bytes: u64) -> Result<Stepper, SceneError> {
    let (fluid, boundary) = (state.fluid.len(), state.boundary.len());
    pf_core::memory_budget::check(fluid, boundary, solver_bytes).map_err(setup_error(scene))?;
    let obstacles = obstacle_solids(scene)?;
    let regions: Vec<Arc<dyn Region>> = obstacles
        .into_iter()
        .map(|o| o as Arc<dyn Region>)
        .collect();
    let stepper = Stepper::resume(scheme_of(scene), state).map_err(setup_error(scene))?;
    Ok(stepper.with_obstacles(regions))
}

impl World {
    /// Generates the particles of a validated scene; only what the scene holds is built.
    pub fn build(scene: &Scene) -> Result<Self, SceneError> {
        Self::build_for(scene, 0)
    }

    /// [`World::build`] for a solver that keeps `solver_bytes` per fluid particle of its own
    /// ([`pf_core::Solver::bytes_per_unknown`]), which the memory check counts.
    pub fn build_for(scene: &Scene, solver_bytes: u64) -> Result<Self, SceneError> {
        let r = scene.particle_radius;
        check_memory(scene, solver_bytes)?;
        let mut boundary = wall_box(scene)
            .map(|c| sample_box_walls(&c, r))
            .unwrap_or_default();
        let obstacles = obstacle_solids(scene)?;
        for (index, o) in obstacles.iter().enumerate() {
            boundary.extend(poisson_disk(&o.parts, r, 0x5eed + index as u64));
        }
        let (x, v) = fluid_particles(scene, &obstacles)?;
        let fluid = Fluid::new(x, v).map_err(setup_error(scene))?;
        Ok(Self {
            scheme: scheme_of(scene),
            fluid,
            boundary,
            obstacles,
        })
    }

    /// The simulation of this world, or why the core refuses it (e.g. a particle so far out
    /// that the neighbour grid would be too large).
    pub fn into_stepper(self) -> Result<Stepper, SetupError> {
        let regions: Vec<Arc<dyn Region>> = self
            .obstacles
            .into_iter()
            .map(|o| o as Arc<dyn Region>)
            .collect();
        Ok(Stepper::new(self.scheme, self.fluid, self.boundary)?.with_obstacles(regions))
    }
}

/// Displaces every point by up to `amplitude` (m) along each axis, from `seed`.
fn jitter(points: &mut [Vec3], amplitude: f64, seed: u64) {
    let mut random = Sequence::new(seed);
    for p in points {
        *p += amplitude * random.signed_vec();
    }
}

/// The box whose faces the wall layer samples: the container, or under `volume` the container
/// grown by the wall standoff on every side (eq. 2.1b), so that its faces bound the water.
fn wall_box(scene: &Scene) -> Option<BoxSpec> {
    let c = scene.container?;
    let grow = match scene.mass {
        MassSpec::Lattice => 0.0,
        MassSpec::Volume => wall_standoff(scene.particle_radius),
    };
    Some(BoxSpec {
        min: c.min.map(|v| v - grow),
        max: c.max.map(|v| v + grow),
    })
}

/// Refuses a scene whose particles would not fit in the memory available, counted before any
/// is made: every block's lattice (an obstacle only removes points) and listed point, and
/// the container's walls (an obstacle's surface samples, made later, are not counted).
fn check_memory(scene: &Scene, solver_bytes: u64) -> Result<(), SceneError> {
    let r = scene.particle_radius;
    let lattice = |b: &FluidBlock| match scene.mass {
        MassSpec::Lattice => lattice_counts(b, r).iter().product::<usize>(),
        MassSpec::Volume => volume_cells(b, r).iter().product::<usize>(),
    };
    let fluid = scene.fluid_blocks.iter().map(lattice).sum::<usize>() + scene.fluid_points.len();
    let walls = wall_box(scene).map_or(0, |c| box_wall_count(&c, r));
    pf_core::memory_budget::check(fluid, walls, solver_bytes).map_err(setup_error(scene))
}

/// The fluid's positions and velocities: the blocks' lattice points clear of every obstacle
/// (none within 2r of its surface), then the listed points; a block reaching into an
/// obstacle, or a listed point inside one, is an error naming it.
fn fluid_particles(
    scene: &Scene,
    obstacles: &[Arc<Obstacle>],
) -> Result<(Vec<Vec3>, Vec<Vec3>), SceneError> {
    let r = scene.particle_radius;
    let invalid = |field: String, message: String| SceneError::Invalid {
        origin: scene.origin.clone(),
        field,
        message,
    };
    let clear = |p: &Vec3| {
        obstacles
            .iter()
            .all(|o| !o.inside(p) && !o.near_surface(p, 2.0 * r))
    };
    let (mut x, mut v) = (Vec::new(), Vec::new());
    for (k, block) in scene.fluid_blocks.iter().enumerate() {
        let lattice = match scene.mass {
            MassSpec::Lattice => fill_block(block, r),
            MassSpec::Volume => tile_block(block, r),
        };
        for (j, o) in obstacles.iter().enumerate() {
            let inside = lattice.iter().filter(|p| o.inside(p)).count();
            if inside > 0 {
                return Err(invalid(
                    format!("fluid_blocks[{k}]"),
                    format!("overlaps obstacles[{j}] ({inside} lattice points inside it)"),
                ));
            }
        }
        let mut points: Vec<Vec3> = lattice.into_iter().filter(|p| clear(p)).collect();
        if let Some(j) = scene.jitter {
            jitter(
                &mut points,
                j.amplitude * 2.0 * r,
                j.seed.wrapping_add(k as u64),
            );
        }
        v.extend(std::iter::repeat_n(
            Vec3::from(block.velocity),
            points.len(),
        ));
        x.extend(points);
    }
    for (k, p) in scene.fluid_points.iter().enumerate() {
        let p = Vec3::from(*p);
        if let Some(j) = obstacles.iter().position(|o| o.inside(&p)) {
            return Err(invalid(
                format!("fluid_points[{k}]"),
                format!("lies inside obstacles[{j}]"),
            ));
        }
        x.push(p);
        v.push(Vec3::zeros());
    }
    Ok((x, v))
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
                RelaxationSpec::Damped(gamma) => Relaxation::Damped(gamma),
            },
            tolerance: scene.projection.tolerance,
            max_iterations: scene.projection.max_iterations,
            epsilon: scene.projection.epsilon,
        },
        stop: StopRule {
            tau: scene.stop.tau,
            max_iterations: scene.stop.max_iterations,
            measure: match scene.stop.measure {
                StopMeasureSpec::Increment => StopMeasure::Increment,
                StopMeasureSpec::Residual => StopMeasure::Residual,
            },
        },
        time_step,
        viscosity: scene.viscosity,
        container: scene
            .container
            .map(|c| Aabb::new(Vec3::from(c.min), Vec3::from(c.max))),
        max_correction: scene.max_correction,
        max_speed_gain: scene.max_speed_gain,
        particle_volume: match scene.mass {
            MassSpec::Lattice => None,
            MassSpec::Volume => volume_per_particle(&scene.fluid_blocks, scene.particle_radius),
        },
        walls: match scene.walls {
            WallsSpec::Collide => Walls::Collide,
            WallsSpec::Pass => Walls::Pass,
        },
    }
}
