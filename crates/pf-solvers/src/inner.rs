//! The inner stop rule shared by the iterative backends: stop when every column's relative
//! residual `|b_c - A x_c|_2 / |b_c|_2` is below `tol` (docs/design.md §3), or after
//! `max_iterations`. Per column, not one Frobenius norm over the three: a column with a
//! small right-hand side (a nearly planar motion's z) would otherwise be under-resolved.

use pf_core::Vec3;

use crate::spec::{Interval, Param, Part, Range, SpecError};

/// The `tol` parameter of the iterative backends.
pub const TOLERANCE: Param = Param::new(
    "tol",
    "1e-10",
    "relative residual ||b - Ax|| / ||b|| to reach",
    Range::Number(Interval::open(0.0, 1.0)),
);

/// The `max_iterations` parameter with its default and help.
pub const fn max_iterations(default: &'static str, help: &'static str) -> Param {
    Param::new("max_iterations", default, help, Range::Count { min: 1 })
}

/// When an iterative backend stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InnerStop {
    /// Relative residual target.
    pub tol: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

impl InnerStop {
    /// Exactly one iteration, whatever the residual (`cg-1`, `jacobi-1`).
    pub const ONE: InnerStop = InnerStop {
        tol: 0.0,
        max_iterations: 1,
    };

    /// Whether every column meets the target, the residual's column norms `r` against the
    /// right-hand side's `b`; a zero `tol` is never met, so a fixed-count solve always does
    /// its iterations.
    pub fn met(&self, r: &Vec3, b: &Vec3) -> bool {
        self.tol > 0.0 && (0..3).all(|c| self.column_met(r, b, c))
    }

    /// Whether column `c` meets the target: `|r_c| <= tol |b_c|`, or `|r_c|` at the rounding
    /// level of the whole block (`<= eps |b|_F`, a column whose right-hand side is zero).
    pub fn column_met(&self, r: &Vec3, b: &Vec3, c: usize) -> bool {
        r[c] <= self.tol * b[c] || r[c] <= f64::EPSILON * b.norm()
    }

    /// The stop rule of a part with [`TOLERANCE`] and [`max_iterations`].
    pub fn of(part: &Part) -> Result<Self, SpecError> {
        Ok(Self {
            tol: part.number("tol")?,
            max_iterations: part.count("max_iterations")?,
        })
    }

    /// The relative residual reported: the largest column's `|r_c| / |b_c|` (`|r_c|` itself
    /// where `b_c` is zero); NaN when any column's is.
    pub fn relative(r: &Vec3, b: &Vec3) -> f64 {
        let ratios = Vec3::from_fn(|c, _| if b[c] > 0.0 { r[c] / b[c] } else { r[c] });
        if ratios.iter().any(|v| v.is_nan()) {
            return f64::NAN;
        }
        ratios.max()
    }
}
