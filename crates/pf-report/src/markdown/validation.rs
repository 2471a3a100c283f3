//! `validate.md`: the gauges of SPHERIC test 2 against the experiment, a table per particle
//! radius (solver x gauge: RMS height error and arrival), then the resolution study: the
//! error's order against the experiment, and the solutions' order against each other.

use std::fmt::Write;

use super::numbers::{fixed, thousands};
use pf_schema::{ValidationReport, ValidationRun};

/// The whole of `validate.md`.
pub fn validation_markdown(report: &ValidationReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# SPHERIC test 2 against the experiment\n\nScene `{}`, record `{}`, 0-{} s from the \
         gate's release. Per gauge: the RMS of simulated minus measured water height over the \
         record's samples (m, and as a share of the record's peak at that gauge), and the first \
         wave's arrival, the first time the height rises {} m above its lowest value before \
         (s; simulated minus measured in brackets).\n",
        report.scene, report.record, report.duration_s, report.arrival_rise_m
    );
    let _ = writeln!(
        s,
        "| gauge | x (m) | measured arrival (s) | measured peak (m) |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|");
    for g in &report.gauges {
        let _ = writeln!(
            s,
            "| {} | {:.3} | {} | {:.3} |",
            g.name,
            g.x,
            fixed(g.arrival_s, 3, "-"),
            g.peak_m
        );
    }
    let mut radii: Vec<f64> = report.runs.iter().map(|r| r.particle_radius).collect();
    radii.dedup();
    for radius in radii {
        let runs: Vec<&ValidationRun> = report
            .runs
            .iter()
            .filter(|r| r.particle_radius == radius)
            .collect();
        radius_table(&mut s, report, radius, &runs);
    }
    orders_table(&mut s, report);
    richardson_table(&mut s, report);
    s
}

/// The table of one particle radius: a row per solver.
fn radius_table(s: &mut String, report: &ValidationReport, radius: f64, runs: &[&ValidationRun]) {
    let particles = runs.first().map_or(0, |r| r.fluid_particles);
    let _ = writeln!(
        s,
        "\n## r = {} mm ({} fluid particles)\n",
        1e3 * radius,
        thousands(particles)
    );
    let mut header = "| solver | ended | ms/step | steps |".to_string();
    let mut rule = "|---|---|---:|---:|".to_string();
    for g in &report.gauges {
        let _ = write!(
            header,
            " {} RMS (m, of peak) | {} arrival (s) |",
            g.name, g.name
        );
        rule.push_str("---:|---:|");
    }
    let _ = writeln!(s, "{header}\n{rule}");
    for r in runs {
        let ended = match &r.message {
            Some(m) => format!("{} at {:.2} s: {m}", r.status.name(), r.simulated_s),
            None => r.status.name().to_string(),
        };
        let _ = write!(
            s,
            "| `{}` | {ended} | {:.1} | {} |",
            r.solver, r.figures.mean_ms_per_step, r.figures.steps
        );
        for e in &r.gauges {
            let _ = write!(
                s,
                " {:.3} ({:.0}%) | {} ({}) |",
                e.rms_m,
                100.0 * e.rms_of_peak,
                fixed(e.arrival_s, 3, "-"),
                e.arrival_error_s.map_or("-".into(), |d| format!("{d:+.3}"))
            );
        }
        let _ = writeln!(s);
    }
}

/// The resolution study: per solver and gauge, the observed order of the RMS error.
fn orders_table(s: &mut String, report: &ValidationReport) {
    if report.orders.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "\n## Resolution study\n\nThe observed order p of the RMS height error, `e ~ C r^p` \
         fitted over the radii run (least squares on log e against log r; p > 0: the error \
         shrinks with the radius).\n"
    );
    let _ = writeln!(s, "| solver | gauge | order p |");
    let _ = writeln!(s, "|---|---|---:|");
    for o in &report.orders {
        let _ = writeln!(
            s,
            "| `{}` | {} | {} |",
            o.solver,
            o.gauge,
            fixed(o.order, 2, "-")
        );
    }
}

/// The solutions against each other: per solver, gauge and three successive radii, the two
/// differences, their order and the extrapolated heights' distance from the record.
fn richardson_table(s: &mut String, report: &ValidationReport) {
    if report.richardson.is_empty() {
        return;
    }
    let _ = writeln!(
        s,
        "\nThe solutions against each other (Richardson, docs/design.md eq. 5.10a, 5.10b): for \
         three successive radii a > b > c, the RMS differences d_ab and d_bc of their heights \
         over the compared time, the order p at which `h_r = h + C r^p` gives that ratio (none \
         where the differences do not shrink), and the RMS of the heights extrapolated to r = 0 \
         from b and c against the record (m, and of its peak).\n"
    );
    let _ = writeln!(
        s,
        "| solver | gauge | radii (mm) | d_ab (m) | d_bc (m) | order p | extrapolated RMS (m, of peak) |"
    );
    let _ = writeln!(s, "|---|---|---|---:|---:|---:|---:|");
    for o in &report.richardson {
        let radii: Vec<String> = o.radii.iter().map(|r| format!("{}", 1e3 * r)).collect();
        let peak = report
            .gauges
            .iter()
            .find(|g| g.name == o.gauge)
            .map(|g| g.peak_m);
        let extrapolated = match (o.extrapolated_rms_m, peak) {
            (Some(e), Some(p)) => format!("{e:.3} ({:.0}%)", 100.0 * e / p),
            _ => "-".to_string(),
        };
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {:.4} | {:.4} | {} | {extrapolated} |",
            o.solver,
            o.gauge,
            radii.join(", "),
            o.differences_m[0],
            o.differences_m[1],
            fixed(o.order, 2, "-")
        );
    }
}
