//! One evaluation of the controller at a communication point: eqs. (6), (10), (16)–(17),
//! (20)–(21) (docs/model.md §2.2–2.5).

use nalgebra::SVector;

use crate::barrier::{
    active_barrier, barrier_coordinate, is_positive, is_strictly_inside, BarrierTrig,
};
use crate::error::{ConstraintViolation, ViolationKind};
use crate::params::ControllerParams;
use crate::rbf::rbf_basis;
use crate::reference::Reference;
use crate::signals::{AdaptiveState, ControllerOutput, Measurement};
use crate::{Vec3, N_JOINTS};

/// The per-joint barrier part of one evaluation: ξ, α and Ξ.
struct JointBarrier {
    xi: f64,
    alpha: f64,
    /// Ξ_i = e1,i sec²(πξ_i²/2), eq. (16).
    coupling: f64,
}

/// ξ (6), α (10) in the 0/0-free form, and Ξ (16) for joint `i`, or why they do not exist.
#[inline]
fn joint_barrier(
    p: &ControllerParams,
    r: &Reference,
    m: &Measurement,
    e1: f64,
    i: usize,
    t: f64,
) -> Result<JointBarrier, ConstraintViolation> {
    let violation = |kind, xi| ConstraintViolation {
        joint: i + 1,
        t,
        q: m.q[i],
        lower: r.k_lower[i],
        upper: r.k_upper[i],
        xi,
        kind,
    };
    // k_m = k̄_o − x_d, k_n = x_d − k̲_o (docs/model.md §2.1).
    let k_m = r.k_upper[i] - r.x_d[i];
    let k_n = r.x_d[i] - r.k_lower[i];
    if !(is_positive(k_m) && is_positive(k_n)) {
        return Err(violation(ViolationKind::DegenerateBounds, f64::NAN));
    }
    let (k_b, k_b_dot) = active_barrier(
        e1,
        k_m,
        r.k_upper_dot[i] - r.x_d_dot[i],
        k_n,
        r.x_d_dot[i] - r.k_lower_dot[i],
    );
    let xi = barrier_coordinate(e1, k_b);
    if !is_strictly_inside(xi) {
        // Also catches e1 = ±inf (q and x_d of opposite huge signs) and NaN.
        return Err(violation(ViolationKind::OutsideBounds, xi));
    }
    let trig = BarrierTrig::new(xi);
    // α_i = ẋ_d − k1 e1 + e1 (k̇_b/k_b)(1 − sinc(πξ²)): eq. (10) with the middle term
    // (2 k_b k̇_b/(π e1)) sin cos = e1 (k̇_b/k_b) sinc(πξ²) folded in, so no division by e1.
    let alpha = r.x_d_dot[i] - p.k1[i] * e1
        + e1 * (k_b_dot / k_b) * trig.one_minus_sinc_of_pi_xi_squared(xi);
    // Same as barrier::barrier_coupling, reusing the half-angle sine and cosine.
    let coupling = e1 * trig.sec_squared();
    if !alpha.is_finite() {
        return Err(violation(
            ViolationKind::NonFinite { quantity: "alpha" },
            xi,
        ));
    }
    if !coupling.is_finite() {
        return Err(violation(ViolationKind::NonFinite { quantity: "Xi" }, xi));
    }
    Ok(JointBarrier {
        xi,
        alpha,
        coupling,
    })
}

/// Elementwise tanh(x/w).
#[inline]
fn smooth_sign(x: &Vec3, width: f64) -> Vec3 {
    x.map(|xk| (xk / width).tanh())
}

/// Elementwise bound ∘ tanh(x/bound): the smooth saturation of T_d and U.
#[inline]
fn saturate(x: &Vec3, bound: &Vec3) -> Vec3 {
    x.zip_map(bound, |xk, b| b * (xk / b).tanh())
}

/// Stack the per-joint vectors into one RBF input Z.
#[inline]
fn stack<const M: usize>(parts: &[&Vec3]) -> SVector<f64, M> {
    let mut z = SVector::<f64, M>::zeros();
    for (k, part) in parts.iter().enumerate() {
        for i in 0..N_JOINTS {
            z[k * N_JOINTS + i] = part[i];
        }
    }
    z
}

/// The first joint whose entry of `v` is not finite.
#[inline]
fn first_non_finite(v: &Vec3) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

