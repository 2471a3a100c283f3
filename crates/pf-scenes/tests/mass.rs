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
