//! The runner: cases run alone in order, a failed case is recorded and the next one runs,
//! a case that needs a failed one fails with that reason, results land atomically in
//! cases/<id>/, and a complete case is never redone unless its description or the build
//! that made it changed.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pf_experiments::{Runner, case_dir};
use pf_schema::RunStatus;
use pf_schema::read;
use pf_schema::{Case, Plan, SceneSource};
use pf_solvers::Registry;

fn scene() -> SceneSource {
    SceneSource::File(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench-scenes/hydrostatic_column.json"),
    )
}

fn case(id: &str, source: SceneSource, steps: usize) -> Case {
    Case::simulate(id.into(), id.into(), source, "diagonal", steps, 1)
}

fn plan(steps: usize) -> Plan {
    let missing = SceneSource::File(PathBuf::from("/nonexistent/scene.json"));
    Plan::new(
        "test",
        vec![
            case("ok", scene(), steps),
            case("missing-scene", missing, 2),
            case("needs-failed", scene(), 2).with_needs(vec!["missing-scene".into()]),
            case("after", scene(), 2),
        ],
    )
}

fn runner(dir: &Path) -> Runner {
    Runner::new(dir, true, None, Arc::new(Registry::builtin()))
}

fn summary_bytes(dir: &Path, id: &str) -> Vec<u8> {
    std::fs::read(case_dir(dir, id).join("summary.json")).unwrap()
}

#[test]
fn failed_cases_are_recorded_and_the_next_ones_run() {
    let dir = tempfile::tempdir().unwrap();
    // A partial directory left by a killed run is replaced, never read.
    std::fs::create_dir_all(dir.path().join("cases/ok.partial")).unwrap();
    std::fs::write(dir.path().join("cases/ok.partial/steps.csv"), "junk").unwrap();
    let results = runner(dir.path()).run(&plan(3)).unwrap();
    let status = |id: &str| results.get(id).unwrap().status;
    assert_eq!(status("ok"), RunStatus::Completed);
    assert_eq!(status("missing-scene"), RunStatus::Failed);
    let why = results
        .get("missing-scene")
        .unwrap()
        .message
        .clone()
        .unwrap();
    assert!(why.contains("/nonexistent/scene.json"), "{why}");
    assert_eq!(status("needs-failed"), RunStatus::Failed);
    let why = results
        .get("needs-failed")
        .unwrap()
        .message
        .clone()
        .unwrap();
    assert!(why.contains("needs case missing-scene"), "{why}");
    assert_eq!(status("after"), RunStatus::Completed);
    assert_eq!(results.get("ok").unwrap().figures.steps, 3);
    let rows = std::fs::read_to_string(case_dir(dir.path(), "ok").join("steps.csv")).unwrap();
    assert_eq!(rows.lines().count(), 4, "a header and three steps");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path().join("cases"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let written: Plan = read(&dir.path().join("plan.json")).unwrap();
    assert_eq!(written, plan(3));
}

#[test]
fn complete_cases_are_skipped_and_changed_ones_rerun() {
    let dir = tempfile::tempdir().unwrap();
    runner(dir.path()).run(&plan(3)).unwrap();
    let before = summary_bytes(dir.path(), "after");
    let ok_before = summary_bytes(dir.path(), "ok");
    // The same plan again: nothing is redone (the summaries, with their timings and dates,
    // are the same bytes).
    runner(dir.path()).run(&plan(3)).unwrap();
    assert_eq!(summary_bytes(dir.path(), "after"), before);
    assert_eq!(summary_bytes(dir.path(), "ok"), ok_before);
    // A changed description reruns that case only.
    let results = runner(dir.path()).run(&plan(4)).unwrap();
    assert_eq!(results.get("ok").unwrap().figures.steps, 4);
    assert_eq!(summary_bytes(dir.path(), "after"), before);
}

#[test]
fn a_case_made_by_another_build_is_rerun() {
    let dir = tempfile::tempdir().unwrap();
    runner(dir.path()).run(&plan(3)).unwrap();
    let after = summary_bytes(dir.path(), "after");
    // The summary of "ok" as another commit (or compiler, or flags) would have written it.
    let path = case_dir(dir.path(), "ok").join("summary.json");
    let mut summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    summary["metadata"]["commit"] = "0123456789abcdef0123456789abcdef01234567".into();
    std::fs::write(&path, serde_json::to_vec_pretty(&summary).unwrap()).unwrap();
    let results = runner(dir.path()).run(&plan(3)).unwrap();
    let rerun: serde_json::Value =
        serde_json::from_slice(&summary_bytes(dir.path(), "ok")).unwrap();
    assert_eq!(
        rerun["metadata"]["commit"],
        pf_schema::Metadata::collect(1).commit
    );
    assert_eq!(results.get("ok").unwrap().status, RunStatus::Completed);
    // Only that case: the others are this build's.
    assert_eq!(summary_bytes(dir.path(), "after"), after);
    // A rustflags change is another build too.
    let mut summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    summary["metadata"]["rustflags"] = "-C target-cpu=native".into();
    std::fs::write(&path, serde_json::to_vec_pretty(&summary).unwrap()).unwrap();
    runner(dir.path()).run(&plan(3)).unwrap();
    let rerun: serde_json::Value =
        serde_json::from_slice(&summary_bytes(dir.path(), "ok")).unwrap();
    assert_eq!(
        rerun["metadata"]["rustflags"],
        pf_schema::Metadata::collect(1).rustflags
    );
}

#[test]
fn a_plan_with_a_duplicate_id_or_an_unknown_need_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let twice = Plan::new("test", vec![case("a", scene(), 1), case("a", scene(), 1)]);
    let e = runner(dir.path()).run(&twice).err().unwrap();
    assert!(e.to_string().contains("case a twice"), "{e}");
    let unknown = Plan::new(
        "test",
        vec![case("b", scene(), 1).with_needs(vec!["z".into()])],
    );
    let e = runner(dir.path()).run(&unknown).err().unwrap();
    assert!(e.to_string().contains("needs z"), "{e}");
}
