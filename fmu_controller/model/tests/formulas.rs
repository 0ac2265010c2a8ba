//! Each formula of docs/model.md §2 against an independent evaluation written here: hand-derived
//! values, or a literal transcription of the paper's form (eqs. (6), (10), (16), (17), (20),
//! (21), the RBF of docs/model.md §2.6).
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure should stop the test

mod common;

use std::f64::consts::PI;

use common::{barrier_of, case1_initial_measurement, random_adaptive, random_point, seeded};
use controller_model::{
    active_barrier, barrier_coupling, builtin_reference, evaluate, one_minus_sinc, rbf_centre,
    sinc, AdaptiveState, ControllerOutput, ControllerParams, Measurement, Reference, Vec3, N_NODES,
};

/// ξ by the paper's literal eq. (6): ξ = μ(e1) e1/k_m + (1 − μ(e1)) e1/k_n, μ(x) = 1 if x > 0.
fn xi_eq6(e1: f64, k_m: f64, k_n: f64) -> f64 {
    let mu = if e1 > 0.0 { 1.0 } else { 0.0 };
    mu * e1 / k_m + (1.0 - mu) * e1 / k_n
}

/// α by the paper's literal eq. (10) (with the 0/0 at e1 = 0: only for e1 ≠ 0).
fn alpha_eq10(x_d_dot: f64, k1: f64, e1: f64, k_b: f64, k_b_dot: f64) -> f64 {
    let xi = e1 / k_b;
    let half = PI * xi * xi / 2.0;
    x_d_dot - 2.0 * k_b * k_b_dot / (PI * e1) * half.sin() * half.cos() - k1 * e1
        + e1 * k_b_dot / k_b
}

/// h_j(Z) = exp(−(Z − ϑ_j)ᵀ(Z − ϑ_j)/ψ²) with ϑ_j = c_j 𝟙, directly (eq. (17)'s definition).
fn rbf_direct(z: &[f64], centre_min: f64, centre_max: f64, width: f64) -> [f64; N_NODES] {
    let mut h = [0.0; N_NODES];
    for (j, hj) in h.iter_mut().enumerate() {
        let c = centre_min + (centre_max - centre_min) * j as f64 / (N_NODES - 1) as f64;
        let d2: f64 = z.iter().map(|zk| (zk - c) * (zk - c)).sum();
        *hj = (-d2 / (width * width)).exp();
    }
    h
}

/// The whole controller by the paper's forms, joint by joint, without nalgebra arithmetic.
struct Literal {
    xi: [f64; 3],
    alpha: [f64; 3],
    e2: [f64; 3],
    coupling: [f64; 3],
    tau_d: [f64; 3],
    t_d: [f64; 3],
    e3: [f64; 3],
    u: [f64; 3],
    u_sat: [f64; 3],
    h1: [f64; N_NODES],
    h2: [f64; N_NODES],
}

