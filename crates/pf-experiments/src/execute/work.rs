//! `pfbench work`: runs cases of an experiment directory's `plan.json` (docs/design.md §7.4):
//! one case, one group (`--array`, from `SLURM_ARRAY_TASK_ID`), a shard of the groups, or every
//! case not complete; each case into `cases/<id>.partial/`, renamed into place when complete,
//! so that a killed or repeated task never leaves half a result and never redoes a complete
//! case.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pf_solvers::Registry;

use super::groups::{Group, groups};
use super::runner::{Results, Runner, abbreviated, complete};
use crate::error::{Context as _, ExperimentError, Result, bail};
use pf_schema::INPUTS;
use pf_schema::Metadata;
use pf_schema::read;
use pf_schema::{Case, Plan};

/// Which cases of the plan to run.
#[derive(Clone, Debug, Default)]
pub struct Selection {
    /// This case alone, in this process.
    pub case: Option<String>,
    /// Shard `k` of `n` (1-based): the groups whose index is `k - 1` modulo `n`.
    pub shard: Option<(usize, usize)>,
    /// The group given by `SLURM_ARRAY_TASK_ID`.
    pub array: bool,
}

/// What a `pfbench work` did.
pub struct WorkDone {
    /// Cases selected.
    pub selected: usize,
    /// The cases it was to run that were not complete before it, by id.
    pub missing: Vec<String>,
    /// What ran (the complete cases of the selection included).
    pub results: Results,
}

/// The plan of experiment directory `dir`.
pub fn load_plan(dir: &Path) -> Result<Plan> {
    Ok(read(&dir.join("plan.json"))?)
}

/// Where a plan's cases must run from: `DIR/inputs` for a plan written by `pfbench plan`
/// (its scene paths are relative to it), none for a single-machine plan.
pub fn working_directory(dir: &Path, plan: &Plan) -> Option<PathBuf> {
    plan.origin.as_ref().map(|_| dir.join(INPUTS))
}

/// An error unless this binary is the build that planned `plan` (or `any_build`).
pub fn check_build(plan: &Plan, any_build: bool) -> Result<()> {
    let Some(origin) = &plan.origin else {
        return Ok(());
    };
    let (planned, this) = (&origin.built_by, Metadata::collect(1));
    let same = planned.commit == this.commit
        && planned.profile == this.profile
        && planned.rustflags == this.rustflags;
    if !same && !any_build {
        bail!(
            "plan.json was planned by pfbench {} ({}, flags '{}'), this binary is {} ({}, flags \
             '{}'): the cases of one plan run with one build; use that build, or pass \
             --any-build to run anyway",
            planned.commit,
            planned.profile,
            planned.rustflags,
            this.commit,
            this.profile,
            this.rustflags
        );
    }
    Ok(())
}

/// Parses `K/N` (1 <= K <= N).
pub fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let bad = || format!("'{text}' is not a shard K/N with 1 <= K <= N");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
    if k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// The group index of this SLURM array task.
fn array_index(count: usize) -> Result<usize> {
    let text = std::env::var("SLURM_ARRAY_TASK_ID").map_err(ExperimentError::NoArrayTask)?;
    let index: usize = text
        .trim()
        .parse()
        .map_err(|source| ExperimentError::ArrayIndex {
            text: text.clone(),
            source,
        })?;
    if index >= count {
        bail!(
            "--array: SLURM_ARRAY_TASK_ID {index}, but the plan has {count} groups (0-{})",
            count.saturating_sub(1)
        );
    }
    Ok(index)
}

/// The cases `selection` names, in plan order.
fn selected(plan: &Plan, selection: &Selection) -> Result<Vec<Case>> {
    let all = groups(plan);
    let pick =
        |g: &[Group]| -> Vec<Case> { g.iter().flatten().map(|&k| plan.cases[k].clone()).collect() };
    if let Some(id) = &selection.case {
        let case = plan
            .case(id)
            .with_context(|| format!("no case {id} in plan.json"))?;
        return Ok(vec![case.clone()]);
    }
    if selection.array {
        let k = array_index(all.len())?;
        return Ok(pick(&all[k..=k]));
    }
    if let Some((k, n)) = selection.shard {
        let mine: Vec<Group> = all
            .into_iter()
            .enumerate()
            .filter(|(g, _)| g % n == k - 1)
            .map(|(_, g)| g)
            .collect();
        return Ok(pick(&mine));
    }
    Ok(plan.cases.clone())
}

/// The ids of those of `cases` that are not complete in `dir`.
fn incomplete(dir: &Path, cases: &[Case]) -> Vec<String> {
    cases
        .iter()
        .filter(|c| complete(dir, c).is_none())
        .map(|c| c.id.clone())
        .collect()
}

/// The ids of the cases of `selection` that are not complete in `dir`, in plan order.
pub fn missing(dir: &Path, plan: &Plan, selection: &Selection) -> Result<Vec<String>> {
    Ok(incomplete(dir, &selected(plan, selection)?))
}

/// Runs the cases of `selection` not yet complete in experiment directory `dir` (the working
/// directory already [`working_directory`]), their solvers from `registry`; isolated cases
/// run in a child `child_exe work DIR --case ID`.
pub fn work(
    dir: &Path,
    plan: &Plan,
    selection: &Selection,
    quiet: bool,
    (registry, child_exe): (Arc<Registry>, Option<PathBuf>),
) -> Result<WorkDone> {
    let cases = selected(plan, selection)?;
    let missing = incomplete(dir, &cases);
    let results = match &selection.case {
        Some(_) => {
            let mut runner = Runner::new(dir, quiet, None, registry);
            let case = &cases[0];
            let mut results = Results::default();
            if let Some(summary) = complete(dir, case) {
                results.done.push((case.clone(), summary));
            } else if let Some(summary) = runner.run_alone(case)? {
                results.done.push((case.clone(), summary));
            }
            results
        }
        None => Runner::new(dir, quiet, child_exe, registry).run_cases(&cases)?,
    };
    Ok(WorkDone {
        selected: cases.len(),
        missing,
        results,
    })
}

/// One line per group of `plan` (tab-separated: index, threads, cases complete, cases, ids),
/// after a header: what `scripts/slurm/submit.sh` reads.
pub fn group_table(dir: &Path, plan: &Plan) -> String {
    let mut out = String::from("#group\tthreads\tcomplete\tcases\tids\n");
    for (k, g) in groups(plan).iter().enumerate() {
        let cases: Vec<&Case> = g.iter().map(|&i| &plan.cases[i]).collect();
        let threads = cases.iter().map(|c| c.threads).max().unwrap_or(1);
        let done = cases.iter().filter(|c| complete(dir, c).is_some()).count();
        let ids: Vec<&str> = cases.iter().map(|c| c.id.as_str()).collect();
        out.push_str(&format!(
            "{k}\t{threads}\t{done}\t{}\t{}\n",
            cases.len(),
            abbreviated(&ids)
        ));
    }
    out
}
