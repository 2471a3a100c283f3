//! Charts of the experiments (plotters, text from the embedded DejaVu font): line and point
//! series on linear or log axes, bars with whiskers, or a matrix of categories; each drawn
//! to a PNG and an SVG of the same name. Charts are built from the reports' JSON only, so
//! `pfbench plot` can redraw them.
//!
//! Every chart has the same frame and style (the constants below): the title on top,
//! shrunk or wrapped to fit the canvas; the body; the legend below it, outside the data,
//! in as many rows as its entries need. The canvas grows by the title's and the legend's
//! height, so every series chart has the same plotting area.

use std::ops::Range;
use std::path::{Path, PathBuf};

use plotters::chart::ChartContext;
use plotters::coord::Shift;
use plotters::coord::combinators::WithKeyPoints;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::charts::axes::{log_label, log_ticks, padded, plain_log_labels, short};
use super::error::{ReportError, Result};
use super::font::register_font;
use pf_schema::{rename_into_place, temporary_beside, write_atomic};

/// The font family of every chart's text (the embedded DejaVu Sans).
pub(crate) const FONT: &str = "sans-serif";
/// Size of a title (pixels); a title too wide for it shrinks down to [`TITLE_MIN_SIZE`].
pub(crate) const TITLE_SIZE: u32 = 22;
/// The smallest title size; a title too wide for it is wrapped into lines.
pub(crate) const TITLE_MIN_SIZE: u32 = 17;
/// Size of an axis description (its label, with the unit); a long one shrinks to fit.
pub(crate) const AXIS_SIZE: u32 = 16;
/// Size of tick labels, bar values, matrix text and legend entries.
pub(crate) const TICK_SIZE: u32 = 14;
/// The empty border around every chart, and the gap between its parts (pixels).
pub(crate) const MARGIN: u32 = 16;
/// Width of a series chart.
pub(crate) const CHART_WIDTH: u32 = 960;
/// Height of a series or bar chart's body: the plotting area and its axes.
pub(crate) const BODY_HEIGHT: u32 = 520;
/// The smallest width of a matrix chart.
const MATRIX_MIN_WIDTH: u32 = 640;
/// Height of the x axis' labels and description below the plotting area.
const X_LABEL_AREA: u32 = 52;
/// Width of the y axis' labels and description left of a series chart's plotting area.
const Y_LABEL_AREA: u32 = 84;
/// Width of a line (one pixel for dense series, see [`DENSE_SERIES`]).
pub(crate) const LINE_WIDTH: u32 = 2;
/// Radius of a point marker.
pub(crate) const MARKER_RADIUS: u32 = 4;
/// Width of a whisker or error bar; its caps reach [`CAP`] pixels either side.
pub(crate) const WHISKER_WIDTH: u32 = 2;
/// Half the length of a whisker's cap (pixels).
pub(crate) const CAP: i32 = 5;
/// The major grid lines (at labelled ticks).
pub(crate) const GRID: RGBColor = RGBColor(210, 210, 210);
/// Minor grid lines between two major ones on a linear axis (a log axis has one at each
/// multiple 1-9 of a power of ten).
const LIGHT_LINES: usize = 4;
/// The minor grid lines.
pub(crate) const MINOR_GRID: RGBColor = RGBColor(238, 238, 238);
/// The whiskers of bars (drawn over the bar's colour).
pub(crate) const WHISKER: RGBColor = RGBColor(40, 40, 40);
/// Length of a legend entry's swatch, and the gaps around it (pixels).
const SWATCH: u32 = 28;
const SWATCH_GAP: u32 = 6;
const ENTRY_GAP: u32 = 26;

/// Points above which a series is dense: a line without markers, one pixel wide.
const DENSE_SERIES: usize = 40;

/// One named series of `(x, y)` points, drawn as a line with markers.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend entry (none when empty).
    pub name: String,
    /// The points, in drawing order; non-finite ones (and non-positive ones on a log axis)
    /// are left out.
    pub points: Vec<(f64, f64)>,
    /// Draw the segments between points (else markers only).
    pub line: bool,
    /// Horizontal error bars `(x_low, x_high, y)`, drawn in the series' colour.
    pub x_bars: Vec<(f64, f64, f64)>,
    /// Vertical error bars `(x, y_low, y_high)`, drawn in the series' colour.
    pub y_bars: Vec<(f64, f64, f64)>,
}

impl Series {
    /// A line through `points`, without error bars.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            points,
            line: true,
            x_bars: Vec::new(),
            y_bars: Vec::new(),
        }
    }
}

/// A point to mark (a cross), with its label (in the legend).
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// Where.
    pub at: (f64, f64),
    /// Its legend entry.
    pub label: String,
}

/// One bar: its label, its value and the whisker around it.
#[derive(Clone, Debug, PartialEq)]
pub struct Bar {
    /// The category, on the axis beside the bar.
    pub label: String,
    /// The bar's length (e.g. the median of the trials); not drawn when not finite.
    pub value: f64,
    /// The whisker `(low, high)` (e.g. the trials' range); none when there is no spread.
    pub whisker: Option<(f64, f64)>,
}

