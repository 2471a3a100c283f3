//! This machine's measured limits, the roofs a time step's phases are held against
//! (docs/design.md §5.14).

use serde::{Deserialize, Serialize};

use super::real;

/// The memory bandwidth and floating-point throughput of this machine at one thread count,
/// measured in the process of the case they bound.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MachinePeaks {
    /// Threads of the many-thread figures.
    pub threads: usize,
    /// Bytes of each of the triad's three arrays (several times the last-level cache).
    pub triad_array_bytes: u64,
    /// The triad `a = b + s c` on one thread (GB/s, 24 bytes per element; the best trial).
    #[serde(with = "real")]
    pub triad_gbs_1: f64,
    /// The triad on `threads` threads, each on its own slice (GB/s).
    #[serde(with = "real")]
    pub triad_gbs: f64,
    /// Fused multiply-adds of the vector unit (AVX2 and FMA, 4 lanes) on one thread (GFLOP/s,
    /// 2 per FMA); none where the CPU has no FMA.
    #[serde(with = "real::option")]
    pub fma_gflops_1: Option<f64>,
    /// The same on `threads` threads (GFLOP/s).
    #[serde(with = "real::option")]
    pub fma_gflops: Option<f64>,
    /// The same arithmetic as this build compiles it for any x86-64 (a multiply and an add,
    /// 2 lanes): the roof of pfbench's own loops, on one thread (GFLOP/s).
    #[serde(with = "real")]
    pub portable_gflops_1: f64,
    /// The same on `threads` threads (GFLOP/s).
    #[serde(with = "real")]
    pub portable_gflops: f64,
}
