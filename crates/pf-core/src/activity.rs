//! Proofs that a density constraint is inactive without its density sum (docs/design.md
//! §2.7.1). Within a step the neighbour lists are fixed, and `W` is `L`-Lipschitz in the
//! distance ([`CubicSpline::lipschitz`]). If particle i's iterate has moved along a path
//! of length `P_i - P_i'` since constraint i's density `rho_i'` was summed, and each
//! neighbour j's along `P_j - P_j'`, then
//!
//! `rho_i <= rho_i' + L (m (|N_i| (P_i - P_i') + sum_j (P_j - P_j')) + Psi_i (P_i - P_i'))`,
//! with `Psi_i = sum_b psi_b`. When that bound, with a margin for round-off, stays at or under
//! `rho0 (1 + tolerance)`, the constraint is inactive, and the local step skips its sum. The
//! decision, and so every result, is the one the sum would have given.

use rayon::prelude::*;

use crate::neighbours::Neighbours;
use crate::{CubicSpline, Vec3};

/// Relative slack on the bound's increment.
const SLACK: f64 = 1e-9;

/// The round-off of a path difference relative to the paths themselves: the differences
/// are taken between running sums (of up to a few thousand moves each, and of the
/// neighbours' paths) that grow through the step, so their error scales with the sums.
const CANCELLATION: f64 = 1e-10;

/// Margin under the activity limit, relative to the rest density, for the round-off of the
/// density sums (each is within about 1e-14 of its exact value).
const MARGIN: f64 = 1e-11;

/// A constraint's density when it was last summed, and the paths then: the particle's own,
/// and its fluid neighbours' summed.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reference {
    rho: f64,
    own_path: f64,
    row_path: f64,
}

impl Reference {
    /// No density known: nothing can be proved.
    const NONE: Self = Self {
        rho: f64::INFINITY,
        own_path: 0.0,
        row_path: 0.0,
    };
}

/// The state of the proofs over the local steps on one set of neighbourhoods.
#[derive(Clone, Debug, Default)]
pub struct Activity {
    /// The [`Neighbours::generation`] the state is for.
    generation: u64,
    /// The iterate the last local step projected.
    last: Vec<Vec3>,
    /// Length of each particle's path through the iterates since the first local step on
    /// these neighbourhoods.
    path: Vec<f64>,
    /// Whether an iterate has been followed since the start (until then every path is 0).
    moved: bool,
    /// Each constraint's reference.
    references: Vec<Reference>,
    /// `Psi_i`, the summed `psi` of each constraint's boundary neighbours.
    boundary_weight: Vec<f64>,
}

impl Activity {
    /// Follows the iterate to `x`: on new neighbourhoods (another search) it starts over,
    /// with no density known and every path 0; otherwise it adds each particle's move since
    /// the last call to its path.
    pub(crate) fn follow(&mut self, neighbours: &Neighbours, psi: &[f64], x: &[Vec3]) {
        if self.generation != neighbours.generation() || self.last.len() != x.len() {
            self.begin(neighbours, psi, x);
            return;
        }
        self.last
            .par_iter_mut()
            .zip(self.path.par_iter_mut())
            .zip(x.par_iter())
            .for_each(|((last, path), x)| {
                *path += (x - *last).norm();
                *last = *x;
            });
        self.moved = true;
    }

    /// Starts over at the iterate `x` on `neighbours` (boundary weights `psi`).
    fn begin(&mut self, neighbours: &Neighbours, psi: &[f64], x: &[Vec3]) {
        let n = x.len();
        self.generation = neighbours.generation();
        self.last.clear();
        self.last.extend_from_slice(x);
        self.path.clear();
        self.path.resize(n, 0.0);
        self.moved = false;
        self.references.clear();
        self.references.resize(n, Reference::NONE);
        let boundary = neighbours.boundary();
        self.boundary_weight.clear();
        self.boundary_weight
            .par_extend((0..n).into_par_iter().map(|i| {
                boundary
                    .row(i)
                    .iter()
                    .map(|&b| psi[b as usize])
                    .sum::<f64>()
            }));
    }

    /// The read-only part of the proofs for a local step of a fluid of mass `mass`, rest
    /// density `rest_density` and projection tolerance `tolerance`, and the references to
    /// update.
    pub(crate) fn split(
        &mut self,
        kernel: &CubicSpline,
        mass: f64,
        rest_density: f64,
        tolerance: f64,
    ) -> (Proof<'_>, &mut [Reference]) {
        let proof = Proof {
            path: &self.path,
            moved: self.moved,
            boundary_weight: &self.boundary_weight,
            lipschitz: kernel.lipschitz(),
            mass,
            limit: rest_density * (1.0 + tolerance) - MARGIN * rest_density,
        };
        (proof, &mut self.references)
    }
}

/// What a local step reads to prove its constraints inactive.
pub(crate) struct Proof<'a> {
    path: &'a [f64],
    moved: bool,
    boundary_weight: &'a [f64],
    lipschitz: f64,
    mass: f64,
    /// The largest density bound that proves inactivity, margin taken off.
    limit: f64,
}

