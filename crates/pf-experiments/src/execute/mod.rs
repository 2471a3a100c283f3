//! Running cases (docs/design.md §7): the step loop, one case alone from its description,
//! and the runner that takes a plan's cases in order with progress, Ctrl-C and failures.

pub(crate) mod bank_log;
pub(crate) mod case;
pub(crate) mod gauge_log;
pub(crate) mod groups;
pub(crate) mod interrupt;
pub(crate) mod machine_peaks;
pub(crate) mod measured;
pub(crate) mod observed_step;
pub(crate) mod observer;
pub(crate) mod pause;
pub(crate) mod perf_counts;
pub(crate) mod progress;
pub(crate) mod recorder;
pub(crate) mod runner;
pub(crate) mod scene;
pub(crate) mod search_bound;
pub(crate) mod simulate;
pub(crate) mod solver;
pub(crate) mod work;
