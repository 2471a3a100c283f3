//! The solver registry (docs/design.md §3; every parameter declared once, as SPlisHSPlasH does): each
//! backend and accelerator is an entry with its name, one line of help, its parameters (key,
//! default, help and range) and its constructor. A [`Registry`] holds the entries, resolves a
//! spec string `backend[:key=value,...][+accelerator[:key=value,...]]` against them (every
//! value checked against its declared range) and builds the [`pf_core::Solver`].
//! Adding a backend is a new file with its entry plus one line in `builtin::BACKENDS`.

use std::collections::BTreeMap;
use std::fmt;

use pf_core::{Accelerator, GlobalSolver, Solver};

/// One end of an interval of numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// The end itself is excluded.
    Open(f64),
    /// The end itself is included.
    Closed(f64),
    /// No end (any finite number on that side).
    Unbounded,
}

/// An interval of finite numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// The lower end.
    pub min: Bound,
    /// The upper end.
    pub max: Bound,
}

impl Interval {
    /// The open interval `(min, max)`.
    pub const fn open(min: f64, max: f64) -> Self {
        Self {
            min: Bound::Open(min),
            max: Bound::Open(max),
        }
    }

    /// Whether the finite number `v` lies in the interval.
    pub fn contains(&self, v: f64) -> bool {
        let above = match self.min {
            Bound::Open(lo) => v > lo,
            Bound::Closed(lo) => v >= lo,
            Bound::Unbounded => true,
        };
        let below = match self.max {
            Bound::Open(hi) => v < hi,
            Bound::Closed(hi) => v <= hi,
            Bound::Unbounded => true,
        };
        above && below
    }
}

/// `(0, 1)`, `[0, inf)`, `(-inf, 2]`.
impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.min {
            Bound::Open(lo) => write!(f, "({lo}, ")?,
            Bound::Closed(lo) => write!(f, "[{lo}, ")?,
            Bound::Unbounded => write!(f, "(-inf, ")?,
        }
        match self.max {
            Bound::Open(hi) => write!(f, "{hi})"),
            Bound::Closed(hi) => write!(f, "{hi}]"),
            Bound::Unbounded => write!(f, "inf)"),
        }
    }
}

/// The values a parameter accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// A finite number in an interval.
    Number(Interval),
    /// A whole number of at least `min`.
    Count {
        /// The smallest value.
        min: usize,
    },
    /// One of a list of names.
    Choice(&'static [&'static str]),
    /// One of some special words (e.g. rho's `auto`) or a finite number in an interval.
    WordOrNumber {
        /// The words.
        words: &'static [&'static str],
        /// The numbers.
        number: Interval,
    },
}

/// How a range is printed by `pfbench solvers`: `number in (0, 1)`, `whole number >= 1`,
/// `one of none, jacobi`, `auto or number in (0, 1)`.
impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Range::Number(i) => write!(f, "number in {i}"),
            Range::Count { min } => write!(f, "whole number >= {min}"),
            Range::Choice(names) => write!(f, "one of {}", names.join(", ")),
            Range::WordOrNumber { words, number } => {
                write!(f, "{} or number in {number}", words.join(", "))
            }
        }
    }
}

/// Why a finite-number text fails `interval`, if it does.
fn check_number(value: &str, interval: &Interval) -> Result<f64, String> {
    let v: f64 = value
        .parse()
        .map_err(|_| format!("not a number in {interval}"))?;
    if !v.is_finite() {
        Err(format!("must be a finite number in {interval}"))
    } else if !interval.contains(v) {
        Err(format!("must lie in {interval}"))
    } else {
        Ok(v)
    }
}

impl Range {
    /// Checks a value as written in a spec; the error says why it is refused, naming the
    /// range.
    pub fn check(&self, value: &str) -> Result<(), String> {
        match self {
            Range::Number(interval) => check_number(value, interval).map(|_| ()),
            Range::Count { min } => match value.parse::<usize>() {
                Err(_) => Err(format!("not a whole number >= {min}")),
                Ok(v) if v < *min => Err(format!("must be at least {min}")),
                Ok(_) => Ok(()),
            },
            Range::Choice(names) if names.contains(&value) => Ok(()),
            Range::Choice(names) => Err(format!("one of {}", names.join(", "))),
            Range::WordOrNumber { words, .. } if words.contains(&value) => Ok(()),
            Range::WordOrNumber { words, number } => check_number(value, number)
                .map(|_| ())
                .map_err(|_| format!("must be {} or lie in {number}", words.join(", "))),
        }
    }
}

