//! Progress on stderr: a bar over a run's steps on a terminal (hidden otherwise or when
//! quiet), and one line per finished case.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// A run's progress on stderr: a bar over its steps, or over the simulated time of a run
/// until a time (whose step count is only a cap), and, where there is no bar and progress
/// is wanted as plain lines, one line per tenth of the run.
pub(crate) struct RunProgress {
    bar: ProgressBar,
    /// The run's end: its step count, or its simulated time (ms).
    length: u64,
    /// The run is measured in simulated milliseconds, not steps.
    until: bool,
    /// What `length` counts.
    unit: &'static str,
    /// Plain lines are printed (a hidden bar, not quiet).
    plain: bool,
    /// The next tenth at which a plain line is printed.
    next_tenth: u64,
}

impl RunProgress {
    /// The progress of a run of at most `steps` steps, until `until_s` simulated seconds if
    /// given; hidden when `quiet` or stderr is not a terminal, and then plain lines if
    /// `plain`.
    pub(crate) fn new(steps: usize, until_s: Option<f64>, quiet: bool, plain: bool) -> Self {
        let (length, unit) = match until_s {
            Some(t) => ((t * 1e3).ceil() as u64, "ms simulated"),
            None => (steps as u64, "steps"),
        };
        let bar = if quiet || !std::io::stderr().is_terminal() {
            ProgressBar::hidden()
        } else {
            let bar = ProgressBar::new(length);
            let template = format!(
                "{{bar:30}} {{pos}}/{{len}} {unit}  {{msg}}  [{{elapsed_precise}}, eta {{eta}}]"
            );
            bar.set_style(
                ProgressStyle::with_template(&template)
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar
        };
        let plain = plain && !quiet && bar.is_hidden();
        Self {
            bar,
            length: length.max(1),
            until: until_s.is_some(),
            unit,
            plain,
            next_tenth: 1,
        }
    }

    /// Shows step `step`, which ended at simulated time `time_s`, with `line` describing it.
    pub(crate) fn step(&mut self, label: &str, step: usize, time_s: f64, line: &str) {
        let position = if self.until {
            (time_s * 1e3).round() as u64
        } else {
            step as u64
        };
        self.bar.set_message(format!("{label}  {line}"));
        self.bar.set_position(position);
        if self.plain && position * 10 >= self.next_tenth * self.length {
            self.next_tenth = position * 10 / self.length + 1;
            eprintln!("  {position}/{} {}: {line}", self.length, self.unit);
        }
    }

    /// Removes the bar.
    pub(crate) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
