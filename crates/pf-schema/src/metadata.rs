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
    /// Share of the machine's CPU time that the hypervisor stole during the case (0-1, from
    /// /proc/stat): on a shared VM a case timed under steal is slower by about that share.
    /// None where /proc/stat cannot be read, and in results written before it was recorded.
    #[serde(default, with = "super::real::option")]
    pub steal: Option<f64>,
    /// The CPU time counters at the start of the case (not written).
    #[serde(skip)]
    ticks_before: Option<CpuTicks>,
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
            steal: None,
            ticks_before: CpuTicks::now(),
        }
    }

    /// Records the load after the case and the share of CPU time stolen since the start.
    pub fn finish(mut self) -> Self {
        self.load_after = load_average();
        self.steal = CpuTicks::now()
            .zip(self.ticks_before.take())
            .and_then(|(after, before)| after.steal_since(&before));
        self
    }
}

/// The machine's cumulative CPU time, all CPUs (the `cpu` line of /proc/stat, in ticks).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct CpuTicks {
    /// Ticks stolen by the hypervisor.
    steal: u64,
    /// Every tick: user, nice, system, idle, iowait, irq, softirq and steal (guest time is
    /// counted in user already).
    total: u64,
}

impl CpuTicks {
    /// The counters now (none where /proc/stat cannot be read).
    fn now() -> Option<Self> {
        Self::parse(&std::fs::read_to_string("/proc/stat").ok()?)
    }

    /// The counters of the aggregate `cpu` line of a /proc/stat text.
    fn parse(stat: &str) -> Option<Self> {
        let line = stat.lines().find(|l| l.starts_with("cpu "))?;
        let ticks: Vec<u64> = line
            .split_whitespace()
            .skip(1)
            .take(8)
            .map(str::parse)
            .collect::<Result<_, _>>()
            .ok()?;
        (ticks.len() == 8).then(|| Self {
            steal: ticks[7],
            total: ticks.iter().sum(),
        })
    }

    /// The stolen share of the CPU time between `before` and these counters (0 when no tick
    /// passed; none when a counter went back).
    fn steal_since(&self, before: &Self) -> Option<f64> {
        let total = self.total.checked_sub(before.total)?;
        let steal = self.steal.checked_sub(before.steal)?;
        Some(if total == 0 {
            0.0
        } else {
            steal as f64 / total as f64
        })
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

#[cfg(test)]
mod tests {
    use super::*;

    const BEFORE: &str =
        "cpu  5786716 2447 206999 693746 4154 0 2226 178316 0 0\ncpu0 1 2 3 4 5 6 7 8 0 0\n";
    const AFTER: &str =
        "cpu  5786956 2447 207009 693766 4154 0 2236 178416 0 0\ncpu0 1 2 3 4 5 6 7 8 0 0\n";

    #[test]
    fn the_stolen_share_is_the_steal_ticks_over_every_tick_between_two_readings() {
        let before = CpuTicks::parse(BEFORE).unwrap();
        let after = CpuTicks::parse(AFTER).unwrap();
        // 240 user + 10 system + 20 idle + 10 softirq + 100 steal = 380 ticks.
        assert_eq!(after.total - before.total, 380);
        assert_eq!(after.steal_since(&before), Some(100.0 / 380.0));
        assert_eq!(before.steal_since(&before), Some(0.0), "no tick passed");
        assert_eq!(before.steal_since(&after), None, "counters went back");
    }

    #[test]
    fn a_stat_text_without_a_whole_cpu_line_gives_no_counters() {
        assert_eq!(CpuTicks::parse("cpu0 1 2 3 4 5 6 7 8\n"), None);
        assert_eq!(CpuTicks::parse("cpu  1 2 3 4 5\n"), None);
        assert_eq!(CpuTicks::parse("cpu  1 2 x 4 5 6 7 8\n"), None);
    }

    #[test]
    fn a_case_records_a_share_between_zero_and_one_where_proc_stat_exists() {
        let state = MachineState::start().finish();
        if std::path::Path::new("/proc/stat").exists() {
            let steal = state.steal.expect("steal recorded");
            assert!((0.0..=1.0).contains(&steal), "{steal}");
        }
    }
}
