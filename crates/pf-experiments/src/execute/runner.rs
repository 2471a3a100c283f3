//! The one runner of every experiment (docs/design.md §7): it writes the plan to
//! `plan.json`, then runs its cases in order, each into `cases/<id>.partial/` renamed to
//! `cases/<id>/` once its `summary.json` is written, so that a killed or repeated run never
//! leaves half a result and a complete case is never redone. A case that fails is recorded
//! and the next one runs; Ctrl-C stops after the current step, leaving that case incomplete.
//! The same runner plans without running (`pfbench plan`) and collects without running
//! (`pfbench collect`), so that every experiment splits into plan, work and collect without
//! knowing it (docs/design.md §7.4).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use pf_solvers::Registry;

use super::case::SUMMARY;
use super::case::{Env, execute, failed_summary};
use super::interrupt::interrupted;
use super::observer::NoObserver;
use crate::error::{Context as _, ExperimentError, Result, bail};
use pf_schema::CaseSummary;
use pf_schema::RunStatus;
use pf_schema::TaskOutput;
use pf_schema::copy_inputs;
use pf_schema::read;
use pf_schema::write_json;
use pf_schema::{Case, Plan, PlanOrigin, SceneSource};

/// The result directory of case `id` in the experiment directory `dir`.
pub fn case_dir(dir: &Path, id: &str) -> PathBuf {
    dir.join("cases").join(id)
}

/// The summary of a complete case whose description is `case`, made by this build, if
/// there is one.
pub(crate) fn complete(dir: &Path, case: &Case) -> Option<CaseSummary> {
    described(dir, case).filter(|s| s.metadata.is_this_build())
}

/// The commit of another build that made case `case` as described, whose result a run
/// with this build replaces.
fn other_build(dir: &Path, case: &Case) -> Option<String> {
    described(dir, case)
        .filter(|s| !s.metadata.is_this_build())
        .map(|s| s.metadata.commit)
}

/// The summary in case `case`'s directory, if it describes `case`.
fn described(dir: &Path, case: &Case) -> Option<CaseSummary> {
    let summary: CaseSummary = read(&case_dir(dir, &case.id).join(SUMMARY)).ok()?;
    (summary.case.as_ref() == Some(case)).then_some(summary)
}

/// The summaries of the cases run so far, in plan order.
#[derive(Default)]
pub struct Results {
    /// `(case, summary)` in the order they ran.
    pub done: Vec<(Case, CaseSummary)>,
    /// Whether Ctrl-C stopped the plan before its end.
    pub interrupted: bool,
}

impl Results {
    /// The summary of case `id`, if it is complete.
    pub fn get(&self, id: &str) -> Option<&CaseSummary> {
        self.done.iter().find(|(c, _)| c.id == id).map(|(_, s)| s)
    }
}

/// What the runner does with the plans it is given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RunMode {
    /// Runs every case not yet complete (the single-machine commands).
    #[default]
    Run,
    /// Runs nothing: every case must be complete (`pfbench collect`).
    Collect,
}

/// How a case the runner took up ended.
enum CaseRun {
    /// Its summary (written, or in memory for an isolated case whose child wrote none).
    Done(Box<CaseSummary>),
    /// Ctrl-C left it incomplete.
    Interrupted,
    /// Another process holds its claim.
    Busy,
}

impl CaseRun {
    /// The summary `finish` gave back.
    fn done(summary: Option<CaseSummary>) -> Self {
        summary.map_or(Self::Interrupted, |s| Self::Done(Box::new(s)))
    }
}

/// Whether case `id` in `dir` completed (its summary exists and says so).
fn completed(dir: &Path, id: &str) -> bool {
    read::<CaseSummary>(&case_dir(dir, id).join(SUMMARY))
        .is_ok_and(|s| s.status == RunStatus::Completed && s.case.is_some_and(|c| c.id == id))
}

/// A process's exclusive claim on a case: an advisory lock on `cases/<id>.lock`, which the
/// system releases when the process ends, however it ends; so two tasks (a resubmitted
/// array beside the first, say) never write one case at once, and a killed task's claim
/// never outlives it.
struct Claim {
    _file: std::fs::File,
    path: PathBuf,
}

