//! The PD global system of one time step (DESIGN 2, the paper's eq. 3):
//! `A X = b(P)` with one scalar N x N matrix `A` shared by the three coordinates.
//! `selection` (Weiler 2016, the paper's case): `A = M + w sum_i S_i^T S_i`, diagonal with
//! `A_jj = m_j + w n_j`, and `b_j = m_j s_j + w sum_{i: j in S_i} P_i[j]`, where `w = h^2 k`.
//! Products and right-hand sides are gathers over the symmetric neighbour lists.

use rayon::prelude::*;

use crate::Vec3;
use crate::constraint::Projections;
use crate::neighbours::Neighbours;
use crate::solver::{GlobalSolver, InnerStats, SolveError};

/// How the constraint terms enter the global system (DESIGN 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// `A_i = B_i = I`: the matrix is diagonal (the paper's case).
    Selection,
}

impl Formulation {
    /// The name used in scene files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Formulation::Selection => "selection",
        }
    }
}

/// The upper triangle of the scalar matrix `A` in compressed sparse column form
/// (column `c` holds rows `row_indices[col_ptr[c]..col_ptr[c + 1]]`, ascending).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct UpperCsc {
    /// Matrix dimension.
    pub dim: usize,
    /// Column starts.
    pub col_ptr: Vec<usize>,
    /// Row of each stored value.
    pub row_indices: Vec<usize>,
    /// The stored values.
    pub values: Vec<f64>,
}

/// The global system of one time step, fixed while its neighbourhoods are.
pub struct GlobalSystem<'a> {
    formulation: Formulation,
    weight: f64,
    mass: f64,
    neighbours: &'a Neighbours,
    diagonal: Vec<f64>,
}

impl<'a> GlobalSystem<'a> {
    /// The system for constraint weight `w = h^2 k`, particle mass `m` and the step's
    /// neighbourhoods; `diagonal` is a reused buffer (see [`GlobalSystem::into_buffer`]).
    pub fn new(
        formulation: Formulation,
        weight: f64,
        mass: f64,
        neighbours: &'a Neighbours,
        mut diagonal: Vec<f64>,
    ) -> Self {
        diagonal.clear();
        diagonal.par_extend(
            (0..neighbours.len())
                .into_par_iter()
                .map(|j| mass + weight * neighbours.constraints_of(j) as f64),
        );
        Self {
            formulation,
            weight,
            mass,
            neighbours,
            diagonal,
        }
    }

    /// Gives back the diagonal buffer for the next step.
    pub fn into_buffer(self) -> Vec<f64> {
        self.diagonal
    }

    /// The formulation.
    pub fn formulation(&self) -> Formulation {
        self.formulation
    }

    /// Number of unknowns per coordinate (fluid particles).
    pub fn dim(&self) -> usize {
        self.diagonal.len()
    }

    /// Whether `A` is diagonal, so that `x = b / diag(A)` solves it exactly.
    pub fn is_diagonal(&self) -> bool {
        matches!(self.formulation, Formulation::Selection)
    }

    /// The exact diagonal of `A`.
    pub fn diagonal(&self) -> &[f64] {
        &self.diagonal
    }

    /// `out = A x`, a matrix-free gather.
    pub fn apply(&self, x: &[Vec3], out: &mut [Vec3]) {
        match self.formulation {
            Formulation::Selection => out
                .par_iter_mut()
                .zip(x.par_iter().zip(self.diagonal.par_iter()))
                .for_each(|(o, (xj, d))| *o = xj * *d),
        }
    }

    /// `out = b(P) = M s + w sum_i S_i^T P_i` for the inertial target `s` and the projections
    /// `proj` made from the iterate `x` (gathered per particle j over the constraints j is in).
    /// The system is affine, so `s` and `x` may equally be displacements from the step's
    /// start positions `x0`: the result is then `b - A x0`.
    pub fn rhs(&self, s: &[Vec3], x: &[Vec3], proj: &Projections, out: &mut [Vec3]) {
        let nb = self.neighbours;
        match self.formulation {
            Formulation::Selection => out.par_iter_mut().enumerate().for_each(|(j, o)| {
                let from_neighbours: Vec3 = nb
                    .fluid
                    .range(j)
                    .map(|e| proj.neighbour[nb.mirror[e] as usize])
                    .sum();
                let projected = x[j] * nb.constraints_of(j) as f64 + proj.own[j] + from_neighbours;
                *o = s[j] * self.mass + projected * self.weight;
            }),
        }
    }

    /// `r = b - A x`, the residual of an iterate.
    pub fn residual(&self, b: &[Vec3], x: &[Vec3], r: &mut [Vec3]) {
        self.apply(x, r);
        r.par_iter_mut()
            .zip(b.par_iter())
            .for_each(|(r, b)| *r = b - *r);
    }

    /// The upper triangle of `A` for direct solvers.
    pub fn assemble_upper(&self) -> UpperCsc {
        let dim = self.dim();
        match self.formulation {
            Formulation::Selection => UpperCsc {
                dim,
                col_ptr: (0..=dim).collect(),
                row_indices: (0..dim).collect(),
                values: self.diagonal.clone(),
            },
        }
    }
}

/// The exact solve of a diagonal system, `x_j = b_j / A_jj` (the `selection` formulation).
#[derive(Clone, Copy, Debug, Default)]
pub struct DiagonalSolve;

impl GlobalSolver for DiagonalSolve {
    fn prepare(&mut self, system: &GlobalSystem) -> Result<(), SolveError> {
        if system.is_diagonal() {
            Ok(())
        } else {
            Err(SolveError::NotDiagonal(system.formulation().name()))
        }
    }

    fn solve(
        &mut self,
        system: &GlobalSystem,
        b: &[Vec3],
        x: &mut [Vec3],
    ) -> Result<InnerStats, SolveError> {
        x.par_iter_mut()
            .zip(b.par_iter().zip(system.diagonal().par_iter()))
            .for_each(|(x, (b, d))| *x = b / *d);
        Ok(InnerStats {
            iterations: 1,
            residual: 0.0,
        })
    }
}
