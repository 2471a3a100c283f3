//! The convergence study's text: what it measured against which fixed point, and per
//! solver where its error ended and when it first fell below 1e-3 d.

use std::fmt::Write as _;

use pf_schema::ConvergenceReport;
use pf_schema::IteratePoint;

/// The error a table row reports the first crossing of (units of d).
const CROSSING_D: f64 = 1e-3;

/// `k (t ms)` of the first point below the crossing, `-` for none.
fn crossing(points: &[IteratePoint]) -> String {
    points
        .iter()
        .find(|p| p.error_d < CROSSING_D)
        .map_or("-".into(), |p| {
            format!("{} ({:.1} ms)", p.iteration, p.elapsed_ms)
        })
}

/// A paragraph on the study and a table per solver (Markdown).
pub fn convergence_markdown(r: &ConvergenceReport) -> String {
    let mut s = format!(
        "Error against run time inside step {} of `{}` ({} fluid particles), {} iterations per solver, against the fixed point X* of `{}` (tau {:e}, {} iterations, last increment {:.2e} d). The per-iteration errors are in `convergence.csv`.\n\n",
        r.step,
        r.scene_name,
        r.fluid_particles,
        r.iterations,
        r.reference.solver,
        r.reference.tau,
        r.reference.iterations,
        r.reference.last_increment_d,
    );
    s.push_str("| solver | iterations | last error (d) | its time (ms) | first below 1e-3 d: iteration (time) |\n|---|---:|---:|---:|---:|\n");
    for c in &r.curves {
        let last = c.points.last();
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {} |",
            c.solver.spec,
            c.points.len(),
            last.map_or("-".into(), |p| format!("{:.2e}", p.error_d)),
            last.map_or("-".into(), |p| format!("{:.1}", p.elapsed_ms)),
            crossing(&c.points)
        );
    }
    s
}
