//! What a scene's fluid is at its start (docs/design.md §4): its mass, and the density its
//! kernel gives in the interior of its blocks, where the lattice convention and the volume
//! convention differ (0.8 rho0 against rho0).

use pf_core::{Stepper, TooManyPairs, Vec3};

use crate::format::{FluidBlock, Scene};

/// The fluid of a scene at its start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartFluid {
    /// Total fluid mass (kg).
    pub mass_kg: f64,
    /// The mean density over the interior particles, over `rho0`; none without any.
    pub interior_density: Option<f64>,
    /// Particles at least the kernel support `H` inside a face of their block on every
    /// side, whose neighbourhoods are full.
    pub interior_particles: usize,
}

/// Whether `p` lies in `block` at least `margin` from each of its faces.
fn deep_inside(block: &FluidBlock, p: &Vec3, margin: f64) -> bool {
    (0..3).all(|a| p[a] >= block.min[a] + margin && p[a] <= block.max[a] - margin)
}

/// The start fluid of `stepper`, built from `scene` and not stepped yet.
pub fn start_fluid(scene: &Scene, stepper: &Stepper) -> Result<StartFluid, TooManyPairs> {
    let scheme = stepper.scheme();
    let x = stepper.fluid().positions();
    let support = scheme.support();
    let density = stepper.densities_now()?;
    let interior: Vec<f64> = x
        .iter()
        .zip(&density)
        .filter(|(p, _)| {
            scene
                .fluid_blocks
                .iter()
                .any(|b| deep_inside(b, p, support))
        })
        .map(|(_, rho)| rho / scheme.rest_density)
        .collect();
    Ok(StartFluid {
        mass_kg: scheme.particle_mass() * x.len() as f64,
        interior_density: (!interior.is_empty())
            .then(|| interior.iter().sum::<f64>() / interior.len() as f64),
        interior_particles: interior.len(),
    })
}
