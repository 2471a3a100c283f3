//! pf-solvers: global-solve backends and outer accelerators for pf-core (docs/design.md §3), built from
//! a solver spec string `backend[:key=value,...][+accelerator[:key=value,...]]`. A
//! [`Registry`] of entries (the built-in ones in [`builtin::BACKENDS`] and
//! [`builtin::ACCELERATORS`], each defined beside its backend) declares every name, parameter,
//! default and range; the CLI help and `pfbench solvers` print from it, and other crates
//! register their own backends and accelerators.

pub mod adaptive_rho;
pub mod anderson;
pub mod builtin;
pub mod cg;
pub mod chebyshev;
pub mod diagonal;
pub mod inner;
pub mod jacobi;
pub mod ldlt;
pub mod ops;
pub mod spec;

pub use builtin::{from_spec, resolve};
pub use spec::{AcceleratorEntry, BackendEntry, Param, Range, Registry, Resolved, SpecError};
