//! A stability frontier's line (one axis, formulation and solver) across its repeats: the
//! reach that holds in every repeat, the earliest divergence, and whether the repeats agree.

use pf_schema::{Frontier, FrontierAxis, FrontierEdge, FrontierReport};

/// The repeats of one axis, formulation and solver.
pub(crate) struct Line<'a> {
    /// The axis.
    pub(crate) axis: &'a FrontierAxis,
    /// The formulation.
    pub(crate) formulation: &'a str,
    /// The solver spec.
    pub(crate) solver: &'a str,
    /// Its searches, repeat by repeat (at least one).
    pub(crate) repeats: Vec<&'a Frontier>,
}

/// The lines of `axis`, formulation by formulation, solver by solver (those with a search).
pub(crate) fn axis_lines<'a>(report: &'a FrontierReport, axis: &'a FrontierAxis) -> Vec<Line<'a>> {
    let mut lines = Vec::new();
    for formulation in &report.formulations {
        for solver in &report.solvers {
            let repeats: Vec<&Frontier> = report
                .frontiers
                .iter()
                .filter(|f| {
                    f.axis == axis.name && &f.formulation == formulation && &f.solver == solver
                })
                .collect();
            if !repeats.is_empty() {
                lines.push(Line {
                    axis,
                    formulation,
                    solver,
                    repeats,
                });
            }
        }
    }
    lines
}

/// How far toward the hard end an edge lies, as an ordered key: `-inf` when it is at the easy
/// end or the search failed, `+inf` beyond the hard end, else its safe value (negated on an
/// axis that runs toward smaller values).
fn toward_hard(edge: &FrontierEdge, axis: &FrontierAxis) -> f64 {
    let sign = if axis.hard > axis.easy { 1.0 } else { -1.0 };
    match (edge.kind.as_str(), edge.below) {
        ("found", Some(b)) => sign * b,
        ("beyond_hard_end", _) => f64::INFINITY,
        _ => f64::NEG_INFINITY,
    }
}

/// Whether two repeats' brackets of an edge are apart (neither contains the other's).
fn apart(a: &FrontierEdge, b: &FrontierEdge) -> bool {
    match (a.kind.as_str(), b.kind.as_str()) {
        ("found", "found") => {
            let range = |e: &FrontierEdge| {
                let (x, y) = (e.below.unwrap_or(f64::NAN), e.at.unwrap_or(f64::NAN));
                (x.min(y), x.max(y))
            };
            let ((a0, a1), (b0, b1)) = (range(a), range(b));
            a1 < b0 || b1 < a0
        }
        (x, y) => x != y,
    }
}

impl<'a> Line<'a> {
    /// The repeat whose `edge` comes first toward the hard end: the edge every repeat passes.
    pub(crate) fn first(&self, edge: impl Fn(&Frontier) -> &FrontierEdge) -> &'a Frontier {
        let key = |f: &Frontier| toward_hard(edge(f), self.axis);
        self.repeats
            .iter()
            .copied()
            .min_by(|a, b| key(a).total_cmp(&key(b)))
            .expect("a line has a search")
    }

    /// How far it stays stable in every repeat (the hard end when beyond it; none when a
    /// repeat is not stable at the easy end or failed).
    pub(crate) fn reach(&self) -> Option<f64> {
        let edge = &self.first(|f| &f.unstable).unstable;
        match edge.kind.as_str() {
            "found" => edge.below,
            "beyond_hard_end" => Some(self.axis.hard),
            _ => None,
        }
    }

    /// Whether its repeats disagree on `edge` by more than its bracket.
    pub(crate) fn noisy(&self, edge: impl Fn(&Frontier) -> &FrontierEdge) -> bool {
        self.repeats
            .windows(2)
            .any(|w| apart(edge(w[0]), edge(w[1])))
    }

    /// Whether either edge is noisy.
    pub(crate) fn any_noisy(&self) -> bool {
        self.noisy(|f| &f.unstable) || self.noisy(|f| &f.diverged)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(easy: f64, hard: f64) -> FrontierAxis {
        FrontierAxis {
            name: "a".into(),
            what: "a".into(),
            scene: "s".into(),
            easy,
            hard,
            scale: "log".into(),
        }
    }

    fn found(below: f64, at: f64) -> FrontierEdge {
        FrontierEdge {
            kind: "found".into(),
            below: Some(below),
            at: Some(at),
        }
    }

    fn beyond() -> FrontierEdge {
        FrontierEdge {
            kind: "beyond_hard_end".into(),
            below: None,
            at: None,
        }
    }

    fn search(repeat: usize, unstable: FrontierEdge) -> Frontier {
        Frontier {
            axis: "a".into(),
            formulation: "selection".into(),
            solver: "s".into(),
            repeat,
            diverged: unstable.clone(),
            unstable,
            non_monotone: false,
        }
    }

    fn line<'a>(axis: &'a FrontierAxis, repeats: &'a [Frontier]) -> Line<'a> {
        Line {
            axis,
            formulation: "selection",
            solver: "s",
            repeats: repeats.iter().collect(),
        }
    }

    #[test]
    fn a_line_reaches_what_every_repeat_reaches_and_is_noisy_when_brackets_part() {
        // Toward larger values: the repeat that stops first sets the reach.
        let up = axis(1.0, 10.0);
        let searches = [search(0, beyond()), search(1, found(4.0, 4.4))];
        let l = line(&up, &searches);
        assert_eq!(l.reach(), Some(4.0));
        assert!(l.noisy(|f| &f.unstable));
        // Toward smaller values (a softer stiffness): the larger safe value is the lesser reach.
        let down = axis(1.0, 0.01);
        let searches = [search(0, found(0.1, 0.09)), search(1, found(0.2, 0.18))];
        let l = line(&down, &searches);
        assert_eq!(l.reach(), Some(0.2));
        assert!(l.noisy(|f| &f.unstable));
        // Overlapping brackets agree.
        let searches = [search(0, found(4.0, 4.4)), search(1, found(4.2, 4.6))];
        let l = line(&up, &searches);
        assert!(!l.any_noisy());
        assert_eq!(l.reach(), Some(4.0));
    }
}
