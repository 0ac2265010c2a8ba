//! Case 1 (`scenarios/case1.toml`: every FMU default) replayed for one unit on its own: the
//! monolithic sampled loop of the model crates, exactly as an FMI master runs the two FMUs
//! (docs/interface.md "The closed loop": at t_k the controller reads the plant state and computes
//! U, U is held over [t_k, t_k + h] while the plant integrates, the adaptive states advance over
//! the step). Feeding its U to the plant FMU (or its states to the controller FMU) reproduces the
//! closed loop, so a unit is driven through exactly the states and inputs of case 1.
//!
//! This is `system_tests::closed_loop::run_sampled` on the FMU defaults, written again here
//! because this crate cannot depend on `system_tests` (which depends on it).
#![allow(dead_code, clippy::expect_used)]

use controller_fmu::ControllerFmu;
use controller_model::{
    advance_adaptation_held, evaluate, reference_in_use, AdaptiveState, HoldFactors, Measurement,
};
use plant_fmu::PlantFmu;
use plant_model::PlantInputs;

/// The trajectory: `x[k]` = plant outputs (q, q̇, I) at t_k in the order of [`measured`],
/// `u[k]` = the U held over [t_k, t_k + h].
pub struct Replay {
    pub h: f64,
    pub x: Vec<[f64; 9]>,
    pub u: Vec<[f64; 3]>,
}

impl Replay {
    /// Communication steps replayed.
    pub fn steps(&self) -> usize {
        self.u.len()
    }
}

/// `name[1]`, `name[2]`, `name[3]`: the FMI 2.0 scalars of a per-joint variable.
pub fn per_joint(base: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{base}[{i}]")).collect()
}

/// The plant outputs the controller measures, in the order of the controller's inputs:
/// q, q̇, I per joint.
pub fn measured() -> Vec<String> {
    ["q", "qd", "I"].iter().flat_map(|b| per_joint(b)).collect()
}

/// Stop time and step size of `scenarios/case1.toml`, which must set no parameter (the replay
/// runs the FMU defaults).
fn case1_experiment() -> (f64, f64) {
    let path = test_support::repo_root().join("scenarios/case1.toml");
    let text = std::fs::read_to_string(&path).expect("scenarios/case1.toml");
    let scenario: toml::Table = text.parse().expect("case1.toml is TOML");
    for section in ["plant", "controller"] {
        let empty = scenario
            .get(section)
            .and_then(toml::Value::as_table)
            .is_some_and(toml::Table::is_empty);
        assert!(
            empty,
            "case1.toml sets [{section}] entries: this replay runs the FMU defaults only"
        );
    }
    let number = |key: &str| {
        scenario
            .get(key)
            .and_then(toml::Value::as_float)
            .unwrap_or_else(|| panic!("case1.toml has no number {key}"))
    };
    (number("stop_time"), number("step_size"))
}

/// Case 1 over its whole stop time: `stop_time / h` steps.
pub fn replay() -> Replay {
    let (stop_time, h) = case1_experiment();
    let steps = (stop_time / h).round() as usize;
    let mut plant = PlantFmu::default();
    plant.state = plant.initial;
    let controller = ControllerFmu::default();
    let params = &controller.params;
    let mut adaptive = AdaptiveState::initial(params);
    let hold = HoldFactors::new(params, h);
    let mut replay = Replay {
        h,
        x: Vec::with_capacity(steps),
        u: Vec::with_capacity(steps),
    };
    for k in 0..steps {
        let time = k as f64 * h;
        let x = plant.state;
        let measurement = Measurement {
            q: x.q,
            qd: x.qd,
            i: x.i,
        };
        let reference = reference_in_use(params, time, &controller.external);
        let output = evaluate(params, &adaptive, &measurement, &reference, time)
            .unwrap_or_else(|v| panic!("the controller at t = {time}: {v}"));
        let inputs = PlantInputs {
            u: output.u_sat,
            f_ext: plant.inputs.f_ext,
        };
        plant.state = plant_model::step(&plant.params, time, h, &x, &inputs)
            .unwrap_or_else(|e| panic!("the plant at t = {time}: {e}"));
        adaptive = advance_adaptation_held(params, &adaptive, &output, h, &hold);
        replay.x.push([
            x.q[0], x.q[1], x.q[2], x.qd[0], x.qd[1], x.qd[2], x.i[0], x.i[1], x.i[2],
        ]);
        replay
            .u
            .push([output.u_sat[0], output.u_sat[1], output.u_sat[2]]);
    }
    replay
}
