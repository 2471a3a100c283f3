//! Result directories (docs/design.md §6): a new directory per experiment or run, never
//! overwritten without `--force`.

use std::path::{Path, PathBuf};

use super::error::FileError;

/// Creates the result directory `dir`: it must not exist, or be empty, unless `force`.
pub fn create_result_dir(dir: &Path, force: bool) -> Result<(), FileError> {
    if dir.exists() {
        let empty = std::fs::read_dir(dir)
            .map_err(FileError::io(dir, "cannot read the output directory"))?
            .next()
            .is_none();
        if !empty && !force {
            return Err(FileError::invalid(
                dir,
                "the output directory exists and is not empty; pass --force to overwrite",
            ));
        }
    }
    std::fs::create_dir_all(dir).map_err(FileError::io(dir, "cannot create the output directory"))
}

/// `name` with every character but ASCII letters, digits and `-_.=+` replaced by `_`, for a
/// file or directory name.
pub fn path_safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.=+".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// A fresh directory under `results/runs/` named after the scene, the solver (or the
/// command) and the time.
pub fn scratch_dir(scene: &str, solver: &str) -> PathBuf {
    let stamp = humantime::format_rfc3339_seconds(std::time::SystemTime::now())
        .to_string()
        .replace(':', "-");
    let base = format!("{}-{}-{stamp}", path_safe(scene), path_safe(solver));
    // Two runs in the same second get distinct directories.
    (0..)
        .map(|k| match k {
            0 => PathBuf::from("results/runs").join(&base),
            k => PathBuf::from("results/runs").join(format!("{base}-{k}")),
        })
        .find(|p| !p.exists())
        .unwrap_or_default()
}
