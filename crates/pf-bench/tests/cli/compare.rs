//! `pfbench compare`, and `plot`, `diff` and `report` of its tables.

use std::path::Path;

use crate::common::{assert_plots, json, pfbench, scene, stderr};

/// Bold in table.md is the fastest artifact-free run at the table's tau (1e-2), and so is
/// the one `fastest_artifact_free` row of table.csv.
fn assert_bold_is_the_fastest_artifact_free(
    out: &Path,
    runs: &[serde_json::Value],
    rows: &[csv::StringRecord],
    fastest_col: usize,
) {
    let median =
        |r: &serde_json::Value| r["timing"]["mean_ms_per_step"]["median"].as_f64().unwrap();
    let interval = |r: &serde_json::Value| {
        let m = &r["timing"]["mean_ms_per_step"];
        (
            m["ci_low"].as_f64().unwrap(),
            m["ci_high"].as_f64().unwrap(),
        )
    };
    let free: Vec<&serde_json::Value> = runs
        .iter()
        .filter(|r| r["tau"] == 1e-2 && r["artifacts"].as_array().unwrap().is_empty())
        .collect();
    let fastest = free.iter().min_by(|a, b| median(a).total_cmp(&median(b)));
    let md = std::fs::read_to_string(out.join("table.md")).unwrap();
    let table1: Vec<&str> = md
        .lines()
        .take_while(|l| !l.starts_with("Each entry"))
        .collect();
    let bold: Vec<&&str> = table1.iter().filter(|l| l.contains("**")).collect();
    let tied: Vec<&&str> = table1.iter().filter(|l| l.contains('≈')).collect();
    let clear = fastest.is_some_and(|f| {
        let (lo, hi) = interval(f);
        free.iter()
            .filter(|r| !std::ptr::eq(**r, *f))
            .all(|r| interval(r).0 > hi || interval(r).1 < lo)
    });
    match (fastest, clear) {
        (Some(f), true) => {
            assert_eq!(bold.len(), 1, "{md}");
            assert!(tied.is_empty(), "{md}");
            let spec = f["solver"]["spec"].as_str().unwrap();
            assert!(bold[0].starts_with(&format!("| {spec} |")), "{md}");
            assert!(bold[0].contains(&format!("**{:.1} ms", median(f))), "{md}");
        }
        (Some(_), false) => {
            assert!(bold.is_empty(), "no clear winner, no bold: {md}");
            assert!(tied.len() >= 2, "the fastest and its ties are marked: {md}");
        }
        (None, _) => assert!(bold.is_empty(), "{md}"),
    }
    assert!(md.contains("artifact-free"), "the footer states the bounds");
    let csv_fastest = rows.iter().filter(|r| &r[fastest_col] == "true").count();
    assert_eq!(csv_fastest, usize::from(clear));
}

