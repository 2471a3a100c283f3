//! Reading reports back: a newer schema is refused naming the file, a malformed one names
//! the line, column and field.

use pf_schema::SweepReport;
use pf_schema::from_text;

#[test]
fn a_report_from_a_newer_schema_is_refused_with_its_file() {
    let e = from_text::<SweepReport>("x/sweep.json", r#"{"schema_version": 99}"#)
        .err()
        .unwrap()
        .to_string();
    assert!(e.starts_with("x/sweep.json: schema version 99"), "{e}");
}

#[test]
fn a_malformed_report_names_line_column_and_field() {
    let text = "{\n  \"schema_version\": 1,\n  \"metadata\": 3\n}";
    let e = from_text::<SweepReport>("s.json", text)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("s.json: line 3, column"), "{e}");
    assert!(e.contains("metadata"), "{e}");
}