impl Proof<'_> {
    /// The summed paths of the particles of `row` (0 before any move).
    #[inline]
    pub(crate) fn row_path(&self, row: &[u32]) -> f64 {
        if !self.moved {
            return 0.0;
        }
        row.iter().map(|&j| self.path[j as usize]).sum()
    }

    /// Whether `reference` proves constraint `i`, of `count` fluid neighbours whose paths sum
    /// to `row_path`, inactive now.
    #[inline]
    pub(crate) fn proves_inactive(
        &self,
        i: usize,
        count: usize,
        reference: &Reference,
        row_path: f64,
    ) -> bool {
        let increment = |own: f64, others: f64| {
            let fluid = self.mass * (count as f64 * own + others);
            self.lipschitz * (fluid + self.boundary_weight[i] * own)
        };
        let own = self.path[i] - reference.own_path;
        let others = row_path - reference.row_path;
        let round_off = CANCELLATION * increment(self.path[i], row_path);
        reference.rho + increment(own, others) * (1.0 + SLACK) + round_off <= self.limit
    }

    /// The reference of constraint `i` summed now to `rho`, its neighbours' paths to
    /// `row_path`.
    #[inline]
    pub(crate) fn reference(&self, i: usize, rho: f64, row_path: f64) -> Reference {
        Reference {
            rho,
            own_path: self.path[i],
            row_path,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Aabb;
    use crate::density::DensitySum;
    use crate::neighbours::sorted_neighbours;
    use crate::random::Sequence;

    /// A compressed lattice block (spacing 0.9 of the rest spacing) with a floor of boundary
    /// particles, its lists and the boundary's psi.
    fn block() -> (Vec<Vec3>, Vec<Vec3>, Neighbours, Vec<f64>, CubicSpline) {
        let r = 0.025;
        let kernel = CubicSpline::new(4.0 * r);
        let mut fluid: Vec<Vec3> = (0..512)
            .map(|k| Vec3::new((k % 8) as f64, (k / 8 % 8) as f64 + 1.0, (k / 64) as f64) * 1.8 * r)
            .collect();
        let mut floor: Vec<Vec3> = (0..400)
            .map(|k| Vec3::new((k % 20) as f64 - 6.0, 0.0, (k / 20) as f64 - 6.0) * r)
            .collect();
        let domain = Aabb::new(Vec3::repeat(-0.5), Vec3::repeat(0.8));
        let (search, nb, _) =
            sorted_neighbours(&domain, kernel.support(), &mut fluid, &mut floor).unwrap();
        let psi = crate::density::boundary_psi(&search, &floor, 1000.0, &kernel);
        (fluid, floor, nb, psi, kernel)
    }

    #[test]
    fn proofs_hold_over_random_iterates_and_prove_only_inactive_constraints() {
        let (x0, floor, nb, psi, kernel) = block();
        let mass = 1000.0 * (2.0f64 * 0.025).powi(3);
        let sum = DensitySum {
            kernel: &kernel,
            mass,
            boundary_x: &floor,
            psi: &psi,
        };
        let rho = |x: &[Vec3], i: usize| {
            sum.at(&x[i], nb.fluid().row(i), nb.boundary().row(i), |_, j| x[j])
        };
        let first: Vec<f64> = (0..x0.len()).map(|i| rho(&x0, i)).collect();
        // The rest density at the median, so that half the constraints start active.
        let mut sorted = first.clone();
        sorted.sort_by(f64::total_cmp);
        let (rest, tolerance) = (sorted[sorted.len() / 2], 1e-3);
        let mut activity = Activity::default();
        activity.follow(&nb, &psi, &x0);
        let (proof, refs) = activity.split(&kernel, mass, rest, tolerance);
        for (i, r) in refs.iter_mut().enumerate() {
            *r = proof.reference(i, first[i], proof.row_path(nb.fluid().row(i)));
        }
        let mut positions = x0.clone();
        let (mut d, mut rng) = (vec![Vec3::zeros(); x0.len()], Sequence::new(5));
        let (mut proved, mut unproved) = (0, 0);
        for pass in 1..=6 {
            for di in d.iter_mut() {
                *di += Vec3::new(rng.unit(), rng.unit(), rng.unit()).map(|c| c - 0.5) * 2e-4;
            }
            for ((p, x), d) in positions.iter_mut().zip(&x0).zip(&d) {
                *p = x + d;
            }
            activity.follow(&nb, &psi, &positions);
            let (proof, refs) = activity.split(&kernel, mass, rest, tolerance);
            for (i, reference) in refs.iter().enumerate() {
                let row = nb.fluid().row(i);
                let (now, others) = (rho(&positions, i), proof.row_path(row));
                let own = proof.path[i];
                let bound = proof.lipschitz
                    * (mass * (row.len() as f64 * own + others) + proof.boundary_weight[i] * own);
                assert!(
                    (now - first[i]).abs() <= bound,
                    "pass {pass}, constraint {i}: |{now} - {}| > {bound}",
                    first[i]
                );
                if proof.proves_inactive(i, row.len(), reference, others) {
                    assert!(
                        now / rest - 1.0 <= tolerance,
                        "pass {pass}: {i} proved, active"
                    );
                    proved += 1;
                } else {
                    unproved += 1;
                }
            }
        }
        assert!(
            proved > 0 && unproved > 0,
            "{proved} proved, {unproved} not"
        );
    }
}
