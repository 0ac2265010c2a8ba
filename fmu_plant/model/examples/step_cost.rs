//! Cost of one plant step (`plant_model::step`) at communication steps h = 1e-4, 1e-3, 1e-2 s.
//!
//! Run: `cargo run --release -p plant_model --example step_cost [-- RTOL ATOL MAX_SUBSTEP]`
//!
//! Two input kinds, each over the case 1 start (docs/model.md §3):
//! - `schedule`: U piecewise constant, a few volts, changing every 10 ms (the open-loop test's
//!   kind of input), 0.2 s;
//! - `feedback`: U recomputed at every communication point by a saturated PD voltage law
//!   (±30 V, like the paper's controller at the start), 1 s: a closed-loop-like input whose
//!   value jumps at every step.
//!
//! The trajectory is first computed and stored; then `step` is timed again on the stored
//! (t_k, x_k, U_k), in batches of 50 consecutive steps, many times over; the report is the
//! median of the per-step batch means (ns), plus sub-step and right-hand-side counts.

use std::hint::black_box;
use std::time::Instant;

use plant_model::{step_with_stats, PlantInputs, PlantParams, PlantState, Vec3};

const BATCH: usize = 50;

fn case1_state() -> PlantState {
    PlantState {
        q: Vec3::new(-1.8, 0.8, -0.6),
        qd: Vec3::zeros(),
        i: Vec3::repeat(0.1),
    }
}

fn schedule_input(t: f64, _x: &PlantState) -> PlantInputs {
    let segment = (t / 0.01 + 1e-9).floor();
    PlantInputs {
        u: Vec3::new(
            3.0 * (1.7 * segment).sin(),
            2.0 * (2.3 * segment + 1.0).sin(),
            3.0 + 2.5 * (0.9 * segment + 2.0).sin(),
        ),
        f_ext: Vec3::zeros(),
    }
}

fn feedback_input(t: f64, x: &PlantState) -> PlantInputs {
    let reference = Vec3::new(
        (2.0 * t).sin() * (-0.2 * t).exp(),
        0.5 * t.sin(),
        0.2 * t.sin(),
    );
    let command = (reference - x.q) * 60.0 - x.qd * 3.0;
    PlantInputs {
        u: command.map(|v| 30.0 * (v / 30.0).tanh()),
        f_ext: Vec3::zeros(),
    }
}

struct Sample {
    t: f64,
    x: PlantState,
    input: PlantInputs,
}

fn record(
    p: &PlantParams,
    h: f64,
    duration: f64,
    input_law: fn(f64, &PlantState) -> PlantInputs,
) -> Result<(Vec<Sample>, f64, f64, u32), String> {
    let steps = (duration / h).round() as usize;
    let mut x = case1_state();
    let mut samples = Vec::with_capacity(steps);
    let (mut substeps, mut rhs, mut max_substeps) = (0u64, 0u64, 0u32);
    for k in 0..steps {
        let t = k as f64 * h;
        let input = input_law(t, &x);
        let (next, stats) = step_with_stats(p, t, h, &x, &input).map_err(|e| e.to_string())?;
        substeps += u64::from(stats.accepted + stats.rejected);
        rhs += u64::from(stats.rhs_evaluations);
        max_substeps = max_substeps.max(stats.accepted + stats.rejected);
        samples.push(Sample { t, x, input });
        x = next;
    }
    let n = steps as f64;
    Ok((samples, substeps as f64 / n, rhs as f64 / n, max_substeps))
}

fn median_ns_per_step(p: &PlantParams, h: f64, samples: &[Sample], repeats: usize) -> f64 {
    let mut per_step = Vec::new();
    for _ in 0..repeats {
        for batch in samples.chunks(BATCH) {
            let start = Instant::now();
            for s in batch {
                let result = step_with_stats(p, black_box(s.t), h, black_box(&s.x), &s.input);
                black_box(&result);
            }
            per_step.push(start.elapsed().as_nanos() as f64 / batch.len() as f64);
        }
    }
    per_step.sort_by(f64::total_cmp);
    per_step[per_step.len() / 2]
}

fn main() -> Result<(), String> {
    let mut p = PlantParams::default();
    // Optional overrides: `-- RTOL ATOL MAX_SUBSTEP` (to compare settings).
    let overrides: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse::<f64>().map_err(|e| format!("{a:?}: {e}")))
        .collect::<Result<_, _>>()?;
    if let [rtol, atol, max_substep] = overrides[..] {
        p.integrator.rtol = rtol;
        p.integrator.atol = atol;
        p.integrator.max_substep = max_substep;
    }
    if let Some((setting, value)) = p.integrator.out_of_range() {
        return Err(format!("{setting} = {value} is out of range"));
    }
    println!(
        "plant step cost, default settings (rtol {:e}, atol {:e}, max_substep {:e} s)",
        p.integrator.rtol, p.integrator.atol, p.integrator.max_substep
    );
    println!("input     h (s)   median ns/step  sub-steps/step (mean, max)  rhs evals/step");
    type InputLaw = fn(f64, &PlantState) -> PlantInputs;
    let laws: [(&str, InputLaw, f64); 2] = [
        ("schedule", schedule_input, 0.2),
        ("feedback", feedback_input, 1.0),
    ];
    for (name, law, duration) in laws {
        for h in [1e-4, 1e-3, 1e-2] {
            let (samples, substeps, rhs, max_substeps) = record(&p, h, duration, law)?;
            // Enough repetitions for about 4e5 timed steps at every h.
            let repeats = (400_000 / samples.len().max(1)).clamp(5, 2_000);
            let ns = median_ns_per_step(&p, h, &samples, repeats);
            println!("{name:9} {h:7.0e} {ns:15.0} {substeps:14.2} {max_substeps:10} {rhs:18.1}");
        }
    }
    Ok(())
}
