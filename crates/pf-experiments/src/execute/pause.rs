//! A pause between steps for shared machines: while the file named by `PFBENCH_PAUSE_FILE`
//! exists, no new step starts. Every figure times steps, so a pause costs no figure more than
//! the cold caches of the first step after it; Ctrl-C still ends a paused run.

use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::Duration;

use super::interrupt::interrupted;

/// The environment variable that names the pause file.
pub(crate) const PAUSE_FILE_VARIABLE: &str = "PFBENCH_PAUSE_FILE";

/// How often a paused run looks at the file again.
const POLL: Duration = Duration::from_millis(500);

fn pause_file() -> Option<&'static PathBuf> {
    static FILE: OnceLock<Option<PathBuf>> = OnceLock::new();
    FILE.get_or_init(|| {
        std::env::var_os(PAUSE_FILE_VARIABLE)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    })
    .as_ref()
}

/// Waits while the pause file exists (returns at once without one, or on Ctrl-C).
pub(crate) fn wait_while_paused() {
    let Some(file) = pause_file() else { return };
    while file.exists() && !interrupted() {
        std::thread::sleep(POLL);
    }
}
