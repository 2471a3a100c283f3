//! `pfbench bank` and `pfbench precision` on a tiny scene: the bank's states, a step from
//! one of them equal to the original run's, the per-iteration records, and a certified
//! fixed point whose residual the test recomputes with the core alone.

use std::ops::ControlFlow;
use std::path::Path;

use crate::common::{json, pfbench, root, stderr};

/// A dam break of about 300 particles with relaxation `none` (a contracting iteration).
const TINY: &str = r#"{
  "name": "tiny_dam",
  "particle_radius": 0.05,
  "rest_density": 1000,
  "gravity": [0, -9.81, 0],
  "container": { "min": [-1, 0, -0.3], "max": [1, 1.6, 0.3] },
  "fluid_blocks": [ { "min": [-1, 0, -0.3], "max": [-0.2, 0.8, 0.3] } ],
  "time_step": { "fixed": 0.004 },
  "stiffness": 50000,
  "formulation": "selection",
  "projection": { "relaxation": "none" },
  "stop": { "tau": 1e-3, "max_iterations": 100 },
  "steps": 10
}"#;

fn run_ok(args: &[&str]) {
    let o = pfbench(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
}

/// The bank of the tiny scene at 0.02 and 0.1 s, in `dir/bank`.
fn bank(dir: &Path) -> std::path::PathBuf {
    let scene = dir.join("tiny.json");
    std::fs::write(&scene, TINY).unwrap();
    let bank = dir.join("bank");
    let (s, b) = (scene.to_str().unwrap(), bank.to_str().unwrap());
    run_ok(&["bank", s, "--times", "0.02,0.1", "--out", b, "--quiet"]);
    bank
}

/// One step from the bank's 0.1 s state with relaxation `none`, `solvers`, `repeat` trials
/// and K_max 60, into `out`.
fn precision(bank: &Path, out: &Path, solvers: &str, repeat: &str) {
    let (bank, out) = (bank.to_str().unwrap(), out.to_str().unwrap());
    let options = ["--relaxations", "none", "--max-iterations", "60", "--quiet"];
    let mut args = vec!["precision", bank, "--times", "0.1", "--solvers", solvers];
    args.extend(["--repeat", repeat, "--out", out]);
    args.extend(options);
    run_ok(&args);
}

#[test]
fn a_bank_state_resumes_the_original_run_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let bank = bank(dir.path());
    let manifest = json(&bank.join("bank.json"));
    let states = manifest["scenes"][0]["states"].as_array().unwrap().clone();
    assert_eq!(states.len(), 2);
    // The state at 0.02 s is the start of step 6 (h = 4 ms); run 5 steps from the scene and
    // one more, and one step from the state: the same positions to the bit.
    assert_eq!(states[0]["step"], 5);
    let file = bank.join(states[0]["file"].as_str().unwrap());
    let (saved, hash) = pf_schema::read_state(&file).unwrap();
    assert_eq!(hash, states[0]["sha256"].as_str().unwrap());
    let scene = pf_scenes::parse(&saved.scene, "state").unwrap();
    let mut from_state = pf_scenes::world::resume(&scene, saved.state, 0).unwrap();
    let original = pf_scenes::parse(TINY, "tiny").unwrap();
    let mut from_start = pf_scenes::World::build(&original)
        .unwrap()
        .into_stepper()
        .unwrap();
    let mut solver = pf_solvers::from_spec("diagonal").unwrap();
    for _ in 0..5 {
        from_start.step(&mut solver).unwrap();
    }
    for stepper in [&mut from_start, &mut from_state] {
        stepper.step(&mut solver).unwrap();
    }
    assert_eq!(
        from_start.fluid().positions_by_id(),
        from_state.fluid().positions_by_id()
    );
    assert_eq!(from_start.time().to_bits(), from_state.time().to_bits());
}

