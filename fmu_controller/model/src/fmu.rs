//! The controller as an FMU: its variable table (the one source of truth for value references,
//! start values, units, rules and `modelDescription.xml`) and its adapter to the runtime's
//! [`FmuModel`]. The only module of this crate that knows of FMI.

use std::sync::OnceLock;

use fmi2::model_description::units::{self, JointUnits};
use fmi2::model_description::{
    Causality::{Input, Output, Parameter},
    DefaultExperiment, Dependencies, ModelInfo, ValueRule as TableRule,
    Variability::{Continuous, Fixed, Tunable},
    VariableTable,
};
use fmi2::{FmuModel, ModelError, Phase};
use serde::{Deserialize, Serialize};

use crate::{
    advance_adaptation, builtin_reference, evaluate, reference_in_use, AdaptationMethod,
    AdaptiveState, ControllerOutput, ControllerParams, Measurement, Reference, ValueRule, Vec3,
    ViolationPhase, Weights,
};

/// Everything one controller instance holds. No heap data, so a copy for a transactional step
/// does not allocate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerFmu {
    pub params: ControllerParams,
    /// `q qd I`: the measurements, held over a step.
    pub measurement: Measurement,
    /// `ref_*`: the external reference and bounds, read only when `external_reference`.
    pub external: Reference,
    /// Ŵ1, Ŵ2, D̂_r, D̂_a at the current time.
    pub adaptive: AdaptiveState,
    /// The outputs computed from the current inputs (the runtime keeps them up to date).
    pub output: ControllerOutput,
    /// The experiment's start time: a violation there is an infeasible initial position.
    pub start_time: f64,
}

impl Default for ControllerFmu {
    fn default() -> Self {
        let params = ControllerParams::default();
        ControllerFmu {
            params,
            // Inputs start at 0: x_d(0) = 0 lies inside every bound, so an instance that has not
            // been fed yet is feasible (INTERFACE.md).
            measurement: Measurement {
                q: Vec3::zeros(),
                qd: Vec3::zeros(),
                i: Vec3::zeros(),
            },
            // The ref_* inputs start at the built-in case-1 reference at t = 0.
            external: builtin_reference(&params, 0.0),
            adaptive: AdaptiveState::initial(&params),
            output: ControllerOutput::default(),
            start_time: 0.0,
        }
    }
}

/// The FMU's identity.
pub const MODEL_IDENTIFIER: &str = "fmu_controller";

/// The variable table of `fmu_controller` (INTERFACE.md "Controller").
pub fn table() -> &'static VariableTable<ControllerFmu> {
    static TABLE: OnceLock<VariableTable<ControllerFmu>> = OnceLock::new();
    TABLE.get_or_init(build_table)
}

type Get = fn(&ControllerFmu, usize) -> f64;
type Set = fn(&mut ControllerFmu, usize, f64);

/// The rule of a Real parameter, from the controller crate's own rule list (one source).
fn rule_of(name: &str) -> TableRule {
    match ValueRule::for_parameter(name) {
        Some(ValueRule::Positive) => TableRule::Positive,
        Some(ValueRule::NonNegative) => TableRule::NonNegative,
        Some(ValueRule::Finite) | None => TableRule::Finite,
    }
}

