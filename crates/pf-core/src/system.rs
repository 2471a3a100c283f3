//! The PD global system of one time step (docs/design.md §2.8, the paper's eq. 3):
//! `A X = b(P)` with one scalar N x N matrix `A` shared by the three coordinates, `w = h^2 k`,
//! and `n_j = 1 + |N_j|` constraints containing particle j (`S_i = {i} u N_i`).
//!
//! - `selection` (Weiler 2016, the paper's case): `A = M + w sum_i S_i^T S_i`, diagonal with
//!   `A_jj = m + w n_j`; `b_j = m s_j + w sum_{i: j in S_i} P_i[j]`.
//! - `centered` (translation-invariant PD): `A_i = B_i = I - 11^T / m_i`, so
//!   `(A x)_j = m x_j + w sum_{i: j in S_i} (x_j - sum_{k in S_i} x_k / m_i)` and
//!   `b_j = m s_j + w sum_{i: j in S_i} (P_i[j] - sum_{k in S_i} P_i[k] / m_i)`; SPD with the
//!   two-hop pattern. `m_i = |S_i| + sum_{b in B_i} psi_b / m` counts the constraint's fixed
//!   boundary neighbours by their mass share: they are members of the constraint that never
//!   move, so their positions cancel from the equations and only their count remains. For a
//!   constraint away from the boundary `m_i = |S_i|` (exactly translation invariant); with
//!   `m_i = |S_i|` everywhere no constraint could push the fluid off a wall, and the container
//!   could not carry the fluid's weight.
//!
//! Products and right-hand sides are gathers over the symmetric neighbour lists (per
//! constraint means first, then per particle sums), so they need no atomics.

use std::sync::Mutex;

use rayon::prelude::*;

use crate::Vec3;
use crate::constraint::Projections;
use crate::neighbours::Neighbours;
use crate::parallel::ROW_CHUNK;

/// How the constraint terms enter the global system (docs/design.md §2.8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// `A_i = B_i = I`: the matrix is diagonal (the paper's case).
    Selection,
    /// `G_i = I - 11^T/m_i` with the boundary-aware member weight `m_i` (docs/design.md
    /// §2.8): coupled, SPD; `I - 11^T/|S_i|` for constraints without boundary neighbours.
    Centered,
}

impl Formulation {
    /// The name used in scene files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Formulation::Selection => "selection",
            Formulation::Centered => "centered",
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

/// Buffers a system reuses from one step to the next.
#[derive(Debug, Default)]
pub struct SystemBuffers {
    diagonal: Vec<f64>,
    /// `1 / m_i` per constraint (centered only).
    inv_members: Vec<f64>,
    means: Mutex<Vec<Vec3>>,
}

/// The global system of one time step, fixed while its neighbourhoods are.
pub struct GlobalSystem<'a> {
    formulation: Formulation,
    weight: f64,
    mass: f64,
    neighbours: &'a Neighbours,
    buffers: SystemBuffers,
}

impl<'a> GlobalSystem<'a> {
    /// The system for constraint weight `w = h^2 k`, particle mass `m`, the step's
    /// neighbourhoods and the boundary's Akinci `psi`; `buffers` come back from
    /// [`GlobalSystem::into_buffers`].
    pub fn new(
        formulation: Formulation,
        weight: f64,
        mass: f64,
        neighbours: &'a Neighbours,
        boundary_psi: &[f64],
        mut buffers: SystemBuffers,
    ) -> Self {
        let n = |j: usize| neighbours.constraints_of(j) as f64;
        let rows = 0..neighbours.len();
        buffers.diagonal.clear();
        buffers.inv_members.clear();
        match formulation {
            Formulation::Selection => buffers
                .diagonal
                .par_extend(rows.into_par_iter().map(|j| mass + weight * n(j))),
            Formulation::Centered => {
                buffers
                    .inv_members
                    .par_extend(rows.clone().into_par_iter().map(|i| {
                        let boundary: f64 = neighbours
                            .boundary
                            .row(i)
                            .iter()
                            .map(|&b| boundary_psi[b as usize])
                            .sum();
                        1.0 / (n(i) + boundary / mass)
                    }));
                // A_jj = m + w sum_{i: j in S_i} (1 - 1/m_i)
                let inv = &buffers.inv_members;
                buffers.diagonal.par_extend(rows.into_par_iter().map(|j| {
                    let inverse: f64 = inv[j]
                        + neighbours
                            .fluid
                            .row(j)
                            .iter()
                            .map(|&i| inv[i as usize])
                            .sum::<f64>();
                    mass + weight * (n(j) - inverse)
                }));
            }
        }
        Self {
            formulation,
            weight,
            mass,
            neighbours,
            buffers,
        }
    }

