//! The neighbour search's bound, measured in the process of the case it bounds (docs/design.md
//! §5.14): the rate of a sort and a gather of the same sizes as the search's, without its
//! distance tests, its lists or its grid: a counting sort of the fluid's records (`x, v, t,
//! s` and the id) by cell, on one thread as the search's sort runs, then, on the pool, a
//! gather that reads as many candidate positions per particle as the search tests, from a
//! contiguous window around the particle, as the search reads its cells' runs.

use std::hint::black_box;
use std::time::Instant;

use rayon::prelude::*;

/// Trials; the best counts.
const TRIALS: usize = 5;

/// Particles per cell of the sort's keys (about a cell's share at rest density).
const PER_CELL: usize = 8;

/// Particles per parallel work item of the gather, as the search's.
const CHUNK: usize = 512;

/// The records a counting sort moves per particle.
struct Records {
    x: Vec<[f64; 3]>,
    v: Vec<[f64; 3]>,
    t: Vec<[f64; 3]>,
    s: Vec<[f64; 3]>,
    id: Vec<u32>,
}

impl Records {
    fn new(n: usize) -> Self {
        let at = |k: usize| [k as f64, 0.5 * k as f64, 1.0];
        Self {
            x: (0..n).map(at).collect(),
            v: (0..n).map(at).collect(),
            t: (0..n).map(at).collect(),
            s: (0..n).map(at).collect(),
            id: (0..n as u32).collect(),
        }
    }
}

/// Candidate pairs per second of the sort and the gather for `fluid` particles and `tested`
/// candidates per step, on `pool`'s threads (0 for no particles or candidates).
pub(crate) fn pairs_per_s(pool: &rayon::ThreadPool, fluid: usize, tested: f64) -> f64 {
    if fluid == 0 || tested < 1.0 {
        return 0.0;
    }
    let window = (tested / fluid as f64).round().max(1.0) as usize;
    let keys: Vec<u32> = (0..fluid).map(|k| (k / PER_CELL) as u32).collect();
    let (from, mut to) = (Records::new(fluid), Records::new(fluid));
    let mut counts = Vec::new();
    let (mut sort, mut gather) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..TRIALS {
        let start = Instant::now();
        counting_sort(&keys, &from, &mut to, &mut counts);
        sort = sort.min(start.elapsed().as_secs_f64());
        black_box(&to.id);
        let start = Instant::now();
        black_box(pool.install(|| gather_windows(&to.s, window)));
        gather = gather.min(start.elapsed().as_secs_f64());
    }
    (fluid * window) as f64 / (sort + gather)
}

/// A stable counting sort of `from` by `keys` into `to`: a histogram, its prefix sums, and
/// the records scattered to their slots.
fn counting_sort(keys: &[u32], from: &Records, to: &mut Records, counts: &mut Vec<usize>) {
    let cells = keys.iter().max().map_or(0, |&k| k as usize + 1);
    counts.clear();
    counts.resize(cells + 1, 0);
    for &k in keys {
        counts[k as usize + 1] += 1;
    }
    for c in 1..counts.len() {
        counts[c] += counts[c - 1];
    }
    for (i, &k) in keys.iter().enumerate() {
        let slot = counts[k as usize];
        counts[k as usize] += 1;
        to.x[slot] = from.x[i];
        to.v[slot] = from.v[i];
        to.t[slot] = from.t[i];
        to.s[slot] = from.s[i];
        to.id[slot] = from.id[i];
    }
}

/// For every point, the sum of the coordinates of the `window` points around it (a
/// contiguous run, clipped at the ends), in parallel chunks; returns the total.
fn gather_windows(points: &[[f64; 3]], window: usize) -> f64 {
    let n = points.len();
    let window = window.min(n);
    (0..n)
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(|i| {
            let start = i.saturating_sub(window / 2).min(n - window);
            points[start..start + window]
                .iter()
                .map(|q| q[0] + q[1] + q[2])
                .sum::<f64>()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sort_orders_by_key_stably_and_the_gather_reads_each_window() {
        let keys = [2u32, 0, 2, 1, 0];
        let from = Records::new(5);
        let mut to = Records::new(5);
        counting_sort(&keys, &from, &mut to, &mut Vec::new());
        assert_eq!(to.id, vec![1, 4, 3, 0, 2]);
        assert_eq!(to.x[2], from.x[3]);
        // Points k: coordinates sum to 1.5 k + 1; windows of 3 clipped at the ends.
        let points: Vec<[f64; 3]> = (0..5).map(|k| [k as f64, 0.5 * k as f64, 1.0]).collect();
        let sums = [0.0, 0.0, 1.0, 2.0, 2.0].map(|s: f64| 3.0 * (1.5 * (s + 1.0) + 1.0));
        assert_eq!(gather_windows(&points, 3), sums.iter().sum::<f64>());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        assert!(pairs_per_s(&pool, 1000, 40_000.0) > 0.0);
        assert_eq!(pairs_per_s(&pool, 0, 10.0), 0.0);
    }
}
