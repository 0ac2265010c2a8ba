//! The variable table of `fmu_controller` (docs/interface.md, "Controller"): the one source of
//! truth for value references, start values, units, rules and dependencies of both standards.

use controller_model::{frobenius_norm, AdaptationMethod, N_JOINTS, N_NODES};
use model_description::units::{
    AMPERE, CONVENTIONAL_ONE, JOINT_FORCE, JOINT_POSITION, JOINT_TORQUE_CONSTANT, JOINT_VELOCITY,
    ONE, PER_SECOND, VOLT,
};
use model_description::{
    field, Access,
    Causality::{self, Input, Output, Parameter},
    DefaultExperiment, Dependencies, Dependency, EnumerationType, ModelInfo, OutputDependencies,
    PerElement::Same,
    Rule::{Finite, NonNegative, Positive},
    Shape::{self, Joints as JOINTS, Scalar},
    Standards::{Both, Fmi3Only},
    Terminal, Value,
    Variability::{Continuous, Fixed, Tunable},
    Variable, VariableTable,
};

use crate::ControllerFmu;

/// The FMU's identity: the name of its binary.
pub const MODEL_IDENTIFIER: &str = "fmu_controller";

/// The table of `fmu_controller`.
pub fn table() -> &'static VariableTable<ControllerFmu> {
    &TABLE
}

static TABLE: VariableTable<ControllerFmu> =
    VariableTable::new(INFO, ControllerFmu::default, &VARIABLES);

const INFO: ModelInfo = ModelInfo {
    model_identifier: MODEL_IDENTIFIER,
    model_name: "Neural adaptive barrier controller",
    description: "Neural adaptive tracking controller with tangent-type time-varying barrier \
                  Lyapunov functions, RBF networks and smooth input saturation for a 3-joint \
                  RRP arm driven by DC motors, eqs. (5)-(24) and (33) of the paper",
    author: "fmu-barrier-control project",
    version: env!("CARGO_PKG_VERSION"),
    reference: "\u{201c}Neural Adaptive Tracking Control for an Uncertain Robot Manipulator \
                with Time-Varying Joint Space Constraints\u{201d}: the neural adaptive \
                barrier-Lyapunov controller, eqs. (5)-(24), with the time-varying asymmetric \
                constraints of eq. (33).",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 1e-4,
    },
    // U has direct feedthrough from q, qd, I: FMI 3.0 gives it a place in Event Mode.
    event_mode: true,
    directional_derivatives: false,
    terminals: &TERMINALS,
};

/// The two connections of the closed loop, as the plant declares them too.
const TERMINALS: [Terminal; 2] = [
    Terminal {
        name: "measurements",
        kind: "org.fmu-barrier-control.measurements",
        description: "joint positions, velocities and armature currents (controller inputs)",
        members: &["q", "qd", "I"],
    },
    Terminal {
        name: "voltages",
        kind: "org.fmu-barrier-control.voltages",
        description: "armature voltage commands (controller output)",
        members: &["U"],
    },
];

/// How the adaptive states advance over a step (an Enumeration in FMI 3.0, an Integer in
/// FMI 2.0).
pub static ADAPTATION_METHOD: EnumerationType = EnumerationType {
    name: "AdaptationMethod",
    description: "how the adaptive states of eq. (24) advance over a step with the inputs held",
    items: &[
        ("exact_hold", 0, "exact solution of the held-input dynamics"),
        ("euler", 1, "one explicit Euler step at the step's start"),
    ],
};

/// Ŵ1, Ŵ2: one row per RBF node, one column per joint.
const WEIGHTS: Shape = Shape::Matrix {
    rows: N_NODES,
    columns: N_JOINTS,
};

