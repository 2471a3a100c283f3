//! Sparse LDL^T with faer's low-level `sparse::linalg::cholesky` API (docs/design.md §3): the upper
//! triangle is assembled once per time step, analysed symbolically with AMD (the analysis is
//! kept when the pattern repeats), factorised numerically once per step in the current rayon
//! pool, then each outer iteration does one in-place solve with the three right-hand sides.
//! A factor predicted to exceed the memory budget is refused before any numeric work.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LdltRef, SymbolicCholesky, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, Mat, Par, Side};
use pf_core::system::UpperCsc;
use pf_core::{
    GlobalSolver, GlobalSystem, InnerStats, PrepareContext, PrepareStats, SolveError, Vec3,
};

/// The LDL^T backend and what it keeps between solves.
pub struct Ldlt {
    budget_bytes: usize,
    matrix: UpperCsc,
    symbolic: Option<SymbolicCholesky<usize>>,
    factor: Vec<f64>,
    rhs: Mat<f64>,
    memory: Option<(StackReq, MemBuffer)>,
}

impl std::fmt::Debug for Ldlt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ldlt")
            .field("budget_bytes", &self.budget_bytes)
            .field("factor_entries", &self.factor.len())
            .finish()
    }
}

use crate::spec::{BackendEntry, Bound, Interval, Param, Range};

/// The backend's name in specs and errors.
const NAME: &str = "ldlt";

/// The `ldlt` backend.
pub const ENTRY: BackendEntry = BackendEntry::new(
    NAME,
    "faer sparse LDL^T: AMD analysis and factorisation once per step, one solve per outer iteration",
    &[Param::new(
        "budget_mib",
        "4096",
        "refuse a factor (plus workspace) predicted to need more memory (MiB)",
        Range::Number(Interval {
            min: Bound::Open(0.0),
            max: Bound::Unbounded,
        }),
    )],
    |part| Ok(Box::new(Ldlt::new(part.number("budget_mib")?))),
);

/// A failure of faer in `stage`, kept as the error's source.
fn failed(stage: &'static str, e: impl std::error::Error + Send + Sync + 'static) -> SolveError {
    SolveError::Backend {
        backend: NAME,
        stage,
        source: Box::new(e),
    }
}

impl Ldlt {
    /// An LDL^T backend refusing factors larger than `budget_mib` MiB.
    pub fn new(budget_mib: f64) -> Self {
        Self {
            budget_bytes: (budget_mib * 1024.0 * 1024.0) as usize,
            matrix: UpperCsc::default(),
            symbolic: None,
            factor: Vec::new(),
            rhs: Mat::new(),
            memory: None,
        }
    }

    fn pattern(m: &UpperCsc) -> SymbolicSparseColMatRef<'_, usize> {
        SymbolicSparseColMatRef::new_checked(m.dim, m.dim, &m.col_ptr, None, &m.row_indices)
    }
}

/// The bytes a factorisation holds (docs/design.md §3.2): L's values with at most one row
/// index each (the simplicial layout; a supernodal factor stores fewer) and its column
/// starts, the assembled upper triangle `A`, the AMD permutation and its inverse, the three
/// right-hand sides and faer's workspace.
fn memory_need(symbolic: &SymbolicCholesky<usize>, a: &UpperCsc, req: StackReq) -> usize {
    let (real, index) = (size_of::<f64>(), size_of::<usize>());
    let n = a.dim;
    let factor = symbolic.len_val() * (real + index) + (n + 1) * index;
    let matrix = a.values.len() * (real + index) + (n + 1) * index;
    factor + matrix + 2 * n * index + 3 * n * real + req.size_bytes()
}

/// A work stack of at least `req`, reusing `memory` while it is large enough.
fn stack(
    memory: &mut Option<(StackReq, MemBuffer)>,
    req: StackReq,
) -> Result<&mut MemStack, SolveError> {
    let big_enough = memory.as_ref().is_some_and(|(have, _)| {
        have.size_bytes() >= req.size_bytes() && have.align_bytes() >= req.align_bytes()
    });
    if !big_enough {
        *memory = Some((
            req,
            MemBuffer::try_new(req).map_err(|e| failed("workspace", e))?,
        ));
    }
    let (_, buffer) = memory.as_mut().expect("allocated above");
    Ok(MemStack::new(buffer))
}

