//! The inner stop rule shared by the iterative backends: stop when the relative residual
//! `||b - A x||_F / ||b||_F` is below `tol`, or after `max_iterations`.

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

    /// Whether residual norm `r` meets the target for right-hand side norm `b`; a zero `tol`
    /// is never met, so a fixed-count solve always does its iterations.
    pub fn met(&self, r: f64, b: f64) -> bool {
        self.tol > 0.0 && r <= self.tol * b
    }

    /// The relative residual reported (`r` itself when `b` is zero).
    pub fn relative(r: f64, b: f64) -> f64 {
        if b > 0.0 { r / b } else { r }
    }
}
