//! `pfbench stability`.

use crate::common::{assert_plots, json, pfbench, scene, stderr};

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