fn build_table() -> VariableTable<ControllerFmu> {
    let info = ModelInfo {
        model_identifier: MODEL_IDENTIFIER,
        model_name: "Neural adaptive barrier controller",
        description: "Neural adaptive tracking controller with tangent-type time-varying barrier \
                      Lyapunov functions, RBF networks and smooth input saturation for a 3-joint \
                      RRP arm driven by DC motors, eqs. (5)-(24) (MODEL.md section 2)",
        author: "fmu-barrier-control project",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 1e-4,
        },
    };
    let mut t = VariableTable::new(info, ControllerFmu::default);

    // Measurement inputs.
    let measurements: [(&str, JointUnits, &str, Get, Set); 3] = [
        (
            "q",
            units::JOINT_POSITION,
            "measured joint position",
            |m, i| m.measurement.q[i],
            |m, i, v| m.measurement.q[i] = v,
        ),
        (
            "qd",
            units::JOINT_VELOCITY,
            "measured joint velocity",
            |m, i| m.measurement.qd[i],
            |m, i, v| m.measurement.qd[i] = v,
        ),
        (
            "I",
            units::EVERY_JOINT_AMPERE,
            "measured armature current",
            |m, i| m.measurement.i[i],
            |m, i, v| m.measurement.i[i] = v,
        ),
    ];
    for (name, joint_units, description, get, set) in measurements {
        t.real_per_joint(
            name,
            Input,
            Continuous,
            joint_units,
            description,
            get,
            Some(set),
        );
    }

    // External reference inputs.
    let references: [(&str, JointUnits, &str, Get, Set); 6] = [
        (
            "ref_x_d",
            units::JOINT_POSITION,
            "external reference x_d (read when external_reference)",
            |m, i| m.external.x_d[i],
            |m, i, v| m.external.x_d[i] = v,
        ),
        (
            "ref_x_d_dot",
            units::JOINT_VELOCITY,
            "time derivative of the external reference",
            |m, i| m.external.x_d_dot[i],
            |m, i, v| m.external.x_d_dot[i] = v,
        ),
        (
            "ref_k_upper",
            units::JOINT_POSITION,
            "external upper bound (read when external_reference)",
            |m, i| m.external.k_upper[i],
            |m, i, v| m.external.k_upper[i] = v,
        ),
        (
            "ref_k_lower",
            units::JOINT_POSITION,
            "external lower bound (read when external_reference)",
            |m, i| m.external.k_lower[i],
            |m, i, v| m.external.k_lower[i] = v,
        ),
        (
            "ref_k_upper_dot",
            units::JOINT_VELOCITY,
            "time derivative of the external upper bound",
            |m, i| m.external.k_upper_dot[i],
            |m, i, v| m.external.k_upper_dot[i] = v,
        ),
        (
            "ref_k_lower_dot",
            units::JOINT_VELOCITY,
            "time derivative of the external lower bound",
            |m, i| m.external.k_lower_dot[i],
            |m, i, v| m.external.k_lower_dot[i] = v,
        ),
    ];
    for (name, joint_units, description, get, set) in references {
        t.real_per_joint(
            name,
            Input,
            Continuous,
            joint_units,
            description,
            get,
            Some(set),
        );
    }

    // Outputs that depend on every input.
    let coupled: [(&str, JointUnits, &str, Get); 5] = [
        (
            "U",
            units::EVERY_JOINT_VOLT,
            "saturated armature voltage command U = u_M tanh(u/u_M), eq. (21)",
            |m, i| m.output.u_sat[i],
        ),
        (
            "u",
            units::EVERY_JOINT_VOLT,
            "unsaturated voltage command u, eq. (20)",
            |m, i| m.output.u[i],
        ),
        (
            "tau_d",
            units::EVERY_JOINT_AMPERE,
            "desired current tau_d, eq. (16)",
            |m, i| m.output.tau_d[i],
        ),
        (
            "T_d",
            units::EVERY_JOINT_AMPERE,
            "saturated desired current T_d = tau_M tanh(tau_d/tau_M), eq. (17)",
            |m, i| m.output.t_d[i],
        ),
        (
            "e3",
            units::EVERY_JOINT_AMPERE,
            "current error e3 = I - T_d",
            |m, i| m.output.e3[i],
        ),
    ];
    for (name, joint_units, description, get) in coupled {
        t.real_per_joint(
            name,
            Output,
            Continuous,
            joint_units,
            description,
            get,
            None,
        )
        .depends_on(Dependencies::AllInputs);
    }

    // Outputs of one joint.
    let per_joint: [(&str, JointUnits, &str, Get); 7] = [
        ("x_d", units::JOINT_POSITION, "reference in use", |m, i| {
            m.output.x_d[i]
        }),
        (
            "k_upper",
            units::JOINT_POSITION,
            "upper bound in use, eq. (33)",
            |m, i| m.output.k_upper[i],
        ),
        (
            "k_lower",
            units::JOINT_POSITION,
            "lower bound in use, eq. (33)",
            |m, i| m.output.k_lower[i],
        ),
        (
            "e1",
            units::JOINT_POSITION,
            "position error e1 = q - x_d",
            |m, i| m.output.e1[i],
        ),
        (
            "e2",
            units::JOINT_VELOCITY,
            "velocity error e2 = qd - alpha",
            |m, i| m.output.e2[i],
        ),
        (
            "xi",
            units::EVERY_JOINT_ONE,
            "barrier coordinate xi = e1/k_b, eq. (6); the constraint is abs(xi) < 1",
            |m, i| m.output.xi[i],
        ),
        (
            "alpha",
            units::JOINT_VELOCITY,
            "virtual velocity alpha, eq. (10)",
            |m, i| m.output.alpha[i],
        ),
    ];
    for (name, joint_units, description, get) in per_joint {
        t.real_per_joint(
            name,
            Output,
            Continuous,
            joint_units,
            description,
            get,
            None,
        )
        .depends_on(Dependencies::OwnJointInputs);
    }

    // Adaptive states: functions of the internal state only.
    t.real(
        "W1_norm",
        Output,
        Continuous,
        units::ONE,
        "Frobenius norm of the NN weights W1_hat (l x n)",
        |m, _| frobenius_norm(&m.adaptive.w1),
        None,
    )
    .depends_on(Dependencies::Nothing);
    t.real(
        "W2_norm",
        Output,
        Continuous,
        units::ONE,
        "Frobenius norm of the NN weights W2_hat (l x n)",
        |m, _| frobenius_norm(&m.adaptive.w2),
        None,
    )
    .depends_on(Dependencies::Nothing);
    t.real_per_joint(
        "Dr_hat",
        Output,
        Continuous,
        units::EVERY_JOINT_ONE,
        "disturbance-bound estimate D_r_hat",
        |m, i| m.adaptive.dr[i],
        None,
    )
    .depends_on(Dependencies::Nothing);
    t.real_per_joint(
        "Da_hat",
        Output,
        Continuous,
        units::EVERY_JOINT_ONE,
        "disturbance-bound estimate D_a_hat",
        |m, i| m.adaptive.da[i],
        None,
    )
    .depends_on(Dependencies::Nothing);

    // Gains: tunable, a change takes effect at the next DoStep (MODEL.md 2.8).
    let per_joint_gains: [(&str, JointUnits, &str, Get, Set); 6] = [
        (
            "k1",
            units::EVERY_JOINT_PER_SECOND,
            "position-error gain k1, eq. (10)",
            |m, i| m.params.k1[i],
            |m, i, v| m.params.k1[i] = v,
        ),
        (
            "k2",
            units::EVERY_JOINT_ONE,
            "velocity-error gain k2, eq. (16)",
            |m, i| m.params.k2[i],
            |m, i, v| m.params.k2[i] = v,
        ),
        (
            "k3",
            units::EVERY_JOINT_ONE,
            "current-error gain k3, eq. (20)",
            |m, i| m.params.k3[i],
            |m, i, v| m.params.k3[i] = v,
        ),
        (
            "f_bar",
            units::JOINT_FORCE,
            "friction bound f_bar, eq. (16)",
            |m, i| m.params.f_bar[i],
            |m, i, v| m.params.f_bar[i] = v,
        ),
        (
            "tau_M",
            units::EVERY_JOINT_AMPERE,
            "limit of the desired current T_d",
            |m, i| m.params.tau_m[i],
            |m, i, v| m.params.tau_m[i] = v,
        ),
        (
            "u_M",
            units::EVERY_JOINT_VOLT,
            "limit of the voltage U",
            |m, i| m.params.u_m[i],
            |m, i, v| m.params.u_m[i] = v,
        ),
    ];
    for (name, joint_units, description, get, set) in per_joint_gains {
        t.real_per_joint(
            name,
            Parameter,
            Tunable,
            joint_units,
            description,
            get,
            Some(set),
        )
        .rule(rule_of(name));
    }
    let scalar_gains: [(&str, &str, Get, Set); 9] = [
        (
            "Gamma1",
            "adaptation gain of W1_hat, eq. (24)",
            |m, _| m.params.gamma1,
            |m, _, v| m.params.gamma1 = v,
        ),
        (
            "Gamma2",
            "adaptation gain of W2_hat, eq. (24)",
            |m, _| m.params.gamma2,
            |m, _, v| m.params.gamma2 = v,
        ),
        (
            "sigma1",
            "leakage of W1_hat, eq. (24)",
            |m, _| m.params.sigma1,
            |m, _, v| m.params.sigma1 = v,
        ),
        (
            "sigma2",
            "leakage of W2_hat, eq. (24)",
            |m, _| m.params.sigma2,
            |m, _, v| m.params.sigma2 = v,
        ),
        (
            "sigma_r",
            "leakage of D_r_hat, eq. (24)",
            |m, _| m.params.sigma_r,
            |m, _, v| m.params.sigma_r = v,
        ),
        (
            "sigma_a",
            "leakage of D_a_hat, eq. (24)",
            |m, _| m.params.sigma_a,
            |m, _, v| m.params.sigma_a = v,
        ),
        (
            "eta1",
            "smoothing width of tanh(e2/eta1), eq. (16)",
            |m, _| m.params.eta1,
            |m, _, v| m.params.eta1 = v,
        ),
        (
            "eta2",
            "smoothing width of tanh(e2/eta2), eq. (16)",
            |m, _| m.params.eta2,
            |m, _, v| m.params.eta2 = v,
        ),
        (
            "eta3",
            "smoothing width of tanh(e3/eta3), eq. (20)",
            |m, _| m.params.eta3,
            |m, _, v| m.params.eta3 = v,
        ),
    ];
    for (name, description, get, set) in scalar_gains {
        t.real(
            name,
            Parameter,
            Tunable,
            units::ONE,
            description,
            get,
            Some(set),
        )
        .rule(rule_of(name));
    }

    // Fixed structure: motor constant, RBF layout, initial adaptive states, bounds, trajectory.
    t.real_per_joint(
        "KN",
        Parameter,
        Fixed,
        units::JOINT_TORQUE_CONSTANT,
        "motor torque constant the controller assumes",
        |m, i| m.params.kn[i],
        Some(|m, i, v| m.params.kn[i] = v),
    )
    .rule(rule_of("KN"));
    let structure: [(&str, &str, Get, Set); 7] = [
        (
            "nn_center_min",
            "first RBF centre (every component)",
            |m, _| m.params.nn_center_min,
            |m, _, v| m.params.nn_center_min = v,
        ),
        (
            "nn_center_max",
            "last RBF centre (every component)",
            |m, _| m.params.nn_center_max,
            |m, _, v| m.params.nn_center_max = v,
        ),
        (
            "nn_width",
            "RBF width psi: h_j = exp(-|Z - c_j|^2 / psi^2)",
            |m, _| m.params.nn_width,
            |m, _, v| m.params.nn_width = v,
        ),
        (
            "W1_0",
            "initial value of every element of W1_hat",
            |m, _| m.params.w1_0,
            |m, _, v| m.params.w1_0 = v,
        ),
        (
            "W2_0",
            "initial value of every element of W2_hat",
            |m, _| m.params.w2_0,
            |m, _, v| m.params.w2_0 = v,
        ),
        (
            "Dr_0",
            "initial value of every element of D_r_hat",
            |m, _| m.params.dr_0,
            |m, _, v| m.params.dr_0 = v,
        ),
        (
            "Da_0",
            "initial value of every element of D_a_hat",
            |m, _| m.params.da_0,
            |m, _, v| m.params.da_0 = v,
        ),
    ];
    for (name, description, get, set) in structure {
        t.real(
            name,
            Parameter,
            Fixed,
            units::ONE,
            description,
            get,
            Some(set),
        )
        .rule(rule_of(name));
    }
    let bounds: [(&str, JointUnits, &str, Get, Set); 6] = [
        (
            "a_u",
            units::JOINT_POSITION,
            "upper-bound decay amplitude of eq. (33): k_upper = a_u exp(-t) + x_d + a_o",
            |m, i| m.params.a_u[i],
            |m, i, v| m.params.a_u[i] = v,
        ),
        (
            "a_l",
            units::JOINT_POSITION,
            "lower-bound decay amplitude of eq. (33): k_lower = -a_l exp(-t) + x_d - a_o",
            |m, i| m.params.a_l[i],
            |m, i, v| m.params.a_l[i] = v,
        ),
        (
            "a_o",
            units::JOINT_POSITION,
            "steady half-width of the bounds, eq. (33)",
            |m, i| m.params.a_o[i],
            |m, i, v| m.params.a_o[i] = v,
        ),
        (
            "traj_amp",
            units::JOINT_POSITION,
            "built-in reference x_d = amp sin(freq t) exp(-decay t): amplitude",
            |m, i| m.params.traj_amp[i],
            |m, i, v| m.params.traj_amp[i] = v,
        ),
        (
            "traj_freq",
            units::EVERY_JOINT_PER_SECOND,
            "built-in reference: angular frequency",
            |m, i| m.params.traj_freq[i],
            |m, i, v| m.params.traj_freq[i] = v,
        ),
        (
            "traj_decay",
            units::EVERY_JOINT_PER_SECOND,
            "built-in reference: decay rate",
            |m, i| m.params.traj_decay[i],
            |m, i, v| m.params.traj_decay[i] = v,
        ),
    ];
    for (name, joint_units, description, get, set) in bounds {
        t.real_per_joint(
            name,
            Parameter,
            Fixed,
            joint_units,
            description,
            get,
            Some(set),
        )
        .rule(rule_of(name));
    }
    t.boolean(
        "external_reference",
        Parameter,
        Fixed,
        "false: built-in x_d and eq. (33) bounds; true: the ref_* inputs",
        |m, _| m.params.external_reference,
        Some(|m, _, v| m.params.external_reference = v),
    );
    t.integer(
        "adaptation_method",
        Parameter,
        Fixed,
        "how the adaptive states advance over a step with the inputs held: 0 = exact solution of the held dynamics (default), 1 = explicit Euler at the step's start (as the golden co-simulation)",
        (0, 1),
        |m, _| m.params.adaptation.to_index(),
        Some(|m, _, v| {
            if let Some(method) = AdaptationMethod::from_index(v) {
                m.params.adaptation = method;
            }
        }),
    );
    t
}