/// What a chart shows.
#[derive(Clone, Debug, PartialEq)]
pub enum Body {
    /// Series on x/y axes.
    Series {
        /// The series, one colour each.
        series: Vec<Series>,
        /// Logarithmic x axis.
        x_log: bool,
        /// Logarithmic y axis.
        y_log: bool,
        /// A marked point (e.g. a minimum).
        mark: Option<Mark>,
    },
    /// One horizontal bar per entry, top to bottom, its value written beside it: the
    /// categories down the y axis (`y_label`), the values along x (`x_label`).
    Bars(Vec<Bar>),
    /// A table of coloured cells (a heat map of categories), with a legend: the columns'
    /// description (`x_label`) above them, the rows' (`y_label`) above the row labels.
    Matrix {
        /// Row labels.
        rows: Vec<String>,
        /// Column labels.
        columns: Vec<String>,
        /// `cells[row][column]`: an index into `legend`, none for an empty cell.
        cells: Vec<Vec<Option<usize>>>,
        /// The categories: name and colour.
        legend: Vec<(String, RGBColor)>,
    },
}

/// A chart: the file stem it is written to, its title, axis labels (with units) and body.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// File name without extension (`.png` and `.svg` are written).
    pub stem: String,
    /// The title.
    pub title: String,
    /// The x axis label, with its unit.
    pub x_label: String,
    /// The y axis label, with its unit.
    pub y_label: String,
    /// What is drawn.
    pub body: Body,
}

/// A colour per series, distinct on white and for the common colour-vision deficiencies
/// (Okabe-Ito, then greys).
pub(crate) fn colour(k: usize) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(0, 0, 0),
        RGBColor(120, 120, 120),
    ];
    PALETTE[k % PALETTE.len()]
}

/// The charts' font at `size` pixels, black.
pub(crate) fn font(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().color(&BLACK)
}

/// The width of `text` in the charts' font at `size` (pixels), as plotters lays it out.
pub(crate) fn text_width(text: &str, size: u32) -> u32 {
    register_font();
    (FONT, size)
        .into_font()
        .box_size(text)
        .map_or(text.chars().count() as u32 * size * 3 / 5, |(w, _)| w)
}

/// The height of a line of text at `size` (pixels).
pub(crate) fn line_height(size: u32) -> u32 {
    size * 5 / 4 + 2
}

/// The largest size from `size` down to `min` at which `text` is at most `width` wide
/// (`min` when none is).
pub(crate) fn fit_size(text: &str, width: u32, size: u32, min: u32) -> u32 {
    (min..=size)
        .rev()
        .find(|&s| text_width(text, s) <= width)
        .unwrap_or(min)
}

/// `text` in lines at most `width` wide at `size`, broken after spaces and after any of
/// `breaks` (a word wider than `width` gets a line of its own).
pub(crate) fn wrap(text: &str, size: u32, width: u32, breaks: &[char]) -> Vec<String> {
    let mut words = Vec::new();
    let mut word = String::new();
    for c in text.chars() {
        word.push(c);
        if c == ' ' || breaks.contains(&c) {
            words.push(std::mem::take(&mut word));
        }
    }
    words.push(word);
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for w in words.into_iter().filter(|w| !w.is_empty()) {
        let longer = format!("{line}{w}");
        if !line.is_empty() && text_width(longer.trim_end(), size) > width {
            lines.push(line.trim_end().to_string());
            line = w;
        } else {
            line = longer;
        }
    }
    if !line.trim().is_empty() {
        lines.push(line.trim_end().to_string());
    }
    lines
}

/// How a legend entry shows what it names.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Swatch {
    /// A line (a dense series).
    Line(RGBColor),
    /// A line with a marker.
    LineMarker(RGBColor),
    /// A marker (points without a line).
    Marker(RGBColor),
    /// A black cross (a marked point).
    Cross,
    /// A filled box (a matrix category).
    Box(RGBColor),
}

/// One legend entry.
#[derive(Clone, Debug, PartialEq)]
struct Entry {
    name: String,
    swatch: Swatch,
}

impl Entry {
    /// Its width in the legend (pixels).
    fn width(&self) -> u32 {
        SWATCH + SWATCH_GAP + text_width(&self.name, TICK_SIZE)
    }
}

/// The legend of `chart`: its named series, its mark, its matrix categories.
fn legend_entries(chart: &Chart) -> Vec<Entry> {
    match &chart.body {
        Body::Series { series, mark, .. } => {
            let named = series
                .iter()
                .enumerate()
                .filter(|(_, s)| !s.name.is_empty());
            let mut entries: Vec<Entry> = named
                .map(|(k, s)| Entry {
                    name: s.name.clone(),
                    swatch: match (s.line, s.points.len() > DENSE_SERIES) {
                        (true, true) => Swatch::Line(colour(k)),
                        (true, false) => Swatch::LineMarker(colour(k)),
                        (false, _) => Swatch::Marker(colour(k)),
                    },
                })
                .collect();
            entries.extend(mark.iter().map(|m| Entry {
                name: m.label.trim().to_string(),
                swatch: Swatch::Cross,
            }));
            entries
        }
        Body::Bars(_) => Vec::new(),
        Body::Matrix { legend, .. } => legend
            .iter()
            .map(|(name, c)| Entry {
                name: name.clone(),
                swatch: Swatch::Box(*c),
            })
            .collect(),
    }
}

/// Where a chart's parts go: the title's lines and size, the body's size, the legend's
/// entries per row, and the canvas they make.
struct Layout {
    size: (u32, u32),
    title_size: u32,
    title: Vec<String>,
    body: (u32, u32),
    entries: Vec<Entry>,
    legend: Vec<Vec<usize>>,
}

