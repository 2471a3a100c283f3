//! Input errors across the commands: one line on stderr, no panic.

use crate::common::{pfbench, scene, stderr};

#[test]
fn bad_input_gives_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    std::fs::write(
        &bad,
        "{\n  \"name\": \"x\",\n  \"particle_radius\": -1,\n  \"fluid_blocks\": []\n}",
    )
    .unwrap();
    let out = dir.path().join("o");
    let out = out.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["run", bad.to_str().unwrap(), "--out", out],
            "field 'particle_radius'",
        ),
        (
            vec!["run", "/no/such/scene.json", "--out", out],
            "/no/such/scene.json: cannot read",
        ),
        (
            vec!["run", "--solver", "nope", "--out", out],
            "valid solvers: diagonal",
        ),
        (vec!["run", "--steps", "0"], "must be at least 1"),
    ];
    for (args, expected) in cases {
        let o = pfbench(&args);
        assert!(!o.status.success(), "{args:?} should fail");
        let e = stderr(&o);
        assert!(e.contains(expected), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{e}");
    }
}

#[test]
fn experiment_commands_reject_bad_options_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let out = out.to_str().unwrap();
    let small = scene("dam_break_small.json");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["compare", "--solvers", "cg,nope", "--out", out],
            "--solvers 'nope'",
        ),
        (
            vec!["compare", "--tau", "1e-3,0", "--out", out],
            "not a positive number",
        ),
        (
            vec!["sweep-rho", &small, "--rho", "0.9:1.0:0.05", "--out", out],
            "bad value '1' for 'rho': must be auto, adaptive or lie in (0, 1)",
        ),
        (
            vec!["sweep-rho", &small, "--param", "S", "--out", out],
            "--values: give the values of S",
        ),
        (
            vec![
                "sweep-rho",
                &small,
                "--param",
                "m",
                "--values",
                "1:2:1",
                "--out",
                out,
            ],
            "'chebyshev' has no parameter 'm'",
        ),
        (
            vec!["sweep-rho", &small, "--solver", "cg", "--out", out],
            "not Chebyshev-accelerated",
        ),
        (vec!["plot", out], "no table.json"),
        (
            vec!["convergence", "/no/such.json", "--step", "1", "--out", out],
            "/no/such.json: cannot read",
        ),
    ];
    for (args, expected) in cases {
        let o = pfbench(&args);
        assert!(!o.status.success(), "{args:?} should fail");
        let e = stderr(&o);
        assert!(e.contains(expected), "{args:?}: {e}");
        let first = e.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("error: ") && first.contains(expected),
            "{e}"
        );
        assert!(!e.contains("panicked"), "{e}");
    }
}

#[test]
fn an_unwritable_output_directory_is_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let inside = file.join("out");
    for command in [
        &["run", "--steps", "1"][..],
        &["compare", "--steps", "1"][..],
    ] {
        let mut args = command.to_vec();
        args.extend(["--out", inside.to_str().unwrap(), "--quiet"]);
        let o = pfbench(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let e = stderr(&o);
        assert!(
            e.starts_with("error: ") && e.contains("cannot create the output directory"),
            "{e}"
        );
        assert_eq!(e.trim().lines().count(), 1, "{e}");
    }
}

/// Runs `pfbench run` on a 1 x 0.5 x 1 m block at radius `r` in a unit box, with `args`,
/// under an address-space limit of `kib`: asserts a one-line refusal with exit code 1 that
/// names the scene file and leaves no result, and returns the message.
fn refused_for_memory(r: f64, kib: u64, args: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("block.json");
    let json = format!(
        r#"{{"name": "block", "particle_radius": {r},
            "container": {{"min": [0, 0, 0], "max": [1, 1, 1]}},
            "fluid_blocks": [{{"min": [0, 0, 0], "max": [1, 0.5, 1]}}]}}"#
    );
    std::fs::write(&scene, json).unwrap();
    let out = dir.path().join("o");
    let command = format!(
        "ulimit -v {kib} && exec '{}' run '{}' {args} --steps 1 --out '{}'",
        env!("CARGO_BIN_EXE_pfbench"),
        scene.display(),
        out.display()
    );
    let o = std::process::Command::new("sh")
        .args(["-c", &command])
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("block.json"), "{err}");
    assert!(!out.join("summary.json").exists());
    err
}

/// A scene too large for the memory left under a 6 GB address-space limit (a 1 x 0.5 x 1 m
/// block at r = 1 mm: 62 million fluid particles) is refused before its particles are
/// made, with exit code 1 and the figures, never an allocation failure's abort; and no
/// result is written.
#[test]
fn a_scene_too_large_for_the_memory_is_refused_before_it_is_built() {
    let err = refused_for_memory(0.001, 6_000_000, "");
    // 499 x 249 x 499 lattice points (round(L / 2r) - 1 per axis).
    assert!(err.contains("62001249 fluid"), "{err}");
    assert!(
        err.contains("GiB left under the address-space limit"),
        "{err}"
    );
}

/// A scene that fits in the memory without a solver's history but not with Anderson's of
/// m = 16 (816 bytes per fluid particle; a 1 x 0.5 x 1 m block at r = 3 mm, 2.26 million
/// fluid particles, under a 3.5 GB address-space limit) is refused before it is built, and
/// the message's own figures show that the history is what does not fit.
#[test]
fn an_accelerator_history_that_does_not_fit_is_refused_before_the_scene_is_built() {
    let err = refused_for_memory(0.003, 3_500_000, "--solver jacobi-1+anderson:m=16");
    // "... need about E GiB, S GiB of them the solver's own (...), more than the A GiB left"
    let gib_before = |marker: &str| -> f64 {
        let head = &err[..err
            .find(marker)
            .unwrap_or_else(|| panic!("{marker}: {err}"))];
        head.trim_end().rsplit(' ').next().unwrap().parse().unwrap()
    };
    let estimate = gib_before(" GiB, ");
    let solver = gib_before(" GiB of them the solver's own");
    let available = gib_before(" GiB left under");
    assert!(
        estimate - solver < available && available < estimate,
        "{estimate} - {solver} against {available}: {err}"
    );
}
