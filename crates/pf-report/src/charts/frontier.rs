//! The stability frontiers' charts, from the report alone: per axis, each solver's largest
//! stable value as a bar, its bracket as the whisker.

use super::super::chart::{Bar, Body, Chart};
use pf_schema::{FrontierAxis, FrontierReport};

/// One bar chart per axis (the first search of each line; lines without a bracket or
/// stable to the hard end are drawn at their end value, without a whisker).
pub fn frontier_charts(report: &FrontierReport) -> Vec<Chart> {
    report
        .axes
        .iter()
        .map(|axis| axis_chart(report, axis))
        .collect()
}

fn axis_chart(report: &FrontierReport, axis: &FrontierAxis) -> Chart {
    let bars = report
        .frontiers
        .iter()
        .filter(|f| f.axis == axis.name && f.repeat == 0)
        .filter_map(|f| {
            let edge = &f.unstable;
            let (value, whisker) = match (edge.kind.as_str(), edge.below, edge.at) {
                ("found", Some(b), Some(a)) => (b, Some((b.min(a), b.max(a)))),
                ("beyond_hard_end", _, _) => (axis.hard, None),
                _ => return None,
            };
            Some(Bar {
                label: format!("{} ({})", f.solver, f.formulation),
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
