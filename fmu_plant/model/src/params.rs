//! Plant parameters (MODEL.md 1.1–1.3, INTERFACE.md "Plant"), the integrator settings, and
//! their validation rules.

use serde::{Deserialize, Serialize};

use crate::state::PlantState;
use crate::Vec3;

/// Margin to the singularity of M(q) at |q2| = π/2 (MODEL.md 1.1: M11 = A cos² q2).
///
/// [`crate::step()`] refuses a state with |q2| ≥ π/2 − `Q2_SINGULARITY_MARGIN`, where
/// cos q2 ≤ 1e-6 and M11 ≤ 1e-12 A: there joint 1 has (numerically) no inertia left and its
/// acceleration is no longer meaningful. The initial-state rule uses the same limit so that an
/// accepted q0 can always be stepped.
pub const Q2_SINGULARITY_MARGIN: f64 = 1e-6;

/// Largest |q2| the plant accepts: π/2 − [`Q2_SINGULARITY_MARGIN`].
pub const Q2_LIMIT: f64 = std::f64::consts::FRAC_PI_2 - Q2_SINGULARITY_MARGIN;

/// A parameter (or initial-state) value that breaks its rule.
///
/// `name` is the FMU variable name (INTERFACE.md, structured and 1-based: `"m2"`, `"R[1]"`,
/// `"q0[2]"`, `"rtol"`), so the FMI adapter can report it unchanged.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("invalid parameter {name} = {value}: {rule}")]
pub struct ParameterError {
    /// FMU variable name, e.g. `"La[3]"`.
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The rule it breaks, e.g. `"must be > 0 and finite"`.
    pub rule: &'static str,
}

const RULE_POSITIVE: &str = "must be > 0 and finite";
const RULE_NON_NEGATIVE: &str = "must be >= 0 and finite";
const RULE_FINITE: &str = "must be finite";
const RULE_Q2_RANGE: &str =
    "abs(q0[2]) must be < pi/2 - 1e-6 (M(q) is singular at abs(q2) = pi/2, MODEL.md 1.1)";
const RULE_RTOL: &str = "must be in [1e-14, 1e-2]";

fn require(
    name: &'static str,
    value: f64,
    rule: &'static str,
    holds: bool,
) -> Result<(), ParameterError> {
    if holds {
        Ok(())
    } else {
        Err(ParameterError { name, value, rule })
    }
}

fn require_positive(name: &'static str, value: f64) -> Result<(), ParameterError> {
    require(name, value, RULE_POSITIVE, value.is_finite() && value > 0.0)
}

fn require_non_negative(name: &'static str, value: f64) -> Result<(), ParameterError> {
    require(
        name,
        value,
        RULE_NON_NEGATIVE,
        value.is_finite() && value >= 0.0,
    )
}

fn require_positive_vector(names: [&'static str; 3], values: &Vec3) -> Result<(), ParameterError> {
    for (name, value) in names.into_iter().zip(values.iter()) {
        require_positive(name, *value)?;
    }
    Ok(())
}

fn require_finite_vector(names: [&'static str; 3], values: &Vec3) -> Result<(), ParameterError> {
    for (name, value) in names.into_iter().zip(values.iter()) {
        require(name, *value, RULE_FINITE, value.is_finite())?;
    }
    Ok(())
}

/// Settings of the embedded Dormand–Prince 5(4) integrator used by [`crate::step()`]
/// (see `integrator.rs` and the crate README for why and how well).
///
/// The local error estimate e of every accepted sub-step satisfies, per state component y_k,
/// |e_k| ≤ `atol` + `rtol` · max(|y_k(t)|, |y_k(t + dt)|) (max norm over the 9 components).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IntegratorSettings {
    /// Relative tolerance of the local error estimate. Default 1e-10. Rule: in [1e-14, 1e-2].
    pub rtol: f64,
    /// Absolute tolerance of the local error estimate, in the state's units (rad, m, rad/s,
    /// m/s, A). Default 1e-10. Rule: > 0 and finite.
    pub atol: f64,
    /// Largest sub-step in s, and the first one tried in every call of [`crate::step()`]. Default
    /// 1e-3 s: at the default communication step (1e-4 s) a step is then one sub-step whenever
    /// the error allows (measured: almost always), and at longer steps the error control, not
    /// this cap, sets the sub-step (≈ 1e-4 s at rtol 1e-10 on the paper's arm).
    /// Rule: > 0 and finite.
    pub max_substep: f64,
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            atol: 1e-10,
            max_substep: 1e-3,
        }
    }
}