impl Layout {
    /// The layout of `chart` (its series already filtered, see [`visible`]).
    fn of(chart: &Chart) -> Layout {
        let body = match &chart.body {
            Body::Matrix { .. } => {
                let (w, h) = matrix_layout(chart).map_or((0, 0), |m| m.size);
                (w.max(MATRIX_MIN_WIDTH - 2 * MARGIN), h)
            }
            _ => (CHART_WIDTH - 2 * MARGIN, BODY_HEIGHT),
        };
        let inner = body.0;
        let title_size = fit_size(&chart.title, inner, TITLE_SIZE, TITLE_MIN_SIZE);
        let title = if text_width(&chart.title, title_size) <= inner {
            vec![chart.title.clone()]
                .into_iter()
                .filter(|t| !t.is_empty())
                .collect()
        } else {
            wrap(&chart.title, title_size, inner, &[])
        };
        let entries = legend_entries(chart);
        let mut legend: Vec<Vec<usize>> = Vec::new();
        let mut used = 0;
        for (k, e) in entries.iter().enumerate() {
            let w = e.width();
            match legend.last_mut() {
                Some(row) if used + ENTRY_GAP + w <= inner => {
                    row.push(k);
                    used += ENTRY_GAP + w;
                }
                _ => {
                    legend.push(vec![k]);
                    used = w;
                }
            }
        }
        let mut layout = Layout {
            size: (0, 0),
            title_size,
            title,
            body,
            entries,
            legend,
        };
        let height = MARGIN + layout.title_height() + body.1 + layout.legend_height() + MARGIN;
        layout.size = (body.0 + 2 * MARGIN, height);
        layout
    }

    /// The title's height, with the gap below it (none without a title).
    fn title_height(&self) -> u32 {
        match self.title.len() as u32 {
            0 => 0,
            n => n * line_height(self.title_size) + MARGIN / 2,
        }
    }

    /// The legend's height, with the gap above it (none without a legend).
    fn legend_height(&self) -> u32 {
        match self.legend.len() as u32 {
            0 => 0,
            n => MARGIN / 2 + n * line_height(TICK_SIZE + 4),
        }
    }
}

/// The layout of a matrix chart's body (none for other charts).
fn matrix_layout(chart: &Chart) -> Option<MatrixLayout> {
    let Body::Matrix {
        rows,
        columns,
        legend,
        ..
    } = &chart.body
    else {
        return None;
    };
    let names: Vec<String> = legend.iter().map(|l| l.0.clone()).collect();
    Some(MatrixLayout::of(
        rows,
        columns,
        &names,
        &chart.x_label,
        &chart.y_label,
    ))
}

/// The size of `chart`'s canvas: its body's, with room for the title and the legend.
pub(crate) fn chart_size(chart: &Chart) -> (u32, u32) {
    Layout::of(&visible(chart)).size
}

/// Writes `chart` to `dir/<stem>.png` and `dir/<stem>.svg`, each atomically (drawn to a
/// temporary file or string, then moved into place); returns both paths.
pub fn write_chart(dir: &Path, chart: &Chart) -> Result<[PathBuf; 2]> {
    let png = dir.join(format!("{}.png", chart.stem));
    let svg = dir.join(format!("{}.svg", chart.stem));
    let size = chart_size(chart);
    let png_tmp = temporary_beside(&png);
    {
        let root = BitMapBackend::new(&png_tmp, size).into_drawing_area();
        draw_chart(&root, chart)?;
        root.present()
            .map_err(|e| ReportError::output(&png_tmp, format!("cannot write: {e}")))?;
    }
    rename_into_place(&png_tmp, &png)?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        draw_chart(&root, chart)?;
        root.present()
            .map_err(|e| ReportError::output(&svg, format!("cannot draw: {e}")))?;
    }
    write_atomic(&svg, text.as_bytes())?;
    Ok([png, svg])
}

/// A drawing error as a report error.
fn drawing_error<E>(e: DrawingAreaErrorKind<E>) -> ReportError
where
    E: std::error::Error + Send + Sync,
{
    ReportError::draw(e)
}

/// `chart` with what cannot be drawn left out: non-finite points and bars, and on a log
/// axis non-positive ones.
fn visible(chart: &Chart) -> Chart {
    let Body::Series {
        series,
        x_log,
        y_log,
        mark,
    } = &chart.body
    else {
        return chart.clone();
    };
    let keep = |(x, y): &(f64, f64)| {
        x.is_finite() && y.is_finite() && (!x_log || *x > 0.0) && (!y_log || *y > 0.0)
    };
    let series = series
        .iter()
        .map(|s| Series {
            name: s.name.clone(),
            points: s.points.iter().copied().filter(keep).collect(),
            line: s.line,
            x_bars: (s.x_bars.iter().copied())
                .filter(|&(lo, hi, y)| keep(&(lo, y)) && keep(&(hi, y)))
                .collect(),
            y_bars: (s.y_bars.iter().copied())
                .filter(|&(x, lo, hi)| keep(&(x, lo)) && keep(&(x, hi)))
                .collect(),
        })
        .collect();
    Chart {
        body: Body::Series {
            series,
            x_log: *x_log,
            y_log: *y_log,
            mark: mark.clone().filter(|m| keep(&m.at)),
        },
        ..chart.clone()
    }
}

