//! The values that flow between the controller's parts at one instant: what it measures, what
//! one evaluation computes, and the adaptive states the laws of eq. (24) advance.

use serde::{Deserialize, Serialize};

use crate::params::ControllerParams;
use crate::{Basis, Vec3, Weights};

/// The measured plant outputs the controller reads.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// q = x1, joint positions (rad, joint 3 m).
    pub q: Vec3,
    /// q̇ = x2, joint velocities.
    pub qd: Vec3,
    /// I = x3, armature currents (A).
    pub i: Vec3,
}

/// Everything the controller computes at one instant; all values finite.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct ControllerOutput {
    /// U = u_M ∘ tanh(u/u_M), the saturated voltage sent to the plant (Remark 5).
    pub u_sat: Vec3,
    /// u, the unsaturated voltage, eq. (20).
    pub u: Vec3,
    /// τ_d, the desired current, eq. (16).
    pub tau_d: Vec3,
    /// T_d = τ_M ∘ tanh(τ_d/τ_M), its saturated value.
    pub t_d: Vec3,
    /// e1 = q − x_d.
    pub e1: Vec3,
    /// e2 = q̇ − α.
    pub e2: Vec3,
    /// e3 = I − T_d.
    pub e3: Vec3,
    /// ξ, the barrier coordinate, eq. (6).
    pub xi: Vec3,
    /// α, the virtual velocity, eq. (10).
    pub alpha: Vec3,
    /// x_d in use.
    pub x_d: Vec3,
    /// k̄_o in use.
    pub k_upper: Vec3,
    /// k̲_o in use.
    pub k_lower: Vec3,
    /// h1 = h(Z1), Z1 = [q, q̇, α] (eq. (17)).
    pub h1: Basis,
    /// h2 = h(Z2), Z2 = [q, q̇, I, α, T_d] (eq. (21)).
    pub h2: Basis,
    /// tanh(e2/η1), the smooth sign of the D̂_r term of (17); the D̂_r law of (24) reuses it
    /// (so the adaptation uses the η1 of this evaluation, like every other value held at t).
    pub smooth_sign_e2: Vec3,
    /// tanh(e3/η3), the smooth sign of the D̂_a term of (21), reused by the D̂_a law of (24).
    pub smooth_sign_e3: Vec3,
}

/// The controller's internal state: the NN weights and the disturbance-bound estimates.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveState {
    /// Ŵ1 ∈ R^{l×n}, column i = Ŵ1_i (eq. (17)).
    pub w1: Weights,
    /// Ŵ2 ∈ R^{l×n}, column i = Ŵ2_i (eq. (21)).
    pub w2: Weights,
    /// D̂_r, estimate of the bound D_r (eq. (17)).
    pub dr: Vec3,
    /// D̂_a, estimate of the bound D_a (eq. (21)).
    pub da: Vec3,
}

impl AdaptiveState {
    /// Every element at its start value `W1_0`, `W2_0`, `Dr_0`, `Da_0` (0.1 by default).
    pub fn initial(p: &ControllerParams) -> Self {
        AdaptiveState {
            w1: Weights::repeat(p.w1_0),
            w2: Weights::repeat(p.w2_0),
            dr: Vec3::repeat(p.dr_0),
            da: Vec3::repeat(p.da_0),
        }
    }

    /// ‖Ŵ1‖, Frobenius norm (the `W1_norm` output).
    pub fn w1_norm(&self) -> f64 {
        self.w1.norm()
    }

    /// ‖Ŵ2‖, Frobenius norm (the `W2_norm` output).
    pub fn w2_norm(&self) -> f64 {
        self.w2.norm()
    }

    /// Whether every element is finite (an FMU state or a step result can be checked with it).
    pub fn is_finite(&self) -> bool {
        self.w1.iter().all(|x| x.is_finite())
            && self.w2.iter().all(|x| x.is_finite())
            && self.dr.iter().all(|x| x.is_finite())
            && self.da.iter().all(|x| x.is_finite())
    }
}