/// A parameter of a backend or accelerator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Param {
    /// Key in the spec string.
    pub name: &'static str,
    /// Default value, as written in a spec.
    pub default: &'static str,
    /// What it does.
    pub help: &'static str,
    /// The values it accepts.
    pub range: Range,
}

impl Param {
    /// A parameter (for tables, also in other crates).
    pub const fn new(
        name: &'static str,
        default: &'static str,
        help: &'static str,
        range: Range,
    ) -> Self {
        Self {
            name,
            default,
            help,
            range,
        }
    }
}

/// What a backend or accelerator entry says about itself (what `pfbench solvers` prints).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Entry {
    /// Name in the spec string.
    pub name: &'static str,
    /// One line on what it does per outer iteration.
    pub help: &'static str,
    /// Its parameters.
    pub params: &'static [Param],
}

/// The constructor of a backend from its resolved parameters.
pub type BuildBackend = fn(&Part) -> Result<Box<dyn GlobalSolver>, SpecError>;

/// The constructor of an accelerator from its resolved parameters.
pub type BuildAccelerator = fn(&Part) -> Result<Box<dyn Accelerator>, SpecError>;

/// How a backend entry is built.
#[derive(Clone, Copy, Debug)]
pub enum Construct {
    /// A backend of its own.
    Backend(BuildBackend),
    /// A shorthand (e.g. `chebyshev`): the backend named `backend` with its defaults plus the
    /// accelerator named `accelerator`, which takes this entry's parameters (they must be
    /// the accelerator's).
    Shorthand {
        /// The backend's name.
        backend: &'static str,
        /// The accelerator's name.
        accelerator: &'static str,
    },
}

/// A global-solve backend of the registry.
#[derive(Clone, Copy, Debug)]
pub struct BackendEntry {
    /// Name, help and parameters.
    pub entry: Entry,
    /// Its constructor.
    pub construct: Construct,
}

impl BackendEntry {
    /// A backend built by `build` (for tables, also in other crates).
    pub const fn new(
        name: &'static str,
        help: &'static str,
        params: &'static [Param],
        build: BuildBackend,
    ) -> Self {
        Self {
            entry: Entry { name, help, params },
            construct: Construct::Backend(build),
        }
    }
}

/// An outer accelerator of the registry (used as `backend+name`).
#[derive(Clone, Copy, Debug)]
pub struct AcceleratorEntry {
    /// Name, help and parameters.
    pub entry: Entry,
    /// Its constructor.
    pub build: BuildAccelerator,
}

impl AcceleratorEntry {
    /// An accelerator built by `build` (for tables, also in other crates).
    pub const fn new(
        name: &'static str,
        help: &'static str,
        params: &'static [Param],
        build: BuildAccelerator,
    ) -> Self {
        Self {
            entry: Entry { name, help, params },
            build,
        }
    }
}

/// A spec string that names no solver or holds a bad parameter, or an entry the registry
/// refuses.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SpecError {
    /// An empty spec.
    #[error("empty solver spec; valid solvers: {0}")]
    Empty(String),
    /// A name not in the registry.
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
    /// A parameter value that does not parse or lies out of its declared range.
    #[error("'{part}': bad value '{value}' for '{key}': {why}")]
    BadValue {
        /// The part.
        part: String,
        /// The key.
        key: String,
        /// The value given.
        value: String,
        /// Why it is refused (naming the range).
        why: String,
        /// The parameter's declared range, as printed by `pfbench solvers`.
        range: String,
    },
    /// Malformed syntax (e.g. `key` without `=value`, two accelerators).
    #[error("malformed solver spec '{spec}': {why}")]
    Syntax {
        /// The whole spec.
        spec: String,
        /// What is wrong.
        why: String,
    },
    /// An entry whose name (or one of whose parameter keys) is taken already.
    #[error("a {kind} named '{name}' is registered already")]
    Duplicate {
        /// `solver`, `accelerator` or `parameter`.
        kind: &'static str,
        /// The name.
        name: String,
    },
    /// An entry the registry cannot hold as declared.
    #[error("{kind} entry '{name}': {why}")]
    BadEntry {
        /// `solver` or `accelerator`.
        kind: &'static str,
        /// The entry's name.
        name: String,
        /// What is wrong.
        why: String,
    },
}

