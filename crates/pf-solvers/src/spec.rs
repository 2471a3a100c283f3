//! The solver registry: the table of backends and accelerators with their parameters, and
//! the parser that turns a spec string into a [`pf_core::Solver`].

use std::collections::BTreeMap;

use pf_core::{Accelerator, DiagonalSolve, GlobalSolver, Solver};

use crate::cg::{ConjugateGradient, Preconditioner};
use crate::chebyshev::{Chebyshev, ChebyshevParams, Rho, Schedule};
use crate::inner::InnerStop;
use crate::jacobi::Jacobi;
use crate::ldlt::Ldlt;

/// A parameter of a backend or accelerator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Param {
    /// Key in the spec string.
    pub name: &'static str,
    /// Default value, as written in a spec.
    pub default: &'static str,
    /// What it does.
    pub help: &'static str,
}

/// A named solver part: a backend or an accelerator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    /// Name in the spec string.
    pub name: &'static str,
    /// One line on what it does per outer iteration.
    pub help: &'static str,
    /// Its parameters.
    pub params: &'static [Param],
}

const CHEBYSHEV_PARAMS: &[Param] = &[
    Param {
        name: "rho",
        default: "0.925",
        help: "spectral-radius estimate, in (0, 1) (the paper's best for its 88k dam break), or auto: estimated in each step from the last two unaccelerated displacements (needs S >= 1)",
    },
    Param {
        name: "S",
        default: "2",
        help: "delay: unaccelerated outer iterations at the start of each step",
    },
    Param {
        name: "gamma",
        default: "1",
        help: "under-relaxation of the global step's correction, in (0, 2)",
    },
    Param {
        name: "schedule",
        default: "golub-varga",
        help: "omega schedule: golub-varga (omega_2 = 2/(2-rho^2)) or wscg (the paper as printed)",
    },
    Param {
        name: "restart",
        default: "on",
        help: "on: omega back to 1 when the displacement grows; off: never",
    },
];

const TOLERANCE: Param = Param {
    name: "tol",
    default: "1e-10",
    help: "relative residual ||b - Ax|| / ||b|| to reach",
};

/// Every global-solve backend.
pub const BACKENDS: &[Entry] = &[
    Entry {
        name: "diagonal",
        help: "exact solve x = b / diag(A); the selection formulation only (its matrix is diagonal)",
        params: &[],
    },
    Entry {
        name: "cg",
        help: "matrix-free conjugate gradient to tol, warm-started from the current iterate",
        params: &[
            Param {
                name: "precond",
                default: "none",
                help: "preconditioner: none or jacobi",
            },
            TOLERANCE,
            Param {
                name: "max_iterations",
                default: "1000",
                help: "cap on CG iterations per global solve",
            },
        ],
    },
    Entry {
        name: "cg-1",
        help: "exactly one CG iteration per outer iteration",
        params: &[Param {
            name: "precond",
            default: "none",
            help: "preconditioner: none or jacobi",
        }],
    },
    Entry {
        name: "jacobi",
        help: "Jacobi sweeps x += D^-1 (b - Ax) to tol",
        params: &[
            TOLERANCE,
            Param {
                name: "max_iterations",
                default: "10000",
                help: "cap on sweeps per global solve",
            },
        ],
    },
    Entry {
        name: "jacobi-1",
        help: "exactly one Jacobi sweep per outer iteration",
        params: &[],
    },
    Entry {
        name: "ldlt",
        help: "faer sparse LDL^T: AMD analysis and factorisation once per step, one solve per outer iteration",
        params: &[Param {
            name: "budget_mib",
            default: "4096",
            help: "refuse a factor (plus workspace) predicted to need more memory (MiB)",
        }],
    },
    Entry {
        name: "chebyshev",
        help: "one Jacobi sweep plus the Chebyshev outer accelerator (the paper's method): jacobi-1+chebyshev",
        params: CHEBYSHEV_PARAMS,
    },
];

/// Every outer accelerator (used as `backend+name`).
pub const ACCELERATORS: &[Entry] = &[Entry {
    name: "chebyshev",
    help: "Chebyshev semi-iterative acceleration of the outer iterations (Wang 2015)",
    params: CHEBYSHEV_PARAMS,
}];

