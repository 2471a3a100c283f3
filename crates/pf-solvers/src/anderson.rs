//! Anderson acceleration of the outer iterations (Walker and Ni 2011; Peng, Deng, Zhang and
//! Liu 2018 on the local/global map of Projective Dynamics; docs/design.md §3.4, eq. 3.9). The outer
//! iteration is the fixed-point map `G(X(k)) = X~(k+1)` with residual `F(k) = G(X(k)) - X(k)`.
//! From the last `m` differences `dG_i = G(X(i+1)) - G(X(i))` and `dF_i = F(i+1) - F(i)`,
//! `theta = argmin |F(k) - dF theta|_2` (the m x m normal equations, Cholesky) and
//! `X(k+1) = G(X(k)) - dG theta`. Safeguard (`residual`): an
//! accelerated iterate whose residual `|F|_2` is larger than the residual of the iterate it
//! came from is rejected, the unaccelerated `G` of that iterate taken instead and the
//! history dropped (Peng et al.'s energy test with the residual in place of the energy;
//! docs/design.md §3.4 says why).

use pf_core::{Accelerator, Vec3, deterministic_sum};
use rayon::prelude::*;

use crate::ops::{distance, fit};
use crate::spec::{AcceleratorEntry, Param, Part, Range, SpecError};

/// The largest history the accelerator keeps.
pub const MAX_HISTORY: usize = 16;

/// The accelerator's parameters.
const PARAMS: &[Param] = &[
    Param::new(
        "m",
        "5",
        "history: the last m residual differences the least-squares problem uses (1 to 16)",
        Range::Count { min: 1 },
    ),
    Param::new(
        "safeguard",
        "residual",
        "residual: reject an accelerated iterate whose residual grew and take the plain one; off: never",
        Range::Choice(&["residual", "off"]),
    ),
];

/// The `anderson` accelerator (`backend+anderson`).
pub const ACCELERATOR: AcceleratorEntry = AcceleratorEntry::new(
    "anderson",
    "Anderson acceleration of the outer iterations (Peng et al. 2018), residual safeguard",
    PARAMS,
    |part| Ok(Box::new(Anderson::new(AndersonParams::of(part)?))),
);

/// Parameters of the accelerator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AndersonParams {
    /// History length `m`.
    pub history: usize,
    /// Whether the residual safeguard is on.
    pub safeguard: bool,
}

impl AndersonParams {
    /// The parameters of a resolved part; `m` at most [`MAX_HISTORY`].
    pub fn of(part: &Part) -> Result<Self, SpecError> {
        let history = part.count("m")?;
        if history > MAX_HISTORY {
            return Err(part.bad("m", format!("must be at most {MAX_HISTORY}")));
        }
        Ok(Self {
            history,
            safeguard: part.choice("safeguard", &[("residual", true), ("off", false)])?,
        })
    }
}

/// The history within a time step: ring buffers of `dG` and `dF`, their Gram matrix, and
/// the last `G` and `F` (allocated once per scene size, reused every iteration).
#[derive(Clone, Debug, Default)]
struct History {
    delta_g: Vec<Vec<Vec3>>,
    delta_f: Vec<Vec<Vec3>>,
    /// `<dF_i, dF_j>` by slot, `m x m`, row-major.
    gram: Vec<f64>,
    last_g: Vec<Vec3>,
    last_f: Vec<Vec3>,
    /// Slots filled (at most m).
    count: usize,
    /// The slot the next difference goes into.
    head: usize,
    /// `last_g` and `last_f` hold the previous iteration's.
    has_last: bool,
}

impl History {
    fn fit(&mut self, m: usize, n: usize) {
        self.delta_g.resize_with(m, Vec::new);
        self.delta_f.resize_with(m, Vec::new);
        for b in self.delta_g.iter_mut().chain(self.delta_f.iter_mut()) {
            fit(b, n);
        }
        fit(&mut self.last_g, n);
        fit(&mut self.last_f, n);
        self.gram.resize(m * m, 0.0);
    }

    fn clear(&mut self) {
        self.count = 0;
        self.head = 0;
        self.has_last = false;
    }
}

/// The accelerator's state.
#[derive(Clone, Debug)]
pub struct Anderson {
    params: AndersonParams,
    history: History,
    /// `|F|_2` of the previous iteration.
    last_residual: f64,
    /// The previous iteration's output was accelerated (the safeguard checks it).
    accelerated: bool,
    /// Switched off by the divergence safeguard for the rest of the step.
    off: bool,
}

