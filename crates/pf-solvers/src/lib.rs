//! pf-solvers: global-solve backends and outer accelerators for pf-core (DESIGN 3), built from
//! a solver spec string `backend[:key=value,...][+accelerator[:key=value,...]]`. One table
//! ([`spec::BACKENDS`], [`spec::ACCELERATORS`]) declares every name, parameter and default;
//! the CLI help and `pfbench solvers` print from it.

pub mod cg;
pub mod chebyshev;
pub mod inner;
pub mod jacobi;
pub mod ldlt;
pub mod ops;
pub mod spec;

pub use spec::{Resolved, SpecError, from_spec, resolve};
