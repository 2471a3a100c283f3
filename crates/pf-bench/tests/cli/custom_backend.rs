//! `examples/custom_backend.rs`, a ten-line binary around `pf_bench::main_with` with a
//! backend of its own, gets the whole command line: `compare` runs its backend beside a
//! built-in one (on the diagonal selection system forty half-damped Jacobi sweeps solve the
//! global step as exactly as the diagonal solve, so both take the same outer iterations and
//! end in the same place), and `plan` / `work` / `collect` run it too. `cargo test` builds
//! the examples beside the tests.

use std::path::PathBuf;
use std::process::{Command, Output};

use super::common::{json, pfbench_in, root, stderr};

/// The example binary, built by `cargo test` beside this test binary's folder.
fn example() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let debug = exe.parent().unwrap().parent().unwrap();
    debug.join("examples").join("custom_backend")
}

/// Runs the example with `args` from the workspace root.
fn custom(args: &[&str]) -> Output {
    Command::new(example())
        .args(args)
        .current_dir(root())
        .output()
        .expect("the example binary (built by cargo test)")
}

const COMPARE: [&str; 10] = [
    "compare",
    "bench-scenes/dam_break_small.json",
    "--solvers",
    "diagonal,half-jacobi:sweeps=40",
    "--steps",
    "4",
    "--tau",
    "1e-3",
    "--repeat",
    "1",
];

#[test]
fn a_backend_from_outside_runs_through_compare_and_agrees_with_the_exact_solve() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cmp");
    let out_arg = out.to_str().unwrap();
    let o = custom(
        &[
            &COMPARE[..],
            &["--threads", "2", "--quiet", "--out", out_arg],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("table.json"));
    let runs = report["scenes"][0]["runs"].as_array().unwrap();
    let (diagonal, half) = (&runs[0], &runs[1]);
    assert_eq!(half["solver"]["backend"], "half-jacobi");
    assert_eq!(half["solver"]["backend_params"]["sweeps"], "40");
    for run in [diagonal, half] {
        assert!(run["artifacts"].as_array().unwrap().is_empty(), "{run}");
    }
    let figure = |run: &serde_json::Value, key: &str| run["figures"][key].as_f64().unwrap();
    let outer = figure(half, "outer_iterations_per_step");
    assert_eq!(figure(diagonal, "outer_iterations_per_step"), outer);
    assert_eq!(figure(half, "inner_iterations_per_step"), 40.0 * outer);
    let deviation = |run: &serde_json::Value| run["final_deviation_d"].as_f64().unwrap();
    assert!((deviation(diagonal) - deviation(half)).abs() < 1e-6);
    // The built-in pfbench does not know it: the same command fails before anything runs.
    let builtin = pfbench_in(&root(), &COMPARE, &[]);
    assert!(!builtin.status.success());
    assert!(
        stderr(&builtin).contains("half-jacobi"),
        "{}",
        stderr(&builtin)
    );
}

#[test]
fn a_backend_from_outside_runs_through_plan_work_and_collect() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("planned");
    let d = dir.to_str().unwrap();
    let plan = [&["plan"][..], &COMPARE, &["--threads", "1", "--out", d]].concat();
    let o = custom(&plan);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = custom(&["work", d, "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = custom(&["collect", d]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&dir.join("table.json"));
    let specs: Vec<&str> = report["scenes"][0]["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["solver"]["spec"].as_str().unwrap())
        .collect();
    assert_eq!(specs, ["diagonal", "half-jacobi:sweeps=40"]);
}