fn names<'a>(entries: impl Iterator<Item = &'a Entry>) -> String {
    let names: Vec<&str> = entries.map(|e| e.name).collect();
    if names.is_empty() {
        "(none yet)".into()
    } else {
        names.join(", ")
    }
}

/// One `name:key=value,...` part of a spec, checked against its entry, with every
/// parameter's value (defaults filled in, every value within its range).
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// The entry's description.
    pub entry: Entry,
    /// Every parameter and its value.
    pub values: BTreeMap<&'static str, String>,
}

/// A parsed spec: the backend and the optional accelerator, all values resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// The global-solve backend (for a shorthand, the shorthand with its accelerator's
    /// parameters).
    pub backend: Part,
    /// The outer accelerator given after `+`.
    pub accelerator: Option<Part>,
    /// The accelerator a shorthand backend brings along (e.g. `chebyshev`), if any.
    pub bundled: Option<&'static str>,
}

impl Resolved {
    /// Whether the solver has an outer accelerator (given after `+` or bundled).
    pub fn is_accelerated(&self) -> bool {
        self.accelerator.is_some() || self.bundled.is_some()
    }
}

impl Part {
    /// A part of `entry` with every parameter at its default.
    pub fn defaults(entry: Entry) -> Self {
        let values = entry
            .params
            .iter()
            .map(|p| (p.name, p.default.to_string()))
            .collect();
        Self { entry, values }
    }

    fn param(&self, key: &str) -> Result<&Param, SpecError> {
        self.entry
            .params
            .iter()
            .find(|p| p.name == key)
            .ok_or_else(|| SpecError::UnknownParam {
                part: self.entry.name.to_string(),
                key: key.to_string(),
                valid: param_names(&self.entry),
            })
    }

    /// The value of `key` as written (for a constructor: its declared parameters only).
    pub fn text(&self, key: &str) -> Result<&str, SpecError> {
        self.param(key)?;
        Ok(self.values.get(key).map_or("", String::as_str))
    }

    /// The `BadValue` error of `key`'s value, for `why` (a constructor's rule across
    /// parameters, e.g. `rho = auto` needs `S >= 1`).
    pub fn bad(&self, key: &str, why: impl Into<String>) -> SpecError {
        SpecError::BadValue {
            part: self.entry.name.to_string(),
            key: key.to_string(),
            value: self.values.get(key).cloned().unwrap_or_default(),
            why: why.into(),
            range: self
                .param(key)
                .map_or(String::new(), |p| p.range.to_string()),
        }
    }

    /// Checks `key`'s value against its declared range.
    fn check(&self, param: &Param) -> Result<(), SpecError> {
        let value = self.values.get(param.name).map_or("", String::as_str);
        param
            .range
            .check(value)
            .map_err(|why| self.bad(param.name, why))
    }

    /// The value of the number parameter `key`.
    pub fn number(&self, key: &str) -> Result<f64, SpecError> {
        let text = self.text(key)?;
        let v: f64 = text.parse().map_err(|_| self.bad(key, "not a number"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.bad(key, "must be finite"))
        }
    }

    /// The value of the whole-number parameter `key`.
    pub fn count(&self, key: &str) -> Result<usize, SpecError> {
        self.text(key)?
            .parse()
            .map_err(|_| self.bad(key, "not a whole number"))
    }

    /// The value of the choice parameter `key`, mapped through `options`.
    pub fn choice<T: Copy>(&self, key: &str, options: &[(&str, T)]) -> Result<T, SpecError> {
        let v = self.text(key)?;
        options
            .iter()
            .find(|(name, _)| *name == v)
            .map(|(_, t)| *t)
            .ok_or_else(|| {
                let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
                self.bad(key, format!("one of {}", names.join(", ")))
            })
    }
}

fn param_names(entry: &Entry) -> String {
    if entry.params.is_empty() {
        return "none".into();
    }
    let names: Vec<&str> = entry.params.iter().map(|p| p.name).collect();
    names.join(", ")
}

