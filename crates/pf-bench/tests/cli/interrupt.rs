//! A run under way: Ctrl-C ends it with a summary, a pause file holds it.

use std::path::Path;
use std::process::{Command, Output};

use crate::common::{json, stderr};

#[test]
fn ctrl_c_ends_a_run_with_an_interrupted_summary_of_the_steps_done() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let child = Command::new(env!("CARGO_BIN_EXE_pfbench"))
        .args(["run", "--steps", "100000", "--quiet", "--out"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let csv = out.join("steps.csv");
    wait_for_lines_beyond(&csv, 3, "the run did not start");
    let o = interrupt(child);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["status"], "interrupted");
    let rows = csv::Reader::from_path(&csv).unwrap().records().count();
    assert_eq!(summary["figures"]["steps"].as_u64().unwrap() as usize, rows);
    assert!((3..100000).contains(&rows));
}

/// Sends Ctrl-C (SIGINT) to `child` and waits for it.
fn interrupt(child: std::process::Child) -> Output {
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    child.wait_with_output().unwrap()
}

fn csv_lines(csv: &Path) -> usize {
    std::fs::read_to_string(csv).map_or(0, |t| t.lines().count())
}

/// Waits until `csv` has more than `lines` lines.
fn wait_for_lines_beyond(csv: &Path, lines: usize, what: &str) {
    let started = std::time::Instant::now();
    while csv_lines(csv) <= lines {
        assert!(started.elapsed().as_secs() < 120, "{what}");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

#[test]
fn a_pause_file_holds_the_run_between_steps_until_it_is_removed() {
    let dir = tempfile::tempdir().unwrap();
    let (out, pause) = (dir.path().join("run"), dir.path().join("pause"));
    let child = Command::new(env!("CARGO_BIN_EXE_pfbench"))
        .args(["run", "--steps", "100000", "--quiet", "--out"])
        .arg(&out)
        .env("PFBENCH_PAUSE_FILE", &pause)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let csv = out.join("steps.csv");
    wait_for_lines_beyond(&csv, 3, "the run did not start");
    std::fs::write(&pause, "").unwrap();
    // The step under way when the file appeared may still finish; none after it.
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let held = csv_lines(&csv);
    std::thread::sleep(std::time::Duration::from_millis(2000));
    assert_eq!(csv_lines(&csv), held, "a step ran while paused");
    std::fs::remove_file(&pause).unwrap();
    wait_for_lines_beyond(&csv, held, "the run did not go on after the pause");
    let o = interrupt(child);
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
}