fn literal(p: &ControllerParams, a: &AdaptiveState, m: &Measurement, r: &Reference) -> Literal {
    let mut xi = [0.0; 3];
    let mut alpha = [0.0; 3];
    let mut e2 = [0.0; 3];
    let mut coupling = [0.0; 3];
    for i in 0..3 {
        let e1 = m.q[i] - r.x_d[i];
        let k_m = r.k_upper[i] - r.x_d[i];
        let k_n = r.x_d[i] - r.k_lower[i];
        xi[i] = xi_eq6(e1, k_m, k_n);
        let (k_b, k_b_dot) = barrier_of(r, e1, i);
        alpha[i] = alpha_eq10(r.x_d_dot[i], p.k1[i], e1, k_b, k_b_dot);
        e2[i] = m.qd[i] - alpha[i];
        let c = (PI * xi[i] * xi[i] / 2.0).cos();
        coupling[i] = e1 / (c * c);
    }
    let z1: Vec<f64> = (0..3)
        .map(|i| m.q[i])
        .chain((0..3).map(|i| m.qd[i]))
        .chain(alpha.iter().copied())
        .collect();
    let h1 = rbf_direct(&z1, p.nn_center_min, p.nn_center_max, p.nn_width);
    let mut tau_d = [0.0; 3];
    let mut t_d = [0.0; 3];
    let mut e3 = [0.0; 3];
    for i in 0..3 {
        let nn: f64 = (0..N_NODES).map(|j| a.w1[(j, i)] * h1[j]).sum();
        let tau_l = nn - a.dr[i] * (e2[i] / p.eta1).tanh() - p.f_bar[i] * (e2[i] / p.eta2).tanh();
        tau_d[i] = (tau_l - p.k2[i] * e2[i] - coupling[i]) / p.kn[i];
        t_d[i] = p.tau_m[i] * (tau_d[i] / p.tau_m[i]).tanh();
        e3[i] = m.i[i] - t_d[i];
    }
    let z2: Vec<f64> = (0..3)
        .map(|i| m.q[i])
        .chain((0..3).map(|i| m.qd[i]))
        .chain((0..3).map(|i| m.i[i]))
        .chain(alpha.iter().copied())
        .chain(t_d.iter().copied())
        .collect();
    let h2 = rbf_direct(&z2, p.nn_center_min, p.nn_center_max, p.nn_width);
    let mut u = [0.0; 3];
    let mut u_sat = [0.0; 3];
    for i in 0..3 {
        let nn: f64 = (0..N_NODES).map(|j| a.w2[(j, i)] * h2[j]).sum();
        u[i] = nn - a.da[i] * (e3[i] / p.eta3).tanh() - p.k3[i] * e3[i] - p.kn[i] * e2[i];
        u_sat[i] = p.u_m[i] * (u[i] / p.u_m[i]).tanh();
    }
    Literal {
        xi,
        alpha,
        e2,
        coupling,
        tau_d,
        t_d,
        e3,
        u,
        u_sat,
        h1,
        h2,
    }
}

fn assert_close(what: &str, got: f64, want: f64, scale: f64, rel_tol: f64) {
    let err = (got - want).abs();
    assert!(
        err <= rel_tol * scale.max(want.abs()),
        "{what}: got {got:e}, want {want:e}, |diff| = {err:e} > {rel_tol:e} * {:e}",
        scale.max(want.abs())
    );
}

/// A constant external reference: x_d = 0, ẋ_d = 0, bounds ±1 at rest (k̇_b = 0).
fn resting_reference() -> Reference {
    Reference {
        x_d: Vec3::zeros(),
        x_d_dot: Vec3::zeros(),
        k_upper: Vec3::repeat(1.0),
        k_lower: Vec3::repeat(-1.0),
        k_upper_dot: Vec3::zeros(),
        k_lower_dot: Vec3::zeros(),
    }
}

#[test]
fn barrier_coordinate_case1_hand_values_both_signs() {
    // Hand-derived (docs/model.md §2.1, 3): at t = 0, x_d = 0, k_m = a_u + a_o, k_n = a_l + a_o, so
    // ξ1 = −1.8/(1.8 + 0.2) = −0.9 (e1 < 0 → k_n), ξ2 = 0.8/(0.8 + 0.2) = 0.8 (e1 > 0 → k_m),
    // ξ3 = −0.6/(0.6 + 0.2) = −0.75; tests/golden/README.md lists the same ξ(0).
    let p = ControllerParams::default();
    let r = builtin_reference(&p, 0.0);
    let out = evaluate(
        &p,
        &AdaptiveState::initial(&p),
        &case1_initial_measurement(),
        &r,
        0.0,
    )
    .unwrap();
    let want = [-0.9, 0.8, -0.75];
    for (i, &want_i) in want.iter().enumerate() {
        // One division of decimals that are not exact in binary: a few ulp.
        assert_close("xi", out.xi[i], want_i, 0.0, 4.0 * f64::EPSILON);
    }

    // The other side of each joint: e1 > 0 on joint 1 uses k_m,1 = a_u e^(−t) + a_o = 0.2
    // (a_u,1 = 0), e1 < 0 on joint 2 uses k_n,2 = a_l e^(−t) + a_o = 0.2 (a_l,2 = 0).
    let t = 1.0;
    let r = builtin_reference(&p, t);
    let m = Measurement {
        q: r.x_d + Vec3::new(0.1, -0.1, 0.05),
        qd: Vec3::zeros(),
        i: Vec3::zeros(),
    };
    let out = evaluate(&p, &AdaptiveState::initial(&p), &m, &r, t).unwrap();
    let k_m3 = 0.2; // a_u,3 = 0
    let want = [0.5, -0.5, 0.05 / k_m3];
    for (i, &want_i) in want.iter().enumerate() {
        // e1 = (x_d + δ) − x_d carries one rounding of x_d (|x_d| < 1): 1e-15 relative to ξ.
        assert_close("xi (t = 1)", out.xi[i], want_i, 0.0, 1e-14);
        let e1 = out.e1[i];
        let k_m = r.k_upper[i] - r.x_d[i];
        let k_n = r.x_d[i] - r.k_lower[i];
        assert_close("xi vs eq. (6)", out.xi[i], xi_eq6(e1, k_m, k_n), 0.0, 1e-15);
    }
}

