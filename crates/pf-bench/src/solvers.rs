//! `pfbench solvers`: the solver registry printed: every backend and accelerator with its
//! parameters, defaults and ranges.

use pf_solvers::Registry;
use pf_solvers::spec::Entry;

fn print_entries<'a>(title: &str, entries: impl Iterator<Item = &'a Entry>) {
    println!("{title}");
    for e in entries {
        println!("  {:<12} {}", e.name, e.help);
        for p in e.params {
            let setting = format!("{}={}", p.name, p.default);
            println!("      {setting:<24} {} [{}]", p.help, p.range);
        }
    }
}

/// Prints every backend and accelerator of `registry`.
pub(crate) fn print(registry: &Registry) {
    println!("Solver spec: backend[:key=value,...][+accelerator[:key=value,...]]\n");
    print_entries(
        "Backends (the global step of each outer iteration):",
        registry.backends().iter().map(|b| &b.entry),
    );
    if !registry.accelerators().is_empty() {
        println!();
        print_entries(
            "Accelerators (blend the global step's result with earlier iterates):",
            registry.accelerators().iter().map(|a| &a.entry),
        );
    }
}
