//! Which report a result directory holds, told by its JSON file's name (docs/design.md §7):
//! the one dispatch `pfbench plot` and `pfbench report` share.

use std::path::Path;

/// A report a result directory may hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReportKind {
    /// `table.json`, written by compare.
    Compare,
    /// `sweep.json`, written by sweep-rho.
    Sweep,
    /// `convergence.json`, written by convergence.
    Convergence,
    /// `stability.json`, written by stability.
    Stability,
    /// `validate.json`, written by validate.
    Validate,
    /// `perf.json`, written by perf.
    Perf,
    /// `tune.json`, written by tune-rho.
    Tune,
}

impl ReportKind {
    /// Every kind, in the order a directory is searched.
    pub const ALL: [ReportKind; 7] = [
        ReportKind::Compare,
        ReportKind::Sweep,
        ReportKind::Convergence,
        ReportKind::Stability,
        ReportKind::Validate,
        ReportKind::Perf,
        ReportKind::Tune,
    ];

    /// The report's JSON file.
    pub fn json_file(self) -> &'static str {
        match self {
            ReportKind::Compare => "table.json",
            ReportKind::Sweep => "sweep.json",
            ReportKind::Convergence => "convergence.json",
            ReportKind::Stability => "stability.json",
            ReportKind::Validate => "validate.json",
            ReportKind::Perf => "perf.json",
            ReportKind::Tune => "tune.json",
        }
    }

    /// The experiment (command) that writes it.
    pub fn experiment(self) -> &'static str {
        match self {
            ReportKind::Compare => "compare",
            ReportKind::Sweep => "sweep-rho",
            ReportKind::Convergence => "convergence",
            ReportKind::Stability => "stability",
            ReportKind::Validate => "validate",
            ReportKind::Perf => "perf",
            ReportKind::Tune => "tune-rho",
        }
    }

    /// The Markdown file the experiment writes beside its JSON, if any.
    pub fn markdown_file(self) -> Option<&'static str> {
        match self {
            ReportKind::Compare => Some("table.md"),
            ReportKind::Stability => Some("stability.md"),
            ReportKind::Validate => Some("validate.md"),
            ReportKind::Perf => Some("perf.md"),
            _ => None,
        }
    }

    /// The report `dir` holds, if any (the first of [`ReportKind::ALL`] whose file is there).
    pub fn of(dir: &Path) -> Option<ReportKind> {
        Self::ALL
            .into_iter()
            .find(|k| dir.join(k.json_file()).is_file())
    }

    /// The report files, named for an error message.
    pub fn file_list() -> String {
        let names: Vec<&str> = Self::ALL.iter().map(|k| k.json_file()).collect();
        names.join(", ")
    }
}
