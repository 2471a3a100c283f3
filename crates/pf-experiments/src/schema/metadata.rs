//! Run metadata (docs/design.md §7): what a result needs to be compared with another
//! (commit, build, machine, threads, date).

use serde::{Deserialize, Serialize};

/// Where and how a result was produced.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metadata {
    /// `git rev-parse HEAD` at build time (`-dirty` when the sources it is built from had changes).
    pub commit: String,
    /// pfbench version.
    pub version: String,
    /// Compiler version.
    pub rustc: String,
    /// Build profile (`release` or `debug`).
    pub profile: String,
    /// Extra compiler flags (e.g. `-C target-cpu=native`), empty for none.
    pub rustflags: String,
    /// CPU model from /proc/cpuinfo.
    pub cpu: String,
    /// Logical CPUs of the machine.
    pub cpus: usize,
    /// Worker threads used.
    pub threads: usize,
    /// UTC date and time of the start of the run (RFC 3339).
    pub date: String,
}

impl Metadata {
    /// Metadata of a run on `threads` threads, starting now.
    pub fn collect(threads: usize) -> Self {
        Self {
            commit: env!("PFBENCH_GIT_COMMIT").to_string(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            rustc: env!("PFBENCH_RUSTC").to_string(),
            profile: if cfg!(debug_assertions) {
                "debug"
            } else {
                "release"
            }
            .to_string(),
            rustflags: env!("PFBENCH_RUSTFLAGS").to_string(),
            cpu: cpu_model(),
            cpus: std::thread::available_parallelism().map_or(1, |n| n.get()),
            threads,
            date: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
        }
    }

    /// Whether this binary's build (commit, compiler, profile and flags) made the result
    /// described: a resumed experiment keeps only such cases (docs/design.md §7), so that
    /// no table mixes builds.
    pub fn is_this_build(&self) -> bool {
        let this = Self::collect(self.threads);
        (&self.commit, &self.rustc, &self.profile, &self.rustflags)
            == (&this.commit, &this.rustc, &this.profile, &this.rustflags)
    }
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

/// `names` sorted, each once (the machines a set of runs was timed on).
pub fn distinct<'a>(names: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut all: Vec<&str> = names.collect();
    all.sort_unstable();
    all.dedup();
    all
}

/// Peak resident memory of this process so far (MiB), from /proc/self/status.
pub fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

/// The state of the machine around one case (docs/design.md §5): what can make a timing
/// slower than the code.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MachineState {
    /// Host name.
    pub host: String,
    /// CPU frequency governor of cpu0, if readable (e.g. `performance`, `schedutil`).
    pub governor: Option<String>,
    /// 1, 5 and 15 minute load averages before the case.
    #[serde(with = "super::real::vec")]
    pub load_before: Vec<f64>,
    /// The same after it.
    #[serde(with = "super::real::vec")]
    pub load_after: Vec<f64>,
}

impl MachineState {
    /// The state now (the `load_after` left empty until [`MachineState::finish`]).
    pub fn start() -> Self {
        Self {
            host: std::fs::read_to_string("/proc/sys/kernel/hostname")
                .map_or_else(|_| "unknown".into(), |h| h.trim().to_string()),
            governor: std::fs::read_to_string(
                "/sys/devices/system/cpu/cpu0/cpufreq/scaling_governor",
            )
            .ok()
            .map(|g| g.trim().to_string()),
            load_before: load_average(),
            load_after: Vec::new(),
        }
    }

    /// Records the load after the case.
    pub fn finish(mut self) -> Self {
        self.load_after = load_average();
        self
    }
}

/// The 1, 5 and 15 minute load averages (empty where /proc/loadavg cannot be read).
fn load_average() -> Vec<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .map(|t| {
            t.split_whitespace()
                .take(3)
                .filter_map(|v| v.parse().ok())
                .collect()
        })
        .unwrap_or_default()
}