/// ‖Ŵ‖ (Frobenius), the `W1_norm`/`W2_norm` outputs. The plain sum of squares overflows for
/// elements above ~1e154 although the norm itself is representable up to ~3e307 (elements may
/// be any finite value): then the norm is computed scaled by the largest element. The result is
/// bit-equal to `Weights::norm` wherever that is finite.
pub fn frobenius_norm(w: &Weights) -> f64 {
    let plain = w.norm();
    if plain.is_finite() || !w.iter().all(|x| x.is_finite()) {
        return plain;
    }
    let scale = w.amax();
    scale * (w / scale).norm()
}

/// The adaptive states are finite and their norms (outputs) representable: what a step must
/// leave and the initial weights must give (no output may be NaN or infinite).
fn check_adaptive(adaptive: &AdaptiveState) -> Result<(), String> {
    // Fast path, taken on every step: a finite sum of the squares of all 66 values proves each
    // element finite and both Frobenius norms representable (measured: 2 495 -> ~1 650
    // instructions per controller fmi2DoStep, BENCHMARKS.md). The scan below only runs to name
    // the culprit.
    let sum_of_squares = adaptive.w1.norm_squared()
        + adaptive.w2.norm_squared()
        + adaptive.dr.norm_squared()
        + adaptive.da.norm_squared();
    if sum_of_squares.is_finite() {
        return Ok(());
    }
    for (name, w) in [("W1_hat", &adaptive.w1), ("W2_hat", &adaptive.w2)] {
        if let Some(x) = w.iter().find(|x| !x.is_finite()) {
            return Err(format!("an element of the NN weights {name} became {x}"));
        }
        let norm = frobenius_norm(w);
        if !norm.is_finite() {
            return Err(format!(
                "the Frobenius norm of the NN weights {name} (largest element {}) is not \
                 representable",
                w.amax()
            ));
        }
    }
    for (name, v) in [("Dr_hat", &adaptive.dr), ("Da_hat", &adaptive.da)] {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(format!("{name}[{}] became {}", i + 1, v[i]));
        }
    }
    Ok(())
}