/// Draws `chart` onto `area` (of [`chart_size`]): title, body, legend.
pub(crate) fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
) -> Result<()> {
    register_font();
    let chart = visible(chart);
    let layout = Layout::of(&chart);
    area.fill(&WHITE).map_err(drawing_error)?;
    let inner = area.margin(MARGIN, MARGIN, MARGIN, MARGIN);
    let (title_area, rest) = inner.split_vertically(layout.title_height());
    let (body_area, legend_area) = rest.split_vertically(layout.body.1);
    draw_title(&title_area, &layout)?;
    draw_legend(&legend_area, &layout)?;
    match &chart.body {
        Body::Bars(bars) => draw_bars(&body_area, &chart, bars),
        Body::Matrix {
            rows,
            cells,
            legend,
            ..
        } => {
            let labels = (chart.x_label.as_str(), chart.y_label.as_str());
            let matrix = matrix_layout(&chart).expect("a matrix chart");
            draw_matrix(&body_area, &matrix, labels, rows, cells, legend)
        }
        Body::Series {
            series,
            x_log,
            y_log,
            mark,
        } => {
            let all = || series.iter().flat_map(|s| s.points.iter().copied());
            let xs = all().map(|p| p.0).chain(mark.iter().map(|m| m.at.0));
            let xs = xs.chain(
                series
                    .iter()
                    .flat_map(|s| s.x_bars.iter())
                    .flat_map(|b| [b.0, b.1]),
            );
            let ys = all().map(|p| p.1).chain(mark.iter().map(|m| m.at.1));
            let ys = ys.chain(
                series
                    .iter()
                    .flat_map(|s| s.y_bars.iter())
                    .flat_map(|b| [b.1, b.2]),
            );
            let x = Axis::new(padded(xs, *x_log), *x_log);
            let y = Axis::new(padded(ys, *y_log), *y_log);
            let plot = SeriesPlot {
                chart: &chart,
                series,
                mark,
            };
            match (x_log, y_log) {
                (false, false) => plot.draw(&body_area, (&x, &y), x.linear(), y.linear()),
                (true, false) => plot.draw(&body_area, (&x, &y), x.log(), y.linear()),
                (false, true) => plot.draw(&body_area, (&x, &y), x.linear(), y.log()),
                (true, true) => plot.draw(&body_area, (&x, &y), x.log(), y.log()),
            }
        }
    }
}

/// The title, each line centred.
fn draw_title<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, layout: &Layout) -> Result<()> {
    let centre = area.dim_in_pixel().0 as i32 / 2;
    let style = font(layout.title_size).pos(Pos::new(HPos::Center, VPos::Top));
    for (k, line) in layout.title.iter().enumerate() {
        let y = (k as u32 * line_height(layout.title_size)) as i32;
        area.draw(&Text::new(line.clone(), (centre, y), style.clone()))
            .map_err(drawing_error)?;
    }
    Ok(())
}

/// The legend below the body: its rows centred, each entry a swatch and its name.
fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, layout: &Layout) -> Result<()> {
    let width = area.dim_in_pixel().0;
    let row_height = line_height(TICK_SIZE + 4);
    for (r, row) in layout.legend.iter().enumerate() {
        let entries = row.iter().map(|&k| &layout.entries[k]);
        let used: u32 =
            entries.clone().map(|e| e.width()).sum::<u32>() + ENTRY_GAP * (row.len() as u32 - 1);
        let mut x = (width.saturating_sub(used) / 2) as i32;
        let y = (MARGIN / 2 + r as u32 * row_height + row_height / 2) as i32;
        for e in entries {
            draw_swatch(area, e.swatch, (x, y))?;
            let at = (x + (SWATCH + SWATCH_GAP) as i32, y);
            let style = font(TICK_SIZE).pos(Pos::new(HPos::Left, VPos::Center));
            area.draw(&Text::new(e.name.clone(), at, style))
                .map_err(drawing_error)?;
            x += (e.width() + ENTRY_GAP) as i32;
        }
    }
    Ok(())
}

/// A legend swatch whose left end is at `(x, y)` (its vertical centre).
fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    swatch: Swatch,
    (x, y): (i32, i32),
) -> Result<()> {
    let (end, mid) = (x + SWATCH as i32, x + SWATCH as i32 / 2);
    let line = |c: RGBColor| PathElement::new(vec![(x, y), (end, y)], c.stroke_width(LINE_WIDTH));
    let marker = |c: RGBColor| Circle::new((mid, y), MARKER_RADIUS, c.filled());
    match swatch {
        Swatch::Line(c) => area.draw(&line(c)),
        Swatch::LineMarker(c) => area.draw(&line(c)).and_then(|_| area.draw(&marker(c))),
        Swatch::Marker(c) => area.draw(&marker(c)),
        Swatch::Cross => area.draw(&Cross::new((mid, y), 7, BLACK.stroke_width(2))),
        Swatch::Box(c) => area.draw(&Rectangle::new(
            [(x + 4, y - 8), (end - 4, y + 8)],
            c.filled(),
        )),
    }
    .map_err(drawing_error)
}

/// One axis of a series chart: its range and, on a log axis, its ticks.
struct Axis {
    range: Range<f64>,
    log: bool,
    ticks: (Vec<f64>, Vec<f64>),
}

impl Axis {
    /// The axis over `range`.
    fn new(range: Range<f64>, log: bool) -> Axis {
        let ticks = if log {
            log_ticks(&range)
        } else {
            Default::default()
        };
        Axis { range, log, ticks }
    }

    /// As a linear plotters axis.
    fn linear(&self) -> RangedCoordf64 {
        self.range.clone().into()
    }

    /// As a log plotters axis, with a labelled tick at every power of ten (see [`log_ticks`]).
    fn log(&self) -> WithKeyPoints<LogCoord<f64>> {
        self.range
            .clone()
            .log_scale()
            .with_key_points(self.ticks.0.clone())
            .with_light_points(self.ticks.1.clone())
    }

