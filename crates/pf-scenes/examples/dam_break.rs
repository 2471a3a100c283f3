//! The core alone, without the harness: a scene file, the world it builds, a stepper, a
//! solver from the registry, and a loop of time steps printing the density error.
//!
//! ```text
//! cargo run --release --example dam_break -p pf-scenes [SCENE.json] [STEPS]
//! ```

use std::error::Error;
use std::path::PathBuf;

use pf_scenes::World;
use pf_solvers::Registry;

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let file = args.next().map_or_else(
        || PathBuf::from("bench-scenes/dam_break_small.json"),
        PathBuf::from,
    );
    let steps: usize = args.next().map_or(Ok(20), |s| s.parse())?;
    let scene = pf_scenes::load(&file)?;
    let mut stepper = World::build(&scene)?.into_stepper()?;
    let mut solver = Registry::builtin().build("chebyshev")?;
    println!(
        "{}: {} fluid particles, solver {}",
        scene.name,
        stepper.fluid().len(),
        solver.spec()
    );
    for _ in 0..steps {
        let record = stepper.step(&mut solver)?;
        println!(
            "step {:4}  t = {:.4} s  outer iterations {:3}  density error mean {:.4}%  max {:.3}%",
            record.step,
            record.time,
            record.outer_iterations,
            100.0 * record.density_error_mean,
            100.0 * record.density_error_max
        );
    }
    Ok(())
}
