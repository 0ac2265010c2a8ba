//! The variable table of `fmu_plant` (docs/interface.md, "Plant"): the one source of truth for
//! value references, start values, units, rules and dependencies of both standards.

use model_description::units::{
    AMPERE, CONVENTIONAL_ONE, HENRY, JOINT_BACK_EMF_CONSTANT, JOINT_FORCE, JOINT_POSITION,
    JOINT_TORQUE_CONSTANT, JOINT_VELOCITY, KILOGRAM, METRE, METRE_PER_SECOND2, OHM, ONE, SECOND,
    VOLT,
};
use model_description::{
    field, Access,
    Causality::{Input, Output, Parameter},
    DefaultExperiment, Dependencies, Dependency, ModelInfo, OutputDependencies,
    PerElement::{Joints, Same},
    Rule::{self, AbsBelow, Finite, NonNegative, Positive, Within},
    Shape::{Joints as JOINTS, Scalar},
    Standards::Both,
    Terminal, Value,
    Variability::{Continuous, Fixed},
    Variable, VariableTable,
};
use plant_model::{IntegratorSettings, Q2_LIMIT};

use crate::PlantFmu;

/// The FMU's identity: the name of its binary.
pub const MODEL_IDENTIFIER: &str = "fmu_plant";

/// The table of `fmu_plant`.
pub fn table() -> &'static VariableTable<PlantFmu> {
    &TABLE
}

static TABLE: VariableTable<PlantFmu> = VariableTable::new(INFO, PlantFmu::default, &VARIABLES);

const INFO: ModelInfo = ModelInfo {
    model_identifier: MODEL_IDENTIFIER,
    model_name: "RRP manipulator with DC motors",
    description: "Revolute-revolute-prismatic (Stanford-type) arm driven by three DC motors, \
                  with rigid-body and armature disturbances, joint friction and an external \
                  interaction force (eqs. (1)-(2) and Section 4 of the paper)",
    author: "fmu-barrier-control project",
    version: env!("CARGO_PKG_VERSION"),
    reference: "\u{201c}Neural Adaptive Tracking Control for an Uncertain Robot Manipulator \
                with Time-Varying Joint Space Constraints\u{201d}: the RRP manipulator with DC \
                motors, eqs. (1)-(2), with the disturbances and interaction force of Section 4.",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 1e-4,
    },
    event_mode: false,
    directional_derivatives: false,
    terminals: &TERMINALS,
};

/// The two connections of the closed loop, as the controller declares them too.
const TERMINALS: [Terminal; 2] = [
    Terminal {
        name: "measurements",
        kind: "org.fmu-barrier-control.measurements",
        description: "joint positions, velocities and armature currents (plant outputs)",
        members: &["q", "qd", "I"],
    },
    Terminal {
        name: "voltages",
        kind: "org.fmu-barrier-control.voltages",
        description: "armature voltages applied to the motors (plant input)",
        members: &["U"],
    },
];

/// `abs(q0[2])` below the singularity of M(q) at |q2| = π/2, with the margin the step uses.
const Q2_RULE: Rule = AbsBelow {
    bound: Q2_LIMIT,
    bound_text: "pi/2 - 1e-6",
    reason: "M(q) is singular at abs(q2) = pi/2, eq. (1)",
};

/// Outputs read straight off the state: no direct feedthrough while stepping.
const fn state_output(initial: &'static [Dependency]) -> model_description::Causality {
    Output(OutputDependencies {
        stepping: Dependencies::Nothing,
        initial: Dependencies::On(initial),
    })
}