/// The built-in or external reference of joint i at the start (eq. (33)).
const REFERENCE_INITIAL: [Dependency; 5] = [
    Dependency::SameJoint("traj_amp"),
    Dependency::SameJoint("traj_freq"),
    Dependency::SameJoint("traj_decay"),
    Dependency::Whole("external_reference"),
    Dependency::SameJoint("ref_x_d"),
];
const UPPER_BOUND_INITIAL: [Dependency; 8] = concat(
    &REFERENCE_INITIAL,
    [
        Dependency::SameJoint("a_u"),
        Dependency::SameJoint("a_o"),
        Dependency::SameJoint("ref_k_upper"),
    ],
);
const LOWER_BOUND_INITIAL: [Dependency; 8] = concat(
    &REFERENCE_INITIAL,
    [
        Dependency::SameJoint("a_l"),
        Dependency::SameJoint("a_o"),
        Dependency::SameJoint("ref_k_lower"),
    ],
);
const E1_INITIAL: [Dependency; 6] = concat(&REFERENCE_INITIAL, [Dependency::SameJoint("q")]);
const XI_INITIAL: [Dependency; 11] = concat(
    &E1_INITIAL,
    [
        Dependency::SameJoint("a_u"),
        Dependency::SameJoint("a_l"),
        Dependency::SameJoint("a_o"),
        Dependency::SameJoint("ref_k_upper"),
        Dependency::SameJoint("ref_k_lower"),
    ],
);
const ALPHA_INITIAL: [Dependency; 15] = concat(
    &XI_INITIAL,
    [
        Dependency::SameJoint("ref_x_d_dot"),
        Dependency::SameJoint("ref_k_upper_dot"),
        Dependency::SameJoint("ref_k_lower_dot"),
        Dependency::SameJoint("k1"),
    ],
);
const E2_INITIAL: [Dependency; 16] = concat(&ALPHA_INITIAL, [Dependency::SameJoint("qd")]);
/// U, u, tau_d, T_d, e3 at the start: every input, and every parameter but the adaptation's own
/// (Gamma*, sigma*, adaptation_method act only over a step).
const COUPLED_INITIAL: [Dependency; 33] = [
    Dependency::Whole("q"),
    Dependency::Whole("qd"),
    Dependency::Whole("I"),
    Dependency::Whole("ref_x_d"),
    Dependency::Whole("ref_x_d_dot"),
    Dependency::Whole("ref_k_upper"),
    Dependency::Whole("ref_k_lower"),
    Dependency::Whole("ref_k_upper_dot"),
    Dependency::Whole("ref_k_lower_dot"),
    Dependency::Whole("k1"),
    Dependency::Whole("k2"),
    Dependency::Whole("k3"),
    Dependency::Whole("f_bar"),
    Dependency::Whole("tau_M"),
    Dependency::Whole("u_M"),
    Dependency::Whole("eta1"),
    Dependency::Whole("eta2"),
    Dependency::Whole("eta3"),
    Dependency::Whole("KN"),
    Dependency::Whole("nn_center_min"),
    Dependency::Whole("nn_center_max"),
    Dependency::Whole("nn_width"),
    Dependency::Whole("W1_0"),
    Dependency::Whole("W2_0"),
    Dependency::Whole("Dr_0"),
    Dependency::Whole("Da_0"),
    Dependency::Whole("a_u"),
    Dependency::Whole("a_l"),
    Dependency::Whole("a_o"),
    Dependency::Whole("traj_amp"),
    Dependency::Whole("traj_freq"),
    Dependency::Whole("traj_decay"),
    Dependency::Whole("external_reference"),
];

/// `first` followed by `rest`, at compile time.
const fn concat<const N: usize, const K: usize, const T: usize>(
    first: &[Dependency; N],
    rest: [Dependency; K],
) -> [Dependency; T] {
    let mut all = [Dependency::Whole(""); T];
    let mut k = 0;
    while k < N {
        all[k] = first[k];
        k += 1;
    }
    while k < T {
        all[k] = rest[k - N];
        k += 1;
    }
    all
}

