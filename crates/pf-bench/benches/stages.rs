//! Criterion benches of each stage of a time step: the neighbour search and one local-step
//! pass on the 30k dam break, one global product in each formulation, and one whole time step
//! of `dam_break_small` per solver. A custom `main` registers the embedded DejaVu font first,
//! so criterion's own charts (drawn with plotters and ab_glyph) have text: plain
//! `cargo bench` works on a machine without system fonts.

use std::path::Path;

use criterion::{BatchSize, Criterion, criterion_group};
use pf_core::activity::Activity;
use pf_core::constraint::{ConstraintSet, Projections};
use pf_core::neighbours::sorted_neighbours;
use pf_core::system::SystemBuffers;
use pf_core::{Aabb, CubicSpline, Formulation, GlobalSystem, Stepper, Vec3};

/// The named bench scene, built, after `steps` steps of the exact diagonal solve (so the
/// neighbourhoods are those of a moving fluid).
fn stepper(name: &str, steps: usize) -> Stepper {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../bench-scenes")
        .join(format!("{name}.json"));
    let scene = pf_scenes::load(&path).expect("bench scene");
    let mut stepper = pf_scenes::World::build(&scene)
        .expect("bench scene builds")
        .into_stepper()
        .expect("bench scene steps");
    let mut solver = pf_solvers::from_spec("diagonal").expect("solver");
    for _ in 0..steps {
        stepper.step(&mut solver).expect("step");
    }
    stepper
}

fn neighbour_search(c: &mut Criterion) {
    let sim = stepper("dam_break_30k", 0);
    let support = sim.scheme().support();
    let (mut fluid, mut boundary) = (
        sim.fluid().positions().to_vec(),
        sim.boundary().positions().to_vec(),
    );
    let domain = Aabb::around(&boundary)
        .and_then(|b| Aabb::around(&fluid).map(|f| b.union(&f)))
        .expect("particles")
        .expanded(support);
    let (mut search, mut out, _) = sorted_neighbours(&domain, support, &mut fluid, &mut boundary)
        .expect("the 30k domain is searchable");
    c.bench_function("neighbour_search/dam_break_30k", |b| {
        b.iter(|| {
            search.sort_fluid(&fluid);
            search.search(&fluid, &boundary, &mut out).unwrap()
        })
    });
}

fn local_step(c: &mut Criterion) {
    let sim = stepper("dam_break_30k", 1);
    let scheme = sim.scheme();
    let kernel = CubicSpline::new(scheme.support());
    let constraints = ConstraintSet {
        mass: scheme.particle_mass(),
        rest_density: scheme.rest_density,
        kernel: &kernel,
        neighbours: sim.neighbours(),
        boundary_x: sim.boundary().positions(),
        psi: sim.boundary().psi(),
    };
    let (x, mut out) = (sim.fluid().positions(), Projections::default());
    // A fresh activity each time: the first local step of a step, every density summed.
    c.bench_function("local_step/dam_break_30k", |b| {
        b.iter(|| {
            let mut activity = Activity::default();
            constraints.project(&scheme.projection, x, &mut activity, &mut out)
        })
    });
}

fn global_product(c: &mut Criterion) {
    let sim = stepper("dam_break_30k", 1);
    let scheme = sim.scheme();
    let x: Vec<Vec3> = sim.fluid().velocities().iter().map(|v| v * 0.002).collect();
    let mut out = vec![Vec3::zeros(); x.len()];
    for formulation in [Formulation::Selection, Formulation::Centered] {
        let system = GlobalSystem::new(
            formulation,
            0.002 * 0.002 * scheme.stiffness,
            scheme.particle_mass(),
            sim.neighbours(),
            sim.boundary().psi(),
            SystemBuffers::default(),
        );
        c.bench_function(
            &format!("global_product/{}/dam_break_30k", formulation.name()),
            |b| b.iter(|| system.apply(&x, &mut out)),
        );
    }
}

fn time_step(c: &mut Criterion) {
    let start = stepper("dam_break_small", 40);
    let mut group = c.benchmark_group("time_step/dam_break_small");
    group.sample_size(20);
    for spec in [
        "diagonal",
        "cg-1",
        "cg",
        "ldlt",
        "jacobi-1",
        "jacobi",
        "chebyshev",
    ] {
        let mut solver = pf_solvers::from_spec(spec).expect("solver");
        group.bench_function(spec, |b| {
            b.iter_batched(
                || start.clone(),
                |mut sim| sim.step(&mut solver).expect("step"),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group! {
    name = stages;
    config = Criterion::default().sample_size(20);
    targets = neighbour_search, local_step, global_product, time_step
}

fn main() {
    // Criterion draws its charts with plotters; with ab_glyph text needs a registered font.
    pf_report::register_font();
    stages();
    Criterion::default().configure_from_args().final_summary();
}