impl Drop for Claim {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// The claim on `case`, or none when another process holds it.
fn claim(dir: &Path, case: &Case) -> Result<Option<Claim>> {
    let path = dir.join("cases").join(format!("{}.lock", case.id));
    let file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&path)
        .map_err(ExperimentError::io(&path, "cannot open"))?;
    match file.try_lock() {
        Ok(()) => Ok(Some(Claim { _file: file, path })),
        Err(std::fs::TryLockError::WouldBlock) => Ok(None),
        Err(std::fs::TryLockError::Error(e)) => {
            Err(e).map_err(ExperimentError::io(&path, "cannot lock"))
        }
    }
}

/// Runs plans in one experiment directory.
pub struct Runner {
    dir: PathBuf,
    quiet: bool,
    child_exe: Option<PathBuf>,
    registry: Arc<Registry>,
    pools: BTreeMap<usize, rayon::ThreadPool>,
    planned: Option<Plan>,
    mode: RunMode,
}

impl Runner {
    /// A runner writing into `dir`, resolving solver specs in `registry`; `child_exe` (a
    /// `pfbench` binary) runs isolated cases in processes of their own (`pfbench work DIR
    /// --case ID`, with the built-in registry), else they run here.
    pub fn new(
        dir: &Path,
        quiet: bool,
        child_exe: Option<PathBuf>,
        registry: Arc<Registry>,
    ) -> Self {
        Self {
            dir: dir.to_path_buf(),
            quiet,
            child_exe,
            registry,
            pools: BTreeMap::new(),
            planned: None,
            mode: RunMode::Run,
        }
    }

    /// Whether it only reads complete cases (`pfbench collect`).
    pub fn collecting(&self) -> bool {
        self.mode == RunMode::Collect
    }

    /// The same runner in `mode`.
    pub fn with_mode(self, mode: RunMode) -> Self {
        Self { mode, ..self }
    }

    /// Runs every case of `plan` not yet complete (in collect mode: reads them, every one
    /// complete); `plan.json` lists every case planned in this directory so far (a
    /// sequential search plans round after round).
    pub fn run(&mut self, plan: &Plan) -> Result<Results> {
        match self.mode {
            RunMode::Run => {
                self.record_plan(plan, None)?;
                self.run_cases(&plan.cases)
            }
            RunMode::Collect => self.collected(plan),
        }
    }

    /// Writes `plan` to `plan.json` with `origin`, and copies its inputs (its cases' scene
    /// and state files, the scene files' OBJ meshes and `inputs`) into `DIR/inputs/`; runs nothing (`pfbench plan`).
    pub fn write_plan(
        &mut self,
        plan: &Plan,
        inputs: &[PathBuf],
        origin: PlanOrigin,
    ) -> Result<()> {
        let mut files = inputs.to_vec();
        for case in &plan.cases {
            match &case.scene {
                SceneSource::File(path) => {
                    let scene = pf_scenes::load(path)?;
                    files.push(path.clone());
                    files.extend(pf_scenes::world::mesh_files(&scene));
                }
                SceneSource::State(path) => files.push(path.clone()),
                SceneSource::Builtin => {}
            }
        }
        let inputs = copy_inputs(&self.dir, &files)?;
        self.record_plan(plan, Some(PlanOrigin { inputs, ..origin }))
    }

    /// The summaries of `plan`'s cases, every one of which must be complete.
    fn collected(&self, plan: &Plan) -> Result<Results> {
        let mut results = Results::default();
        let mut missing = Vec::new();
        for case in &plan.cases {
            match complete(&self.dir, case) {
                Some(summary) => results.done.push((case.clone(), summary)),
                None => missing.push(case.id.as_str()),
            }
        }
        if !missing.is_empty() {
            bail!(
                "{}: {} of {} cases are not complete ({}); run them with `pfbench work {} \
                 --missing` (or `scripts/slurm/submit.sh {} --missing`), then collect again",
                self.dir.display(),
                missing.len(),
                plan.cases.len(),
                abbreviated(&missing),
                self.dir.display(),
                self.dir.display()
            );
        }
        Ok(results)
    }

    /// Runs every case of `cases` not yet complete, in order (their needs among them or
    /// complete).
    pub fn run_cases(&mut self, cases: &[Case]) -> Result<Results> {
        let mut results = Results::default();
        let total = cases.len();
        for (k, case) in cases.iter().enumerate() {
            if interrupted() {
                results.interrupted = true;
                break;
            }
            let summary = match complete(&self.dir, case) {
                Some(s) => s,
                None => match self.run_case_of(k, total, case)? {
                    CaseRun::Done(s) => *s,
                    CaseRun::Interrupted => {
                        results.interrupted = true;
                        break;
                    }
                    CaseRun::Busy => {
                        eprintln!(
                            "[{}/{total}] {}: another process is running it; left to it",
                            k + 1,
                            case.label
                        );
                        continue;
                    }
                },
            };
            if !self.quiet {
                eprintln!("[{}/{total}] {}: {}", k + 1, case.label, describe(&summary));
            }
            results.done.push((case.clone(), summary));
        }
        Ok(results)
    }