    /// The label of the tick at `v`.
    fn label(&self, v: f64) -> String {
        if self.log {
            log_label(v, plain_log_labels(&self.ticks.0))
        } else {
            short(v)
        }
    }
}

/// Writes the label of an axis' tick.
type TickLabel<'a> = &'a dyn Fn(&f64) -> String;

/// The mesh of a chart (grid, ticks, axis descriptions), in the one style.
fn draw_mesh<DB, X, Y>(
    ctx: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    chart: &Chart,
    (x, y): (TickLabel<'_>, TickLabel<'_>),
    labels: (usize, usize),
    bars: bool,
) -> Result<()>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let (w, h) = ctx.plotting_area().dim_in_pixel();
    let x_size = fit_size(&chart.x_label, w, AXIS_SIZE, TICK_SIZE - 2);
    let y_size = fit_size(&chart.y_label, h, AXIS_SIZE, TICK_SIZE - 2);
    let mut mesh = ctx.configure_mesh();
    mesh.x_labels(labels.0)
        .y_labels(labels.1)
        .x_label_formatter(x)
        .y_label_formatter(y)
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style(font(TICK_SIZE))
        .x_label_style(font(TICK_SIZE))
        .y_label_style(font(TICK_SIZE))
        .bold_line_style(GRID)
        .light_line_style(MINOR_GRID)
        .max_light_lines(LIGHT_LINES)
        .axis_style(BLACK.stroke_width(1));
    // The two descriptions may need different sizes; plotters takes one for both.
    mesh.axis_desc_style(font(x_size.min(y_size)));
    if bars {
        // Grid lines at the categories would run through the bars.
        mesh.disable_y_mesh();
    }
    mesh.draw().map_err(drawing_error)
}

/// A series chart's parts, drawn onto axes of any kind.
struct SeriesPlot<'a> {
    chart: &'a Chart,
    series: &'a [Series],
    mark: &'a Option<Mark>,
}

impl SeriesPlot<'_> {
    /// Draws the mesh, every series (error bars, line, markers) and the mark.
    fn draw<DB, X, Y>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (xa, ya): (&Axis, &Axis),
        x: X,
        y: Y,
    ) -> Result<()>
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: ValueFormatter<f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let mut ctx = ChartBuilder::on(area)
            .margin_top(MARGIN / 2)
            .margin_right(MARGIN)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x, y)
            .map_err(drawing_error)?;
        let labels = (&|v: &f64| xa.label(*v), &|v: &f64| ya.label(*v));
        draw_mesh(&mut ctx, self.chart, (labels.0, labels.1), (10, 10), false)?;
        for (k, s) in self.series.iter().enumerate() {
            draw_one(&mut ctx, s, colour(k))?;
        }
        if let Some(m) = self.mark {
            ctx.draw_series(std::iter::once(Cross::new(m.at, 9, BLACK.stroke_width(2))))
                .map_err(drawing_error)?;
        }
        Ok(())
    }
}

/// One series: its error bars with caps, its line, its markers.
fn draw_one<DB, X, Y>(
    ctx: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    s: &Series,
    c: RGBColor,
) -> Result<()>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let whisker = c.stroke_width(WHISKER_WIDTH);
    let x_bars = s.x_bars.iter().filter(|b| b.0 < b.1);
    let y_bars = s.y_bars.iter().filter(|b| b.1 < b.2);
    let lines = (x_bars.clone().map(|&(lo, hi, y)| [(lo, y), (hi, y)]))
        .chain(y_bars.clone().map(|&(x, lo, hi)| [(x, lo), (x, hi)]));
    ctx.draw_series(lines.map(|ends| PathElement::new(ends.to_vec(), whisker)))
        .map_err(drawing_error)?;
    let cap = |at: (f64, f64), vertical: bool| {
        let ends = if vertical {
            [(0, -CAP), (0, CAP)]
        } else {
            [(-CAP, 0), (CAP, 0)]
        };
        EmptyElement::at(at) + PathElement::new(ends.to_vec(), whisker)
    };
    let caps = (x_bars.flat_map(|&(lo, hi, y)| [cap((lo, y), true), cap((hi, y), true)]))
        .chain(y_bars.flat_map(|&(x, lo, hi)| [cap((x, lo), false), cap((x, hi), false)]));
    ctx.draw_series(caps).map_err(drawing_error)?;
    let dense = s.points.len() > DENSE_SERIES;
    if s.line {
        // A thick polyline is stroked with miter joins, whose spikes at the sharp turns
        // of a dense zigzag reach far outside the chart (plotters issue #549): dense
        // lines are drawn one pixel wide, which has no joins.
        let width = if dense { 1 } else { LINE_WIDTH };
        ctx.draw_series(LineSeries::new(
            s.points.iter().copied(),
            c.stroke_width(width),
        ))
        .map_err(drawing_error)?;
    }
    if !(s.line && dense) {
        let markers = s
            .points
            .iter()
            .map(|&p| Circle::new(p, MARKER_RADIUS, c.filled()));
        ctx.draw_series(markers).map_err(drawing_error)?;
    }
    Ok(())
}

