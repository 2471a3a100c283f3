//! The backends on real systems: agreement on one assembled system (and with a dense
//! reference), Chebyshev on a linear model problem, inner-iteration counts, whole runs of
//! every solver in both formulations, and a backend registered from outside the crate.

use pf_core::{
    Accelerator, Fluid, Formulation, GlobalSolver, GlobalSystem, InnerStats, PrepareContext,
    PrepareStats, SolveError, Stepper, Vec3,
};
use pf_scenes::{Scene, World};
use pf_solvers::chebyshev::{Chebyshev, ChebyshevParams, Schedule};
use pf_solvers::spec::{Bound, Interval, Part};
use pf_solvers::{BackendEntry, Param, Range, Registry, SpecError, from_spec};

mod common;
use common::{position_bits, prepared, scene, system_of};

/// A simulation advanced by `steps` steps with `spec`.
fn advanced(scene: &Scene, spec: &str, steps: usize) -> Stepper {
    let mut sim = World::build(scene).unwrap().into_stepper().unwrap();
    let mut solver = from_spec(spec).unwrap();
    for _ in 0..steps {
        sim.step(&mut solver).unwrap();
    }
    sim
}

/// Deterministic right-hand sides of the size of the system.
fn rhs(n: usize) -> Vec<Vec3> {
    let mut rng = pf_core::random::Sequence::new(0x9e37_79b9_7f4a_7c15);
    (0..n).map(|_| rng.signed_vec() * 0.5).collect()
}

/// Solves `system` for `b` with `spec`'s backend, prepared with `positions` as both the
/// start and the inertial target.
fn solve(spec: &str, system: &GlobalSystem, positions: &[Vec3], b: &[Vec3]) -> (Vec<Vec3>, usize) {
    let mut solver = prepared(spec, system, positions);
    let mut x = vec![Vec3::zeros(); b.len()];
    let stats = solver.backend_mut().solve(system, b, &mut x).unwrap();
    (x, stats.iterations)
}

fn relative_difference(a: &[Vec3], b: &[Vec3]) -> f64 {
    let diff: f64 = a.iter().zip(b).map(|(a, b)| (a - b).norm_squared()).sum();
    let norm: f64 = b.iter().map(|b| b.norm_squared()).sum();
    (diff / norm).sqrt()
}

#[test]
fn backends_agree_on_one_centered_system() {
    let sim = advanced(
        &scene("dam_break_small.json", "centered"),
        "cg:precond=jacobi",
        12,
    );
    let system = system_of(&sim);
    let at = sim.fluid().positions();
    let b = rhs(system.dim());
    let (reference, _) = solve("ldlt", &system, at, &b);
    for spec in [
        "cg:tol=1e-13",
        "cg:precond=jacobi,tol=1e-13",
        "jacobi:tol=1e-13,max_iterations=20000",
    ] {
        let (x, iterations) = solve(spec, &system, at, &b);
        let d = relative_difference(&x, &reference);
        assert!(
            d < 1e-8,
            "{spec}: relative difference {d:e} after {iterations} iterations"
        );
    }
}

#[test]
fn backends_match_a_dense_solve_on_a_small_centered_system() {
    let sim = advanced(&scene("hydrostatic_column.json", "centered"), "ldlt", 20);
    let system = system_of(&sim);
    let n = system.dim();
    let csc = system.assemble_upper();
    let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
    for c in 0..n {
        for e in csc.col_ptr[c]..csc.col_ptr[c + 1] {
            dense[(csc.row_indices[e], c)] = csc.values[e];
            dense[(c, csc.row_indices[e])] = csc.values[e];
        }
    }
    let cholesky = dense.cholesky().expect("the centered matrix is SPD");
    let b = rhs(n);
    let reference: Vec<Vec3> = {
        let mut cols = nalgebra::DMatrix::<f64>::zeros(n, 3);
        for (j, bj) in b.iter().enumerate() {
            for c in 0..3 {
                cols[(j, c)] = bj[c];
            }
        }
        let x = cholesky.solve(&cols);
        (0..n)
            .map(|j| Vec3::new(x[(j, 0)], x[(j, 1)], x[(j, 2)]))
            .collect()
    };
    for spec in [
        "ldlt",
        "cg:tol=1e-13",
        "cg:precond=jacobi,tol=1e-13",
        "jacobi:tol=1e-13,max_iterations=20000",
    ] {
        let (x, _) = solve(spec, &system, sim.fluid().positions(), &b);
        let d = relative_difference(&x, &reference);
        assert!(
            d < 1e-8,
            "{spec}: relative difference {d:e} from the dense solve"
        );
    }
}

