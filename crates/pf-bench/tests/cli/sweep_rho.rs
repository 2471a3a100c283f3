//! `pfbench sweep-rho`.

use crate::common::{assert_plots, json, largest_steal, pfbench, scene, stderr};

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
