//! SPH density (DESIGN 2): `rho_i = sum_j m_j W_ij (j = i included) + sum_b psi_b W_ib`, and the
//! Akinci boundary weights `psi_b = rho0 / sum_{b'} W_bb'` (b included).

use rayon::prelude::*;

use crate::neighbours::{Csr, Neighbours, neighbours_within};
use crate::{CubicSpline, Vec3};

/// Density of fluid particle `i` at positions `x`, from its fixed neighbourhood.
#[inline]
pub fn density_of(
    i: usize,
    x: &[Vec3],
    mass: f64,
    neighbours: &Neighbours,
    boundary_x: &[Vec3],
    psi: &[f64],
    kernel: &CubicSpline,
) -> f64 {
    let xi = x[i];
    let fluid: f64 = neighbours
        .fluid
        .row(i)
        .iter()
        .map(|&j| kernel.w((xi - x[j as usize]).norm()))
        .sum();
    let boundary: f64 = neighbours
        .boundary
        .row(i)
        .iter()
        .map(|&b| psi[b as usize] * kernel.w((xi - boundary_x[b as usize]).norm()))
        .sum();
    mass * (kernel.w_zero() + fluid) + boundary
}

/// Densities of all fluid particles into `out`.
pub fn densities(
    x: &[Vec3],
    mass: f64,
    neighbours: &Neighbours,
    boundary_x: &[Vec3],
    psi: &[f64],
    kernel: &CubicSpline,
    out: &mut Vec<f64>,
) {
    out.clear();
    out.par_extend(
        (0..x.len())
            .into_par_iter()
            .map(|i| density_of(i, x, mass, neighbours, boundary_x, psi, kernel)),
    );
}

/// Akinci `psi_b = rho0 / sum_{b'} W_bb'` for every boundary particle (DESIGN 2).
pub fn boundary_psi(boundary_x: &[Vec3], rest_density: f64, kernel: &CubicSpline) -> Vec<f64> {
    let nb: Csr = neighbours_within(boundary_x, kernel.support());
    (0..boundary_x.len())
        .into_par_iter()
        .map(|b| {
            let xb = boundary_x[b];
            let sum: f64 = kernel.w_zero()
                + nb.row(b)
                    .iter()
                    .map(|&c| kernel.w((xb - boundary_x[c as usize]).norm()))
                    .sum::<f64>();
            rest_density / sum
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psi_of_a_flat_layer_weights_it_to_rest_density() {
        // A boundary particle in a regular layer sees exactly rest density from its layer.
        let r = 0.025;
        let kernel = CubicSpline::new(4.0 * r);
        let pts: Vec<Vec3> = (0..21)
            .flat_map(|i| (0..21).map(move |k| Vec3::new(i as f64 * r, 0.0, k as f64 * r)))
            .collect();
        let psi = boundary_psi(&pts, 1000.0, &kernel);
        let centre = 10 * 21 + 10;
        let nb = neighbours_within(&pts, kernel.support());
        let rho: f64 = psi[centre] * kernel.w_zero()
            + nb.row(centre)
                .iter()
                .map(|&c| psi[centre] * kernel.w((pts[centre] - pts[c as usize]).norm()))
                .sum::<f64>();
        assert!((rho - 1000.0).abs() < 1e-9);
        // Edge particles have fewer neighbours and so a larger psi.
        assert!(psi[0] > psi[centre]);
    }
}