#[test]
fn exact_backends_match_the_diagonal_solve_on_selection() {
    let sim = advanced(&scene("dam_break_small.json", "selection"), "diagonal", 12);
    let system = system_of(&sim);
    assert_eq!(system.formulation(), Formulation::Selection);
    let b = rhs(system.dim());
    let exact: Vec<Vec3> = b
        .iter()
        .zip(system.diagonal())
        .map(|(b, d)| b / *d)
        .collect();
    for spec in [
        "diagonal",
        "ldlt",
        "jacobi",
        "jacobi-1",
        "cg:precond=jacobi",
        "cg-1:precond=jacobi",
        "cg:tol=1e-13",
    ] {
        let (x, _) = solve(spec, &system, sim.fluid().positions(), &b);
        let d = relative_difference(&x, &exact);
        assert!(d < 1e-12, "{spec}: relative difference {d:e}");
    }
}

/// `x <- G x + c` for the Jacobi iteration of the 1D Poisson matrix `tridiag(-1, 2 + sigma, -1)`,
/// whose iteration matrix has spectral radius `2 cos(pi / (n + 1)) / (2 + sigma)`.
fn jacobi_sweep(x: &[Vec3], c: &[Vec3], sigma: f64, out: &mut [Vec3]) {
    let n = x.len();
    for j in 0..n {
        let left = if j > 0 { x[j - 1] } else { Vec3::zeros() };
        let right = if j + 1 < n { x[j + 1] } else { Vec3::zeros() };
        out[j] = (left + right) / (2.0 + sigma) + c[j];
    }
}

fn iterations_to(tol: f64, accelerator: Option<&mut dyn Accelerator>) -> usize {
    let (n, sigma) = (100, 0.05);
    let exact = rhs(n);
    // c = (I - G) x*, so that x* is the fixed point.
    let mut g_exact = vec![Vec3::zeros(); n];
    jacobi_sweep(&exact, &vec![Vec3::zeros(); n], sigma, &mut g_exact);
    let c: Vec<Vec3> = exact.iter().zip(&g_exact).map(|(x, g)| x - g).collect();
    let e0: f64 = exact.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let (mut previous, mut current, mut next) = (
        vec![Vec3::zeros(); n],
        vec![Vec3::zeros(); n],
        vec![Vec3::zeros(); n],
    );
    let mut accelerator = accelerator;
    if let Some(a) = accelerator.as_deref_mut() {
        a.begin_step(0.0);
    }
    for k in 0..100_000 {
        jacobi_sweep(&current, &c, sigma, &mut next);
        if let Some(a) = accelerator.as_deref_mut() {
            a.accelerate(k, &mut next, &current, &previous);
        }
        std::mem::swap(&mut previous, &mut current);
        std::mem::swap(&mut current, &mut next);
        let error: f64 = current
            .iter()
            .zip(&exact)
            .map(|(x, e)| (x - e).norm())
            .fold(0.0, f64::max);
        if error < tol * e0 {
            return k + 1;
        }
    }
    usize::MAX
}

