//! The solver registry: the table of backends and accelerators with their parameters, and
//! the parser that turns a spec string into a [`pf_core::Solver`].

use std::collections::BTreeMap;

use pf_core::{DiagonalSolve, GlobalSolver, Solver};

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

/// Every global-solve backend.
pub const BACKENDS: &[Entry] = &[Entry {
    name: "diagonal",
    help: "exact solve x = b / diag(A); the selection formulation only (its matrix is diagonal)",
    params: &[],
}];

/// Every outer accelerator (used as `backend+name`).
pub const ACCELERATORS: &[Entry] = &[];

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

fn backend_of(part: &Part) -> Box<dyn GlobalSolver> {
    match part.entry.name {
        "diagonal" => Box::new(DiagonalSolve),
        other => unreachable!("backend '{other}' is in the table but not built"),
    }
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

/// Builds the solver a spec names, e.g. `diagonal`.
pub fn from_spec(spec: &str) -> Result<Solver, SpecError> {
    let resolved = resolve(spec)?;
    let backend = backend_of(&resolved.backend);
    Ok(Solver::plain(spec.trim(), backend))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_solver_lists_the_valid_ones() {
        let err = from_spec("nope").err().unwrap();
        assert!(err.to_string().contains("valid solvers: diagonal"), "{err}");
    }

    #[test]
    fn unknown_parameter_is_refused() {
        let err = from_spec("diagonal:rho=0.5").err().unwrap();
        assert!(matches!(err, SpecError::UnknownParam { .. }), "{err}");
    }

    #[test]
    fn diagonal_builds() {
        assert_eq!(from_spec(" diagonal ").unwrap().spec, "diagonal");
    }
}