impl Anderson {
    /// An accelerator with these parameters.
    pub fn new(params: AndersonParams) -> Self {
        Self {
            params,
            history: History::default(),
            last_residual: f64::INFINITY,
            accelerated: false,
            off: false,
        }
    }

    /// Pushes this iteration's differences into the ring (when there is a previous
    /// iteration) and keeps `G` and `F` as the last ones, in one pass.
    fn record(&mut self, next: &[Vec3], current: &[Vec3]) {
        let h = &mut self.history;
        let slot = h.head;
        let has_last = h.has_last;
        let (dg, df) = (&mut h.delta_g[slot], &mut h.delta_f[slot]);
        (dg.par_iter_mut(), df.par_iter_mut())
            .into_par_iter()
            .zip((h.last_g.par_iter_mut(), h.last_f.par_iter_mut()))
            .enumerate()
            .for_each(|(j, ((dg, df), (lg, lf)))| {
                let f = next[j] - current[j];
                if has_last {
                    *dg = next[j] - *lg;
                    *df = f - *lf;
                }
                *lg = next[j];
                *lf = f;
            });
        if has_last {
            h.count = (h.count + 1).min(self.params.history);
            h.head = (slot + 1) % self.params.history;
        }
        h.has_last = true;
    }

    /// The least-squares coefficients `theta` over the filled slots, from the Gram matrix
    /// (its row of the newest slot refreshed) and `<dF_i, F(k)>`; none when singular.
    fn coefficients(&mut self) -> Option<Vec<f64>> {
        let h = &mut self.history;
        let (m, count) = (self.params.history, h.count);
        let newest = (h.head + m - 1) % m;
        let df = &h.delta_f;
        let f = &h.last_f;
        let dots = deterministic_sum(f.len(), |j| {
            let mut d = Dots {
                count,
                ..Dots::default()
            };
            for i in 0..count {
                d.terms[i] = df[newest][j].dot(&df[i][j]);
                d.terms[MAX_HISTORY + i] = df[i][j].dot(&f[j]);
            }
            d
        });
        for i in 0..count {
            h.gram[newest * m + i] = dots.terms[i];
            h.gram[i * m + newest] = dots.terms[i];
        }
        let scale = (0..count).map(|i| h.gram[i * m + i]).fold(0.0, f64::max);
        if !(scale.is_finite() && scale > 0.0) {
            return None;
        }
        // A tiny Tikhonov term keeps nearly dependent differences solvable.
        let a = nalgebra::DMatrix::from_fn(count, count, |r, c| {
            h.gram[r * m + c] + if r == c { 1e-12 * scale } else { 0.0 }
        });
        let b = nalgebra::DVector::from_fn(count, |r, _| dots.terms[MAX_HISTORY + r]);
        let theta = a.cholesky()?.solve(&b);
        theta
            .iter()
            .all(|t| t.is_finite())
            .then(|| theta.iter().copied().collect())
    }
}

/// Per-particle terms of the dot products of one pass: `<dF_new, dF_i>` at `i`, then
/// `<dF_i, F>` at `MAX_HISTORY + i`, for the first `count` slots.
#[derive(Clone, Copy, Debug)]
struct Dots {
    terms: [f64; 2 * MAX_HISTORY],
    count: usize,
}

impl Default for Dots {
    fn default() -> Self {
        Self {
            terms: [0.0; 2 * MAX_HISTORY],
            count: 0,
        }
    }
}

impl std::iter::Sum for Dots {
    /// Adds only the filled slots, in order (the same order for any thread count).
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), |mut a, b| {
            a.count = a.count.max(b.count);
            for i in 0..b.count {
                a.terms[i] += b.terms[i];
                a.terms[MAX_HISTORY + i] += b.terms[MAX_HISTORY + i];
            }
            a
        })
    }
}

impl<'a> std::iter::Sum<&'a Dots> for Dots {
    fn sum<I: Iterator<Item = &'a Self>>(iter: I) -> Self {
        iter.copied().sum()
    }
}

impl Accelerator for Anderson {
    fn begin_step(&mut self, _tolerance: f64) {
        self.history.clear();
        self.last_residual = f64::INFINITY;
        self.accelerated = false;
        self.off = false;
    }

    fn fall_back(&mut self) {
        self.off = true;
    }

