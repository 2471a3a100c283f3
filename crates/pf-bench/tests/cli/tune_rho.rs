//! `pfbench tune-rho`.

use crate::common::{json, pfbench, scene, stderr};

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
