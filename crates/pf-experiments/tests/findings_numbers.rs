//! Every number a findings page tabulates matches its result's JSON: the report, its cases'
//! summaries (with their figures per simulated second and smallest step), or those of a
//! result the page links. A ratio (`3.9x`) must be the quotient of two numbers of its row;
//! a figure quoted from the paper is marked `(paper N)` and left out.

use std::path::{Path, PathBuf};

use pf_experiments::Experiments;
use serde_json::Value;

mod common;
use common::results_dirs;

/// Arrays longer than this are series (heights, curves, steps), not quoted figures.
const SERIES: usize = 64;

/// The numbers of `v` outside series.
fn numbers(v: &Value, pool: &mut Vec<f64>) {
    match v {
        Value::Number(n) => pool.extend(n.as_f64()),
        Value::Array(items) if items.iter().filter(|i| i.is_number()).count() <= SERIES => {
            items.iter().for_each(|i| numbers(i, pool))
        }
        Value::Object(map) => map.values().for_each(|i| numbers(i, pool)),
        _ => {}
    }
}

/// The numbers of the result in `dir`: its report and every case's summary, with the
/// figures pages derive from a summary (outer iterations per simulated second, the
/// smallest step in ms).
fn result_numbers(dir: &Path, report: &str, pool: &mut Vec<f64>) {
    let read = |p: &Path| -> Option<Value> {
        serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()
    };
    if let Some(v) = read(&dir.join(report)) {
        numbers(&v, pool);
    }
    let Ok(cases) = std::fs::read_dir(dir.join("cases")) else {
        return;
    };
    for case in cases.flatten() {
        let Some(summary) = read(&case.path().join("summary.json")) else {
            continue;
        };
        numbers(&summary, pool);
        let f = &summary["figures"];
        if let (Some(its), Some(steps), Some(t)) = (
            f["outer_iterations_per_step"].as_f64(),
            f["steps"].as_f64(),
            f["simulated_time_s"].as_f64(),
        ) && t > 0.0
        {
            pool.push(its * steps / t);
        }
        if let Ok(rows) = pf_schema::read_steps(&case.path().join("steps.csv")) {
            pool.extend(rows.iter().map(|r| 1e3 * r.h_s).reduce(f64::min));
        }
    }
}

/// A number as a page prints it: its value, its decimals, and whether it is a ratio.
struct Printed {
    value: f64,
    decimals: i32,
    ratio: bool,
}

/// The numbers of a table cell, leaving out code spans, link targets and `(paper N)`.
fn printed(cell: &str) -> Vec<Printed> {
    let mut text = String::new();
    let mut skip = None;
    for (i, c) in cell.char_indices() {
        match skip {
            Some(end) if c == end => skip = None,
            Some(_) => {}
            None if c == '`' => skip = Some('`'),
            None if cell[i..].starts_with("](") => skip = Some(')'),
            None if cell[i..].starts_with("(paper ") => skip = Some(')'),
            None => text.push(c),
        }
    }
    let chars: Vec<char> = text.chars().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let before = if i == 0 { ' ' } else { chars[i - 1] };
        let starts =
            chars[i].is_ascii_digit() && !(before.is_alphanumeric() || "._/^".contains(before));
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < chars.len()
            && (chars[j].is_ascii_digit()
                || ((chars[j] == ',' || chars[j] == '.')
                    && chars.get(j + 1).is_some_and(char::is_ascii_digit)))
        {
            j += 1;
        }
        let token: String = chars[i..j].iter().filter(|c| **c != ',').collect();
        let after = chars.get(j).copied().unwrap_or(' ');
        let ratio = after == 'x' && !chars.get(j + 1).is_some_and(|c| c.is_alphanumeric());
        if (!after.is_alphanumeric() || ratio) && after != 'e' {
            let decimals = token.split_once('.').map_or(0, |(_, d)| d.len() as i32);
            if let Ok(value) = token.parse() {
                found.push(Printed {
                    value,
                    decimals,
                    ratio,
                });
            }
        }
        i = j + 1;
    }
    found
}

