//! SPH density (docs/design.md §2.3): `rho_i = sum_j m_j W_ij (j = i included) + sum_b psi_b W_ib`, and the
//! Akinci boundary weights `psi_b = rho0 / sum_{b'} W_bb'` (b included).

use rayon::prelude::*;

use crate::neighbours::{NeighbourSearch, Neighbours};
use crate::{CubicSpline, Vec3};

/// Neighbours whose kernel values are computed together in a density sum.
const BATCH: usize = 64;

/// What a density sum reads besides the neighbour lists: the kernel, the fluid mass and
/// the boundary with its weights.
pub struct DensitySum<'a> {
    /// The kernel.
    pub kernel: &'a CubicSpline,
    /// Fluid particle mass.
    pub mass: f64,
    /// Boundary positions.
    pub boundary_x: &'a [Vec3],
    /// Boundary Akinci weights.
    pub psi: &'a [f64],
}

impl DensitySum<'_> {
    /// `rho` at `pi` (docs/design.md §2.3) with the fluid neighbours `fluid`, the k-th of them
    /// (particle j) at `position(k, j)`, and the boundary neighbours `boundary`. In batches:
    /// the squared distances of a batch, then their kernel values on SIMD lanes
    /// ([`CubicSpline::w_of_squared`]), then the sum, in neighbour order as one loop would.
    #[inline]
    pub fn at(
        &self,
        pi: &Vec3,
        fluid: &[u32],
        boundary: &[u32],
        position: impl Fn(usize, usize) -> Vec3,
    ) -> f64 {
        let mut batch = [0.0; BATCH];
        let mut fluid_sum = 0.0;
        for (c, rows) in fluid.chunks(BATCH).enumerate() {
            let values = &mut batch[..rows.len()];
            for (k, (&j, v)) in rows.iter().zip(values.iter_mut()).enumerate() {
                *v = (pi - position(c * BATCH + k, j as usize)).norm_squared();
            }
            self.kernel.w_of_squared(values);
            for &w in values.iter() {
                fluid_sum += w;
            }
        }
        let mut boundary_sum = 0.0;
        for rows in boundary.chunks(BATCH) {
            let values = &mut batch[..rows.len()];
            for (&b, v) in rows.iter().zip(values.iter_mut()) {
                *v = (pi - self.boundary_x[b as usize]).norm_squared();
            }
            self.kernel.w_of_squared(values);
            for (&b, &w) in rows.iter().zip(values.iter()) {
                boundary_sum += self.psi[b as usize] * w;
            }
        }
        self.mass * (self.kernel.w_zero() + fluid_sum) + boundary_sum
    }
}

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
    let sum = DensitySum {
        kernel,
        mass,
        boundary_x,
        psi,
    };
    sum.at(
        &x[i],
        neighbours.fluid.row(i),
        neighbours.boundary.row(i),
        |_, j| x[j],
    )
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

/// Akinci `psi_b = rho0 / sum_{b'} W_bb'` (b included) for every boundary particle
/// (docs/design.md §2.3), the boundary at `boundary_x` sorted into `search` (no list is stored).
pub fn boundary_psi(
    search: &NeighbourSearch,
    boundary_x: &[Vec3],
    rest_density: f64,
    kernel: &CubicSpline,
) -> Vec<f64> {
    (0..boundary_x.len())
        .into_par_iter()
        .map(|b| {
            let xb = boundary_x[b];
            let mut sum = 0.0;
            search.for_each_boundary_run(&xb, |run| {
                sum += boundary_x[run]
                    .iter()
                    .map(|xc| kernel.w((xb - xc).norm()))
                    .sum::<f64>();
            });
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
        let mut pts: Vec<Vec3> = (0..21)
            .flat_map(|i| (0..21).map(move |k| Vec3::new(i as f64 * r, 0.0, k as f64 * r)))
            .collect();
        let domain = crate::Aabb::around(&pts)
            .unwrap()
            .expanded(kernel.support());
        let (search, _, _) =
            crate::neighbours::sorted_neighbours(&domain, kernel.support(), &mut vec![], &mut pts)
                .unwrap();
        let psi = boundary_psi(&search, &pts, 1000.0, &kernel);
        let brute = |b: usize| -> f64 {
            1000.0
                / pts
                    .iter()
                    .map(|c| kernel.w((pts[b] - c).norm()))
                    .sum::<f64>()
        };
        for (b, psi_b) in psi.iter().enumerate() {
            assert!((psi_b - brute(b)).abs() < 1e-12 * brute(b));
        }
        let centre = pts
            .iter()
            .position(|p| (p - Vec3::new(10.0 * r, 0.0, 10.0 * r)).norm() < 1e-12)
            .unwrap();
        let rho: f64 = pts
            .iter()
            .map(|c| psi[centre] * kernel.w((pts[centre] - c).norm()))
            .sum();
        assert!((rho - 1000.0).abs() < 1e-9);
        // Corner particles have fewer neighbours and so a larger psi.
        let corner = pts.iter().position(|p| p.norm() < 1e-12).unwrap();
        assert!(psi[corner] > psi[centre]);
    }
}
