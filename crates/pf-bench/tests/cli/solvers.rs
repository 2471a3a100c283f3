//! `pfbench solvers`.

use crate::common::pfbench;

#[test]
fn solvers_lists_the_registry() {
    let o = pfbench(&["solvers"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("diagonal"));
}
