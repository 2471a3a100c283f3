//! What the modules share: running `pfbench`, its output, the scene files, JSON reports
//! and the assertions on plots.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs `pfbench` with `args` in the test's working directory.
pub(crate) fn pfbench(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfbench"))
        .args(args)
        .output()
        .expect("pfbench runs")
}

/// What `o` wrote to stderr.
pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The path of `name` under bench-scenes/, as text.
pub(crate) fn scene(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../bench-scenes")
        .join(name)
        .display()
        .to_string()
}

/// The JSON file at `path`.
pub(crate) fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Every PNG decodes to an image of nonzero size; every SVG is a whole SVG document.
pub(crate) fn assert_plots(dir: &Path, stems: &[String]) {
    for stem in stems {
        let png = dir.join(format!("{stem}.png"));
        let image = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
        assert!(image.width() > 100 && image.height() > 100, "{stem}");
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{stem}.svg"
        );
        assert!(svg.contains("<text"), "{stem}.svg has no text");
    }
}

/// The largest `machine.steal` of the cases under `cases` whose names start with `prefix`.
pub(crate) fn largest_steal(cases: &Path, prefix: &str) -> Option<f64> {
    std::fs::read_dir(cases)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with(prefix))
        .map(|p| {
            let steal = json(&p.join("summary.json"))["machine"]["steal"].as_f64();
            let steal = steal.expect("every case records its steal");
            assert!((0.0..=1.0).contains(&steal), "{steal}");
            steal
        })
        .reduce(f64::max)
}

/// The workspace root: planned inputs must be relative paths below the working directory.
pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `pfbench` with `args` from `cwd`, with no SLURM array task of the caller's and
/// `env` set.
pub(crate) fn pfbench_in(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfbench"))
        .current_dir(cwd)
        .args(args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .envs(env.iter().copied())
        .output()
        .expect("pfbench runs")
}

/// What `o` wrote to stdout, then to stderr.
pub(crate) fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}