impl ControllerFmu {
    fn phase_of(&self, time: f64) -> ViolationPhase {
        if time <= self.start_time {
            ViolationPhase::Initial
        } else {
            ViolationPhase::DuringRun
        }
    }
}

impl FmuModel for ControllerFmu {
    fn table() -> &'static VariableTable<Self> {
        table()
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.params
            .validate()
            .map_err(|e| ModelError::new(e.to_string()))?;
        self.start_time = start_time;
        self.adaptive = AdaptiveState::initial(&self.params);
        check_adaptive(&self.adaptive).map_err(|e| {
            ModelError::new(format!(
                "initial weights W1_0 = {}, W2_0 = {}: {e}",
                self.params.w1_0, self.params.w2_0
            ))
        })?;
        // Feasibility is not checked here: masters such as fmpy set the inputs only after
        // initialization (INTERFACE.md); it is checked whenever outputs are computed.
        Ok(())
    }

    fn update_outputs(&mut self, time: f64, phase: Phase) -> Result<(), ModelError> {
        if phase == Phase::Initialization {
            // W1_0 ... may still change: the adaptive states are whatever they say.
            self.start_time = time;
            self.adaptive = AdaptiveState::initial(&self.params);
            check_adaptive(&self.adaptive).map_err(|e| {
                ModelError::new(format!(
                    "initial weights W1_0 = {}, W2_0 = {}: {e}",
                    self.params.w1_0, self.params.w2_0
                ))
            })?;
        }
        let reference = reference_in_use(&self.params, time, &self.external);
        self.output = evaluate(
            &self.params,
            &self.adaptive,
            &self.measurement,
            &reference,
            time,
        )
        .map_err(|violation| ModelError::new(violation.message(self.phase_of(time))))?;
        Ok(())
    }

    fn do_step(&mut self, time: f64, step_size: f64) -> Result<(), ModelError> {
        // The runtime brought the outputs up to date at `time`: e2, e3, h1, h2 held over the step.
        let next = advance_adaptation(&self.params, &self.adaptive, &self.output, step_size);
        // Extreme gains (Gamma*, 1/sigma*) or step sizes can overflow the adaptive states; the
        // step is then a failed computation (the runtime keeps the last good values).
        check_adaptive(&next).map_err(|e| {
            ModelError::new(format!(
                "the adaptive states overflow over the step to t = {} s: {e} (check Gamma*, \
                 sigma* and the step size for extreme magnitudes)",
                time + step_size
            ))
        })?;
        self.adaptive = next;
        Ok(())
    }
}
