//! A run cut into windows of simulated time (docs/design.md §5): per window the cost, the
//! iterations, the steps at `K_max`, the density error, escapes, the walls' contacts and the
//! largest speed, so
//! a whole run shows where solvers differ.

use pf_schema::Phase;
use pf_schema::StepOutcome;
use pf_schema::StepRow;
use pf_schema::mean;

/// The windows `[k w, (k+1) w)` of `rows` by the simulated time at each step's start, in
/// order; windows without steps are left out.
pub(crate) fn phases(rows: &[StepRow], window_s: f64) -> Vec<Phase> {
    if window_s.is_nan() || window_s <= 0.0 || rows.is_empty() {
        return Vec::new();
    }
    let window_of =
        |r: &StepRow| (((r.time_s - r.h_s) / window_s).max(0.0) + 1e-9).floor() as usize;
    let last = rows.iter().map(window_of).max().unwrap_or(0);
    (0..=last)
        .filter_map(|k| {
            let steps: Vec<&StepRow> = rows.iter().filter(|r| window_of(r) == k).collect();
            (!steps.is_empty()).then(|| Phase {
                start_s: k as f64 * window_s,
                end_s: (k + 1) as f64 * window_s,
                steps: steps.len(),
                mean_ms_per_step: mean(steps.iter().map(|r| r.total_ms)),
                outer_iterations_per_step: mean(steps.iter().map(|r| r.outer_iterations as f64)),
                steps_at_max_iterations: steps
                    .iter()
                    .filter(|r| r.status == StepOutcome::MaxIterations)
                    .count(),
                density_error_mean: mean(steps.iter().map(|r| r.density_error_mean)),
                max_escaped: steps.iter().map(|r| r.escaped).max().unwrap_or(0),
                wall_contacts: steps.iter().map(|r| r.wall_contacts).sum(),
                max_speed_m_s: steps.iter().map(|r| r.max_speed_m_s).fold(0.0, f64::max),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(step: usize, h: f64, ms: f64, outer: usize) -> StepRow {
        StepRow {
            max_speed_m_s: step as f64,
            ..StepRow {
                step,
                time_s: h * step as f64,
                h_s: h,
                total_ms: ms,
                local_ms: ms,
                outer_iterations: outer,
                inner_iterations: outer,
                ..StepRow::default()
            }
        }
    }

    #[test]
    fn steps_fall_into_the_window_they_start_in() {
        // 0.1 s steps: steps 1-3 start in [0, 0.25), 4-5 in [0.25, 0.5), 6 in [0.5, 0.75).
        let rows: Vec<StepRow> = (1..=6).map(|k| row(k, 0.1, 10.0 * k as f64, k)).collect();
        let p = phases(&rows, 0.25);
        assert_eq!(p.iter().map(|p| p.steps).collect::<Vec<_>>(), [3, 2, 1]);
        assert_eq!(p[0].mean_ms_per_step, 20.0);
        assert_eq!(p[1].outer_iterations_per_step, 4.5);
        assert_eq!(p[2].max_speed_m_s, 6.0);
        assert_eq!((p[2].start_s, p[2].end_s), (0.5, 0.75));
        assert!(phases(&rows, 0.0).is_empty());
    }
}
