//! `pfbench validate`.

use crate::common::{json, pfbench, scene, stderr};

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
