//! `pfbench diff`'s printed table: per configuration the old and new median ms per step,
//! their ratio with its interval and the verdict, and what changed besides the time.

use pf_schema::{DiffReport, DiffRow, DiffSide, DiffVerdict as Verdict};

/// How a verdict prints.
fn verdict_text(v: Verdict) -> &'static str {
    match v {
        Verdict::Faster => "faster",
        Verdict::Slower => "slower",
        Verdict::Same => "same within noise",
        Verdict::OneTrial => "one trial: no verdict",
    }
}

/// `12.3 [11.9, 12.8] (3)`: median, interval, trials.
fn timing(s: &DiffSide) -> String {
    match s.trials {
        1 => format!("{:.1} (1)", s.ms_per_step),
        n => format!(
            "{:.1} [{:.1}, {:.1}] ({n})",
            s.ms_per_step, s.ms_low, s.ms_high
        ),
    }
}

/// `a -> b`, or `a` when both print the same.
fn change(a: String, b: String) -> String {
    match a == b {
        true => a,
        false => format!("{a} -> {b}"),
    }
}

/// The artifacts of a side, `none` for none.
fn artifacts(s: &DiffSide) -> String {
    match s.artifacts.is_empty() {
        true => "none".to_string(),
        false => s.artifacts.join("; "),
    }
}

/// A share in percent, `-` where it was not measured.
fn percent(share: f64) -> String {
    match share.is_finite() {
        true => format!("{:.3}%", 100.0 * share),
        false => "-".to_string(),
    }
}

fn row_line(r: &DiffRow) -> String {
    let (o, n) = (&r.old, &r.new);
    format!(
        "| {} | `{}` | {} | {} | {} | {:.3} [{:.3}, {:.3}] | {} | {} | {} | {} | {} |\n",
        r.scene,
        r.solver,
        r.setting,
        timing(o),
        timing(n),
        r.ratio,
        r.ratio_low,
        r.ratio_high,
        verdict_text(r.verdict),
        change(
            format!("{:.2}", o.outer_iterations_per_step),
            format!("{:.2}", n.outer_iterations_per_step)
        ),
        change(
            o.steps_at_max_iterations.to_string(),
            n.steps_at_max_iterations.to_string()
        ),
        change(percent(o.density_error_mean), percent(n.density_error_mean)),
        change(artifacts(o), artifacts(n)),
    )
}

/// The whole printout: where each report comes from, the rows, and the unmatched ones.
pub fn diff_markdown(d: &DiffReport) -> String {
    let (a, b) = (&d.old_metadata, &d.new_metadata);
    let mut out = format!(
        "# {} -> {}\n\nold: commit {}, {} ({} threads), {}\nnew: commit {}, {} ({} threads), {}\n\n",
        d.old, d.new, a.commit, a.cpu, a.threads, a.date, b.commit, b.cpu, b.threads, b.date
    );
    if d.machines_differ() {
        out.push_str("The two were measured on different CPU models or thread counts: their timings are not comparable, and the verdicts say only what the numbers do.\n\n");
    }
    out.push_str("ms per step: median over trials [bootstrap 95% interval of the median] (trials); ratio new / old [from the two intervals]. A verdict needs at least two trials on each side.\n\n");
    out.push_str(&format!("| scene | solver | {} | old ms/step | new ms/step | ratio | verdict | outer it./step | steps at K_max | density error (mean) | artifacts |\n", d.setting));
    out.push_str("|---|---|---:|---:|---:|---:|---|---:|---:|---:|---|\n");
    for r in &d.rows {
        out.push_str(&row_line(r));
    }
    for (side, keys) in [("old", &d.only_old), ("new", &d.only_new)] {
        if !keys.is_empty() {
            out.push_str(&format!("\nOnly in the {side} report ({}):\n", keys.len()));
            out.push_str(&by_scene(keys));
        }
    }
    out
}

/// Unmatched rows (`scene solver setting=value`) as a line per scene: `- scene: solver tau=T, ...`.
fn by_scene(keys: &[String]) -> String {
    let mut scenes: Vec<(&str, Vec<&str>)> = Vec::new();
    for key in keys {
        let (scene, rest) = key.split_once(' ').unwrap_or((key, ""));
        match scenes.iter_mut().find(|(s, _)| *s == scene) {
            Some((_, rows)) => rows.push(rest),
            None => scenes.push((scene, vec![rest])),
        }
    }
    scenes
        .iter()
        .map(|(scene, rows)| format!("- {scene}: {}\n", rows.join(", ")))
        .collect()
}
