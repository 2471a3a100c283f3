//! What the tests over the committed results share.

use std::path::{Path, PathBuf};

use pf_experiments::Experiments;

/// Every directory under results/ (outside `runs/` and `cases/`) that holds the report of
/// an experiment of the list, with that report's file name.
pub(crate) fn results_dirs(experiments: &Experiments) -> Vec<(PathBuf, &'static str)> {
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
