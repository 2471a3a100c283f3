//! The roofline table of `perf.md`: per scene, thread count and phase, the attained rates of
//! the counted flops and bytes and the fraction of the roofline's bound (docs/design.md §5.14).

use std::fmt::Write as _;

use pf_schema::PerfReport;

/// The table, with the rule it follows; nothing for a report without counted phases.
pub(crate) fn roofline_table(s: &mut String, report: &PerfReport) {
    if report.rows.iter().all(|r| r.roofline.is_empty()) {
        return;
    }
    let _ = writeln!(
        s,
        "\nEach phase against this machine's roofs (docs/design.md §5.14). Flops and bytes are counted from each run's work (the counting rule of §5.14, a model of the code, not a hardware count); compulsory traffic reads and writes every array a phase touches once, gathered traffic counts each neighbour's data at every visit. The bound is the longer of the flops at the FMA roof and the compulsory bytes at the triad's bandwidth of the row's thread count; for the neighbour search, its tested candidates at the rate of a counting sort and a gather of the same sizes. A fraction of 1 is at the bound.\n"
    );
    let _ = writeln!(
        s,
        "| scene | threads | phase | ms/step | GFLOP/s | GB/s compulsory | GB/s gathered | flop/byte | bound ms | fraction of bound |"
    );
    let _ = writeln!(s, "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|");
    for r in &report.rows {
        for p in &r.roofline {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
                r.scene,
                r.threads,
                p.phase,
                p.ms,
                p.gflops,
                p.compulsory_gbs,
                p.gathered_gbs,
                p.intensity,
                p.bound_ms,
                p.fraction_of_bound
            );
        }
    }
}
