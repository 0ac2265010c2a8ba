//! The adaptive states Ŵ1, Ŵ2, D̂_r, D̂_a and their laws, eq. (24) (docs/model.md §2.7), with the
//! integration over one communication step.

use serde::{Deserialize, Serialize};

use crate::params::{AdaptationMethod, ControllerParams};
use crate::signals::{AdaptiveState, ControllerOutput};
use crate::{Vec3, Weights};

/// The forcing terms of (24), i.e. the rates without the σ-modification:
/// (h1 e2ᵀ, h2 e3ᵀ as l×n matrices, e2 ∘ tanh(e2/η1), e3 ∘ tanh(e3/η3)); the tanh values are
/// the ones [`crate::evaluate`] computed for (17) and (21).
#[inline]
fn forcing(out: &ControllerOutput) -> (Weights, Weights, Vec3, Vec3) {
    let w1 = out.h1 * out.e2.transpose();
    let w2 = out.h2 * out.e3.transpose();
    let dr = out.e2.component_mul(&out.smooth_sign_e2);
    let da = out.e3.component_mul(&out.smooth_sign_e3);
    (w1, w2, dr, da)
}

/// The right-hand side of eq. (24), per joint i:
/// dŴ1_i/dt = −Γ1 (e2,i h1 + σ1 Ŵ1_i), dŴ2_i/dt = −Γ2 (e3,i h2 + σ2 Ŵ2_i),
/// dD̂_r,i/dt = e2,i tanh(e2,i/η1) − σ_r D̂_r,i, dD̂_a,i/dt = e3,i tanh(e3,i/η3) − σ_a D̂_a,i.
/// Γ and σ come from `p`; e2, e3, h1, h2 and the tanh values from `out` (η as `out` was
/// evaluated with).
pub fn adaptation_rates(
    p: &ControllerParams,
    a: &AdaptiveState,
    out: &ControllerOutput,
) -> AdaptiveState {
    let (f_w1, f_w2, f_dr, f_da) = forcing(out);
    AdaptiveState {
        w1: -(f_w1 + a.w1 * p.sigma1) * p.gamma1,
        w2: -(f_w2 + a.w2 * p.sigma2) * p.gamma2,
        dr: f_dr - a.dr * p.sigma_r,
        da: f_da - a.da * p.sigma_a,
    }
}

/// The exact solution of ẋ = −λ x + f over h with λ, f constant:
/// x(h) = x e^{−λh} + f (1 − e^{−λh})/λ. Returns (e^{−λh}, (1 − e^{−λh})/λ), the second as
/// h φ(λh) with φ(y) = −expm1(−y)/y, which has no cancellation at small λh and tends to h
/// (φ(0) = 1) when λh underflows.
#[inline]
fn hold_factors(lambda: f64, h: f64) -> (f64, f64) {
    let y = lambda * h;
    let decay = (-y).exp();
    let phi = if y > 0.0 { -(-y).exp_m1() / y } else { 1.0 };
    (decay, h * phi)
}

/// The factors (e^{−λh}, (1 − e^{−λh})/λ) of the exact hold of the four laws of (24), which
/// depend only on Γ, σ and h: a master that keeps its step size and the gains needs them once,
/// not at every step. They remember what they were computed for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct HoldFactors {
    /// (h, Γ1, σ1, Γ2, σ2, σ_r, σ_a) the factors belong to.
    key: [f64; 7],
    w1: (f64, f64),
    w2: (f64, f64),
    dr: (f64, f64),
    da: (f64, f64),
}

impl HoldFactors {
    fn key(p: &ControllerParams, h: f64) -> [f64; 7] {
        [
            h, p.gamma1, p.sigma1, p.gamma2, p.sigma2, p.sigma_r, p.sigma_a,
        ]
    }

    /// The factors for the gains of `p` and the step `h`.
    pub fn new(p: &ControllerParams, h: f64) -> Self {
        // The paper's rates coincide (Γ1σ1 = Γ2σ2, σ_r = σ_a): compute each pair once.
        let lambda_w1 = p.gamma1 * p.sigma1;
        let lambda_w2 = p.gamma2 * p.sigma2;
        let w1 = hold_factors(lambda_w1, h);
        let w2 = if lambda_w2 == lambda_w1 {
            w1
        } else {
            hold_factors(lambda_w2, h)
        };
        let dr = hold_factors(p.sigma_r, h);
        let da = if p.sigma_a == p.sigma_r {
            dr
        } else {
            hold_factors(p.sigma_a, h)
        };
        HoldFactors {
            key: Self::key(p, h),
            w1,
            w2,
            dr,
            da,
        }
    }

