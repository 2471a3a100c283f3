//! The one-sided density constraint `C_i = max(rho_i/rho0 - 1, 0)` and its local projection
//! (docs/design.md §2.7, the paper's eq. 4 and section 2.2): for every constraint i, independently, the
//! positions of i and its fluid neighbours are moved along the constraint gradient,
//! `lambda = -C / (sum_j |grad_j C|^2 + eps)`, `p_j += lambda s_j grad_j C`, until
//! `C <= tolerance` or `max_iterations` updates; `s_j = 1` (plain), `s_j = n_j`
//! (SPlisHSPlasH's relaxation) or `s_j = gamma n_j` (damped). Boundary particles contribute to density but never move.

use rayon::prelude::*;

use crate::WorkCount;
use crate::activity::{Activity, Proof, Reference};
use crate::buffers::resize_near;
use crate::density::DensitySum;
#[cfg(test)]
use crate::neighbours::Csr;
use crate::neighbours::Neighbours;
use crate::parallel::ROW_CHUNK;
use crate::{CubicSpline, Vec3};

/// The step scale `s_j` of the local projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Relaxation {
    /// `s_j = 1`: a plain projection onto `C_i = 0`.
    None,
    /// `s_j = n_j = 1 + |N_j|`: SPlisHSPlasH's Projective Fluids relaxation, which compensates
    /// the averaging over the n_j constraints in the selection global step.
    NeighborCount,
    /// `s_j = gamma n_j` with `0 < gamma <= 1`: SPlisHSPlasH's relaxation, damped.
    Damped(f64),
}

/// Parameters of the local projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalProjection {
    /// The step scale.
    pub relaxation: Relaxation,
    /// Stop when `C <= tolerance`.
    pub tolerance: f64,
    /// At most this many position updates per constraint.
    pub max_iterations: usize,
    /// Regulariser of the denominator of lambda (1/m^2).
    pub epsilon: f64,
}

/// The projected positions of every constraint, kept as displacements from the iterate they
/// were projected from: `P_i[i] = X_i + own[i]`, and for the k-th fluid neighbour j of i,
/// `P_i[j] = X_j + neighbour_move(i, k)`. An inactive constraint (`C_i = 0`, most of them)
/// moves nothing and stores nothing: only the active constraints' neighbour moves are kept,
/// row after row, in one buffer per chunk of `ROW_CHUNK` constraints, so memory and traffic
/// follow the number of active constraints, not the number of neighbour pairs.
#[derive(Clone, Debug, Default)]
pub struct Projections {
    /// Displacement of each constraint's own particle (zero for an inactive constraint).
    own: Vec<Vec3>,
    /// Whether each constraint is active: a dense flag array, so that a gather over the
    /// constraints of a particle reads a few cache lines instead of every constraint's move.
    active: Vec<bool>,
    /// Where each active constraint's neighbour moves start in its chunk's buffer.
    start: Vec<u32>,
    /// The neighbour moves of the active constraints of each chunk.
    moves: Vec<Vec<Vec3>>,
    /// The work of each chunk's projections (docs/design.md §5.12).
    work: Vec<WorkCount>,
}

/// Two projections are equal when they move every particle alike; the work that produced
/// them (a step that skips the sums its proofs allow does less) is not compared.
impl PartialEq for Projections {
    fn eq(&self, other: &Self) -> bool {
        self.own == other.own
            && self.active == other.active
            && self.start == other.start
            && self.moves == other.moves
    }
}

impl Projections {
    /// Projections from every constraint's own move and per-edge neighbour moves aligned
    /// with `fluid` (the local step writes them directly).
    #[cfg(test)]
    pub(crate) fn from_edges(own: Vec<Option<Vec3>>, fluid: &Csr, per_edge: &[Vec3]) -> Self {
        let mut out = Self {
            start: vec![0; own.len()],
            moves: vec![Vec::new(); own.len().div_ceil(ROW_CHUNK)],
            work: Vec::new(),
            active: own.iter().map(Option::is_some).collect(),
            own: own.iter().map(|o| o.unwrap_or_else(Vec3::zeros)).collect(),
        };
        for i in 0..out.own.len() {
            if !out.active(i) {
                continue;
            }
            let buffer = &mut out.moves[i / ROW_CHUNK];
            out.start[i] = buffer.len() as u32;
            buffer.extend_from_slice(&per_edge[fluid.range(i)]);
        }
        out
    }

