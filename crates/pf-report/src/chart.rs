//! Charts of the experiments (plotters, text from the embedded DejaVu font): line and point
//! series on linear or log axes, or labelled bars; each drawn to a PNG and an SVG of the
//! same name. Charts are built from the reports' JSON only, so `pfbench plot` can redraw them.

use std::ops::Range;
use std::path::{Path, PathBuf};

use anyhow::{Result, anyhow};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::font::register_font;
use pf_schema::output::files::{rename_into_place, temporary_beside, write_atomic};

/// Size of the PNG and SVG (pixels).
pub const CHART_SIZE: (u32, u32) = (960, 600);

/// Points above which a series is dense: a line without markers, one pixel wide.
const DENSE_SERIES: usize = 40;

/// One named series of `(x, y)` points, drawn as a line with markers.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend entry.
    pub name: String,
    /// The points, in drawing order; non-finite ones (and non-positive ones on a log axis)
    /// are left out.
    pub points: Vec<(f64, f64)>,
    /// Draw the segments between points (else markers only).
    pub line: bool,
    /// Horizontal error bars `(x_low, x_high, y)`, drawn in the series' colour.
    pub x_bars: Vec<(f64, f64, f64)>,
}

/// A point to mark, with its label.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// Where.
    pub at: (f64, f64),
    /// The label beside it.
    pub label: String,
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
    /// One labelled bar per entry, its value written above it.
    Bars(Vec<(String, f64)>),
    /// A table of coloured cells (a heat map of categories), with a legend.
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
fn colour(k: usize) -> RGBColor {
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

/// Writes `chart` to `dir/<stem>.png` and `dir/<stem>.svg`, each atomically (drawn to a
/// temporary file or string, then moved into place); returns both paths.
pub fn write_chart(dir: &Path, chart: &Chart) -> Result<[PathBuf; 2]> {
    let png = dir.join(format!("{}.png", chart.stem));
    let svg = dir.join(format!("{}.svg", chart.stem));
    let size = match &chart.body {
        Body::Matrix { rows, columns, .. } => matrix_size(rows.len(), columns.len()),
        _ => CHART_SIZE,
    };
    let png_tmp = temporary_beside(&png);
    {
        let root = BitMapBackend::new(&png_tmp, size).into_drawing_area();
        draw_chart(&root, chart)?;
        root.present()
            .map_err(|e| anyhow!("{}: cannot write: {e}", png_tmp.display()))?;
    }
    rename_into_place(&png_tmp, &png)?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        draw_chart(&root, chart)?;
        root.present()
            .map_err(|e| anyhow!("{}: cannot draw: {e}", svg.display()))?;
    }
    write_atomic(&svg, text.as_bytes())?;
    Ok([png, svg])
}

fn drawing_error<E>(e: DrawingAreaErrorKind<E>) -> anyhow::Error
where
    E: std::error::Error + Send + Sync,
{
    anyhow!("drawing failed: {e:?}")
}

/// Draws `chart` onto `area`.
pub fn draw_chart<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, chart: &Chart) -> Result<()> {
    register_font();
    area.fill(&WHITE).map_err(drawing_error)?;
    match &chart.body {
        Body::Bars(bars) => draw_bars(area, chart, bars),
        Body::Matrix {
            rows,
            columns,
            cells,
            legend,
        } => draw_matrix(area, chart, rows, columns, cells, legend),
        Body::Series {
            series,
            x_log,
            y_log,
            mark,
        } => {
            let keep = |(x, y): &(f64, f64)| {
                x.is_finite() && y.is_finite() && (!x_log || *x > 0.0) && (!y_log || *y > 0.0)
            };
            let bar_kept = |&(lo, hi, y): &(f64, f64, f64)| keep(&(lo, y)) && keep(&(hi, y));
            let series: Vec<Series> = series
                .iter()
                .map(|s| Series {
                    points: s.points.iter().copied().filter(keep).collect(),
                    x_bars: s.x_bars.iter().copied().filter(bar_kept).collect(),
                    ..s.clone()
                })
                .collect();
            let all = || series.iter().flat_map(|s| s.points.iter());
            let xr = padded(all().map(|p| p.0), *x_log);
            let yr = padded(all().map(|p| p.1), *y_log);
            match (x_log, y_log) {
                (false, false) => draw_series(area, chart, &series, mark, xr, yr),
                (true, false) => draw_series(area, chart, &series, mark, xr.log_scale(), yr),
                (false, true) => draw_series(area, chart, &series, mark, xr, yr.log_scale()),
                (true, true) => {
                    draw_series(area, chart, &series, mark, xr.log_scale(), yr.log_scale())
                }
            }
        }
    }
}