/// Parses `text` (`name:key=value,...`) as a part of `entry`, defaults filled in and every
/// value checked against its range.
fn parse_params(entry: Entry, params: &str, spec: &str) -> Result<Part, SpecError> {
    let mut part = Part::defaults(entry);
    for kv in params.split(',').filter(|s| !s.is_empty()) {
        let (key, value) = kv.split_once('=').ok_or_else(|| SpecError::Syntax {
            spec: spec.to_string(),
            why: format!("'{kv}' is not key=value"),
        })?;
        let name = part.param(key)?.name;
        part.values.insert(name, value.to_string());
    }
    for param in entry.params {
        part.check(param)?;
    }
    Ok(part)
}

/// Checks an entry's own declaration: distinct parameter keys, defaults within range.
fn check_entry(kind: &'static str, entry: &Entry) -> Result<(), SpecError> {
    for (k, p) in entry.params.iter().enumerate() {
        if entry.params[..k].iter().any(|q| q.name == p.name) {
            return Err(SpecError::Duplicate {
                kind: "parameter",
                name: format!("{}:{}", entry.name, p.name),
            });
        }
        if let Err(why) = p.range.check(p.default) {
            return Err(SpecError::BadEntry {
                kind,
                name: entry.name.to_string(),
                why: format!("default '{}' of '{}': {why}", p.default, p.name),
            });
        }
    }
    if entry.name.is_empty() || entry.name.contains([':', '+', ',', '=']) {
        return Err(SpecError::BadEntry {
            kind,
            name: entry.name.to_string(),
            why: "a name must be non-empty and hold none of ':', '+', ',', '='".into(),
        });
    }
    Ok(())
}

/// The backends and accelerators a spec can name.
#[derive(Clone, Debug, Default)]
pub struct Registry {
    pub(crate) backends: Vec<BackendEntry>,
    pub(crate) accelerators: Vec<AcceleratorEntry>,
}

impl Registry {
    /// Adds a backend (e.g. one defined outside pf-solvers); refuses a name taken already, a
    /// default outside its range, and a shorthand naming a missing backend or accelerator
    /// or declaring other parameters than its accelerator's.
    pub fn register_backend(&mut self, backend: BackendEntry) -> Result<(), SpecError> {
        let entry = &backend.entry;
        check_entry("solver", entry)?;
        if self.backend(entry.name).is_some() {
            return Err(SpecError::Duplicate {
                kind: "solver",
                name: entry.name.to_string(),
            });
        }
        if let Construct::Shorthand {
            backend: base,
            accelerator,
        } = backend.construct
        {
            let bad = |why: String| SpecError::BadEntry {
                kind: "solver",
                name: entry.name.to_string(),
                why,
            };
            match self.backend(base).map(|b| b.construct) {
                Some(Construct::Backend(_)) => {}
                _ => return Err(bad(format!("'{base}' is no registered plain backend"))),
            }
            match self.accelerator(accelerator) {
                Some(a) if a.entry.params == entry.params => {}
                Some(_) => return Err(bad(format!("its parameters are not '{accelerator}'s"))),
                None => return Err(bad(format!("no accelerator '{accelerator}'"))),
            }
        }
        self.backends.push(backend);
        Ok(())
    }

    /// Adds an accelerator; refuses a name taken already and a default outside its range.
    pub fn register_accelerator(&mut self, accelerator: AcceleratorEntry) -> Result<(), SpecError> {
        check_entry("accelerator", &accelerator.entry)?;
        if self.accelerator(accelerator.entry.name).is_some() {
            return Err(SpecError::Duplicate {
                kind: "accelerator",
                name: accelerator.entry.name.to_string(),
            });
        }
        self.accelerators.push(accelerator);
        Ok(())
    }

    /// Every backend, in registration order.
    pub fn backends(&self) -> &[BackendEntry] {
        &self.backends
    }

    /// Every accelerator, in registration order.
    pub fn accelerators(&self) -> &[AcceleratorEntry] {
        &self.accelerators
    }

    /// The backend named `name`.
    pub fn backend(&self, name: &str) -> Option<&BackendEntry> {
        self.backends.iter().find(|b| b.entry.name == name)
    }

    /// The accelerator named `name`.
    pub fn accelerator(&self, name: &str) -> Option<&AcceleratorEntry> {
        self.accelerators.iter().find(|a| a.entry.name == name)
    }

