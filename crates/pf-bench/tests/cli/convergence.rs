//! `pfbench convergence`.

use crate::common::{assert_plots, json, pfbench, scene, stderr};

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