/// Whether `p` is some number of `pool` (or a hundred, a thousand or a thousandth of it)
/// at its printed precision.
fn quoted(p: &Printed, pool: &[f64]) -> bool {
    let half = 0.5 * 10f64.powi(-p.decimals) * (1.0 + 1e-9);
    pool.iter().any(|x| {
        [1.0, 100.0, 1e3, 1e-3]
            .iter()
            .any(|f| ((x * f).abs() - p.value).abs() <= half)
    })
}

/// The results a page links (`](path/README.md)`), as directories.
fn linked(dir: &Path, page: &str) -> Vec<PathBuf> {
    page.match_indices("](")
        .filter_map(|(i, _)| {
            let target = &page[i + 2..];
            let end = target.find(')')?;
            let dir_part = target[..end].strip_suffix("README.md")?;
            Some(dir.join(dir_part))
        })
        .collect()
}

/// The numbers of the page's table rows (header rows left out) that match nothing.
fn unmatched(page: &str, pool: &[f64]) -> Vec<String> {
    let mut missing = Vec::new();
    let mut previous = "";
    for line in page.lines() {
        let header = line.starts_with('|') && !previous.starts_with('|');
        previous = line;
        if header || !line.starts_with('|') || line.chars().all(|c| "|-: ".contains(c)) {
            continue;
        }
        let cells: Vec<Vec<Printed>> = line.split('|').map(printed).collect();
        let row: Vec<f64> = cells
            .iter()
            .flatten()
            .filter(|p| !p.ratio)
            .map(|p| p.value)
            .collect();
        for p in cells.iter().flatten() {
            let ok = if p.ratio {
                let tolerance = 1.5 * 10f64.powi(-p.decimals);
                row.iter().any(|a| {
                    row.iter()
                        .any(|b| *b != 0.0 && (a / b - p.value).abs() <= tolerance)
                })
            } else {
                quoted(p, pool)
            };
            if !ok {
                missing.push(format!("{}{}", p.value, if p.ratio { "x" } else { "" }));
            }
        }
    }
    missing
}

#[test]
fn every_number_a_findings_page_tabulates_is_in_its_results() {
    let experiments = Experiments::builtin();
    let mut wrong = Vec::new();
    let mut checked = 0;
    for (dir, report) in results_dirs(&experiments) {
        let Ok(page) = std::fs::read_to_string(dir.join("README.md")) else {
            continue;
        };
        let mut pool = Vec::new();
        result_numbers(&dir, report, &mut pool);
        for other in linked(&dir, &page) {
            if let Some(e) = experiments.of_dir(&other) {
                result_numbers(&other, e.report_file(), &mut pool);
            }
        }
        checked += 1;
        let missing = unmatched(&page, &pool);
        if !missing.is_empty() {
            wrong.push(format!("{}: {missing:?}", dir.display()));
        }
    }
    assert!(checked >= 30, "only {checked} findings pages");
    assert!(
        wrong.is_empty(),
        "numbers not in the results:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_number_reader_finds_values_ratios_and_leaves_out_code_and_quotes() {
    let found = printed(" `jacobi-1` 1,234.5 (9.7x) H2 0.028 (paper 73) [table](../t/README.md) ");
    let values: Vec<(f64, i32, bool)> = found
        .iter()
        .map(|p| (p.value, p.decimals, p.ratio))
        .collect();
    assert_eq!(
        values,
        vec![(1234.5, 1, false), (9.7, 1, true), (0.028, 3, false)]
    );
    let page = "| a | b | r |\n|---|---|---|\n| 2.00 | 1.00 | 2.0x |\n| 7.31 | 1 | 3.0x |\n";
    assert_eq!(
        unmatched(page, &[2.0, 1.0, 7.3]),
        vec!["7.31".to_string(), "3x".to_string()]
    );
}
