//! The adaptation laws (24) and their integration over one communication step with e2, e3, h1,
//! h2 held at their values at the step's start.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure should stop the test

mod common;

use common::{random_adaptive, random_point, seeded};
use controller_model::{
    adaptation_rates, advance_adaptation, evaluate, AdaptationMethod, AdaptiveState,
    ControllerOutput, ControllerParams, Vec3, Weights, N_NODES,
};

/// Eq. (24) transcribed element by element.
fn rates_eq24(p: &ControllerParams, a: &AdaptiveState, out: &ControllerOutput) -> AdaptiveState {
    let mut rate = AdaptiveState {
        w1: Weights::zeros(),
        w2: Weights::zeros(),
        dr: Vec3::zeros(),
        da: Vec3::zeros(),
    };
    for i in 0..3 {
        for j in 0..N_NODES {
            rate.w1[(j, i)] = -p.gamma1 * (out.e2[i] * out.h1[j] + p.sigma1 * a.w1[(j, i)]);
            rate.w2[(j, i)] = -p.gamma2 * (out.e3[i] * out.h2[j] + p.sigma2 * a.w2[(j, i)]);
        }
        rate.dr[i] = out.e2[i] * (out.e2[i] / p.eta1).tanh() - p.sigma_r * a.dr[i];
        rate.da[i] = out.e3[i] * (out.e3[i] / p.eta3).tanh() - p.sigma_a * a.da[i];
    }
    rate
}

fn flatten(a: &AdaptiveState) -> Vec<f64> {
    a.w1.iter()
        .chain(a.w2.iter())
        .chain(a.dr.iter())
        .chain(a.da.iter())
        .copied()
        .collect()
}