#[test]
fn chebyshev_with_the_true_rho_needs_a_third_of_the_jacobi_iterations() {
    let rho = 2.0 * (std::f64::consts::PI / 101.0).cos() / 2.05;
    let jacobi = iterations_to(1e-8, None);
    for schedule in [Schedule::GolubVarga, Schedule::Wscg] {
        let mut chebyshev = Chebyshev::new(ChebyshevParams {
            rho: pf_solvers::chebyshev::Rho::Fixed(rho),
            delay: 0,
            gamma: 1.0,
            schedule,
            restart: false,
            adaptive: Default::default(),
        });
        let accelerated = iterations_to(1e-8, Some(&mut chebyshev));
        assert!(
            3 * accelerated <= jacobi,
            "{schedule:?}: {accelerated} vs Jacobi {jacobi} (rho {rho})"
        );
    }
}

#[test]
fn anderson_and_adaptive_chebyshev_beat_jacobi_on_the_model_problem_without_its_rho() {
    // The model problem's spectral radius is 0.9751; neither accelerator is told it.
    let jacobi = iterations_to(1e-8, None);
    // Measured (deterministic): Jacobi 644, Anderson m=1 622, m=5 216, m=10 125, adaptive
    // Chebyshev 132 (the true rho's fixed Chebyshev: under 215, the test above).
    for (spec, factor) in [
        ("jacobi-1+anderson:m=1", 1),
        ("jacobi-1+anderson:m=5", 2),
        ("jacobi-1+anderson:m=10", 4),
        ("jacobi-1+chebyshev:rho=adaptive", 4),
    ] {
        let mut solver = from_spec(spec).unwrap();
        let accelerated = iterations_to(1e-8, solver.accelerator_mut());
        assert!(
            factor * accelerated <= jacobi,
            "{spec}: {accelerated} iterations against Jacobi's {jacobi}"
        );
    }
}

#[test]
fn one_iteration_solvers_do_exactly_one_inner_iteration() {
    for formulation in ["selection", "centered"] {
        let sc = scene("dam_break_small.json", formulation);
        for spec in ["cg-1", "jacobi-1", "chebyshev"] {
            let mut sim = World::build(&sc).unwrap().into_stepper().unwrap();
            let mut solver = from_spec(spec).unwrap();
            for _ in 0..15 {
                let r = sim.step(&mut solver).unwrap();
                assert_eq!(
                    r.inner_iterations, r.outer_iterations,
                    "{spec} ({formulation}): {r:?}"
                );
            }
        }
    }
}

const EVERY_SOLVER: &[&str] = &[
    "diagonal",
    "cg",
    "cg:precond=jacobi",
    "cg-1",
    "jacobi",
    "jacobi-1",
    "ldlt",
    "chebyshev",
    "ldlt+chebyshev",
    "chebyshev:rho=adaptive",
    "jacobi-1+anderson",
];

/// Solvers whose global step is exact (or solved to a tight tolerance): they run the same
/// outer iteration as `ldlt` and differ from it only by the inner tolerance.
fn exact_global_step(spec: &str) -> bool {
    !matches!(
        spec,
        "cg-1" | "jacobi-1" | "chebyshev" | "chebyshev:rho=adaptive" | "jacobi-1+anderson"
    )
}

