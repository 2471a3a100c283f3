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
/// `P_i[j] = X_j + neighbour[e]`.
#[derive(Clone, Debug, Default)]
pub struct Projections {
    /// Displacement of each constraint's own particle.
    pub own: Vec<Vec3>,
    /// Displacement of each neighbour in each constraint, aligned with the fluid CSR edges.
    pub neighbour: Vec<Vec3>,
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
        out.own.resize(x.len(), Vec3::zeros());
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

    /// Projects constraint `i`: writes the displacements of i (`own`) and of its neighbours
    /// (`disp`), using `grad` as scratch.
    fn project_one(
        &self,
        params: &LocalProjection,
        i: usize,
        x: &[Vec3],
        own: &mut Vec3,
        disp: &mut [Vec3],
        grad: &mut Vec<Vec3>,
    ) {
        let nb = self.neighbours;
        let fluid = nb.fluid.row(i);
        let boundary = nb.boundary.row(i);
        *own = Vec3::zeros();
        disp.fill(Vec3::zeros());
        grad.clear();
        grad.resize(fluid.len(), Vec3::zeros());
        let scale = |j: usize| match params.relaxation {
            Relaxation::None => 1.0,
            Relaxation::NeighborCount => nb.constraints_of(j) as f64,
        };
        let volume = self.mass / self.rest_density;
        let xi = x[i];
        for _ in 0..params.max_iterations {
            let pi = xi + *own;
            let mut rho = self.mass * self.kernel.w_zero();
            let mut grad_i = Vec3::zeros();
            for (k, &j) in fluid.iter().enumerate() {
                let (w, gw) = self
                    .kernel
                    .value_and_grad(&(pi - (x[j as usize] + disp[k])));
                rho += self.mass * w;
                grad[k] = -volume * gw;
                grad_i += volume * gw;
            }
            for &b in boundary {
                let psi = self.psi[b as usize];
                let (w, gw) = self
                    .kernel
                    .value_and_grad(&(pi - self.boundary_x[b as usize]));
                rho += psi * w;
                grad_i += (psi / self.rest_density) * gw;
            }
            let c = (rho / self.rest_density - 1.0).max(0.0);
            if c <= params.tolerance {
                return;
            }
            let norm2 = grad_i.norm_squared() + grad.iter().map(|g| g.norm_squared()).sum::<f64>();
            let lambda = -c / (norm2 + params.epsilon);
            *own += (lambda * scale(i)) * grad_i;
            for (k, &j) in fluid.iter().enumerate() {
                disp[k] += (lambda * scale(j as usize)) * grad[k];
            }
        }
    }
}
