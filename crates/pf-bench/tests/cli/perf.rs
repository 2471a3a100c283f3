//! `pfbench perf`.

use std::process::Command;

use crate::common::{json, largest_steal, pfbench, scene, stderr};

#[test]
fn perf_measures_each_scene_and_thread_count_in_its_own_process() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("perf");
    let missing = dir.path().join("missing.json");
    let o = pfbench(&[
        "perf",
        "--scenes",
        &scene("hydrostatic_column.json"),
        "--threads",
        "1,2",
        "--steps",
        "4",
        "--passes",
        "2",
        "--extra-passes",
        "4",
        "--repeat",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("perf.json"));
    let rows = report["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for (row, threads) in rows.iter().zip([1, 2]) {
        assert_eq!(row["threads"], threads);
        assert_eq!(row["fluid_particles"], 304);
        // Each case ran in a process of its own, at exactly the passes asked for.
        for passes in [2, 4] {
            let case = out.join(format!("cases/hydrostatic_column-{threads}t-{passes}p-r1"));
            let summary = json(&case.join("summary.json"));
            assert_eq!(
                summary["figures"]["outer_iterations_per_step"],
                passes as f64
            );
            assert_eq!(summary["metadata"]["threads"], threads);
            assert!(summary["peak_rss_mib"].as_f64().unwrap() > 0.0);
        }
        assert!(row["peak_rss_mib"].as_f64().unwrap() > 0.0);
        assert!(row["ms_per_extra_pass"].is_number());
        // The process's CPU time per step: some, and no more than its threads (the pool's
        // and the main thread) could have used in the step's wall time.
        let (cpu, wall) = (
            row["cpu_ms_per_step"].as_f64().unwrap(),
            row["mean_ms_per_step"].as_f64().unwrap(),
        );
        assert!(
            cpu > 0.0 && cpu <= (threads + 1) as f64 * wall * 1.05,
            "{row}"
        );
        let trials = row["mean_ms_per_step_spread"]["values"].as_array().unwrap();
        assert_eq!(trials.len(), 2, "{row}");
    }
    assert_eq!(rows[0]["speedup_vs_1_thread"], 1.0);
    // The machine's limits, one entry per thread count, each measured after a case's steps.
    let limits = report["machine_limits"].as_array().unwrap();
    assert_eq!(limits.len(), 2, "{limits:?}");
    for (limit, threads) in limits.iter().zip([1, 2]) {
        assert_eq!(limit["threads"], threads);
        for figure in [
            "triad_gbs_1",
            "triad_gbs",
            "portable_gflops_1",
            "portable_gflops",
        ] {
            assert!(limit[figure].as_f64().unwrap() > 0.0, "{limit}");
        }
        assert_eq!(limit["triad_array_bytes"], 64 << 20);
    }
    // Every row's four phases against its roofs; the search's candidates at least its pairs.
    for row in rows {
        let phases = row["roofline"].as_array().unwrap();
        let names: Vec<&str> = phases
            .iter()
            .map(|p| p["phase"].as_str().unwrap())
            .collect();
        assert_eq!(
            names,
            [
                "neighbour search",
                "local step",
                "global step",
                "rest of step"
            ]
        );
        for p in phases {
            let fraction = p["fraction_of_bound"].as_f64().unwrap();
            assert!(fraction > 0.0 && fraction.is_finite(), "{p}");
            assert!(
                p["gathered_gbs"].as_f64() >= p["compulsory_gbs"].as_f64(),
                "{p}"
            );
        }
    }
    let counts = |passes: usize| {
        let case = out.join(format!("cases/hydrostatic_column-1t-{passes}p-r0"));
        json(&case.join("summary.json"))["output"]["counts"].clone()
    };
    let (two, four) = (counts(2), counts(4));
    assert!(
        two["search_bound_pairs_per_s"].as_f64().unwrap() > 0.0,
        "{two}"
    );
    // The same search in both runs; twice the passes, twice the global steps' work.
    assert_eq!(two["pairs_tested"], four["pairs_tested"]);
    let global = |c: &serde_json::Value| c["phases"][2]["flops"].as_f64().unwrap();
    assert_eq!(global(&four), 2.0 * global(&two), "{two} {four}");
    let roofline = std::fs::read_to_string(out.join("roofline.csv")).unwrap();
    assert_eq!(roofline.lines().count(), 1 + 2 * 4, "{roofline}");
    for threads in [1, 2] {
        assert!(out.join(format!("roofline-{threads}t.svg")).is_file());
    }
    let case = json(&out.join("cases/hydrostatic_column-2t-2p-r0/summary.json"));
    assert_eq!(case["output"]["peaks"]["threads"], 2, "{case}");
    // Measured after the peak memory was read: the triad's 192 MiB are not in it.
    assert!(case["peak_rss_mib"].as_f64().unwrap() < 100.0, "{case}");
    let md = std::fs::read_to_string(out.join("perf.md")).unwrap();
    assert!(md.contains("| hydrostatic_column | 304 |"), "{md}");
    // Each row's largest stolen share over its cases, and the largest of all in perf.md.
    let worst = largest_steal(&out.join("cases"), "").unwrap();
    for row in rows {
        let threads = row["threads"].as_u64().unwrap();
        let own = largest_steal(
            &out.join("cases"),
            &format!("hydrostatic_column-{threads}t-"),
        );
        assert_eq!(row["steal_max"].as_f64(), own, "{row}");
    }
    let line = format!(
        "the hypervisor stole up to {:.1}% of the machine's CPU time",
        100.0 * worst
    );
    assert!(md.contains(&line), "{md}");
    let csv = std::fs::read_to_string(out.join("perf.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    assert!(csv.lines().next().unwrap().ends_with(",steal_max"), "{csv}");
    // A missing scene is refused before anything runs.
    let o = pfbench(&[
        "perf",
        "--scenes",
        missing.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("missing.json: no such scene file"),
        "{}",
        stderr(&o)
    );
}

/// Without `--out`, `perf` writes a new directory under results/runs/ of the working
/// directory, never the committed results/perf.
#[test]
fn perf_without_out_writes_a_new_run_directory() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_pfbench"))
        .current_dir(dir.path())
        .args(["perf", "--scenes", &scene("hydrostatic_column.json")])
        .args(["--threads", "1", "--steps", "3", "--passes", "1"])
        .args(["--extra-passes", "0", "--repeat", "1", "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!dir.path().join("results/perf").exists());
    let runs: Vec<_> = std::fs::read_dir(dir.path().join("results/runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(runs.len(), 1, "{runs:?}");
    assert!(runs[0].join("perf.json").is_file(), "{runs:?}");
}
