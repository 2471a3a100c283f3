//! The two mass conventions (docs/design.md §2.1, §4): with `volume` the fluid at rest fills
//! its block, with its volume's mass and at rest density inside; with `lattice` it is
//! lighter and starts at 0.8 rho0.

use pf_scenes::{World, parse, start_fluid};

/// A 0.62 x 0.41 x 0.53 m block in a tank, at radius `r`, under convention `mass`.
fn scene(r: f64, mass: &str) -> String {
    format!(
        r#"{{"name": "block", "particle_radius": {r}, "mass": "{mass}",
            "container": {{"min": [0, 0, 0], "max": [1, 1, 1]}},
            "fluid_blocks": [{{"min": [0, 0, 0], "max": [0.62, 0.41, 0.53]}}]}}"#
    )
}

#[test]
fn volume_fills_the_block_with_its_mass_at_rest_density() {
    let volume = 0.62 * 0.41 * 0.53 * 1000.0;
    for r in [0.015, 0.02, 0.025, 0.03] {
        let s = parse(&scene(r, "volume"), "block.json").unwrap();
        let stepper = World::build(&s).unwrap().into_stepper().unwrap();
        let start = start_fluid(&s, &stepper).unwrap();
        assert!(
            (start.mass_kg / volume - 1.0).abs() < 0.01,
            "r {r}: {start:?}"
        );
        let rho = start.interior_density.unwrap();
        assert!((rho - 1.0).abs() < 0.01, "r {r}: {start:?}");
        assert!(start.interior_particles > 10, "r {r}: {start:?}");
        // The cells reach the faces: the outermost particles sit half a cell inside.
        let x = stepper.fluid().positions();
        let top = x.iter().map(|p| p.y).fold(f64::MIN, f64::max);
        let cell = 0.41 / (0.41 / (2.0 * r)).round();
        assert!(
            (top - (0.41 - cell / 2.0)).abs() < 1e-12,
            "r {r}: top {top}"
        );
    }
}

#[test]
fn the_lattice_convention_starts_lighter_and_below_rest_density() {
    let volume = 0.62 * 0.41 * 0.53 * 1000.0;
    let s = parse(&scene(0.02, "lattice"), "block.json").unwrap();
    let stepper = World::build(&s).unwrap().into_stepper().unwrap();
    let start = start_fluid(&s, &stepper).unwrap();
    let rho = start.interior_density.unwrap();
    // 0.8 rho0 d^3 per lattice point: eq. 2.1's factor shows inside the block.
    assert!((rho - 0.8).abs() < 0.01, "{start:?}");
    assert!(start.mass_kg < 0.8 * volume, "{start:?}");
}

/// The mean density (over rho0) at the start of the floor layer (the particles below 3r,
/// at r under `volume` and 2r under `lattice`) at least a support from the block's sides.
fn floor_layer_density(r: f64, mass: &str) -> f64 {
    let s = parse(&scene(r, mass), "block.json").unwrap();
    let stepper = World::build(&s).unwrap().into_stepper().unwrap();
    let rho = stepper.densities_now().unwrap();
    let h = 4.0 * r;
    let floor: Vec<f64> = stepper
        .fluid()
        .positions()
        .iter()
        .zip(&rho)
        .filter(|(p, _)| p.y < 3.0 * r)
        .filter(|(p, _)| p.x > h && p.x < 0.62 - h && p.z > h && p.z < 0.53 - h)
        .map(|(_, rho)| rho / 1000.0)
        .collect();
    assert!(floor.len() > 10, "r {r}: {} floor particles", floor.len());
    floor.iter().sum::<f64>() / floor.len() as f64
}

#[test]
fn under_volume_the_layer_along_a_wall_starts_at_rest_density_too() {
    // The wall layer stands off the container's faces (docs/design.md eq. 2.1b); in the
    // faces it would give this layer 1.55 rho0.
    for r in [0.015, 0.02, 0.03] {
        let rho = floor_layer_density(r, "volume");
        assert!((rho - 1.0).abs() < 0.01, "r {r}: floor layer at {rho} rho0");
    }
    // The lattice convention's walls stay in the faces: its first layer, a whole spacing up,
    // starts below its interior's 0.8 rho0 plus the wall's share.
    let lattice = floor_layer_density(0.02, "lattice");
    assert!(
        (lattice - 0.894).abs() < 0.01,
        "lattice floor layer at {lattice}"
    );
}
