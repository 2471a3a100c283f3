//! The `pfbench` command as a user runs it: outputs, their agreement, and input errors; one
//! module per command over the helpers of [`common`], in one test binary (one link).

mod common;

mod compare;
mod convergence;
mod custom_backend;
mod errors;
mod frontier;
mod interrupt;
mod perf;
mod plan_work_collect;
mod precision;
mod reproduce_all;
mod run;
mod solvers;
mod stability;
mod sweep_rho;
mod tune_rho;
mod validate;
