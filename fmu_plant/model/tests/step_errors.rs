//! What `step` refuses and how it says so (docs/interface.md "Bad input"), and that it is
//! deterministic and pure.

mod common;

use common::{case1_initial_state, input_schedule, simulate_schedule};
use plant_model::{step, PlantError, PlantInputs, PlantParams, PlantState, Vec3, Q2_LIMIT};

fn rising_elevation_state(q2: f64, qd2: f64) -> PlantState {
    PlantState {
        q: Vec3::new(0.0, q2, 0.1),
        qd: Vec3::new(0.0, qd2, 0.0),
        i: Vec3::zeros(),
    }
}

fn no_disturbances() -> PlantParams {
    PlantParams {
        enable_dr: false,
        enable_da: false,
        enable_f: false,
        ..PlantParams::default()
    }
}

/// Joint 2 swung up through π/2 inside one long step: refused at the sub-step that reaches
/// |q2| ≥ π/2 − 1e-6, with joint 2 and the time in the error and its message.
#[test]
fn refuses_q2_reaching_the_singularity_inside_a_step() {
    // Joint 1 at rest with no torque on it (disturbances off, I1 = U1 = 0), so q̈1 stays exactly
    // 0 and nothing but the guard stops joint 2 (its own equation is regular at π/2).
    let p = no_disturbances();
    let x = rising_elevation_state(1.5, 5.0);
    let inputs = PlantInputs {
        u: Vec3::new(0.0, 20.0, 0.0),
        f_ext: Vec3::zeros(),
    };
    let error = match step(&p, 2.0, 0.1, &x, &inputs) {
        Err(e) => e,
        Ok(x) => panic!("step through pi/2 accepted: {x:?}"),
    };
    let PlantError::SingularInertia { joint, q2, time } = error else {
        panic!("expected SingularInertia, got {error:?}");
    };
    assert_eq!(joint, 2);
    assert!(q2 >= Q2_LIMIT, "q2 = {q2}");
    // At ≈ 5 rad/s from 1.5 rad, π/2 is reached after ≈ 0.014 s; the sub-steps there are at
    // most 1e-3 s (max_substep), so the time is within a few ms of that.
    assert!((2.005..2.03).contains(&time), "time {time}");
    let message = error.to_string();
    assert!(message.contains("joint 2"), "{message}");
    assert!(message.contains(&format!("t = {time}")), "{message}");
    assert!(message.contains("singular"), "{message}");
}

/// A start state already at the limit is refused at the step's start time.
#[test]
fn refuses_a_start_state_at_the_singularity() {
    let p = PlantParams::default();
    for q2 in [Q2_LIMIT, -Q2_LIMIT, std::f64::consts::FRAC_PI_2, 2.0] {
        let x = rising_elevation_state(q2, 0.0);
        match step(&p, 0.5, 1e-4, &x, &PlantInputs::default()) {
            Err(PlantError::SingularInertia { joint: 2, time, .. }) => assert_eq!(time, 0.5),
            other => panic!("q2 = {q2}: expected SingularInertia, got {other:?}"),
        }
    }
}

/// With every disturbance on, joint 1 is driven too and its inertia A cos² q2 vanishes on the
/// way to π/2: however the integration ends, no accepted state is non-finite or past the
/// limit, and the failure names a joint and a time.
#[test]
fn never_returns_a_state_past_the_limit_while_driven_to_it() {
    let p = PlantParams::default();
    let mut x = rising_elevation_state(1.4, 4.0);
    x.i = Vec3::new(0.5, 0.0, 0.0);
    let inputs = PlantInputs {
        u: Vec3::new(5.0, 25.0, 0.0),
        f_ext: Vec3::zeros(),
    };
    let h = 1e-3;
    for k in 0..1000 {
        let t = k as f64 * h;
        match step(&p, t, h, &x, &inputs) {
            Ok(next) => {
                assert!(next.is_finite() && next.q[1].abs() < Q2_LIMIT, "{next:?}");
                x = next;
            }
            Err(error) => {
                let message = error.to_string();
                eprintln!("stopped: {message}");
                assert!(message.contains("t = "), "{message}");
                assert!(message.contains('['), "no joint named: {message}");
                return;
            }
        }
    }
    panic!("the arm never reached the singularity: {x:?}");
}

