//! `pfbench diff OLD NEW`: two reports of one experiment matched row by row (scene, solver
//! and a setting the experiment names), each row's timing ratio with the interval its
//! trials' noise allows and a verdict, beside the changes in outer iterations, density
//! error and artifacts (docs/design.md §5.11). Nothing is rerun. Each experiment that
//! defines a diff lists its rows as [`Keyed`]; the matching and the verdicts are here.

use std::collections::{BTreeMap, BTreeSet};

use pf_schema::Metadata;
use pf_schema::Spread;
use pf_schema::{DiffReport, DiffRow, DiffSide, DiffVerdict as Verdict};

/// One configuration of a report as a diff sees it.
pub struct Keyed {
    /// Scene name.
    pub scene: String,
    /// Solver spec.
    pub solver: String,
    /// The rest of the key, as printed (`1e-3`).
    pub setting: String,
    /// Its figures.
    pub side: DiffSide,
}

impl Keyed {
    /// The key as the report prints it: `scene solver name=setting`.
    fn key(&self, name: &str) -> String {
        format!("{} {} {name}={}", self.scene, self.solver, self.setting)
    }
}

/// A side's timing: the median over trials with its bootstrap interval, or `mean_ms` alone
/// (one trial) where no spread was recorded.
pub(crate) fn timing(spread: Option<&Spread>, mean_ms: f64) -> (f64, f64, f64, usize) {
    spread.map_or((mean_ms, mean_ms, mean_ms, 1), |s| {
        (s.median, s.ci_low, s.ci_high, s.values.len())
    })
}

/// A report's side of its rows, with its metadata.
pub struct Sides {
    /// The rows, in the report's order.
    pub rows: Vec<Keyed>,
    /// How the report was made.
    pub metadata: Metadata,
}

/// Matches the rows of `old` and `new` by their key; `setting` names the key's last part.
pub fn match_rows(setting: &str, old: Sides, new: Sides) -> DiffReport {
    let old_keys: BTreeMap<String, &Keyed> = old.rows.iter().map(|k| (k.key(setting), k)).collect();
    let new_keys: BTreeSet<String> = new.rows.iter().map(|k| k.key(setting)).collect();
    let rows = new
        .rows
        .iter()
        .filter_map(|n| old_keys.get(&n.key(setting)).map(|o| row(o, n)))
        .collect();
    let only = |rows: &[Keyed], other: &dyn Fn(&str) -> bool| -> Vec<String> {
        rows.iter()
            .map(|k| k.key(setting))
            .filter(|k| !other(k))
            .collect()
    };
    DiffReport {
        setting: setting.to_string(),
        old: String::new(),
        new: String::new(),
        old_metadata: old.metadata,
        new_metadata: new.metadata,
        only_old: only(&old.rows, &|k| new_keys.contains(k)),
        only_new: only(&new.rows, &|k| old_keys.contains_key(k)),
        rows,
    }
}

/// The row of one configuration: the ratio new / old of the medians, its interval from the
/// two bootstrap intervals (new low / old high to new high / old low), and the verdict.
fn row(old: &Keyed, new: &Keyed) -> DiffRow {
    let (o, n) = (&old.side, &new.side);
    let ratio_low = n.ms_low / o.ms_high;
    let ratio_high = n.ms_high / o.ms_low;
    let verdict = if o.trials < 2 || n.trials < 2 {
        Verdict::OneTrial
    } else if ratio_high < 1.0 {
        Verdict::Faster
    } else if ratio_low > 1.0 {
        Verdict::Slower
    } else {
        Verdict::Same
    };
    DiffRow {
        scene: new.scene.clone(),
        solver: new.solver.clone(),
        setting: new.setting.clone(),
        ratio: n.ms_per_step / o.ms_per_step,
        ratio_low,
        ratio_high,
        verdict,
        old: o.clone(),
        new: n.clone(),
    }
}
