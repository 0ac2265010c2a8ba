//! The printed table: one line per row, aligned columns or Markdown (`--markdown`).

use crate::options::Options;
use crate::rows::Row;

const HEADER: [&str; 6] = [
    "row",
    "wall [s]",
    "us/step",
    "x (a) sampled",
    "|dq(T)|",
    "note",
];

/// The cells of one row: label, median wall time, µs per step, ratio to (a) sampled, |Δq(T)|
/// against (a) sampled, note with min and max (or why it was not measured).
fn cells(row: &Row<'_>, reference: Option<&Row<'_>>) -> [String; 6] {
    let Some(median) = row.median() else {
        return [
            row.label.to_owned(),
            "-".to_owned(),
            "-".to_owned(),
            "-".to_owned(),
            "-".to_owned(),
            format!(
                "not measured: {}",
                row.failure.as_deref().unwrap_or("no run")
            ),
        ];
    };
    let ratio = reference
        .and_then(Row::median)
        .map_or("-".to_owned(), |sampled| format!("{:.2}", median / sampled));
    let dq = match (row.q_end, reference.and_then(|r| r.q_end)) {
        (Some(q), Some(sampled)) => {
            let d = (0..3)
                .map(|i| (q[i] - sampled[i]).abs())
                .fold(0.0, f64::max);
            format!("{d:.1e}")
        }
        _ => "-".to_owned(),
    };
    let min = row.times.iter().copied().fold(f64::INFINITY, f64::min);
    let max = row.times.iter().copied().fold(0.0, f64::max);
    [
        row.label.to_owned(),
        format!("{median:.4}"),
        format!("{:.3}", median / row.steps as f64 * 1e6),
        ratio,
        dq,
        format!("{} (min {min:.4}, max {max:.4})", row.note),
    ]
}

/// Prints the heading line and the table of `rows`.
pub fn print(options: &Options, h: f64, steps: usize, rows: &[Row<'_>]) {
    let reference = rows.iter().find(|r| r.key == "a-sampled");
    println!(
        "case 1: {} s at h = {} s ({} communication steps); median of {} interleaved run(s) after {} warm-up round(s)",
        options.stop_time, h, steps, options.runs, options.warmup
    );
    let lines: Vec<[String; 6]> = rows.iter().map(|row| cells(row, reference)).collect();
    if options.markdown {
        println!("| {} |", HEADER.join(" | "));
        println!("|{}", " --- |".repeat(HEADER.len()));
        for line in &lines {
            println!("| {} |", line.join(" | "));
        }
        return;
    }
    // The first five columns padded to their widest cell (the label left-aligned, numbers
    // right-aligned); the note runs on.
    let widths: Vec<usize> = (0..5)
        .map(|i| {
            lines
                .iter()
                .map(|line| line[i].chars().count())
                .chain([HEADER[i].len()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let aligned = |cells: &[String]| {
        let mut text = String::new();
        for (i, cell) in cells.iter().enumerate() {
            if i < 5 {
                let pad = " ".repeat(widths[i].saturating_sub(cell.chars().count()));
                if i == 0 {
                    text.push_str(cell);
                    text.push_str(&pad);
                } else {
                    text.push_str(&pad);
                    text.push_str(cell);
                }
                text.push_str("  ");
            } else {
                text.push_str(cell);
            }
        }
        text
    };
    println!("{}", aligned(&HEADER.map(str::to_owned)));
    for line in &lines {
        println!("{}", aligned(line));
    }
}
