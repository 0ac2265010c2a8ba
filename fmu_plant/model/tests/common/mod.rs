//! Shared by the integration tests: the committed scipy reference of `tests/reference/` and a
//! driver that steps the plant like an FMI master (inputs held over each communication step).

#![allow(dead_code)] // each test binary uses a different part

use std::path::PathBuf;

use plant_model::{step, PlantError, PlantInputs, PlantParams, PlantState, Vec3};

/// Hold length of one input segment of the reference schedule (s).
pub const SEGMENT: f64 = 0.01;

fn reference_path(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("reference")
        .join(file)
}

fn parse_row(line: &str) -> Vec<f64> {
    line.split(',')
        .map(|field| {
            field
                .trim()
                .parse::<f64>()
                .unwrap_or_else(|e| panic!("bad number {field:?} in reference CSV: {e}"))
        })
        .collect()
}

/// One row of `open_loop_<scenario>.csv`: time and state.
#[derive(Clone, Copy, Debug)]
pub struct ReferencePoint {
    pub time: f64,
    pub state: PlantState,
}

/// The scipy reference trajectory of a scenario (`zero_fext` or `fext`), every 1 ms.
pub fn reference_trajectory(scenario: &str) -> Vec<ReferencePoint> {
    let path = reference_path(&format!("open_loop_{scenario}.csv"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    text.lines()
        .skip(1)
        .filter(|line| !line.trim().is_empty())
        .map(|line| {
            let v = parse_row(line);
            assert_eq!(v.len(), 10, "row {line:?}");
            ReferencePoint {
                time: v[0],
                state: PlantState {
                    q: Vec3::new(v[1], v[2], v[3]),
                    qd: Vec3::new(v[4], v[5], v[6]),
                    i: Vec3::new(v[7], v[8], v[9]),
                },
            }
        })
        .collect()
}

/// The held-input schedule of a scenario: one [`PlantInputs`] per 10 ms segment.
pub fn input_schedule(scenario: &str) -> Vec<PlantInputs> {
    let path = reference_path("open_loop_inputs.csv");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut schedule = Vec::new();
    for line in text.lines().skip(1) {
        let Some((name, rest)) = line.split_once(',') else {
            continue;
        };
        if name != scenario {
            continue;
        }
        let v = parse_row(rest);
        assert_eq!(v.len(), 7, "row {line:?}");
        let expected_start = schedule.len() as f64 * SEGMENT;
        assert!(
            (v[0] - expected_start).abs() < 1e-12,
            "segments out of order"
        );
        schedule.push(PlantInputs {
            u: Vec3::new(v[1], v[2], v[3]),
            f_ext: Vec3::new(v[4], v[5], v[6]),
        });
    }
    assert_eq!(schedule.len(), 20, "scenario {scenario}");
    schedule
}

/// Case 1 initial state (docs/model.md §3), the reference's x(0).
pub fn case1_initial_state() -> PlantState {
    PlantState {
        q: Vec3::new(-1.8, 0.8, -0.6),
        qd: Vec3::zeros(),
        i: Vec3::repeat(0.1),
    }
}

/// Input held over the communication step that starts at step index k with size h.
pub fn scheduled_input(schedule: &[PlantInputs], k: usize, h: f64) -> PlantInputs {
    // Communication points are k·h; a segment boundary (multiple of 10 ms) is a communication
    // point for every h that divides 10 ms, so the input is constant over each step.
    let segment = ((k as f64 * h + 1e-9) / SEGMENT).floor() as usize;
    schedule[segment.min(schedule.len() - 1)]
}

/// Steps from the case 1 state with the scenario's schedule at communication step h; returns
/// the states at the times t_k = k h (t computed as k h, not a running sum, like an FMI master
/// following docs/interface.md "Runtime rules").
pub fn simulate_schedule(
    p: &PlantParams,
    schedule: &[PlantInputs],
    h: f64,
    t_end: f64,
) -> Result<Vec<(f64, PlantState)>, PlantError> {
    let steps = (t_end / h).round() as usize;
    let mut x = case1_initial_state();
    let mut out = Vec::with_capacity(steps + 1);
    out.push((0.0, x));
    for k in 0..steps {
        let t = k as f64 * h;
        x = step(p, t, h, &x, &scheduled_input(schedule, k, h))?;
        out.push(((k + 1) as f64 * h, x));
    }
    Ok(out)
}

/// Largest |Δ| / (1 + |x_ref|) per quantity (q, q̇, I) over the reference points that fall on
/// communication points of the simulation.
pub fn max_scaled_errors(
    simulated: &[(f64, PlantState)],
    reference: &[ReferencePoint],
) -> [f64; 3] {
    let mut worst = [0.0_f64; 3];
    let mut compared = 0;
    for point in reference {
        let Some((_, x)) = simulated
            .iter()
            .find(|(t, _)| (t - point.time).abs() < 1e-9)
        else {
            continue;
        };
        compared += 1;
        for (slot, (sim, refv)) in worst.iter_mut().zip([
            (&x.q, &point.state.q),
            (&x.qd, &point.state.qd),
            (&x.i, &point.state.i),
        ]) {
            for j in 0..3 {
                *slot = slot.max((sim[j] - refv[j]).abs() / (1.0 + refv[j].abs()));
            }
        }
    }
    assert!(compared >= 20, "only {compared} reference points compared");
    worst
}
