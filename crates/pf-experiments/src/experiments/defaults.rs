//! The solvers the experiments use when none is named (docs/design.md §3, §5).

use pf_scenes::format::FormulationSpec;

/// The paper's six rows of Table 1, in its order.
pub const PAPER_SOLVERS: &str = "cg-1,cg,ldlt,jacobi-1,jacobi,chebyshev";

/// The solver used when neither `--solver` nor the scene names one: the exact diagonal solve
/// for `selection`, Jacobi-preconditioned CG for `centered` (any size, no factor in memory).
pub(crate) fn default_solver(formulation: FormulationSpec) -> &'static str {
    match formulation {
        FormulationSpec::Selection => "diagonal",
        FormulationSpec::Centered => "cg:precond=jacobi",
    }
}

/// The reference solver of a formulation: its exact global solve, the first of
/// [`exact_iterates`].
pub(crate) fn reference_solver(formulation: FormulationSpec) -> &'static str {
    exact_iterates(formulation)[0]
}

/// The solver specs whose iterates are a formulation's exact global solve's, the exact solve
/// first: in `selection`, whose system is diagonal, one Jacobi sweep and the factorisation
/// solve it exactly too (docs/design.md §3.2).
pub(crate) fn exact_iterates(formulation: FormulationSpec) -> &'static [&'static str] {
    match formulation {
        FormulationSpec::Selection => &["diagonal", "jacobi-1", "ldlt"],
        FormulationSpec::Centered => &["ldlt"],
    }
}