/// Evaluate the controller at time `t`: errors e1, e2, e3, barrier ξ (6), virtual velocity
/// α (10), desired current τ_d (16)–(17) and T_d, voltage u (20)–(21) and U, and the bases h1,
/// h2 that the adaptation laws (24) need.
///
/// Fails with [`ViolationKind::OutsideBounds`] at |ξ_i| ≥ 1 (the controller is undefined
/// there; the periodic tan/sec² formulas are never continued past the bound), with
/// [`ViolationKind::DegenerateBounds`] when the bounds do not enclose x_d, and with
/// [`ViolationKind::NonFinite`] if any intermediate overflows. An `Ok` output is all finite.
pub fn evaluate(
    p: &ControllerParams,
    adaptive: &AdaptiveState,
    m: &Measurement,
    r: &Reference,
    t: f64,
) -> Result<ControllerOutput, ConstraintViolation> {
    // e1 = q − x_d.
    let e1 = m.q - r.x_d;
    let mut xi = Vec3::zeros();
    let mut alpha = Vec3::zeros();
    let mut coupling = Vec3::zeros();
    for i in 0..N_JOINTS {
        let joint = joint_barrier(p, r, m, e1[i], i, t)?;
        xi[i] = joint.xi;
        alpha[i] = joint.alpha;
        coupling[i] = joint.coupling;
    }
    // e2 = q̇ − α.
    let e2 = m.qd - alpha;

    // τ_l = Ŵ1ᵀ h1 − D̂_r ∘ tanh(e2/η1) − f̄ ∘ tanh(e2/η2), eq. (17).
    let h1 = rbf_basis(&stack::<9>(&[&m.q, &m.qd, &alpha]), p);
    let smooth_sign_e2 = smooth_sign(&e2, p.eta1);
    // η1 = η2 in the paper: one tanh serves both terms.
    let smooth_sign_e2_eta2 = if p.eta2 == p.eta1 {
        smooth_sign_e2
    } else {
        smooth_sign(&e2, p.eta2)
    };
    let tau_l = adaptive.w1.tr_mul(&h1)
        - adaptive.dr.component_mul(&smooth_sign_e2)
        - p.f_bar.component_mul(&smooth_sign_e2_eta2);
    // τ_d = K_N⁻¹ (τ_l − k2 e2 − Ξ), eq. (16): a desired current.
    let tau_d = (tau_l - p.k2.component_mul(&e2) - coupling).component_div(&p.kn);
    let t_d = saturate(&tau_d, &p.tau_m);
    // e3 = I − T_d.
    let e3 = m.i - t_d;

    // u = Ŵ2ᵀ h2 − D̂_a ∘ tanh(e3/η3) − k3 e3 − K_N e2, eqs. (20)–(21).
    let h2 = rbf_basis(&stack::<15>(&[&m.q, &m.qd, &m.i, &alpha, &t_d]), p);
    let smooth_sign_e3 = smooth_sign(&e3, p.eta3);
    let u = adaptive.w2.tr_mul(&h2)
        - adaptive.da.component_mul(&smooth_sign_e3)
        - p.k3.component_mul(&e3)
        - p.kn.component_mul(&e2);
    let u_sat = saturate(&u, &p.u_m);

    let out = ControllerOutput {
        u_sat,
        u,
        tau_d,
        t_d,
        e1,
        e2,
        e3,
        xi,
        alpha,
        x_d: r.x_d,
        k_upper: r.k_upper,
        k_lower: r.k_lower,
        h1,
        h2,
        smooth_sign_e2,
        smooth_sign_e3,
    };
    check_finite(out, m, t)
}

/// Pass `out` if every value is finite, else name the first quantity that is not.
fn check_finite(
    out: ControllerOutput,
    m: &Measurement,
    t: f64,
) -> Result<ControllerOutput, ConstraintViolation> {
    let vectors: [(&'static str, &Vec3); 12] = [
        ("e1", &out.e1),
        ("alpha", &out.alpha),
        ("e2", &out.e2),
        ("tau_d", &out.tau_d),
        ("T_d", &out.t_d),
        ("e3", &out.e3),
        ("u", &out.u),
        ("U", &out.u_sat),
        ("xi", &out.xi),
        ("x_d", &out.x_d),
        ("k_upper", &out.k_upper),
        ("k_lower", &out.k_lower),
    ];
    for (quantity, v) in vectors {
        if let Some(i) = first_non_finite(v) {
            return Err(ConstraintViolation {
                joint: i + 1,
                t,
                q: m.q[i],
                lower: out.k_lower[i],
                upper: out.k_upper[i],
                xi: out.xi[i],
                kind: ViolationKind::NonFinite { quantity },
            });
        }
    }
    // h1, h2 ∈ [0, 1] by construction unless an input was NaN; inputs are finite here because
    // e1, e2, e3 are, but keep the guarantee explicit.
    for (quantity, h) in [("h1", &out.h1), ("h2", &out.h2)] {
        if h.iter().any(|x| !x.is_finite()) {
            return Err(ConstraintViolation {
                joint: 1,
                t,
                q: m.q[0],
                lower: out.k_lower[0],
                upper: out.k_upper[0],
                xi: out.xi[0],
                kind: ViolationKind::NonFinite { quantity },
            });
        }
    }
    Ok(out)
}