impl GlobalSolver for Ldlt {
    fn prepare(&mut self, context: &PrepareContext<'_>) -> Result<PrepareStats, SolveError> {
        let matrix = context.system().assemble_upper();
        let reuse = self.symbolic.is_some()
            && matrix.col_ptr == self.matrix.col_ptr
            && matrix.row_indices == self.matrix.row_indices;
        self.matrix = matrix;
        if !reuse {
            self.symbolic = None;
            let analysed = factorize_symbolic_cholesky(
                Self::pattern(&self.matrix),
                Side::Upper,
                SymmetricOrdering::Amd,
                CholeskySymbolicParams::default(),
            )
            .map_err(|e| failed("symbolic analysis", e))?;
            self.symbolic = Some(analysed);
        }
        let Self {
            matrix,
            symbolic,
            factor,
            rhs,
            memory,
            budget_bytes,
        } = self;
        let symbolic = symbolic.as_ref().expect("analysed above");
        let par = Par::rayon(0);
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_ldlt_scratch::<f64>(par, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(3, Par::Seq),
        ]);
        let bytes = memory_need(symbolic, matrix, req);
        if bytes > *budget_bytes {
            return Err(SolveError::OverBudget {
                backend: NAME,
                unknowns: matrix.dim,
                need_mib: bytes as f64 / 1048576.0,
                budget_mib: *budget_bytes as f64 / 1048576.0,
            });
        }
        factor.clear();
        factor.resize(symbolic.len_val(), 0.0);
        let a = SparseColMatRef::new(Self::pattern(matrix), &matrix.values);
        symbolic
            .factorize_numeric_ldlt::<f64>(
                factor,
                a,
                Side::Upper,
                LdltRegularization::default(),
                par,
                stack(memory, req)?,
                Default::default(),
            )
            .map_err(|e| failed("numeric factorisation", e))?;
        if rhs.nrows() != matrix.dim {
            *rhs = Mat::zeros(matrix.dim, 3);
        }
        // The assembly reads the matrix; a factorisation with `nnz(L)` entries over `n`
        // columns reads at least `nnz(L)^2 / n` (docs/design.md §5.12).
        let entries = factor.len() as u64;
        let columns = (matrix.dim as u64).max(1);
        Ok(PrepareStats {
            factor_entries: factor.len(),
            symbolic_reused: reuse,
            reads: matrix.values.len() as u64 + entries * entries / columns,
        })
    }

    fn solve(
        &mut self,
        _system: &GlobalSystem,
        b: &[Vec3],
        x: &mut [Vec3],
    ) -> Result<InnerStats, SolveError> {
        let Self {
            symbolic,
            factor,
            rhs,
            memory,
            ..
        } = self;
        let symbolic = symbolic
            .as_ref()
            .ok_or(SolveError::NotPrepared { backend: NAME })?;
        for (j, bj) in b.iter().enumerate() {
            for c in 0..3 {
                rhs[(j, c)] = bj[c];
            }
        }
        let req = symbolic.solve_in_place_scratch::<f64>(3, Par::Seq);
        LdltRef::new(symbolic, factor).solve_in_place_with_conj(
            Conj::No,
            rhs.as_mut(),
            Par::Seq,
            stack(memory, req)?,
        );
        for (j, xj) in x.iter_mut().enumerate() {
            *xj = Vec3::new(rhs[(j, 0)], rhs[(j, 1)], rhs[(j, 2)]);
        }
        // A forward and a backward substitution through the factor, and the copies.
        Ok(InnerStats {
            iterations: 1,
            residual: 0.0,
            reads: 2 * factor.len() as u64 + 2 * x.len() as u64,
        })
    }
}
