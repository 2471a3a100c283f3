//! The spectral-radius estimate of `chebyshev:rho=adaptive` (docs/design.md §3.3.1): no
//! test run, no scene-specific number.
//!
//! 1. **Settle, then start.** Each step begins unaccelerated. From the 2-norm residuals
//!    `r_k = |X~(k+1) - X(k)|_2` of the plain iterations it forms the ratios
//!    `q_k = r_k / r_{k-1}`; once two successive ratios agree within `settle` (or after
//!    [`PLAIN_MAX`] plain iterations) the step's ratio `q` is the last one.
//! 2. **Only when it pays.** With the step's largest increment `delta` and the stop rule's
//!    tolerance `tau d`, the plain iteration needs about `ln(tau d / delta) / ln q` more
//!    iterations; acceleration starts only when that is more than `gate`, so an easy
//!    step runs exactly as the unaccelerated backend does.
//! 3. **Start from the step's own ratio, lifted by what earlier steps learned.**
//!    `rho = min(lift q, RHO_MAX)`, at least `q`, where `lift` is the smoothed ratio of the
//!    rho a step ended with to its settled `q` (1 at the first step; the latest step's
//!    weight is `smoothing`).
//! 4. **Raise rho when the accelerated iteration is slower than promised** (after
//!    Manteuffel 1977): over a window of `window` accelerated iterations the residual
//!    falls by a factor `f` per iteration; Chebyshev with `rho` promises
//!    `sigma = rho / (1 + sqrt(1 - rho^2))`. If `f > sigma`, the dominant eigenvalue `lambda`
//!    of the plain iteration lies above `rho`: with `a = f / sigma`,
//!    `lambda = rho (a + 1/a) / 2` (eq. 3.8 of docs/design.md, the asymptotic rate of
//!    `T_t(lambda / rho) / T_t(1 / rho)`); rho becomes `lambda` and the schedule restarts.
//! 5. **Back off on overshoot.** When the residual grows (the schedule's restart), rho moves
//!    half way back to `q` (at most [`RHO_MAX`]).

/// Plain iterations after which the last ratio is taken even if it has not settled.
pub const PLAIN_MAX: usize = 6;
/// The largest rho.
pub const RHO_MAX: f64 = 0.995;
/// The largest lift (a guard against a noisy window).
pub const LIFT_MAX: f64 = 4.0;

/// The tunable parts of the estimate (`chebyshev:rho=adaptive,settle=..,gate=..,...`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveParams {
    /// Two successive ratios that agree within this relative difference have settled.
    pub settle: f64,
    /// Acceleration starts only when the plain iteration would need more than this many
    /// more iterations.
    pub gate: f64,
    /// Accelerated iterations per rate measurement.
    pub window: usize,
    /// Weight of the latest step in the smoothed lift.
    pub smoothing: f64,
}

impl Default for AdaptiveParams {
    /// The defaults of the spec (docs/design.md §3.3.1).
    fn default() -> Self {
        Self {
            settle: 0.1,
            gate: 3.0,
            window: 4,
            smoothing: 0.5,
        }
    }
}

/// The asymptotic residual factor per iteration of Chebyshev with `rho` on an iteration of
/// spectral radius `rho`.
pub fn promised_rate(rho: f64) -> f64 {
    rho / (1.0 + (1.0 - rho * rho).sqrt())
}

/// The dominant eigenvalue that a measured rate `rate` implies for Chebyshev with `rho`
/// (step 4 above); `rho` itself when the rate is at least as good as promised.
pub fn implied_eigenvalue(rho: f64, rate: f64) -> f64 {
    let a = rate / promised_rate(rho);
    if a.is_finite() && a > 1.0 {
        rho * (a + 1.0 / a) / 2.0
    } else {
        rho
    }
}

/// The estimate's state: the lift carried from step to step, the rest per step.
#[derive(Clone, Debug)]
pub struct AdaptiveRho {
    params: AdaptiveParams,
    lift: f64,
    tolerance: f64,
    /// The plain residuals of this step so far (the last three).
    plain: [f64; 3],
    plain_count: usize,
    /// The step's settled ratio, once acceleration started.
    settled: Option<f64>,
    rho: f64,
    /// The residual at the start of the current measurement window and its length so far.
    window: Option<(f64, usize)>,
}

impl AdaptiveRho {
    /// The estimate before the first step.
    pub fn new(params: AdaptiveParams) -> Self {
        Self {
            params,
            lift: 1.0,
            tolerance: 0.0,
            plain: [0.0; 3],
            plain_count: 0,
            settled: None,
            rho: 0.0,
            window: None,
        }
    }

    /// A new step with the stop rule's tolerance `tau d` (m): the lift learns from the step
    /// that ended, the rest starts over.
    pub fn begin_step(&mut self, tolerance: f64) {
        let lift = self.settled.map(|q| self.rho / q).filter(|l| l.is_finite());
        if let Some(lift) = lift {
            let lift = lift.clamp(1.0, LIFT_MAX);
            let w = self.params.smoothing;
            self.lift = (1.0 - w) * self.lift + w * lift;
        }
        *self = Self {
            lift: self.lift,
            tolerance,
            ..Self::new(self.params)
        };
    }

    /// The rho in use (0 before the first start).
    pub fn rho(&self) -> f64 {
        self.rho
    }

    /// Whether this step's acceleration has started.
    pub fn started(&self) -> bool {
        self.settled.is_some()
    }

