//! The groups of a plan (docs/design.md §7.4): the cases a report compares with each other
//! run together, interleaved in plan order, in one `pfbench work` process on one node, so that
//! their timings share a machine. Cases that differ only in their solver, trial, thread count
//! or fixed pass count (all solvers of one scene and tau, with their repeats; a perf scene's
//! thread counts and pass counts) form one group, and a case joins the group of every case
//! it needs.

use std::collections::BTreeMap;

use pf_schema::{Case, Plan, Stop};

/// One group: indices into the plan's cases, in plan order.
pub(crate) type Group = Vec<usize>;

/// What the cases of one group share: the case with its solver, trial, threads, pass count,
/// needs and names blanked.
fn key(case: &Case) -> String {
    let blank = Case {
        id: String::new(),
        label: String::new(),
        solver: String::new(),
        repeat: 0,
        threads: 0,
        isolated: false,
        needs: Vec::new(),
        stop: match case.stop {
            Stop::Passes(_) => Stop::Passes(0),
            other => other,
        },
        ..case.clone()
    };
    serde_json::to_string(&blank).unwrap_or_default()
}

/// The root of `k` in a union-find forest.
fn root(parent: &mut [usize], mut k: usize) -> usize {
    while parent[k] != k {
        parent[k] = parent[parent[k]];
        k = parent[k];
    }
    k
}

/// The plan's groups, ordered by their first case.
pub(crate) fn groups(plan: &Plan) -> Vec<Group> {
    let n = plan.cases.len();
    let mut parent: Vec<usize> = (0..n).collect();
    let mut first_of_key: BTreeMap<String, usize> = BTreeMap::new();
    let index: BTreeMap<&str, usize> = plan
        .cases
        .iter()
        .enumerate()
        .map(|(k, c)| (c.id.as_str(), k))
        .collect();
    for (k, case) in plan.cases.iter().enumerate() {
        let mut joined: Vec<usize> = case
            .needs
            .iter()
            .filter_map(|n| index.get(n.as_str()).copied())
            .collect();
        joined.push(*first_of_key.entry(key(case)).or_insert(k));
        for other in joined {
            let (a, b) = (root(&mut parent, k), root(&mut parent, other));
            parent[a.max(b)] = a.min(b);
        }
    }
    let mut by_root: BTreeMap<usize, Group> = BTreeMap::new();
    for k in 0..n {
        let r = root(&mut parent, k);
        by_root.entry(r).or_default().push(k);
    }
    let mut out: Vec<Group> = by_root.into_values().collect();
    out.sort_by_key(|g| g[0]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use pf_schema::SceneSource;

    fn case(id: &str, solver: &str, tau: f64, repeat: usize) -> Case {
        Case::simulate(id.into(), id.into(), SceneSource::Builtin, solver, 5, 1)
            .with_stop(Stop::Tau(tau))
            .with_repeat(repeat)
    }

    #[test]
    fn solvers_and_trials_of_one_tau_share_a_group_and_needs_join_groups() {
        let cases = vec![
            case("ref", "diagonal", 1e-5, 0),
            case("a1", "cg", 1e-3, 0),
            case("b1", "jacobi", 1e-3, 0),
            case("c1", "cg", 3e-3, 0),
            case("a2", "cg", 1e-3, 1),
            case("b2", "jacobi", 1e-3, 1),
            case("c2", "cg", 3e-3, 1).with_needs(vec!["ref".into()]),
        ];
        let plan = Plan::new("compare", cases);
        assert_eq!(groups(&plan), vec![vec![0, 3, 6], vec![1, 2, 4, 5]]);
    }

    #[test]
    fn thread_and_pass_counts_share_a_group_but_scenes_do_not() {
        let file = |p: &str| SceneSource::File(p.into());
        let perf = |id: &str, scene: &str, threads: usize, passes: usize| {
            Case::simulate(id.into(), id.into(), file(scene), "jacobi-1", 5, threads)
                .with_stop(Stop::Passes(passes))
        };
        let plan = Plan::new(
            "perf",
            vec![
                perf("a", "x.json", 1, 1),
                perf("b", "x.json", 2, 3),
                perf("c", "y.json", 1, 1),
            ],
        );
        assert_eq!(groups(&plan), vec![vec![0, 1], vec![2]]);
    }
}
