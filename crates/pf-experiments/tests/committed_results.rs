//! Every committed result directory under results/ redraws with `pfbench plot`'s code from
//! its JSON alone, whatever schema version wrote it: each is copied (its JSON only) into a
//! temporary directory and its charts drawn there.

use std::path::{Path, PathBuf};

use pf_experiments::Experiments;
use pf_experiments::commands::plot;

const REPORTS: [&str; 5] = [
    "table.json",
    "sweep.json",
    "convergence.json",
    "stability.json",
    "validate.json",
];

fn results_dirs() -> Vec<PathBuf> {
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
        if REPORTS.iter().any(|r| dir.join(r).is_file()) {
            found.push(dir);
        }
    }
    found.sort();
    found
}

#[test]
fn every_committed_result_directory_redraws_from_its_json() {
    let dirs = results_dirs();
    assert!(dirs.len() >= 7, "found only {dirs:?}");
    for dir in dirs {
        let copy = tempfile::tempdir().unwrap();
        for report in REPORTS {
            if dir.join(report).is_file() {
                std::fs::copy(dir.join(report), copy.path().join(report)).unwrap();
            }
        }
        let written = plot(&Experiments::builtin(), copy.path())
            .unwrap_or_else(|e| panic!("{}: {e:#}", dir.display()));
        assert!(!written.is_empty(), "{}: no charts", dir.display());
        for file in written {
            let bytes = std::fs::metadata(&file).unwrap().len();
            assert!(bytes > 1000, "{}: {bytes} bytes", file.display());
        }
    }
}