/// A spec string that names no solver or holds a bad parameter.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SpecError {
    /// An empty spec.
    #[error("empty solver spec; valid solvers: {0}")]
    Empty(String),
    /// A name not in the table.
    #[error("unknown {kind} '{name}'; valid {kind}s: {valid}")]
    UnknownName {
        /// `solver` or `accelerator`.
        kind: &'static str,
        /// The name given.
        name: String,
        /// The names that exist.
        valid: String,
    },
    /// A parameter the part does not have.
    #[error("'{part}' has no parameter '{key}'; its parameters: {valid}")]
    UnknownParam {
        /// The part.
        part: String,
        /// The key given.
        key: String,
        /// Its parameters.
        valid: String,
    },
    /// A parameter value that does not parse or lies out of range.
    #[error("'{part}': bad value '{value}' for '{key}': {why}")]
    BadValue {
        /// The part.
        part: String,
        /// The key.
        key: String,
        /// The value given.
        value: String,
        /// Why it is refused.
        why: String,
    },
    /// Malformed syntax (e.g. `key` without `=value`, two accelerators).
    #[error("malformed solver spec '{spec}': {why}")]
    Syntax {
        /// The whole spec.
        spec: String,
        /// What is wrong.
        why: String,
    },
}

fn names(entries: &[Entry]) -> String {
    if entries.is_empty() {
        return "(none yet)".into();
    }
    entries
        .iter()
        .map(|e| e.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// One `name:key=value,...` part of a spec, checked against its table entry, with every
/// parameter's value (defaults filled in).
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// The table entry.
    pub entry: &'static Entry,
    /// Every parameter and its value.
    pub values: BTreeMap<&'static str, String>,
}

/// A parsed spec: the backend and the optional accelerator, all values resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// The global-solve backend.
    pub backend: Part,
    /// The outer accelerator.
    pub accelerator: Option<Part>,
}