    /// Gives back the buffers for the next step.
    pub fn into_buffers(self) -> SystemBuffers {
        self.buffers
    }

    /// The formulation.
    pub fn formulation(&self) -> Formulation {
        self.formulation
    }

    /// The constraint weight `w = h^2 k`.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// The fluid particle mass `m`.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The step's neighbour lists the system is built on.
    pub fn neighbours(&self) -> &'a Neighbours {
        self.neighbours
    }

    /// Number of unknowns per coordinate (fluid particles).
    pub fn dim(&self) -> usize {
        self.buffers.diagonal.len()
    }

    /// Whether `A` is diagonal, so that `x = b / diag(A)` solves it exactly.
    pub fn is_diagonal(&self) -> bool {
        self.formulation == Formulation::Selection
    }

    /// The exact diagonal of `A`.
    pub fn diagonal(&self) -> &[f64] {
        &self.buffers.diagonal
    }

    /// 3-vector reads of one [`GlobalSystem::apply`] (docs/design.md §5.12): `n` for
    /// `selection`; for `centered` the constraint means (`n + p`, `p` the fluid pairs), their
    /// gather (`n + p`) and the iterate (`n`).
    pub fn apply_reads(&self) -> u64 {
        let (n, p) = self.size();
        match self.formulation {
            Formulation::Selection => n,
            Formulation::Centered => 3 * n + 2 * p,
        }
    }

    /// 3-vector reads of one [`GlobalSystem::rhs`] (docs/design.md §5.12): the target, the
    /// iterate, the own moves and the gathered neighbour moves (`3n + p`), and for
    /// `centered` the means and their gather besides (`2n + 2p`).
    pub fn rhs_reads(&self) -> u64 {
        let (n, p) = self.size();
        match self.formulation {
            Formulation::Selection => 3 * n + p,
            Formulation::Centered => 5 * n + 3 * p,
        }
    }

    /// Unknowns and fluid pairs (directed), as counts of reads.
    fn size(&self) -> (u64, u64) {
        let pairs = self.neighbours.fluid.indices.len();
        (self.dim() as u64, pairs as u64)
    }

    /// `sum_{k in S_i} (x + extra_i)_k / m_i` for every constraint i into `out`, where `extra`
    /// is a constraint's displacements (none for a plain product).
    fn constraint_means(&self, x: &[Vec3], extra: Option<&Projections>, out: &mut Vec<Vec3>) {
        let nb = self.neighbours;
        out.clear();
        out.par_extend((0..x.len()).into_par_iter().map(|i| {
            let mut sum = x[i] + nb.fluid.row(i).iter().map(|&k| x[k as usize]).sum::<Vec3>();
            if let Some(p) = extra.filter(|p| p.active(i)) {
                sum += p.own_move(i) + p.neighbour_moves(i, nb.fluid.count(i)).iter().sum::<Vec3>();
            }
            sum * self.buffers.inv_members[i]
        }));
    }

    /// `sum_{i: j in S_i} means_i`, the gather of per-constraint values back to particle j.
    #[inline]
    fn gather(&self, means: &[Vec3], j: usize) -> Vec3 {
        means[j]
            + self
                .neighbours
                .fluid
                .row(j)
                .iter()
                .map(|&i| means[i as usize])
                .sum::<Vec3>()
    }

    /// Runs `f` with the means buffer filled for `x` (+ `extra`).
    fn with_means<T>(
        &self,
        x: &[Vec3],
        extra: Option<&Projections>,
        f: impl FnOnce(&[Vec3]) -> T,
    ) -> T {
        let mut means = self.buffers.means.lock().unwrap_or_else(|e| e.into_inner());
        self.constraint_means(x, extra, &mut means);
        f(&means)
    }

    /// `out = A x`, a matrix-free gather.
    pub fn apply(&self, x: &[Vec3], out: &mut [Vec3]) {
        let diagonal = &self.buffers.diagonal;
        match self.formulation {
            Formulation::Selection => out
                .par_iter_mut()
                .zip(x.par_iter().zip(diagonal.par_iter()))
                .for_each(|(o, (xj, d))| *o = xj * *d),
            Formulation::Centered => self.with_means(x, None, |means| {
                let nb = self.neighbours;
                out.par_iter_mut().enumerate().for_each(|(j, o)| {
                    let n = nb.constraints_of(j) as f64;
                    *o = x[j] * self.mass + (x[j] * n - self.gather(means, j)) * self.weight;
                })
            }),
        }
    }

    /// `out = b(P) = M s + w sum_i S_i^T A_i P_i` for the inertial target `s` and the
    /// projections `proj` made from the iterate `x` (gathered per particle j over the
    /// constraints j is in). The system is affine, so `s` and `x` may equally be
    /// displacements from the step's start positions `x0`: the result is then `b - A x0`.
    pub fn rhs(&self, s: &[Vec3], x: &[Vec3], proj: &Projections, out: &mut [Vec3]) {
        let nb = self.neighbours;
        // sum_{i: j in S_i} P_i[j] = n_j x_j + own_j + the mirrored moves of the active
        // constraints j is in.
        let projected = |j: usize| -> Vec3 {
            let from_neighbours: Vec3 = nb
                .fluid
                .range(j)
                .filter(|&e| proj.active(nb.fluid.indices[e] as usize))
                .map(|e| {
                    let i = nb.fluid.indices[e] as usize;
                    proj.neighbour_move(i, (nb.mirror[e] - nb.fluid.offsets[i]) as usize)
                })
                .sum();
            x[j] * nb.constraints_of(j) as f64 + proj.own_move(j) + from_neighbours
        };
        match self.formulation {
            Formulation::Selection => out.par_iter_mut().enumerate().for_each(|(j, o)| {
                *o = s[j] * self.mass + projected(j) * self.weight;
            }),
            Formulation::Centered => self.with_means(x, Some(proj), |means| {
                out.par_iter_mut().enumerate().for_each(|(j, o)| {
                    *o = s[j] * self.mass + (projected(j) - self.gather(means, j)) * self.weight;
                })
            }),
        }
    }

    /// Appends column `k` of the centered matrix's upper triangle (rows ascending, the
    /// diagonal last) and returns its length; `acc` is a zeroed dense row buffer, left zeroed.
    fn upper_column(
        &self,
        k: usize,
        acc: &mut [f64],
        touched: &mut Vec<usize>,
        rows: &mut Vec<usize>,
        values: &mut Vec<f64>,
    ) -> usize {
        let nb = self.neighbours;
        let inv_m = &self.buffers.inv_members;
        let members = |i: usize| std::iter::once(i as u32).chain(nb.fluid.row(i).iter().copied());
        for i in members(k).map(|i| i as usize) {
            for j in members(i).map(|j| j as usize).filter(|&j| j < k) {
                // Every contribution is negative, so 0 means untouched (a contribution that
                // underflows to 0 may list j twice: the dedup below keeps one).
                if acc[j] == 0.0 {
                    touched.push(j);
                }
                acc[j] -= self.weight * inv_m[i];
            }
        }
        touched.sort_unstable();
        touched.dedup();
        for &j in touched.iter() {
            rows.push(j);
            values.push(acc[j]);
            acc[j] = 0.0;
        }
        rows.push(k);
        values.push(self.buffers.diagonal[k]);
        let count = touched.len() + 1;
        touched.clear();
        count
    }

    /// `r = b - A x`, the residual of an iterate.
    pub fn residual(&self, b: &[Vec3], x: &[Vec3], r: &mut [Vec3]) {
        self.apply(x, r);
        r.par_iter_mut()
            .zip(b.par_iter())
            .for_each(|(r, b)| *r = b - *r);
    }

    /// The upper triangle of `A` for direct solvers; for `centered`,
    /// `A_jk = -w sum_{i: j, k in S_i} 1/m_i` off the diagonal (the two-hop pattern).
    pub fn assemble_upper(&self) -> UpperCsc {
        let dim = self.dim();
        let diagonal = &self.buffers.diagonal;
        if self.formulation == Formulation::Selection {
            return UpperCsc {
                dim,
                col_ptr: (0..=dim).collect(),
                row_indices: (0..dim).collect(),
                values: diagonal.clone(),
            };
        }
        // Columns in parallel chunks; each work item keeps a dense row accumulator.
        let chunks: Vec<(Vec<usize>, Vec<usize>, Vec<f64>)> = (0..dim.div_ceil(ROW_CHUNK))
            .into_par_iter()
            .map_init(
                || (vec![0.0; dim], Vec::<usize>::new()),
                |(acc, touched), c| {
                    let mut out = (Vec::new(), Vec::new(), Vec::new());
                    for k in c * ROW_CHUNK..((c + 1) * ROW_CHUNK).min(dim) {
                        let count = self.upper_column(k, acc, touched, &mut out.1, &mut out.2);
                        out.0.push(count);
                    }
                    out
                },
            )
            .collect();
        let mut csc = UpperCsc {
            dim,
            col_ptr: vec![0],
            ..Default::default()
        };
        for (counts, rows, values) in chunks {
            for n in counts {
                let last = *csc.col_ptr.last().unwrap_or(&0);
                csc.col_ptr.push(last + n);
            }
            csc.row_indices.extend(rows);
            csc.values.extend(values);
        }
        csc
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Aabb;
    use crate::neighbours::sorted_neighbours;

    /// A jittered lattice cluster and its neighbourhoods.
    fn cluster() -> (Vec<Vec3>, Neighbours) {
        let mut rng = crate::random::Sequence::new(12345);
        let mut x: Vec<Vec3> = (0..343)
            .map(|k| {
                let lattice = Vec3::new((k % 7) as f64, (k / 7 % 7) as f64, (k / 49) as f64) * 0.05;
                lattice + rng.signed_vec() * 0.01
            })
            .collect();
        let domain = Aabb::around(&x).unwrap().expanded(0.1);
        let (_, nb, _) = sorted_neighbours(&domain, 0.1, &mut x, &mut Vec::new()).unwrap();
        (x, nb)
    }

    fn dense(csc: &UpperCsc) -> Vec<Vec<f64>> {
        let mut a = vec![vec![0.0; csc.dim]; csc.dim];
        for (c, bounds) in csc.col_ptr.windows(2).enumerate() {
            for e in bounds[0]..bounds[1] {
                let r = csc.row_indices[e];
                assert!(r <= c, "lower entry in the upper triangle");
                a[r][c] = csc.values[e];
                a[c][r] = csc.values[e];
            }
        }
        a
    }

    #[test]
    fn product_diagonal_and_assembly_agree() {
        let (x, nb) = cluster();
        for formulation in [Formulation::Selection, Formulation::Centered] {
            let sys = GlobalSystem::new(formulation, 0.2, 0.1, &nb, &[], SystemBuffers::default());
            let a = dense(&sys.assemble_upper());
            let mut ax = vec![Vec3::zeros(); x.len()];
            sys.apply(&x, &mut ax);
            for j in 0..x.len() {
                let row: Vec3 = (0..x.len()).map(|k| x[k] * a[j][k]).sum();
                assert!(
                    (row - ax[j]).norm() < 1e-12 * (1.0 + row.norm()),
                    "{formulation:?} row {j}"
                );
                assert!((a[j][j] - sys.diagonal()[j]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn rhs_of_unmoved_projections_is_a_x_plus_inertia() {
        // With P_i = S_i x, b = M s + (A - M) x for both formulations.
        let (x, nb) = cluster();
        let s: Vec<Vec3> = x.iter().map(|p| p + Vec3::new(0.0, -0.01, 0.003)).collect();
        let proj = Projections::from_edges(
            vec![None; x.len()],
            &nb.fluid,
            &vec![Vec3::repeat(f64::NAN); nb.fluid.edges()],
        );
        for formulation in [Formulation::Selection, Formulation::Centered] {
            let sys = GlobalSystem::new(formulation, 0.2, 0.1, &nb, &[], SystemBuffers::default());
            let (mut b, mut ax) = (vec![Vec3::zeros(); x.len()], vec![Vec3::zeros(); x.len()]);
            sys.rhs(&s, &x, &proj, &mut b);
            sys.apply(&x, &mut ax);
            for j in 0..x.len() {
                let expected = ax[j] + (s[j] - x[j]) * 0.1;
                assert!((b[j] - expected).norm() < 1e-12, "{formulation:?} row {j}");
            }
        }
    }

    #[test]
    fn centered_system_is_translation_invariant() {
        // Every constraint row sums to zero: sum_j (A x)_j = m sum_j x_j and
        // sum_j b_j = m sum_j s_j for any projections (momentum is exact per iteration).
        let (x, nb) = cluster();
        let sys = GlobalSystem::new(
            Formulation::Centered,
            0.2,
            0.1,
            &nb,
            &[],
            SystemBuffers::default(),
        );
        let mut ax = vec![Vec3::zeros(); x.len()];
        sys.apply(&x, &mut ax);
        let total: Vec3 = ax.iter().sum();
        let expected: Vec3 = x.iter().map(|p| p * 0.1).sum();
        assert!((total - expected).norm() < 1e-11);
        let per_edge: Vec<Vec3> = (0..nb.fluid.edges())
            .map(|e| Vec3::repeat(1e-3 * (e % 7) as f64))
            .collect();
        let proj = Projections::from_edges(
            x.iter().map(|p| Some(p * 0.01)).collect(),
            &nb.fluid,
            &per_edge,
        );
        let mut b = vec![Vec3::zeros(); x.len()];
        sys.rhs(&x, &x, &proj, &mut b);
        assert!((b.iter().sum::<Vec3>() - expected).norm() < 1e-11);
    }
}
