//! The `pfbench` command as a user runs it: outputs, their agreement, and input errors.

use std::path::Path;
use std::process::{Command, Output};

fn pfbench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfbench"))
        .args(args)
        .output()
        .expect("pfbench runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scene(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../bench-scenes")
        .join(name)
        .display()
        .to_string()
}

#[test]
fn run_writes_steps_csv_and_summary_that_agree() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = pfbench(&[
        "run",
        "--steps",
        "4",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));

    let mut csv = csv::Reader::from_path(out.join("steps.csv")).unwrap();
    let header: Vec<String> = csv.headers().unwrap().iter().map(String::from).collect();
    assert!(
        header.contains(&"total_ms".to_string())
            && header.contains(&"density_error_mean".to_string())
    );
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    assert_eq!(summary["fluid_particles"], 5000);
    assert_eq!(summary["metadata"]["threads"], 2);
    assert_eq!(summary["solver"]["backend"], "diagonal");
    assert_eq!(summary["scene"]["time_step"]["fixed"], 0.002);
    let figures = &summary["figures"];
    assert_eq!(figures["steps"], 4);
    let outer: f64 = rows
        .iter()
        .map(|r| r[col("outer_iterations")].parse::<f64>().unwrap())
        .sum::<f64>()
        / 4.0;
    assert!((figures["outer_iterations_per_step"].as_f64().unwrap() - outer).abs() < 1e-12);
    let last_time: f64 = rows[3][col("time_s")].parse().unwrap();
    assert!((figures["simulated_time_s"].as_f64().unwrap() - last_time).abs() < 1e-9);
}