    /// The work of the local step that made these projections: its density sums, position
    /// updates and their reads (docs/design.md §5.12).
    pub fn work(&self) -> WorkCount {
        let mut total = WorkCount::default();
        for chunk in &self.work {
            total += *chunk;
        }
        total
    }

    /// Whether constraint `i` moved its particles.
    #[inline]
    pub fn active(&self, i: usize) -> bool {
        self.active[i]
    }

    /// `P_i[i] - X_i`.
    #[inline]
    pub fn own_move(&self, i: usize) -> Vec3 {
        self.own[i]
    }

    /// `P_i[j] - X_j` for the k-th fluid neighbour j of the active constraint `i`.
    #[inline]
    pub fn neighbour_move(&self, i: usize, k: usize) -> Vec3 {
        self.moves[i / ROW_CHUNK][self.start[i] as usize + k]
    }

    /// The moves of the `count` fluid neighbours of the active constraint `i`.
    #[inline]
    pub fn neighbour_moves(&self, i: usize, count: usize) -> &[Vec3] {
        let start = self.start[i] as usize;
        &self.moves[i / ROW_CHUNK][start..start + count]
    }
}

/// The fixed data a local step reads.
pub struct ConstraintSet<'a> {
    /// Fluid particle mass.
    pub mass: f64,
    /// Rest density.
    pub rest_density: f64,
    /// The kernel.
    pub kernel: &'a CubicSpline,
    /// This step's neighbourhoods.
    pub neighbours: &'a Neighbours,
    /// Boundary positions.
    pub boundary_x: &'a [Vec3],
    /// Boundary Akinci weights.
    pub psi: &'a [f64],
}

