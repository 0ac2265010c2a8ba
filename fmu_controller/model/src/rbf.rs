//! Gaussian RBF networks, eqs. (17), (21) (docs/model.md §2.6): one basis vector per network, shared by
//! all joints, h_j(Z) = exp(−‖Z − c_j 𝟙‖²/ψ²), j = 1..l.

use nalgebra::SVector;

use crate::params::ControllerParams;
use crate::{Basis, N_NODES};

/// c_j, the centre of node j (0-based here, j = 0..l−1): every component of the centre vector is
/// c_j = c_min + (c_max − c_min) j/(l − 1), uniformly spaced over [nn_center_min, nn_center_max].
#[inline]
pub fn rbf_centre(p: &ControllerParams, j: usize) -> f64 {
    let spacing = (p.nn_center_max - p.nn_center_min) / (N_NODES - 1) as f64;
    p.nn_center_min + spacing * j as f64
}

/// h(Z) ∈ R^l for an input Z ∈ R^M (M = 9 for Z1 of eq. (9), 15 for Z2 of eq. (15)).
///
/// Because every component of centre j equals c_j, the squared distance splits exactly into
/// ‖Z − c_j 𝟙‖² = Σ_k (Z_k − Z̄)² + M (Z̄ − c_j)² with Z̄ the mean of Z: O(M + l) work instead of
/// O(M l), and no cancellation. With a_j = (Z̄ − c_j)/ψ and the uniform spacing δ = (c_{j+1} −
/// c_j)/ψ, consecutive nodes differ by the factor h_{j+1}/h_j = e^{Mδ(2a_j − δ)}, and these
/// factors by e^{−2Mδ²}. So the basis costs 4 exponentials instead of l = 10: the recurrence
/// starts at the node nearest Z̄ (the largest h_j) and walks outward, where every factor is ≤ 1,
/// so nothing overflows and a value that underflows is one whose exact value is below 1e-308
/// anyway. Each step adds about one rounding: ≤ 1e-14 relative error at the far end.
///
/// The division by ψ is applied before squaring, so neither ψ² nor the distance can overflow
/// into inf/inf (a huge Z gives h = 0, never NaN); should an absurd ψ still make the recurrence
/// produce a NaN (inf · 0), the direct per-node formula is used instead.
pub fn rbf_basis<const M: usize>(z: &SVector<f64, M>, p: &ControllerParams) -> Basis {
    let width = p.nn_width;
    let count = M as f64;
    let mean = z.iter().map(|&zk| zk / count).sum::<f64>();
    let spread = z.iter().map(|&zk| (zk - mean) * (zk - mean)).sum::<f64>();
    let spread_scaled = spread / width / width;

    let spacing = (p.nn_center_max - p.nn_center_min) / (N_NODES - 1) as f64;
    // Round to the nearest node: x + 0.5 clamped to [0, l − 0.5] truncates to it (`as usize`
    // truncates; `round` would be a libm call on baseline x86-64).
    let nearest =
        ((mean - p.nn_center_min) / spacing + 0.5).clamp(0.0, N_NODES as f64 - 0.5) as usize;
    let delta = spacing / width;
    let offset = (mean - rbf_centre(p, nearest)) / width;
    let step = (-2.0 * count * delta * delta).exp();
    let mut h = Basis::zeros();
    h[nearest] = (-(spread_scaled + count * offset * offset)).exp();
    let mut ratio_up = (count * delta * (2.0 * offset - delta)).exp();
    for j in nearest + 1..N_NODES {
        h[j] = h[j - 1] * ratio_up;
        ratio_up *= step;
    }
    let mut ratio_down = (-count * delta * (2.0 * offset + delta)).exp();
    for j in (0..nearest).rev() {
        h[j] = h[j + 1] * ratio_down;
        ratio_down *= step;
    }
    if h.iter().any(|x| x.is_nan()) {
        return rbf_basis_direct(spread_scaled, mean, count, p);
    }
    h
}

/// h_j = exp(−(Σ(Z_k − Z̄)²/ψ² + M ((Z̄ − c_j)/ψ)²)) node by node: the fallback of
/// [`rbf_basis`].
fn rbf_basis_direct(spread_scaled: f64, mean: f64, count: f64, p: &ControllerParams) -> Basis {
    Basis::from_fn(|j, _| {
        let offset = (mean - rbf_centre(p, j)) / p.nn_width;
        (-(spread_scaled + count * offset * offset)).exp()
    })
}
