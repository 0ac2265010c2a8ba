//! The closed loop of plant and controller without FMI, two ways:
//!
//! - [`run_continuous`]: one continuous-time ODE (plant state, and the adaptation laws (24)
//!   integrated together with it, no hold), with the plant crate's error-controlled
//!   Dormand–Prince 5(4) at a tight tolerance. The project's own continuous-time reference.
//! - [`run_sampled`]: exactly what an FMI master does with the two FMUs (docs/model.md §4):
//!   at t_k the controller reads the plant state and computes U, U is held over [t_k, t_k + h]
//!   while the plant integrates, the adaptive states advance over the step with the inputs held.
//!   The floor for the performance work.
//!
//! Both take the same [`ClosedLoopSetup`] (the FMUs' own data, so a scenario means the same) and
//! record the same [`Record`] at every `record_every` communication point.

use controller_fmu::ControllerFmu;
use controller_model::{
    adaptation_rates, advance_adaptation_held, evaluate, reference_in_use, AdaptiveState,
    ControllerOutput, HoldFactors, Measurement, Weights, N_JOINTS, N_NODES,
};
use nalgebra::SVector;
use plant_fmu::PlantFmu;
use plant_model::{derivative, step, IntegratorSettings, PlantInputs, PlantState};

use crate::scenario::{apply, Scenario};

/// The two units' parameters and initial states.
#[derive(Clone, Copy, Debug)]
pub struct ClosedLoopSetup {
    pub plant: PlantFmu,
    pub controller: ControllerFmu,
    pub stop_time: f64,
    pub step_size: f64,
}

impl ClosedLoopSetup {
    /// The defaults of both FMUs (case 1) with a scenario's entries applied through the FMUs'
    /// variable tables.
    pub fn from_scenario(scenario: &Scenario) -> Result<Self, String> {
        let mut plant = PlantFmu::default();
        apply(plant_fmu::table(), &scenario.plant, &mut plant)?;
        plant.state = plant.initial;
        let mut controller = ControllerFmu::default();
        apply(
            controller_fmu::table(),
            &scenario.controller,
            &mut controller,
        )?;
        controller.adaptive = AdaptiveState::initial(&controller.params);
        Ok(ClosedLoopSetup {
            plant,
            controller,
            stop_time: scenario.stop_time,
            step_size: scenario.step_size,
        })
    }
}

/// One recorded instant.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    pub time: f64,
    pub plant: PlantState,
    /// The controller's outputs at `time` (U is the value held over the following step).
    pub output: ControllerOutput,
    pub w1_norm: f64,
    pub w2_norm: f64,
}

/// A run: the samples, and why it stopped early if it did.
#[derive(Clone, Debug, Default)]
pub struct Record {
    pub samples: Vec<Sample>,
    pub failure: Option<String>,
}

fn measurement(x: &PlantState) -> Measurement {
    Measurement {
        q: x.q,
        qd: x.qd,
        i: x.i,
    }
}

/// One communication step of the sampled loop from t_k: returns the controller's outputs at
/// t_k and advances the plant state and adaptive states to t_k + h in place, with the hold
/// factors of h (`HoldFactors::new(&setup.controller.params, setup.step_size)`, computed once
/// per run as the controller FMU keeps them).
pub fn sampled_step(
    setup: &ClosedLoopSetup,
    hold: &HoldFactors,
    time: f64,
    plant: &mut PlantState,
    adaptive: &mut AdaptiveState,
) -> Result<ControllerOutput, String> {
    let params = &setup.controller.params;
    let reference = reference_in_use(params, time, &setup.controller.external);
    let output = evaluate(params, adaptive, &measurement(plant), &reference, time)
        .map_err(|v| v.to_string())?;
    let inputs = PlantInputs {
        u: output.u_sat,
        f_ext: setup.plant.inputs.f_ext,
    };
    *plant = step(&setup.plant.params, time, setup.step_size, plant, &inputs)
        .map_err(|e| e.to_string())?;
    *adaptive = advance_adaptation_held(params, adaptive, &output, setup.step_size, hold);
    Ok(output)
}

/// The sampled-data loop as an FMI master runs the two FMUs (Gauss–Seidel, controller first),
/// t_k = k h, recording every `record_every` steps.
pub fn run_sampled(setup: &ClosedLoopSetup, record_every: usize) -> Record {
    let steps = (setup.stop_time / setup.step_size).round() as usize;
    let mut plant = setup.plant.state;
    let mut adaptive = setup.controller.adaptive;
    let hold = HoldFactors::new(&setup.controller.params, setup.step_size);
    let mut record = Record::default();
    record.samples.reserve(steps / record_every.max(1) + 2);
    for k in 0..=steps {
        let time = k as f64 * setup.step_size;
        let before = (plant, adaptive);
        if k == steps {
            // The last point: outputs only.
            let params = &setup.controller.params;
            let reference = reference_in_use(params, time, &setup.controller.external);
            match evaluate(params, &adaptive, &measurement(&plant), &reference, time) {
                Ok(output) => push(&mut record, time, &plant, &adaptive, output),
                Err(v) => record.failure = Some(v.to_string()),
            }
            break;
        }
        match sampled_step(setup, &hold, time, &mut plant, &mut adaptive) {
            Ok(output) => {
                if k % record_every.max(1) == 0 {
                    push(&mut record, time, &before.0, &before.1, output);
                }
            }
            Err(message) => {
                record.failure = Some(message);
                break;
            }
        }
    }
    record
}

