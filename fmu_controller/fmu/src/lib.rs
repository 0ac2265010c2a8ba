//! The controller of docs/model.md section 2 as an FMU, without its C ABI: [`ControllerFmu`] is
//! what one instance holds, [`table()`] its variables (the one source of truth of both
//! descriptions and both runtimes), and its [`FmuModel`](model_description::FmuModel)
//! implementation the adapter to `controller_model`. The cdylibs `fmu_controller` (FMI 2.0) and
//! `fmu_controller_fmi3` export the C ABI for it.

mod adapter;
mod table;

use controller_model::{
    builtin_reference, AdaptiveState, ControllerOutput, ControllerParams, HoldFactors, Measurement,
    Reference, Vec3,
};
use serde::{Deserialize, Serialize};

pub use table::{table, ADAPTATION_METHOD, MODEL_IDENTIFIER};

/// Everything one controller instance holds. No heap data, so a copy for a transactional step
/// does not allocate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerFmu {
    pub params: ControllerParams,
    /// `q qd I`: the measurements, held over a step.
    pub measurement: Measurement,
    /// Whether a measurement input has been set since instantiation (or Reset): a joint that
    /// leaves its bounds with inputs never set points at an unconnected input, not at the step.
    pub measured: bool,
    /// `ref_*`: the external reference and bounds, read only when `external_reference`.
    pub external: Reference,
    /// Ŵ1, Ŵ2, D̂_r, D̂_a at the current time.
    pub adaptive: AdaptiveState,
    /// The outputs computed from the current inputs (the runtime keeps them up to date).
    pub output: ControllerOutput,
    /// The experiment's start time: a violation there is an infeasible initial position.
    pub start_time: f64,
    /// The exact-hold factors of the last step (kept while the step size and the gains are).
    pub hold: HoldFactors,
}

impl Default for ControllerFmu {
    fn default() -> Self {
        let params = ControllerParams::default();
        ControllerFmu {
            params,
            // Inputs start at 0: x_d(0) = 0 lies inside every bound, so an instance that has not
            // been fed yet is feasible (docs/interface.md).
            measurement: Measurement {
                q: Vec3::zeros(),
                qd: Vec3::zeros(),
                i: Vec3::zeros(),
            },
            measured: false,
            // The ref_* inputs start at the built-in case-1 reference at t = 0.
            external: builtin_reference(&params, 0.0),
            adaptive: AdaptiveState::initial(&params),
            output: ControllerOutput::default(),
            start_time: 0.0,
            hold: HoldFactors::default(),
        }
    }
}
