//! The plant as an FMU: its variable table (the one source of truth for value references, start
//! values, units, rules and `modelDescription.xml`) and its adapter to the runtime's
//! [`FmuModel`]. The only module of this crate that knows of FMI.

use std::sync::OnceLock;

use fmi2::model_description::units::{self, Unit};
use fmi2::model_description::{
    Causality::{Input, Output, Parameter},
    DefaultExperiment, Dependencies, ModelInfo, ValueRule,
    Variability::{Continuous, Fixed},
    VariableTable,
};
use fmi2::{FmuModel, ModelError, Phase};
use serde::{Deserialize, Serialize};

use crate::integrator::MAX_SUBSTEP_ATTEMPTS;
use crate::{step, validate_initial_state, PlantInputs, PlantParams, PlantState, Vec3};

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

/// Case 1 of MODEL.md section 3: q(0) = [−1.8, 0.8, −0.6], q̇(0) = 0, I(0) = 0.1.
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

/// The FMU's identity.
pub const MODEL_IDENTIFIER: &str = "fmu_plant";

/// The variable table of `fmu_plant` (INTERFACE.md "Plant").
pub fn table() -> &'static VariableTable<PlantFmu> {
    static TABLE: OnceLock<VariableTable<PlantFmu>> = OnceLock::new();
    TABLE.get_or_init(build_table)
}