/// Depends on every input while stepping (direct feedthrough).
const COUPLED: Causality = Output(OutputDependencies {
    stepping: Dependencies::AllInputs,
    initial: Dependencies::On(&COUPLED_INITIAL),
});

/// Depends on its own joint's inputs while stepping.
const fn joint_output(initial: &'static [Dependency]) -> Causality {
    Output(OutputDependencies {
        stepping: Dependencies::SameJointInputs,
        initial: Dependencies::On(initial),
    })
}

/// A function of the adaptive states only.
const fn state_output(initial: &'static [Dependency]) -> Causality {
    Output(OutputDependencies {
        stepping: Dependencies::Nothing,
        initial: Dependencies::On(initial),
    })
}

static VARIABLES: [Variable<ControllerFmu>; 58] = [
    // Measurement inputs: setting one marks the instance as measured.
    Variable {
        name: "q",
        description: "measured joint position",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(JOINT_POSITION, Same(Finite), Access {
                get: |m, i| m.measurement.q[i],
                set: Some(|m, i, v| {
                    m.measurement.q[i] = v;
                    m.measured = true;
                }),
            }),
        standards: Both,
    },
    Variable {
        name: "qd",
        description: "measured joint velocity",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(JOINT_VELOCITY, Same(Finite), Access {
                get: |m, i| m.measurement.qd[i],
                set: Some(|m, i, v| {
                    m.measurement.qd[i] = v;
                    m.measured = true;
                }),
            }),
        standards: Both,
    },
    Variable {
        name: "I",
        description: "measured armature current",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(Same(AMPERE), Same(Finite), Access {
                get: |m, i| m.measurement.i[i],
                set: Some(|m, i, v| {
                    m.measurement.i[i] = v;
                    m.measured = true;
                }),
            }),
        standards: Both,
    },
    // External reference and bounds, read only when external_reference.
    Variable {
        name: "ref_x_d",
        description: "external reference x_d (read when external_reference)",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(JOINT_POSITION, Same(Finite), field!(external.x_d[i])),
        standards: Both,
    },
    Variable {
        name: "ref_x_d_dot",
        description: "time derivative of the external reference",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(JOINT_VELOCITY, Same(Finite), field!(external.x_d_dot[i])),
        standards: Both,
    },
    Variable {
        name: "ref_k_upper",
        description: "external upper bound (read when external_reference)",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(JOINT_POSITION, Same(Finite), field!(external.k_upper[i])),
        standards: Both,
    },
    Variable {
        name: "ref_k_lower",
        description: "external lower bound (read when external_reference)",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(JOINT_POSITION, Same(Finite), field!(external.k_lower[i])),
        standards: Both,
    },
    Variable {
        name: "ref_k_upper_dot",
        description: "time derivative of the external upper bound",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(JOINT_VELOCITY, Same(Finite), field!(external.k_upper_dot[i])),
        standards: Both,
    },
    Variable {
        name: "ref_k_lower_dot",
        description: "time derivative of the external lower bound",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(JOINT_VELOCITY, Same(Finite), field!(external.k_lower_dot[i])),
        standards: Both,
    },
    // Outputs that depend on every input.
    Variable {
        name: "U",
        description: "saturated armature voltage command U = u_M tanh(u/u_M), eq. (21)",
        shape: JOINTS,
        causality: COUPLED,
        variability: Continuous,
        value: Value::real(Same(VOLT), Same(Finite), Access::read(|m, i| m.output.u_sat[i])),
        standards: Both,
    },
    Variable {
        name: "u",
        description: "unsaturated voltage command u, eq. (20)",
        shape: JOINTS,
        causality: COUPLED,
        variability: Continuous,
        value: Value::real(Same(VOLT), Same(Finite), Access::read(|m, i| m.output.u[i])),
        standards: Both,
    },
    Variable {
        name: "tau_d",
        description: "desired current tau_d, eq. (16)",
        shape: JOINTS,
        causality: COUPLED,
        variability: Continuous,
        value: Value::real(Same(AMPERE), Same(Finite), Access::read(|m, i| m.output.tau_d[i])),
        standards: Both,
    },
    Variable {
        name: "T_d",
        description: "saturated desired current T_d = tau_M tanh(tau_d/tau_M), eq. (17)",
        shape: JOINTS,
        causality: COUPLED,
        variability: Continuous,
        value: Value::real(Same(AMPERE), Same(Finite), Access::read(|m, i| m.output.t_d[i])),
        standards: Both,
    },
    Variable {
        name: "e3",
        description: "current error e3 = I - T_d",
        shape: JOINTS,
        causality: COUPLED,
        variability: Continuous,
        value: Value::real(Same(AMPERE), Same(Finite), Access::read(|m, i| m.output.e3[i])),
        standards: Both,
    },
    // Outputs of one joint.
    Variable {
        name: "x_d",
        description: "reference in use",
        shape: JOINTS,
        causality: joint_output(&REFERENCE_INITIAL),
        variability: Continuous,
        value: Value::real(JOINT_POSITION, Same(Finite), Access::read(|m, i| m.output.x_d[i])),
        standards: Both,
    },
    Variable {
        name: "k_upper",
        description: "upper bound in use, eq. (33)",
        shape: JOINTS,
        causality: joint_output(&UPPER_BOUND_INITIAL),
        variability: Continuous,
        value: Value::real(JOINT_POSITION, Same(Finite), Access::read(|m, i| m.output.k_upper[i])),
        standards: Both,
    },
    Variable {
        name: "k_lower",
        description: "lower bound in use, eq. (33)",
        shape: JOINTS,
        causality: joint_output(&LOWER_BOUND_INITIAL),
        variability: Continuous,
        value: Value::real(JOINT_POSITION, Same(Finite), Access::read(|m, i| m.output.k_lower[i])),
        standards: Both,
    },
    Variable {
        name: "e1",
        description: "position error e1 = q - x_d",
        shape: JOINTS,
        causality: joint_output(&E1_INITIAL),
        variability: Continuous,
        value: Value::real(JOINT_POSITION, Same(Finite), Access::read(|m, i| m.output.e1[i])),
        standards: Both,
    },
    Variable {
        name: "e2",
        description: "velocity error e2 = qd - alpha",
        shape: JOINTS,
        causality: joint_output(&E2_INITIAL),
        variability: Continuous,
        value: Value::real(JOINT_VELOCITY, Same(Finite), Access::read(|m, i| m.output.e2[i])),
        standards: Both,
    },
    Variable {
        name: "xi",
        description: "barrier coordinate xi = e1/k_b, eq. (6); the constraint is abs(xi) < 1",
        shape: JOINTS,
        causality: joint_output(&XI_INITIAL),
        variability: Continuous,
        value: Value::real(Same(ONE), Same(Finite), Access::read(|m, i| m.output.xi[i])),
        standards: Both,
    },
    Variable {
        name: "alpha",
        description: "virtual velocity alpha, eq. (10)",
        shape: JOINTS,
        causality: joint_output(&ALPHA_INITIAL),
        variability: Continuous,
        value: Value::real(JOINT_VELOCITY, Same(Finite), Access::read(|m, i| m.output.alpha[i])),
        standards: Both,
    },
    // Adaptive states: functions of the internal state only.
    Variable {
        name: "W1_norm",
        description: "Frobenius norm of the NN weights W1_hat (l x n)",
        shape: Scalar,
        causality: state_output(&[Dependency::Whole("W1_0")]),
        variability: Continuous,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), Access::read(|m, _| frobenius_norm(&m.adaptive.w1))),
        standards: Both,
    },
    Variable {
        name: "W2_norm",
        description: "Frobenius norm of the NN weights W2_hat (l x n)",
        shape: Scalar,
        causality: state_output(&[Dependency::Whole("W2_0")]),
        variability: Continuous,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), Access::read(|m, _| frobenius_norm(&m.adaptive.w2))),
        standards: Both,
    },
    Variable {
        name: "W1",
        description: "NN weights W1_hat of eq. (17): row j is RBF node j, column i joint i",
        shape: WEIGHTS,
        causality: state_output(&[Dependency::Whole("W1_0")]),
        variability: Continuous,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), Access::read(|m, k| m.adaptive.w1[(k / N_JOINTS, k % N_JOINTS)])),
        standards: Fmi3Only,
    },
    Variable {
        name: "W2",
        description: "NN weights W2_hat of eq. (21): row j is RBF node j, column i joint i",
        shape: WEIGHTS,
        causality: state_output(&[Dependency::Whole("W2_0")]),
        variability: Continuous,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), Access::read(|m, k| m.adaptive.w2[(k / N_JOINTS, k % N_JOINTS)])),
        standards: Fmi3Only,
    },
    Variable {
        name: "Dr_hat",
        description: "disturbance-bound estimate D_r_hat",
        shape: JOINTS,
        causality: state_output(&[Dependency::Whole("Dr_0")]),
        variability: Continuous,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), Access::read(|m, i| m.adaptive.dr[i])),
        standards: Both,
    },
    Variable {
        name: "Da_hat",
        description: "disturbance-bound estimate D_a_hat",
        shape: JOINTS,
        causality: state_output(&[Dependency::Whole("Da_0")]),
        variability: Continuous,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), Access::read(|m, i| m.adaptive.da[i])),
        standards: Both,
    },
    // Gains: tunable, a change takes effect at the next step (docs/model.md §2.8).
    Variable {
        name: "k1",
        description: "position-error gain k1, eq. (10)",
        shape: JOINTS,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(PER_SECOND), Same(Positive), field!(params.k1[i])),
        standards: Both,
    },
    Variable {
        name: "k2",
        description: "velocity-error gain k2, eq. (16)",
        shape: JOINTS,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.k2[i])),
        standards: Both,
    },
    Variable {
        name: "k3",
        description: "current-error gain k3, eq. (20)",
        shape: JOINTS,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.k3[i])),
        standards: Both,
    },
    Variable {
        name: "f_bar",
        description: "friction bound f_bar, eq. (16)",
        shape: JOINTS,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(JOINT_FORCE, Same(NonNegative), field!(params.f_bar[i])),
        standards: Both,
    },
    Variable {
        name: "tau_M",
        description: "limit of the desired current T_d",
        shape: JOINTS,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(AMPERE), Same(Positive), field!(params.tau_m[i])),
        standards: Both,
    },
    Variable {
        name: "u_M",
        description: "limit of the voltage U",
        shape: JOINTS,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(VOLT), Same(Positive), field!(params.u_m[i])),
        standards: Both,
    },
    Variable {
        name: "Gamma1",
        description: "adaptation gain of W1_hat, eq. (24)",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.gamma1)),
        standards: Both,
    },
    Variable {
        name: "Gamma2",
        description: "adaptation gain of W2_hat, eq. (24)",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.gamma2)),
        standards: Both,
    },
    Variable {
        name: "sigma1",
        description: "leakage of W1_hat, eq. (24)",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.sigma1)),
        standards: Both,
    },
    Variable {
        name: "sigma2",
        description: "leakage of W2_hat, eq. (24)",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.sigma2)),
        standards: Both,
    },
    Variable {
        name: "sigma_r",
        description: "leakage of D_r_hat, eq. (24)",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.sigma_r)),
        standards: Both,
    },
    Variable {
        name: "sigma_a",
        description: "leakage of D_a_hat, eq. (24)",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.sigma_a)),
        standards: Both,
    },
    Variable {
        name: "eta1",
        description: "smoothing width of tanh(e2/eta1), eq. (16)",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.eta1)),
        standards: Both,
    },
    Variable {
        name: "eta2",
        description: "smoothing width of tanh(e2/eta2), eq. (16)",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.eta2)),
        standards: Both,
    },
    Variable {
        name: "eta3",
        description: "smoothing width of tanh(e3/eta3), eq. (20)",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.eta3)),
        standards: Both,
    },
    // Fixed structure: motor constant, RBF layout, initial adaptive states, bounds, trajectory.
    Variable {
        name: "KN",
        description: "motor torque constant the controller assumes",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(JOINT_TORQUE_CONSTANT, Same(Positive), field!(params.kn[i])),
        standards: Both,
    },
    Variable {
        name: "nn_center_min",
        description: "first RBF centre (every component)",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), field!(params.nn_center_min)),
        standards: Both,
    },
    Variable {
        name: "nn_center_max",
        description: "last RBF centre (every component)",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), field!(params.nn_center_max)),
        standards: Both,
    },
    Variable {
        name: "nn_width",
        description: "RBF width psi: h_j = exp(-|Z - c_j|^2 / psi^2)",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Positive), field!(params.nn_width)),
        standards: Both,
    },
    Variable {
        name: "W1_0",
        description: "initial value of every element of W1_hat",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), field!(params.w1_0)),
        standards: Both,
    },
    Variable {
        name: "W2_0",
        description: "initial value of every element of W2_hat",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), field!(params.w2_0)),
        standards: Both,
    },
    Variable {
        name: "Dr_0",
        description: "initial value of every element of D_r_hat",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), field!(params.dr_0)),
        standards: Both,
    },
    Variable {
        name: "Da_0",
        description: "initial value of every element of D_a_hat",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(CONVENTIONAL_ONE), Same(Finite), field!(params.da_0)),
        standards: Both,
    },
    Variable {
        name: "a_u",
        description: "upper-bound decay amplitude of eq. (33): k_upper = a_u exp(-t) + x_d + a_o",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(JOINT_POSITION, Same(NonNegative), field!(params.a_u[i])),
        standards: Both,
    },
    Variable {
        name: "a_l",
        description: "lower-bound decay amplitude of eq. (33): k_lower = -a_l exp(-t) + x_d - a_o",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(JOINT_POSITION, Same(NonNegative), field!(params.a_l[i])),
        standards: Both,
    },
    Variable {
        name: "a_o",
        description: "steady half-width of the bounds, eq. (33)",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(JOINT_POSITION, Same(Positive), field!(params.a_o[i])),
        standards: Both,
    },
    Variable {
        name: "traj_amp",
        description: "built-in reference x_d = amp sin(freq t) exp(-decay t): amplitude",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(JOINT_POSITION, Same(Finite), field!(params.traj_amp[i])),
        standards: Both,
    },
    Variable {
        name: "traj_freq",
        description: "built-in reference: angular frequency",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(PER_SECOND), Same(Finite), field!(params.traj_freq[i])),
        standards: Both,
    },
    Variable {
        name: "traj_decay",
        description: "built-in reference: decay rate",
        shape: JOINTS,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(PER_SECOND), Same(Finite), field!(params.traj_decay[i])),
        standards: Both,
    },
    Variable {
        name: "external_reference",
        description: "false: built-in x_d and eq. (33) bounds; true: the ref_* inputs",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::Boolean {
            access: field!(params.external_reference),
        },
        standards: Both,
    },
    Variable {
        name: "adaptation_method",
        description: "how the adaptive states advance over a step with the inputs held: 0 = exact solution of the held dynamics (default), 1 = explicit Euler at the step's start",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::Enumeration {
            declared_type: &ADAPTATION_METHOD,
            access: Access {
                get: |m, _| m.params.adaptation.to_index(),
                set: Some(|m, _, v| {
                    if let Some(method) = AdaptationMethod::from_index(v) {
                        m.params.adaptation = method;
                    }
                }),
            },
        },
        standards: Both,
    },
];
