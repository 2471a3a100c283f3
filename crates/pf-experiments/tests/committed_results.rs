//! Every committed result directory under results/ redraws with `pfbench plot`'s code from
//! its JSON alone, whatever schema version wrote it: each is copied (its JSON only) into a
//! temporary directory and its charts drawn there.

use std::path::{Path, PathBuf};

use pf_experiments::Experiments;
use pf_experiments::commands::plot;

/// Every directory under results/ (outside `runs/` and `cases/`) that holds the report of
/// an experiment of the list, with that report's file name.
fn results_dirs(experiments: &Experiments) -> Vec<(PathBuf, &'static str)> {
    let results = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../results");
    let mut found = Vec::new();
    let mut stack = vec![results];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() && !path.ends_with("runs") && !path.ends_with("cases") {
                stack.push(path);
            }
        }
        if let Some(e) = experiments.of_dir(&dir) {
            found.push((dir, e.report_file()));
        }
    }
    found.sort();
    found
}

#[test]
fn every_committed_result_directory_redraws_from_its_json() {
    let experiments = Experiments::builtin();
    let dirs = results_dirs(&experiments);
    assert!(dirs.len() >= 7, "found only {dirs:?}");
    for (dir, report) in dirs {
        let copy = tempfile::tempdir().unwrap();
        std::fs::copy(dir.join(report), copy.path().join(report)).unwrap();
        let written =
            plot(&experiments, copy.path()).unwrap_or_else(|e| panic!("{}: {e:#}", dir.display()));
        // The reports of a bank, a perf table and a rho tuning have no charts; every other
        // report draws some.
        assert!(
            !written.is_empty() || ["bank.json", "perf.json", "tune.json"].contains(&report),
            "{}: no charts",
            dir.display()
        );
        for file in written {
            let bytes = std::fs::metadata(&file).unwrap().len();
            assert!(bytes > 1000, "{}: {bytes} bytes", file.display());
        }
    }
}