impl IntegratorSettings {
    /// Checks the rules of the field docs; names as FMU parameters (`rtol`, `atol`,
    /// `max_substep`).
    pub fn validate(&self) -> Result<(), ParameterError> {
        require(
            "rtol",
            self.rtol,
            RULE_RTOL,
            (1e-14..=1e-2).contains(&self.rtol),
        )?;
        require_positive("atol", self.atol)?;
        require_positive("max_substep", self.max_substep)
    }
}

/// Plant parameters: rigid body (MODEL.md 1.1), motors (1.2), disturbance switches (1.3) and the
/// integrator. Field names are the paper's; FMU names are in each doc (INTERFACE.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// m1 (kg), link 1 (vertical column). Does not enter M, C, G; only the constant part of P.
    /// FMU `m1`, rule ≥ 0.
    pub m1: f64,
    /// m2 (kg), link 2 (uniform thin rod). FMU `m2`, rule > 0.
    pub m2: f64,
    /// m3 (kg), slider (point mass on link 2). FMU `m3`, rule > 0.
    pub m3: f64,
    /// L1 (m), height of joint 2 above the base. FMU `L1`, rule ≥ 0.
    pub l1: f64,
    /// L2 (m), length of link 2; the slider sits at r = L2 + q3. FMU `L2`, rule > 0.
    pub l2: f64,
    /// g (m/s²), gravitational acceleration. FMU `g`, rule ≥ 0.
    pub g: f64,
    /// R (Ω), armature resistance per motor, eq. (2). FMU `R[i]`, rule > 0.
    pub r: Vec3,
    /// L (H), armature inductance per motor, eq. (2). FMU `La[i]`, rule > 0.
    pub la: Vec3,
    /// K_e (V·s/rad; V·s/m for joint 3), back-EMF constant, eq. (2). FMU `Ke[i]`, rule > 0.
    pub ke: Vec3,
    /// K_N (N·m/A; N/A for joint 3), torque constant τ = K_N I, eq. (2). FMU `KN[i]`, rule > 0.
    pub kn: Vec3,
    /// Switch for d_r (MODEL.md 1.3). FMU `enable_dr`.
    pub enable_dr: bool,
    /// Switch for d_a (MODEL.md 1.3). FMU `enable_da`.
    pub enable_da: bool,
    /// Switch for f (MODEL.md 1.3). FMU `enable_f`.
    pub enable_f: bool,
    /// Integrator tolerances and largest sub-step.
    pub integrator: IntegratorSettings,
}

impl Default for PlantParams {
    /// The paper's values (Section 4; MODEL.md 1.1, 1.2), g = 9.81, every disturbance on.
    fn default() -> Self {
        Self {
            m1: 2.0,
            m2: 1.0,
            m3: 0.2,
            l1: 0.35,
            l2: 0.32,
            g: 9.81,
            r: Vec3::repeat(1.6),
            la: Vec3::repeat(0.0048),
            ke: Vec3::repeat(0.19),
            kn: Vec3::repeat(30.0),
            enable_dr: true,
            enable_da: true,
            enable_f: true,
            integrator: IntegratorSettings::default(),
        }
    }
}

impl PlantParams {
    /// Checks the INTERFACE.md rules: m2, m3, L2, R, La, Ke, KN > 0; m1, L1, g ≥ 0; every value
    /// finite; and the integrator settings. Reports the first violation, by FMU name.
    pub fn validate(&self) -> Result<(), ParameterError> {
        require_non_negative("m1", self.m1)?;
        require_positive("m2", self.m2)?;
        require_positive("m3", self.m3)?;
        require_non_negative("L1", self.l1)?;
        require_positive("L2", self.l2)?;
        require_non_negative("g", self.g)?;
        require_positive_vector(["R[1]", "R[2]", "R[3]"], &self.r)?;
        require_positive_vector(["La[1]", "La[2]", "La[3]"], &self.la)?;
        require_positive_vector(["Ke[1]", "Ke[2]", "Ke[3]"], &self.ke)?;
        require_positive_vector(["KN[1]", "KN[2]", "KN[3]"], &self.kn)?;
        self.integrator.validate()
    }
}

/// Checks an initial state x0 = (q0, qd0, I0): every value finite and `abs(q0[2])` < π/2 −
/// [`Q2_SINGULARITY_MARGIN`] (INTERFACE.md: `abs(q0[2]) < π/2`). Names are the FMU's (`q0[2]`).
pub fn validate_initial_state(x0: &PlantState) -> Result<(), ParameterError> {
    require_finite_vector(["q0[1]", "q0[2]", "q0[3]"], &x0.q)?;
    require_finite_vector(["qd0[1]", "qd0[2]", "qd0[3]"], &x0.qd)?;
    require_finite_vector(["I0[1]", "I0[2]", "I0[3]"], &x0.i)?;
    require("q0[2]", x0.q[1], RULE_Q2_RANGE, x0.q[1].abs() < Q2_LIMIT)
}