#[test]
fn run_refuses_to_overwrite_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    std::fs::write(dir.path().join("keep.txt"), "mine").unwrap();
    let o = pfbench(&["run", "--steps", "1", "--out", out, "--quiet"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let o = pfbench(&["run", "--steps", "1", "--out", out, "--quiet", "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn bad_input_gives_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    std::fs::write(
        &bad,
        "{\n  \"name\": \"x\",\n  \"particle_radius\": -1,\n  \"fluid_blocks\": []\n}",
    )
    .unwrap();
    let out = dir.path().join("o");
    let out = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["run", bad.to_str().unwrap(), "--out", out],
            "field 'particle_radius'",
        ),
        (
            vec!["run", "/no/such/scene.json", "--out", out],
            "/no/such/scene.json: cannot read",
        ),
        (
            vec!["run", "--solver", "nope", "--out", out],
            "valid solvers: diagonal",
        ),
        (vec!["run", "--steps", "0"], "must be at least 1"),
    ];
    for (args, expected) in cases {
        let o = pfbench(&args);
        assert!(!o.status.success(), "{args:?} should fail");
        let e = stderr(&o);
        assert!(e.contains(expected), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{e}");
    }
}

#[test]
fn solvers_lists_the_registry() {
    let o = pfbench(&["solvers"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("diagonal"));
}

#[test]
fn hydrostatic_scene_runs_from_its_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("h");
    let o = pfbench(&[
        "run",
        &scene("hydrostatic_column.json"),
        "--steps",
        "3",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("summary.json").exists());
}

#[test]
fn frames_and_snapshots_show_the_fluid() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let run_s = run.to_str().unwrap();
    let o = pfbench(&[
        "run", "--steps", "4", "--frames", "2", "--format", "ply", "--gif", "--out", run_s,
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "frames/boundary.ply",
        "frames/fluid_000000.ply",
        "frames/fluid_000002.ply",
        "frames/fluid_000004.ply",
        "run.gif",
    ] {
        assert!(
            std::fs::metadata(run.join(f))
                .map(|m| m.len() > 100)
                .unwrap_or(false),
            "{f}"
        );
    }
    let o = pfbench(&["snapshot", run_s, "--frame", "2", "--view", "top"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(run.join("snapshot-000002-top.png").exists());
    let o = pfbench(&["snapshot", run_s, "--frame", "3"]);
    assert!(
        !o.status.success() && stderr(&o).contains("no frame of step 3"),
        "{}",
        stderr(&o)
    );

    // The small dam break seen from the front: its block fills the left of the box.
    let png = dir.path().join("front.png");
    let o = pfbench(&[
        "snapshot",
        &scene("dam_break_small.json"),
        "--view",
        "front",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let image = image::open(&png).unwrap().to_rgb8();
    let fluid_at = |x: u32, y: u32| {
        let p = image.get_pixel(x, y).0;
        p[2] > 150 && p[0] < 80 && p[1] < 100 // the colour of speed 0
    };
    let count = |xs: std::ops::Range<u32>| {
        xs.flat_map(|x| (200..600).map(move |y| (x, y)))
            .filter(|&(x, y)| fluid_at(x, y))
            .count()
    };
    assert!(count(40..300) > 10_000, "no fluid on the left");
    assert_eq!(count(450..700), 0, "fluid where the box is empty");
}

/// Every PNG decodes to an image of nonzero size; every SVG is a whole SVG document.
fn assert_plots(dir: &Path, stems: &[String]) {
    for stem in stems {
        let png = dir.join(format!("{stem}.png"));
        let image = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
        assert!(image.width() > 100 && image.height() > 100, "{stem}");
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{stem}.svg"
        );
        assert!(svg.contains("<text"), "{stem}.svg has no text");
    }
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The largest `machine.steal` of the cases under `cases` whose names start with `prefix`.
fn largest_steal(cases: &Path, prefix: &str) -> Option<f64> {
    std::fs::read_dir(cases)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with(prefix))
        .map(|p| {
            let steal = json(&p.join("summary.json"))["machine"]["steal"].as_f64();
            let steal = steal.expect("every case records its steal");
            assert!((0.0..=1.0).contains(&steal), "{steal}");
            steal
        })
        .reduce(f64::max)
}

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

/// `--param` sweeps another parameter of the solver's last part: Anderson's history here,
/// with no `rho=auto` run beside it.
#[test]
fn sweep_rho_sweeps_any_parameter_of_the_last_part() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep-m");
    let o = pfbench(&[
        "sweep-rho",
        &scene("dam_break_small.json"),
        "--solver",
        "jacobi-1+anderson",
        "--param",
        "m",
        "--values",
        "1:3:2",
        "--steps",
        "2",
        "--warmup",
        "0",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("sweep.json"));
    assert_eq!(report["param"], "m");
    assert!(report["auto"].is_null());
    let specs: Vec<&str> = report["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["spec"].as_str().unwrap())
        .collect();
    assert_eq!(specs, ["jacobi-1+anderson:m=1", "jacobi-1+anderson:m=3"]);
    let mut csv = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
    assert_eq!(&csv.headers().unwrap()[0], "param");
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 2);
    assert_eq!((&rows[1][0], &rows[1][1]), ("m", "3"));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("best m = "), "{stdout}");
}

#[test]
fn sweep_rho_reports_the_fastest_rho_it_ran() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let o = pfbench(&[
        "sweep-rho",
        &scene("dam_break_small.json"),
        "--rho",
        "0.85:0.95:0.05",
        "--steps",
        "3",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("sweep.json"));
    let points = report["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    for (p, rho) in points.iter().zip(["0.85", "0.9", "0.95"]) {
        assert!(
            p["spec"].as_str().unwrap().ends_with(&format!("rho={rho}")),
            "{p}"
        );
        assert_eq!(p["status"], "completed");
    }
    let rows = csv::Reader::from_path(out.join("sweep.csv"))
        .unwrap()
        .records()
        .count();
    assert_eq!(rows, 4, "three rho values and auto");
    assert!(
        report["auto"]["spec"]
            .as_str()
            .unwrap()
            .ends_with("rho=auto")
    );
    // The best rho is one of those run.
    assert_eq!(report["param"], "rho");
    let best_rho = report["best"]["value"].as_f64().unwrap();
    assert!(
        [0.85, 0.9, 0.95]
            .iter()
            .any(|r| (best_rho - r).abs() < 1e-9)
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains(&format!("best rho = {best_rho:.4}")),
        "{stdout}"
    );
    // The largest stolen share of the sweep's cases, named in its text and its CSV.
    let worst = largest_steal(&out.join("cases"), "").unwrap();
    let line = format!(
        "dam_break_small: the hypervisor stole up to {:.1}% of the machine's CPU time",
        100.0 * worst
    );
    assert!(stdout.contains(&line), "{stdout}");
    let header = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert!(header.lines().next().unwrap().ends_with(",steal_max"));
    let stems = ["sweep_ms".to_string(), "sweep_iterations".to_string()];
    assert_plots(&out, &stems);
    std::fs::remove_file(out.join("sweep_ms.png")).unwrap();
    let o = pfbench(&["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_plots(&out, &stems);
}

/// tune-rho's search: its page holds the metadata and a table with a row per evaluation of
/// tune.json, in search order; the chosen rho is the fastest completed evaluation.
#[test]
fn tune_rho_tabulates_every_evaluation_and_chooses_the_fastest() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tune");
    let o = pfbench(&[
        "tune-rho",
        &scene("dam_break_small.json"),
        "--probe-steps",
        "2",
        "--probe-iterations",
        "5",
        "--steps",
        "3",
        "--warmup",
        "1",
        "--evaluations",
        "3",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("tune.json"));
    let evaluations = report["evaluations"].as_array().unwrap();
    assert_eq!(evaluations.len(), 3);
    let ms = |p: &serde_json::Value| p["figures"]["mean_ms_per_step"].as_f64().unwrap();
    let fastest = evaluations
        .iter()
        .filter(|p| p["status"] == "completed")
        .min_by(|a, b| ms(a).total_cmp(&ms(b)))
        .unwrap();
    assert_eq!(report["chosen_rho"], fastest["value"]);

    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("<section id=\"metadata\">"));
    let metadata_rows = 7;
    let header_rows = 1;
    assert_eq!(
        html.matches("<tr>").count(),
        metadata_rows + header_rows + evaluations.len(),
        "{html}"
    );
    for p in evaluations {
        let rho = format!(">{:.4}</td>", p["value"].as_f64().unwrap());
        assert!(html.contains(&rho), "{rho}: {html}");
    }
}

#[test]
fn convergence_logs_every_iteration_against_the_fixed_point() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("conv");
    let o = pfbench(&[
        "convergence",
        &scene("dam_break_small.json"),
        "--step",
        "40",
        "--iterations",
        "5",
        "--solvers",
        "jacobi-1,diagonal",
        "--reference-iterations",
        "300",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<csv::StringRecord> = csv::Reader::from_path(out.join("convergence.csv"))
        .unwrap()
        .records()
        .map(Result::unwrap)
        .collect();
    assert_eq!(rows.len(), 10);
    let column = |k: usize, solver: &str| -> Vec<f64> {
        rows.iter()
            .filter(|r| &r[0] == solver)
            .map(|r| r[k].parse().unwrap())
            .collect()
    };
    // jacobi-1 and the diagonal solve are the same exact solve in selection: the same errors
    // up to rounding.
    for (a, b) in column(3, "jacobi-1").iter().zip(column(3, "diagonal")) {
        assert!((a - b).abs() <= 1e-9 * b.abs(), "{a} vs {b}");
    }
    let times = column(2, "jacobi-1");
    assert!(times.windows(2).all(|w| w[1] > w[0]), "{times:?}");
    let errors = column(3, "jacobi-1");
    assert!(errors.iter().all(|e| e.is_finite() && *e >= 0.0));
    assert!(
        errors[4] < errors[0],
        "the iterates approach the fixed point: {errors:?}"
    );
    let report = json(&out.join("convergence.json"));
    assert_eq!(report["reference"]["solver"], "diagonal");
    assert_plots(
        &out,
        &[
            "convergence".to_string(),
            "convergence_iterations".to_string(),
        ],
    );
}

#[test]
fn experiment_commands_reject_bad_options_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let out = out.to_str().unwrap();
    let small = scene("dam_break_small.json");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["compare", "--solvers", "cg,nope", "--out", out],
            "--solvers 'nope'",
        ),
        (
            vec!["compare", "--tau", "1e-3,0", "--out", out],
            "not a positive number",
        ),
        (
            vec!["sweep-rho", &small, "--rho", "0.9:1.0:0.05", "--out", out],
            "bad value '1' for 'rho': must be auto, adaptive or lie in (0, 1)",
        ),
        (
            vec!["sweep-rho", &small, "--param", "S", "--out", out],
            "--values: give the values of S",
        ),
        (
            vec![
                "sweep-rho",
                &small,
                "--param",
                "m",
                "--values",
                "1:2:1",
                "--out",
                out,
            ],
            "'chebyshev' has no parameter 'm'",
        ),
        (
            vec!["sweep-rho", &small, "--solver", "cg", "--out", out],
            "not Chebyshev-accelerated",
        ),
        (vec!["plot", out], "no table.json"),
        (
            vec!["convergence", "/no/such.json", "--step", "1", "--out", out],
            "/no/such.json: cannot read",
        ),
    ];
    for (args, expected) in cases {
        let o = pfbench(&args);
        assert!(!o.status.success(), "{args:?} should fail");
        let e = stderr(&o);
        assert!(e.contains(expected), "{args:?}: {e}");
        let first = e.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("error: ") && first.contains(expected),
            "{e}"
        );
        assert!(!e.contains("panicked"), "{e}");
    }
}

#[test]
fn ctrl_c_ends_a_run_with_an_interrupted_summary_of_the_steps_done() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let child = Command::new(env!("CARGO_BIN_EXE_pfbench"))
        .args(["run", "--steps", "100000", "--quiet", "--out"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let csv = out.join("steps.csv");
    wait_for_lines_beyond(&csv, 3, "the run did not start");
    let o = interrupt(child);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["status"], "interrupted");
    let rows = csv::Reader::from_path(&csv).unwrap().records().count();
    assert_eq!(summary["figures"]["steps"].as_u64().unwrap() as usize, rows);
    assert!((3..100000).contains(&rows));
}

/// Sends Ctrl-C (SIGINT) to `child` and waits for it.
fn interrupt(child: std::process::Child) -> Output {
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    child.wait_with_output().unwrap()
}

fn csv_lines(csv: &Path) -> usize {
    std::fs::read_to_string(csv).map_or(0, |t| t.lines().count())
}

/// Waits until `csv` has more than `lines` lines.
fn wait_for_lines_beyond(csv: &Path, lines: usize, what: &str) {
    let started = std::time::Instant::now();
    while csv_lines(csv) <= lines {
        assert!(started.elapsed().as_secs() < 120, "{what}");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

#[test]
fn a_pause_file_holds_the_run_between_steps_until_it_is_removed() {
    let dir = tempfile::tempdir().unwrap();
    let (out, pause) = (dir.path().join("run"), dir.path().join("pause"));
    let child = Command::new(env!("CARGO_BIN_EXE_pfbench"))
        .args(["run", "--steps", "100000", "--quiet", "--out"])
        .arg(&out)
        .env("PFBENCH_PAUSE_FILE", &pause)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let csv = out.join("steps.csv");
    wait_for_lines_beyond(&csv, 3, "the run did not start");
    std::fs::write(&pause, "").unwrap();
    // The step under way when the file appeared may still finish; none after it.
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let held = csv_lines(&csv);
    std::thread::sleep(std::time::Duration::from_millis(2000));
    assert_eq!(csv_lines(&csv), held, "a step ran while paused");
    std::fs::remove_file(&pause).unwrap();
    wait_for_lines_beyond(&csv, held, "the run did not go on after the pause");
    let o = interrupt(child);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
}

#[test]
fn stability_gives_every_case_a_verdict_and_goes_on_after_a_diverged_run() {
    let dir = tempfile::tempdir().unwrap();
    let suite = dir.path().join("suite");
    std::fs::create_dir(&suite).unwrap();
    for case in ["over_dense", "single_particle"] {
        std::fs::copy(
            scene(&format!("stability/{case}.json")),
            suite.join(format!("{case}.json")),
        )
        .unwrap();
    }
    let out = dir.path().join("out");
    let o = pfbench(&[
        "stability",
        "--suite",
        suite.to_str().unwrap(),
        "--solvers",
        "diagonal,chebyshev",
        "--steps",
        "4",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<csv::StringRecord> = csv::Reader::from_path(out.join("stability.csv"))
        .unwrap()
        .records()
        .map(Result::unwrap)
        .collect();
    assert_eq!(rows.len(), 8, "2 cases x 2 formulations x 2 solvers");
    let verdict = |case: &str, formulation: &str, solver: &str| -> String {
        rows.iter()
            .find(|r| &r[0] == case && &r[1] == formulation && &r[2] == solver)
            .map(|r| r[3].to_string())
            .unwrap()
    };
    // The over-dense start explodes in its first step; the suite records it and goes on.
    assert_eq!(verdict("over_dense", "selection", "diagonal"), "diverged");
    assert_eq!(
        verdict("single_particle", "selection", "diagonal"),
        "stable"
    );
    assert_eq!(
        verdict("single_particle", "centered", "chebyshev"),
        "stable"
    );
    // The diagonal solve cannot run the coupled system: failed, with the reason.
    assert_eq!(verdict("single_particle", "centered", "diagonal"), "failed");
    let md = std::fs::read_to_string(out.join("stability.md")).unwrap();
    assert!(md.contains("| over_dense | selection | diverged |"), "{md}");
    let report = json(&out.join("stability.json"));
    assert_eq!(report["results"].as_array().unwrap().len(), 8);
    assert_plots(&out, &["stability".to_string()]);
}

#[test]
fn an_unwritable_output_directory_is_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let inside = file.join("out");
    for command in [
        &["run", "--steps", "1"][..],
        &["compare", "--steps", "1"][..],
    ] {
        let mut args = command.to_vec();
        args.extend(["--out", inside.to_str().unwrap(), "--quiet"]);
        let o = pfbench(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let e = stderr(&o);
        assert!(
            e.starts_with("error: ") && e.contains("cannot create the output directory"),
            "{e}"
        );
        assert_eq!(e.trim().lines().count(), 1, "{e}");
    }
}

#[test]
fn passes_fixes_the_outer_iterations_of_every_step() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p");
    let o = pfbench(&[
        "run",
        &scene("hydrostatic_column.json"),
        "--steps",
        "4",
        "--passes",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["fixed_passes"], 2);
    assert_eq!(summary["figures"]["outer_iterations_per_step"], 2.0);
    let csv = std::fs::read_to_string(out.join("steps.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5);
    let o = pfbench(&["run", "--passes", "0", "--steps", "1"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--passes"), "{}", stderr(&o));
}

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
        let trials = row["mean_ms_per_step_spread"]["values"].as_array().unwrap();
        assert_eq!(trials.len(), 2, "{row}");
    }
    assert_eq!(rows[0]["speedup_vs_1_thread"], 1.0);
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

#[test]
fn validate_reads_the_gauges_against_the_record_at_each_radius() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("validate");
    let o = pfbench(&[
        "validate",
        // No --record: the record beside the scene is the default, wherever the run starts.
        &scene("validation/spheric_test2.json"),
        "--solvers",
        "diagonal",
        "--radii",
        "0.05,0.04",
        "--duration",
        "0.05",
        "--threads",
        "1",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("validate.json"));
    let record = report["record"].as_str().unwrap();
    assert!(
        record.ends_with("validation/spheric_test2_kleefsman2005_exp.csv"),
        "{record}"
    );
    let samples = report["sample_times"].as_array().unwrap().len();
    assert_eq!(samples, 6, "every 0.01 s of 0.05 s");
    let gauges = report["gauges"].as_array().unwrap();
    let names: Vec<&str> = gauges.iter().map(|g| g["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["H1", "H2", "H3", "H4"]);
    // H4 stands in the reservoir: about 0.55 m at the start, in the record and the run.
    assert!((gauges[3]["heights"][0].as_f64().unwrap() - 0.55).abs() < 0.01);
    let runs = report["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for run in runs {
        assert_eq!(run["status"], "completed");
        let id = run["case"].as_str().unwrap();
        let csv = std::fs::read_to_string(out.join("cases").join(id).join("gauges.csv")).unwrap();
        assert!(csv.starts_with("time_s,H1,H2,H3,H4\n"), "{csv}");
        let h4 = &run["gauges"][3];
        assert!(h4["rms_m"].as_f64().unwrap() < 0.1, "{h4}");
        assert_eq!(h4["heights"].as_array().unwrap().len(), samples);
        let start = h4["heights"][0].as_f64().unwrap();
        assert!(
            (start - 0.55).abs() < 0.05,
            "the run's H4 starts at {start} m"
        );
    }
    assert_eq!(report["orders"].as_array().unwrap().len(), 4);
    let md = std::fs::read_to_string(out.join("validate.md")).unwrap();
    assert!(md.contains("## Resolution study"), "{md}");
    assert!(out.join("heights_r40.0mm_H4.png").exists());
    let o = pfbench(&["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = pfbench(&[
        "validate",
        "--record",
        "/nonexistent.csv",
        "--out",
        dir.path().join("x").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("/nonexistent.csv"), "{}", stderr(&o));
}