fn max_abs_diff(a: &AdaptiveState, b: &AdaptiveState) -> f64 {
    flatten(a)
        .iter()
        .zip(flatten(b))
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn max_abs(a: &AdaptiveState) -> f64 {
    flatten(a).iter().map(|x| x.abs()).fold(0.0, f64::max)
}

fn add_scaled(a: &AdaptiveState, rate: &AdaptiveState, s: f64) -> AdaptiveState {
    AdaptiveState {
        w1: a.w1 + rate.w1 * s,
        w2: a.w2 + rate.w2 * s,
        dr: a.dr + rate.dr * s,
        da: a.da + rate.da * s,
    }
}

/// Classical RK4 on the held dynamics ẋ = rates(x; out) with `substeps` equal sub-steps.
fn rk4_reference(
    p: &ControllerParams,
    a: &AdaptiveState,
    out: &ControllerOutput,
    h: f64,
    substeps: usize,
) -> AdaptiveState {
    let dt = h / substeps as f64;
    let mut x = *a;
    for _ in 0..substeps {
        let k1 = rates_eq24(p, &x, out);
        let k2 = rates_eq24(p, &add_scaled(&x, &k1, dt / 2.0), out);
        let k3 = rates_eq24(p, &add_scaled(&x, &k2, dt / 2.0), out);
        let k4 = rates_eq24(p, &add_scaled(&x, &k3, dt), out);
        let sum = AdaptiveState {
            w1: k1.w1 + (k2.w1 + k3.w1) * 2.0 + k4.w1,
            w2: k1.w2 + (k2.w2 + k3.w2) * 2.0 + k4.w2,
            dr: k1.dr + (k2.dr + k3.dr) * 2.0 + k4.dr,
            da: k1.da + (k2.da + k3.da) * 2.0 + k4.da,
        };
        x = add_scaled(&x, &sum, dt / 6.0);
    }
    x
}

/// Random operating points of case 1 with random adaptive states.
fn samples(seed: u64, n: usize) -> Vec<(ControllerParams, AdaptiveState, ControllerOutput)> {
    let mut rng = seeded(seed);
    let p = ControllerParams::default();
    (0..n)
        .map(|_| {
            let (t, r, m) = random_point(&mut rng, &p, 0.0, 0.95);
            let a = random_adaptive(&mut rng, 20.0, 5.0);
            let out = evaluate(&p, &a, &m, &r, t).unwrap();
            (p, a, out)
        })
        .collect()
}

#[test]
fn rates_are_eq24() {
    // Same products and sums as the transcription, possibly in another association order:
    // 4 ulp of the largest term.
    for (p, a, out) in samples(1, 200) {
        let got = adaptation_rates(&p, &a, &out);
        let want = rates_eq24(&p, &a, &out);
        let scale = max_abs(&want).max(p.gamma1 * 20.0 * p.sigma1);
        assert!(max_abs_diff(&got, &want) <= 4.0 * f64::EPSILON * scale);
    }
}

#[test]
fn exact_hold_matches_fine_rk4() {
    // Reference: RK4 with 1e4 sub-steps on the same held dynamics. The fastest rate is
    // Γσ = 5 /s, so at h = 0.5 s one sub-step has λ dt = 2.5e-4 and RK4's local error
    // (λ dt)⁵/120 ≈ 1e-20: the reference is exact up to round-off accumulated over 1e4 steps
    // (≲ 1e4 · 1e-16 = 1e-12 of the state's size). Tolerance 1e-10 relative to the largest of
    // the state and the change over the step.
    for (mut p, a, out) in samples(2, 5) {
        p.adaptation = AdaptationMethod::ExactHold;
        for h in [1e-4, 1e-2, 0.5] {
            let exact = advance_adaptation(&p, &a, &out, h);
            let reference = rk4_reference(&p, &a, &out, h, 10_000);
            let scale = max_abs(&a).max(max_abs_diff(&reference, &a));
            let err = max_abs_diff(&exact, &reference);
            assert!(
                err <= 1e-10 * scale,
                "h = {h}: |exact - RK4| = {err:e}, scale {scale:e}"
            );
        }
    }
}

#[test]
fn explicit_euler_is_the_literal_euler_step() {
    // x(t + h) = x + h ẋ(t) with ẋ from the eq. (24) transcription: a multiply-add per element,
    // possibly associated differently: 4 ulp of the largest term.
    for (mut p, a, out) in samples(3, 200) {
        p.adaptation = AdaptationMethod::ExplicitEuler;
        for h in [1e-4, 1e-3] {
            let got = advance_adaptation(&p, &a, &out, h);
            let want = add_scaled(&a, &rates_eq24(&p, &a, &out), h);
            let scale = max_abs(&want).max(max_abs(&a));
            assert!(max_abs_diff(&got, &want) <= 4.0 * f64::EPSILON * scale);
        }
    }
}

#[test]
fn exact_hold_and_euler_differ_at_second_order() {
    // The two agree to first order: their difference over one step is (h²/2) ẍ + O(h³), so
    // shrinking h by 10 shrinks it by 100 (between 80 and 120 allows the O(h³) term).
    for (p, a, out) in samples(4, 20) {
        let diff = |h: f64| {
            let exact = advance_adaptation(
                &ControllerParams {
                    adaptation: AdaptationMethod::ExactHold,
                    ..p
                },
                &a,
                &out,
                h,
            );
            let euler = advance_adaptation(
                &ControllerParams {
                    adaptation: AdaptationMethod::ExplicitEuler,
                    ..p
                },
                &a,
                &out,
                h,
            );
            max_abs_diff(&exact, &euler)
        };
        let ratio = diff(1e-2) / diff(1e-3);
        assert!((80.0..120.0).contains(&ratio), "ratio {ratio}");
    }
}

#[test]
fn exact_hold_limits() {
    // h → ∞: the held dynamics settle at the steady state, Ŵ1 → −e2 h1ᵀ/σ1 (from
    // 0 = −Γ1(e2 h1 + σ1 Ŵ1)), D̂_r → e2 tanh(e2/η1)/σ_r. e^{−Γσh} at h = 1e4 is 0 in f64, so
    // the result is exactly the steady state up to one rounding (4 ulp).
    let (p, a, out) = samples(5, 1).remove(0);
    let settled = advance_adaptation(&p, &a, &out, 1e4);
    for i in 0..3 {
        for j in 0..N_NODES {
            let want = -out.e2[i] * out.h1[j] / p.sigma1;
            assert!(
                (settled.w1[(j, i)] - want).abs() <= 4.0 * f64::EPSILON * want.abs().max(1e-300)
            );
        }
        let want = out.e2[i] * (out.e2[i] / p.eta1).tanh() / p.sigma_r;
        // (1 − e^{−σh})/σ with e^{−500} ≈ 7e-218: exact to rounding.
        assert!((settled.dr[i] - want).abs() <= 4.0 * f64::EPSILON * want.abs());
    }
    // h = 0: nothing moves.
    assert_eq!(advance_adaptation(&p, &a, &out, 0.0), a);
}

#[test]
fn initial_state_and_norms() {
    // docs/model.md §2.7: every element starts at 0.1; ‖Ŵ‖_F = 0.1 √(l n) = 0.1 √30 = 0.5477225575
    // (tests/golden/README.md's W1_norm at t = 0). One sqrt: 1e-15 relative.
    let p = ControllerParams::default();
    let a = AdaptiveState::initial(&p);
    assert!(a.w1.iter().chain(a.w2.iter()).all(|&w| w == 0.1));
    assert_eq!((a.dr, a.da), (Vec3::repeat(0.1), Vec3::repeat(0.1)));
    let want = 0.1 * 30f64.sqrt();
    assert!((a.w1_norm() - want).abs() <= 1e-15 && (a.w2_norm() - want).abs() <= 1e-15);
    assert!(a.is_finite());
}
