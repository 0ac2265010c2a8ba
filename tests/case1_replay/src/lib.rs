//! Case 1 (`scenarios/case1.toml`: every FMU default) replayed for one unit on its own: the
//! monolithic sampled loop of the model crates, exactly as an FMI master runs the two FMUs
//! (docs/interface.md "The closed loop": at t_k the controller reads the plant state and computes
//! U, U is held over [t_k, t_k + h] while the plant integrates, the adaptive states advance over
//! the step). Feeding its U to the plant FMU (or its states to the controller FMU) reproduces the
//! closed loop, so a unit is driven through exactly the states and inputs of case 1, and what it
//! outputs can be compared with the loop's values.
//!
//! This is `system_tests::closed_loop::run_sampled` on the FMU defaults, written again here
//! because the conformance crates, whose no-allocation tests use it (FMI 2.0 and FMI 3.0 alike),
//! cannot depend on `system_tests` (which depends on them).

use controller_fmu::ControllerFmu;
use controller_model::{
    advance_adaptation_held, evaluate, reference_in_use, AdaptiveState, HoldFactors, Measurement,
};
use plant_fmu::PlantFmu;
use plant_model::PlantInputs;

/// The trajectory of `steps` communication steps of size `h`: `x[k]` = plant outputs (q, q̇, I
/// per joint, joint 1 first in each) at t_k = k h for k = 0..=steps, `u[k]` = the U held over
/// [t_k, t_k + h], `u_after_step[k]` = the controller's U at t_(k+1) with the measurement
/// `x[k]` still its input (what a master reads after fmi3DoStep when it sets the measurement
/// before the step and never enters Event Mode).
pub struct Replay {
    pub h: f64,
    pub x: Vec<[f64; 9]>,
    pub u: Vec<[f64; 3]>,
    pub u_after_step: Vec<[f64; 3]>,
}

impl Replay {
    /// Communication steps replayed.
    pub fn steps(&self) -> usize {
        self.u.len()
    }
}

/// Stop time and step size of `scenarios/case1.toml`, which must set no parameter (the replay
/// runs the FMU defaults).
fn case1_experiment() -> Result<(f64, f64), String> {
    let path = test_support::repo_root().join("scenarios/case1.toml");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let scenario: toml::Table = text
        .parse()
        .map_err(|e| format!("{} is not TOML: {e}", path.display()))?;
    for section in ["plant", "controller"] {
        let empty = scenario
            .get(section)
            .and_then(toml::Value::as_table)
            .is_some_and(toml::Table::is_empty);
        if !empty {
            return Err(format!(
                "case1.toml sets [{section}] entries (or has no [{section}] table): this replay \
                 runs the FMU defaults only"
            ));
        }
    }
    let number = |key: &str| {
        scenario
            .get(key)
            .and_then(toml::Value::as_float)
            .ok_or_else(|| format!("case1.toml has no number {key}"))
    };
    Ok((number("stop_time")?, number("step_size")?))
}

/// Case 1 over its whole stop time: `stop_time / h` steps. `Err` says what in
/// `scenarios/case1.toml` or in the loop went wrong.
pub fn replay() -> Result<Replay, String> {
    let (stop_time, h) = case1_experiment()?;
    let steps = (stop_time / h).round() as usize;
    let mut plant = PlantFmu::default();
    plant.state = plant.initial;
    let controller = ControllerFmu::default();
    let params = &controller.params;
    let mut adaptive = AdaptiveState::initial(params);
    let hold = HoldFactors::new(params, h);
    let mut replay = Replay {
        h,
        x: Vec::with_capacity(steps + 1),
        u: Vec::with_capacity(steps),
        u_after_step: Vec::with_capacity(steps),
    };
    let outputs = |x: &plant_model::PlantState| {
        [
            x.q[0], x.q[1], x.q[2], x.qd[0], x.qd[1], x.qd[2], x.i[0], x.i[1], x.i[2],
        ]
    };
    let controller_at = |adaptive: &AdaptiveState, measurement: &Measurement, time: f64| {
        let reference = reference_in_use(params, time, &controller.external);
        evaluate(params, adaptive, measurement, &reference, time)
            .map_err(|v| format!("the controller at t = {time}: {v}"))
    };
    for k in 0..steps {
        let time = k as f64 * h;
        let x = plant.state;
        let measurement = Measurement {
            q: x.q,
            qd: x.qd,
            i: x.i,
        };
        let output = controller_at(&adaptive, &measurement, time)?;
        let inputs = PlantInputs {
            u: output.u_sat,
            f_ext: plant.inputs.f_ext,
        };
        plant.state = plant_model::step(&plant.params, time, h, &x, &inputs)
            .map_err(|e| format!("the plant at t = {time}: {e}"))?;
        adaptive = advance_adaptation_held(params, &adaptive, &output, h, &hold);
        let after_step = controller_at(&adaptive, &measurement, (k + 1) as f64 * h)?;
        replay.x.push(outputs(&x));
        replay
            .u
            .push([output.u_sat[0], output.u_sat[1], output.u_sat[2]]);
        replay.u_after_step.push([
            after_step.u_sat[0],
            after_step.u_sat[1],
            after_step.u_sat[2],
        ]);
    }
    replay.x.push(outputs(&plant.state));
    Ok(replay)
}