static VARIABLES: [Variable<PlantFmu>; 25] = [
    // Inputs: held over each step.
    Variable {
        name: "U",
        description: "armature voltage applied to motor",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(Same(VOLT), Same(Finite), field!(inputs.u[i])),
        standards: Both,
    },
    Variable {
        name: "f_ext",
        description: "external generalized force at the joint, positive along the joint: \
                      M qdd + C qd + G = KN I - d_r - f + f_ext",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(JOINT_FORCE, Same(Finite), field!(inputs.f_ext[i])),
        standards: Both,
    },
    // Outputs: functions of the state only.
    Variable {
        name: "q",
        description: "joint position",
        shape: JOINTS,
        causality: state_output(&[Dependency::SameJoint("q0")]),
        variability: Continuous,
        value: Value::real(
            JOINT_POSITION,
            Same(Finite),
            Access::read(|m, i| m.state.q[i]),
        ),
        standards: Both,
    },
    Variable {
        name: "qd",
        description: "joint velocity",
        shape: JOINTS,
        causality: state_output(&[Dependency::SameJoint("qd0")]),
        variability: Continuous,
        value: Value::real(
            JOINT_VELOCITY,
            Same(Finite),
            Access::read(|m, i| m.state.qd[i]),
        ),
        standards: Both,
    },
    Variable {
        name: "I",
        description: "armature current",
        shape: JOINTS,
        causality: state_output(&[Dependency::SameJoint("I0")]),
        variability: Continuous,
        value: Value::real(
            Same(AMPERE),
            Same(Finite),
            Access::read(|m, i| m.state.i[i]),
        ),
        standards: Both,
    },
    Variable {
        name: "tau",
        description: "motor torque (force for joint 3) KN I",
        shape: JOINTS,
        causality: state_output(&[Dependency::SameJoint("KN"), Dependency::SameJoint("I0")]),
        variability: Continuous,
        value: Value::real(
            JOINT_FORCE,
            Same(Finite),
            Access::read(|m, i| m.params.kn[i] * m.state.i[i]),
        ),
        standards: Both,
    },
    // Rigid body, eq. (1) (docs/model.md §1.1).
    Variable {
        name: "m1",
        description: "mass of link 1 (vertical column; does not enter M, C, G)",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(KILOGRAM), Same(NonNegative), field!(params.m1)),
        standards: Both,
    },
    Variable {
        name: "m2",
        description: "mass of link 2 (uniform thin rod)",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(KILOGRAM), Same(Positive), field!(params.m2)),
        standards: Both,
    },
    Variable {
        name: "m3",
        description: "mass of the slider (point mass at r = L2 + q3)",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(KILOGRAM), Same(Positive), field!(params.m3)),
        standards: Both,
    },
    Variable {
        name: "L1",
        description: "height of link 1 (does not enter M, C, G)",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(METRE), Same(NonNegative), field!(params.l1)),
        standards: Both,
    },
    Variable {
        name: "L2",
        description: "length of link 2",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(METRE), Same(Positive), field!(params.l2)),
        standards: Both,
    },
    Variable {
        name: "g",
        description: "gravitational acceleration",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(METRE_PER_SECOND2), Same(NonNegative), field!(params.g)),
        standards: Both,
    },
    // Motors, eq. (2) (docs/model.md §1.2).
    Variable {
        name: "R",
        description: "armature resistance",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(OHM), Same(Positive), field!(params.r[i])),
        standards: Both,
    },
    Variable {
        name: "La",
        description: "armature inductance",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(HENRY), Same(Positive), field!(params.la[i])),
        standards: Both,
    },
    Variable {
        name: "Ke",
        description: "back-EMF constant",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(
            JOINT_BACK_EMF_CONSTANT,
            Same(Positive),
            field!(params.ke[i]),
        ),
        standards: Both,
    },
    Variable {
        name: "KN",
        description: "torque constant, tau = KN I",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(JOINT_TORQUE_CONSTANT, Same(Positive), field!(params.kn[i])),
        standards: Both,
    },
    // Initial state.
    Variable {
        name: "q0",
        description: "initial joint position",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(
            JOINT_POSITION,
            Joints([Finite, Q2_RULE, Finite]),
            field!(initial.q[i]),
        ),
        standards: Both,
    },
    Variable {
        name: "qd0",
        description: "initial joint velocity",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(JOINT_VELOCITY, Same(Finite), field!(initial.qd[i])),
        standards: Both,
    },
    Variable {
        name: "I0",
        description: "initial armature current",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(AMPERE), Same(Finite), field!(initial.i[i])),
        standards: Both,
    },
    // Disturbance switches (docs/model.md §1.3).
    Variable {
        name: "enable_dr",
        description: "rigid-body disturbance d_r = [2 sin t, 3 |q|, 6 |qd|] on",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::Boolean {
            access: field!(params.enable_dr),
        },
        standards: Both,
    },
    Variable {
        name: "enable_da",
        description: "armature disturbance d_a = [exp(-2t), 0.2 sin t, 0.5 exp(-5t)] on",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::Boolean {
            access: field!(params.enable_da),
        },
        standards: Both,
    },
    Variable {
        name: "enable_f",
        description: "joint friction f = [2 sin q1, 2 cos q2, sin q3] on",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::Boolean {
            access: field!(params.enable_f),
        },
        standards: Both,
    },
    // The integrator (embedded Dormand-Prince 5(4), docs/model.md §1.5).
    Variable {
        name: "rtol",
        description: "relative tolerance of the plant integrator's local error (1e-14 to 1e-2)",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(
            Same(ONE),
            Same(Within {
                min: IntegratorSettings::RTOL_RANGE.0,
                max: IntegratorSettings::RTOL_RANGE.1,
            }),
            field!(params.integrator.rtol),
        ),
        standards: Both,
    },
    Variable {
        name: "atol",
        description: "absolute tolerance of the plant integrator's local error, in the state's \
                      units",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(
            Same(CONVENTIONAL_ONE),
            Same(Positive),
            field!(params.integrator.atol),
        ),
        standards: Both,
    },
    Variable {
        name: "max_substep",
        description: "largest integrator sub-step",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(
            Same(SECOND),
            Same(Positive),
            field!(params.integrator.max_substep),
        ),
        standards: Both,
    },
];
