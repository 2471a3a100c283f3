//! The cubic-spline SPH kernel and its gradient (docs/design.md §2.2; Monaghan and Lattanzio 1985),
//! with support radius `H = 4r`: `W = k(6q^3 - 6q^2 + 1)` for `q <= 1/2`,
//! `W = 2k(1-q)^3` for `q <= 1`, else 0, where `q = |x|/H` and `k = 8/(pi H^3)`.

use crate::Vec3;

/// The cubic-spline kernel of support radius `support` (H).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicSpline {
    support: f64,
    inv_support: f64,
    k: f64,
    /// `6k/H`, the factor of the gradient.
    l: f64,
}

impl CubicSpline {
    /// A kernel with support radius `H` (docs/design.md §2.1: `H = 4r`).
    pub fn new(support: f64) -> Self {
        let k = 8.0 / (std::f64::consts::PI * support.powi(3));
        Self {
            support,
            inv_support: 1.0 / support,
            k,
            l: 6.0 * k / support,
        }
    }

    /// The support radius H.
    pub fn support(&self) -> f64 {
        self.support
    }

    /// `W(0)`, the self contribution to a density sum.
    pub fn w_zero(&self) -> f64 {
        self.k
    }

    /// `W(|x| = r)`, branch-free: `W = k (2a^3 - c^3)` with `a = max(1 - q, 0)` and
    /// `c = max(1 - 2q, 0)` is both pieces of the spline at once (docs/design.md eq. 2.2).
    /// The nearest neighbours of a lattice sit at `q = 1/2`, where a branch on the piece is a
    /// coin toss for the predictor.
    #[inline]
    pub fn w(&self, r: f64) -> f64 {
        let q = r * self.inv_support;
        let a = (1.0 - q).max(0.0);
        let c = (1.0 - 2.0 * q).max(0.0);
        self.k * (2.0 * a * a * a - c * c * c)
    }

    /// Replaces every squared distance `r^2` of `values` by `W(r)`: one loop with no
    /// reduction and no branch, which the compiler runs on SIMD lanes (square root included).
    #[inline]
    pub fn w_of_squared(&self, values: &mut [f64]) {
        for v in values {
            *v = self.w(v.sqrt());
        }
    }

    /// `L = max |dW/dr| = 2k/H` (reached at `q = 1/3`), so that `|W(r) - W(s)| <= L |r - s|`
    /// (docs/design.md §2.7.1).
    pub fn lipschitz(&self) -> f64 {
        self.l / 3.0
    }

    /// `grad W(x)`, zero at `x = 0` and outside the support.
    #[inline]
    pub fn grad(&self, x: &Vec3) -> Vec3 {
        self.value_and_grad(x).1
    }

    /// `W(x)` and `grad W(x)` from one distance evaluation (both are needed by the local step),
    /// branch-free as [`CubicSpline::w`]: `dW/dr = l (c^2 - a^2)`, `l = 6k/H`.
    #[inline]
    pub fn value_and_grad(&self, x: &Vec3) -> (f64, Vec3) {
        let r = x.norm();
        let q = r * self.inv_support;
        let a = (1.0 - q).max(0.0);
        let c = (1.0 - 2.0 * q).max(0.0);
        let w = self.k * (2.0 * a * a * a - c * c * c);
        if r <= 1e-9 * self.support {
            return (w, Vec3::zeros());
        }
        let dwdr = self.l * (c * c - a * a);
        (w, x * (dwdr / r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lipschitz_constant_is_the_largest_slope() {
        let k = CubicSpline::new(0.1);
        let slopes = (0..=100_000).map(|s| {
            let r = 0.1 * s as f64 / 100_000.0;
            k.grad(&Vec3::new(r, 0.0, 0.0)).norm()
        });
        let steepest = slopes.fold(0.0, f64::max);
        assert!(steepest <= k.lipschitz() * (1.0 + 1e-12));
        assert!(steepest >= k.lipschitz() * (1.0 - 1e-8));
    }

    #[test]
    fn kernel_integrates_to_one() {
        // Radial integral 4 pi int_0^H W(r) r^2 dr by composite Simpson on 20,000 panels.
        let k = CubicSpline::new(0.1);
        let n = 20_000;
        let dr = 0.1 / n as f64;
        let f = |r: f64| 4.0 * std::f64::consts::PI * r * r * k.w(r);
        let mut s = f(0.0) + f(0.1);
        for i in 1..n {
            s += f(i as f64 * dr) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        let integral = s * dr / 3.0;
        assert!((integral - 1.0).abs() < 1e-6, "integral {integral}");
    }

    /// The branch-free form is the piecewise spline of eq. (2.2) and (2.3), written out here
    /// piece by piece, to round-off on every piece and at the joints.
    #[test]
    fn branch_free_kernel_is_the_piecewise_spline() {
        let h = 0.1;
        let k = CubicSpline::new(h);
        let kk = 8.0 / (std::f64::consts::PI * h * h * h);
        let spline = |q: f64| -> (f64, f64) {
            if q <= 0.5 {
                (
                    kk * (6.0 * q * q * q - 6.0 * q * q + 1.0),
                    6.0 * kk / h * (3.0 * q * q - 2.0 * q),
                )
            } else if q <= 1.0 {
                (
                    2.0 * kk * (1.0 - q).powi(3),
                    -6.0 * kk / h * (1.0 - q).powi(2),
                )
            } else {
                (0.0, 0.0)
            }
        };
        for n in 1..=1200 {
            let q = n as f64 / 1000.0;
            let (w_exact, dw_exact) = spline(q);
            let x = Vec3::new(0.6, -0.48, 0.64) * (q * h);
            let (value, grad) = k.value_and_grad(&x);
            assert!((value - w_exact).abs() <= 1e-13 * kk, "W at q = {q}");
            let dwdr = grad.dot(&x) / (q * h);
            assert!(
                (dwdr - dw_exact).abs() <= 1e-12 * kk / h,
                "dW/dr at q = {q}"
            );
            let mut squared = [(q * h) * (q * h)];
            k.w_of_squared(&mut squared);
            assert_eq!(squared[0], k.w(q * h));
        }
    }

    #[test]
    fn kernel_has_compact_support() {
        let k = CubicSpline::new(0.1);
        assert_eq!(k.w(0.1), 0.0);
        assert_eq!(k.w(0.1000001), 0.0);
        assert_eq!(k.grad(&Vec3::new(0.0, 0.1000001, 0.0)), Vec3::zeros());
        assert!(k.w(0.0999) > 0.0);
    }

    #[test]
    fn gradient_matches_finite_difference() {
        let k = CubicSpline::new(0.1);
        let e = 1e-7;
        for x in [
            Vec3::new(0.01, 0.02, -0.015),
            Vec3::new(0.04, -0.03, 0.02),
            Vec3::new(-0.07, 0.01, 0.03),
        ] {
            let g = k.grad(&x);
            for a in 0..3 {
                let mut xp = x;
                let mut xm = x;
                xp[a] += e;
                xm[a] -= e;
                let fd = (k.w(xp.norm()) - k.w(xm.norm())) / (2.0 * e);
                assert!(
                    (g[a] - fd).abs() < 1e-6 * g.norm().max(1.0),
                    "axis {a}: {} vs {fd}",
                    g[a]
                );
            }
        }
    }

    #[test]
    fn gradient_is_zero_at_zero_distance() {
        let k = CubicSpline::new(0.1);
        let (w, g) = k.value_and_grad(&Vec3::zeros());
        assert_eq!(g, Vec3::zeros());
        assert_eq!(w, k.w_zero());
    }
}
