//! `pfbench`: Projective Fluids simulations and solver comparisons from the command line,
//! with the built-in solvers (pf-bench's library is the whole program).

use std::process::ExitCode;

fn main() -> ExitCode {
    pf_bench::main_with(pf_solvers::Registry::builtin())
}