/// The range of `values` with a margin (a factor on a log axis); a unit range for none.
fn padded(values: impl Iterator<Item = f64>, log: bool) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return if log { 0.1..10.0 } else { 0.0..1.0 };
    }
    if log {
        let (lo, hi) = if hi / lo < 1.5 {
            (lo / 1.5, hi * 1.5)
        } else {
            (lo, hi)
        };
        lo / 1.25..hi * 1.25
    } else {
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        lo - 0.06 * span..hi + 0.06 * span
    }
}

/// A tick label: at most four significant digits, exponent form for very large or small.
fn short(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-2..1e5).contains(&a) {
        let text = format!("{v:.1e}");
        text.replace(".0e", "e")
    } else {
        let text = format!("{v:.4}");
        let text = text.trim_end_matches('0').trim_end_matches('.');
        if text == "-0" {
            "0".into()
        } else {
            text.to_string()
        }
    }
}

fn draw_series<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    series: &[Series],
    mark: &Option<Mark>,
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
        .caption(&chart.title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(x, y)
        .map_err(drawing_error)?;
    ctx.configure_mesh()
        .x_labels(10)
        .y_labels(10)
        .x_label_formatter(&|v| short(*v))
        .y_label_formatter(&|v| short(*v))
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(drawing_error)?;
    for (k, s) in series.iter().enumerate() {
        let c = colour(k);
        let bars = s
            .x_bars
            .iter()
            .map(|&(lo, hi, y)| PathElement::new(vec![(lo, y), (hi, y)], c.stroke_width(2)));
        ctx.draw_series(bars).map_err(drawing_error)?;
        let dense = s.points.len() > DENSE_SERIES;
        if s.line {
            // A thick polyline is stroked with miter joins, whose spikes at the sharp turns
            // of a dense zigzag reach far outside the chart (plotters issue #549): dense
            // lines are drawn one pixel wide, which has no joins.
            let width = if dense { 1 } else { 2 };
            ctx.draw_series(LineSeries::new(
                s.points.iter().copied(),
                c.stroke_width(width),
            ))
            .map_err(drawing_error)?;
        }
        let markers = if s.line && dense {
            Vec::new()
        } else {
            s.points.clone()
        };
        ctx.draw_series(markers.into_iter().map(|p| Circle::new(p, 4, c.filled())))
            .map_err(drawing_error)?
            .label(&s.name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3)));
    }
    if let Some(m) = mark {
        ctx.draw_series(std::iter::once(Cross::new(m.at, 9, BLACK.stroke_width(2))))
            .map_err(drawing_error)?;
        ctx.draw_series(std::iter::once(Text::new(
            m.label.clone(),
            m.at,
            ("sans-serif", 16).into_font().color(&BLACK),
        )))
        .map_err(drawing_error)?;
    }
    if series.iter().any(|s| !s.name.is_empty()) {
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .label_font(("sans-serif", 15))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(drawing_error)?;
    }
    Ok(())
}

fn draw_bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    bars: &[(String, f64)],
) -> Result<()> {
    let top = bars
        .iter()
        .map(|b| b.1)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let n = bars.len().max(1);
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(78)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, 0.0..(top * 1.15).max(1e-9))
        .map_err(drawing_error)?;
    let label = |x: &f64| {
        let k = x.round();
        if (x - k).abs() < 1e-6 && k >= 0.0 {
            bars.get(k as usize)
                .map(|b| b.0.clone())
                .unwrap_or_default()
        } else {
            String::new()
        }
    };
    ctx.configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&label)
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(drawing_error)?;
    for (k, (_, value)) in bars.iter().enumerate() {
        if !value.is_finite() {
            continue;
        }
        let x = k as f64;
        ctx.draw_series(std::iter::once(Rectangle::new(
            [(x - 0.35, 0.0), (x + 0.35, *value)],
            colour(k).filled(),
        )))
        .map_err(drawing_error)?;
        ctx.draw_series(std::iter::once(Text::new(
            format!("{value:.1}"),
            (x - 0.2, value + top * 0.05),
            ("sans-serif", 15).into_font().color(&BLACK),
        )))
        .map_err(drawing_error)?;
    }
    Ok(())
}

