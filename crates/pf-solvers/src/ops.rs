//! Vector operations shared by every iterative backend, on the three right-hand sides at once
//! (one `Vec3` per particle holds a row of the N x 3 block). Reductions are column-wise and
//! summed in a fixed order, so results do not depend on the thread count.

use pf_core::{Vec3, deterministic_sum};
use rayon::prelude::*;

/// Column-wise dot products `(a_x . b_x, a_y . b_y, a_z . b_z)`.
pub fn dot3(a: &[Vec3], b: &[Vec3]) -> Vec3 {
    deterministic_sum(a.len(), |j| a[j].component_mul(&b[j]))
}

/// The column norms `(|a_x|_2, |a_y|_2, |a_z|_2)` of the N x 3 block.
pub fn column_norms(a: &[Vec3]) -> Vec3 {
    dot3(a, a).map(f64::sqrt)
}

/// The Frobenius norm of `a - b` (an outer iteration's residual `|X~ - X|_2`), without
/// forming the difference.
pub fn distance(a: &[Vec3], b: &[Vec3]) -> f64 {
    deterministic_sum(a.len(), |j| (a[j] - b[j]).norm_squared()).sqrt()
}

/// `y += alpha (column-wise) * x`.
pub fn axpy(alpha: &Vec3, x: &[Vec3], y: &mut [Vec3]) {
    y.par_iter_mut()
        .zip(x.par_iter())
        .for_each(|(y, x)| *y += alpha.component_mul(x));
}

/// `out = r / diag`, the Jacobi preconditioner (or a Jacobi correction).
pub fn scale_by_inverse(diag: &[f64], r: &[Vec3], out: &mut [Vec3]) {
    out.par_iter_mut()
        .zip(r.par_iter().zip(diag.par_iter()))
        .for_each(|(o, (r, d))| *o = r / *d);
}

/// Column-wise `num / den` in the columns `live` marks, 0 in the others (a column that has
/// converged); the caller checks that a live denominator is positive.
pub fn masked_ratio(num: &Vec3, den: &Vec3, live: [bool; 3]) -> Vec3 {
    Vec3::from_fn(|c, _| if live[c] { num[c] / den[c] } else { 0.0 })
}

/// Resizes a work buffer to `n` rows (allocates only when the scene grows).
pub fn fit(buffer: &mut Vec<Vec3>, n: usize) {
    buffer.resize(n, Vec3::zeros());
}