#[test]
fn zero_error_uses_lower_distance() {
    // μ(0) = 0 in eq. (6): e1 = 0 selects k_n. Exact selection, no arithmetic.
    assert_eq!(active_barrier(0.0, 1.0, 10.0, 2.0, 20.0), (2.0, 20.0));
    assert_eq!(active_barrier(-0.0, 1.0, 10.0, 2.0, 20.0), (2.0, 20.0));
    assert_eq!(active_barrier(1e-300, 1.0, 10.0, 2.0, 20.0), (1.0, 10.0));
    assert_eq!(active_barrier(-1e-300, 1.0, 10.0, 2.0, 20.0), (2.0, 20.0));
}

#[test]
fn hand_derived_single_point() {
    // Hand-derived: W = 0, D̂ = 0, f̄ = 0, resting bounds ±1 (k̇_b = 0), e1 = 0.5 on every
    // joint, q̇ = 0, I = 0. Then ξ = 0.5, α = −k1 e1 = −1.5, e2 = 1.5,
    // sec²(π/8) = 2/(1 + cos(π/4)) = 4/(2 + √2), Ξ = 0.5 · 4/(2 + √2) = 2 − √2,
    // τ_d = (−k2 e2 − Ξ)/K_N = (−1.5 − 2 + √2)/30 = (√2 − 3.5)/30, T_d = 30 tanh(τ_d/30)
    // (τ_M,3 = 20), e3 = −T_d, u = −k3 e3 − K_N e2 = T_d − 45, U = u_M tanh(u/u_M).
    let p = ControllerParams {
        f_bar: Vec3::zeros(),
        w1_0: 0.0,
        w2_0: 0.0,
        dr_0: 0.0,
        da_0: 0.0,
        ..ControllerParams::default()
    };
    let r = resting_reference();
    let m = Measurement {
        q: Vec3::repeat(0.5),
        qd: Vec3::zeros(),
        i: Vec3::zeros(),
    };
    let out = evaluate(&p, &AdaptiveState::initial(&p), &m, &r, 0.0).unwrap();
    let sqrt2 = 2f64.sqrt();
    let tau_d = (sqrt2 - 3.5) / 30.0;
    // A few roundings of O(1) values and one tanh: 1e-14 relative.
    let tol = 1e-14;
    for i in 0..3 {
        let t_d = p.tau_m[i] * (tau_d / p.tau_m[i]).tanh();
        let u = t_d - 45.0;
        assert_close("xi", out.xi[i], 0.5, 0.0, tol);
        assert_close("alpha", out.alpha[i], -1.5, 0.0, tol);
        assert_close("e2", out.e2[i], 1.5, 0.0, tol);
        assert_close("tau_d", out.tau_d[i], tau_d, 0.0, tol);
        assert_close("T_d", out.t_d[i], t_d, 0.0, tol);
        assert_close("e3", out.e3[i], -t_d, 0.0, tol);
        assert_close("u", out.u[i], u, 0.0, tol);
        assert_close(
            "U",
            out.u_sat[i],
            p.u_m[i] * (u / p.u_m[i]).tanh(),
            0.0,
            tol,
        );
    }
    // h1: Z1 = [0.5, 0.5, 0.5, 0, 0, 0, −1.5, −1.5, −1.5]; ‖Z − c𝟙‖² by hand
    // = 3(0.5 − c)² + 3c² + 3(1.5 + c)².
    for j in 0..N_NODES {
        let c = -3.0 + 6.0 * j as f64 / 9.0;
        let d2 = 3.0 * (0.5 - c).powi(2) + 3.0 * c * c + 3.0 * (1.5 + c).powi(2);
        // exp of an O(1) argument: 1e-14 relative.
        assert_close("h1", out.h1[j], (-d2 / 100.0).exp(), 0.0, tol);
    }
}