impl ConstraintSet<'_> {
    /// Projects every constraint of the iterate `x` (the local step), in parallel chunks of
    /// `ROW_CHUNK` constraints, each appending to its own buffer. `activity` follows the
    /// iterates from one local step to the next on the same neighbourhoods and skips the
    /// density sums of the constraints it proves inactive (docs/design.md §2.7.1). One
    /// activity must serve one constraint set: its state is keyed to the neighbour lists,
    /// not to the mass, the kernel or the boundary.
    pub fn project(
        &self,
        params: &LocalProjection,
        x: &[Vec3],
        activity: &mut Activity,
        out: &mut Projections,
    ) {
        activity.follow(self.neighbours, self.psi, x);
        let (proof, references) =
            activity.split(self.kernel, self.mass, self.rest_density, params.tolerance);
        let n = x.len();
        out.own.resize(n, Vec3::zeros());
        out.active.resize(n, false);
        out.start.resize(n, 0);
        out.moves.resize_with(n.div_ceil(ROW_CHUNK), Vec::new);
        out.work.resize(n.div_ceil(ROW_CHUNK), WorkCount::default());
        out.own
            .par_chunks_mut(ROW_CHUNK)
            .zip(out.active.par_chunks_mut(ROW_CHUNK))
            .zip(out.start.par_chunks_mut(ROW_CHUNK))
            .zip(out.moves.par_iter_mut().zip(out.work.par_iter_mut()))
            .zip(references.par_chunks_mut(ROW_CHUNK))
            .enumerate()
            .for_each_init(
                Vec::new,
                |grad, (c, ((((own, active), start), (moves, work)), refs))| {
                    moves.clear();
                    *work = WorkCount::default();
                    let rows = own.iter_mut().zip(active).zip(start).zip(refs);
                    for (k, (((own, active), start), reference)) in rows.enumerate() {
                        *start = moves.len() as u32;
                        let i = c * ROW_CHUNK + k;
                        let known = (&proof, reference);
                        let scratch = (&mut *moves, &mut *grad, &mut *work);
                        let moved = self.project_one(params, i, x, known, scratch);
                        *active = moved.is_some();
                        *own = moved.unwrap_or_else(Vec3::zeros);
                    }
                },
            );
    }

    /// `rho` at `pi` with the boundary neighbours `boundary` and the fluid neighbours `fluid`,
    /// the k-th of them (particle j) at `neighbour(k, j)` (docs/design.md §2.7's density sum).
    #[inline]
    fn density_at(
        &self,
        pi: &Vec3,
        fluid: &[u32],
        boundary: &[u32],
        neighbour: impl Fn(usize, usize) -> Vec3,
    ) -> f64 {
        let sum = DensitySum {
            kernel: self.kernel,
            mass: self.mass,
            boundary_x: self.boundary_x,
            psi: self.psi,
        };
        sum.at(pi, fluid, boundary, neighbour)
    }

    /// Projects constraint `i`: returns the displacement of i, or `None` when the constraint
    /// is inactive (proved so from its reference by `proof`, or by its density sum, which
    /// then becomes the reference); when active, appends the displacements of its fluid
    /// neighbours to `moves`. `grad` is scratch; `work` counts what it did.
    fn project_one(
        &self,
        params: &LocalProjection,
        i: usize,
        x: &[Vec3],
        (proof, reference): (&Proof, &mut Reference),
        (moves, grad, work): (&mut Vec<Vec3>, &mut Vec<Vec3>, &mut WorkCount),
    ) -> Option<Vec3> {
        let nb = self.neighbours;
        let fluid = nb.fluid.row(i);
        let boundary = nb.boundary.row(i);
        let violation = |rho: f64| (rho / self.rest_density - 1.0).max(0.0);
        let xi = x[i];
        // Most constraints are inactive: their density alone decides, without gradients.
        let row_path = proof.row_path(fluid);
        if proof.proves_inactive(i, fluid.len(), reference, row_path) {
            return None;
        }
        let row = (fluid.len() + boundary.len()) as u64;
        work.density_sums += 1;
        work.density_terms += row;
        work.local_reads += row;
        let rho = self.density_at(&xi, fluid, boundary, |_, j| x[j]);
        *reference = proof.reference(i, rho, row_path);
        let mut c = violation(rho);
        if c <= params.tolerance {
            return None;
        }
        let scale = |j: usize| match params.relaxation {
            Relaxation::None => 1.0,
            Relaxation::NeighborCount => nb.constraints_of(j) as f64,
            Relaxation::Damped(gamma) => gamma * nb.constraints_of(j) as f64,
        };
        let volume = self.mass / self.rest_density;
        let base = moves.len();
        resize_near(moves, base + fluid.len(), Vec3::zeros());
        work.moves_written += fluid.len() as u64;
        let disp = &mut moves[base..];
        grad.resize(fluid.len(), Vec3::zeros());
        let mut own = Vec3::zeros();
        for update in 1..=params.max_iterations {
            // grad_j C = -(m/rho0) grad W_ij for a neighbour, and minus their sum (with the
            // boundary's psi/rho0 weights) for i itself.
            let pi = xi + own;
            let mut grad_i = Vec3::zeros();
            let mut norm2 = 0.0;
            for ((&j, d), g) in fluid.iter().zip(disp.iter()).zip(grad.iter_mut()) {
                let gw = self.kernel.grad(&(pi - (x[j as usize] + d)));
                *g = -volume * gw;
                norm2 += g.norm_squared();
                grad_i += volume * gw;
            }
            for &b in boundary {
                let gw = self.kernel.grad(&(pi - self.boundary_x[b as usize]));
                grad_i += (self.psi[b as usize] / self.rest_density) * gw;
            }
            work.projection_updates += 1;
            work.update_terms += fluid.len() as u64;
            work.local_reads += row + fluid.len() as u64;
            let lambda = -c / (grad_i.norm_squared() + norm2 + params.epsilon);
            own += (lambda * scale(i)) * grad_i;
            for ((&j, d), g) in fluid.iter().zip(disp.iter_mut()).zip(grad.iter()) {
                *d += (lambda * scale(j as usize)) * g;
            }
            if update == params.max_iterations {
                break;
            }
            work.density_sums += 1;
            work.density_terms += row;
            work.local_reads += row;
            let rho = self.density_at(&(xi + own), fluid, boundary, |k, j| x[j] + disp[k]);
            c = violation(rho);
            if c <= params.tolerance {
                break;
            }
        }
        Some(own)
    }
}
