//! Numbers as the tables print them.

/// `12345` as `12,345`.
pub(crate) fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// `v` with `digits` decimals, or `missing` for none.
pub(crate) fn fixed(v: Option<f64>, digits: usize, missing: &str) -> String {
    v.map_or(missing.to_string(), |v| format!("{v:.digits$}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands_are_separated() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(5000), "5,000");
        assert_eq!(thousands(297754), "297,754");
        assert_eq!(thousands(1234567), "1,234,567");
    }

    #[test]
    fn missing_values_print_as_asked() {
        assert_eq!(fixed(Some(1.23456), 2, "-"), "1.23");
        assert_eq!(fixed(None, 2, "-"), "-");
    }
}