/// Every solver, both formulations, 30 steps of dam_break_small from the same start with the
/// same tau. Bounds, in particle spacings d: solvers with an exact global step stay within
/// 1e-4 d of the `ldlt` run (their outer iterations are the same up to the inner tolerance);
/// one-inner-iteration solvers meet the common displacement rule while their global solve is
/// unfinished, so their states drift from the `ldlt` run: we require the mean deviation to
/// stay under 0.05 d and under a quarter of the mean distance the fluid moved, and the worst
/// particle under one spacing (a wrong operator gives deviations of the order of the motion).
#[test]
fn every_solver_runs_dam_break_small_close_to_ldlt() {
    for formulation in ["selection", "centered"] {
        let sc = scene("dam_break_small.json", formulation);
        let start = World::build(&sc).unwrap().fluid.positions().to_vec();
        let reference = advanced(&sc, "ldlt", 30).fluid().positions_by_id();
        let d = 2.0 * sc.particle_radius;
        let motion = reference
            .iter()
            .zip(&start)
            .map(|(a, b)| (a - b).norm() / d)
            .sum::<f64>()
            / start.len() as f64;
        for &spec in EVERY_SOLVER {
            if spec == "diagonal" && formulation == "centered" {
                continue;
            }
            let mut sim = World::build(&sc).unwrap().into_stepper().unwrap();
            let mut solver = from_spec(spec).unwrap();
            for _ in 0..30 {
                let r = sim.step(&mut solver).unwrap();
                assert!(!r.non_finite(), "{spec} ({formulation}) step {}", r.step);
                assert!(r.density_error_mean < 0.01, "{spec} ({formulation}): {r:?}");
                assert_eq!(r.escaped, 0, "{spec} ({formulation}): {r:?}");
            }
            let x = sim.fluid().positions_by_id();
            let dev: Vec<f64> = x
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).norm() / d)
                .collect();
            let max = dev.iter().cloned().fold(0.0, f64::max);
            let mean = dev.iter().sum::<f64>() / dev.len() as f64;
            let context = format!(
                "{spec} ({formulation}): deviation max {max:.2e} d, mean {mean:.2e} d, motion {motion:.2e} d"
            );
            if exact_global_step(spec) {
                assert!(max < 1e-4, "{context}");
            } else {
                assert!(
                    mean < 0.05 && mean < 0.25 * motion && max < 1.0,
                    "{context}"
                );
            }
        }
    }
}

#[test]
fn centered_formulation_keeps_momentum_at_any_tau() {
    // A compressed jittered block, no gravity, no boundary, SPlisHSPlasH's relaxation and the
    // default tau: the centered system's rows sum to the mass term, so every exact global
    // solve conserves momentum, converged or not.
    let text = r#"{
      "name": "block", "particle_radius": 0.025, "gravity": [0, 0, 0],
      "fluid_blocks": [ { "min": [0, 0, 0], "max": [0.35, 0.35, 0.35], "velocity": [0.3, -0.2, 0.1] } ],
      "time_step": { "fixed": 0.002 }, "formulation": "centered"
    }"#;
    let scene = pf_scenes::parse(text, "block").unwrap();
    let mut world = World::build(&scene).unwrap();
    // Compress to 0.85 of the lattice spacing and jitter, so constraints are active.
    let x0 = world.fluid.positions()[0];
    let velocities = rhs(world.fluid.len());
    let (mut x, mut v) = (
        world.fluid.positions().to_vec(),
        world.fluid.velocities().to_vec(),
    );
    for (x, dv) in x.iter_mut().zip(&velocities) {
        *x = x0 + (*x - x0) * 0.85 + dv * 0.004;
    }
    for (v, dv) in v.iter_mut().zip(&velocities) {
        *v += dv * 0.4;
    }
    world.fluid = Fluid::new(x, v).unwrap();
    let mass = world.scheme.particle_mass();
    let expected: Vec3 = world.fluid.velocities().iter().map(|v| v * mass).sum();
    for spec in ["ldlt", "cg:tol=1e-13"] {
        let mut sim = world.clone().into_stepper().unwrap();
        let mut solver = from_spec(spec).unwrap();
        for _ in 0..5 {
            let r = sim.step(&mut solver).unwrap();
            let momentum: Vec3 = sim.fluid().velocities().iter().map(|v| v * mass).sum();
            let error = (momentum - expected).norm() / expected.norm();
            if r.step == 1 {
                assert!(
                    r.outer_iterations > 2,
                    "the block should start compressed: {r:?}"
                );
            }
            assert!(
                error < 1e-10,
                "{spec} step {}: relative momentum error {error:e} ({r:?})",
                r.step
            );
        }
    }
}

