//! `pfbench run`: its steps.csv and summary, frames and snapshots, fixed passes.

use crate::common::{json, pfbench, scene, stderr};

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
    // The lattice convention's fluid: 5,000 particles of 0.8 rho0 d^3 (d = 0.05 m), and
    // 0.8 rho0 inside its block.
    let start = &summary["fluid_start"];
    let mass = 5000.0 * 0.8 * 1000.0 * 0.05f64.powi(3);
    assert!(
        (start["mass_kg"].as_f64().unwrap() / mass - 1.0).abs() < 1e-12,
        "{start}"
    );
    let interior = start["interior_density"].as_f64().unwrap();
    assert!((interior - 0.8).abs() < 0.01, "{start}");
    let figures = &summary["figures"];
    assert_eq!(figures["steps"], 4);
    let outer: f64 = rows
        .iter()
        .map(|r| r[col("outer_iterations")].parse::<f64>().unwrap())
        .sum::<f64>()
        / 4.0;
    assert!((figures["outer_iterations_per_step"].as_f64().unwrap() - outer).abs() < 1e-12);
    // Each step's CPU time is its four parts' sum, and positive.
    let num = |r: &csv::StringRecord, name: &str| r[col(name)].parse::<f64>().unwrap();
    for r in &rows {
        let parts: f64 = ["neighbour", "local", "global", "other"]
            .iter()
            .map(|p| num(r, &format!("{p}_cpu_ms")))
            .sum();
        let cpu = num(r, "cpu_ms");
        assert!(
            cpu > 0.0 && (cpu - parts).abs() <= 1e-9 * cpu,
            "{cpu} {parts}"
        );
        // The counted work (§5.12): pairs found and reads of both steps, none of a
        // preparation or an accelerator with the diagonal solve alone.
        for column in ["neighbour_pairs", "local_reads", "global_reads"] {
            assert!(num(r, &format!("work_{column}")) > 0.0, "{column}");
        }
        assert_eq!(
            num(r, "work_prepare_reads") + num(r, "work_accelerator_reads"),
            0.0
        );
    }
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
