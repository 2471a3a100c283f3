//! `pfbench plan`, `work` and `collect` as a cluster user runs them: a planned compare, run
//! in shards from another working directory, collects the report the single-machine command
//! writes; lost cases are listed and redone; timings from two machines crown no winner.

use std::path::{Path, PathBuf};

use crate::common::{json, pfbench_in, root, text};

/// A small compare: two solvers, two trials, a reference; `--out` last.
fn compare_args(out: &Path) -> Vec<String> {
    let mut a: Vec<String> = [
        "compare",
        "bench-scenes/dam_break_small.json",
        "--solvers",
        "jacobi-1,chebyshev",
        "--steps",
        "3",
        "--tau",
        "1e-2",
        "--warmup",
        "0",
        "--repeat",
        "2",
        "--threads",
        "1",
        "--quiet",
    ]
    .map(String::from)
    .to_vec();
    a.extend(["--out".to_string(), out.display().to_string()]);
    a
}

fn strs(a: &[String]) -> Vec<&str> {
    a.iter().map(String::as_str).collect()
}

/// [`compare_args`] planned into `tmp/planned`: the directory, and its path as text.
fn planned_compare(tmp: &Path) -> (PathBuf, String) {
    let planned = tmp.join("planned");
    let mut plan_args = vec!["plan".to_string()];
    plan_args.extend(compare_args(&planned));
    let o = pfbench_in(&root(), &strs(&plan_args), &[]);
    assert!(o.status.success(), "{}", text(&o));
    let dir = planned.display().to_string();
    (planned, dir)
}

/// Every run of a table.json as (solver, tau, trials, outer iterations per step, density
/// error): what must not depend on where the cases ran.
fn runs(report: &serde_json::Value) -> Vec<(String, String, usize, String, String)> {
    let scene = &report["scenes"][0];
    let mut all: Vec<&serde_json::Value> = scene["runs"].as_array().unwrap().iter().collect();
    all.push(&scene["reference"]);
    all.iter()
        .map(|r| {
            let trials = r["timing"]["mean_ms_per_step"]["values"]
                .as_array()
                .map_or(0, Vec::len);
            (
                r["solver"]["spec"].to_string(),
                r["tau"].to_string(),
                trials,
                r["figures"]["outer_iterations_per_step"].to_string(),
                r["figures"]["density_error_mean"].to_string(),
            )
        })
        .collect()
}