#[test]
fn online_rho_is_estimated_and_logged_in_every_accelerated_step() {
    let scene = scene("dam_break_small.json", "selection");
    let mut sim = World::build(&scene).unwrap().into_stepper().unwrap();
    let mut solver = from_spec("chebyshev:rho=auto").unwrap();
    let rhos: Vec<f64> = (0..40)
        .map(|_| sim.step(&mut solver).unwrap().rho.unwrap())
        .collect();
    assert!(rhos.iter().all(|&r| r > 0.0 && r <= 0.99), "{rhos:?}");
    let first = pf_solvers::chebyshev::AUTO_INITIAL;
    assert!(
        rhos.iter().any(|&r| r != first),
        "no step made an estimate: {rhos:?}"
    );
    assert!(from_spec("chebyshev:rho=auto,S=0").is_err());
    // A fixed rho is logged as it is; no accelerator, no rho.
    let mut fixed = from_spec("chebyshev:rho=0.8").unwrap();
    assert_eq!(sim.step(&mut fixed).unwrap().rho, Some(0.8));
    let mut plain = from_spec("jacobi-1").unwrap();
    assert_eq!(sim.step(&mut plain).unwrap().rho, None);
}

/// A backend defined outside pf-solvers: damped Jacobi sweeps `x += omega D^-1 (b - A x)`,
/// a fixed number of them, which also checks what its preparation is given.
struct DampedJacobi {
    omega: f64,
    sweeps: usize,
    r: Vec<Vec3>,
}

impl GlobalSolver for DampedJacobi {
    fn prepare(&mut self, context: &PrepareContext<'_>) -> Result<PrepareStats, SolveError> {
        let n = context.dim();
        assert_eq!(context.start_positions().len(), n);
        assert_eq!(context.inertial_target().len(), n);
        assert_eq!(context.neighbours().len(), n);
        assert!(context.weight() > 0.0 && context.mass() > 0.0);
        self.r.resize(n, Vec3::zeros());
        Ok(PrepareStats::default())
    }

    fn solve(
        &mut self,
        system: &GlobalSystem,
        b: &[Vec3],
        x: &mut [Vec3],
    ) -> Result<InnerStats, SolveError> {
        for _ in 0..self.sweeps {
            system.residual(b, x, &mut self.r);
            for ((x, r), d) in x.iter_mut().zip(&self.r).zip(system.diagonal()) {
                *x += r * (self.omega / d);
            }
        }
        Ok(InnerStats {
            iterations: self.sweeps,
            residual: f64::NAN,
            reads: self.sweeps as u64 * (system.apply_reads() + 3 * x.len() as u64),
        })
    }
}

fn damped_jacobi(part: &Part) -> Result<Box<dyn GlobalSolver>, SpecError> {
    Ok(Box::new(DampedJacobi {
        omega: part.number("omega")?,
        sweeps: part.count("sweeps")?,
        r: Vec::new(),
    }))
}

const DAMPED_JACOBI: BackendEntry = BackendEntry::new(
    "damped-jacobi",
    "damped Jacobi sweeps x += omega D^-1 (b - Ax), a fixed number per outer iteration",
    &[
        Param::new(
            "omega",
            "0.8",
            "damping factor",
            Range::Number(Interval {
                min: Bound::Open(0.0),
                max: Bound::Closed(1.0),
            }),
        ),
        Param::new(
            "sweeps",
            "1",
            "sweeps per global solve",
            Range::Count { min: 1 },
        ),
    ],
    damped_jacobi,
);

fn registry_with_damped_jacobi() -> Registry {
    let mut registry = Registry::builtin();
    registry.register_backend(DAMPED_JACOBI).unwrap();
    registry
}

