//! The bisection of a stability frontier (docs/design.md §5.5.1): along one axis, from its
//! easy end to its hard end, where the verdict first reaches a level (degraded or worse,
//! diverged), bracketed to a tenth of the value. Positions along the axis are dyadic
//! fractions `u` in [0, 1], so the probes of a search are the same values on every rerun.

use serde::{Deserialize, Serialize};

/// How an axis's values lie between its ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Scale {
    /// Geometric: `easy (hard / easy)^u`.
    Log,
    /// Arithmetic: `easy + u (hard - easy)`.
    Linear,
    /// Arithmetic, rounded to whole numbers.
    Integer,
}

/// An axis's ends and spacing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Span {
    /// The value at `u = 0`, where every solver should be stable.
    pub(crate) easy: f64,
    /// The value at `u = 1`, the hardest probed.
    pub(crate) hard: f64,
    /// The spacing of the values.
    pub(crate) scale: Scale,
}

impl Span {
    /// The value at position `u`.
    pub(crate) fn value(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Log => self.easy * (self.hard / self.easy).powf(u),
            Scale::Linear => self.easy + u * (self.hard - self.easy),
            Scale::Integer => (self.easy + u * (self.hard - self.easy)).round(),
        }
    }

    /// Whether the values at `a` and `b` are a bracket narrow enough: at most `width` of
    /// the smaller in magnitude apart, or (whole numbers) neighbours.
    fn narrow(&self, a: f64, b: f64, width: f64) -> bool {
        let (va, vb) = (self.value(a), self.value(b));
        let gap = (va - vb).abs();
        match self.scale {
            Scale::Integer => gap <= 1.0 || gap <= width * va.abs().min(vb.abs()),
            Scale::Log | Scale::Linear => gap <= width * va.abs().min(vb.abs()),
        }
    }
}

/// Where a level is first reached along an axis, from the probes so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Edge {
    /// Its easy end or hard end is not probed yet.
    Unprobed,
    /// Already at the easy end.
    AtEasyEnd,
    /// Not even at the hard end.
    BeyondHardEnd,
    /// Between these positions, narrow enough.
    Found {
        /// The last position below the level.
        below: f64,
        /// The first position at it.
        at: f64,
    },
    /// Between these positions, to be halved.
    Open {
        /// The last position below the level.
        below: f64,
        /// The first position at it.
        at: f64,
    },
}

/// The first position probed at `level` or above (infinite when none is).
fn first_at(probes: &[(f64, u8)], level: u8) -> f64 {
    probes
        .iter()
        .filter(|p| p.1 >= level)
        .map(|p| p.0)
        .fold(f64::INFINITY, f64::min)
}

/// The edge of `level` in `probes` (position, verdict level), with `width` the widest
/// bracket accepted. Probes need not be monotone: the bracket is the first position at the
/// level and the last position below it before that one.
pub(crate) fn edge(span: &Span, probes: &[(f64, u8)], level: u8, width: f64) -> Edge {
    let at_end = |u: f64| probes.iter().find(|p| p.0 == u).map(|p| p.1);
    let (Some(easy), Some(hard)) = (at_end(0.0), at_end(1.0)) else {
        return Edge::Unprobed;
    };
    if easy >= level {
        return Edge::AtEasyEnd;
    }
    let first_at = first_at(probes, level);
    if hard < level && !first_at.is_finite() {
        return Edge::BeyondHardEnd;
    }
    let below = probes
        .iter()
        .filter(|p| p.1 < level && p.0 < first_at)
        .map(|p| p.0)
        .fold(0.0, f64::max);
    if span.narrow(below, first_at, width) || first_at - below <= 1.0 / 1024.0 {
        Edge::Found {
            below,
            at: first_at,
        }
    } else {
        Edge::Open {
            below,
            at: first_at,
        }
    }
}

/// The positions to probe next for the edges of `levels`: the two ends first, then the
/// middle of every open bracket (whole-number axes: only where it is a new value).
pub(crate) fn next_positions(
    span: &Span,
    probes: &[(f64, u8)],
    levels: &[u8],
    width: f64,
) -> Vec<f64> {
    let probed = |u: f64| probes.iter().any(|p| p.0 == u);
    let mut next: Vec<f64> = Vec::new();
    for &level in levels {
        let wanted = match edge(span, probes, level, width) {
            Edge::Unprobed => vec![0.0, 1.0],
            Edge::Open { below, at } => vec![0.5 * (below + at)],
            Edge::AtEasyEnd | Edge::BeyondHardEnd | Edge::Found { .. } => Vec::new(),
        };
        for u in wanted {
            if !probed(u) && !next.contains(&u) {
                next.push(u);
            }
        }
    }
    next
}

/// Whether the probes contradict a frontier along the axis: a position below `level` past
/// one at it.
pub(crate) fn non_monotone(probes: &[(f64, u8)], level: u8) -> bool {
    let first_at = first_at(probes, level);
    probes.iter().any(|p| p.1 < level && p.0 > first_at)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs the search on a verdict function until no probe is left; returns the probes.
    fn search(span: &Span, verdict: impl Fn(f64) -> u8) -> Vec<(f64, u8)> {
        let mut probes = Vec::new();
        loop {
            let next = next_positions(span, &probes, &[1, 2], 0.1);
            if next.is_empty() {
                return probes;
            }
            probes.extend(next.into_iter().map(|u| (u, verdict(span.value(u)))));
        }
    }

    #[test]
    fn bisection_brackets_both_edges_of_a_known_verdict_within_a_tenth() {
        // Stable below 7.3 ms, degraded below 12.1 ms, diverged above, on 1-20 ms.
        let span = Span {
            easy: 1.0,
            hard: 20.0,
            scale: Scale::Log,
        };
        let verdict = |v: f64| u8::from(v >= 7.3) + u8::from(v >= 12.1);
        let probes = search(&span, verdict);
        for (level, truth) in [(1, 7.3), (2, 12.1)] {
            let Edge::Found { below, at } = edge(&span, &probes, level, 0.1) else {
                panic!("level {level}: {:?}", edge(&span, &probes, level, 0.1));
            };
            let (low, high) = (span.value(below), span.value(at));
            assert!(low < truth && truth <= high, "{low} {high}");
            assert!(high - low <= 0.1 * low, "{low} {high}");
        }
        // log2(ln 20 / ln 1.1) = 5 halvings per edge, plus the two ends.
        assert!(probes.len() <= 14, "{} probes", probes.len());
        assert!(!non_monotone(&probes, 1));
    }

    #[test]
    fn edges_outside_the_span_and_whole_numbers_are_reported_as_such() {
        let span = Span {
            easy: 100.0,
            hard: 1.0,
            scale: Scale::Integer,
        };
        // Degraded at K_max 4 and below, never diverged.
        let probes = search(&span, |k| u8::from(k <= 4.0));
        let Edge::Found { below, at } = edge(&span, &probes, 1, 0.1) else {
            panic!("{:?}", edge(&span, &probes, 1, 0.1));
        };
        assert_eq!((span.value(below), span.value(at)), (5.0, 4.0));
        assert_eq!(edge(&span, &probes, 2, 0.1), Edge::BeyondHardEnd);
        let failing = search(&span, |_| 2);
        assert_eq!(edge(&span, &failing, 1, 0.1), Edge::AtEasyEnd);
        assert_eq!(failing.len(), 2);
        assert!(non_monotone(&[(0.0, 0), (0.5, 1), (0.75, 0), (1.0, 1)], 1));
    }
}
