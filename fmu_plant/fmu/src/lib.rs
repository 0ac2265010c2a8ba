//! The plant of docs/model.md section 1 as an FMU, without its C ABI: [`PlantFmu`] is what one
//! instance holds, [`table()`] its variables (the one source of truth of both descriptions and
//! both runtimes), and its [`FmuModel`](model_description::FmuModel) implementation the
//! adapter to `plant_model`. The cdylibs `fmu_plant` (FMI 2.0) and `fmu_plant_fmi3` export the C
//! ABI for it.

mod adapter;
mod table;

use plant_model::{PlantInputs, PlantParams, PlantState, Vec3};
use serde::{Deserialize, Serialize};

pub use table::{table, MODEL_IDENTIFIER};

/// Everything one plant instance holds: parameters, the initial state they give, the held
/// inputs and the state. No heap data, so a copy for a transactional step does not allocate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantFmu {
    pub params: PlantParams,
    /// `q0 qd0 I0`: the state at the start time.
    pub initial: PlantState,
    /// `U`, `f_ext`, held over each step.
    pub inputs: PlantInputs,
    pub state: PlantState,
}

/// Case 1 of docs/model.md section 3: q(0) = [−1.8, 0.8, −0.6], q̇(0) = 0, I(0) = 0.1.
pub fn case1_initial_state() -> PlantState {
    PlantState {
        q: Vec3::new(-1.8, 0.8, -0.6),
        qd: Vec3::zeros(),
        i: Vec3::repeat(0.1),
    }
}

impl Default for PlantFmu {
    fn default() -> Self {
        let initial = case1_initial_state();
        PlantFmu {
            params: PlantParams::default(),
            initial,
            inputs: PlantInputs::default(),
            state: initial,
        }
    }
}