#[test]
fn a_backend_registered_from_outside_resolves_builds_and_solves() {
    let registry = registry_with_damped_jacobi();
    let resolved = registry.resolve("damped-jacobi:omega=1").unwrap();
    assert_eq!(resolved.backend.entry.name, "damped-jacobi");
    assert_eq!(resolved.backend.values["sweeps"], "1");
    assert!(
        registry
            .backends()
            .iter()
            .any(|b| b.entry.name == "damped-jacobi")
    );
    // On the diagonal selection system one undamped sweep from zero is the exact solve.
    let sim = advanced(&scene("dam_break_small.json", "selection"), "diagonal", 5);
    let system = system_of(&sim);
    let b = rhs(system.dim());
    let mut solver = registry.build("damped-jacobi:omega=1").unwrap();
    let at = sim.fluid().positions();
    solver
        .backend_mut()
        .prepare(&PrepareContext::new(&system, at, at))
        .unwrap();
    let mut x = vec![Vec3::zeros(); b.len()];
    solver.backend_mut().solve(&system, &b, &mut x).unwrap();
    let (exact, _) = solve("diagonal", &system, at, &b);
    assert!(relative_difference(&x, &exact) < 1e-14);
    // Whole steps, plain and accelerated, stay finite and inside the box.
    for spec in ["damped-jacobi:sweeps=2", "damped-jacobi+chebyshev:rho=0.8"] {
        let mut sim = World::build(&scene("dam_break_small.json", "selection"))
            .unwrap()
            .into_stepper()
            .unwrap();
        let mut solver = registry.build(spec).unwrap();
        assert_eq!(solver.spec(), spec);
        for _ in 0..5 {
            let r = sim.step(&mut solver).unwrap();
            assert!(!r.non_finite() && r.escaped == 0, "{spec}: {r:?}");
        }
    }
    // The built-in registry behind from_spec does not know it.
    assert!(matches!(
        from_spec("damped-jacobi"),
        Err(SpecError::UnknownName { .. })
    ));
}

#[test]
fn a_duplicate_name_is_refused() {
    let mut registry = registry_with_damped_jacobi();
    assert_eq!(
        registry.register_backend(DAMPED_JACOBI),
        Err(SpecError::Duplicate {
            kind: "solver",
            name: "damped-jacobi".into()
        })
    );
    let cg = BackendEntry::new("cg", "another cg", &[], damped_jacobi);
    assert!(matches!(
        registry.register_backend(cg),
        Err(SpecError::Duplicate { .. })
    ));
    let chebyshev = *Registry::builtin().accelerators().first().unwrap();
    assert!(matches!(
        registry.register_accelerator(chebyshev),
        Err(SpecError::Duplicate { .. })
    ));
    // A default outside its own range is refused too.
    const BAD_DEFAULT: BackendEntry = BackendEntry::new(
        "bad",
        "a default out of range",
        &[Param::new("n", "0", "count", Range::Count { min: 1 })],
        damped_jacobi,
    );
    assert!(matches!(
        registry.register_backend(BAD_DEFAULT),
        Err(SpecError::BadEntry { .. })
    ));
}

#[test]
fn a_value_outside_the_declared_range_is_a_bad_value() {
    let registry = registry_with_damped_jacobi();
    for (spec, key, value, range) in [
        (
            "damped-jacobi:omega=1.5",
            "omega",
            "1.5",
            "number in (0, 1]",
        ),
        ("damped-jacobi:omega=0", "omega", "0", "number in (0, 1]"),
        ("damped-jacobi:sweeps=0", "sweeps", "0", "whole number >= 1"),
    ] {
        match registry.build(spec).err() {
            Some(SpecError::BadValue {
                part,
                key: k,
                value: v,
                range: r,
                why,
            }) => {
                assert_eq!(
                    (part.as_str(), k.as_str(), v.as_str(), r.as_str()),
                    ("damped-jacobi", key, value, range),
                    "{spec}: {why}"
                );
            }
            other => panic!("{spec}: {other:?}"),
        }
    }
    assert!(registry.build("damped-jacobi:omega=1").is_ok());
}

