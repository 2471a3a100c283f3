//! Rendering (docs/design.md §7): reports into Markdown, CSV, charts and HTML pages. Reads only the
//! schema; knows nothing of how the figures were measured.

mod chart;
mod charts;
mod csv_rows;
mod error;
mod font;
mod frontier_lines;
mod html;
mod markdown;
mod media;
mod report_page;

pub use chart::{Chart, write_chart};
pub use charts::compare::compare_charts;
pub use charts::convergence::convergence_charts;
pub use charts::frontier::frontier_charts;
pub use charts::perf::perf_charts;
pub use charts::precision::precision_charts;
pub use charts::stability::stability_charts;
pub use charts::sweep::sweep_charts;
pub use charts::validation::validation_charts;
pub use csv_rows::{
    convergence_rows, frontier_rows, perf_rows, precision_rows, roofline_rows, stability_rows,
    sweep_rows, table_rows, validation_rows,
};
pub use error::ReportError;
pub use font::register_font;
pub use markdown::compare::{table_markdown, table1_markdown};
pub use markdown::convergence::convergence_markdown;
pub use markdown::diff::diff_markdown;
pub use markdown::frontier::frontier_markdown;
pub use markdown::perf::perf_markdown;
pub use markdown::precision::{bank_markdown, precision_markdown, precision_summary, target_label};
pub use markdown::run::run_text;
pub use markdown::stability::{matrix_markdown, stability_markdown};
pub use markdown::sweep::{sweep_text, tune_text};
pub use markdown::validation::validation_markdown;
pub use media::frames::{Frame, FrameFormat, frame_path, read_frame};
pub use media::picture::{Framing, Gif, Picture, View, framing_of, render_png};
pub use report_page::{ReportContent, ReportReader, write_report_page, write_reports};
