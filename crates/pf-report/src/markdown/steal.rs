//! The sentence every timing report prints about the CPU time the hypervisor stole.

/// "The hypervisor stole up to X% ..." for the largest `share` (0-1) of one trial, with
/// `which` naming that trial and where each entry's share is listed (docs/design.md §5.3).
pub(crate) fn stolen_sentence(share: f64, which: &str) -> String {
    format!(
        "the hypervisor stole up to {:.1}% of the machine's CPU time during a trial ({which}): a trial timed under steal is slower by about its share.",
        100.0 * share
    )
}

/// The largest share of `items` and the item it belongs to (none where none recorded one).
pub(crate) fn most_stolen<T>(items: impl Iterator<Item = (T, Option<f64>)>) -> Option<(T, f64)> {
    items
        .filter_map(|(item, share)| Some((item, share?)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_recorded_share_is_named_with_its_item() {
        let shares = [
            ("a", Some(0.02)),
            ("b", None),
            ("c", Some(0.31)),
            ("d", Some(0.1)),
        ];
        assert_eq!(most_stolen(shares.into_iter()), Some(("c", 0.31)));
        assert_eq!(most_stolen([("b", None::<f64>)].into_iter()), None);
        assert_eq!(
            stolen_sentence(0.3125, "x"),
            "the hypervisor stole up to 31.2% of the machine's CPU time during a trial (x): a trial timed under steal is slower by about its share."
        );
    }
}
