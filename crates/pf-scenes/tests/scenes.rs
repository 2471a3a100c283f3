//! The scene files of bench-scenes/, scene errors, and whole-scene physics: the hydrostatic
//! column settles, and dam_break_small is bitwise identical on 1 and 2 threads.

use std::path::{Path, PathBuf};

use pf_core::{
    DiagonalSolve, Formulation, SetupError, SolveError, Solver, StepError, StepRecord, Vec3,
};
use pf_scenes::{SceneError, World, load, parse};

fn bench_scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench-scenes")
}

fn scene_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files.extend(scene_files(&path));
        } else if path.extension().is_some_and(|e| e == "json") {
            files.push(path);
        }
    }
    files
}

fn diagonal() -> Solver {
    Solver::plain("diagonal", Box::new(DiagonalSolve))
}

#[test]
fn every_bench_scene_parses_and_builds() {
    let files = scene_files(&bench_scenes());
    assert!(files.len() >= 3);
    for f in files {
        let scene = load(&f).unwrap_or_else(|e| panic!("{e}"));
        let world = World::build(&scene).unwrap();
        assert!(!world.fluid.is_empty(), "{}", f.display());
    }
}

/// Fluid particle counts of the bench scenes and their targets (the paper's counts, within 2%).
const COUNTS: &[(&str, usize, f64)] = &[
    ("dam_break_small.json", 5_000, 0.0),
    ("dam_break_30k.json", 30_000, 0.0),
    ("dam_break_88k.json", 88_000, 0.0),
    ("double_dam_break_128k.json", 128_000, 0.02),
    ("obstacle_298k.json", 298_000, 0.02),
    ("double_dam_break_small.json", 4_000, 0.25),
    ("obstacle_small.json", 4_000, 0.25),
];

#[test]
fn scene_particle_counts_match_their_targets() {
    for &(file, target, tolerance) in COUNTS {
        let world = World::build(&load(&bench_scenes().join(file)).unwrap()).unwrap();
        let n = world.fluid.len() as f64;
        assert!(
            (n - target as f64).abs() <= tolerance * target as f64,
            "{file}: {n} fluid particles, target {target}"
        );
    }
}

const VALID: &str = r#"{
  "name": "t",
  "particle_radius": 0.025,
  "container": { "min": [0, 0, 0], "max": [1, 1, 1] },
  "fluid_blocks": [ { "min": [0, 0, 0], "max": [0.5, 0.5, 0.5] } ]
}"#;

fn error_of(text: &str) -> SceneError {
    parse(text, "test.json").expect_err("should be refused")
}

#[test]
fn valid_scene_gets_documented_defaults() {
    let scene = parse(VALID, "test.json").unwrap();
    assert_eq!(scene.rest_density, 1000.0);
    assert_eq!(scene.stop.tau, 1e-3);
    let resolved = scene.resolved();
    assert_eq!(resolved.time_step.cfl, Some(0.5));
}

#[test]
fn malformed_json_reports_line_and_column() {
    let text = VALID.replace("\"t\",", "\"t\"");
    match error_of(&text) {
        SceneError::Json {
            line,
            column,
            origin,
            ..
        } => {
            assert_eq!((line, origin.as_str()), (3, "test.json"));
            assert!(column > 0);
        }
        e => panic!("wrong error: {e}"),
    }
}

#[test]
fn unknown_key_is_refused_with_its_place() {
    let text = VALID.replace("\"name\": \"t\",", "\"name\": \"t\", \"stifness\": 5,");
    let e = error_of(&text);
    let msg = e.to_string();
    assert!(
        msg.contains("stifness") && msg.contains("test.json:2:"),
        "{msg}"
    );
    let nested = VALID.replace("\"max\": [1, 1, 1]", "\"max\": [1, 1, 1], \"colour\": 1");
    let msg = error_of(&nested).to_string();
    assert!(msg.contains("colour") && msg.contains("container"), "{msg}");
}

#[test]
fn wrong_type_names_the_field() {
    let text = VALID.replace(
        "\"particle_radius\": 0.025",
        "\"particle_radius\": \"small\"",
    );
    assert_eq!(error_of(&text).field(), Some("particle_radius"));
}

