//! What `pfbench run` prints at the end, read from its summary only.

use std::fmt::Write as _;
use std::path::Path;

use pf_schema::CaseSummary;

/// The run's figures in a few lines.
pub fn run_text(s: &CaseSummary, dir: &Path) -> String {
    let f = &s.figures;
    let spec = s.solver.as_ref().map_or("-", |i| i.spec.as_str());
    let mut t = String::new();
    let _ = writeln!(t, "{} with {spec}: {}", s.scene_name, s.status.name());
    let _ = writeln!(
        t,
        "  particles: {} fluid, {} boundary; {} steps, {:.4} s simulated",
        s.fluid_particles, s.boundary_particles, f.steps, f.simulated_time_s
    );
    if let Some(start) = &s.fluid_start {
        let interior = start
            .interior_density
            .map_or("no interior particle".into(), |rho| {
                format!(
                    "interior density {:.4} rho0 over {} particles",
                    rho, start.interior_particles
                )
            });
        let _ = writeln!(
            t,
            "  fluid at the start: {:.2} kg, {interior}",
            start.mass_kg
        );
    }
    let _ = writeln!(
        t,
        "  ms per step: mean {:.2}, median {:.2} (without {} warm-up steps); {:.0} ms per simulated s",
        f.mean_ms_per_step, f.median_ms_per_step, f.warmup_steps, f.ms_per_simulated_s
    );
    let _ = writeln!(
        t,
        "  split (mean ms): neighbour search {:.2}, local {:.2}, global {:.2}, other {:.2}",
        f.mean_neighbour_ms, f.mean_local_ms, f.mean_global_ms, f.mean_other_ms
    );
    if f.mean_cpu_ms_per_step.is_finite() {
        let _ = writeln!(
            t,
            "  CPU time of the process (mean ms per step, every thread): {:.2}; neighbour search {:.2}, local {:.2}, global {:.2}",
            f.mean_cpu_ms_per_step,
            f.mean_neighbour_cpu_ms,
            f.mean_local_cpu_ms,
            f.mean_global_cpu_ms
        );
    }
    let _ = writeln!(
        t,
        "  outer iterations per step {:.2} ({} steps at K_max), inner {:.2}",
        f.outer_iterations_per_step, f.steps_at_max_iterations, f.inner_iterations_per_step
    );
    let _ = writeln!(
        t,
        "  density error: mean {:.4}%, max {:.4}%; max speed {:.3} m/s; escaped {}",
        100.0 * f.density_error_mean,
        100.0 * f.density_error_max,
        f.max_speed_m_s,
        f.max_escaped
    );
    if let Some(rss) = s.peak_rss_mib {
        let _ = writeln!(t, "  peak memory {rss:.1} MiB");
    }
    let _ = writeln!(t, "  wrote {}/steps.csv and summary.json", dir.display());
    t
}