#[test]
fn every_formula_matches_literal_transcription() {
    // Random points of case 1 and case 2 inside the bounds, away from e1 = 0 (the literal (10)
    // divides by e1) and from |ξ| = 1 (the literal cos(πξ²/2) loses relative precision there):
    // |ξ| ∈ [1e-3, 0.99], random weights and bound estimates.
    //
    // Tolerance 1e-10 relative to the largest term of each formula: the literal (10) subtracts
    // two nearly equal terms (2 k k̇/(π e1)) sin cos and e1 k̇/k; the literal RBF sums squared
    // distances to each centre instead of splitting them; with |ξ| ≤ 0.99, cos(πξ²/2) ≥ 0.031
    // keeps the literal sec² within ~1e-14. Everything else is the same few roundings.
    let mut rng = seeded(20240601);
    for (case, p) in [
        ("case 1", ControllerParams::default()),
        ("case 2", common::case2_params()),
    ] {
        for _ in 0..2000 {
            let (t, r, m) = random_point(&mut rng, &p, 1e-3, 0.99);
            let a = random_adaptive(&mut rng, 20.0, 5.0);
            let out = evaluate(&p, &a, &m, &r, t).unwrap();
            let want = literal(&p, &a, &m, &r);
            check_against_literal(case, &p, &a, &m, &out, &want);
        }
    }
}

fn check_against_literal(
    case: &str,
    p: &ControllerParams,
    _a: &AdaptiveState,
    m: &Measurement,
    out: &ControllerOutput,
    want: &Literal,
) {
    let tol = 1e-10;
    for i in 0..3 {
        let e1 = out.e1[i];
        assert_close(case, out.xi[i], want.xi[i], 0.0, 1e-14);
        let alpha_scale = out.alpha[i].abs() + (p.k1[i] * e1).abs() + 1.0;
        assert_close("alpha", out.alpha[i], want.alpha[i], alpha_scale, tol);
        assert_close(
            "e2",
            out.e2[i],
            want.e2[i],
            alpha_scale + m.qd[i].abs(),
            tol,
        );
        // Ξ enters only τ_d; check it through the function evaluate uses, against the
        // literal e1 / cos²(πξ²/2) (same 1e-14 argument as above, scaled by Ξ itself).
        assert_close(
            "Xi",
            barrier_coupling(e1, out.xi[i]),
            want.coupling[i],
            0.0,
            1e-12,
        );
        let tau_scale = (want.coupling[i].abs() + p.k2[i] * want.e2[i].abs() + 300.0) / p.kn[i];
        assert_close("tau_d", out.tau_d[i], want.tau_d[i], tau_scale, tol);
        assert_close("T_d", out.t_d[i], want.t_d[i], p.tau_m[i], tol);
        assert_close("e3", out.e3[i], want.e3[i], p.tau_m[i] + m.i[i].abs(), tol);
        let u_scale = p.kn[i] * want.e2[i].abs() + p.k3[i] * want.e3[i].abs() + 300.0;
        assert_close("u", out.u[i], want.u[i], u_scale, tol);
        assert_close("U", out.u_sat[i], want.u_sat[i], p.u_m[i], tol);
    }
    for j in 0..N_NODES {
        assert_close("h1", out.h1[j], want.h1[j], 1e-300, tol);
        assert_close("h2", out.h2[j], want.h2[j], 1e-300, tol);
    }
}

