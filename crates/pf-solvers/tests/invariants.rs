//! Physical invariants of whole small runs (issue 16.3): a sloshing fluid in a closed box
//! never gains energy from one step to the next (the implicit step is dissipative), the
//! point-symmetric double dam break keeps its centre of mass on the box's vertical axis, and
//! a resting column settles to the height its mass convention implies.

use pf_core::{Solver, Stepper, Vec3};
use pf_scenes::World;
use pf_solvers::from_spec;

mod common;
use common::scene;

/// Kinetic plus potential energy of the fluid, `sum_j m (|v_j|^2 / 2 + g y_j)` (J).
fn energy(sim: &Stepper) -> f64 {
    let m = sim.scheme().particle_mass();
    let g = 9.81;
    let f = sim.fluid();
    f.positions()
        .iter()
        .zip(f.velocities())
        .map(|(x, v)| m * (0.5 * v.norm_squared() + g * x.y))
        .sum()
}

/// A block of water released against one wall of a closed 0.6 x 0.4 x 0.2 m box, r = 2 cm,
/// fixed 2 ms steps.
fn sloshing() -> pf_scenes::Scene {
    let text = r#"{
        "name": "sloshing", "particle_radius": 0.02,
        "container": { "min": [0, 0, 0], "max": [0.6, 0.4, 0.2] },
        "fluid_blocks": [ { "min": [0, 0, 0], "max": [0.3, 0.28, 0.2] } ],
        "time_step": { "fixed": 0.002 }, "steps": 250
    }"#;
    pf_scenes::parse(text, "sloshing").unwrap()
}

/// Over 0.5 s of sloshing, for the default solver and every Table 1 solver but `cg-1`, no
/// step after the first gains energy beyond round-off (1e-8 of the start's): the implicit
/// step with its projections only dissipates. `cg-1` (one CG iteration per global solve)
/// does not solve the global step, so its local/global pass is no descent and steps may
/// gain energy (measured: 43 of 249 steps, at most 5.6e-4 of the start's); it is held only
/// to losing energy over the run. The first step may gain some: the start lattice's wall
/// layer is over-dense by the boundary's share of its density (2.4), and its projection
/// pushes it off the walls (6.3e-2 J of 11.8 J here). The run loses about a fifth of its
/// energy (measured 18.5% to 19.3%), printed per solver.
#[test]
fn sloshing_never_gains_energy_after_the_first_step() {
    let sc = sloshing();
    for spec in [
        "diagonal",
        "cg-1",
        "cg",
        "ldlt",
        "jacobi-1",
        "jacobi",
        "chebyshev",
    ] {
        let stepwise = spec != "cg-1";
        let mut sim = World::build(&sc).unwrap().into_stepper().unwrap();
        let mut solver: Solver = from_spec(spec).unwrap();
        let start = energy(&sim);
        sim.step(&mut solver).unwrap();
        let mut before = energy(&sim);
        for _ in 1..250 {
            sim.step(&mut solver).unwrap();
            let now = energy(&sim);
            assert!(
                !stepwise || now - before <= 1e-8 * start,
                "{spec}: step {} gained {:.3e} J",
                sim.steps(),
                now - before
            );
            before = now;
        }
        assert!(
            before < 0.95 * start,
            "{spec}: {before} J of {start} J: no dissipation"
        );
        eprintln!(
            "{spec}: energy {start:.4} J -> {before:.4} J over 0.5 s ({:.1}% lost)",
            100.0 * (start - before) / start
        );
    }
}

/// The fluid's centre of mass.
fn centre_of_mass(sim: &Stepper) -> Vec3 {
    let x = sim.fluid().positions();
    x.iter().sum::<Vec3>() / x.len() as f64
}

