//! Thread-count independent parallel helpers: reductions over fixed-size chunks summed in a
//! fixed order, and a split of per-row and per-edge CSR buffers into disjoint mutable chunks,
//! so every gather writes only its own rows (no atomics, bitwise identical for any thread count).

use rayon::prelude::*;

/// Rows per parallel work item.
pub const ROW_CHUNK: usize = 256;

/// `sum_{i < n} f(i)`, summed per chunk of `ROW_CHUNK` and then over chunks in order.
pub fn deterministic_sum<T>(n: usize, f: impl Fn(usize) -> T + Sync) -> T
where
    T: Send + std::iter::Sum<T> + for<'a> std::iter::Sum<&'a T>,
{
    let partial: Vec<T> = (0..n.div_ceil(ROW_CHUNK))
        .into_par_iter()
        .map(|c| (c * ROW_CHUNK..((c + 1) * ROW_CHUNK).min(n)).map(&f).sum())
        .collect();
    partial.iter().sum()
}

/// `max_{i < n} f(i)` (0 for none), and whether every `f(i)` was finite.
pub fn max_and_finite(n: usize, f: impl Fn(usize) -> f64 + Sync) -> (f64, bool) {
    (0..n)
        .into_par_iter()
        .map(|i| {
            let v = f(i);
            (if v.is_finite() { v } else { 0.0 }, v.is_finite())
        })
        .reduce(|| (0.0, true), |a, b| (a.0.max(b.0), a.1 && b.1))
}

/// Calls `f(i, &mut rows[i], &mut edges[offsets[i]..offsets[i + 1]], scratch)` for every row
/// in parallel, each chunk of rows owning its slice of both buffers; `scratch` is created by
/// `init` once per work item and reused across its rows.
pub fn for_each_row_mut<A, B, S, I, F>(
    offsets: &[u32],
    rows: &mut [A],
    edges: &mut [B],
    init: I,
    f: F,
) where
    A: Send,
    B: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(usize, &mut A, &mut [B], &mut S) + Sync + Send,
{
    debug_assert_eq!(offsets.len(), rows.len() + 1);
    let mut chunks = Vec::with_capacity(rows.len().div_ceil(ROW_CHUNK));
    let (mut rows_left, mut edges_left) = (rows, edges);
    let mut first = 0;
    while !rows_left.is_empty() {
        let n = ROW_CHUNK.min(rows_left.len());
        let edge_count = (offsets[first + n] - offsets[first]) as usize;
        let (r, rest_r) = rows_left.split_at_mut(n);
        let (e, rest_e) = edges_left.split_at_mut(edge_count);
        chunks.push((first, r, e));
        rows_left = rest_r;
        edges_left = rest_e;
        first += n;
    }
    chunks
        .into_par_iter()
        .for_each_init(init, |scratch, (first, r, e)| {
            let base = offsets[first] as usize;
            for (k, row) in r.iter_mut().enumerate() {
                let i = first + k;
                let range = offsets[i] as usize - base..offsets[i + 1] as usize - base;
                f(i, row, &mut e[range], scratch);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_chunks_see_their_own_edges() {
        // 1000 rows of 0 to 4 edges each.
        let offsets: Vec<u32> = std::iter::once(0)
            .chain((0..1000u32).scan(0, |acc, i| {
                *acc += i * 7 % 5;
                Some(*acc)
            }))
            .collect();
        let n = offsets.len() - 1;
        let mut rows = vec![0usize; n];
        let mut edges = vec![usize::MAX; offsets[n] as usize];
        for_each_row_mut(
            &offsets,
            &mut rows,
            &mut edges,
            || (),
            |i, r, e, _| {
                *r = e.len();
                e.fill(i);
            },
        );
        for i in 0..n {
            assert_eq!(rows[i], (offsets[i + 1] - offsets[i]) as usize);
            assert!(
                edges[offsets[i] as usize..offsets[i + 1] as usize]
                    .iter()
                    .all(|&v| v == i)
            );
        }
    }

    #[test]
    fn deterministic_sum_matches_sequential_order_of_chunks() {
        let f = |i: usize| 1.0 / (1.0 + i as f64);
        let a: f64 = deterministic_sum(10_000, f);
        let b: f64 = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| deterministic_sum(10_000, f));
        assert_eq!(a.to_bits(), b.to_bits());
    }
}