#[test]
fn alpha_zero_free_form_equals_eq10_and_is_continuous_through_zero() {
    // At t = 0 of case 1: x_d = 0 (so e1 = q exactly), ẋ_d = [2, 0.5, 0.2], and the active
    // k̇_b is nonzero on joint 1 below (k̇_n = −1.8) and joint 2 above (k̇_m = −0.8), so the
    // barrier term of (10) is active.
    let p = ControllerParams::default();
    let r = builtin_reference(&p, 0.0);
    let a = AdaptiveState::initial(&p);
    let alpha_at = |e1: f64| {
        let m = Measurement {
            q: Vec3::repeat(e1),
            qd: Vec3::zeros(),
            i: Vec3::zeros(),
        };
        evaluate(&p, &a, &m, &r, 0.0).unwrap().alpha
    };
    // α(0) = ẋ_d exactly: every other term carries a factor e1 = 0.
    let at_zero = alpha_at(0.0);
    assert_eq!(at_zero, r.x_d_dot);

    for k in 1..=300 {
        for sign in [1.0, -1.0] {
            let e1 = sign * 10f64.powi(-k) * 0.15;
            let alpha = alpha_at(e1);
            for i in 0..3 {
                let (k_b, k_b_dot) = barrier_of(&r, e1, i);
                let xi = e1 / k_b;
                // Continuity: α(e1) − α(0) = −k1 e1 + e1 (k̇_b/k_b)(1 − sinc(πξ²)); by the
                // Maclaurin series 1 − sinc(s) = s²/6 − s⁴/120 + ..., so for |ξ| ≤ 0.75 the
                // difference is bounded by (k1 + |k̇_b/k_b| π²ξ⁴/6) |e1| (plus one rounding
                // of ẋ_d = 2).
                let bound =
                    (p.k1[i] + (k_b_dot / k_b).abs() * PI * PI * xi.powi(4) / 6.0) * e1.abs();
                assert!(
                    (alpha[i] - at_zero[i]).abs() <= bound * (1.0 + 1e-12) + 4e-16 * 2.0,
                    "alpha not continuous at e1 = {e1:e}, joint {i}"
                );
                if k <= 2 {
                    // Away from 0: the literal eq. (10); its middle and last terms nearly
                    // cancel, so compare relative to the largest term (1e-12).
                    let lit = alpha_eq10(r.x_d_dot[i], p.k1[i], e1, k_b, k_b_dot);
                    let scale = r.x_d_dot[i].abs() + (e1 * k_b_dot / k_b).abs();
                    assert_close("alpha eq (10)", alpha[i], lit, scale, 1e-12);
                }
                if k >= 3 {
                    // The barrier term e1 (k̇_b/k_b)(1 − sinc(πξ²)) ~ e1 ξ⁴ is below the
                    // rounding of ẋ_d − k1 e1 here: α is ẋ_d − k1 e1 to rounding (4 ulp of ẋ_d).
                    let barrier_term = alpha[i] - r.x_d_dot[i] + p.k1[i] * e1;
                    assert!(
                        barrier_term.abs() <= 4.0 * f64::EPSILON * r.x_d_dot[i].abs(),
                        "alpha barrier term not negligible at e1 = {e1:e}"
                    );
                }
            }
        }
    }
    // Slope through 0: the symmetric difference quotient of α at ±δ is −k1 (the barrier term
    // is O(e1⁵)). δ = 1e-6: rounding of ẋ_d is 4e-16 / 1e-6 = 4e-10 in the slope.
    let delta = 1e-6;
    let slope = (alpha_at(delta) - alpha_at(-delta)) / (2.0 * delta);
    for i in 0..3 {
        assert_close("d alpha/d e1 at 0", slope[i], -p.k1[i], 0.0, 1e-9);
    }
}

