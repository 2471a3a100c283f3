//! Running cases (docs/design.md §7): the step loop, one case alone from its description,
//! and the runner that takes a plan's cases in order with progress, Ctrl-C and failures.

pub mod case;
pub mod gauge_log;
pub mod groups;
pub mod interrupt;
pub mod observer;
pub mod pause;
pub mod progress;
pub mod recorder;
pub mod runner;
pub mod scene;
pub mod simulate;
pub mod solver;
pub mod work;