/// `chebyshev:rho=adaptive` runs a step it does not accelerate (no rho in its record)
/// exactly as `jacobi-1` does: from the same state, the same bits.
#[test]
fn adaptive_chebyshev_leaves_an_easy_step_as_jacobi_1_computes_it() {
    let sc = scene("dam_break_small.json", "selection");
    let mut plain = World::build(&sc).unwrap().into_stepper().unwrap();
    let mut adaptive = World::build(&sc).unwrap().into_stepper().unwrap();
    let (mut jacobi, mut chebyshev) = (
        from_spec("jacobi-1").unwrap(),
        from_spec("chebyshev:rho=adaptive").unwrap(),
    );
    let mut unaccelerated = 0;
    for _ in 0..20 {
        let a = plain.step(&mut jacobi).unwrap();
        let b = adaptive.step(&mut chebyshev).unwrap();
        if b.rho.is_some() {
            break;
        }
        unaccelerated += 1;
        assert_eq!(a.outer_iterations, b.outer_iterations, "step {}", a.step);
        assert!(
            position_bits(&plain) == position_bits(&adaptive),
            "step {}",
            a.step
        );
    }
    assert!(unaccelerated > 0, "the first step of a dam at rest is easy");
}

/// Every built-in solver (LDLT's factorisation runs in the rayon pool) and the accelerators
/// give the same bits on 1 and 2 threads.
#[test]
fn every_solver_is_thread_count_independent() {
    let sc = scene("dam_break_small.json", "selection");
    let builtin = pf_solvers::builtin::BACKENDS.iter().map(|b| b.entry.name);
    for spec in builtin.chain(["jacobi-1+anderson:m=5", "chebyshev:rho=adaptive"]) {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let mut sim = World::build(&sc).unwrap().into_stepper().unwrap();
                let mut solver = from_spec(spec).unwrap();
                let iterations: Vec<usize> = (0..8)
                    .map(|_| sim.step(&mut solver).unwrap().outer_iterations)
                    .collect();
                (iterations, position_bits(&sim))
            })
        };
        let (one, two) = (run(1), run(2));
        assert_eq!(one.0, two.0, "{spec}");
        assert!(
            one.1 == two.1,
            "{spec}: positions differ between 1 and 2 threads"
        );
    }
}

/// `chebyshev:rho=adaptive` through 200 steps of dam_break_small, where the plain ratio
/// settles above the largest rho (0.998 near step 170; it once panicked there): every step
/// finite, the run complete.
#[test]
fn adaptive_chebyshev_survives_a_settled_ratio_above_its_largest_rho() {
    let sc = scene("dam_break_small.json", "selection");
    let mut sim = World::build(&sc).unwrap().into_stepper().unwrap();
    let mut solver = from_spec("chebyshev:rho=adaptive").unwrap();
    let mut largest = 0.0f64;
    for _ in 0..200 {
        let r = sim.step(&mut solver).unwrap();
        assert!(!r.non_finite(), "step {}", r.step);
        largest = largest.max(r.rho.unwrap_or(0.0));
    }
    assert!(largest <= pf_solvers::adaptive_rho::RHO_MAX, "{largest}");
}

/// An accelerator that leaves every iterate as the backend gave it and counts its calls.
struct Watcher(std::sync::Arc<std::sync::atomic::AtomicUsize>);

impl Accelerator for Watcher {
    fn begin_step(&mut self, _tolerance: f64) {}
    fn accelerate(&mut self, _k: usize, _: &mut [Vec3], _: &[Vec3], _: &[Vec3]) -> bool {
        self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        false
    }
    fn fall_back(&mut self) {}
    fn rho(&self) -> Option<f64> {
        None
    }
}