/// Non-finite state or input: refused up front, naming quantity, joint and time.
#[test]
fn refuses_non_finite_state_and_input() {
    let p = PlantParams::default();
    let mut x = case1_initial_state();
    x.qd[1] = f64::NAN;
    let Err(error) = step(&p, 0.25, 1e-4, &x, &PlantInputs::default()) else {
        panic!("NaN state accepted");
    };
    assert_eq!(
        error,
        PlantError::NonFiniteState {
            quantity: "qd",
            joint: 2,
            time: 0.25
        }
    );
    let message = error.to_string();
    assert!(
        message.contains("qd[2]") && message.contains("t = 0.25"),
        "{message}"
    );

    let inputs = PlantInputs {
        u: Vec3::new(0.0, 0.0, f64::INFINITY),
        f_ext: Vec3::zeros(),
    };
    match step(&p, 0.25, 1e-4, &case1_initial_state(), &inputs) {
        Err(
            e @ PlantError::NonFiniteInput {
                input: "U",
                joint: 3,
                ..
            },
        ) => {
            assert!(e.to_string().contains("U[3]"), "{e}");
        }
        other => panic!("expected NonFiniteInput, got {other:?}"),
    }
}

/// A state so large that the derivative overflows: an error naming a joint, never an Ok with
/// inf/NaN, never a hang.
#[test]
fn overflow_inside_the_step_is_an_error() {
    let p = PlantParams::default();
    let mut x = case1_initial_state();
    x.qd[0] = 1e160; // q̇1² overflows in C q̇
    let result = step(&p, 0.0, 1e-4, &x, &PlantInputs::default());
    match result {
        Err(e @ (PlantError::NonFiniteState { .. } | PlantError::StepSizeUnderflow { .. })) => {
            let message = e.to_string();
            eprintln!("overflow: {message}");
            assert!(
                message.contains('[') && message.contains("t = "),
                "{message}"
            );
        }
        other => panic!("expected a non-finite/underflow error, got {other:?}"),
    }
}

/// Bad t or h is refused, including NaN (which slips through `h <= 0`).
#[test]
fn refuses_bad_time_or_step_size() {
    let p = PlantParams::default();
    let x = case1_initial_state();
    for (t, h) in [
        (0.0, 0.0),
        (0.0, -1e-4),
        (0.0, f64::NAN),
        (0.0, f64::INFINITY),
        (f64::NAN, 1e-4),
        (1e10, 1e-10), // t + h == t
    ] {
        match step(&p, t, h, &x, &PlantInputs::default()) {
            Err(PlantError::InvalidStep { .. }) => {}
            other => panic!("t = {t}, h = {h}: expected InvalidStep, got {other:?}"),
        }
    }
    let mut bad = p;
    bad.integrator.max_substep = 0.0;
    match step(&bad, 0.0, 1e-4, &x, &PlantInputs::default()) {
        Err(PlantError::InvalidSettings { setting, .. }) => assert_eq!(setting, "max_substep"),
        other => panic!("expected InvalidSettings, got {other:?}"),
    }
}

/// A step that needs more sub-steps of max_substep than one call may take fails at once,
/// naming max_substep, instead of after the whole budget.
#[test]
fn step_beyond_the_substep_budget_fails_at_once() {
    let x = PlantState {
        q: Vec3::new(-1.8, 0.8, -0.6),
        qd: Vec3::zeros(),
        i: Vec3::repeat(0.1),
    };
    let mut p = PlantParams::default();
    p.integrator.max_substep = 5e-324;
    match step(&p, 0.0, 1e-4, &x, &PlantInputs::default()) {
        Err(error @ PlantError::SubstepBudget { .. }) => {
            assert!(error.to_string().contains("max_substep"), "{error}");
        }
        other => panic!("expected SubstepBudget, got {other:?}"),
    }
}

/// Same inputs, same bits: two runs of the open-loop schedule agree exactly, and a step does
/// not depend on what was stepped before (no hidden integrator state), which FMU state
/// save/restore relies on.
#[test]
fn step_is_deterministic_and_pure() {
    let p = PlantParams::default();
    let schedule = input_schedule("fext");
    let bits = |run: &[(f64, PlantState)]| -> Vec<u64> {
        run.iter()
            .flat_map(|(_, x)| {
                x.to_vector()
                    .iter()
                    .map(|v| v.to_bits())
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let (Ok(first), Ok(second)) = (
        simulate_schedule(&p, &schedule, 1e-3, 0.1),
        simulate_schedule(&p, &schedule, 1e-3, 0.1),
    ) else {
        panic!("simulation failed");
    };
    assert_eq!(bits(&first), bits(&second));
    // Re-stepping a stored state reproduces the stored successor bit for bit.
    let k = 37;
    let (t, x) = first[k];
    let Ok(again) = step(
        &p,
        t,
        1e-3,
        &x,
        &common::scheduled_input(&schedule, k, 1e-3),
    ) else {
        panic!("step failed");
    };
    assert_eq!(bits(&[(0.0, again)]), bits(&first[k + 1..k + 2]));
}
