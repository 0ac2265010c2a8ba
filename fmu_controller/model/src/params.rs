//! Controller parameters, with the paper's values as defaults (docs/model.md §2.8).

use serde::{Deserialize, Serialize};

use crate::Vec3;

/// How the adaptive states Ŵ1, Ŵ2, D̂_r, D̂_a of eq. (24) advance over one communication step
/// [t, t + h], with the inputs and e2, e3, h1, h2 held at their values at t.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum AdaptationMethod {
    /// The exact solution of the held-input dynamics. With everything but the adaptive state
    /// frozen, each law of (24) is ẋ = −λ x + f with constant λ and f, so
    /// x(t + h) = x e^{−λh} + f (1 − e^{−λh})/λ (evaluated with `expm1`).
    #[default]
    ExactHold,
    /// One explicit Euler step of (24) at t: x(t + h) = x + h ẋ(t). This is what the golden
    /// co-simulation (`golden/case1_cosim_h1e-4.csv.gz`) used.
    ExplicitEuler,
}

impl AdaptationMethod {
    /// The number of the method (0 = exact hold, 1 = explicit Euler).
    pub fn to_index(self) -> i64 {
        match self {
            AdaptationMethod::ExactHold => 0,
            AdaptationMethod::ExplicitEuler => 1,
        }
    }

    /// Inverse of [`AdaptationMethod::to_index`]; `None` for any other Integer.
    pub fn from_index(index: i64) -> Option<Self> {
        match index {
            0 => Some(AdaptationMethod::ExactHold),
            1 => Some(AdaptationMethod::ExplicitEuler),
            _ => None,
        }
    }
}

/// Every parameter of the controller FMU. Field names follow the FMU variables
/// (`tau_m` is `tau_M`, `kn` is `KN`, `gamma1` is `Gamma1`, `w1_0` is `W1_0`, ...).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    /// k1 = diag(k1,i) > 0, eq. (10).
    pub k1: Vec3,
    /// k2 = diag(k2,i) > 0, eq. (16).
    pub k2: Vec3,
    /// k3 = diag(k3,i) > 0, eq. (20).
    pub k3: Vec3,
    /// Γ1 > 0, adaptation gain of Ŵ1, eq. (24) (scalar times the identity).
    pub gamma1: f64,
    /// Γ2 > 0, adaptation gain of Ŵ2, eq. (24).
    pub gamma2: f64,
    /// σ1 > 0, σ-modification of Ŵ1, eq. (24).
    pub sigma1: f64,
    /// σ2 > 0, σ-modification of Ŵ2, eq. (24).
    pub sigma2: f64,
    /// σ_r > 0, σ-modification of D̂_r, eq. (24).
    pub sigma_r: f64,
    /// σ_a > 0, σ-modification of D̂_a, eq. (24).
    pub sigma_a: f64,
    /// η1 > 0, smoothing width of the D̂_r robust term, eqs. (17), (24).
    pub eta1: f64,
    /// η2 > 0, smoothing width of the f̄ robust term, eq. (17).
    pub eta2: f64,
    /// η3 > 0, smoothing width of the D̂_a robust term, eqs. (21), (24).
    pub eta3: f64,
    /// f̄ ≥ 0, known bound of the interaction force f, eq. (17).
    pub f_bar: Vec3,
    /// τ_M > 0 (A), bound of the desired current: T_d = τ_M tanh(τ_d/τ_M).
    pub tau_m: Vec3,
    /// u_M > 0 (V), bound of the voltage: U = u_M tanh(u/u_M), Remark 5.
    pub u_m: Vec3,
    /// K_N > 0, motor torque constant as the controller knows it, eqs. (16), (20).
    pub kn: Vec3,
    /// Centre of the first RBF node, c_1 (docs/model.md §2.6).
    pub nn_center_min: f64,
    /// Centre of the last RBF node, c_l (> c_1).
    pub nn_center_max: f64,
    /// ψ > 0, RBF width: h_j = exp(−‖Z − c_j 𝟙‖²/ψ²).
    pub nn_width: f64,
    /// Initial value of every element of Ŵ1.
    pub w1_0: f64,
    /// Initial value of every element of Ŵ2.
    pub w2_0: f64,
    /// Initial value of every element of D̂_r.
    pub dr_0: f64,
    /// Initial value of every element of D̂_a.
    pub da_0: f64,
    /// a_u ≥ 0, decaying widening of the upper bound, eq. (33).
    pub a_u: Vec3,
    /// a_l ≥ 0, decaying widening of the lower bound, eq. (33).
    pub a_l: Vec3,
    /// a_o > 0, constant half-width of the bounds, eq. (33).
    pub a_o: Vec3,
    /// Built-in reference amplitude: x_d,i = amp sin(freq t) e^(−decay t).
    pub traj_amp: Vec3,
    /// Built-in reference angular frequency (rad/s).
    pub traj_freq: Vec3,
    /// Built-in reference decay rate (1/s).
    pub traj_decay: Vec3,
    /// false: built-in x_d and eq. (33); true: the `ref_*` inputs.
    pub external_reference: bool,
    /// How the adaptive states advance over a step.
    pub adaptation: AdaptationMethod,
}

impl Default for ControllerParams {
    /// docs/model.md §2.8 gains, case-1 bounds (docs/model.md §3), docs/interface.md trajectory defaults,
    /// initial adaptive values 0.1 (docs/model.md §2.7).
    fn default() -> Self {
        ControllerParams {
            k1: Vec3::repeat(3.0),
            k2: Vec3::repeat(1.0),
            k3: Vec3::repeat(1.0),
            gamma1: 100.0,
            gamma2: 100.0,
            sigma1: 0.05,
            sigma2: 0.05,
            sigma_r: 0.05,
            sigma_a: 0.05,
            eta1: 0.1,
            eta2: 0.1,
            eta3: 0.1,
            f_bar: Vec3::new(2.0, 2.0, 1.0),
            tau_m: Vec3::new(30.0, 30.0, 20.0),
            u_m: Vec3::new(30.0, 30.0, 20.0),
            kn: Vec3::repeat(30.0),
            nn_center_min: -3.0,
            nn_center_max: 3.0,
            nn_width: 10.0,
            w1_0: 0.1,
            w2_0: 0.1,
            dr_0: 0.1,
            da_0: 0.1,
            a_u: Vec3::new(0.0, 0.8, 0.0),
            a_l: Vec3::new(1.8, 0.0, 0.6),
            a_o: Vec3::repeat(0.2),
            traj_amp: Vec3::new(1.0, 0.5, 0.2),
            traj_freq: Vec3::new(2.0, 1.0, 1.0),
            traj_decay: Vec3::new(0.2, 0.0, 0.0),
            external_reference: false,
            adaptation: AdaptationMethod::ExactHold,
        }
    }
}
