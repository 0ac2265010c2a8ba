//! Median cost of one controller evaluation and one adaptation step, in ns.
//!
//! `cargo run --release -p controller_model --example eval_cost`
//!
//! Inputs cycle through 1024 precomputed points inside the case-1 bounds (so nothing is
//! constant-folded or perfectly predicted); each sample times a batch of 1024 calls, and the
//! median over 301 batches is reported per call.

use std::hint::black_box;
use std::time::Instant;

use controller_model::{
    advance_adaptation, builtin_reference, evaluate, AdaptationMethod, AdaptiveState,
    ControllerParams, Measurement, Vec3,
};

const POINTS: usize = 1024;
const BATCHES: usize = 301;

fn points(p: &ControllerParams) -> Vec<(f64, Measurement)> {
    (0..POINTS)
        .map(|k| {
            let t = 10.0 * k as f64 / POINTS as f64;
            let r = builtin_reference(p, t);
            let s = (k as f64 * 0.37).sin();
            let margin = Vec3::new(0.9 * s, -0.5 * s, 0.3 * s) * 0.2;
            let m = Measurement {
                q: r.x_d + margin,
                qd: Vec3::new(s, -2.0 * s, 0.5),
                i: Vec3::new(0.1 + s, -0.3, 2.0 * s),
            };
            (t, m)
        })
        .collect()
}

fn median_ns(mut per_batch: impl FnMut() -> f64) -> f64 {
    let mut samples: Vec<f64> = (0..BATCHES).map(|_| per_batch()).collect();
    samples.sort_by(f64::total_cmp);
    samples[BATCHES / 2]
}

fn main() {
    let mut p = ControllerParams::default();
    let inputs = points(&p);
    let a0 = AdaptiveState::initial(&p);
    let h = 1e-4;

    let reference_ns = median_ns(|| {
        let start = Instant::now();
        for (t, _) in &inputs {
            black_box(builtin_reference(black_box(&p), black_box(*t)));
        }
        start.elapsed().as_nanos() as f64 / POINTS as f64
    });

    let references: Vec<_> = inputs
        .iter()
        .map(|(t, _)| builtin_reference(&p, *t))
        .collect();
    let evaluate_ns = median_ns(|| {
        let start = Instant::now();
        for ((t, m), r) in inputs.iter().zip(&references) {
            let _ = black_box(evaluate(black_box(&p), &a0, black_box(m), black_box(r), *t));
        }
        start.elapsed().as_nanos() as f64 / POINTS as f64
    });

    let mut report = vec![
        ("builtin_reference", reference_ns),
        ("evaluate", evaluate_ns),
    ];
    for method in [AdaptationMethod::ExactHold, AdaptationMethod::ExplicitEuler] {
        p.adaptation = method;
        let outputs: Vec<_> = inputs
            .iter()
            .zip(&references)
            .filter_map(|((t, m), r)| evaluate(&p, &a0, m, r, *t).ok())
            .collect();
        let advance_ns = median_ns(|| {
            let start = Instant::now();
            for out in &outputs {
                black_box(advance_adaptation(black_box(&p), &a0, black_box(out), h));
            }
            start.elapsed().as_nanos() as f64 / outputs.len() as f64
        });
        // The whole controller step as the FMU does it: reference, outputs, adaptation, with
        // the adaptive state carried from call to call.
        let mut a = a0;
        let full_ns = median_ns(|| {
            let start = Instant::now();
            for (t, m) in &inputs {
                let r = builtin_reference(black_box(&p), *t);
                if let Ok(out) = evaluate(&p, &a, black_box(m), &r, *t) {
                    a = advance_adaptation(&p, &a, &out, h);
                }
            }
            black_box(&a);
            a = a0;
            start.elapsed().as_nanos() as f64 / POINTS as f64
        });
        report.push((
            match method {
                AdaptationMethod::ExactHold => "advance_adaptation (ExactHold)",
                AdaptationMethod::ExplicitEuler => "advance_adaptation (ExplicitEuler)",
            },
            advance_ns,
        ));
        report.push((
            match method {
                AdaptationMethod::ExactHold => "reference + evaluate + advance (ExactHold)",
                AdaptationMethod::ExplicitEuler => "reference + evaluate + advance (ExplicitEuler)",
            },
            full_ns,
        ));
    }
    println!("median cost per call ({BATCHES} batches of {POINTS} calls):");
    for (what, ns) in report {
        println!("  {what:<48} {ns:8.1} ns");
    }
}