fn build_table() -> VariableTable<PlantFmu> {
    let info = ModelInfo {
        model_identifier: MODEL_IDENTIFIER,
        model_name: "RRP manipulator with DC motors",
        description: "Revolute-revolute-prismatic (Stanford-type) arm driven by three DC motors, \
                      with rigid-body and armature disturbances, joint friction and an external \
                      interaction force (MODEL.md section 1)",
        author: "fmu-barrier-control project",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 1e-4,
        },
    };
    let mut t = VariableTable::new(info, PlantFmu::default);

    // Inputs: held over each step.
    t.real_per_joint(
        "U",
        Input,
        Continuous,
        units::EVERY_JOINT_VOLT,
        "armature voltage applied to motor",
        |m, i| m.inputs.u[i],
        Some(|m, i, v| m.inputs.u[i] = v),
    );
    t.real_per_joint(
        "f_ext",
        Input,
        Continuous,
        units::JOINT_FORCE,
        "external generalized force at the joint, positive along the joint: \
         M qdd + C qd + G = KN I - d_r - f + f_ext",
        |m, i| m.inputs.f_ext[i],
        Some(|m, i, v| m.inputs.f_ext[i] = v),
    );

    // Outputs: functions of the state only (no direct feedthrough).
    t.real_per_joint(
        "q",
        Output,
        Continuous,
        units::JOINT_POSITION,
        "joint position",
        |m, i| m.state.q[i],
        None,
    )
    .depends_on(Dependencies::Nothing);
    t.real_per_joint(
        "qd",
        Output,
        Continuous,
        units::JOINT_VELOCITY,
        "joint velocity",
        |m, i| m.state.qd[i],
        None,
    )
    .depends_on(Dependencies::Nothing);
    t.real_per_joint(
        "I",
        Output,
        Continuous,
        units::EVERY_JOINT_AMPERE,
        "armature current",
        |m, i| m.state.i[i],
        None,
    )
    .depends_on(Dependencies::Nothing);
    t.real_per_joint(
        "tau",
        Output,
        Continuous,
        units::JOINT_FORCE,
        "motor torque (force for joint 3) KN I",
        |m, i| m.params.kn[i] * m.state.i[i],
        None,
    )
    .depends_on(Dependencies::Nothing);

    // Rigid body, MODEL.md 1.1.
    let scalars: [ScalarParameter; 6] = [
        (
            "m1",
            units::KILOGRAM,
            "mass of link 1 (vertical column; does not enter M, C, G)",
            ValueRule::NonNegative,
            |m, _| m.params.m1,
            |m, _, v| m.params.m1 = v,
        ),
        (
            "m2",
            units::KILOGRAM,
            "mass of link 2 (uniform thin rod)",
            ValueRule::Positive,
            |m, _| m.params.m2,
            |m, _, v| m.params.m2 = v,
        ),
        (
            "m3",
            units::KILOGRAM,
            "mass of the slider (point mass at r = L2 + q3)",
            ValueRule::Positive,
            |m, _| m.params.m3,
            |m, _, v| m.params.m3 = v,
        ),
        (
            "L1",
            units::METRE,
            "height of link 1 (does not enter M, C, G)",
            ValueRule::NonNegative,
            |m, _| m.params.l1,
            |m, _, v| m.params.l1 = v,
        ),
        (
            "L2",
            units::METRE,
            "length of link 2",
            ValueRule::Positive,
            |m, _| m.params.l2,
            |m, _, v| m.params.l2 = v,
        ),
        (
            "g",
            units::METRE_PER_SECOND2,
            "gravitational acceleration",
            ValueRule::NonNegative,
            |m, _| m.params.g,
            |m, _, v| m.params.g = v,
        ),
    ];
    for (name, unit, description, rule, get, set) in scalars {
        t.real(name, Parameter, Fixed, unit, description, get, Some(set))
            .rule(rule);
    }

    // Motors, MODEL.md 1.2.
    t.real_per_joint(
        "R",
        Parameter,
        Fixed,
        units::EVERY_JOINT_OHM,
        "armature resistance",
        |m, i| m.params.r[i],
        Some(|m, i, v| m.params.r[i] = v),
    )
    .rule(ValueRule::Positive);
    t.real_per_joint(
        "La",
        Parameter,
        Fixed,
        units::EVERY_JOINT_HENRY,
        "armature inductance",
        |m, i| m.params.la[i],
        Some(|m, i, v| m.params.la[i] = v),
    )
    .rule(ValueRule::Positive);
    t.real_per_joint(
        "Ke",
        Parameter,
        Fixed,
        units::JOINT_BACK_EMF_CONSTANT,
        "back-EMF constant",
        |m, i| m.params.ke[i],
        Some(|m, i, v| m.params.ke[i] = v),
    )
    .rule(ValueRule::Positive);
    t.real_per_joint(
        "KN",
        Parameter,
        Fixed,
        units::JOINT_TORQUE_CONSTANT,
        "torque constant, tau = KN I",
        |m, i| m.params.kn[i],
        Some(|m, i, v| m.params.kn[i] = v),
    )
    .rule(ValueRule::Positive);

    // Initial state.
    t.real_per_joint(
        "q0",
        Parameter,
        Fixed,
        units::JOINT_POSITION,
        "initial joint position",
        |m, i| m.initial.q[i],
        Some(|m, i, v| m.initial.q[i] = v),
    );
    t.real_per_joint(
        "qd0",
        Parameter,
        Fixed,
        units::JOINT_VELOCITY,
        "initial joint velocity",
        |m, i| m.initial.qd[i],
        Some(|m, i, v| m.initial.qd[i] = v),
    );
    t.real_per_joint(
        "I0",
        Parameter,
        Fixed,
        units::EVERY_JOINT_AMPERE,
        "initial armature current",
        |m, i| m.initial.i[i],
        Some(|m, i, v| m.initial.i[i] = v),
    );

    // Disturbance switches, MODEL.md 1.3.
    t.boolean(
        "enable_dr",
        Parameter,
        Fixed,
        "rigid-body disturbance d_r = [2 sin t, 3 |q|, 6 |qd|] on",
        |m, _| m.params.enable_dr,
        Some(|m, _, v| m.params.enable_dr = v),
    );
    t.boolean(
        "enable_da",
        Parameter,
        Fixed,
        "armature disturbance d_a = [exp(-2t), 0.2 sin t, 0.5 exp(-5t)] on",
        |m, _| m.params.enable_da,
        Some(|m, _, v| m.params.enable_da = v),
    );
    t.boolean(
        "enable_f",
        Parameter,
        Fixed,
        "joint friction f = [2 sin q1, 2 cos q2, sin q3] on",
        |m, _| m.params.enable_f,
        Some(|m, _, v| m.params.enable_f = v),
    );

    // The integrator (embedded Dormand-Prince 5(4), see the crate README).
    t.real(
        "rtol",
        Parameter,
        Fixed,
        units::ONE,
        "relative tolerance of the plant integrator's local error (1e-14 to 1e-2)",
        |m, _| m.params.integrator.rtol,
        Some(|m, _, v| m.params.integrator.rtol = v),
    )
    .rule(ValueRule::Positive);
    t.real(
        "atol",
        Parameter,
        Fixed,
        units::ONE,
        "absolute tolerance of the plant integrator's local error, in the state's units",
        |m, _| m.params.integrator.atol,
        Some(|m, _, v| m.params.integrator.atol = v),
    )
    .rule(ValueRule::Positive);
    t.real(
        "max_substep",
        Parameter,
        Fixed,
        units::SECOND,
        "largest integrator sub-step",
        |m, _| m.params.integrator.max_substep,
        Some(|m, _, v| m.params.integrator.max_substep = v),
    )
    .rule(ValueRule::Positive);

    t
}

