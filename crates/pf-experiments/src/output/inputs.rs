//! The input files of a planned experiment (docs/design.md §7.4): copied into
//! `DIR/inputs/` under the path the plan names them by, so that `pfbench work` and `pfbench
//! collect`, run with `DIR/inputs` as their working directory on any node, read exactly the
//! files that were planned, whatever happens to the originals.

use std::path::{Component, Path, PathBuf};

use anyhow::{Context, Result, bail};

/// The folder of an experiment directory that holds its inputs.
pub const INPUTS: &str = "inputs";

/// Copies every file of `files` (paths relative to the working directory, none leaving it)
/// into `dir/inputs/` under the same path; returns them, sorted and without repeats.
pub fn copy_inputs(dir: &Path, files: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut list: Vec<PathBuf> = files.iter().map(|f| normalized(f)).collect::<Result<_>>()?;
    list.sort();
    list.dedup();
    for file in &list {
        let target = dir.join(INPUTS).join(file);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)
                .with_context(|| format!("{}: cannot create", parent.display()))?;
        }
        std::fs::copy(file, &target).with_context(|| {
            format!(
                "cannot copy the input {} to {}",
                file.display(),
                target.display()
            )
        })?;
    }
    Ok(list)
}

/// `file` with `.` and `..` resolved in the text; an error when it is absolute or climbs
/// above the working directory.
fn normalized(file: &Path) -> Result<PathBuf> {
    let mut out = PathBuf::new();
    for part in file.components() {
        match part {
            Component::Normal(p) => out.push(p),
            Component::CurDir => {}
            Component::ParentDir if out.pop() => {}
            _ => bail!(
                "{}: a planned experiment's inputs must be paths below the working directory \
                 (the plan copies them to DIR/inputs/ under the same path and runs from there); \
                 give it as a relative path that stays below it",
                file.display()
            ),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absolute_and_climbing_paths_are_refused_with_the_file_named() {
        for bad in [
            "/etc/scene.json",
            "../scene.json",
            "a/../../b.json",
            "a/../../b/c",
        ] {
            let e = normalized(Path::new(bad)).unwrap_err().to_string();
            assert!(e.starts_with(bad), "{e}");
        }
        assert_eq!(
            normalized(Path::new("./a/./b.json")).unwrap(),
            PathBuf::from("a/b.json")
        );
        assert_eq!(
            normalized(Path::new("scenes/../meshes/m.obj")).unwrap(),
            PathBuf::from("meshes/m.obj")
        );
    }
}