    fn rho(&self) -> Option<f64> {
        None
    }

    /// The increment (2n), the history's update (6n), the new Gram row and right-hand side
    /// (`count + 2` vectors) and the combination (`count`), docs/design.md §5.12.
    fn reads(&self, unknowns: usize) -> u64 {
        (10 + 2 * self.history.count as u64) * unknowns as u64
    }

    /// The ring buffers `dG` and `dF` (m vectors each) and the last `G` and `F`.
    fn bytes_per_unknown(&self) -> u64 {
        (2 * self.params.history as u64 + 2) * std::mem::size_of::<Vec3>() as u64
    }

    fn accelerate(
        &mut self,
        _k: usize,
        next: &mut [Vec3],
        current: &[Vec3],
        _previous: &[Vec3],
    ) -> bool {
        let n = next.len();
        self.history.fit(self.params.history, n);
        let residual = distance(next, current);
        let grew = residual > self.last_residual;
        if self.params.safeguard && self.accelerated && grew {
            // Reject X(k): continue from G(X(k-1)), the plain iterate, with a new history.
            next.copy_from_slice(&self.history.last_g);
            self.history.clear();
            self.accelerated = false;
            self.last_residual = f64::INFINITY;
            return true;
        }
        self.last_residual = residual;
        self.record(next, current);
        self.accelerated = false;
        if self.off || self.history.count == 0 {
            return false;
        }
        let Some(theta) = self.coefficients() else {
            self.history.clear();
            return true;
        };
        let dg = &self.history.delta_g;
        next.par_iter_mut().enumerate().for_each(|(j, x)| {
            for (i, t) in theta.iter().enumerate() {
                *x -= dg[i][j] * *t;
            }
        });
        self.accelerated = true;
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x(v: f64) -> Vec<Vec3> {
        vec![Vec3::new(v, 0.0, 0.0)]
    }

    #[test]
    fn the_memory_it_declares_is_the_history_it_allocates() {
        let n = 1000;
        let mut a = Anderson::new(AndersonParams {
            history: 7,
            safeguard: true,
        });
        a.begin_step(1e-6);
        let (zero, one) = (vec![Vec3::zeros(); n], vec![Vec3::new(1.0, 0.0, 0.0); n]);
        for k in 0..3 {
            let mut next = one.clone();
            a.accelerate(k, &mut next, &zero, &zero);
        }
        let h = &a.history;
        let vectors = h
            .delta_g
            .iter()
            .chain(&h.delta_f)
            .chain([&h.last_g, &h.last_f]);
        let bytes: usize = vectors
            .map(|v| v.capacity() * std::mem::size_of::<Vec3>())
            .sum();
        assert_eq!(bytes as u64, a.bytes_per_unknown() * n as u64);
    }

    #[test]
    fn one_difference_is_the_secant_step_and_a_grown_residual_is_rejected() {
        // G(x) = x / 2 + 1, fixed point 2.
        let mut a = Anderson::new(AndersonParams {
            history: 5,
            safeguard: true,
        });
        a.begin_step(1e-6);
        let mut next = x(1.0);
        assert!(!a.accelerate(0, &mut next, &x(0.0), &x(0.0)));
        assert_eq!(next, x(1.0), "no history yet: the plain iterate");
        let mut next = x(1.5);
        assert!(!a.accelerate(1, &mut next, &x(1.0), &x(0.0)));
        assert!((next[0].x - 2.0).abs() < 1e-12, "the secant step: {next:?}");
        // The map at the accelerated iterate gives a larger residual (3 > 0.5): rejected,
        // the plain iterate G(1) = 1.5 instead, and the history starts over.
        let mut next = x(5.0);
        assert!(a.accelerate(2, &mut next, &x(2.0), &x(1.0)));
        assert_eq!(next, x(1.5));
        let mut next = x(1.75);
        assert!(!a.accelerate(3, &mut next, &x(1.5), &x(2.0)));
        assert_eq!(next, x(1.75), "a new history has no difference yet");
    }

    #[test]
    fn at_most_sixteen_differences() {
        let spec = crate::builtin::resolve("jacobi-1+anderson:m=17");
        let err = crate::builtin::from_spec("jacobi-1+anderson:m=17")
            .err()
            .unwrap();
        assert!(
            spec.is_ok() && err.to_string().contains("at most 16"),
            "{err}"
        );
    }
}