    /// Adds `plan`'s cases to `plan.json`, refusing duplicate ids and unknown needs.
    fn record_plan(&mut self, plan: &Plan, origin: Option<PlanOrigin>) -> Result<()> {
        let mut all = self
            .planned
            .take()
            .unwrap_or_else(|| Plan::new(&plan.experiment, Vec::new()));
        all.origin = origin.or(all.origin);
        for case in &plan.cases {
            if all.case(&case.id).is_some() {
                bail!("the plan has case {} twice", case.id);
            }
            if let Some(need) = case.needs.iter().find(|n| all.case(n).is_none()) {
                bail!(
                    "case {} needs {need}, which is not planned before it",
                    case.id
                );
            }
            all.cases.push(case.clone());
        }
        std::fs::create_dir_all(self.dir.join("cases"))
            .map_err(ExperimentError::io(&self.dir, "cannot create"))?;
        write_json(&self.dir.join("plan.json"), &all)?;
        self.planned = Some(all);
        Ok(())
    }

    /// Runs `case` alone in this process, which is its own (`pfbench work DIR --case ID`: the
    /// child side of an isolated case, and a way to run one case by hand); its needs must be
    /// complete, and no other process may be running it.
    pub fn run_alone(&mut self, case: &Case) -> Result<Option<CaseSummary>> {
        if let Some(need) = case.needs.iter().find(|n| !completed(&self.dir, n)) {
            bail!("case {}: needs case {need}, which is not complete", case.id);
        }
        let Some(_claim) = claim(&self.dir, case)? else {
            bail!("case {}: another process is running it", case.id);
        };
        if let Some(summary) = complete(&self.dir, case) {
            return Ok(Some(summary));
        }
        let summary = self.run_here(case, true);
        if summary.status == RunStatus::Interrupted {
            bail!("case {}: interrupted; nothing written", case.id);
        }
        self.finish(case, summary)
    }

    /// Runs case `k` of `total` (or leaves it to the process that holds its claim), saying
    /// so when it replaces a result of another build.
    fn run_case_of(&mut self, k: usize, total: usize, case: &Case) -> Result<CaseRun> {
        if let Some(commit) = other_build(&self.dir, case).filter(|_| !self.quiet) {
            eprintln!(
                "[{}/{total}] {}: made by another build (commit {commit}); run again with this one",
                k + 1,
                case.label
            );
        }
        self.run_case(case)
    }

    /// Runs one case (or leaves it to the process that holds its claim).
    fn run_case(&mut self, case: &Case) -> Result<CaseRun> {
        if let Some(need) = case.needs.iter().find(|n| !completed(&self.dir, n)) {
            let why = format!("needs case {need}, which did not complete");
            return Ok(CaseRun::done(
                self.finish(case, failed_summary(case, why, case.threads))?,
            ));
        }
        if case.isolated
            && let Some(exe) = &self.child_exe
        {
            return Ok(CaseRun::Done(Box::new(run_in_child(exe, &self.dir, case))));
        }
        let Some(_claim) = claim(&self.dir, case)? else {
            return Ok(CaseRun::Busy);
        };
        if let Some(summary) = complete(&self.dir, case) {
            return Ok(CaseRun::Done(Box::new(summary)));
        }
        let summary = self.run_here(case, false);
        match summary.status {
            RunStatus::Interrupted => Ok(CaseRun::Interrupted),
            _ => Ok(CaseRun::done(self.finish(case, summary)?)),
        }
    }