type GetF = fn(&PlantFmu, usize) -> f64;
type SetF = fn(&mut PlantFmu, usize, f64);
/// name, unit, description, rule, getter, setter
type ScalarParameter = (&'static str, Unit, &'static str, ValueRule, GetF, SetF);

/// The `tau` outputs, K_N I, overflow for large enough finite K_N and I (both allowed by their
/// rules): no output may be NaN or infinite (INTERFACE.md "Bad input"), so such a state is
/// refused. `current` names I in the message (`"I0"` for the initial state, `"I"` otherwise).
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
    fn table() -> &'static VariableTable<Self> {
        table()
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        self.params
            .validate()
            .and_then(|()| self.params.integrator.validate())
            .and_then(|()| validate_initial_state(&self.initial))
            .map_err(|e| ModelError::new(e.to_string()))?;
        check_torques(&self.params, &self.initial, "I0").map_err(ModelError::new)?;
        self.state = self.initial;
        Ok(())
    }

    fn update_outputs(&mut self, _time: f64, phase: Phase) -> Result<(), ModelError> {
        // The outputs are read straight off the state; during initialization the state is
        // whatever the initial-state parameters currently say.
        if phase == Phase::Initialization {
            self.state = self.initial;
            check_torques(&self.params, &self.state, "I0").map_err(ModelError::new)?;
        }
        Ok(())
    }

    fn do_step(&mut self, time: f64, step_size: f64) -> Result<(), ModelError> {
        // A step that needs more sub-steps of max_substep than the integrator's budget fails
        // after the whole budget (a second or more, much longer with a subnormal max_substep):
        // fail it at once, with the same outcome.
        let needed = step_size / self.params.integrator.max_substep;
        if needed > f64::from(MAX_SUBSTEP_ATTEMPTS) {
            return Err(ModelError::new(format!(
                "plant integration cannot cover h = {step_size} s from t = {time} s: it needs at \
                 least {needed:.3e} sub-steps of max_substep = {:e} s, more than the \
                 {MAX_SUBSTEP_ATTEMPTS} of one step (raise max_substep or use a shorter step)",
                self.params.integrator.max_substep
            )));
        }
        let next = step(&self.params, time, step_size, &self.state, &self.inputs)
            .map_err(|e| ModelError::new(e.to_string()))?;
        check_torques(&self.params, &next, "I")
            .map_err(|e| ModelError::new(format!("at t = {} s {e}", time + step_size)))?;
        self.state = next;
        Ok(())
    }
}
