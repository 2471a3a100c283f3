//! What `pfbench run` shows of a run as it goes: a frame of the fluid every so many steps
//! (VTK or PLY, the boundary once) and an animated GIF of the front view.

use std::path::{Path, PathBuf};

use pf_core::{StepRecord, Stepper, Vec3};

use crate::error::{ExperimentError, Result};
use crate::execute::observer::Observer;
use pf_report::{Frame, FrameFormat, frame_path};
use pf_report::{Framing, Gif, Picture, View, framing_of};

/// Which frames and GIF to write.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RecordOptions {
    /// A frame every this many steps (none: no frames).
    pub frames: Option<usize>,
    /// The frames' file format.
    pub format: FrameFormat,
    /// Write `run.gif`.
    pub gif: bool,
    /// The run's steps (the GIF takes about 60 frames of them without `frames`).
    pub steps: usize,
}

/// Writes frames and the GIF of a run into its directory.
pub(crate) struct Recorder<'a> {
    options: RecordOptions,
    dir: &'a Path,
    gif_path: &'a Path,
    frames_dir: Option<PathBuf>,
    gif: Option<(usize, Gif<'a>, Framing, Vec<Vec3>)>,
    title: String,
}

impl<'a> Recorder<'a> {
    /// A recorder writing into `dir` (frames/ and the GIF at `gif_path`), titled `title`.
    pub(crate) fn new(
        options: RecordOptions,
        dir: &'a Path,
        gif_path: &'a Path,
        title: &str,
    ) -> Self {
        Self {
            options,
            dir,
            gif_path,
            frames_dir: None,
            gif: None,
            title: title.to_string(),
        }
    }

    fn start(&mut self, sim: &Stepper) -> Result<()> {
        let o = self.options;
        if o.frames.is_some() {
            let dir = self.dir.join("frames");
            std::fs::create_dir_all(&dir).map_err(ExperimentError::io(&dir, "cannot create"))?;
            o.format.write(
                &dir.join(format!("boundary.{}", o.format.extension())),
                &Frame::of_points(sim.boundary().positions()),
            )?;
            self.frames_dir = Some(dir);
        }
        if o.gif {
            let every = o.frames.unwrap_or((o.steps / 60).max(1));
            let gravity = sim.scheme().gravity.norm();
            let framing = framing_of(
                View::Front,
                sim.boundary().positions(),
                sim.fluid().positions(),
                gravity,
            );
            let gif = Gif::create(self.gif_path, 80)?;
            self.gif = Some((every, gif, framing, sim.boundary().positions().to_vec()));
        }
        self.record(sim)
    }

    fn record(&mut self, sim: &Stepper) -> Result<()> {
        let step = sim.steps();
        if let (Some(dir), Some(every)) = (&self.frames_dir, self.options.frames)
            && step.is_multiple_of(every)
        {
            let format = self.options.format;
            format.write(&frame_path(dir, step, format), &Frame::of_fluid(sim))?;
        }
        if let Some((every, gif, framing, boundary)) = &mut self.gif
            && step.is_multiple_of(*every)
        {
            let speed: Vec<f64> = sim.fluid().velocities().iter().map(|v| v.norm()).collect();
            let picture = Picture {
                fluid: sim.fluid().positions(),
                speed: &speed,
                boundary,
                radius: sim.scheme().particle_radius,
                title: format!("{} step {step}, t = {:.3} s", self.title, sim.time()),
            };
            gif.push(&picture, framing)?;
        }
        Ok(())
    }
}

impl Observer for Recorder<'_> {
    fn built(&mut self, stepper: &Stepper, _build_s: f64) -> Result<()> {
        self.start(stepper)
    }

    fn step(&mut self, _record: &StepRecord, stepper: &Stepper) -> Result<()> {
        self.record(stepper)
    }
}
