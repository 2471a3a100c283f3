//! `pfbench frontier`: a real search on a tiny scene, its brackets consistent with its own
//! probes, and a rerun that resumes instead of running anything again.

use crate::common::{assert_plots, json, pfbench, stderr};

/// A 4 x 7 x 5 lattice (140 particles) that falls in a tank: every probe takes milliseconds.
const TINY: &str = r#"{"name": "base", "particle_radius": 0.05,
    "container": {"min": [-0.5, 0, -0.3], "max": [0.5, 1.0, 0.3]},
    "fluid_blocks": [{"min": [-0.5, 0, -0.3], "max": [0, 0.8, 0.3]}],
    "time_step": {"fixed": 0.002}, "stop": {"tau": 0.001, "max_iterations": 100}}"#;

/// The `over_density` axis's scene: a 0.5 m cube (125 particles at rest density) a support
/// clear of every wall, with an interior a support deep.
const FLOATING: &str = r#"{"name": "floating_block", "particle_radius": 0.05,
    "container": {"min": [-0.5, 0, -0.5], "max": [0.5, 1.0, 0.5]},
    "fluid_blocks": [{"min": [-0.25, 0.25, -0.25], "max": [0.25, 0.75, 0.25]}],
    "time_step": {"fixed": 0.002}, "stop": {"tau": 0.001, "max_iterations": 100}}"#;

#[test]
fn a_frontier_search_brackets_its_edge_with_its_own_probes_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let suite = dir.path().join("suite");
    std::fs::create_dir(&suite).unwrap();
    std::fs::write(suite.join("base.json"), TINY).unwrap();
    std::fs::create_dir(suite.join("frontier")).unwrap();
    std::fs::write(suite.join("frontier/floating_block.json"), FLOATING).unwrap();
    let out = dir.path().join("out");
    let run = |extra: &str| {
        let mut args = vec![
            "frontier",
            "--suite",
            suite.to_str().unwrap(),
            "--solvers",
            "jacobi-1",
            "--formulations",
            "selection",
            "--axes",
            "over_density,max_iterations",
            "--duration",
            "0.2",
            "--out",
            out.to_str().unwrap(),
            "--threads",
            "1",
            "--quiet",
        ];
        args.push(extra);
        pfbench(&args)
    };
    let o = run("--force");
    assert!(o.status.success(), "{}", stderr(&o));
    let report = json(&out.join("frontier.json"));
    let frontiers = report["frontiers"].as_array().unwrap();
    assert_eq!(frontiers.len(), 4, "2 axes x 2 repeats");
    let probes = report["probes"].as_array().unwrap();
    for f in frontiers {
        for edge in ["unstable", "diverged"] {
            let e = &f[edge];
            let kind = e["kind"].as_str().unwrap();
            assert!(
                ["found", "beyond_hard_end", "at_easy_end"].contains(&kind),
                "{f}"
            );
            if kind != "found" {
                continue;
            }
            let (below, at) = (e["below"].as_f64().unwrap(), e["at"].as_f64().unwrap());
            assert!((below - at).abs() <= 0.1 * below.min(at) + 1.0, "{f}");
            // The bracket's ends are probes of the line, on either side of the edge.
            let verdict = |v: f64| {
                probes
                    .iter()
                    .find(|p| {
                        p["axis"] == f["axis"]
                            && p["repeat"] == f["repeat"]
                            && (p["value"].as_f64().unwrap() - v).abs() < 1e-12
                    })
                    .map(|p| p["verdict"].as_str().unwrap().to_string())
                    .unwrap_or_else(|| panic!("no probe at {v}: {f}"))
            };
            let level = |v: &str| {
                ["stable", "degraded", "diverged", "failed"]
                    .iter()
                    .position(|x| *x == v)
                    .unwrap()
                    .min(2)
            };
            let threshold = if edge == "unstable" { 1 } else { 2 };
            assert!(level(&verdict(below)) < threshold, "{f}");
            assert!(level(&verdict(at)) >= threshold, "{f}");
        }
    }
    // The over-dense end (2 rho0) is not a stable start; the probes record its density.
    let densest = probes
        .iter()
        .filter(|p| p["axis"] == "over_density")
        .map(|p| p["start_density"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(densest > 1.8, "densest start {densest} rho0");
    let rows = csv::Reader::from_path(out.join("frontier.csv"))
        .unwrap()
        .records()
        .count();
    assert_eq!(rows, probes.len());
    assert_plots(
        &out,
        &[
            "frontier_over_density".into(),
            "frontier_max_iterations".into(),
        ],
    );
    // Run again: every probe is complete, so nothing runs and the report is the same.
    let cases = std::fs::read_dir(out.join("cases")).unwrap().count();
    let again = run("--resume");
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(std::fs::read_dir(out.join("cases")).unwrap().count(), cases);
    assert_eq!(
        json(&out.join("frontier.json"))["frontiers"],
        report["frontiers"]
    );
}
