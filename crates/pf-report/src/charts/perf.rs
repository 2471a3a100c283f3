//! The roofline chart of a perf report, one per thread count (docs/design.md §5.14): each
//! arithmetic phase of every scene at its attained GFLOP/s against its flops per compulsory
//! byte, a bar to its flops per gathered byte, under the machine's two roofs (the vector
//! unit's fused multiply-adds, and the arithmetic as this build compiles it), both bent by
//! the triad's bandwidth. The neighbour search, bound by its sort and gather rather than by
//! flops, is in the table only.

use super::super::chart::{Body, Chart, Series};
use pf_schema::{MachinePeaks, PerfReport};

/// The roof `min(peak, bandwidth * intensity)` over `span` (flop/byte): its three corners.
fn roof(name: String, peak: f64, bandwidth: f64, span: (f64, f64)) -> Series {
    let ridge = peak / bandwidth;
    let mut points = vec![(span.0, bandwidth * span.0)];
    if ridge > span.0 && ridge < span.1 {
        points.push((ridge, peak));
    }
    points.push((span.1, peak.min(bandwidth * span.1)));
    Series::line(name, points)
}

/// The chart of the rows of `peaks.threads` threads.
fn chart(report: &PerfReport, peaks: &MachinePeaks) -> Option<Chart> {
    let rows: Vec<_> = report
        .rows
        .iter()
        .filter(|r| r.threads == peaks.threads && !r.roofline.is_empty())
        .collect();
    let phases: Vec<&str> = rows.first()?.roofline[1..]
        .iter()
        .map(|p| p.phase.as_str())
        .collect();
    let mut series = Vec::new();
    let mut span = (f64::INFINITY, 0.0f64);
    for (k, phase) in phases.iter().enumerate() {
        let mut s = Series::line(phase.to_string(), Vec::new());
        s.line = false;
        for p in rows.iter().map(|r| &r.roofline[k + 1]) {
            let gathered = p.gflops / p.gathered_gbs;
            s.points.push((p.intensity, p.gflops));
            s.x_bars.push((
                gathered.min(p.intensity),
                gathered.max(p.intensity),
                p.gflops,
            ));
            span = (
                span.0.min(gathered).min(p.intensity),
                span.1.max(p.intensity),
            );
        }
        series.push(s);
    }
    let span = (span.0 / 2.0, (span.1 * 2.0).max(64.0));
    if let Some(fma) = peaks.fma_gflops {
        let name = format!(
            "FMA roof {fma:.0} GFLOP/s, triad {:.1} GB/s",
            peaks.triad_gbs
        );
        series.push(roof(name, fma, peaks.triad_gbs, span));
    }
    let portable = peaks.portable_gflops;
    let name = format!("this build's roof {portable:.1} GFLOP/s");
    series.push(roof(name, portable, peaks.triad_gbs, span));
    Some(Chart {
        stem: format!("roofline-{}t", peaks.threads),
        title: format!(
            "Roofline, {} thread{}: every scene's phases (bar: to the gathered traffic)",
            peaks.threads,
            if peaks.threads == 1 { "" } else { "s" }
        ),
        x_label: "flops per compulsory byte".into(),
        y_label: "attained GFLOP/s".into(),
        body: Body::Series {
            series,
            x_log: true,
            y_log: true,
            mark: None,
        },
    })
}

/// The roofline charts of the report, one per thread count with measured limits.
pub fn perf_charts(report: &PerfReport) -> Vec<Chart> {
    report
        .machine_limits
        .iter()
        .filter_map(|peaks| chart(report, peaks))
        .collect()
}