    /// A plain iteration's 2-norm residual and largest increment (m); the rho to start with
    /// when acceleration should start now.
    pub fn plain(&mut self, residual: f64, increment: f64) -> Option<f64> {
        self.plain.rotate_left(1);
        self.plain[2] = residual;
        self.plain_count += 1;
        if self.plain_count < 3 {
            return None;
        }
        let [a, b, c] = self.plain;
        let (before, last) = (b / a, c / b);
        if !(last.is_finite() && last > 0.0 && last < 1.0 && before.is_finite()) {
            return None;
        }
        let settled = (last - before).abs() <= self.params.settle * last;
        if !settled && self.plain_count < PLAIN_MAX {
            return None;
        }
        let remaining = (self.tolerance / increment).ln() / last.ln();
        // NaN (no increment yet) is not a reason to start either.
        if remaining.is_nan() || remaining <= self.params.gate {
            return None;
        }
        self.settled = Some(last);
        // A settled ratio above RHO_MAX starts at RHO_MAX (clamp's bounds must be ordered).
        self.rho = (self.lift * last).clamp(last.min(RHO_MAX), RHO_MAX);
        Some(self.rho)
    }

    /// An accelerated iteration's 2-norm residual; a new rho (the schedule restarts) when
    /// the window's rate shows the dominant eigenvalue above the current rho.
    pub fn accelerated(&mut self, residual: f64) -> Option<f64> {
        let Some((start, length)) = self.window else {
            self.window = Some((residual, 0));
            return None;
        };
        let length = length + 1;
        if length < self.params.window {
            self.window = Some((start, length));
            return None;
        }
        self.window = Some((residual, 0));
        let rate = (residual / start).powf(1.0 / length as f64);
        let lambda = implied_eigenvalue(self.rho, rate).min(RHO_MAX);
        (lambda > self.rho * 1.001).then(|| {
            self.rho = lambda;
            lambda
        })
    }

    /// The residual grew under acceleration: rho half way back to the settled ratio (at most
    /// [`RHO_MAX`]).
    pub fn overshoot(&mut self) -> f64 {
        // The floor is the settled ratio, at most RHO_MAX (a ratio above it started there).
        if let Some(q) = self.settled.map(|q| q.min(RHO_MAX)) {
            self.rho = q + (self.rho - q) / 2.0;
        }
        self.window = None;
        self.rho
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_implied_eigenvalue_inverts_the_chebyshev_rate() {
        // Chebyshev tuned for 0.8 on an iteration whose eigenvalue is 0.95: the rate of
        // T_t(0.95/0.8) / T_t(1/0.8) is (y + sqrt(y^2 - 1)) sigma(0.8), y = 0.95/0.8.
        let (rho, lambda) = (0.8, 0.95);
        let y: f64 = lambda / rho;
        let rate = (y + (y * y - 1.0).sqrt()) * promised_rate(rho);
        assert!((implied_eigenvalue(rho, rate) - lambda).abs() < 1e-12);
        // As good as promised or better: no information above rho.
        assert_eq!(implied_eigenvalue(rho, promised_rate(rho)), rho);
        assert_eq!(implied_eigenvalue(rho, 0.1), rho);
    }

    #[test]
    fn an_easy_step_never_starts_and_a_hard_one_starts_after_settling() {
        let mut easy = AdaptiveRho::new(AdaptiveParams::default());
        easy.begin_step(1e-3);
        // Ratio 0.5, increment 4e-3: two more plain iterations reach 1e-3.
        for (r, inc) in [(8.0, 32e-3), (4.0, 16e-3), (2.0, 8e-3), (1.0, 4e-3)] {
            assert_eq!(easy.plain(r, inc), None);
        }
        let mut hard = AdaptiveRho::new(AdaptiveParams::default());
        hard.begin_step(1e-6);
        assert_eq!(hard.plain(1.0, 1e-2), None);
        assert_eq!(hard.plain(0.9, 0.9e-2), None);
        // Two ratios of 0.9: settled, ln(1e-4) / ln(0.9) = 87 more plain iterations.
        let rho = hard.plain(0.81, 0.81e-2).unwrap();
        assert!((rho - 0.9).abs() < 1e-12, "lift 1 at the first step: {rho}");
        assert!(hard.started());
    }

    #[test]
    fn a_ratio_above_the_largest_rho_starts_at_the_largest() {
        // Measured on dam_break_small: a settled ratio of 0.998 (it once panicked in clamp).
        let mut a = AdaptiveRho::new(AdaptiveParams::default());
        a.begin_step(1e-9);
        for r in [1.0, 0.998, 0.998 * 0.998] {
            a.plain(r, r);
        }
        assert_eq!(a.rho(), RHO_MAX);
    }

    #[test]
    fn a_slow_window_raises_rho_and_the_next_step_starts_higher() {
        let mut a = AdaptiveRho::new(AdaptiveParams::default());
        a.begin_step(1e-9);
        for r in [1.0, 0.8, 0.64] {
            a.plain(r, r);
        }
        assert!((a.rho() - 0.8).abs() < 1e-12);
        // The residual falls by 0.9 per accelerated iteration, far slower than sigma(0.8).
        let mut raised = None;
        for t in 0..=AdaptiveParams::default().window {
            raised = raised.or(a.accelerated(0.9f64.powi(t as i32)));
        }
        let rho = raised.expect("a slow window raises rho");
        assert!(rho > 0.9 && rho <= RHO_MAX, "{rho}");
        a.begin_step(1e-9);
        for r in [1.0, 0.8, 0.64] {
            a.plain(r, r);
        }
        assert!(a.rho() > 0.8 && a.rho() < rho, "smoothed lift: {}", a.rho());
        let before = a.rho();
        let backed = a.overshoot();
        assert!(
            (backed - (0.8 + (before - 0.8) / 2.0)).abs() < 1e-12,
            "{backed}"
        );
    }
}
