//! Disturbances and interaction force of docs/model.md §1.3 (paper Section 4). Each is switched by
//! its `enable_*` flag in [`PlantParams`]: when off it is exactly zero.

use crate::params::PlantParams;
use crate::Vec3;

/// d_r(t, q, q̇) = [2 sin t, 3 ‖q‖₂, 6 ‖q̇‖₂], the rigid-body disturbance of eq. (1)
/// (docs/model.md §1.3; norms of the whole vectors). Zero when `enable_dr` is false.
pub fn rigid_body_disturbance(p: &PlantParams, t: f64, q: &Vec3, qd: &Vec3) -> Vec3 {
    if !p.enable_dr {
        return Vec3::zeros();
    }
    rigid_body_disturbance_with(t.sin(), q, qd)
}

/// d_r with sin t given (the derivative shares sin t with d_a).
pub(crate) fn rigid_body_disturbance_with(sin_t: f64, q: &Vec3, qd: &Vec3) -> Vec3 {
    Vec3::new(2.0 * sin_t, 3.0 * q.norm(), 6.0 * qd.norm())
}

/// d_a(t) = [e^(−2t), 0.2 sin t, 0.5 e^(−5t)], the armature voltage disturbance of eq. (2)
/// (docs/model.md §1.3). Zero when `enable_da` is false.
pub fn armature_disturbance(p: &PlantParams, t: f64) -> Vec3 {
    if !p.enable_da {
        return Vec3::zeros();
    }
    armature_disturbance_with(t.sin(), t)
}

/// d_a with sin t given. e^(−2t) and e^(−5t) come from one exponential, e^(−t) squared and to
/// the fifth (a few ulp from the direct formulas: ~1e-16 V).
pub(crate) fn armature_disturbance_with(sin_t: f64, t: f64) -> Vec3 {
    let decay = (-t).exp();
    let decay_sq = decay * decay;
    Vec3::new(decay_sq, 0.2 * sin_t, 0.5 * decay_sq * decay_sq * decay)
}

/// f(q) = [2 sin q1, 2 cos q2, sin q3], the environmental (interaction) force of eq. (1)
/// (docs/model.md §1.3; "f(t)" in the paper, a function of q in its Section 4). Zero when `enable_f`
/// is false.
pub fn friction_force(p: &PlantParams, q: &Vec3) -> Vec3 {
    if !p.enable_f {
        return Vec3::zeros();
    }
    friction_force_with(q, q[1].cos())
}

/// f with cos q2 given (the derivative shares it with M, C, G).
pub(crate) fn friction_force_with(q: &Vec3, cos_q2: f64) -> Vec3 {
    Vec3::new(2.0 * q[0].sin(), 2.0 * cos_q2, q[2].sin())
}
