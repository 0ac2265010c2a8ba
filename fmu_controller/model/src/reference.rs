//! The reference x_d and the time-varying asymmetric bounds k̄_o, k̲_o, eq. (33) (docs/model.md §2.1).

use serde::{Deserialize, Serialize};

use crate::params::ControllerParams;
use crate::Vec3;

/// Largest argument passed to `exp` for the decaying factors e^(−c t) of the reference. With a
/// negative decay rate or a start time far below 0, c t < −690 would otherwise overflow to inf;
/// clamped, e^690 ≈ 1.7e299 leaves a factor 1e9 of headroom for the amplitude, frequency and
/// a_u, a_l factors, so a finite but absurd parameter gives a finite (absurd) reference instead of
/// inf. Beyond that headroom [`crate::evaluate`] reports a non-finite value instead of returning it.
pub(crate) const EXP_ARG_MAX: f64 = 690.0;

/// e^x with the argument clamped to ≤ [`EXP_ARG_MAX`].
#[inline]
pub(crate) fn exp_clamped(x: f64) -> f64 {
    x.min(EXP_ARG_MAX).exp()
}

/// The reference and its bounds at one instant (the `ref_*` inputs of docs/interface.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// x_d, the desired joint position.
    pub x_d: Vec3,
    /// ẋ_d, its time derivative.
    pub x_d_dot: Vec3,
    /// k̄_o, the upper bound of q.
    pub k_upper: Vec3,
    /// k̲_o, the lower bound of q.
    pub k_lower: Vec3,
    /// d k̄_o / dt.
    pub k_upper_dot: Vec3,
    /// d k̲_o / dt.
    pub k_lower_dot: Vec3,
}

/// The built-in reference of eq. (33): x_d,i = amp_i sin(freq_i t) e^(−decay_i t) with its exact
/// derivative, k̄_o = a_u e^(−t) + x_d + a_o, k̲_o = −a_l e^(−t) + x_d − a_o, derivatives exact.
pub fn builtin_reference(p: &ControllerParams, t: f64) -> Reference {
    let widening = exp_clamped(-t);
    let mut x_d = Vec3::zeros();
    let mut x_d_dot = Vec3::zeros();
    for i in 0..crate::N_JOINTS {
        let envelope = exp_clamped(-p.traj_decay[i] * t);
        let (sin, cos) = (p.traj_freq[i] * t).sin_cos();
        x_d[i] = p.traj_amp[i] * sin * envelope;
        x_d_dot[i] = p.traj_amp[i] * envelope * (p.traj_freq[i] * cos - p.traj_decay[i] * sin);
    }
    let upper_widening = p.a_u * widening;
    let lower_widening = p.a_l * widening;
    Reference {
        x_d,
        x_d_dot,
        k_upper: upper_widening + x_d + p.a_o,
        k_lower: -lower_widening + x_d - p.a_o,
        k_upper_dot: -upper_widening + x_d_dot,
        k_lower_dot: lower_widening + x_d_dot,
    }
}

/// The reference the controller uses: `external` when `p.external_reference`, else
/// [`builtin_reference`] at `t`.
pub fn reference_in_use(p: &ControllerParams, t: f64, external: &Reference) -> Reference {
    if p.external_reference {
        *external
    } else {
        builtin_reference(p, t)
    }
}
