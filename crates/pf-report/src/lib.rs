//! Rendering (docs/design.md §7): reports into Markdown, CSV, charts and HTML pages. Reads only the
//! schema; knows nothing of how the figures were measured.

pub mod chart;
pub mod charts;
pub mod csv_rows;
pub mod font;
pub mod html;
pub mod markdown;
pub mod media;
pub mod report_page;