/// The size of a matrix chart: wide enough for its columns, tall enough for its rows.
pub fn matrix_size(rows: usize, columns: usize) -> (u32, u32) {
    let w = 300 + 110 * columns as u32;
    let h = 150 + 24 * rows as u32;
    (w.max(CHART_SIZE.0), h.max(400))
}

fn draw_matrix<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    rows: &[String],
    columns: &[String],
    cells: &[Vec<Option<usize>>],
    legend: &[(String, RGBColor)],
) -> Result<()> {
    let font = |size: u32| ("sans-serif", size).into_font().color(&BLACK);
    area.draw(&Text::new(chart.title.clone(), (16, 10), font(22)))
        .map_err(drawing_error)?;
    let (left, top, cw, ch) = (280i32, 80i32, 110i32, 24i32);
    for (c, name) in columns.iter().enumerate() {
        let x = left + c as i32 * cw + 4;
        area.draw(&Text::new(name.clone(), (x, top - 22), font(14)))
            .map_err(drawing_error)?;
    }
    for (r, name) in rows.iter().enumerate() {
        let y = top + r as i32 * ch;
        area.draw(&Text::new(name.clone(), (10, y + 5), font(14)))
            .map_err(drawing_error)?;
        for (c, cell) in cells.get(r).into_iter().flatten().enumerate() {
            let x = left + c as i32 * cw;
            let colour = cell.and_then(|k| legend.get(k)).map_or(WHITE, |l| l.1);
            area.draw(&Rectangle::new(
                [(x + 1, y + 1), (x + cw - 1, y + ch - 1)],
                colour.filled(),
            ))
            .map_err(drawing_error)?;
            if let Some((label, _)) = cell.and_then(|k| legend.get(k)) {
                area.draw(&Text::new(label.clone(), (x + 6, y + 5), font(13)))
                    .map_err(drawing_error)?;
            }
        }
    }
    let y = top + rows.len() as i32 * ch + 14;
    let mut x = 10;
    for (name, colour) in legend {
        area.draw(&Rectangle::new([(x, y), (x + 18, y + 14)], colour.filled()))
            .map_err(drawing_error)?;
        area.draw(&Text::new(name.clone(), (x + 24, y), font(14)))
            .map_err(drawing_error)?;
        x += 40 + 9 * name.len() as i32;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chart lands as its two files and nothing else: the temporary files it was drawn
    /// into were moved into place, so a reader never sees half a plot.
    #[test]
    fn a_chart_is_written_whole_and_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let chart = Chart {
            stem: "line".into(),
            title: "A line".into(),
            x_label: "x (s)".into(),
            y_label: "y (m)".into(),
            body: Body::Series {
                series: vec![Series {
                    name: "a".into(),
                    points: vec![(0.0, 1.0), (1.0, 2.0), (2.0, 1.5)],
                    line: true,
                    x_bars: Vec::new(),
                }],
                x_log: false,
                y_log: false,
                mark: None,
            },
        };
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
        let series = vec![Series {
            name: String::new(),
            points,
            line: true,
            x_bars: Vec::new(),
        }];
        let chart = Chart {
            stem: "zigzag".into(),
            title: String::new(),
            x_label: "t (s)".into(),
            y_label: "outer iterations".into(),
            body: Body::Series {
                series,
                x_log: false,
                y_log: false,
                mark: None,
            },
        };
        let (w, h) = CHART_SIZE;
        let mut pixels = vec![255u8; (w * h * 3) as usize];
        {
            register_font();
            let area = BitMapBackend::with_buffer(&mut pixels, CHART_SIZE).into_drawing_area();
            draw_chart(&area, &chart).unwrap();
            area.present().unwrap();
        }
        let RGBColor(r, g, b) = colour(0);
        let row_has_line = |y: u32| {
            (0..w).any(|x| {
                let i = ((y * w + x) * 3) as usize;
                pixels[i..i + 3] == [r, g, b]
            })
        };
        // The plotting area starts below the caption and margin; the padded y range puts
        // 100 a few pixels below its top, so the top 16 rows hold no part of the line.
        let above: Vec<u32> = (0..16).filter(|&y| row_has_line(y)).collect();
        assert!(above.is_empty(), "the line reaches rows {above:?}");
        assert!((16..h).any(row_has_line), "the line is drawn");
    }
}
