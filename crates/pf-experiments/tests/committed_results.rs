//! Every committed result directory under results/ redraws with `pfbench plot`'s code from
//! its JSON alone, whatever schema version wrote it: each is copied (its JSON only) into a
//! temporary directory and its charts drawn there.

use std::path::{Path, PathBuf};

use pf_experiments::Experiments;
use pf_experiments::commands::plot;

mod common;
use common::results_dirs;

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

/// The repository's root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every committed result directory (outside `archive/`) has a findings page, its
/// `README.md`, and results/README.md links it.
#[test]
fn every_result_directory_has_a_findings_page_the_index_links() {
    let experiments = Experiments::builtin();
    let index = std::fs::read_to_string(root().join("results/README.md")).unwrap();
    let results = root().join("results");
    let mut missing = Vec::new();
    for (dir, _) in results_dirs(&experiments) {
        let rel = dir
            .strip_prefix(&results)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        if rel.starts_with("archive") {
            continue;
        }
        let page = format!("{rel}/README.md");
        if !dir.join("README.md").is_file() || !index.contains(&format!("({page})")) {
            missing.push(page);
        }
    }
    assert!(
        missing.is_empty(),
        "findings pages missing or not linked: {missing:?}"
    );
}

/// Whether `word` looks like a commit hash: 7 to 12 or 40 lowercase hex digits, with both a
/// digit and a letter.
fn commit_like(word: &str) -> bool {
    let hex = word
        .chars()
        .all(|c| c.is_ascii_digit() || ('a'..='f').contains(&c));
    let mixed =
        word.chars().any(|c| c.is_ascii_digit()) && word.chars().any(|c| c.is_ascii_alphabetic());
    hex && mixed && (matches!(word.len(), 7..=12) || word.len() == 40)
}

/// The Markdown files under `dir`, recursively (outside `archive/` and `cases/`).
fn markdown_files(dir: &Path, found: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if path.is_dir() && name != "archive" && name != "cases" && name != "runs" {
            markdown_files(&path, found);
        } else if name == "README.md"
            || (dir.starts_with(root().join("docs")) && name.ends_with(".md"))
        {
            found.push(path);
        }
    }
}

/// README.md, the guide in docs/ and the findings pages speak of the software: no issue
/// or session numbers, no "this wave", and no commit hash outside the provenance table of
/// results/README.md.
#[test]
fn the_project_text_names_no_issue_session_or_commit() {
    let mut files = vec![root().join("README.md")];
    markdown_files(&root().join("docs"), &mut files);
    markdown_files(&root().join("results"), &mut files);
    let mut found = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let text = match text.split_once("\n## Provenance") {
            Some((before, _)) if file.ends_with("results/README.md") => before.to_string(),
            _ => text,
        };
        let lower = text.to_lowercase();
        for phrase in ["this wave", "issue #"] {
            if lower.contains(phrase) {
                found.push(format!("{}: {phrase}", file.display()));
            }
        }
        let words: Vec<&str> = lower
            .split(|c: char| !c.is_ascii_alphanumeric())
            .filter(|w| !w.is_empty())
            .collect();
        for pair in words.windows(2) {
            if matches!(pair[0], "issue" | "issues" | "session" | "sessions")
                && pair[1].chars().all(|c| c.is_ascii_digit())
            {
                found.push(format!("{}: {} {}", file.display(), pair[0], pair[1]));
            }
        }
        for word in text.split(|c: char| !c.is_ascii_alphanumeric()) {
            if commit_like(word) {
                found.push(format!("{}: {word}", file.display()));
            }
        }
    }
    assert!(found.is_empty(), "{found:#?}");
}

/// The memory budget's estimate (docs/design.md §6) stays within 20% of the peaks the
/// committed perf result measured, scene by scene and thread count by thread count.
#[test]
fn the_memory_estimate_is_within_a_fifth_of_the_measured_peaks() {
    let report: pf_schema::PerfReport = pf_schema::read(&root().join("results/perf/perf.json"))
        .expect("results/perf/perf.json reads");
    assert!(report.rows.len() >= 5, "{}", report.rows.len());
    estimate_within_a_fifth(&report);
}

/// The same for the accelerators' peaks at 88k, whose history (Anderson's m = 1, 5, 16:
/// 96 to 816 bytes per particle) the estimate counts through the solver's own figure.
#[test]
fn the_memory_estimate_with_an_accelerator_is_within_a_fifth_of_its_peak() {
    for run in [
        "jacobi-1",
        "chebyshev",
        "anderson_m1",
        "anderson",
        "anderson_m16",
    ] {
        let file = root().join(format!("results/perf_accelerators/{run}/perf.json"));
        let report: pf_schema::PerfReport = pf_schema::read(&file).expect("the report reads");
        estimate_within_a_fifth(&report);
    }
}

/// Every row's estimate, for the report's solver, within 20% of its measured peak.
fn estimate_within_a_fifth(report: &pf_schema::PerfReport) {
    let solver = pf_solvers::Registry::builtin()
        .build(&report.solver)
        .expect("the report's solver builds");
    for row in &report.rows {
        let estimate = pf_core::memory_budget::estimated_peak_bytes(
            row.fluid_particles,
            row.boundary_particles,
            solver.bytes_per_unknown(),
        ) as f64
            / f64::from(1u32 << 20);
        let peak = row.peak_rss_mib.expect("perf measures the peak");
        let ratio = estimate / peak;
        assert!(
            (0.8..=1.2).contains(&ratio),
            "{} with {} on {} threads: estimate {estimate:.1} MiB, peak {peak:.1} MiB",
            row.scene,
            report.solver,
            row.threads
        );
    }
}
