//! What an observed step shows of each outer iteration: the plain map evaluated from the
//! outside reproduces the step's own next iterate, the density error of the last iterate is
//! the step's end-of-step error, and the counted work grows with every iteration and does
//! not depend on the thread count.

use std::ops::ControlFlow;

use pf_core::observe::IterateScratch;
use pf_core::{
    DiagonalSolve, Fluid, Formulation, GlobalSolver, LocalProjection, Relaxation, Scheme, Solver,
    StepRecord, Stepper, StopRule, TimeStepControl, Vec3, Walls, WorkCount,
};

/// A jittered block packed at 0.9 d, so that most constraints are active; at most `updates`
/// position updates per constraint.
fn stepper(updates: usize) -> Stepper {
    let scheme = Scheme {
        particle_radius: 0.025,
        rest_density: 1000.0,
        gravity: Vec3::new(0.0, -9.81, 0.0),
        stiffness: 50_000.0,
        formulation: Formulation::Selection,
        projection: LocalProjection {
            relaxation: Relaxation::None,
            tolerance: 1e-14,
            max_iterations: updates,
            epsilon: 1e-6,
        },
        stop: StopRule::fixed_passes(8),
        time_step: TimeStepControl::Fixed(0.002),
        viscosity: 0.0,
        container: None,
        walls: Walls::Pass,
        max_correction: None,
        max_speed_gain: None,
        particle_volume: None,
    };
    let n = 9;
    let mut rng = pf_core::random::Sequence::new(7);
    let x: Vec<Vec3> = (0..n * n * n)
        .map(|k| Vec3::new((k % n) as f64, (k / n % n) as f64, (k / (n * n)) as f64) * 0.045)
        .map(|p| p + rng.signed_vec() * 0.002)
        .collect();
    let v = vec![Vec3::zeros(); x.len()];
    Stepper::new(scheme, Fluid::new(x, v).unwrap(), vec![]).unwrap()
}

fn bits(values: &[Vec3]) -> Vec<u64> {
    values
        .iter()
        .flat_map(|p| p.iter().map(|c| c.to_bits()))
        .collect()
}

/// One observed step: the iterates, `G` of each evaluated outside, the density error of
/// each, the work after each, and the step's record.
struct Seen {
    iterates: Vec<Vec<Vec3>>,
    images: Vec<Vec<Vec3>>,
    mean_errors: Vec<f64>,
    work: Vec<WorkCount>,
    record: StepRecord,
}

fn observe(threads: usize) -> Seen {
    observe_with(threads, 10)
}

fn observe_with(threads: usize, updates: usize) -> Seen {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = stepper(updates);
        let mut solver = Solver::plain("diagonal", Box::new(DiagonalSolve));
        let first = sim.step(&mut solver).unwrap();
        let mut exact = DiagonalSolve;
        let (mut scratch, mut inertial) = (IterateScratch::default(), Vec::new());
        let mut seen = Seen {
            iterates: Vec::new(),
            images: Vec::new(),
            mean_errors: Vec::new(),
            work: Vec::new(),
            record: first,
        };
        let record = sim
            .step_observed(&mut solver, &mut |o| {
                if o.iteration == 1 {
                    exact.prepare(&o.step.context(&mut inertial)).unwrap();
                }
                seen.iterates.push(o.iterate.to_vec());
                o.step
                    .plain_map(&mut exact, o.iterate, &mut scratch)
                    .unwrap();
                seen.images.push(scratch.image().to_vec());
                seen.mean_errors
                    .push(o.step.density_error(o.iterate, &mut scratch).mean);
                seen.work.push(o.work);
                ControlFlow::Continue(())
            })
            .unwrap();
        seen.record = record;
        seen
    })
}

#[test]
fn the_plain_map_evaluated_outside_is_the_steps_next_iterate() {
    let seen = observe(2);
    assert_eq!(seen.iterates.len(), 8);
    for k in 0..7 {
        assert_eq!(
            bits(&seen.images[k]),
            bits(&seen.iterates[k + 1]),
            "G(D({}))",
            k + 1
        );
    }
    let moved = seen.iterates[7]
        .iter()
        .zip(&seen.iterates[6])
        .any(|(a, b)| a != b);
    assert!(
        moved,
        "the iteration had converged before its end: a weak test"
    );
}

#[test]
fn the_last_iterates_density_error_is_the_steps_own() {
    let seen = observe(1);
    let last = *seen.mean_errors.last().unwrap();
    assert_eq!(last.to_bits(), seen.record.density_error_mean.to_bits());
    assert!(seen.mean_errors[0] > last, "{:?}", seen.mean_errors);
}

#[test]
fn counted_work_grows_with_each_iteration_and_ignores_the_thread_count() {
    let (one, two) = (observe(1), observe(2));
    assert_eq!(one.work, two.work);
    assert_eq!(*one.work.last().unwrap(), one.record.work);
    let units: Vec<u64> = one.work.iter().map(WorkCount::units).collect();
    assert!(units.windows(2).all(|w| w[1] > w[0]), "{units:?}");
    let first = one.work[0];
    assert!(first.neighbour_pairs > 0 && first.density_sums > 0 && first.projection_updates > 0);
    // Each iteration's right-hand side and diagonal solve: 3n + p and n reads.
    let n = 9 * 9 * 9;
    let per_iteration = one.work[1].global_reads - first.global_reads;
    assert!(per_iteration > 4 * n as u64, "{per_iteration}");
    assert_eq!(per_iteration, first.global_reads);
}

#[test]
fn the_local_steps_counts_add_up_to_its_reads() {
    // One update per constraint: every constraint's density is summed once over its row,
    // and each active one moves its fluid neighbours once (no boundary here).
    let seen = observe_with(1, 1);
    let first = seen.work[0];
    let n = 9 * 9 * 9;
    assert_eq!(first.density_sums, n);
    assert_eq!(first.density_terms, first.neighbour_pairs);
    assert!(
        first.projection_updates > 0 && first.projection_updates <= n,
        "{first:?}"
    );
    assert_eq!(first.update_terms, first.moves_written);
    assert_eq!(
        first.local_reads,
        first.density_terms + 2 * first.update_terms
    );
    // The search tested each fluid pair at least once from one side.
    assert!(2 * first.pairs_tested >= first.neighbour_pairs, "{first:?}");
    // With ten updates, the re-sums add terms and the moves stay one per neighbour.
    let ten = observe(1).work[0];
    assert!(ten.density_terms > ten.neighbour_pairs, "{ten:?}");
    assert!(ten.update_terms > ten.moves_written, "{ten:?}");
}
