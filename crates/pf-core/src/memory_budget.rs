//! The memory a simulation will need, estimated from its particle counts before anything is
//! allocated, against the memory this process may still take (docs/design.md §6, Errors): a
//! scene too large for the machine is refused with the figures, never aborted mid-allocation.

use crate::setup::SetupError;

/// Resident memory of the process before a scene's particles (the binary, the thread pool,
/// the allocator), from `results/perf`'s peaks.
pub const BASE_BYTES: u64 = 10 << 20;
/// Peak bytes per fluid particle of a step with an iterative or diagonal solve: its arrays,
/// neighbour lists, projections and system buffers, from `results/perf`'s peaks (1,045 to
/// 1,468 bytes per fluid particle with the boundary, 30k to 298k particles; docs/design.md
/// §5.14). A factorisation (`ldlt`) comes on top.
pub const BYTES_PER_FLUID_PARTICLE: u64 = 1_000;
/// Bytes per boundary particle: its position, weight, grid slot and sort buffers.
pub const BYTES_PER_BOUNDARY_PARTICLE: u64 = 64;

/// The estimated peak resident memory of a simulation of `fluid` and `boundary` particles
/// with a solver that keeps `solver_bytes` per fluid particle of its own (an accelerator's
/// history, [`crate::Solver::bytes_per_unknown`]).
pub fn estimated_peak_bytes(fluid: usize, boundary: usize, solver_bytes: u64) -> u64 {
    let per_fluid = BYTES_PER_FLUID_PARTICLE.saturating_add(solver_bytes);
    BASE_BYTES
        .saturating_add((fluid as u64).saturating_mul(per_fluid))
        .saturating_add((boundary as u64).saturating_mul(BYTES_PER_BOUNDARY_PARTICLE))
}

/// Memory this process may still take, and which limit sets it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Available {
    /// Bytes.
    pub bytes: u64,
    /// The limit: `the address-space limit (ulimit -v)`, `the cgroup's memory.max` or `the
    /// system's available memory`.
    pub limit: &'static str,
}

/// The tightest of the address-space limit (less the address space in use), the cgroup's
/// limit (less its use) and the system's available memory; none where none can be read.
pub fn available() -> Option<Available> {
    let limits = [
        address_space_left().map(|b| (b, "the address-space limit (ulimit -v)")),
        cgroup_left().map(|b| (b, "the cgroup's memory.max")),
        mem_available().map(|b| (b, "the system's available memory")),
    ];
    limits
        .into_iter()
        .flatten()
        .min_by_key(|(bytes, _)| *bytes)
        .map(|(bytes, limit)| Available { bytes, limit })
}

/// Refuses a simulation of `fluid` and `boundary` particles, with a solver that keeps
/// `solver_bytes` per fluid particle, whose estimated peak is more than the memory available.
pub fn check(fluid: usize, boundary: usize, solver_bytes: u64) -> Result<(), SetupError> {
    let estimate = estimated_peak_bytes(fluid, boundary, solver_bytes);
    match available() {
        Some(a) if estimate > a.bytes => Err(SetupError::MemoryBudget {
            fluid,
            boundary,
            estimate_gib: gib(estimate),
            solver_gib: gib((fluid as u64).saturating_mul(solver_bytes)),
            available_gib: gib(a.bytes),
            limit: a.limit,
        }),
        _ => Ok(()),
    }
}

fn gib(bytes: u64) -> f64 {
    bytes as f64 / f64::from(1u32 << 30)
}

/// `RLIMIT_AS` less the address space this process maps now (`/proc/self/statm`).
fn address_space_left() -> Option<u64> {
    let mut limit = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit writes the one struct it is given.
    if unsafe { libc::getrlimit(libc::RLIMIT_AS, &mut limit) } != 0
        || limit.rlim_cur == libc::RLIM_INFINITY
    {
        return None;
    }
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().next()?.parse().ok()?;
    // SAFETY: sysconf has no preconditions.
    let page = u64::try_from(unsafe { libc::sysconf(libc::_SC_PAGESIZE) }).ok()?;
    Some(limit.rlim_cur.saturating_sub(pages * page))
}

/// The cgroup (v2) limit less its current use, where the process has a limited cgroup.
fn cgroup_left() -> Option<u64> {
    let read = |file: &str| std::fs::read_to_string(format!("/sys/fs/cgroup/{file}")).ok();
    let max: u64 = read("memory.max")?.trim().parse().ok()?;
    let current: u64 = read("memory.current")?.trim().parse().ok()?;
    Some(max.saturating_sub(current))
}

/// `MemAvailable` of `/proc/meminfo`.
fn mem_available() -> Option<u64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_grows_with_the_particles_and_this_machine_has_some_memory() {
        assert_eq!(estimated_peak_bytes(0, 0, 0), BASE_BYTES);
        assert!(estimated_peak_bytes(2, 1, 0) > estimated_peak_bytes(1, 1, 0));
        assert!(estimated_peak_bytes(1, 2, 0) > estimated_peak_bytes(1, 1, 0));
        assert!(estimated_peak_bytes(1, 1, 8) > estimated_peak_bytes(1, 1, 0));
        let a = available().expect("Linux gives /proc/meminfo");
        assert!(a.bytes > 0, "{a:?}");
        assert!(check(1000, 1000, 0).is_ok());
        // A billion particles need about a terabyte.
        let err = check(1_000_000_000, 0, 0).unwrap_err().to_string();
        assert!(err.contains("GiB") && !err.contains("solver"), "{err}");
        let err = check(1_000_000_000, 0, 1000).unwrap_err().to_string();
        assert!(err.contains("931.3 GiB of them the solver's own"), "{err}");
    }
}