#[test]
fn sinc_series_joins_closed_form() {
    // Across the series/closed-form switch at s = 1 and over the whole range 0 < s < π, the
    // series and 1 − sin(s)/s agree to 1e-15 absolute where the closed form has no
    // cancellation (s ≥ 0.1: 1 − sinc ≥ 1.7e-3, so closed-form error ≤ 1e-16/1.7e-3 relative).
    for k in 0..=3000 {
        let s = 0.1 + (PI - 0.1) * k as f64 / 3000.0;
        let closed = 1.0 - s.sin() / s;
        assert_close("1 - sinc", one_minus_sinc(s), closed, 1e-3, 1e-13);
        assert_close("sinc", sinc(s), s.sin() / s, 1.0, 1e-15);
    }
    assert_eq!(one_minus_sinc(0.0), 0.0);
    assert_eq!(sinc(0.0), 1.0);
    // The paper's remark: sin(πe²/2k²) cos(πe²/2k²)/e ≈ πe/(2k²) for small e, i.e.
    // (1 − sinc(s)) ≈ s²/6: at s = 1e-4 the relative error of that first term is s²/20 = 5e-10.
    let s = 1e-4;
    assert_close(
        "series first term",
        one_minus_sinc(s),
        s * s / 6.0,
        0.0,
        1e-9,
    );
}

#[test]
fn rbf_centres_are_uniform() {
    // c_j = −3 + 6(j − 1)/(l − 1) (docs/model.md §2.6), hand values at the ends and the middle pair.
    let p = ControllerParams::default();
    assert_eq!(rbf_centre(&p, 0), -3.0);
    assert_close("c_10", rbf_centre(&p, 9), 3.0, 0.0, 1e-15);
    assert_close("c_5", rbf_centre(&p, 4), -1.0 / 3.0, 0.0, 1e-15);
    assert_close("c_6", rbf_centre(&p, 5), 1.0 / 3.0, 0.0, 1e-15);
}

#[test]
fn coupling_near_the_bound_hand_value() {
    // Hand-derived: at ξ = 1 − δ, cos(πξ²/2) = sin(π(1 − ξ²)/2) = sin(π(2δ − δ²)/2), so
    // Ξ = e1 / sin²(π(2δ − δ²)/2). The test evaluates that sine at an argument it forms from δ
    // (exact in f64 to 1 ulp); the library must agree to 1e-12 even at δ = 1e-12, where the
    // direct 1/cos²(πξ²/2) would be off by ~1e-4 relative (cos of a value near π/2).
    for delta in [1e-2, 1e-4, 1e-8, 1e-12] {
        let xi = 1.0 - delta;
        let e1 = 0.3 * xi;
        let sine = (PI * (2.0 * delta - delta * delta) / 2.0).sin();
        let want = e1 / (sine * sine);
        // ξ = 1 − δ itself is rounded (relative 1e-16 of ξ, i.e. 1e-16/δ of δ): allow 1e-16/δ.
        assert_close(
            "Xi near 1",
            barrier_coupling(e1, xi),
            want,
            0.0,
            1e-12 + 4e-16 / delta,
        );
    }
}

#[test]
fn rbf_basis_matches_direct_over_a_wide_range() {
    // The library walks the uniformly spaced nodes with a ratio recurrence; the test sums the
    // squared distance to each centre. For Z̄ from far below the first centre to far above
    // the last, and several widths, every h_j that is above 1e-290 (so not in the subnormal
    // range) agrees to 1e-12 relative: each recurrence step adds ~1 rounding and the exponent
    // of h_j (up to ~700) carries a relative rounding of ~1e-16, i.e. ~1e-13 in h_j.
    let mut rng = seeded(7);
    for width in [0.5, 2.0, 10.0, 100.0] {
        let p = ControllerParams {
            nn_width: width,
            ..ControllerParams::default()
        };
        for k in 0..2000 {
            let centre = -60.0 + 120.0 * k as f64 / 2000.0;
            let z: [f64; 15] =
                std::array::from_fn(|_| centre + rand::RngExt::random_range(&mut rng, -2.0..2.0));
            let got = controller_model::rbf_basis(&nalgebra::SVector::<f64, 15>::from(z), &p);
            let want = rbf_direct(&z, p.nn_center_min, p.nn_center_max, width);
            for j in 0..N_NODES {
                if want[j] > 1e-290 {
                    assert_close("h_j", got[j], want[j], 0.0, 1e-12);
                } else {
                    assert!(
                        got[j] <= 1e-280,
                        "h_{j} = {:e} for direct {:e}",
                        got[j],
                        want[j]
                    );
                }
            }
        }
    }
}