fn push(
    record: &mut Record,
    time: f64,
    plant: &PlantState,
    adaptive: &AdaptiveState,
    output: ControllerOutput,
) {
    record.samples.push(Sample {
        time,
        plant: *plant,
        output,
        w1_norm: adaptive.w1_norm(),
        w2_norm: adaptive.w2_norm(),
    });
}

/// Size of the continuous loop's state: plant x (9), Ŵ1 and Ŵ2 (l × n each), D̂_r, D̂_a.
pub const LOOP_STATE: usize = 9 + 2 * N_NODES * N_JOINTS + 2 * N_JOINTS;
type LoopVector = SVector<f64, LOOP_STATE>;

fn pack(x: &PlantState, a: &AdaptiveState) -> LoopVector {
    let mut y = LoopVector::zeros();
    y.fixed_rows_mut::<9>(0).copy_from(&x.to_vector());
    let w = N_NODES * N_JOINTS;
    y.fixed_rows_mut::<{ N_NODES * N_JOINTS }>(9)
        .copy_from_slice(a.w1.as_slice());
    y.fixed_rows_mut::<{ N_NODES * N_JOINTS }>(9 + w)
        .copy_from_slice(a.w2.as_slice());
    y.fixed_rows_mut::<3>(9 + 2 * w).copy_from(&a.dr);
    y.fixed_rows_mut::<3>(12 + 2 * w).copy_from(&a.da);
    y
}

fn unpack(y: &LoopVector) -> (PlantState, AdaptiveState) {
    let w = N_NODES * N_JOINTS;
    let x = PlantState::from_vector(&y.fixed_rows::<9>(0).into_owned());
    let a = AdaptiveState {
        w1: Weights::from_column_slice(y.fixed_rows::<{ N_NODES * N_JOINTS }>(9).as_slice()),
        w2: Weights::from_column_slice(y.fixed_rows::<{ N_NODES * N_JOINTS }>(9 + w).as_slice()),
        dr: y.fixed_rows::<3>(9 + 2 * w).into_owned(),
        da: y.fixed_rows::<3>(12 + 2 * w).into_owned(),
    };
    (x, a)
}

/// Tolerances of the continuous reference: tight enough that its own error (≲ 1e-9 in q) is far
/// below every difference it is used to measure (≥ 1e-6).
pub fn continuous_settings() -> IntegratorSettings {
    IntegratorSettings {
        rtol: 1e-11,
        atol: 1e-12,
        max_substep: 1e-3,
    }
}

/// The continuous-time closed loop, recorded every `record_interval` seconds.
pub fn run_continuous(
    setup: &ClosedLoopSetup,
    record_interval: f64,
    settings: &IntegratorSettings,
) -> Record {
    let controller = setup.controller;
    let plant_params = setup.plant.params;
    let f_ext = setup.plant.inputs.f_ext;
    let outputs_at = |t: f64, x: &PlantState, a: &AdaptiveState| {
        let reference = reference_in_use(&controller.params, t, &controller.external);
        evaluate(&controller.params, a, &measurement(x), &reference, t)
    };
    let rhs = |t: f64, y: &LoopVector| -> LoopVector {
        let (x, a) = unpack(y);
        match outputs_at(t, &x, &a) {
            Ok(output) => {
                let inputs = PlantInputs {
                    u: output.u_sat,
                    f_ext,
                };
                let dx = derivative(&plant_params, t, &x, &inputs);
                let da = adaptation_rates(&controller.params, &a, &output);
                pack(&dx, &da)
            }
            // A trial stage outside the bounds: a non-finite derivative makes the integrator
            // reject the sub-step and try a shorter one.
            Err(_) => LoopVector::repeat(f64::NAN),
        }
    };
    let mut record = Record::default();
    let intervals = (setup.stop_time / record_interval).round() as usize;
    let mut y = pack(&setup.plant.state, &setup.controller.adaptive);
    for k in 0..=intervals {
        let time = k as f64 * record_interval;
        let (x, a) = unpack(&y);
        match outputs_at(time, &x, &a) {
            Ok(output) => push(&mut record, time, &x, &a, output),
            Err(v) => {
                record.failure = Some(v.to_string());
                break;
            }
        }
        if k == intervals {
            break;
        }
        let next = (k + 1) as f64 * record_interval;
        match plant_model::integrator::integrate(
            rhs,
            |_, _| Ok::<(), ()>(()),
            time,
            next,
            &y,
            settings,
        ) {
            Ok((y_next, _)) => y = y_next,
            Err(e) => {
                record.failure = Some(format!("continuous loop failed at t = {time}: {e:?}"));
                break;
            }
        }
    }
    record
}