#[test]
fn bad_values_name_their_field() {
    let cases = [
        (
            "\"particle_radius\": 0.025",
            "\"particle_radius\": -0.025",
            "particle_radius",
        ),
        (
            "\"particle_radius\": 0.025",
            "\"particle_radius\": 0",
            "particle_radius",
        ),
        (
            "\"max\": [0.5, 0.5, 0.5]",
            "\"max\": [1.5, 0.5, 0.5]",
            "fluid_blocks[0]",
        ),
        ("\"max\": [1, 1, 1]", "\"max\": [1, 0, 1]", "container.max"),
        (
            "\"max\": [0.5, 0.5, 0.5]",
            "\"max\": [0.05, 0.5, 0.5]",
            "fluid_blocks[0]",
        ),
    ];
    for (from, to, field) in cases {
        let e = error_of(&VALID.replace(from, to));
        assert_eq!(e.field(), Some(field), "{e}");
        assert!(e.to_string().starts_with("test.json: field"), "{e}");
    }
    // Found by the long fuzz run: a radius whose support 4r overflows to infinity.
    let huge = VALID.replace("\"particle_radius\": 0.025", "\"particle_radius\": 1e308");
    assert_eq!(error_of(&huge).field(), Some("particle_radius"));
    let empty = VALID.replace(r#"{ "min": [0, 0, 0], "max": [0.5, 0.5, 0.5] }"#, "");
    assert_eq!(error_of(&empty).field(), Some("fluid_blocks"));
    let both = VALID.replace(
        "\"name\": \"t\",",
        "\"name\": \"t\", \"time_step\": {\"fixed\": 0.002, \"cfl\": 0.4},",
    );
    assert_eq!(error_of(&both).field(), Some("time_step"));
}

#[test]
fn a_damped_relaxation_is_read_and_a_damping_outside_its_range_named() {
    use pf_scenes::format::RelaxationSpec;
    let with = |r: &str| {
        VALID.replace(
            "\"name\": \"t\",",
            &format!("\"name\": \"t\", \"projection\": {{\"relaxation\": {r}}},"),
        )
    };
    let damped = parse(&with(r#"{"damped": 0.5}"#), "test.json").unwrap();
    assert_eq!(damped.projection.relaxation, RelaxationSpec::Damped(0.5));
    assert_eq!(damped.projection.relaxation.name(), "damped:0.5");
    for gamma in ["0", "1.5", "-0.5"] {
        let e = error_of(&with(&format!(r#"{{"damped": {gamma}}}"#)));
        assert_eq!(e.field(), Some("projection.relaxation.damped"), "{e}");
    }
}

#[test]
fn the_stop_measure_defaults_to_the_papers_increment_and_names_a_bad_value() {
    use pf_scenes::format::StopMeasureSpec;
    assert_eq!(
        parse(VALID, "test.json").unwrap().stop.measure,
        StopMeasureSpec::Increment
    );
    let with = |m: &str| {
        VALID.replace(
            "\"name\": \"t\",",
            &format!("\"name\": \"t\", \"stop\": {{\"measure\": \"{m}\"}},"),
        )
    };
    let residual = parse(&with("residual"), "test.json").unwrap();
    assert_eq!(residual.stop.measure, StopMeasureSpec::Residual);
    let msg = error_of(&with("energy")).to_string();
    assert!(
        msg.contains("energy") && msg.contains("test.json:2:"),
        "{msg}"
    );
}

#[test]
fn missing_file_is_a_clear_error() {
    let e = load(Path::new("/nonexistent/scene.json")).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("/nonexistent/scene.json: cannot read"),
        "{e}"
    );
}

fn mean_speed(v: &[Vec3]) -> f64 {
    v.iter().map(|v| v.norm()).sum::<f64>() / v.len() as f64
}

#[test]
fn hydrostatic_column_settles() {
    let scene = load(&bench_scenes().join("hydrostatic_column.json")).unwrap();
    let height = scene.fluid_blocks[0].max[1] - scene.fluid_blocks[0].min[1];
    let mut sim = World::build(&scene).unwrap().into_stepper().unwrap();
    let mut solver = diagonal();
    let mut speed_at_half = None;
    let mut last: Option<StepRecord> = None;
    while sim.time() < 2.0 - 1e-9 {
        let r = sim.step(&mut solver).unwrap();
        assert_eq!(r.escaped, 0, "a particle left the box in step {}", r.step);
        if speed_at_half.is_none() && sim.time() >= 0.5 - 1e-9 {
            speed_at_half = Some(mean_speed(sim.fluid().velocities()));
        }
        last = Some(r);
    }
    let last = last.unwrap();
    let (early, late) = (speed_at_half.unwrap(), mean_speed(sim.fluid().velocities()));
    assert!(last.density_error_mean < 0.01, "{last:?}");
    assert!(
        late <= 0.5 * early,
        "mean speed {late} at 2 s, {early} at 0.5 s"
    );
    assert!(
        late < 0.05 * (2.0 * 9.81 * height).sqrt(),
        "mean speed {late} at 2 s"
    );
}

#[test]
fn dam_break_small_is_bitwise_identical_on_one_and_two_threads() {
    let scene = load(&bench_scenes().join("dam_break_small.json")).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = World::build(&scene).unwrap().into_stepper().unwrap();
            let mut solver = diagonal();
            let iterations: Vec<usize> = (0..20)
                .map(|_| sim.step(&mut solver).unwrap().outer_iterations)
                .collect();
            let bits: Vec<u64> = sim
                .fluid()
                .positions_by_id()
                .iter()
                .chain(sim.fluid().velocities_by_id().iter())
                .flat_map(|p| p.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
                .collect();
            (bits, iterations)
        })
    };
    assert_eq!(run(1), run(2));
}

/// A random edit of a scene file's text.
#[derive(Clone, Debug)]
enum Mutation {
    /// Remove `len` bytes at a position.
    Delete(usize, usize),
    /// Insert text at a position.
    Insert(usize, String),
    /// Replace the n-th number with a value.
    Number(usize, String),
    /// Replace the n-th quoted string with another.
    Text(usize, String),
}

fn apply(text: &str, m: &Mutation) -> String {
    let at = |p: usize| {
        let mut p = p % (text.len() + 1);
        while !text.is_char_boundary(p) {
            p -= 1;
        }
        p
    };
    // (start, end) of every number and every quoted string.
    let spans = |quoted: bool| -> Vec<(usize, usize)> {
        let bytes = text.as_bytes();
        let mut out = Vec::new();
        let mut i = 0;
        while i < bytes.len() {
            let starts = if quoted {
                bytes[i] == b'"'
            } else {
                bytes[i].is_ascii_digit() || bytes[i] == b'-'
            };
            if !starts {
                i += 1;
                continue;
            }
            let mut j = i + 1;
            if quoted {
                while j < bytes.len() && bytes[j] != b'"' {
                    j += 1;
                }
                j = (j + 1).min(bytes.len());
            } else {
                while j < bytes.len()
                    && (bytes[j].is_ascii_alphanumeric() || b".-+".contains(&bytes[j]))
                {
                    j += 1;
                }
            }
            out.push((i, j));
            i = j;
        }
        out
    };
    let replace = |spans: Vec<(usize, usize)>, n: usize, with: &str| match spans
        .get(n % spans.len().max(1))
    {
        Some(&(a, b)) => format!("{}{with}{}", &text[..a], &text[b..]),
        None => text.to_string(),
    };
    match m {
        Mutation::Delete(p, len) => {
            let a = at(*p);
            let b = at(a + len);
            format!("{}{}", &text[..a], &text[b.max(a)..])
        }
        Mutation::Insert(p, s) => {
            let a = at(*p);
            format!("{}{s}{}", &text[..a], &text[a..])
        }
        Mutation::Number(n, v) => replace(spans(false), *n, v),
        Mutation::Text(n, v) => replace(spans(true), *n, v),
    }
}

fn mutation() -> impl proptest::strategy::Strategy<Value = Mutation> {
    use proptest::prelude::*;
    let numbers = prop::sample::select(vec![
        "0",
        "-1",
        "-0.025",
        "1e308",
        "-1e308",
        "1e-320",
        "NaN",
        "nan",
        "Infinity",
        "1e999",
        "18446744073709551616",
        "0.5",
        "3",
        "\"x\"",
        "null",
        "[]",
        "{}",
        "true",
        "[1, 2]",
    ]);
    let texts = prop::sample::select(vec![
        "\"\"",
        "\"statue\"",
        "\"no/such.obj\"",
        "\"centered\"",
        "\"bogus\"",
        "\"fixed\"",
        "\"cfl\"",
        "\"min\"",
        "\"max\"",
        "\"fluid_points\"",
        "\"spacing\"",
        "\"velocity\"",
        "\"name\"",
        "\"neighbor_count\"",
        "\"steps\"",
        "\"\\u0000\"",
        "\"é\"",
    ]);
    let snippets = prop::sample::select(vec![
        "{",
        "}",
        "[",
        "]",
        ",",
        ":",
        "\"",
        "0",
        "-",
        "e",
        ".",
        " ",
        "\n",
        "\"x\": 1,",
        "\"fluid_blocks\": [],",
        "\"spacing\": 0,",
        "\"fluid_points\": [[0, 0, 0]],",
        "\"obstacles\": [{\"mesh\": \"statue\", \"scale\": 0.1}],",
        "null",
        "é",
    ]);
    prop_oneof![
        (any::<usize>(), 0usize..40).prop_map(|(p, l)| Mutation::Delete(p, l)),
        (any::<usize>(), snippets).prop_map(|(p, s)| Mutation::Insert(p, s.to_string())),
        (any::<usize>(), numbers).prop_map(|(n, v)| Mutation::Number(n, v.to_string())),
        (any::<usize>(), texts).prop_map(|(n, v)| Mutation::Text(n, v.to_string())),
    ]
}

/// The most fluid particles of a mutated scene that the property test below steps.
const STEPPED_PARTICLES: usize = 20_000;

/// Builds the stepper of a mutated scene's world and steps it twice with the diagonal
/// solver: the only errors allowed are a domain too large for the neighbour grid and the
/// diagonal solver refusing the centered formulation; every pf-scenes validation passes
/// the core's own checks.
fn step_twice(world: World) -> Result<(), proptest::test_runner::TestCaseError> {
    if world.fluid.len() > STEPPED_PARTICLES {
        return Ok(());
    }
    let centered = world.scheme.formulation == Formulation::Centered;
    let mut sim = match world.into_stepper() {
        Ok(sim) => sim,
        Err(SetupError::GridTooLarge { .. }) => return Ok(()),
        Err(e) => return Err(proptest::test_runner::TestCaseError::fail(e.to_string())),
    };
    let mut solver = diagonal();
    for _ in 0..2 {
        match sim.step(&mut solver) {
            Ok(_) => {}
            Err(StepError::Solve(SolveError::NotDiagonal(_))) if centered => return Ok(()),
            Err(e) => return Err(proptest::test_runner::TestCaseError::fail(e.to_string())),
        }
    }
    Ok(())
}

/// The number of random mutations the property test below runs (README and the closing
/// note quote it).
const MUTATION_CASES: u32 = 3000;

/// The cases of the long fuzz run (`cargo test --release -p pf-scenes --test scenes --
/// --ignored`); `PF_FUZZ_CASES` overrides it. README gives its last count and result.
const LONG_FUZZ_CASES: u32 = 20_000;

/// The scene files the mutations start from.
fn fuzzed_files() -> Vec<&'static str> {
    vec![
        "dam_break_small.json",
        "obstacle_small.json",
        "hydrostatic_column.json",
        "stability/impact.json",
        "stability/coincident_pair.json",
        "stability/over_dense.json",
    ]
}

/// Parsing (with validation) a randomly mutated scene file returns a scene or an error that
/// names the file, and never panics; a scene that parses builds or errors too, unless it
/// asks for more than a million particles (left out: that is a big scene, not bad input); a
/// world that builds becomes a stepper (or the core refuses its domain as too large for the
/// grid) and takes two steps with the diagonal solver, unless it has more than
/// `STEPPED_PARTICLES` fluid particles (left out to keep the test in seconds).
fn mutated_scene_parses_or_fails_cleanly(
    file: &str,
    edits: &[Mutation],
) -> Result<(), proptest::test_runner::TestCaseError> {
    let text = std::fs::read_to_string(bench_scenes().join(file)).unwrap();
    let mutated = edits.iter().fold(text, |t, m| apply(&t, m));
    let scene = match parse(&mutated, "mutated.json") {
        Ok(scene) => scene,
        Err(e) => {
            proptest::prop_assert!(e.to_string().starts_with("mutated.json"), "{}", e);
            return Ok(());
        }
    };
    let lattice: f64 = scene
        .fluid_blocks
        .iter()
        .map(|b| {
            pf_scenes::generate::lattice_counts(b, scene.particle_radius)
                .iter()
                .map(|&n| n as f64)
                .product::<f64>()
        })
        .sum();
    let walls = scene.container.map_or(0.0, |c| {
        let a = |k: usize| (c.max[k] - c.min[k]) / scene.particle_radius;
        2.0 * (a(0) * a(1) + a(1) * a(2) + a(0) * a(2))
    });
    if lattice + walls < 1e6
        && scene.obstacles.iter().all(|o| o.scale < 10.0)
        && let Ok(world) = World::build(&scene)
    {
        step_twice(world)?;
    }
    Ok(())
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config {
        cases: MUTATION_CASES,
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    })]

    /// [`mutated_scene_parses_or_fails_cleanly`] on `MUTATION_CASES` random mutations.
    #[test]
    fn mutated_scene_files_parse_or_fail_cleanly(
        file in proptest::sample::select(fuzzed_files()),
        edits in proptest::collection::vec(mutation(), 1..4),
    ) {
        mutated_scene_parses_or_fails_cleanly(file, &edits)?;
    }
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config {
        cases: std::env::var("PF_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(LONG_FUZZ_CASES),
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5eed_f0a2),
        ..proptest::test_runner::Config::default()
    })]

    /// The long fuzz run: the same property on `LONG_FUZZ_CASES` mutations of up to six
    /// edits, from a fixed seed (ignored by default; minutes in release).
    #[test]
    #[ignore]
    fn long_fuzz_of_mutated_scene_files(
        file in proptest::sample::select(fuzzed_files()),
        edits in proptest::collection::vec(mutation(), 1..7),
    ) {
        mutated_scene_parses_or_fails_cleanly(file, &edits)?;
    }
}
