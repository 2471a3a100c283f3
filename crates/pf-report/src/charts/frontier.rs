//! The stability frontiers' charts, from the report alone: per axis, each solver's largest
//! stable value in every repeat as a bar, its bracket as the whisker.

use super::super::chart::{Bar, Body, Chart};
use crate::frontier_lines::axis_lines;
use pf_schema::{FrontierAxis, FrontierReport};

/// One bar chart per axis: each line's reach in every repeat, its bracket the whisker
/// (a line stable to the hard end is drawn at that end, without a whisker; a noisy line's
/// label says so).
pub fn frontier_charts(report: &FrontierReport) -> Vec<Chart> {
    report
        .axes
        .iter()
        .map(|axis| axis_chart(report, axis))
        .collect()
}

fn axis_chart(report: &FrontierReport, axis: &FrontierAxis) -> Chart {
    let bars = axis_lines(report, axis)
        .iter()
        .filter_map(|line| {
            let edge = &line.first(|f| &f.unstable).unstable;
            let (value, whisker) = match (edge.kind.as_str(), edge.below, edge.at) {
                ("found", Some(b), Some(a)) => (b, Some((b.min(a), b.max(a)))),
                ("beyond_hard_end", _, _) => (axis.hard, None),
                _ => return None,
            };
            let noisy = if line.any_noisy() { ", noisy" } else { "" };
            Some(Bar {
                label: format!("{} ({}{noisy})", line.solver, line.formulation),
                value,
                whisker,
            })
        })
        .collect();
    Chart {
        stem: format!("frontier_{}", axis.name),
        title: format!("Stable up to: {}", axis.name),
        x_label: axis.what.clone(),
        y_label: "solver (formulation)".into(),
        body: Body::Bars(bars),
    }
}