/// Horizontal bars, top to bottom, each with its whisker and its value beside it.
fn draw_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    bars: &[Bar],
) -> Result<()> {
    let ends = bars.iter().flat_map(|b| {
        let (lo, hi) = b.whisker.unwrap_or((b.value, b.value));
        [b.value, lo, hi]
    });
    let top = ends.filter(|v| v.is_finite()).fold(0.0, f64::max);
    let n = bars.len().max(1);
    let widest = bars.iter().map(|b| text_width(&b.label, TICK_SIZE)).max();
    let mut ctx = ChartBuilder::on(area)
        .margin_top(MARGIN / 2)
        .margin_right(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(widest.unwrap_or(0) + 2 * AXIS_SIZE + MARGIN)
        .build_cartesian_2d(0.0..(top * 1.15).max(1e-9), -0.5..n as f64 - 0.5)
        .map_err(drawing_error)?;
    // Bar k sits at y = n - 1 - k, so the first is on top.
    let at = |k: usize| (n - 1 - k) as f64;
    let label = |y: &f64| {
        let k = y.round();
        let index = (n as f64 - 1.0 - k) as usize;
        match bars.get(index) {
            Some(b) if (y - k).abs() < 1e-6 && k >= 0.0 => b.label.clone(),
            _ => String::new(),
        }
    };
    draw_mesh(&mut ctx, chart, (&|v| short(*v), &label), (10, n), true)?;
    for (k, bar) in bars.iter().enumerate().filter(|(_, b)| b.value.is_finite()) {
        let y = at(k);
        let rect = Rectangle::new([(0.0, y - 0.35), (bar.value, y + 0.35)], colour(k).filled());
        ctx.draw_series(std::iter::once(rect))
            .map_err(drawing_error)?;
        let whisker = WHISKER.stroke_width(WHISKER_WIDTH);
        let (lo, hi) = bar.whisker.unwrap_or((bar.value, bar.value));
        if lo < hi {
            let cap = |x: f64| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, -2 * CAP), (0, 2 * CAP)], whisker)
            };
            ctx.draw_series([PathElement::new(vec![(lo, y), (hi, y)], whisker)])
                .map_err(drawing_error)?;
            ctx.draw_series([cap(lo), cap(hi)]).map_err(drawing_error)?;
        }
        let style = font(TICK_SIZE).pos(Pos::new(HPos::Left, VPos::Center));
        let value = EmptyElement::at((hi.max(bar.value), y))
            + Text::new(format!("{:.1}", bar.value), (MARGIN as i32 / 2, 0), style);
        ctx.draw_series(std::iter::once(value))
            .map_err(drawing_error)?;
    }
    Ok(())
}

// The body of a matrix chart (a heat map of categories): row labels down the left, the
// column labels (wrapped at `:`, `+` and `,`) above, a coloured cell with its category's
// name per row and column; every width measured from the text in the charts' font.
/// Height of a row of a matrix's cells (pixels).
const ROW: u32 = 24;
/// Columns are at least this wide (pixels).
const MIN_COLUMN: u32 = 96;
/// Column labels wrap at this width (pixels).
const COLUMN_LABEL: u32 = 104;
/// Space between a text and the edge of its cell (pixels).
const PAD: u32 = 6;

/// Where a matrix's parts go, measured from its labels.
struct MatrixLayout {
    /// Width of the row label column.
    row_labels: u32,
    /// Width of each cell column.
    column: u32,
    /// The column labels, wrapped.
    headers: Vec<Vec<String>>,
    /// Height above the first row: the axis label and the column labels.
    header: u32,
    /// The body's size.
    size: (u32, u32),
}

impl MatrixLayout {
    /// The layout of a matrix with these row and column labels, `x_label` above the columns,
    /// `y_label` above the row labels and cells holding the names in `categories`.
    fn of(
        rows: &[String],
        columns: &[String],
        categories: &[String],
        x_label: &str,
        y_label: &str,
    ) -> MatrixLayout {
        let widest = |texts: &mut dyn Iterator<Item = &String>| {
            texts.map(|t| text_width(t, TICK_SIZE)).max().unwrap_or(0)
        };
        let headers: Vec<Vec<String>> = columns
            .iter()
            .map(|c| wrap(c, TICK_SIZE, COLUMN_LABEL, &[':', '+', ',']))
            .collect();
        let row_labels = widest(&mut rows.iter()).max(text_width(y_label, TICK_SIZE)) + 2 * PAD;
        let column = widest(&mut headers.iter().flatten())
            .max(widest(&mut categories.iter()))
            .max(MIN_COLUMN - 2 * PAD)
            + 2 * PAD;
        let lines = headers.iter().map(Vec::len).max().unwrap_or(0) as u32;
        let axis = if x_label.is_empty() { 0 } else { 1 };
        let header = (axis + lines) * line_height(TICK_SIZE) + PAD;
        let width =
            (row_labels + column * columns.len() as u32).max(text_width(x_label, TICK_SIZE));
        MatrixLayout {
            row_labels,
            column,
            headers,
            header,
            size: (width, header + ROW * rows.len() as u32),
        }
    }
}

