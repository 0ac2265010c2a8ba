//! dV1/dt along a trajectory equals eq. (11) with the α of (10): this checks ξ (6), the barrier
//! (5) and α (10) together.
//!
//! The paper, eq. (11): V̇1 = Σ_i e1,i e2,i sec²(πξ_i²/2) − Σ_i k1,i k_b,i² ξ_i² sec²(πξ_i²/2),
//! obtained by substituting (9) and (10) into (8), with e2 = q̇ − α.
//!
//! The trajectory is prescribed (no plant needed for V1, which depends on q and t only):
//! q(t) = x_d(t) + e(t) with the case-1 reference and bounds of eq. (33), and smooth errors e(t)
//! that start on the wide side of each joint's bounds, then oscillate through e1 = 0 (so both
//! k_m and k_n are used), and stay inside the bounds for all t ≥ 0.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure should stop the test

mod common;

use std::f64::consts::PI;

use common::barrier_of;
use controller_model::{
    barrier_lyapunov, builtin_reference, evaluate, AdaptiveState, ControllerParams, Measurement,
    Vec3,
};

/// e(t) and ė(t): e_i = b_i e^(−t) + 0.15 sin(ω_i t + φ_i). With case-1 bounds (k_m, k_n) =
/// (0.2, 1.8e^(−t) + 0.2), (0.8e^(−t) + 0.2, 0.2), (0.2, 0.6e^(−t) + 0.2), the choices
/// b = (−1.2, 0.5, −0.4) keep |e| inside on both sides: e.g. joint 1, −1.2e^(−t) − 0.15 >
/// −1.8e^(−t) − 0.2 and 0.15 < 0.2.
fn error_trajectory(t: f64) -> (Vec3, Vec3) {
    let b = [-1.2, 0.5, -0.4];
    let omega = [3.0, 2.0, 5.0];
    let phase = [0.3, 1.0, 0.0];
    let decay = (-t).exp();
    let e = Vec3::from_fn(|i, _| b[i] * decay + 0.15 * (omega[i] * t + phase[i]).sin());
    let e_dot =
        Vec3::from_fn(|i, _| -b[i] * decay + 0.15 * omega[i] * (omega[i] * t + phase[i]).cos());
    (e, e_dot)
}

fn measurement(p: &ControllerParams, t: f64) -> Measurement {
    let r = builtin_reference(p, t);
    let (e, e_dot) = error_trajectory(t);
    Measurement {
        q: r.x_d + e,
        qd: r.x_d_dot + e_dot,
        i: Vec3::repeat(0.1),
    }
}

fn v1(p: &ControllerParams, t: f64) -> f64 {
    let r = builtin_reference(p, t);
    barrier_lyapunov(&measurement(p, t).q, &r).expect("trajectory stays inside the bounds")
}

#[test]
fn v1_rate_by_finite_differences_equals_eq11() {
    let p = ControllerParams::default();
    let a = AdaptiveState::initial(&p);
    // Fourth-order central difference with δ = 1e-3: truncation δ⁴ V1⁽⁵⁾/30 ~ 1e-12 · V1⁽⁵⁾,
    // rounding ~ 1e-16 · V1 / δ = 1e-13 · V1. With V1 and its derivatives O(1)–O(100) here, the
    // relative tolerance 1e-7 of the largest term of (11) leaves a wide margin while still
    // catching any wrong factor (a missing (1 − sinc) term shifts V̇1 by ~1e-2 relative).
    let delta = 1e-3;
    let mut checked = 0;
    let mut crossings = [0usize; 3];
    let mut previous_sign = [0.0f64; 3];
    for k in 0..=2000 {
        let t = 5.0 * k as f64 / 2000.0 + 2.0 * delta;
        let r = builtin_reference(&p, t);
        let m = measurement(&p, t);
        let out = evaluate(&p, &a, &m, &r, t).unwrap();
        for i in 0..3 {
            let sign = out.e1[i].signum();
            if previous_sign[i] != 0.0 && sign != previous_sign[i] {
                crossings[i] += 1;
            }
            previous_sign[i] = sign;
        }
        // Skip stencils across a sign change of e1 (k_b switches: V1 is only C¹ there).
        let signs_constant = (0..3).all(|i| {
            let s =
                |tt: f64| (measurement(&p, tt).q[i] - builtin_reference(&p, tt).x_d[i]).signum();
            s(t - 2.0 * delta) == s(t + 2.0 * delta)
        });
        if !signs_constant {
            continue;
        }
        let fd = (-v1(&p, t + 2.0 * delta) + 8.0 * v1(&p, t + delta) - 8.0 * v1(&p, t - delta)
            + v1(&p, t - 2.0 * delta))
            / (12.0 * delta);

        // Eq. (11), transcribed with the test's own k_b and sec², and e2 = q̇ − α from the
        // controller.
        let mut coupling_sum = 0.0;
        let mut damping_sum = 0.0;
        let mut scale = 0.0;
        for i in 0..3 {
            let e1 = m.q[i] - r.x_d[i];
            let (k_b, _) = barrier_of(&r, e1, i);
            let xi = e1 / k_b;
            let c = (PI * xi * xi / 2.0).cos();
            let sec2 = 1.0 / (c * c);
            let e2 = m.qd[i] - out.alpha[i];
            coupling_sum += e1 * e2 * sec2;
            damping_sum += p.k1[i] * k_b * k_b * xi * xi * sec2;
            scale += (e1 * e2 * sec2).abs() + (p.k1[i] * k_b * k_b * xi * xi * sec2).abs();
        }
        let eq11 = coupling_sum - damping_sum;
        assert!(
            (fd - eq11).abs() <= 1e-7 * scale,
            "t = {t}: dV1/dt by finite differences {fd:e} but eq. (11) gives {eq11:e}"
        );
        checked += 1;
    }
    // The trajectory must really exercise both barrier sides on every joint.
    assert!(checked > 1900, "only {checked} points checked");
    for (i, n) in crossings.iter().enumerate() {
        assert!(*n >= 2, "e1 of joint {} crossed 0 only {n} times", i + 1);
    }
}

#[test]
fn v1_is_the_tangent_blf() {
    // Eq. (5) by hand at t = 0 of case 1: ξ = (−0.9, 0.8, −0.75), k_b = (2.0, 1.0, 0.8), so
    // V1 = Σ k_b²/π tan(πξ²/2). Tolerance: a few roundings of O(1) values, 1e-14.
    let p = ControllerParams::default();
    let r = builtin_reference(&p, 0.0);
    let q = Vec3::new(-1.8, 0.8, -0.6);
    let want: f64 = [(2.0, -0.9), (1.0, 0.8), (0.8, -0.75)]
        .iter()
        .map(|(k, xi): &(f64, f64)| k * k / PI * (PI * xi * xi / 2.0).tan())
        .sum();
    let got = barrier_lyapunov(&q, &r).unwrap();
    assert!((got - want).abs() <= 1e-14 * want, "{got} vs {want}");
    // On the bound V1 is infinite: reported as None.
    assert_eq!(barrier_lyapunov(&Vec3::new(-2.0, 0.8, -0.6), &r), None);
}