#[test]
fn precision_records_every_iteration_and_certifies_the_fixed_point() {
    let dir = tempfile::tempdir().unwrap();
    let bank = bank(dir.path());
    let out = dir.path().join("wp");
    precision(&bank, &out, "diagonal,jacobi-1,chebyshev", "2");
    let report = json(&out.join("precision.json"));
    let problem = &report["problems"][0];
    assert_eq!(problem["fixed_point"]["certified"], true, "{problem}");
    let residual = problem["fixed_point"]["residual_d"].as_f64().unwrap();
    assert!(residual <= 1e-9, "{residual}");
    assert_contraction_without_the_exact_solve(&bank, dir.path(), problem);
    let curves = report["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 6, "3 solvers x 2 trials");
    for c in curves {
        let points = c["points"].as_array().unwrap();
        assert!(!points.is_empty() && points.len() <= 60, "{}", c["solver"]);
        let column = |k: &str| -> Vec<f64> {
            points
                .iter()
                .map(|p| p[k].as_f64().or(p["work"][k].as_f64()).unwrap())
                .collect()
        };
        for k in ["wall_ms", "cpu_ms", "units"] {
            let v = column(k);
            assert!(v.windows(2).all(|w| w[1] >= w[0]), "{k} falls: {v:?}");
            assert!(v[0] > 0.0, "{k}");
        }
        // Every iteration to 20, then thinned: the iterations rise, the first 20 one by one.
        let k: Vec<u64> = points
            .iter()
            .map(|p| p["iteration"].as_u64().unwrap())
            .collect();
        assert!(k.windows(2).all(|w| w[1] > w[0]), "{k:?}");
        assert!(
            k.iter()
                .take(20)
                .enumerate()
                .all(|(i, &k)| k == i as u64 + 1),
            "{k:?}"
        );
        for p in points {
            let (rms, max) = (p["distance_rms_d"].as_f64(), p["distance_max_d"].as_f64());
            assert!(rms.unwrap() <= max.unwrap());
        }
    }
    // diagonal and jacobi-1 compute the same iterates in selection: one group.
    let groups = report["groups"].as_array().unwrap();
    let of = |s: &str| {
        groups
            .iter()
            .position(|g| g["solvers"].as_array().unwrap().iter().any(|n| n == s))
    };
    assert_eq!(of("diagonal"), of("jacobi-1"));
    assert_ne!(of("diagonal"), of("chebyshev"));
    recompute_residual(&bank, &out);
    for stem in [
        "performance_profile-selection-cpu",
        "data_profile-selection-work",
    ] {
        assert!(out.join(format!("{stem}.png")).is_file(), "{stem}");
    }
    assert!(out.join("precision.csv").is_file() && out.join("precision.md").is_file());
}

/// The plain map's residual at the certified fixed point, evaluated with the core alone on
/// the step from the bank state: at most the bound (with a margin for the evaluation's own
/// rounding).
fn recompute_residual(bank: &Path, out: &Path) {
    let manifest = json(&bank.join("bank.json"));
    let state = bank.join(manifest["scenes"][0]["states"][1]["file"].as_str().unwrap());
    let (saved, _) = pf_schema::read_state(&state).unwrap();
    let scene = pf_scenes::parse(&saved.scene, "state").unwrap();
    let mut stepper = pf_scenes::world::resume(&scene, saved.state, 0).unwrap();
    let certify = std::fs::read_dir(out.join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("certify-")
        })
        .unwrap();
    let fixed = pf_schema::read_positions(&certify.join("fixed_point.bin")).unwrap();
    let mut exact = pf_solvers::from_spec("diagonal").unwrap();
    let mut solver = pf_solvers::from_spec("diagonal").unwrap();
    let mut residual = f64::NAN;
    stepper
        .step_observed(&mut solver, &mut |o| {
            let mut inertial = Vec::new();
            let mut scratch = pf_core::observe::IterateScratch::default();
            exact
                .backend_mut()
                .prepare(&o.step.context(&mut inertial))
                .unwrap();
            o.step
                .plain_map(exact.backend_mut(), &fixed, &mut scratch)
                .unwrap();
            let largest = scratch
                .image()
                .iter()
                .zip(&fixed)
                .map(|(g, x)| (g - x).norm())
                .fold(0.0, f64::max);
            residual = largest / o.step.spacing();
            ControlFlow::Break(())
        })
        .unwrap();
    assert!(residual <= 1.5e-9, "recomputed residual {residual:e}");
}

/// Without `diagonal` in the run, the contraction comes from `jacobi-1`, whose iterates are
/// the diagonal solve's in `selection`: the same figure.
fn assert_contraction_without_the_exact_solve(bank: &Path, dir: &Path, with: &serde_json::Value) {
    let out = dir.join("wp-without-exact");
    precision(bank, &out, "jacobi-1", "1");
    let report = json(&out.join("precision.json"));
    let (a, b) = (
        with["contraction"].as_f64().unwrap(),
        report["problems"][0]["contraction"].as_f64().unwrap(),
    );
    assert!(a > 0.0 && a < 1.0 && (a - b).abs() <= 1e-6 * a, "{a} {b}");
}

/// The committed 30k bank's first state (0.05 s, 25 steps of the 30k dam break) comes out
/// of this build with the manifest's SHA-256: the committed banks stay reproducible.
#[test]
fn the_committed_30k_banks_first_state_comes_out_bit_for_bit() {
    let root = root();
    let committed = json(&root.join("results/precision/bank_30k/bank.json"));
    let first = &committed["scenes"][0]["states"][0];
    assert_eq!(first["requested_s"].as_f64(), Some(0.05));
    let dir = tempfile::tempdir().unwrap();
    let (scene, out) = (
        root.join("bench-scenes/dam_break_30k.json"),
        dir.path().join("b"),
    );
    let (s, o) = (scene.to_str().unwrap(), out.to_str().unwrap());
    run_ok(&["bank", s, "--times", "0.05", "--out", o, "--quiet"]);
    let written = json(&out.join("bank.json"));
    assert_eq!(
        written["scenes"][0]["states"][0]["sha256"], first["sha256"],
        "the 30k bank's state at 0.05 s differs from the committed one"
    );
}
