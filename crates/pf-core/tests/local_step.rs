//! The local step with its proofs of inactivity (docs/design.md §2.7.1) against the same
//! step summing every density: the projections must be bitwise equal.

use pf_core::activity::Activity;
use pf_core::constraint::{ConstraintSet, Projections};
use pf_core::density::{DensitySum, boundary_psi};
use pf_core::neighbours::sorted_neighbours;
use pf_core::random::Sequence;
use pf_core::{Aabb, CubicSpline, LocalProjection, Relaxation, Vec3};

#[test]
fn a_local_step_with_proofs_projects_as_one_that_sums_every_density() {
    let r = 0.025;
    let kernel = CubicSpline::new(4.0 * r);
    let mut rng = Sequence::new(3);
    // A jittered, slightly compressed lattice over a floor of boundary particles.
    let mut fluid: Vec<Vec3> = (0..729)
        .map(|k| {
            let cell = Vec3::new((k % 9) as f64, (k / 9 % 9) as f64 + 1.0, (k / 81) as f64);
            let jitter = Vec3::new(rng.unit(), rng.unit(), rng.unit()).map(|c| c - 0.5);
            (cell + jitter * 0.1) * 1.85 * r
        })
        .collect();
    let mut floor: Vec<Vec3> = (0..625)
        .map(|k| Vec3::new((k % 25) as f64 - 4.0, 0.0, (k / 25) as f64 - 4.0) * r)
        .collect();
    let domain = Aabb::new(Vec3::repeat(-0.3), Vec3::repeat(0.8));
    let (search, nb, _) =
        sorted_neighbours(&domain, kernel.support(), &mut fluid, &mut floor).unwrap();
    let psi = boundary_psi(&search, &floor, 1000.0, &kernel);
    let mass = 1000.0 * (2.0 * r).powi(3);
    let sum = DensitySum {
        kernel: &kernel,
        mass,
        boundary_x: &floor,
        psi: &psi,
    };
    let mut rho: Vec<f64> = (0..fluid.len())
        .map(|i| {
            sum.at(
                &fluid[i],
                nb.fluid().row(i),
                nb.boundary().row(i),
                |_, j| fluid[j],
            )
        })
        .collect();
    rho.sort_by(f64::total_cmp);
    // The rest density at the median, so that about half the constraints are active.
    let set = ConstraintSet {
        mass,
        rest_density: rho[rho.len() / 2],
        kernel: &kernel,
        neighbours: &nb,
        boundary_x: &floor,
        psi: &psi,
    };
    let params = LocalProjection {
        relaxation: Relaxation::NeighborCount,
        tolerance: 1e-14,
        max_iterations: 10,
        epsilon: 1e-6,
    };
    damping_scales_the_first_update(&set, &params, &fluid);
    let mut kept = Activity::default();
    let mut active_counts = Vec::new();
    // Small moves, which the proofs follow, and large ones (a tenth of the spacing), after
    // which the sums decide again and become the new references.
    for pass in 0..8 {
        let (mut with, mut without) = (Projections::default(), Projections::default());
        set.project(&params, &fluid, &mut kept, &mut with);
        set.project(&params, &fluid, &mut Activity::default(), &mut without);
        assert_eq!(with, without);
        active_counts.push((0..fluid.len()).filter(|&i| with.active(i)).count());
        for p in fluid.iter_mut() {
            let size = if pass % 3 == 2 { 5e-3 } else { 1e-5 };
            *p += Vec3::new(rng.unit(), rng.unit(), rng.unit()).map(|c| c - 0.5) * size;
        }
    }
    // Both kinds of constraint are present in every local step.
    assert!(
        active_counts.iter().all(|&a| a > 0 && a < fluid.len()),
        "{active_counts:?}"
    );
}

/// `damped:1` projects as `neighbor_count`, bit for bit, and a single update under
/// `damped:gamma` moves every particle gamma times as far (`s_j = gamma n_j`, §2.7).
fn damping_scales_the_first_update(set: &ConstraintSet, params: &LocalProjection, x: &[Vec3]) {
    let project = |relaxation, max_iterations| {
        let p = LocalProjection {
            relaxation,
            max_iterations,
            ..*params
        };
        let mut out = Projections::default();
        set.project(&p, x, &mut Activity::default(), &mut out);
        out
    };
    let full = project(Relaxation::NeighborCount, params.max_iterations);
    assert_eq!(
        full,
        project(Relaxation::Damped(1.0), params.max_iterations)
    );
    let (one, damped) = (
        project(Relaxation::NeighborCount, 1),
        project(Relaxation::Damped(0.25), 1),
    );
    let mut compared = 0;
    for i in (0..x.len()).filter(|&i| one.active(i)) {
        assert!(damped.active(i));
        let count = set.neighbours.fluid().row(i).len();
        let moves = |p: &Projections| -> Vec<f64> {
            let mut m = vec![p.own_move(i)];
            m.extend_from_slice(p.neighbour_moves(i, count));
            m.iter().flat_map(|v| v.iter().copied()).collect()
        };
        for (a, b) in moves(&one).into_iter().zip(moves(&damped)) {
            assert!(
                (0.25 * a - b).abs() <= 1e-15 * a.abs().max(1e-30),
                "{a} {b}"
            );
            compared += 1;
        }
    }
    assert!(compared > 0);
}
