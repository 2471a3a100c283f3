//! `pfbench snapshot`: a PNG of a scene as built, or of one frame of a run directory.

use std::path::{Path, PathBuf};

use pf_scenes::World;

use crate::error::{Context as _, ExperimentError, Result, bail};
use pf_report::{Frame, read_frame};
use pf_report::{Picture, View, framing_of, render_png};

/// Options of `pfbench snapshot`.
#[derive(Clone, Debug)]
pub struct SnapshotOptions {
    /// A scene file (its initial state) or a run directory written with `--frames`.
    pub source: PathBuf,
    /// For a run directory: the step of the frame (default: the last frame).
    pub frame: Option<usize>,
    /// The direction of view.
    pub view: View,
    /// The PNG to write; default: next to the run's frames, or under results/runs/.
    pub out: Option<PathBuf>,
}

/// The fluid frames of a run directory, by step.
fn frames_of(dir: &Path) -> Result<Vec<(usize, PathBuf)>> {
    let frames = dir.join("frames");
    let entries = std::fs::read_dir(&frames).map_err(ExperimentError::io(
        &frames,
        "no frames here (run with --frames EVERY to write them)",
    ))?;
    let mut list: Vec<(usize, PathBuf)> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter_map(|p| {
            let stem = p
                .file_stem()?
                .to_str()?
                .strip_prefix("fluid_")?
                .parse()
                .ok()?;
            Some((stem, p))
        })
        .collect();
    list.sort();
    Ok(list)
}

/// What a snapshot draws.
struct Subject {
    fluid: Frame,
    boundary: Vec<pf_core::Vec3>,
    radius: f64,
    gravity: f64,
    title: String,
    default_out: PathBuf,
}

/// Frame `frame` (default: the last) of the run directory `dir`.
fn of_run(dir: &Path, frame: Option<usize>, view: View) -> Result<Subject> {
    let frames = frames_of(dir)?;
    let (step, path) = match frame {
        Some(n) => frames
            .iter()
            .find(|(s, _)| *s == n)
            .cloned()
            .with_context(|| {
                let steps: Vec<String> = frames.iter().map(|(s, _)| s.to_string()).collect();
                format!(
                    "{}: no frame of step {n}; frames: {}",
                    dir.display(),
                    steps.join(", ")
                )
            })?,
        None => frames
            .last()
            .cloned()
            .with_context(|| format!("{}: the frames directory is empty", dir.display()))?,
    };
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("vtk");
    let boundary = read_frame(&dir.join("frames").join(format!("boundary.{ext}")))
        .map(|f| f.positions)
        .unwrap_or_default();
    let summary: serde_json::Value = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    let gravity = summary["scene"]["gravity"].as_array().map_or(9.81, |g| {
        g.iter()
            .filter_map(|c| c.as_f64())
            .map(|c| c * c)
            .sum::<f64>()
            .sqrt()
    });
    let name = summary["scene_name"].as_str().unwrap_or("run");
    Ok(Subject {
        fluid: read_frame(&path)?,
        boundary,
        radius: summary["scene"]["particle_radius"]
            .as_f64()
            .unwrap_or(0.025),
        gravity,
        title: format!("{name}, step {step}"),
        default_out: dir.join(format!("snapshot-{step:06}-{view:?}.png").to_lowercase()),
    })
}

/// The start state of the scene file `path`.
fn of_scene(path: &Path, view: View) -> Result<Subject> {
    let scene = pf_scenes::load(path)?;
    let world = World::build(&scene)?;
    let fluid = Frame {
        positions: world.fluid.positions().to_vec(),
        velocities: world.fluid.velocities().to_vec(),
        densities: vec![0.0; world.fluid.len()],
    };
    Ok(Subject {
        fluid,
        gravity: world.scheme.gravity.norm(),
        boundary: world.boundary,
        radius: scene.particle_radius,
        title: format!("{} (initial state)", scene.name),
        default_out: PathBuf::from("results/runs")
            .join(format!("{}-{view:?}.png", scene.name).to_lowercase()),
    })
}

/// Runs `pfbench snapshot`; returns the PNG written.
pub fn snapshot(args: &SnapshotOptions) -> Result<PathBuf> {
    let subject = match args.source.is_dir() {
        true => of_run(&args.source, args.frame, args.view)?,
        false => of_scene(&args.source, args.view)?,
    };
    let fluid = &subject.fluid;
    if fluid.positions.is_empty() {
        bail!("{}: no fluid to draw", args.source.display());
    }
    let out = args.out.clone().unwrap_or(subject.default_out.clone());
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(ExperimentError::io(dir, "cannot create"))?;
    }
    let speed: Vec<f64> = fluid.velocities.iter().map(|v| v.norm()).collect();
    let framing = framing_of(
        args.view,
        &subject.boundary,
        &fluid.positions,
        subject.gravity,
    );
    let picture = Picture {
        fluid: &fluid.positions,
        speed: &speed,
        boundary: &subject.boundary,
        radius: subject.radius,
        title: format!(
            "{}: {} fluid particles",
            subject.title,
            fluid.positions.len()
        ),
    };
    render_png(&out, &picture, &framing)?;
    Ok(out)
}
