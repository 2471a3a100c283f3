//! The input files of a planned experiment (docs/design.md §7.4): copied into
//! `DIR/inputs/` under the path the plan names them by, so that `pfbench work` and `pfbench
//! collect`, run with `DIR/inputs` as their working directory on any node, read exactly the
//! files that were planned, whatever happens to the originals.

use std::path::{Component, Path, PathBuf};

use super::error::FileError;

type Result<T> = std::result::Result<T, FileError>;

/// The folder of an experiment directory that holds its inputs.
pub const INPUTS: &str = "inputs";

/// Creates `dir/inputs/` (even for no files: a planned experiment's cases run from it, those
/// of the built-in scenes too) and copies every file of `files` (paths relative to the working
/// directory, none leaving it) into it under the same path (with `.` and `..` resolved, and
/// the folders the path names before a `..` created, so that the path as given finds the
/// copy); returns the resolved paths, sorted and without repeats.
pub fn copy_inputs(dir: &Path, files: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut pairs: Vec<(PathBuf, &PathBuf)> = files
        .iter()
        .map(|f| Ok((normalized(f)?, f)))
        .collect::<Result<_>>()?;
    let inputs = dir.join(INPUTS);
    std::fs::create_dir_all(&inputs).map_err(FileError::io(&inputs, "cannot create"))?;
    pairs.sort();
    pairs.dedup();
    let (list, given): (Vec<PathBuf>, Vec<&PathBuf>) = pairs.into_iter().unzip();
    for (file, given) in list.iter().zip(&given) {
        let target = dir.join(INPUTS).join(file);
        // The folders of the path as the plan names it (`a/../b.json` needs `inputs/a`).
        for path in [target.clone(), dir.join(INPUTS).join(given)] {
            let folder = path.parent().unwrap_or(dir);
            std::fs::create_dir_all(folder).map_err(FileError::io(folder, "cannot create"))?;
        }
        if same_file(file, &target) {
            continue;
        }
        std::fs::copy(file, &target).map_err(|source| FileError::Copy {
            from: file.clone(),
            to: target.clone(),
            source,
        })?;
    }
    let mut list = list;
    list.dedup();
    Ok(list)
}

/// Whether `a` and `b` are one file (planning from inside `DIR/inputs`: a copy onto
/// itself would empty it).
fn same_file(a: &Path, b: &Path) -> bool {
    matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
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
            _ => {
                return Err(FileError::invalid(
                    file,
                    "a planned experiment's inputs must be paths below the working directory \
                     (the plan copies them to DIR/inputs/ under the same path and runs from \
                     there); give it as a relative path that stays below it",
                ));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A path through `..` finds its copy from `inputs/` as given; a file copied onto itself
    /// keeps its content.
    #[test]
    fn copies_are_found_by_the_path_as_given() {
        let tmp = tempfile::tempdir().unwrap();
        let cwd = std::env::current_dir().unwrap();
        let source = cwd.join("Cargo.toml");
        let given = PathBuf::from("src/../Cargo.toml");
        let dir = tmp.path().join("exp");
        let copied = copy_inputs(&dir, &[given.clone(), PathBuf::from("Cargo.toml")]).unwrap();
        assert_eq!(copied, vec![PathBuf::from("Cargo.toml")]);
        let found = std::fs::read(dir.join(INPUTS).join(&given)).unwrap();
        assert_eq!(found, std::fs::read(&source).unwrap());
        assert!(same_file(
            &dir.join(INPUTS).join("Cargo.toml"),
            &dir.join(INPUTS).join(&given)
        ));
    }

    /// With no input files (a built-in scene) the folder is there all the same.
    #[test]
    fn no_inputs_still_make_the_inputs_folder() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("exp");
        assert!(copy_inputs(&dir, &[]).unwrap().is_empty());
        assert!(dir.join(INPUTS).is_dir());
    }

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