/// Draws the matrix onto `area` (the body's part of the canvas).
fn draw_matrix<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    layout: &MatrixLayout,
    (x_label, y_label): (&str, &str),
    rows: &[String],
    cells: &[Vec<Option<usize>>],
    legend: &[(String, RGBColor)],
) -> Result<()> {
    let text = |s: &str, at: (u32, u32)| {
        area.draw(&Text::new(
            s.to_string(),
            (at.0 as i32, at.1 as i32),
            font(TICK_SIZE),
        ))
        .map_err(drawing_error)
    };
    let line = line_height(TICK_SIZE);
    let left = layout.row_labels;
    let mut y = 0;
    if !x_label.is_empty() {
        // Centred over the columns.
        let span = layout.column * layout.headers.len() as u32;
        let x = (left + span / 2).saturating_sub(text_width(x_label, TICK_SIZE) / 2);
        text(x_label, (x, 0))?;
        y += line;
    }
    let most = layout.headers.iter().map(Vec::len).max().unwrap_or(0);
    for (c, lines) in layout.headers.iter().enumerate() {
        // Bottom-aligned, just above the cells.
        let top = y + (most - lines.len()) as u32 * line;
        let x = left + c as u32 * layout.column + PAD;
        for (k, l) in lines.iter().enumerate() {
            text(l, (x, top + k as u32 * line))?;
        }
    }
    text(y_label, (PAD, layout.header - line))?;
    for (r, name) in rows.iter().enumerate() {
        let y = layout.header + r as u32 * ROW;
        text(name, (PAD, y + PAD))?;
        for (c, cell) in cells.get(r).into_iter().flatten().enumerate() {
            let x = (left + c as u32 * layout.column) as i32;
            let category = cell.and_then(|k| legend.get(k));
            let colour = category.map_or(WHITE, |l| l.1);
            let (w, h) = (layout.column as i32, ROW as i32);
            area.draw(&Rectangle::new(
                [(x + 1, y as i32 + 1), (x + w - 1, y as i32 + h - 1)],
                colour.filled(),
            ))
            .map_err(drawing_error)?;
            if let Some((label, _)) = category {
                text(label, (x as u32 + PAD, y + PAD))?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A series chart of one line.
    fn line_chart(stem: &str, title: &str, series: Vec<Series>, logs: (bool, bool)) -> Chart {
        Chart {
            stem: stem.into(),
            title: title.into(),
            x_label: "x (s)".into(),
            y_label: "y (m)".into(),
            body: Body::Series {
                series,
                x_log: logs.0,
                y_log: logs.1,
                mark: None,
            },
        }
    }

    /// `chart` drawn into an RGB buffer of its size.
    fn pixels(chart: &Chart) -> ((u32, u32), Vec<u8>) {
        let (w, h) = chart_size(chart);
        let mut pixels = vec![255u8; (w * h * 3) as usize];
        {
            let area = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
            draw_chart(&area, chart).unwrap();
            area.present().unwrap();
        }
        ((w, h), pixels)
    }

    /// `chart` drawn as SVG text.
    fn svg(chart: &Chart) -> String {
        let mut text = String::new();
        {
            let area = SVGBackend::with_string(&mut text, chart_size(chart)).into_drawing_area();
            draw_chart(&area, chart).unwrap();
            area.present().unwrap();
        }
        text
    }

    /// A chart lands as its two files and nothing else: the temporary files it was drawn
    /// into were moved into place, so a reader never sees half a plot.
    #[test]
    fn a_chart_is_written_whole_and_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let points = vec![(0.0, 1.0), (1.0, 2.0), (2.0, 1.5)];
        let chart = line_chart(
            "line",
            "A line",
            vec![Series::line("a", points)],
            (false, false),
        );
        let [png, svg] = write_chart(dir.path(), &chart).unwrap();
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["line.png", "line.svg"]);
        let png_bytes = std::fs::read(png).unwrap();
        assert_eq!(&png_bytes[1..4], b"PNG");
        let text = std::fs::read_to_string(svg).unwrap();
        assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    }

    /// A dense zigzag (a whole run's outer iterations per step, 0 and 100 in turn) stays
    /// inside the chart: no pixel of its colour above the plotting area, where the title is.
    #[test]
    fn a_dense_zigzag_line_stays_inside_the_chart() {
        let points = (0..2000)
            .map(|i| (i as f64 * 1e-3, if i % 2 == 0 { 1.0 } else { 100.0 }))
            .collect();
        let mut chart = line_chart("zigzag", "", vec![Series::line("", points)], (false, false));
        chart.y_label = "outer iterations".into();
        let ((w, h), pixels) = pixels(&chart);
        let RGBColor(r, g, b) = colour(0);
        let row_has_line = |y: u32| {
            (0..w).any(|x| {
                let i = ((y * w + x) * 3) as usize;
                pixels[i..i + 3] == [r, g, b]
            })
        };
        // The plotting area starts below the margin; the padded y range puts 100 a few
        // pixels below its top, so the top 16 rows hold no part of the line.
        let above: Vec<u32> = (0..16).filter(|&y| row_has_line(y)).collect();
        assert!(above.is_empty(), "the line reaches rows {above:?}");
        assert!((16..h).any(row_has_line), "the line is drawn");
    }

    /// The blobs of exactly colour `c` whose bounding box is a marker's (a filled circle
    /// of radius [`MARKER_RADIUS`]): drawn markers not covered by anything.
    fn markers_of(((w, h), pixels): &((u32, u32), Vec<u8>), c: RGBColor) -> usize {
        let RGBColor(r, g, b) = c;
        let is = |x: u32, y: u32| {
            let i = ((y * w + x) * 3) as usize;
            pixels[i..i + 3] == [r, g, b]
        };
        let mut seen = vec![false; (w * h) as usize];
        let mut count = 0;
        for start in 0..w * h {
            if seen[start as usize] || !is(start % w, start / w) {
                continue;
            }
            let (mut stack, mut bounds) = (vec![start], (u32::MAX, 0, u32::MAX, 0));
            seen[start as usize] = true;
            while let Some(p) = stack.pop() {
                let (x, y) = (p % w, p / w);
                bounds = (
                    bounds.0.min(x),
                    bounds.1.max(x),
                    bounds.2.min(y),
                    bounds.3.max(y),
                );
                let next = [
                    (x + 1, y),
                    (x.wrapping_sub(1), y),
                    (x, y + 1),
                    (x, y.wrapping_sub(1)),
                ];
                for (nx, ny) in next {
                    if nx < *w && ny < *h && !seen[(ny * w + nx) as usize] && is(nx, ny) {
                        seen[(ny * w + nx) as usize] = true;
                        stack.push(ny * w + nx);
                    }
                }
            }
            let side = 2 * MARKER_RADIUS - 1..=2 * MARKER_RADIUS + 3;
            if side.contains(&(bounds.1 - bounds.0 + 1))
                && side.contains(&(bounds.3 - bounds.2 + 1))
            {
                count += 1;
            }
        }
        count
    }

    /// The layout that clipped the rho sweeps' titles and covered their data with the
    /// legend: a title wider than the canvas, eight series with long names and points in
    /// every corner. Nothing may touch the canvas' edge (a clipped title or legend
    /// reaches it), every point's marker must be whole and uncovered (one more per series:
    /// its legend swatch), and the laid out title and legend must fit inside the canvas,
    /// the legend below the body.
    #[test]
    fn titles_and_legends_are_not_clipped_and_cover_no_data() {
        let title = "Outer iterations per step against rho: double_dam_break_128k (128,000 \
                     particles), chebyshev:rho=adaptive,gate=2, first 80 steps";
        let series: Vec<Series> = (0..8)
            .map(|k| {
                let mut points: Vec<(f64, f64)> = (0..5)
                    .map(|i| ((10 * i + k) as f64, ((3 * k + 2 * i) % 7) as f64))
                    .collect();
                if k == 0 {
                    points.extend([(44.0, 6.5), (44.0, -0.5), (0.5, 6.5)]);
                }
                Series {
                    line: false,
                    ..Series::line(format!("chebyshev:rho=0.9{k},schedule=wscg"), points)
                }
            })
            .collect();
        let chart = line_chart("clip", title, series.clone(), (false, false));
        let drawn = pixels(&chart);
        let ((w, h), ref buffer) = drawn;
        let white = |x: u32, y: u32| buffer[((y * w + x) * 3) as usize..][..3] == [255; 3];
        let band = 4;
        let edge: Vec<(u32, u32)> = (0..w)
            .flat_map(|x| (0..h).map(move |y| (x, y)))
            .filter(|&(x, y)| x < band || y < band || x >= w - band || y >= h - band)
            .filter(|&(x, y)| !white(x, y))
            .collect();
        assert!(
            edge.is_empty(),
            "drawn at the canvas' edge: {:?}",
            &edge[..edge.len().min(5)]
        );
        for (k, s) in series.iter().enumerate() {
            let markers = markers_of(&drawn, colour(k));
            assert_eq!(
                markers,
                s.points.len() + 1,
                "series {k}: markers covered or missing"
            );
        }
        let layout = Layout::of(&chart);
        assert_eq!(layout.size, (w, h));
        let inner = w - 2 * MARGIN;
        assert!(layout.title.len() > 1, "a title this long is wrapped");
        for line in &layout.title {
            assert!(
                text_width(line, layout.title_size) <= inner,
                "{line} is too wide"
            );
        }
        for row in &layout.legend {
            let used: u32 = row
                .iter()
                .map(|&k| layout.entries[k].width() + ENTRY_GAP)
                .sum();
            assert!(used - ENTRY_GAP <= inner, "a legend row is too wide");
        }
        assert_eq!(layout.legend.iter().map(Vec::len).sum::<usize>(), 8);
    }

    /// A log axis spanning 1e-7 to 1e-2 has a label at each decade, and one over 40 to
    /// 230 ms at 50, 100 and 200.
    #[test]
    fn a_log_axis_is_labelled_at_every_decade() {
        let points = vec![(40.0, 1e-7), (100.0, 3e-5), (230.0, 1e-2)];
        let chart = line_chart(
            "log",
            "Error",
            vec![Series::line("a", points)],
            (true, true),
        );
        let text = svg(&chart);
        let texts: Vec<&str> = (text.split("</text>"))
            .filter_map(|t| Some(t.rsplit_once('>')?.1.trim()))
            .collect();
        for label in [
            "1e-7", "1e-6", "1e-5", "1e-4", "1e-3", "1e-2", "50", "100", "200",
        ] {
            assert!(
                texts.contains(&label),
                "no tick label {label} among {texts:?}"
            );
        }
    }

    /// Bars with a spread get a whisker with two caps each, bars without none.
    #[test]
    fn bars_with_a_spread_have_whiskers() {
        let bars = |whisker: Option<(f64, f64)>| Chart {
            stem: "bars".into(),
            title: "Bars".into(),
            x_label: "time (ms)".into(),
            y_label: "solver".into(),
            body: Body::Bars(
                ["a", "b", "c"]
                    .iter()
                    .map(|&label| Bar {
                        label: label.into(),
                        value: 10.0,
                        whisker,
                    })
                    .collect(),
            ),
        };
        let RGBColor(r, g, b) = WHISKER;
        let stroke = format!("stroke=\"#{r:02X}{g:02X}{b:02X}\"");
        assert_eq!(svg(&bars(Some((9.0, 12.0)))).matches(&stroke).count(), 9);
        assert_eq!(svg(&bars(None)).matches(&stroke).count(), 0);
    }
}