/// `pfbench plot` redraws the same files from table.json.
fn assert_replot_draws_the_same_files(out: &Path, stems: &[String]) {
    let before: Vec<Vec<u8>> = stems
        .iter()
        .flat_map(|s| [format!("{s}.png"), format!("{s}.svg")])
        .map(|f| {
            let bytes = std::fs::read(out.join(&f)).unwrap();
            std::fs::remove_file(out.join(&f)).unwrap();
            bytes
        })
        .collect();
    let o = pfbench(&["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let after: Vec<Vec<u8>> = stems
        .iter()
        .flat_map(|s| [format!("{s}.png"), format!("{s}.svg")])
        .map(|f| std::fs::read(out.join(&f)).unwrap())
        .collect();
    assert!(before == after, "pfbench plot drew different files");
}

/// plan.json lists the reference and 2 trials of 2 taus x 2 solvers, every first trial
/// before any second one (ABCABC), and each run's timing has one value per trial.
fn assert_trials_are_interleaved_and_spread(out: &Path, runs: &[serde_json::Value]) {
    let plan = json(&out.join("plan.json"));
    assert_eq!(plan["experiment"], "compare");
    let cases = plan["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 9, "reference + 2 trials x 2 tau x 2 solvers");
    // Interleaved: every configuration's first trial before any second one (ABCABC).
    let trials: Vec<u64> = cases[1..]
        .iter()
        .map(|c| c["repeat"].as_u64().unwrap())
        .collect();
    assert_eq!(trials, [0, 0, 0, 0, 1, 1, 1, 1]);
    for run in runs {
        let spread = &run["timing"]["mean_ms_per_step"];
        assert_eq!(spread["values"].as_array().unwrap().len(), 2, "{run}");
        let value = |k: &str| spread[k].as_f64().unwrap();
        assert!(value("min") <= value("median") && value("median") <= value("max"));
    }
}

/// `--repeat 2,1` gives the first scene 2 trials and the second one; a single trial is
/// neither bold nor tied (one timing cannot be told from noise); a list that fits neither
/// one count nor one per scene is refused, naming the option.
#[test]
fn compare_repeats_per_scene_and_never_crowns_a_single_trial() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    let args = |repeat: &'static str| {
        let mut a: Vec<String> = ["compare", "--solvers", "jacobi-1", "--steps", "3"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        a.extend([scene("dam_break_small.json"), scene("obstacle_small.json")]);
        a.extend(
            [
                "--tau", "1e-2", "--warmup", "0", "--repeat", repeat, "--quiet",
            ]
            .map(String::from),
        );
        a.extend(["--out".to_string(), out.display().to_string()]);
        a
    };
    let run = |a: Vec<String>| pfbench(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let refused = run(args("2,1,1"));
    assert!(!refused.status.success());
    assert!(
        stderr(&refused).contains("--repeat"),
        "{}",
        stderr(&refused)
    );
    assert!(
        !out.join("plan.json").exists(),
        "a refused option must not start the runs"
    );

    let o = run(args("2,1"));
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("table.json"));
    assert_eq!(report["repeat"], 2);
    let plan = json(&out.join("plan.json"));
    assert_eq!(
        plan["cases"].as_array().unwrap().len(),
        5,
        "2 references + 2 + 1 trials"
    );
    let scenes = report["scenes"].as_array().unwrap();
    for (scene, trials) in scenes.iter().zip([2, 1]) {
        assert_eq!(scene["repeat"], trials);
        let spread = &scene["runs"][0]["timing"]["mean_ms_per_step"];
        assert_eq!(spread["values"].as_array().unwrap().len(), trials);
    }
    let md = std::fs::read_to_string(out.join("table.md")).unwrap();
    let row = md.lines().find(|l| l.starts_with("| jacobi-1 |")).unwrap();
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    let free = scenes[0]["runs"][0]["artifacts"]
        .as_array()
        .unwrap()
        .is_empty();
    assert_eq!(cells[2].contains("**"), free, "{md}");
    assert!(!cells[3].contains("**") && !cells[3].contains('≈'), "{md}");
    assert!(
        md.contains("2 at dam_break_small, 1 at obstacle_small"),
        "{md}"
    );
}

#[test]
fn compare_writes_tables_runs_and_plots_that_agree() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    let steps = 6;
    let o = pfbench(&[
        "compare",
        &scene("dam_break_small.json"),
        "--solvers",
        "jacobi-1,chebyshev:rho=0.9,S=1",
        "--steps",
        &steps.to_string(),
        "--warmup",
        "1",
        "--tau",
        "1e-2,1e-3",
        "--repeat",
        "2",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("table.json"));
    assert_eq!(report["repeat"], 2);
    assert_eq!(report["metadata"]["threads"], 2);
    let scene_r = &report["scenes"][0];
    assert_eq!(scene_r["name"], "dam_break_small");
    assert_eq!(scene_r["fluid_particles"], 5000);
    assert_eq!(scene_r["reference"]["solver"]["spec"], "diagonal");
    assert!((scene_r["reference"]["tau"].as_f64().unwrap() - 1e-5).abs() < 1e-18);
    let runs = scene_r["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    assert_unconverged_mark_distinguishes(&out, runs);

    // Every case ran alone into cases/<id>/ with a row per step in its steps.csv.
    for run in runs.iter().chain([&scene_r["reference"]]) {
        let path = out.join(run["steps_csv"].as_str().unwrap());
        assert!(path.starts_with(out.join("cases")), "{}", path.display());
        let rows = csv::Reader::from_path(&path).unwrap().records().count();
        assert_eq!(rows, steps, "{}", path.display());
        assert!(path.with_file_name("summary.json").is_file());
    }
    assert_trials_are_interleaved_and_spread(&out, runs);
    let convergence = &scene_r["reference_convergence"];
    assert_eq!(convergence["steps"], steps);
    assert!(convergence["last_increment_max_d"].as_f64().unwrap() >= 0.0);
    // Each run is compared with the reference: a finite deviation, none for the reference.
    assert!(scene_r["reference"]["final_deviation_d"].is_null());
    for run in runs {
        let deviation = run["final_deviation_d"].as_f64().unwrap();
        assert!(deviation.is_finite() && deviation >= 0.0, "{run}");
    }

    // table.csv: the reference, then a row per run, in the report's order.
    let mut csv = csv::Reader::from_path(out.join("table.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 5);
    assert_eq!(&rows[0][col("role")], "reference");
    for (row, run) in rows[1..].iter().zip(runs) {
        assert_eq!(&row[col("solver")], run["solver"]["spec"].as_str().unwrap());
    }

    assert_bold_is_the_fastest_artifact_free(&out, runs, &rows, col("fastest_artifact_free"));
    let stems: Vec<String> = ["ms_per_step", "outer_iterations", "error_vs_time"]
        .iter()
        .map(|s| format!("{s}-dam_break_small"))
        .collect();
    assert_plots(&out, &stems);

    assert_replot_draws_the_same_files(&out, &stems);
    assert_diff_matches_rows_and_flags_regressions(&out, dir.path());
    assert_report_pages(&out, dir.path());
}

/// compare wrote its page, and `pfbench report DIR` writes DIR/index.html again: the metadata, every table row of table.md,
/// each SVG chart inline and links to the data files, no script; for the folder above it,
/// that page again and an index linking it.
fn assert_report_pages(out: &Path, parent: &Path) {
    assert!(out.join("index.html").is_file(), "compare writes its page");
    let o = pfbench(&["report", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    let md = std::fs::read_to_string(out.join("table.md")).unwrap();
    let md_rows = md
        .lines()
        .filter(|l| l.starts_with('|') && !l.starts_with("|---"))
        .count();
    let metadata_rows = 7;
    assert_eq!(html.matches("<tr>").count(), md_rows + metadata_rows);
    let svgs = std::fs::read_dir(out)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "svg")
        })
        .count();
    assert!(svgs > 0);
    assert_eq!(html.matches("<figure id=\"plot-").count(), svgs);
    assert_eq!(html.matches("<svg").count(), svgs);
    for link in ["table.csv", "table.json", "table.md", "cases/"] {
        assert!(html.contains(&format!("<a href=\"{link}\">")), "{link}");
    }
    assert!(!html.contains("<script"));

    // With a findings page beside the report, the page opens with it.
    let findings = "# What it shows\n\nThe findings of this comparison, first.\n";
    std::fs::write(out.join("README.md"), findings).unwrap();
    let o = pfbench(&["report", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let (shown, table) = (
        html.find("The findings of this comparison, first."),
        html.find("<tr>"),
    );
    assert!(
        shown.is_some_and(|f| table.is_some_and(|t| f < t)),
        "{html}"
    );
    std::fs::remove_file(out.join("README.md")).unwrap();

    let o = pfbench(&["report", parent.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let index = std::fs::read_to_string(parent.join("index.html")).unwrap();
    assert!(
        index.contains("<a href=\"cmp/index.html\">compare: "),
        "{index}"
    );
    let o = pfbench(&["report", out.join("cases").to_str().unwrap()]);
    assert!(!o.status.success(), "a folder without reports is an error");
}

/// `pfbench diff` of a report against itself: every row the same within noise (its ratio's
/// interval holds 1), exit 0 even with `--fail-above 0`. Against a copy whose first run took
/// ten times as long in every trial: that row is slower, a regression beyond 50% (exit 3,
/// the row named), but not beyond 2000%.
fn assert_diff_matches_rows_and_flags_regressions(out: &Path, tmp: &Path) {
    let table = out.to_str().unwrap();
    let o = pfbench(&["diff", table, table, "--fail-above", "0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(text.matches("same within noise").count(), 4, "{text}");
    assert!(
        text.contains("| dam_break_small | `jacobi-1` | 1e-2 |"),
        "{text}"
    );
    assert!(!text.contains("Only in"), "{text}");

    let mut report = json(&out.join("table.json"));
    let run = &report["scenes"][0]["runs"][0];
    let (solver, tau) = (
        run["solver"]["spec"].as_str().unwrap().to_string(),
        run["tau"].as_f64().unwrap(),
    );
    let spread = &mut report["scenes"][0]["runs"][0]["timing"]["mean_ms_per_step"];
    for key in ["median", "min", "max", "ci_low", "ci_high"] {
        spread[key] = (10.0 * spread[key].as_f64().unwrap()).into();
    }
    let slowed = tmp.join("slowed.json");
    std::fs::write(&slowed, serde_json::to_string(&report).unwrap()).unwrap();
    let slowed = slowed.to_str().unwrap();
    let o = pfbench(&["diff", table, slowed, "--fail-above", "0.5"]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let cell = format!("`{solver}` | {tau:e} |");
    let first = text.lines().find(|l| l.contains(&cell)).unwrap();
    assert!(
        first.contains("| 10.000 [") && first.contains("| slower |"),
        "{first}"
    );
    let named = format!("dam_break_small {solver} tau={tau:e}");
    assert!(stderr(&o).contains(&named), "{}", stderr(&o));
    let o = pfbench(&["diff", table, slowed, "--fail-above", "20"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = pfbench(&["diff", table, "/nonexistent"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("/nonexistent"), "{}", stderr(&o));
}

#[test]
fn compare_runs_a_duration_under_an_overridden_time_step_and_cuts_it_into_phases() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("whole");
    let o = pfbench(&[
        "compare",
        &scene("hydrostatic_column.json"),
        "--solvers",
        "diagonal",
        "--duration",
        "0.012",
        "--time-step",
        "fixed:0.004",
        "--relaxation",
        "none",
        "--phase-window",
        "0.004",
        "--repeat",
        "1",
        "--tau",
        "1e-3",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("table.json"));
    assert_eq!(report["duration_s"], 0.012);
    let run = &report["scenes"][0]["runs"][0];
    // 0.012 s of 4 ms steps is three steps, whatever the scene's own control says.
    assert_eq!(run["figures"]["steps"], 3);
    assert!((run["figures"]["simulated_time_s"].as_f64().unwrap() - 0.012).abs() < 1e-12);
    let phases = run["phases"].as_array().unwrap();
    assert_eq!(phases.len(), 3, "{phases:?}");
    assert!(phases.iter().all(|p| p["steps"] == 1));
    let case = out.join(run["steps_csv"].as_str().unwrap());
    let summary = json(&case.with_file_name("summary.json"));
    assert_eq!(summary["scene"]["time_step"]["fixed"], 0.004);
    assert_eq!(summary["scene"]["projection"]["relaxation"], "none");
    assert!(summary["machine"]["load_before"].as_array().unwrap().len() == 3);
    // The stolen share of CPU time: recorded per case, carried to the entry and the table.
    let steal = summary["machine"]["steal"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&steal), "{steal}");
    assert_eq!(run["timing"]["steal_max"].as_f64(), Some(steal));
    let md = std::fs::read_to_string(out.join("table.md")).unwrap();
    assert!(md.contains("## Phases: hydrostatic_column"), "{md}");
    let stolen = format!(
        "the hypervisor stole up to {:.1}% of the machine's CPU time",
        100.0 * steal
    );
    assert!(md.contains(&stolen), "{md}");
    let csv = std::fs::read_to_string(out.join("table.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains(",steal_max,"), "{csv}");
    assert!(
        out.join("ms_per_step_over_time-hydrostatic_column.png")
            .is_file()
    );
}

/// A CFL run stops at the duration too; without a reference run nothing is measured
/// against one.
#[test]
fn compare_under_cfl_without_a_reference_measures_no_deviation() {
    let dir = tempfile::tempdir().unwrap();
    let cfl = dir.path().join("cfl");
    let o = pfbench(&[
        "compare",
        &scene("hydrostatic_column.json"),
        "--solvers",
        "diagonal",
        "--duration",
        "0.01",
        "--time-step",
        "cfl",
        "--repeat",
        "1",
        "--reference",
        "none",
        "--out",
        cfl.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&cfl.join("table.json"));
    let scene_r = &report["scenes"][0];
    let t = scene_r["runs"][0]["figures"]["simulated_time_s"]
        .as_f64()
        .unwrap();
    assert!((0.01..0.01 + 0.0051).contains(&t), "{t}");
    assert!(scene_r["reference"].is_null() && scene_r["reference_convergence"].is_null());
    assert!(scene_r["runs"][0]["final_deviation_d"].is_null());
    assert_eq!(scene_r["runs"][0]["artifacts"].as_array().unwrap().len(), 0);
    let plan = json(&cfl.join("plan.json"));
    let ids: Vec<&str> = plan["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert_eq!(
        ids.len(),
        3,
        "one case per default tau, no reference: {ids:?}"
    );
    assert!(ids.iter().all(|id| !id.contains("reference")), "{ids:?}");
    let md = std::fs::read_to_string(cfl.join("table.md")).unwrap();
    assert!(md.contains("no reference run (`--reference none`)"), "{md}");
    assert!(!md.contains("(reference)"), "{md}");
    assert!(
        !cfl.join("deviation_vs_time-hydrostatic_column.png")
            .exists()
    );
    assert!(
        cfl.join("error_p99_vs_time-hydrostatic_column.png")
            .is_file()
    );
}

/// The `‡` of Table 1 marks the entries judged against an unconverged reference only where
/// it tells entries apart: when every entry is, the legend says so once and no entry is
/// marked.
fn assert_unconverged_mark_distinguishes(out: &Path, runs: &[serde_json::Value]) {
    let md = std::fs::read_to_string(out.join("table.md")).unwrap();
    let table: String = md
        .lines()
        .skip_while(|l| !l.starts_with("| solver |"))
        .take_while(|l| l.starts_with('|'))
        .collect();
    let flagged = |r: &serde_json::Value| r["judged_by_unconverged_reference"] == true;
    // Table 1 shows the first tau's runs: one per solver.
    let shown: Vec<&serde_json::Value> =
        runs.iter().filter(|r| r["tau"] == runs[0]["tau"]).collect();
    if shown.iter().all(|r| flagged(r)) {
        assert!(!table.contains('‡'), "{md}");
        assert!(md.contains("Every entry's deviation verdict"), "{md}");
    } else {
        assert_eq!(
            table.matches('‡').count(),
            shown.iter().filter(|r| flagged(r)).count(),
            "{md}"
        );
    }
}