fn parse_part(
    text: &str,
    table: &'static [Entry],
    kind: &'static str,
    spec: &str,
) -> Result<Part, SpecError> {
    let (name, params) = text.split_once(':').unwrap_or((text, ""));
    let entry = table
        .iter()
        .find(|e| e.name == name)
        .ok_or_else(|| SpecError::UnknownName {
            kind,
            name: name.to_string(),
            valid: names(table),
        })?;
    let mut values: BTreeMap<&'static str, String> = entry
        .params
        .iter()
        .map(|p| (p.name, p.default.to_string()))
        .collect();
    for kv in params.split(',').filter(|s| !s.is_empty()) {
        let (key, value) = kv.split_once('=').ok_or_else(|| SpecError::Syntax {
            spec: spec.to_string(),
            why: format!("'{kv}' is not key=value"),
        })?;
        let param =
            entry
                .params
                .iter()
                .find(|p| p.name == key)
                .ok_or_else(|| SpecError::UnknownParam {
                    part: entry.name.to_string(),
                    key: key.to_string(),
                    valid: if entry.params.is_empty() {
                        "none".into()
                    } else {
                        entry
                            .params
                            .iter()
                            .map(|p| p.name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    },
                })?;
        values.insert(param.name, value.to_string());
    }
    Ok(Part { entry, values })
}

impl Part {
    fn value(&self, key: &str) -> &str {
        self.values.get(key).map_or("", String::as_str)
    }

    fn bad(&self, key: &str, why: impl Into<String>) -> SpecError {
        SpecError::BadValue {
            part: self.entry.name.to_string(),
            key: key.to_string(),
            value: self.value(key).to_string(),
            why: why.into(),
        }
    }

    fn number(&self, key: &str) -> Result<f64, SpecError> {
        let v: f64 = self
            .value(key)
            .parse()
            .map_err(|_| self.bad(key, "not a number"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.bad(key, "must be finite"))
        }
    }

    /// A number in the open interval (lo, hi).
    fn between(&self, key: &str, lo: f64, hi: f64) -> Result<f64, SpecError> {
        let v = self.number(key)?;
        if v > lo && v < hi {
            Ok(v)
        } else {
            Err(self.bad(key, format!("must lie in ({lo}, {hi})")))
        }
    }

    fn count(&self, key: &str, min: usize) -> Result<usize, SpecError> {
        let v: usize = self
            .value(key)
            .parse()
            .map_err(|_| self.bad(key, "not a whole number"))?;
        if v >= min {
            Ok(v)
        } else {
            Err(self.bad(key, format!("must be at least {min}")))
        }
    }

    fn choice<T: Copy>(&self, key: &str, options: &[(&str, T)]) -> Result<T, SpecError> {
        let v = self.value(key);
        options
            .iter()
            .find(|(name, _)| *name == v)
            .map(|(_, t)| *t)
            .ok_or_else(|| {
                let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
                self.bad(key, format!("one of {}", names.join(", ")))
            })
    }

    fn preconditioner(&self) -> Result<Preconditioner, SpecError> {
        self.choice(
            "precond",
            &[
                ("none", Preconditioner::None),
                ("jacobi", Preconditioner::Jacobi),
            ],
        )
    }

    fn inner_stop(&self) -> Result<InnerStop, SpecError> {
        Ok(InnerStop {
            tol: self.between("tol", 0.0, 1.0)?,
            max_iterations: self.count("max_iterations", 1)?,
        })
    }

    fn chebyshev(&self) -> Result<ChebyshevParams, SpecError> {
        let delay = self.count("S", 0)?;
        let rho = match self.value("rho") {
            "auto" if delay == 0 => return Err(self.bad("rho", "auto needs S >= 1")),
            "auto" => Rho::Auto,
            _ => Rho::Fixed(self.between("rho", 0.0, 1.0)?),
        };
        Ok(ChebyshevParams {
            rho,
            delay,
            gamma: self.between("gamma", 0.0, 2.0)?,
            schedule: self.choice(
                "schedule",
                &[
                    ("golub-varga", Schedule::GolubVarga),
                    ("wscg", Schedule::Wscg),
                ],
            )?,
            restart: self.choice("restart", &[("on", true), ("off", false)])?,
        })
    }
}

/// A built backend and, for the `chebyshev` shorthand, the accelerator that comes with it.
type Built = (Box<dyn GlobalSolver>, Option<Box<dyn Accelerator>>);

/// The backend of a part and, for the `chebyshev` shorthand, its accelerator.
fn build_backend(part: &Part) -> Result<Built, SpecError> {
    let backend: Box<dyn GlobalSolver> = match part.entry.name {
        "diagonal" => Box::new(DiagonalSolve),
        "cg" => Box::new(ConjugateGradient::new(
            part.inner_stop()?,
            part.preconditioner()?,
        )),
        "cg-1" => Box::new(ConjugateGradient::new(
            InnerStop::ONE,
            part.preconditioner()?,
        )),
        "jacobi" => Box::new(Jacobi::new(part.inner_stop()?)),
        "jacobi-1" => Box::new(Jacobi::new(InnerStop::ONE)),
        "ldlt" => Box::new(Ldlt::new(part.between("budget_mib", 0.0, f64::INFINITY)?)),
        "chebyshev" => {
            let accelerator: Box<dyn Accelerator> = Box::new(Chebyshev::new(part.chebyshev()?));
            return Ok((Box::new(Jacobi::new(InnerStop::ONE)), Some(accelerator)));
        }
        other => unreachable!("backend '{other}' is in the table but not built"),
    };
    Ok((backend, None))
}

/// Parses a spec and fills in every default, without building anything.
pub fn resolve(spec: &str) -> Result<Resolved, SpecError> {
    let spec = spec.trim();
    if spec.is_empty() {
        return Err(SpecError::Empty(names(BACKENDS)));
    }
    let mut parts = spec.split('+');
    let backend = parse_part(parts.next().unwrap_or_default(), BACKENDS, "solver", spec)?;
    let accelerator = parts
        .next()
        .map(|p| parse_part(p, ACCELERATORS, "accelerator", spec))
        .transpose()?;
    if parts.next().is_some() {
        return Err(SpecError::Syntax {
            spec: spec.to_string(),
            why: "at most one accelerator ('backend+accelerator')".into(),
        });
    }
    Ok(Resolved {
        backend,
        accelerator,
    })
}

/// Builds the solver a spec names, e.g. `cg:precond=jacobi` or `ldlt+chebyshev:rho=0.9`.
pub fn from_spec(spec: &str) -> Result<Solver, SpecError> {
    let resolved = resolve(spec)?;
    let (backend, shorthand) = build_backend(&resolved.backend)?;
    let accelerator = match (&resolved.accelerator, shorthand) {
        (Some(_), Some(_)) => {
            return Err(SpecError::Syntax {
                spec: spec.trim().to_string(),
                why: "'chebyshev' already includes the accelerator; write jacobi-1+chebyshev or chebyshev alone"
                    .into(),
            });
        }
        (Some(part), None) => {
            Some(Box::new(Chebyshev::new(part.chebyshev()?)) as Box<dyn Accelerator>)
        }
        (None, shorthand) => shorthand,
    };
    Ok(Solver {
        spec: spec.trim().to_string(),
        backend,
        accelerator,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
            assert_eq!(solver.accelerator.is_some(), accelerated, "{spec}");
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
}
