//! `plant_model` behind the runtimes' model trait: the initial state from the parameters, the
//! outputs off the state, one `plant_model::step` per communication step.

use model_description::{check_rules, FmuModel, ModelError, Phase, VariableTable};
use plant_model::{step, PlantParams, PlantState};

use crate::{table, PlantFmu};

/// The `tau` outputs, K_N I, overflow for large enough finite K_N and I (both allowed by their
/// rules): no output may be NaN or infinite (docs/interface.md, "Bad input"), so such a state
/// is refused. `current` names I in the message (`"I0"` for the initial state, `"I"` otherwise).
fn check_torques(params: &PlantParams, state: &PlantState, current: &str) -> Result<(), String> {
    for i in 0..3 {
        let tau = params.kn[i] * state.i[i];
        if !tau.is_finite() {
            return Err(format!(
                "the motor torque tau[{j}] = KN[{j}]*{current}[{j}] = {tau} is not finite \
                 (KN[{j}] = {kn}, {current}[{j}] = {current_value}: too large for floating-point \
                 arithmetic)",
                j = i + 1,
                kn = params.kn[i],
                current_value = state.i[i],
            ));
        }
    }
    Ok(())
}

impl FmuModel for PlantFmu {
    // update_outputs and do_step compute into locals and assign only when every check passed.
    const TRANSACTIONAL: bool = true;

    fn table() -> &'static VariableTable<Self> {
        table()
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        check_rules(table(), self)?;
        check_torques(&self.params, &self.initial, "I0").map_err(ModelError::new)?;
        self.state = self.initial;
        Ok(())
    }

    fn update_outputs(&mut self, _time: f64, phase: Phase) -> Result<(), ModelError> {
        // The outputs are read straight off the state; during initialization the state is
        // whatever the initial-state parameters currently say.
        if phase == Phase::Initialization {
            check_torques(&self.params, &self.initial, "I0").map_err(ModelError::new)?;
            self.state = self.initial;
        }
        Ok(())
    }

    fn do_step(&mut self, time: f64, step_size: f64) -> Result<(), ModelError> {
        let next = step(&self.params, time, step_size, &self.state, &self.inputs)
            .map_err(|e| ModelError::new(e.to_string()))?;
        check_torques(&self.params, &next, "I")
            .map_err(|e| ModelError::new(format!("at t = {} s {e}", time + step_size)))?;
        self.state = next;
        Ok(())
    }
}
