//! A [`Record`] as CSV with the golden data's column names (`tests/golden/README.md`).

use std::fmt::Write as _;

use crate::closed_loop::Record;

/// The header: `time, q1..3, qdot1..3, I1..3, u1..3, U1..3, T_d1..3, e1_1..3, e2_1..3,
/// e3_1..3, k_upper1..3, k_lower1..3, W1_norm, W2_norm, xi1..3, alpha1..3, tau_d1..3, x_d1..3`.
pub fn header() -> String {
    let mut columns = vec!["time".to_owned()];
    for base in [
        "q", "qdot", "I", "u", "U", "T_d", "e1_", "e2_", "e3_", "k_upper", "k_lower",
    ] {
        columns.extend((1..=3).map(|i| format!("{base}{i}")));
    }
    columns.push("W1_norm".to_owned());
    columns.push("W2_norm".to_owned());
    for base in ["xi", "alpha", "tau_d", "x_d"] {
        columns.extend((1..=3).map(|i| format!("{base}{i}")));
    }
    columns.join(",")
}

/// Every sample as one CSV row (17 significant digits: the values round-trip).
pub fn to_csv(record: &Record) -> String {
    let mut text = header();
    text.push('\n');
    for s in &record.samples {
        let o = &s.output;
        let mut row: Vec<f64> = vec![s.time];
        for v in [
            &s.plant.q,
            &s.plant.qd,
            &s.plant.i,
            &o.u,
            &o.u_sat,
            &o.t_d,
            &o.e1,
            &o.e2,
            &o.e3,
            &o.k_upper,
            &o.k_lower,
        ] {
            row.extend(v.iter());
        }
        row.push(s.w1_norm);
        row.push(s.w2_norm);
        for v in [&o.xi, &o.alpha, &o.tau_d, &o.x_d] {
            row.extend(v.iter());
        }
        let line: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
        let _ = writeln!(text, "{}", line.join(","));
    }
    text
}
