//! The built-in registry (docs/design.md §3's solver table): every backend and accelerator this crate
//! defines, one line each (each entry lives beside its backend), and the shortcuts
//! [`resolve`] and [`from_spec`] over it.

use std::sync::LazyLock;

use pf_core::Solver;

use crate::spec::{AcceleratorEntry, BackendEntry, Registry, Resolved, SpecError};
use crate::{anderson, cg, chebyshev, diagonal, jacobi, ldlt};

/// Every built-in global-solve backend, in the order `pfbench solvers` prints them.
pub const BACKENDS: &[BackendEntry] = &[
    diagonal::ENTRY,
    cg::ENTRY,
    cg::ONE_ITERATION,
    jacobi::ENTRY,
    jacobi::ONE_SWEEP,
    ldlt::ENTRY,
    chebyshev::SHORTHAND,
];

/// Every built-in outer accelerator.
pub const ACCELERATORS: &[AcceleratorEntry] = &[chebyshev::ACCELERATOR, anderson::ACCELERATOR];

/// The built-in registry behind [`resolve`] and [`from_spec`].
static BUILTIN: LazyLock<Registry> = LazyLock::new(Registry::builtin);

impl Registry {
    /// A registry with every built-in backend and accelerator ([`BACKENDS`],
    /// [`ACCELERATORS`]; a unit test checks that each passes the registration checks).
    pub fn builtin() -> Self {
        Self {
            backends: BACKENDS.to_vec(),
            accelerators: ACCELERATORS.to_vec(),
        }
    }
}

/// Parses a spec against the built-in registry and fills in every default, without building
/// anything.
pub fn resolve(spec: &str) -> Result<Resolved, SpecError> {
    BUILTIN.resolve(spec)
}

/// Builds the solver a spec names from the built-in registry, e.g. `cg:precond=jacobi` or
/// `ldlt+chebyshev:rho=0.9`.
pub fn from_spec(spec: &str) -> Result<Solver, SpecError> {
    BUILTIN.build(spec)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::SpecError;

    #[test]
    fn unknown_solver_lists_the_valid_ones() {
        let err = from_spec("nope").err().unwrap();
        let msg = err.to_string();
        assert!(
            msg.contains("valid solvers: diagonal, cg, cg-1, jacobi, jacobi-1, ldlt, chebyshev"),
            "{msg}"
        );
    }

    #[test]
    fn unknown_parameter_is_refused_with_the_valid_ones() {
        let err = from_spec("cg:rho=0.5").err().unwrap();
        assert!(matches!(err, SpecError::UnknownParam { .. }), "{err}");
        assert!(
            err.to_string().contains("precond, tol, max_iterations"),
            "{err}"
        );
    }

    #[test]
    fn every_example_spec_builds() {
        for spec in [
            "diagonal",
            "cg",
            "cg-1",
            "cg:precond=jacobi",
            "jacobi-1",
            "jacobi:tol=1e-8,max_iterations=50",
            "ldlt",
            "chebyshev:rho=0.925,S=2,gamma=1,schedule=wscg",
            "ldlt+chebyshev",
            "cg:precond=jacobi+chebyshev:rho=0.8",
        ] {
            let solver = from_spec(spec).unwrap_or_else(|e| panic!("{spec}: {e}"));
            let accelerated = spec.contains("chebyshev");
            assert_eq!(solver.is_accelerated(), accelerated, "{spec}");
            assert_eq!(
                resolve(spec).unwrap().is_accelerated(),
                accelerated,
                "{spec}"
            );
            assert_eq!(solver.spec(), spec);
        }
    }

    #[test]
    fn bad_values_are_refused() {
        for spec in [
            "chebyshev:rho=1",
            "chebyshev:rho=0",
            "chebyshev:rho=1.5",
            "chebyshev:rho=abc",
            "cg:precond=ilu",
            "jacobi:max_iterations=0",
            "chebyshev:schedule=fast",
            "ldlt:budget_mib=-1",
        ] {
            let err = from_spec(spec)
                .err()
                .unwrap_or_else(|| panic!("{spec} was accepted"));
            assert!(matches!(err, SpecError::BadValue { .. }), "{spec}: {err}");
        }
        assert!(matches!(
            from_spec("chebyshev+chebyshev").err(),
            Some(SpecError::Syntax { .. })
        ));
        assert!(matches!(
            from_spec("cg:tol").err(),
            Some(SpecError::Syntax { .. })
        ));
        assert!(matches!(
            from_spec("cg+chebyshev+chebyshev").err(),
            Some(SpecError::Syntax { .. })
        ));
    }

    #[test]
    fn out_of_range_values_name_part_key_value_and_range() {
        let err = resolve("ldlt+chebyshev:gamma=2").unwrap_err();
        assert_eq!(
            err,
            SpecError::BadValue {
                part: "chebyshev".into(),
                key: "gamma".into(),
                value: "2".into(),
                why: "must lie in (0, 2)".into(),
                range: "number in (0, 2)".into(),
            }
        );
        assert_eq!(
            err.to_string(),
            "'chebyshev': bad value '2' for 'gamma': must lie in (0, 2)"
        );
        let err = resolve("chebyshev:rho=abc").unwrap_err().to_string();
        assert!(
            err.contains("must be auto, adaptive or lie in (0, 1)"),
            "{err}"
        );
        let resolved = resolve("chebyshev:rho=auto,S=0");
        assert!(
            resolved.is_ok(),
            "a rule across parameters is the constructor's"
        );
        let err = from_spec("chebyshev:rho=auto,S=0")
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("auto needs S >= 1"), "{err}");
    }

    #[test]
    fn every_builtin_entry_passes_the_registration_checks() {
        let mut registry = Registry::default();
        for a in ACCELERATORS {
            registry.register_accelerator(*a).unwrap();
        }
        for b in BACKENDS {
            registry.register_backend(*b).unwrap();
        }
        assert_eq!(
            registry.backends().len(),
            Registry::builtin().backends().len()
        );
    }

    #[test]
    fn the_chebyshev_shorthand_is_jacobi_1_plus_chebyshev() {
        let short = resolve("chebyshev:rho=0.8,S=3").unwrap();
        assert_eq!(short.bundled, Some("chebyshev"));
        assert_eq!(short.backend.values["rho"], "0.8");
        assert_eq!(short.backend.values["S"], "3");
        let long = resolve("jacobi-1+chebyshev:rho=0.8,S=3").unwrap();
        assert_eq!(long.accelerator.unwrap().values, short.backend.values);
    }
}
