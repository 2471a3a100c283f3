//! Helpers the solver crate's test binaries share: bench scenes, the system of a stepper's
//! state, a prepared backend and the bits of a run's positions.
// Every test binary compiles this module and uses only part of it.
#![allow(dead_code)]

use std::path::Path;

use pf_core::system::SystemBuffers;
use pf_core::{GlobalSystem, PrepareContext, Solver, Stepper, Vec3};
use pf_scenes::Scene;
use pf_solvers::from_spec;

/// A bench scene in `formulation` (`selection` or `centered`).
pub(crate) fn scene(name: &str, formulation: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../bench-scenes")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replace(
        "\"formulation\": \"selection\"",
        &format!("\"formulation\": \"{formulation}\""),
    );
    pf_scenes::parse(&text, name).unwrap()
}

/// The global system of `sim`'s current neighbourhoods at a 2 ms step.
pub(crate) fn system_of(sim: &Stepper) -> GlobalSystem<'_> {
    let s = sim.scheme();
    let h = 0.002;
    GlobalSystem::new(
        s.formulation,
        h * h * s.stiffness,
        s.particle_mass(),
        sim.neighbours(),
        sim.boundary().psi(),
        SystemBuffers::default(),
    )
}

/// `spec`'s solver with its backend prepared on `system`, `positions` as both the start and
/// the inertial target.
pub(crate) fn prepared(spec: &str, system: &GlobalSystem, positions: &[Vec3]) -> Solver {
    let mut solver = from_spec(spec).unwrap();
    let context = PrepareContext::new(system, positions, positions);
    solver.backend_mut().prepare(&context).unwrap();
    solver
}

/// The bits of every fluid position, by particle id.
pub(crate) fn position_bits(sim: &Stepper) -> Vec<u64> {
    let x = sim.fluid().positions_by_id();
    x.iter()
        .flat_map(|p| p.iter().map(|c| c.to_bits()))
        .collect()
}

/// One `jacobi-1` step of `scene` from its start: the step's record, the fastest fluid
/// speed after it (m/s) and the bits of the positions.
pub(crate) fn first_step(scene: &pf_scenes::Scene) -> (pf_core::StepRecord, f64, Vec<u64>) {
    let mut sim = pf_scenes::World::build(scene)
        .unwrap()
        .into_stepper()
        .unwrap();
    let record = sim.step(&mut from_spec("jacobi-1").unwrap()).unwrap();
    let fastest = sim
        .fluid()
        .velocities()
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max);
    (record, fastest, position_bits(&sim))
}