/// The double dam break is mirror-symmetric in x and in z about the box's centre, so its
/// centre of mass stays on the box's vertical axis (x = z = 0) while the two waves run
/// into each other and splash, over 0.5 s: to a hundredth of a spacing (measured 1.5e-3 d;
/// only the order of floating-point sums breaks the symmetry).
#[test]
fn the_double_dam_break_keeps_its_centre_of_mass_on_the_axis() {
    let sc = scene("double_dam_break_small.json", "selection");
    let d = 2.0 * sc.particle_radius;
    let mut sim = World::build(&sc).unwrap().into_stepper().unwrap();
    let mut solver = from_spec("chebyshev").unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..250 {
        sim.step(&mut solver).unwrap();
        let c = centre_of_mass(&sim);
        worst = worst.max(c.x.abs()).max(c.z.abs());
    }
    assert!(
        worst < 0.01 * d,
        "the centre of mass left the axis by {:.3e} d",
        worst / d
    );
}

/// `sum_n W(|n| a d)` over the cubic lattice of spacing `a d`, times `d^3`.
fn lattice_sum(a: f64, d: f64) -> f64 {
    let kernel = pf_core::CubicSpline::new(2.0 * d);
    let mut sum = 0.0;
    for i in -4i32..=4 {
        for j in -4i32..=4 {
            for k in -4i32..=4 {
                let r = a * d * ((i * i + j * j + k * k) as f64).sqrt();
                sum += kernel.w(r);
            }
        }
    }
    sum * d.powi(3)
}

/// The resting column of `hydrostatic_column.json` (19 layers of 4 x 4 particles at spacing
/// d, m = 0.8 rho0 d^3). The cubic-spline lattice sum at spacing d is 1/d^3, so the start is
/// at 0.8 rho0: under the one-sided constraint the column compacts until its density is
/// rho0, which a lattice reaches at the spacing a d where 0.8 d^3 sum_n W(a d |n|) = 1,
/// a = 0.9295 (solved below), a volume of a^3 = 0.803 of the start's. Predicted: a density
/// of rho0 at every depth (within 0.2%: incompressible, no hydrostatic gradient) and a
/// surface between the isotropic compaction (the start's height times a) and the vertical
/// one (times a^3). Measured after 2 s: 0.849 m (top particle plus half a spacing), 0.871 of
/// the start's 0.975 m; the layers at 1.0000-1.0006 rho0.
#[test]
fn the_resting_column_settles_to_the_density_and_height_of_its_mass() {
    let sc = scene("hydrostatic_column.json", "selection");
    let d = 2.0 * sc.particle_radius;
    assert!(
        (lattice_sum(1.0, d) - 1.0).abs() < 1e-3,
        "{}",
        lattice_sum(1.0, d)
    );
    let (mut lo, mut hi) = (0.5, 1.5);
    for _ in 0..60 {
        let a = 0.5 * (lo + hi);
        match 0.8 * lattice_sum(a, d) > 1.0 {
            true => lo = a,
            false => hi = a,
        }
    }
    let a = 0.5 * (lo + hi);
    let mut sim = World::build(&sc).unwrap().into_stepper().unwrap();
    let start_height = sim
        .fluid()
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(0.0, f64::max)
        + d / 2.0;
    let mut solver = from_spec("diagonal").unwrap();
    for _ in 0..sc.steps {
        sim.step(&mut solver).unwrap();
    }
    let x = sim.fluid().positions();
    let top = x.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max) + a * d / 2.0;
    let ratio = top / start_height;
    assert!(
        (a.powi(3)..=a).contains(&ratio),
        "settled at {top:.4} m, {ratio:.3} of {start_height:.3} m; predicted {:.3}-{a:.3}",
        a.powi(3)
    );
    let rho0 = sim.scheme().rest_density;
    let densities = sim.densities();
    let layers = (top / d).ceil() as usize;
    for layer in 0..layers {
        let (lo, hi) = (layer as f64 * d, (layer + 1) as f64 * d);
        let inside: Vec<f64> = x
            .iter()
            .zip(densities)
            .filter(|(p, _)| (lo..hi).contains(&p.y))
            .map(|(_, r)| r / rho0)
            .collect();
        let mean = inside.iter().sum::<f64>() / inside.len().max(1) as f64;
        assert!(
            inside.is_empty() || (mean - 1.0).abs() < 2e-3,
            "y in [{lo:.2}, {hi:.2}): {mean:.4} rho0"
        );
    }
    eprintln!(
        "settled at {top:.4} m, {ratio:.3} of the start's {start_height:.3} m (predicted {:.3}-{a:.3}, a = {a:.4})",
        a.powi(3)
    );
}
