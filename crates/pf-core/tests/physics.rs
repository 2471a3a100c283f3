//! Physics of the time step, on scenes built in code: free fall, coincident particles,
//! momentum, and thread-count determinism.

use pf_core::{
    DiagonalSolve, Fluid, Formulation, LocalProjection, Relaxation, Scheme, Solver, StepStatus,
    Stepper, StopRule, TimeStepControl, Vec3,
};

fn scheme(gravity: f64, relaxation: Relaxation, stop: StopRule) -> Scheme {
    Scheme {
        particle_radius: 0.025,
        rest_density: 1000.0,
        gravity: Vec3::new(0.0, -gravity, 0.0),
        stiffness: 50_000.0,
        formulation: Formulation::Selection,
        projection: LocalProjection {
            relaxation,
            tolerance: 1e-14,
            max_iterations: 10,
            epsilon: 1e-6,
        },
        stop,
        time_step: TimeStepControl::Fixed(0.002),
        viscosity: 0.0,
        container: None,
    }
}

const STOP: StopRule = StopRule {
    tau: 1e-3,
    max_iterations: 100,
};

fn diagonal() -> Solver {
    Solver::plain("diagonal", Box::new(DiagonalSolve))
}

/// A cubic lattice of `n^3` particles with the given spacing and velocity.
fn block(n: usize, spacing: f64, velocity: Vec3) -> Fluid {
    let x: Vec<Vec3> = (0..n * n * n)
        .map(|k| Vec3::new((k % n) as f64, (k / n % n) as f64, (k / (n * n)) as f64) * spacing)
        .collect();
    let v = vec![velocity; x.len()];
    Fluid::new(x, v)
}

/// Moves every particle by up to `dx` and changes its velocity by up to `dv` per axis, with a
/// fixed pseudo-random sequence, to break the lattice's symmetry.
fn jitter(fluid: &mut Fluid, dx: f64, dv: f64) {
    let mut rng = pf_core::random::Sequence::new(0x2545_f491_4f6c_dd1d);
    for (x, v) in fluid.x.iter_mut().zip(fluid.v.iter_mut()) {
        *x += rng.signed_vec() * dx;
        *v += rng.signed_vec() * dv;
    }
}

fn free_fall(gravity: f64) -> (f64, f64) {
    let fluid = Fluid::new(vec![Vec3::new(0.3, 1.0, -0.2)], vec![Vec3::zeros()]);
    let mut sim = Stepper::new(
        scheme(gravity, Relaxation::NeighborCount, STOP),
        fluid,
        vec![],
    );
    let mut solver = diagonal();
    for _ in 0..50 {
        let r = sim.step(&mut solver).unwrap();
        assert_eq!(r.status, StepStatus::Converged);
    }
    (sim.fluid().v[0].y, sim.fluid().x[0].y)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn free_fall_matches_implicit_euler() {
    let (g, h, n, y0) = (9.81, 0.002, 50.0, 1.0);
    let v_exact = -g * n * h;
    // Implicit Euler: y_n = y0 - g h^2 n (n + 1) / 2, not y0 - g t^2 / 2.
    let y_exact = y0 - g * h * h * n * (n + 1.0) / 2.0;
    let (v, y) = free_fall(g);
    assert!(close(v, v_exact, 1e-12), "v = {v}, expected {v_exact}");
    assert!(close(y, y_exact, 1e-9), "y = {y}, expected {y_exact}");
    // The same checks reject a doubled gravity.
    let (v2, y2) = free_fall(2.0 * g);
    assert!(!close(v2, v_exact, 1e-12) && !close(y2, y_exact, 1e-9));
}

#[test]
fn coincident_particles_stay_finite() {
    // Alone, and inside a compressed block where their constraint is active.
    let p = Vec3::new(0.1, 0.2, 0.3);
    let pair = Fluid::new(vec![p, p], vec![Vec3::zeros(); 2]);
    let mut inside = block(5, 0.04, Vec3::zeros());
    let centre = inside.x[62];
    inside.x.push(centre);
    inside.v.push(Vec3::zeros());
    inside.id.push(125);
    for fluid in [pair, inside] {
        let mut sim = Stepper::new(scheme(9.81, Relaxation::NeighborCount, STOP), fluid, vec![]);
        let mut solver = diagonal();
        for _ in 0..5 {
            let r = sim.step(&mut solver).unwrap();
            assert_ne!(r.status, StepStatus::NonFinite);
            assert!(r.density_error_max.is_finite());
        }
        assert!(
            sim.fluid()
                .x
                .iter()
                .all(|x| x.iter().all(|c| c.is_finite()))
        );
    }
}

#[test]
fn block_without_gravity_or_boundary_keeps_its_momentum() {
    // A compressed, jittered block (constraints active, no symmetry to lean on) drifting at
    // about v0. With s_j = 1 the projection moves each constraint's particles with zero sum,
    // so momentum is conserved at the outer fixed point; a tight tau brings the iterate there
    // (the error scales with tau: 3.5e-3 at tau = 1e-4, 4e-10 at 1e-10).
    let v0 = Vec3::new(0.3, -0.2, 0.1);
    let mut fluid = block(6, 0.042, v0);
    jitter(&mut fluid, 0.005, 0.2);
    let tight = StopRule {
        tau: 1e-12,
        max_iterations: 20_000,
    };
    let s = scheme(0.0, Relaxation::None, tight);
    let mass = s.particle_mass();
    let expected: Vec3 = fluid.v.iter().map(|v| v * mass).sum();
    let mut sim = Stepper::new(s, fluid, vec![]);
    let mut solver = diagonal();
    for _ in 0..3 {
        let r = sim.step(&mut solver).unwrap();
        let momentum: Vec3 = sim.fluid().v.iter().map(|v| v * mass).sum();
        assert_eq!(r.status, StepStatus::Converged, "{r:?}");
        if r.step == 1 {
            assert!(
                r.outer_iterations > 100,
                "the block should start compressed: {r:?}"
            );
        }
        assert!(
            (momentum - expected).norm() <= 1e-10 * expected.norm(),
            "momentum {momentum:?}, expected {expected:?}"
        );
    }
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = Stepper::new(
                scheme(9.81, Relaxation::NeighborCount, STOP),
                block(14, 0.05, Vec3::new(0.5, 0.0, 0.0)),
                vec![],
            );
            let mut solver = diagonal();
            let records: Vec<_> = (0..8).map(|_| sim.step(&mut solver).unwrap()).collect();
            (sim.fluid().positions_by_id(), records)
        })
    };
    let (x1, r1) = run(1);
    let (x2, r2) = run(2);
    let bits = |x: &[Vec3]| {
        x.iter()
            .flat_map(|p| p.iter().map(|c| c.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&x1), bits(&x2));
    for (a, b) in r1.iter().zip(&r2) {
        assert_eq!(a.outer_iterations, b.outer_iterations);
        assert_eq!(
            a.density_error_mean.to_bits(),
            b.density_error_mean.to_bits()
        );
    }
}
