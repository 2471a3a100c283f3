//! The backends on real systems: agreement on one assembled system (and with a dense
//! reference), Chebyshev on a linear model problem, inner-iteration counts, and whole runs of
//! every solver in both formulations.

use std::path::Path;

use pf_core::system::SystemBuffers;
use pf_core::{Accelerator, Formulation, GlobalSystem, Stepper, Vec3};
use pf_scenes::{Scene, World};
use pf_solvers::chebyshev::{Chebyshev, ChebyshevParams, Schedule};
use pf_solvers::from_spec;

fn scene(name: &str, formulation: &str) -> Scene {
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

/// A simulation advanced by `steps` steps with `spec`.
fn advanced(scene: &Scene, spec: &str, steps: usize) -> Stepper {
    let mut sim = World::build(scene).unwrap().into_stepper();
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

fn system_of(sim: &Stepper) -> GlobalSystem<'_> {
    let s = sim.scheme();
    let h = 0.002;
    GlobalSystem::new(
        s.formulation,
        h * h * s.stiffness,
        s.particle_mass(),
        sim.neighbours(),
        &sim.boundary().psi,
        SystemBuffers::default(),
    )
}

fn solve(spec: &str, system: &GlobalSystem, b: &[Vec3]) -> (Vec<Vec3>, usize) {
    let mut solver = from_spec(spec).unwrap();
    solver.backend.prepare(system).unwrap();
    let mut x = vec![Vec3::zeros(); b.len()];
    let stats = solver.backend.solve(system, b, &mut x).unwrap();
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
    let b = rhs(system.dim());
    let (reference, _) = solve("ldlt", &system, &b);
    for spec in [
        "cg:tol=1e-13",
        "cg:precond=jacobi,tol=1e-13",
        "jacobi:tol=1e-13,max_iterations=20000",
    ] {
        let (x, iterations) = solve(spec, &system, &b);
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
        let (x, _) = solve(spec, &system, &b);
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
        let (x, _) = solve(spec, &system, &b);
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

fn iterations_to(tol: f64, accelerator: Option<&mut Chebyshev>) -> usize {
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
        a.begin_step();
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
        });
        let accelerated = iterations_to(1e-8, Some(&mut chebyshev));
        assert!(
            3 * accelerated <= jacobi,
            "{schedule:?}: {accelerated} vs Jacobi {jacobi} (rho {rho})"
        );
    }
}

#[test]
fn one_iteration_solvers_do_exactly_one_inner_iteration() {
    for formulation in ["selection", "centered"] {
        let sc = scene("dam_break_small.json", formulation);
        for spec in ["cg-1", "jacobi-1", "chebyshev"] {
            let mut sim = World::build(&sc).unwrap().into_stepper();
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
];

/// Solvers whose global step is exact (or solved to a tight tolerance): they run the same
/// outer iteration as `ldlt` and differ from it only by the inner tolerance.
fn exact_global_step(spec: &str) -> bool {
    !matches!(spec, "cg-1" | "jacobi-1" | "chebyshev")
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
        let start = World::build(&sc).unwrap().fluid.x;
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
            let mut sim = World::build(&sc).unwrap().into_stepper();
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
    let x0 = world.fluid.x[0];
    let velocities = rhs(world.fluid.len());
    for (x, dv) in world.fluid.x.iter_mut().zip(&velocities) {
        *x = x0 + (*x - x0) * 0.85 + dv * 0.004;
    }
    for (v, dv) in world.fluid.v.iter_mut().zip(&velocities) {
        *v += dv * 0.4;
    }
    let mass = world.scheme.particle_mass();
    let expected: Vec3 = world.fluid.v.iter().map(|v| v * mass).sum();
    for spec in ["ldlt", "cg:tol=1e-13"] {
        let mut sim = world.clone().into_stepper();
        let mut solver = from_spec(spec).unwrap();
        for _ in 0..5 {
            let r = sim.step(&mut solver).unwrap();
            let momentum: Vec3 = sim.fluid().v.iter().map(|v| v * mass).sum();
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
    let mut sim = World::build(&scene).unwrap().into_stepper();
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