    /// Runs `case` in this process into its partial directory; an error is a failed case.
    pub(crate) fn run_here(&mut self, case: &Case, own_process: bool) -> CaseSummary {
        let partial = self.partial_dir(case);
        let mut run = || -> Result<CaseSummary> {
            if partial.exists() {
                std::fs::remove_dir_all(&partial)
                    .map_err(ExperimentError::io(&partial, "cannot remove"))?;
            }
            std::fs::create_dir_all(&partial)
                .map_err(ExperimentError::io(&partial, "cannot create"))?;
            let needs: Vec<PathBuf> = case.needs.iter().map(|n| case_dir(&self.dir, n)).collect();
            let pool = pool(&mut self.pools, case.threads)?;
            let env = Env {
                registry: &self.registry,
                dir: &partial,
                needs: &needs,
                pool,
                quiet: self.quiet,
                plain_progress: false,
                own_process,
            };
            execute(case, &env, &mut NoObserver)
        };
        run().unwrap_or_else(|e| failed_summary(case, e.chain(), case.threads))
    }

    fn partial_dir(&self, case: &Case) -> PathBuf {
        self.dir.join("cases").join(format!("{}.partial", case.id))
    }

    /// Writes `summary` into the case's partial directory and renames it into place.
    pub(crate) fn finish(&self, case: &Case, summary: CaseSummary) -> Result<Option<CaseSummary>> {
        let partial = self.partial_dir(case);
        std::fs::create_dir_all(&partial)
            .map_err(ExperimentError::io(&partial, "cannot create"))?;
        write_json(&partial.join(SUMMARY), &summary)?;
        let done = case_dir(&self.dir, &case.id);
        if done.exists() {
            std::fs::remove_dir_all(&done).map_err(ExperimentError::io(&done, "cannot remove"))?;
        }
        std::fs::rename(&partial, &done)
            .map_err(ExperimentError::io(&done, "cannot rename into place"))?;
        Ok(Some(summary))
    }
}

/// The thread pool of `threads` workers, built once.
fn pool(
    pools: &mut BTreeMap<usize, rayon::ThreadPool>,
    threads: usize,
) -> Result<&rayon::ThreadPool> {
    use std::collections::btree_map::Entry;
    Ok(match pools.entry(threads) {
        Entry::Occupied(e) => e.into_mut(),
        Entry::Vacant(e) => e.insert(
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .context("cannot start the worker threads")?,
        ),
    })
}

/// Runs `case` in a child `pfbench work DIR --case ID` and reads the summary it wrote; a
/// child that wrote none is a failed case with the last line it printed.
fn run_in_child(exe: &Path, dir: &Path, case: &Case) -> CaseSummary {
    let output = std::process::Command::new(exe)
        .arg("work")
        .arg(dir)
        // The child is this binary, whose build the parent has already checked.
        .args(["--case", &case.id, "--quiet", "--any-build"])
        .output();
    match (output, complete(dir, case)) {
        (_, Some(summary)) => summary,
        (Ok(out), None) => {
            let stderr = String::from_utf8_lossy(&out.stderr);
            let last = stderr
                .trim()
                .lines()
                .last()
                .unwrap_or("the child run failed");
            failed_summary(case, last.to_string(), case.threads)
        }
        (Err(e), None) => failed_summary(
            case,
            format!("cannot start {}: {e}", exe.display()),
            case.threads,
        ),
    }
}

/// One line on how a case ended: its steps' figures, or what its task's one step found.
fn describe(s: &CaseSummary) -> String {
    let f = &s.figures;
    let status = s.status.name();
    let mut line = match &s.output {
        TaskOutput::Certified {
            iterations,
            residual_d,
            certified,
            ..
        } => format!(
            "{status}, residual {residual_d:.2e} d after {iterations} iterations ({})",
            if *certified {
                "certified"
            } else {
                "not certified"
            }
        ),
        TaskOutput::Precision { points, .. } => match points.last() {
            Some(p) => format!(
                "{status}, {} iterations, density error {:.2e}{}",
                p.iteration,
                p.density_mean,
                p.distance_rms_d
                    .map_or(String::new(), |d| format!(", {d:.2e} d from X*"))
            ),
            None => format!("{status}, no iteration"),
        },
        _ => format!(
            "{status}, {:.2} ms/step, {:.2} outer it./step, density error {:.3}%",
            f.mean_ms_per_step,
            f.outer_iterations_per_step,
            100.0 * f.density_error_mean
        ),
    };
    if let Some(m) = &s.message {
        line.push_str(&format!(" ({m})"));
    }
    line
}

/// The first few of `ids`, joined, with how many more there are.
pub(crate) fn abbreviated(ids: &[&str]) -> String {
    match ids.len() {
        0..=5 => ids.join(", "),
        n => format!("{} and {} more", ids[..5].join(", "), n - 5),
    }
}
