//! Physics of the time step, on scenes built in code: free fall, coincident particles,
//! momentum, thread-count determinism, and hand-built schemes refused with errors.

use pf_core::{
    Aabb, DiagonalSolve, Fluid, Formulation, LocalProjection, Relaxation, Scheme, SetupError,
    Solver, StepStatus, Stepper, StopMeasure, StopRule, TimeStepControl, Vec3, Walls,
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
        walls: Walls::Collide,
        max_correction: None,
        max_speed_gain: None,
        particle_volume: None,
    }
}

const STOP: StopRule = StopRule {
    tau: 1e-3,
    max_iterations: 100,
    measure: StopMeasure::Increment,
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
    Fluid::new(x, v).unwrap()
}

/// Moves every particle by up to `dx` and changes its velocity by up to `dv` per axis, with a
/// fixed pseudo-random sequence, to break the lattice's symmetry.
fn jitter(fluid: &Fluid, dx: f64, dv: f64) -> Fluid {
    let mut rng = pf_core::random::Sequence::new(0x2545_f491_4f6c_dd1d);
    let (mut x, mut v) = (fluid.positions().to_vec(), fluid.velocities().to_vec());
    for (x, v) in x.iter_mut().zip(v.iter_mut()) {
        *x += rng.signed_vec() * dx;
        *v += rng.signed_vec() * dv;
    }
    Fluid::new(x, v).unwrap()
}

