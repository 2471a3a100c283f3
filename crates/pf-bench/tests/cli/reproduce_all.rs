//! `scripts/reproduce-all.sh` resumes: with a stand-in binary that logs its arguments (and
//! fails on request), a part that ends is marked for that binary and skipped the next time,
//! a part that fails is not, and an unknown stage runs nothing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/reproduce-all.sh")
}

/// A stand-in for pfbench in `dir`: appends its arguments to `dir/log`, and fails when its
/// first argument is the content of `dir/fail`.
fn stand_in(dir: &Path) -> PathBuf {
    let bin = dir.join("pfbench");
    let body = format!(
        "#!/bin/sh\necho \"$*\" >> {log}\n[ -e {fail} ] && [ \"$1\" = \"$(cat {fail})\" ] && exit 1\nexit 0\n",
        log = dir.join("log").display(),
        fail = dir.join("fail").display()
    );
    std::fs::write(&bin, body).unwrap();
    Command::new("chmod").arg("+x").arg(&bin).status().unwrap();
    bin
}

fn reproduce(dir: &Path, bin: &Path, stages: &str) -> Output {
    Command::new("bash")
        .arg(script())
        .env("BIN", bin)
        .env("STAGES", stages)
        .env("REPRODUCE_STATE", dir.join("state"))
        .output()
        .unwrap()
}

/// The log's lines since the last call, and the log emptied.
fn calls(dir: &Path) -> Vec<String> {
    let log = dir.join("log");
    let text = std::fs::read_to_string(&log).unwrap_or_default();
    std::fs::remove_file(&log).ok();
    text.lines()
        .map(|l| l.split(' ').next().unwrap().to_string())
        .collect()
}

#[test]
fn reproduce_all_skips_the_parts_this_binary_finished() {
    let dir = tempfile::tempdir().unwrap();
    let bin = stand_in(dir.path());
    // compare fails: bounds (two stability runs) is marked, compare_small is not, and the
    // script stops before the pages.
    std::fs::write(dir.path().join("fail"), "compare").unwrap();
    let out = reproduce(dir.path(), &bin, "bounds compare_small");
    assert!(!out.status.success());
    assert_eq!(calls(dir.path()), ["stability", "stability", "compare"]);
    // Again, compare now working: only compare_small runs, then the pages.
    std::fs::remove_file(dir.path().join("fail")).unwrap();
    let out = reproduce(dir.path(), &bin, "bounds compare_small");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(calls(dir.path()), ["compare", "report"]);
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("bounds done by this binary"), "{said}");
    // Everything is marked: only the pages.
    reproduce(dir.path(), &bin, "bounds compare_small");
    assert_eq!(calls(dir.path()), ["report"]);
    // An unknown stage runs nothing.
    let out = reproduce(dir.path(), &bin, "bounds nope");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown stage 'nope'"));
    assert!(calls(dir.path()).is_empty());
}