    /// Parses a spec, fills in every default and checks every value against its range,
    /// without building anything.
    pub fn resolve(&self, spec: &str) -> Result<Resolved, SpecError> {
        let spec = spec.trim();
        let backend_names = || names(self.backends.iter().map(|b| &b.entry));
        if spec.is_empty() {
            return Err(SpecError::Empty(backend_names()));
        }
        let mut parts = spec.split('+');
        let (name, params) = split_part(parts.next().unwrap_or_default());
        let backend = self.backend(name).ok_or_else(|| SpecError::UnknownName {
            kind: "solver",
            name: name.to_string(),
            valid: backend_names(),
        })?;
        let backend_part = parse_params(backend.entry, params, spec)?;
        let accelerator = parts
            .next()
            .map(|text| self.resolve_accelerator(text, spec))
            .transpose()?;
        if parts.next().is_some() {
            return Err(SpecError::Syntax {
                spec: spec.to_string(),
                why: "at most one accelerator ('backend+accelerator')".into(),
            });
        }
        let bundled = match backend.construct {
            Construct::Shorthand {
                backend: base,
                accelerator: bundled,
            } => {
                if accelerator.is_some() {
                    return Err(SpecError::Syntax {
                        spec: spec.to_string(),
                        why: format!(
                            "'{name}' already includes the accelerator; write {base}+{bundled} or {name} alone"
                        ),
                    });
                }
                Some(bundled)
            }
            Construct::Backend(_) => None,
        };
        Ok(Resolved {
            backend: backend_part,
            accelerator,
            bundled,
        })
    }

    /// The accelerator named `name`, or the error that lists the valid ones.
    fn known_accelerator(&self, name: &str) -> Result<&AcceleratorEntry, SpecError> {
        self.accelerator(name)
            .ok_or_else(|| SpecError::UnknownName {
                kind: "accelerator",
                name: name.to_string(),
                valid: names(self.accelerators.iter().map(|a| &a.entry)),
            })
    }

    /// The accelerator part `text` of `spec`.
    fn resolve_accelerator(&self, text: &str, spec: &str) -> Result<Part, SpecError> {
        let (name, params) = split_part(text);
        let entry = self.known_accelerator(name)?;
        parse_params(entry.entry, params, spec)
    }

    /// Builds the solver a spec names, e.g. `cg:precond=jacobi` or `ldlt+chebyshev:rho=0.9`.
    pub fn build(&self, spec: &str) -> Result<Solver, SpecError> {
        let resolved = self.resolve(spec)?;
        let name = resolved.backend.entry.name;
        let missing = |kind: &'static str, name: &str| SpecError::UnknownName {
            kind,
            name: name.to_string(),
            valid: names(self.backends.iter().map(|b| &b.entry)),
        };
        let entry = self.backend(name).ok_or_else(|| missing("solver", name))?;
        let (backend, bundled) = match entry.construct {
            Construct::Backend(build) => (build(&resolved.backend)?, None),
            Construct::Shorthand {
                backend,
                accelerator,
            } => {
                let base = self
                    .backend(backend)
                    .ok_or_else(|| missing("solver", backend))?;
                let Construct::Backend(build) = base.construct else {
                    return Err(missing("solver", backend));
                };
                let part = Part {
                    entry: self
                        .accelerator(accelerator)
                        .ok_or_else(|| missing("accelerator", accelerator))?
                        .entry,
                    values: resolved.backend.values.clone(),
                };
                let built = self.build_accelerator(&part)?;
                (build(&Part::defaults(base.entry))?, Some(built))
            }
        };
        let accelerator = match &resolved.accelerator {
            Some(part) => Some(self.build_accelerator(part)?),
            None => bundled,
        };
        Ok(Solver::new(spec.trim(), backend, accelerator))
    }

    /// The accelerator of a resolved part.
    fn build_accelerator(&self, part: &Part) -> Result<Box<dyn Accelerator>, SpecError> {
        let name = part.entry.name;
        let entry = self.known_accelerator(name)?;
        (entry.build)(part)
    }
}

/// `name:params` into the name and the parameter text.
fn split_part(text: &str) -> (&str, &str) {
    text.split_once(':').unwrap_or((text, ""))
}