fn free_fall(gravity: f64) -> (f64, f64) {
    let fluid = Fluid::new(vec![Vec3::new(0.3, 1.0, -0.2)], vec![Vec3::zeros()]).unwrap();
    let mut sim = Stepper::new(
        scheme(gravity, Relaxation::NeighborCount, STOP),
        fluid,
        vec![],
    )
    .unwrap();
    let mut solver = diagonal();
    for _ in 0..50 {
        let r = sim.step(&mut solver).unwrap();
        assert_eq!(r.status, StepStatus::Converged);
    }
    (sim.fluid().velocities()[0].y, sim.fluid().positions()[0].y)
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
    let pair = Fluid::new(vec![p, p], vec![Vec3::zeros(); 2]).unwrap();
    let mut x = block(5, 0.04, Vec3::zeros()).positions().to_vec();
    x.push(x[62]);
    let inside = Fluid::new(x, vec![Vec3::zeros(); 126]).unwrap();
    for fluid in [pair, inside] {
        let mut sim =
            Stepper::new(scheme(9.81, Relaxation::NeighborCount, STOP), fluid, vec![]).unwrap();
        let mut solver = diagonal();
        for _ in 0..5 {
            let r = sim.step(&mut solver).unwrap();
            assert_ne!(r.status, StepStatus::NonFinite);
            assert!(r.density_error_max.is_finite());
        }
        assert!(
            sim.fluid()
                .positions()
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
    let fluid = jitter(&block(6, 0.042, v0), 0.005, 0.2);
    let tight = StopRule {
        tau: 1e-12,
        max_iterations: 20_000,
        measure: StopMeasure::Increment,
    };
    let s = scheme(0.0, Relaxation::None, tight);
    let mass = s.particle_mass();
    let expected: Vec3 = fluid.velocities().iter().map(|v| v * mass).sum();
    let mut sim = Stepper::new(s, fluid, vec![]).unwrap();
    let mut solver = diagonal();
    for _ in 0..3 {
        let r = sim.step(&mut solver).unwrap();
        let momentum: Vec3 = sim.fluid().velocities().iter().map(|v| v * mass).sum();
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
            )
            .unwrap();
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

#[test]
fn hand_built_schemes_out_of_range_are_errors_not_panics() {
    let fluid = || block(3, 0.05, Vec3::zeros());
    let base = scheme(9.81, Relaxation::NeighborCount, STOP);
    let mut zero_stiffness = base.clone();
    zero_stiffness.stiffness = 0.0;
    let mut nan_radius = base.clone();
    nan_radius.particle_radius = f64::NAN;
    let mut huge_radius = base.clone();
    huge_radius.particle_radius = 1e308;
    let mut bad_bound = base.clone();
    bad_bound.max_correction = Some(0.0);
    let mut bad_gain = base.clone();
    bad_gain.max_speed_gain = Some(-1.0);
    let mut no_passes = base.clone();
    no_passes.stop.max_iterations = 0;
    let mut inverted_cfl = base.clone();
    inverted_cfl.time_step = TimeStepControl::Cfl {
        cfl: 0.5,
        min: 0.01,
        max: 0.001,
    };
    let cases = [
        (zero_stiffness, "stiffness"),
        (nan_radius, "particle_radius"),
        (huge_radius, "particle_radius"),
        (bad_bound, "max_correction"),
        (bad_gain, "max_speed_gain"),
        (no_passes, "stop.max_iterations"),
        (inverted_cfl, "time_step.min"),
    ];
    for (bad, field) in cases {
        match Stepper::new(bad.clone(), fluid(), vec![]) {
            Err(SetupError::Scheme { field: f, .. }) => assert_eq!(f, field),
            Err(e) => panic!("{field}: wrong error {e}"),
            Ok(_) => panic!("{field}: accepted"),
        }
        // The centered formulation, where zero stiffness once meant a faer panic, too.
        let centered = Scheme {
            formulation: Formulation::Centered,
            ..bad
        };
        assert!(Stepper::new(centered, fluid(), vec![]).is_err(), "{field}");
    }
    let mut sim = Stepper::new(base, fluid(), vec![]).unwrap();
    assert!(sim.set_stop(StopRule::fixed_passes(0)).is_err());
    assert!(sim.set_stop(StopRule::fixed_passes(3)).is_ok());
}

#[test]
fn bad_particle_states_and_huge_domains_are_errors() {
    let s = scheme(9.81, Relaxation::NeighborCount, STOP);
    assert!(matches!(
        Fluid::new(vec![Vec3::zeros(); 2], vec![Vec3::zeros()]),
        Err(SetupError::FluidLengths { .. })
    ));
    let nan = Fluid::new(vec![Vec3::repeat(f64::NAN)], vec![Vec3::zeros()]).unwrap();
    assert!(matches!(
        Stepper::new(s.clone(), nan, vec![]),
        Err(SetupError::NonFinite { index: 0, .. })
    ));
    // Two particles 1e300 m apart: the grid would need more cells than exist.
    let far = Fluid::new(
        vec![Vec3::zeros(), Vec3::repeat(1e300)],
        vec![Vec3::zeros(); 2],
    )
    .unwrap();
    let err = Stepper::new(s.clone(), far, vec![]).err().expect("refused");
    assert!(matches!(err, SetupError::GridTooLarge { .. }), "{err}");
    let mut boxed = s;
    boxed.container = Some(Aabb::new(Vec3::zeros(), Vec3::repeat(1e6)));
    let err = Stepper::new(boxed, block(2, 0.05, Vec3::zeros()), vec![])
        .err()
        .expect("refused");
    assert!(err.to_string().contains("more than the limit"), "{err}");
}

/// A block fired at 30 m/s at a wall with no boundary particles at all: the walls alone
/// (docs/design.md §2.9) keep every particle inside in every step; with `Walls::Pass` the
/// same block leaves, so the check can fail.
#[test]
fn walls_hold_a_block_fired_at_them_without_boundary_particles() {
    let run = |walls: Walls| {
        let mut s = scheme(9.81, Relaxation::NeighborCount, STOP);
        s.container = Some(Aabb::new(
            Vec3::new(-0.1, -0.1, -0.1),
            Vec3::new(1.0, 0.6, 0.4),
        ));
        s.walls = walls;
        let fluid = block(4, 0.05, Vec3::new(30.0, 8.0, 0.0));
        let mut sim = Stepper::new(s, fluid, vec![]).unwrap();
        let mut solver = diagonal();
        let (mut escaped, mut contacts) = (0, 0);
        for _ in 0..60 {
            let r = sim.step(&mut solver).unwrap();
            escaped = escaped.max(r.escaped);
            contacts += r.wall_contacts;
        }
        (escaped, contacts, sim.fluid().positions().to_vec())
    };
    let (escaped, contacts, x) = run(Walls::Collide);
    assert_eq!(escaped, 0);
    assert!(contacts > 0, "the block reached the walls");
    let inside = Aabb::new(Vec3::new(-0.1, -0.1, -0.1), Vec3::new(1.0, 0.6, 0.4));
    assert!(x.iter().all(|p| inside.contains(p)));
    let (escaped, contacts, _) = run(Walls::Pass);
    assert!(escaped > 0, "without the walls the block leaves");
    assert_eq!(contacts, 0);
}

/// Without a container, a block flying away from another one leaves the first grid; the
/// grid grows so that it still holds every particle (none clamped into its border cells),
/// the flying lattice keeps its neighbourhoods, and the resting block is left as it is.
#[test]
fn the_neighbour_grid_grows_with_fluid_that_flies_away() {
    let s = scheme(0.0, Relaxation::NeighborCount, STOP);
    let rest = block(4, 0.06, Vec3::zeros());
    let flying = block(4, 0.06, Vec3::new(20.0, 10.0, -5.0));
    let shift = Vec3::new(0.3, 0.0, 0.0);
    let x: Vec<Vec3> = rest
        .positions()
        .iter()
        .copied()
        .chain(flying.positions().iter().map(|p| p + shift))
        .collect();
    let v: Vec<Vec3> = rest
        .velocities()
        .iter()
        .chain(flying.velocities())
        .copied()
        .collect();
    let mut sim = Stepper::new(s, Fluid::new(x, v).unwrap(), vec![]).unwrap();
    let first = *sim.grid_domain();
    let mut solver = diagonal();
    let pairs = sim
        .step(&mut solver)
        .map(|_| sim.neighbours().fluid().edges())
        .unwrap();
    for _ in 0..60 {
        sim.step(&mut solver).unwrap();
    }
    let x = sim.fluid().positions_by_id();
    assert!(
        !x.iter().all(|p| first.contains(p)),
        "the block left the first grid"
    );
    assert!(
        x.iter().all(|p| sim.grid_domain().contains(p)),
        "the grid did not grow"
    );
    assert!(pairs > 0 && sim.neighbours().fluid().edges() > 0);
    let centroid = |ids: std::ops::Range<usize>| {
        let n = ids.len() as f64;
        ids.map(|i| x[i]).sum::<Vec3>() / n
    };
    let start_flying = flying.positions().iter().sum::<Vec3>() / 64.0 + shift;
    let moved = centroid(64..128) - start_flying;
    assert!(close(moved.x, 20.0 * 61.0 * 0.002, 1e-6), "{moved:?}");
    let rest_moved = centroid(0..64) - rest.positions().iter().sum::<Vec3>() / 64.0;
    assert!(rest_moved.norm() < 1e-9, "{rest_moved:?}");
}

/// The bits of every coordinate of `values`.
fn bits(values: &[Vec3]) -> Vec<u64> {
    values
        .iter()
        .flat_map(|p| p.iter().map(|c| c.to_bits()))
        .collect()
}

/// A stepper resumed from another's start state takes the same steps to the bit, after the
/// grid has grown (a block flies away from one resting on a floor of boundary particles) and
/// with the fluid in a sorted memory order; a state whose parts do not fit is refused.
#[test]
fn a_resumed_stepper_takes_the_same_steps_bit_for_bit() {
    let s = scheme(9.81, Relaxation::NeighborCount, STOP);
    let floor: Vec<Vec3> = (0..144)
        .map(|k| {
            Vec3::new(
                (k % 12) as f64 * 0.05 - 0.1,
                -0.05,
                (k / 12) as f64 * 0.05 - 0.1,
            )
        })
        .collect();
    let rest = block(4, 0.05, Vec3::zeros());
    let flying = block(3, 0.05, Vec3::new(15.0, 8.0, 0.0));
    let x: Vec<Vec3> = rest
        .positions()
        .iter()
        .copied()
        .chain(
            flying
                .positions()
                .iter()
                .map(|p| p + Vec3::new(0.3, 0.1, 0.0)),
        )
        .collect();
    let v: Vec<Vec3> = rest
        .velocities()
        .iter()
        .chain(flying.velocities())
        .copied()
        .collect();
    let fluid = jitter(&Fluid::new(x, v).unwrap(), 0.002, 0.01);
    let mut original = Stepper::new(s.clone(), fluid, floor).unwrap();
    let first = *original.grid_domain();
    for _ in 0..30 {
        original.step(&mut diagonal()).unwrap();
    }
    let saved = original.start_state();
    assert_ne!(
        saved.domain, first,
        "the grid grew before the state was saved"
    );
    assert_ne!(
        saved.fluid.ids(),
        (0..91).collect::<Vec<u32>>(),
        "memory order is sorted"
    );
    let mut resumed = Stepper::resume(s.clone(), saved.clone()).unwrap();
    for _ in 0..5 {
        let a = original.step(&mut diagonal()).unwrap();
        let b = resumed.step(&mut diagonal()).unwrap();
        assert_eq!(a.outer_iterations, b.outer_iterations);
        assert_eq!(a.density_error_max.to_bits(), b.density_error_max.to_bits());
        assert_eq!(
            bits(original.fluid().positions()),
            bits(resumed.fluid().positions())
        );
        assert_eq!(
            bits(original.fluid().velocities()),
            bits(resumed.fluid().velocities())
        );
        assert_eq!(original.fluid().ids(), resumed.fluid().ids());
        assert_eq!(original.time().to_bits(), resumed.time().to_bits());
    }
    let mut shuffled = saved.clone();
    shuffled.boundary = pf_core::Boundary::new(
        saved.boundary.positions().iter().rev().copied().collect(),
        saved.boundary.psi().iter().rev().copied().collect(),
    )
    .unwrap();
    assert!(matches!(
        Stepper::resume(s.clone(), shuffled),
        Err(SetupError::State { .. })
    ));
    let repeated = vec![0; 91];
    let x = saved.fluid.positions().to_vec();
    let v = saved.fluid.velocities().to_vec();
    assert!(matches!(
        Fluid::with_ids(x, v, repeated),
        Err(SetupError::State { .. })
    ));
    let psi = vec![1.0; 3];
    assert!(matches!(
        pf_core::Boundary::new(vec![Vec3::zeros(); 2], psi),
        Err(SetupError::State { .. })
    ));
}
