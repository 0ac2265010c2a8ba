//! Plant parameters (docs/model.md §1.1–1.3) and the integrator settings.

use serde::{Deserialize, Serialize};

use crate::Vec3;

/// Margin to the singularity of M(q) at |q2| = π/2 (docs/model.md §1.1: M11 = A cos² q2).
///
/// [`crate::step()`] refuses a state with |q2| ≥ π/2 − `Q2_SINGULARITY_MARGIN`, where
/// cos q2 ≤ 1e-6 and M11 ≤ 1e-12 A: there joint 1 has (numerically) no inertia left and its
/// acceleration is no longer meaningful. The initial-state rule uses the same limit so that an
/// accepted q0 can always be stepped.
pub const Q2_SINGULARITY_MARGIN: f64 = 1e-6;

/// Largest |q2| the plant accepts: π/2 − [`Q2_SINGULARITY_MARGIN`].
pub const Q2_LIMIT: f64 = std::f64::consts::FRAC_PI_2 - Q2_SINGULARITY_MARGIN;

/// Settings of the embedded Dormand–Prince 5(4) integrator used by [`crate::step()`]
/// (see `integrator.rs` and the crate README for why and how well).
///
/// The local error estimate e of every accepted sub-step satisfies, per state component y_k,
/// |e_k| ≤ `atol` + `rtol` · max(|y_k(t)|, |y_k(t + dt)|) (max norm over the 9 components).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IntegratorSettings {
    /// Relative tolerance of the local error estimate. Default 1e-10, within [`Self::RTOL_RANGE`].
    pub rtol: f64,
    /// Absolute tolerance of the local error estimate, in the state's units (rad, m, rad/s,
    /// m/s, A). Default 1e-10, > 0.
    pub atol: f64,
    /// Largest sub-step in s, and the first one tried in every call of [`crate::step()`]. Default
    /// 1e-3 s: at the default communication step (1e-4 s) a step is then one sub-step whenever
    /// the error allows, and at longer steps the error control, not this cap, sets the
    /// sub-step. > 0.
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
    /// The range of `rtol` the error control works in: below it the error estimate drowns in
    /// round-off, above it the local error is no longer small.
    pub const RTOL_RANGE: (f64, f64) = (1e-14, 1e-2);

    /// The first setting outside its range (`rtol` in [`Self::RTOL_RANGE`], `atol` and
    /// `max_substep` finite and > 0), as (name, value). [`crate::step()`] refuses such settings;
    /// the FMU refuses them already when they are set.
    pub fn out_of_range(&self) -> Option<(&'static str, f64)> {
        let (rtol_min, rtol_max) = Self::RTOL_RANGE;
        if !(rtol_min..=rtol_max).contains(&self.rtol) {
            return Some(("rtol", self.rtol));
        }
        for (name, value) in [("atol", self.atol), ("max_substep", self.max_substep)] {
            if !(value.is_finite() && value > 0.0) {
                return Some((name, value));
            }
        }
        None
    }
}

/// Plant parameters: rigid body (docs/model.md §1.1), motors (1.2), disturbance switches (1.3) and the
/// integrator. Field names are the paper's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// m1 (kg), link 1 (vertical column). Does not enter M, C, G; only the constant part of P.
    pub m1: f64,
    /// m2 (kg), link 2 (uniform thin rod).
    pub m2: f64,
    /// m3 (kg), slider (point mass on link 2).
    pub m3: f64,
    /// L1 (m), height of joint 2 above the base.
    pub l1: f64,
    /// L2 (m), length of link 2; the slider sits at r = L2 + q3.
    pub l2: f64,
    /// g (m/s²), gravitational acceleration.
    pub g: f64,
    /// R (Ω), armature resistance per motor, eq. (2).
    pub r: Vec3,
    /// L (H), armature inductance per motor, eq. (2).
    pub la: Vec3,
    /// K_e (V·s/rad; V·s/m for joint 3), back-EMF constant, eq. (2).
    pub ke: Vec3,
    /// K_N (N·m/A; N/A for joint 3), torque constant τ = K_N I, eq. (2).
    pub kn: Vec3,
    /// Switch for d_r (docs/model.md §1.3).
    pub enable_dr: bool,
    /// Switch for d_a (docs/model.md §1.3).
    pub enable_da: bool,
    /// Switch for f (docs/model.md §1.3).
    pub enable_f: bool,
    /// Integrator tolerances and largest sub-step.
    pub integrator: IntegratorSettings,
}

impl Default for PlantParams {
    /// The paper's values (Section 4; docs/model.md §1.1, §1.2), g = 9.81, every disturbance on.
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