    /// Whether these are the factors of `p` and `h` (bit for bit: a tuned gain or another step
    /// size needs new ones).
    pub fn belong_to(&self, p: &ControllerParams, h: f64) -> bool {
        self.key
            .iter()
            .zip(Self::key(p, h))
            .all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

/// Advance the adaptive states from t to t + h with e2, e3, h1, h2 of `out` (all at t) held,
/// by `p.adaptation`:
/// - [`AdaptationMethod::ExactHold`]: the exact solution of the held dynamics. For Ŵ1,
///   λ = Γ1 σ1 and f = −Γ1 e2 h1ᵀ, so Ŵ1(t+h) = Ŵ1 e^{−Γ1σ1h} − (e2 h1ᵀ/σ1)(1 − e^{−Γ1σ1h});
///   likewise Ŵ2; for D̂_r, λ = σ_r and f = e2 ∘ tanh(e2/η1); likewise D̂_a.
/// - [`AdaptationMethod::ExplicitEuler`]: a + h · [`adaptation_rates`] at t.
pub fn advance_adaptation(
    p: &ControllerParams,
    a: &AdaptiveState,
    out: &ControllerOutput,
    h: f64,
) -> AdaptiveState {
    advance_adaptation_held(p, a, out, h, &HoldFactors::new(p, h))
}

/// [`advance_adaptation`] with the exact-hold factors given: they must belong to `p` and `h`
/// ([`HoldFactors::belong_to`]); the result is then bit-equal.
pub fn advance_adaptation_held(
    p: &ControllerParams,
    a: &AdaptiveState,
    out: &ControllerOutput,
    h: f64,
    factors: &HoldFactors,
) -> AdaptiveState {
    match p.adaptation {
        AdaptationMethod::ExplicitEuler => {
            let rate = adaptation_rates(p, a, out);
            AdaptiveState {
                w1: a.w1 + rate.w1 * h,
                w2: a.w2 + rate.w2 * h,
                dr: a.dr + rate.dr * h,
                da: a.da + rate.da * h,
            }
        }
        AdaptationMethod::ExactHold => {
            let (f_w1, f_w2, f_dr, f_da) = forcing(out);
            let (decay_w1, gain_w1) = factors.w1;
            let (decay_w2, gain_w2) = factors.w2;
            let (decay_dr, gain_dr) = factors.dr;
            let (decay_da, gain_da) = factors.da;
            AdaptiveState {
                w1: a.w1 * decay_w1 - f_w1 * (p.gamma1 * gain_w1),
                w2: a.w2 * decay_w2 - f_w2 * (p.gamma2 * gain_w2),
                dr: a.dr * decay_dr + f_dr * gain_dr,
                da: a.da * decay_da + f_da * gain_da,
            }
        }
    }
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

/// `Ok` when every adaptive state is finite and both weight norms (outputs) are representable:
/// what a step must leave and the initial weights must give, since no output may be NaN or
/// infinite. The `Err` names the culprit.
pub fn check_representable(adaptive: &AdaptiveState) -> Result<(), String> {
    // Taken on every step: a finite sum of the squares of all 66 values proves each element
    // finite and both Frobenius norms representable, so the element scan below runs only to
    // name the culprit.
    let sum_of_squares = sum_of_squares(adaptive.w1.as_slice())
        + sum_of_squares(adaptive.w2.as_slice())
        + sum_of_squares(adaptive.dr.as_slice())
        + sum_of_squares(adaptive.da.as_slice());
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

/// Σ x² in six independent partial sums: the single running sum is one dependent chain of
/// additions, which the processor cannot overlap. Only its finiteness is used.
fn sum_of_squares(values: &[f64]) -> f64 {
    let mut partial = [0.0_f64; 6];
    let chunks = values.chunks_exact(6);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (sum, x) in partial.iter_mut().zip(chunk) {
            *sum += x * x;
        }
    }
    let mut total =
        (partial[0] + partial[1]) + (partial[2] + partial[3]) + (partial[4] + partial[5]);
    for x in rest {
        total += x * x;
    }
    total
}