/// Under either stop measure a do-nothing accelerator changes no bit of a run; under
/// `residual` it is not called in the iteration that meets the rule (the step ends on the
/// plain `G(X(k))`), under `increment` it is called in every iteration.
#[test]
fn the_residual_rule_ends_a_converged_step_on_the_plain_iterate() {
    use pf_scenes::format::StopMeasureSpec;
    use std::sync::atomic::{AtomicUsize, Ordering};
    for measure in [StopMeasureSpec::Increment, StopMeasureSpec::Residual] {
        let mut sc = scene("dam_break_small.json", "selection");
        sc.stop.measure = measure;
        let mut plain = World::build(&sc).unwrap().into_stepper().unwrap();
        let mut watched = World::build(&sc).unwrap().into_stepper().unwrap();
        let calls = std::sync::Arc::new(AtomicUsize::new(0));
        let mut reference = pf_core::Solver::plain("diagonal", Box::new(pf_core::DiagonalSolve));
        let mut solver = pf_core::Solver::new(
            "diagonal+watcher",
            Box::new(pf_core::DiagonalSolve),
            Some(Box::new(Watcher(calls.clone()))),
        );
        let mut converged = 0;
        for _ in 0..10 {
            let a = plain.step(&mut reference).unwrap();
            calls.store(0, Ordering::Relaxed);
            let b = watched.step(&mut solver).unwrap();
            assert_eq!(a.outer_iterations, b.outer_iterations, "{measure:?}");
            assert!(
                position_bits(&plain) == position_bits(&watched),
                "{measure:?}"
            );
            let skipped = b.outer_iterations - calls.load(Ordering::Relaxed);
            let is_converged = b.status == pf_core::metrics::StepStatus::Converged;
            converged += usize::from(is_converged);
            let expected = usize::from(is_converged && measure == StopMeasureSpec::Residual);
            assert_eq!(skipped, expected, "{measure:?} step {}", b.step);
        }
        assert!(converged > 0, "{measure:?}: no step converged");
    }
}

/// The inner stop rule holds in every column: from a start that solves x and y exactly, with
/// a z right-hand side 1e-8 the size of the others, each iterative backend still brings z's
/// own relative residual below tol (one Frobenius norm over the block was met at once).
#[test]
fn the_inner_stop_rule_resolves_a_small_column() {
    let sim = advanced(&scene("dam_break_small.json", "centered"), "ldlt", 6);
    let system = system_of(&sim);
    let at = sim.fluid().positions();
    let mut b = rhs(system.dim());
    b.iter_mut().for_each(|v| v.z *= 1e-8);
    let (exact, _) = solve("ldlt", &system, at, &b);
    let start: Vec<Vec3> = exact.iter().map(|v| Vec3::new(v.x, v.y, 0.0)).collect();
    for spec in [
        "cg:tol=1e-6",
        "cg:precond=jacobi,tol=1e-6",
        "jacobi:tol=1e-6,max_iterations=100000",
    ] {
        let mut solver = prepared(spec, &system, at);
        let mut x = start.clone();
        let stats = solver.backend_mut().solve(&system, &b, &mut x).unwrap();
        let mut r = vec![Vec3::zeros(); b.len()];
        system.residual(&b, &x, &mut r);
        for c in 0..3 {
            let column = |v: &[Vec3]| v.iter().map(|p| p[c] * p[c]).sum::<f64>().sqrt();
            let relative = column(&r) / column(&b);
            assert!(
                relative <= 1.01e-6,
                "{spec}: column {c} relative residual {relative:e} after {} iterations",
                stats.iterations
            );
        }
    }
}

/// CG reports a breakdown instead of carrying on: a non-finite right-hand side gives a
/// non-finite `r.z`, and the solve fails naming the inner iteration and the column.
#[test]
fn cg_reports_a_breakdown() {
    let sim = advanced(&scene("dam_break_small.json", "centered"), "ldlt", 2);
    let system = system_of(&sim);
    let at = sim.fluid().positions();
    let mut b = rhs(system.dim());
    b[7].y = f64::NAN;
    for spec in ["cg", "cg-1", "cg:precond=jacobi"] {
        let mut solver = prepared(spec, &system, at);
        let mut x = vec![Vec3::zeros(); b.len()];
        match solver.backend_mut().solve(&system, &b, &mut x) {
            Err(SolveError::Breakdown {
                iteration, column, ..
            }) => assert_eq!((iteration, column), (0, 1), "{spec}"),
            other => panic!("{spec}: expected a breakdown, got {other:?}"),
        }
    }
}
