//! `pfbench solvers`: the solver table, printed from pf-solvers' registry.

use pf_solvers::spec::{ACCELERATORS, BACKENDS, Entry};

fn print_entries(title: &str, entries: &[Entry]) {
    println!("{title}");
    for e in entries {
        println!("  {:<12} {}", e.name, e.help);
        for p in e.params {
            let setting = format!("{}={}", p.name, p.default);
            println!("      {setting:<24} {}", p.help);
        }
    }
}

/// Prints every backend and accelerator with their parameters and defaults.
pub fn print() {
    println!("Solver spec: backend[:key=value,...][+accelerator[:key=value,...]]\n");
    print_entries(
        "Backends (the global step of each outer iteration):",
        BACKENDS,
    );
    if !ACCELERATORS.is_empty() {
        println!();
        print_entries(
            "Accelerators (blend the global step's result with earlier iterates):",
            ACCELERATORS,
        );
    }
}