#[test]
fn a_planned_compare_run_in_shards_collects_the_single_machine_report() {
    let tmp = tempfile::tempdir().unwrap();
    let (single, planned) = (tmp.path().join("single"), tmp.path().join("planned"));
    let o = pfbench_in(&root(), &strs(&compare_args(&single)), &[]);
    assert!(o.status.success(), "{}", text(&o));

    let mut plan_args = vec!["plan".to_string()];
    plan_args.extend(compare_args(&planned));
    let o = pfbench_in(&root(), &strs(&plan_args), &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("planned 5 cases"), "{}", text(&o));
    let plan = json(&planned.join("plan.json"));
    assert_eq!(plan["cases"].as_array().unwrap().len(), 5);
    assert_eq!(plan["origin"]["invocation"][0], "compare");
    assert!(
        planned
            .join("inputs/bench-scenes/dam_break_small.json")
            .is_file()
    );
    assert!(!planned.join("table.json").exists(), "plan runs nothing");

    // The shards run from elsewhere: the plan reads its copied inputs.
    let dir = planned.display().to_string();
    let o = pfbench_in(tmp.path(), &["work", &dir, "--shard", "2/2", "-q"], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let early = pfbench_in(tmp.path(), &["collect", &dir], &[]);
    assert!(!early.status.success());
    assert!(
        text(&early).contains("not complete") && text(&early).contains("--missing"),
        "{}",
        text(&early)
    );
    let o = pfbench_in(tmp.path(), &["work", &dir, "--shard", "1/2", "-q"], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let o = pfbench_in(tmp.path(), &["collect", &dir], &[]);
    assert!(o.status.success(), "{}", text(&o));

    let (a, b) = (
        json(&single.join("table.json")),
        json(&planned.join("table.json")),
    );
    assert_eq!(runs(&a), runs(&b), "the same cases give the same figures");
    for file in ["table.md", "table.csv", "index.html"] {
        assert!(planned.join(file).is_file(), "{file}");
    }
}

#[test]
fn lost_cases_are_listed_and_redone_and_two_machines_crown_no_winner() {
    let tmp = tempfile::tempdir().unwrap();
    let (planned, dir) = planned_compare(tmp.path());
    let o = pfbench_in(tmp.path(), &["work", &dir, "-q"], &[]);
    assert!(o.status.success(), "{}", text(&o));

    // A task killed mid-case leaves a partial directory and no result.
    let lost = "dam_break_small-chebyshev-tau1e-2-r1";
    let cases = planned.join("cases");
    std::fs::rename(cases.join(lost), cases.join(format!("{lost}.partial"))).unwrap();
    let o = pfbench_in(tmp.path(), &["work", &dir, "--missing", "-q"], &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains(&format!("not complete (1): {lost}")),
        "{}",
        text(&o)
    );
    assert!(cases.join(lost).join("summary.json").is_file());
    assert!(!cases.join(format!("{lost}.partial")).exists());

    // Each trial of jacobi-1 on a host of its own: no bold, no tie.
    let summary = cases.join("dam_break_small-jacobi-1-tau1e-2-r1/summary.json");
    let mut s = json(&summary);
    s["machine"]["host"] = "another-node".into();
    std::fs::write(&summary, serde_json::to_string(&s).unwrap()).unwrap();
    let o = pfbench_in(tmp.path(), &["collect", &dir], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let md = std::fs::read_to_string(planned.join("table.md")).unwrap();
    assert!(md.contains("timed on 2 machines"), "{md}");
    let row = md.lines().find(|l| l.starts_with("| jacobi-1 |")).unwrap();
    let other = md.lines().find(|l| l.starts_with("| chebyshev |")).unwrap();
    for line in [row, other] {
        assert!(!line.contains("**") && !line.contains('≈'), "{md}");
    }
}

#[test]
fn array_tasks_take_their_group_from_slurm() {
    let tmp = tempfile::tempdir().unwrap();
    let (planned, dir) = planned_compare(tmp.path());

    let groups = pfbench_in(tmp.path(), &["work", &dir, "--groups"], &[]);
    let table = text(&groups);
    assert_eq!(
        table.lines().filter(|l| !l.starts_with('#')).count(),
        2,
        "{table}"
    );
    let unset = pfbench_in(tmp.path(), &["work", &dir, "--array"], &[]);
    assert!(
        text(&unset).contains("SLURM_ARRAY_TASK_ID"),
        "{}",
        text(&unset)
    );
    let beyond = pfbench_in(
        tmp.path(),
        &["work", &dir, "--array"],
        &[("SLURM_ARRAY_TASK_ID", "2")],
    );
    assert!(!beyond.status.success() && text(&beyond).contains("2 groups"));
    let o = pfbench_in(
        tmp.path(),
        &["work", &dir, "--array", "-q"],
        &[("SLURM_ARRAY_TASK_ID", "0")],
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        planned
            .join("cases/dam_break_small-reference/summary.json")
            .is_file()
    );
    assert!(
        !planned
            .join("cases/dam_break_small-jacobi-1-tau1e-2-r0")
            .exists()
    );
}

#[test]
fn plans_that_cannot_be_made_are_refused_with_the_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let other = tmp.path().join("other");
    let refused = [
        (
            vec!["plan", "tune-rho", "x.json", "--out", "o"],
            "cannot be planned ahead",
        ),
        (
            vec!["plan", "compare", "bench-scenes/dam_break_small.json"],
            "--out DIR",
        ),
    ];
    for (args, expected) in refused {
        let o = pfbench_in(&root(), &args, &[]);
        assert!(
            !o.status.success() && text(&o).contains(expected),
            "{}",
            text(&o)
        );
    }
    let absolute = root().join("bench-scenes/dam_break_small.json");
    let o = pfbench_in(
        &root(),
        &[
            "plan",
            "compare",
            absolute.to_str().unwrap(),
            "--out",
            other.to_str().unwrap(),
        ],
        &[],
    );
    assert!(!o.status.success(), "{}", text(&o));
    assert!(!other.exists(), "a refused plan leaves no directory behind");
    assert!(
        text(&o).contains("dam_break_small.json")
            && text(&o).contains("below the working directory"),
        "{}",
        text(&o)
    );
}

/// Another experiment through the same three steps: a sweep planned, worked in two shards
/// and collected has every point of the sweep run on one machine.
#[test]
fn a_planned_sweep_collects_every_point() {
    let tmp = tempfile::tempdir().unwrap();
    let planned = tmp.path().join("sweep");
    let dir = planned.display().to_string();
    let o = pfbench_in(
        &root(),
        &[
            "plan",
            "sweep-rho",
            "bench-scenes/dam_break_small.json",
            "--values",
            "0.8:0.9:0.1",
            "--steps",
            "3",
            "--warmup",
            "0",
            "--threads",
            "1",
            "--out",
            &dir,
        ],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o));
    for shard in ["1/2", "2/2"] {
        let o = pfbench_in(tmp.path(), &["work", &dir, "--shard", shard, "-q"], &[]);
        assert!(o.status.success(), "{}", text(&o));
    }
    let o = pfbench_in(tmp.path(), &["collect", &dir], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let report = json(&planned.join("sweep.json"));
    assert_eq!(report["points"].as_array().unwrap().len(), 2);
    assert!(report["best"].is_object(), "one machine: a best value");
}

/// A case another process holds (its claim: a lock on `cases/<id>.lock`) is left to it: the
/// work of the rest goes on, the task reports the case still missing and fails, and once the
/// claim is gone the case runs.
#[test]
fn a_case_claimed_by_another_process_is_left_to_it() {
    let tmp = tempfile::tempdir().unwrap();
    let (planned, dir) = planned_compare(tmp.path());
    let id = "dam_break_small-jacobi-1-tau1e-2-r0";
    let lock = std::fs::File::create(planned.join(format!("cases/{id}.lock"))).unwrap();
    lock.try_lock().unwrap();

    let o = pfbench_in(tmp.path(), &["work", &dir, "-q"], &[]);
    assert!(!o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("another process is running it"),
        "{}",
        text(&o)
    );
    assert!(
        text(&o).contains(&format!("still not complete (1): {id}")),
        "{}",
        text(&o)
    );
    assert!(!planned.join("cases").join(id).exists());
    let alone = pfbench_in(tmp.path(), &["work", &dir, "--case", id], &[]);
    assert!(!alone.status.success() && text(&alone).contains("another process"));

    drop(lock);
    let o = pfbench_in(tmp.path(), &["work", &dir, "--missing", "-q"], &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        planned
            .join("cases")
            .join(id)
            .join("summary.json")
            .is_file()
    );
    assert!(!planned.join(format!("cases/{id}.lock")).exists());
}

/// Every experiment `pfbench plan` takes, on tiny settings, with its scenes given as files and
/// without (compare's built-in small dam break; stability's and validate's default scene
/// files): the plan has an inputs folder and runs nothing, and `work` then `collect`, from
/// another working directory, write the report. perf is planned on a scene file only: its
/// default is the five bench scenes up to 298k particles, not a tiny run.
#[test]
fn every_plannable_experiment_plans_works_and_collects_with_and_without_scene_files() {
    let tmp = tempfile::tempdir().unwrap();
    let small = "bench-scenes/dam_break_small.json";
    let compare = [
        "--solvers",
        "jacobi-1",
        "--steps",
        "2",
        "--warmup",
        "0",
        "--repeat",
        "1",
        "--tau",
        "1e-2",
    ];
    // A bank below the working directory (planned inputs are relative paths under it).
    let bank = format!("target/plan-test-bank-{}", std::process::id());
    let o = pfbench_in(
        &root(),
        &["bank", "--times", "0.004", "--out", &bank, "-q"],
        &[],
    );
    assert!(o.status.success(), "bank: {}", text(&o));
    let experiments: Vec<(&str, Vec<&str>, &str)> = vec![
        (
            "bank-builtin",
            vec!["bank", "--times", "0.004"],
            "bank.json",
        ),
        (
            "precision-bank",
            vec![
                "precision",
                &bank,
                "--solvers",
                "jacobi-1",
                "--relaxations",
                "none",
                "--repeat",
                "1",
                "--max-iterations",
                "5",
                "--certify-iterations",
                "20",
            ],
            "precision.json",
        ),
        (
            "compare-builtin",
            [&["compare"][..], &compare].concat(),
            "table.json",
        ),
        (
            "compare-file",
            [&["compare", small][..], &compare].concat(),
            "table.json",
        ),
        (
            "sweep-rho-file",
            vec![
                "sweep-rho",
                small,
                "--values",
                "0.9:0.9:0.1",
                "--steps",
                "2",
                "--warmup",
                "0",
            ],
            "sweep.json",
        ),
        (
            "convergence-file",
            vec![
                "convergence",
                small,
                "--step",
                "1",
                "--iterations",
                "2",
                "--solvers",
                "jacobi-1",
                "--reference-iterations",
                "20",
            ],
            "convergence.json",
        ),
        (
            "stability-default-suite",
            vec![
                "stability",
                "--solvers",
                "diagonal",
                "--formulations",
                "selection",
                "--steps",
                "2",
                "--no-grid",
            ],
            "stability.json",
        ),
        (
            "stability-suite",
            vec![
                "stability",
                "--suite",
                "bench-scenes/stability",
                "--solvers",
                "diagonal",
                "--formulations",
                "selection",
                "--steps",
                "2",
                "--no-grid",
            ],
            "stability.json",
        ),
        (
            "perf-file",
            vec![
                "perf",
                "--scenes",
                "bench-scenes/hydrostatic_column.json",
                "--threads",
                "1",
                "--steps",
                "3",
                "--passes",
                "1",
                "--extra-passes",
                "0",
                "--repeat",
                "1",
            ],
            "perf.json",
        ),
        (
            "validate-default-scene",
            vec![
                "validate",
                "--solvers",
                "diagonal",
                "--radii",
                "0.05",
                "--duration",
                "0.01",
            ],
            "validate.json",
        ),
        (
            "validate-file",
            vec![
                "validate",
                "bench-scenes/validation/spheric_test2.json",
                "--solvers",
                "diagonal",
                "--radii",
                "0.05",
                "--duration",
                "0.01",
            ],
            "validate.json",
        ),
    ];
    for (name, args, report) in experiments {
        let planned = tmp.path().join(name);
        let dir = planned.display().to_string();
        let mut plan = vec!["plan"];
        plan.extend(&args);
        // perf's --threads is its list of thread counts, given above.
        if args[0] != "perf" {
            plan.extend(["--threads", "1"]);
        }
        plan.extend(["--quiet", "--out", &dir]);
        let o = pfbench_in(&root(), &plan, &[]);
        assert!(o.status.success(), "{name}: {}", text(&o));
        assert!(planned.join("inputs").is_dir(), "{name}: no inputs folder");
        assert!(!planned.join(report).exists(), "{name}: plan runs nothing");
        let o = pfbench_in(tmp.path(), &["work", &dir, "-q"], &[]);
        assert!(o.status.success(), "{name}: {}", text(&o));
        let o = pfbench_in(tmp.path(), &["collect", &dir], &[]);
        assert!(o.status.success(), "{name}: {}", text(&o));
        assert!(planned.join(report).is_file(), "{name}: no {report}");
    }
    std::fs::remove_dir_all(root().join(&bank)).unwrap();
}
