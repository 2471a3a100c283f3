//! The one-sided density constraint `C_i = max(rho_i/rho0 - 1, 0)` and its local projection
//! (DESIGN 2, the paper's eq. 4 and section 2.2): for every constraint i, independently, the
//! positions of i and its fluid neighbours are moved along the constraint gradient,
//! `lambda = -C / (sum_j |grad_j C|^2 + eps)`, `p_j += lambda s_j grad_j C`, until
//! `C <= tolerance` or `max_iterations` updates; `s_j = 1` (plain) or `s_j = n_j`
//! (SPlisHSPlasH's relaxation). Boundary particles contribute to density but never move.

use crate::neighbours::Neighbours;
use crate::parallel::for_each_row_mut;
use crate::{CubicSpline, Vec3};

/// The step scale `s_j` of the local projection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relaxation {
    /// `s_j = 1`: a plain projection onto `C_i = 0`.
    None,
    /// `s_j = n_j = 1 + |N_j|`: SPlisHSPlasH's Projective Fluids relaxation, which compensates
    /// the averaging over the n_j constraints in the selection global step.
    NeighborCount,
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
/// were projected from: `P_i[i] = X_i + own[i]`, and for the edge `e` from i to neighbour j,
/// `P_i[j] = X_j + neighbour[e]`. An inactive constraint (`C_i = 0`, most of them) moves
/// nothing: its `own` is `None` and its row of `neighbour` is not written, so a pass costs
/// memory traffic only for the constraints that act.
#[derive(Clone, Debug, Default)]
pub struct Projections {
    /// Displacement of each constraint's own particle; `None` for an inactive constraint.
    pub own: Vec<Option<Vec3>>,
    /// Displacement of each neighbour in each constraint, aligned with the fluid CSR edges;
    /// read only for active constraints.
    pub neighbour: Vec<Vec3>,
}

impl Projections {
    /// Whether constraint `i` moved its particles.
    #[inline]
    pub fn active(&self, i: usize) -> bool {
        self.own[i].is_some()
    }

    /// `P_i[i] - X_i`.
    #[inline]
    pub fn own_move(&self, i: usize) -> Vec3 {
        self.own[i].unwrap_or_else(Vec3::zeros)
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
    /// Projects every constraint of the iterate `x` (the local step), in parallel.
    pub fn project(&self, params: &LocalProjection, x: &[Vec3], out: &mut Projections) {
        out.own.resize(x.len(), None);
        out.neighbour
            .resize(self.neighbours.fluid.edges(), Vec3::zeros());
        for_each_row_mut(
            &self.neighbours.fluid.offsets,
            &mut out.own,
            &mut out.neighbour,
            Vec::new,
            |i, own, disp, grad: &mut Vec<Vec3>| self.project_one(params, i, x, own, disp, grad),
        );
    }

    /// `rho` at `pi` with the boundary neighbours `boundary` and the fluid neighbours `fluid`,
    /// the k-th of them (particle j) at `neighbour(k, j)` (DESIGN 2's density sum).
    #[inline]
    fn density_at(
        &self,
        pi: &Vec3,
        fluid: &[u32],
        boundary: &[u32],
        neighbour: impl Fn(usize, usize) -> Vec3,
    ) -> f64 {
        let fluid_sum: f64 = fluid
            .iter()
            .enumerate()
            .map(|(k, &j)| self.kernel.w((pi - neighbour(k, j as usize)).norm()))
            .sum();
        let boundary_sum: f64 = boundary
            .iter()
            .map(|&b| {
                let b = b as usize;
                self.psi[b] * self.kernel.w((pi - self.boundary_x[b]).norm())
            })
            .sum();
        self.mass * (self.kernel.w_zero() + fluid_sum) + boundary_sum
    }

    /// Projects constraint `i`: writes the displacements of i (`own`, `None` when inactive)
    /// and, when active, of its neighbours (`disp`), using `grad` as scratch.
    fn project_one(
        &self,
        params: &LocalProjection,
        i: usize,
        x: &[Vec3],
        own: &mut Option<Vec3>,
        disp: &mut [Vec3],
        grad: &mut Vec<Vec3>,
    ) {
        let nb = self.neighbours;
        let fluid = nb.fluid.row(i);
        let boundary = nb.boundary.row(i);
        *own = None;
        let scale = |j: usize| match params.relaxation {
            Relaxation::None => 1.0,
            Relaxation::NeighborCount => nb.constraints_of(j) as f64,
        };
        let volume = self.mass / self.rest_density;
        let xi = x[i];
        // Most constraints are inactive: their density alone decides, without gradients.
        let mut rho = self.density_at(&xi, fluid, boundary, |_, j| x[j]);
        for update in 1..=params.max_iterations {
            let c = (rho / self.rest_density - 1.0).max(0.0);
            if c <= params.tolerance {
                return;
            }
            let own = own.get_or_insert_with(|| {
                disp.fill(Vec3::zeros());
                grad.resize(fluid.len(), Vec3::zeros());
                Vec3::zeros()
            });
            // grad_j C = -(m/rho0) grad W_ij for a neighbour, and minus their sum (with the
            // boundary's psi/rho0 weights) for i itself.
            let pi = xi + *own;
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
            let lambda = -c / (grad_i.norm_squared() + norm2 + params.epsilon);
            *own += (lambda * scale(i)) * grad_i;
            for ((&j, d), g) in fluid.iter().zip(disp.iter_mut()).zip(grad.iter()) {
                *d += (lambda * scale(j as usize)) * g;
            }
            if update < params.max_iterations {
                rho = self.density_at(&(xi + *own), fluid, boundary, |k, j| x[j] + disp[k]);
            }
        }
    }
}
