//! An experiment defined outside pf-experiments, added to the list with one line, goes the
//! whole way every built-in one goes: plan (plan.json, inputs), work (its cases run), collect
//! (its report from the planned options), report (its page), plot and diff (its rows).

use std::path::Path;
use std::sync::Arc;

use pf_experiments::ExperimentError;
use pf_experiments::OutputOptions;
use pf_experiments::Results;
use pf_experiments::{Conducted, Context, Env, Experiment, Experiments, Mode, Planned, commands};
use pf_experiments::{Keyed, Sides, match_rows};
use pf_experiments::{Selection, load_plan, work};
use pf_schema::Metadata;
use pf_schema::{Case, Plan, SceneSource};
use pf_schema::{DiffReport, DiffSide};
use pf_solvers::Registry;
use serde::{Deserialize, Serialize};

/// Steps of the built-in scene with each of a few solvers; reports outer iterations.
struct Toy;

#[derive(Serialize, Deserialize)]
struct ToyOptions {
    solvers: Vec<String>,
    steps: usize,
    output: OutputOptions,
}

#[derive(Serialize, Deserialize)]
struct ToyReport {
    metadata: Metadata,
    rows: Vec<(String, f64, f64)>,
}

impl Experiment for Toy {
    type Options = ToyOptions;
    type Report = ToyReport;

    fn name(&self) -> &'static str {
        "toy"
    }

    fn report_file(&self) -> &'static str {
        "toy.json"
    }

    fn markdown_file(&self) -> Option<&'static str> {
        Some("toy.md")
    }

    fn output<'a>(&self, options: &'a mut ToyOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, o: &ToyOptions, _: &Registry) -> Result<String, ExperimentError> {
        if o.solvers.is_empty() {
            // An experiment's own check fails as an ExperimentError too.
            return Err(ExperimentError::Invalid(
                "toy: give at least one solver".into(),
            ));
        }
        Ok("builtin".into())
    }

    fn plan(&self, o: &ToyOptions, context: &Context) -> Result<Planned, ExperimentError> {
        let case = |spec: &String| {
            let (id, label) = (format!("toy-{spec}"), format!("toy {spec}"));
            Case::simulate(
                id,
                label,
                SceneSource::Builtin,
                spec,
                o.steps,
                context.threads,
            )
        };
        Ok(Plan::new("toy", o.solvers.iter().map(case).collect()).into())
    }

    fn collect(
        &self,
        o: &ToyOptions,
        context: &Context,
        results: &Results,
    ) -> Result<ToyReport, ExperimentError> {
        let row = |spec: &String| {
            let s = results.get(&format!("toy-{spec}")).unwrap();
            let f = &s.figures;
            (
                spec.clone(),
                f.mean_ms_per_step,
                f.outer_iterations_per_step,
            )
        };
        Ok(ToyReport {
            metadata: context.metadata.clone(),
            rows: o.solvers.iter().map(row).collect(),
        })
    }

    fn metadata<'a>(&self, report: &'a ToyReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &ToyReport) -> String {
        let mut text = String::from("| solver | outer it./step |\n|---|---:|\n");
        for (solver, _, outer) in &report.rows {
            text.push_str(&format!("| {solver} | {outer:.2} |\n"));
        }
        text
    }

    fn diff(&self, old: &ToyReport, new: &ToyReport) -> Option<DiffReport> {
        let side = |r: &ToyReport| Sides {
            rows: r.rows.iter().map(keyed).collect(),
            metadata: r.metadata.clone(),
        };
        Some(match_rows("steps", side(old), side(new)))
    }
}

fn keyed((solver, ms, outer): &(String, f64, f64)) -> Keyed {
    Keyed {
        scene: "builtin".into(),
        solver: solver.clone(),
        setting: "all".into(),
        side: DiffSide {
            ms_per_step: *ms,
            ms_low: *ms,
            ms_high: *ms,
            trials: 1,
            outer_iterations_per_step: *outer,
            steps_at_max_iterations: 0,
            density_error_mean: f64::NAN,
            artifacts: Vec::new(),
        },
    }
}

fn options(out: &Path) -> serde_json::Value {
    serde_json::json!({
        "solvers": ["diagonal", "jacobi-1"],
        "steps": 3,
        "output": { "threads": 1, "out": out, "force": false, "resume": false, "quiet": true }
    })
}

#[test]
fn an_experiment_from_outside_plans_works_collects_reports_and_diffs() {
    let experiments = Experiments::builtin().with(Toy);
    let registry = Arc::new(Registry::builtin());
    let env = Env {
        registry: registry.clone(),
        child_exe: None,
    };
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("toy");
    let toy = experiments.find("toy").unwrap();
    let mode = Mode::Plan {
        invocation: vec!["toy".into()],
    };
    let planned = toy.conduct(options(&dir), mode, &env).unwrap();
    assert!(matches!(planned, Conducted::Planned { cases: 2, .. }));
    assert!(dir.join("inputs").is_dir(), "a plan has its inputs folder");
    assert!(!dir.join("toy.json").exists(), "planning runs nothing");
    // The collector refuses a plan whose cases have not run.
    let early = commands::collect(&experiments, &dir, false, &env);
    assert!(format!("{:#}", early.err().unwrap()).contains("not complete"));
    let plan = load_plan(&dir).unwrap();
    let done = work(&dir, &plan, &Selection::default(), true, (registry, None)).unwrap();
    assert_eq!(done.results.done.len(), 2);
    let collected = commands::collect(&experiments, &dir, false, &env).unwrap();
    let Conducted::Reported { printed, .. } = collected else {
        panic!("collect planned instead of reporting");
    };
    assert!(printed.contains("| jacobi-1 |"), "{printed}");
    let md = std::fs::read_to_string(dir.join("toy.md")).unwrap();
    assert_eq!(md, printed);
    let pages = commands::report(&experiments, &dir).unwrap();
    let html = std::fs::read_to_string(&pages[0]).unwrap();
    assert!(
        html.contains("toy: ") && html.contains("jacobi-1"),
        "{html}"
    );
    assert!(commands::plot(&experiments, &dir).unwrap().is_empty());
    let diff = commands::diff(&experiments, &dir, &dir.join("toy.json")).unwrap();
    assert_eq!(diff.rows.len(), 2);
    assert!(diff.only_old.is_empty() && diff.only_new.is_empty());
    assert!((diff.rows[0].ratio - 1.0).abs() < 1e-12);
    // The built-in list does not know it.
    assert!(Experiments::builtin().find("toy").is_err());
    assert!(commands::report(&Experiments::builtin(), &dir).is_err());
    // Its own check fails with its own message.
    let mut none = options(&tmp.path().join("none"));
    none["solvers"] = serde_json::json!([]);
    let refused = toy.conduct(none, Mode::Run, &env).err().unwrap();
    assert_eq!(refused.to_string(), "toy: give at least one solver");
}
