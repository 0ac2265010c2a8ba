//! The built-in reference and bounds of eq. (33) (docs/model.md §2.1, docs/interface.md).
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure should stop the test

use controller_model::{
    builtin_reference, reference_in_use, BarrierDistances, ControllerParams, Reference, Vec3,
};

fn assert_vec_close(what: &str, got: &Vec3, want: &Vec3, tol: f64) {
    for i in 0..3 {
        assert!(
            (got[i] - want[i]).abs() <= tol * want[i].abs().max(1.0),
            "{what}[{}]: got {:e}, want {:e}",
            i + 1,
            got[i],
            want[i]
        );
    }
}

#[test]
fn case1_at_zero_is_interface_start_values() {
    // docs/interface.md lists the ref_* start values as the built-in case-1 reference at t = 0:
    // x_d = 0, ẋ_d = amp·freq = [2, 0.5, 0.2], k̄_o = a_u + a_o = [0.2, 1.0, 0.2],
    // k̲_o = −a_l − a_o = [−2.0, −0.2, −0.8], k̄̇_o = −a_u + ẋ_d = [2, −0.3, 0.2],
    // k̲̇_o = a_l + ẋ_d = [3.8, 0.5, 0.8]. Sums of two decimals: 1e-15.
    let r = builtin_reference(&ControllerParams::default(), 0.0);
    assert_eq!(r.x_d, Vec3::zeros());
    assert_vec_close("x_d_dot", &r.x_d_dot, &Vec3::new(2.0, 0.5, 0.2), 1e-15);
    assert_vec_close("k_upper", &r.k_upper, &Vec3::new(0.2, 1.0, 0.2), 1e-15);
    assert_vec_close("k_lower", &r.k_lower, &Vec3::new(-2.0, -0.2, -0.8), 1e-15);
    assert_vec_close(
        "k_upper_dot",
        &r.k_upper_dot,
        &Vec3::new(2.0, -0.3, 0.2),
        1e-15,
    );
    assert_vec_close(
        "k_lower_dot",
        &r.k_lower_dot,
        &Vec3::new(3.8, 0.5, 0.8),
        1e-15,
    );
    // Barrier distances: k_m = a_u e^(−t) + a_o, k_n = a_l e^(−t) + a_o, rates −a_u, −a_l.
    let d = BarrierDistances::of(&r);
    assert_vec_close("k_m", &d.upper, &Vec3::new(0.2, 1.0, 0.2), 1e-15);
    assert_vec_close("k_n", &d.lower, &Vec3::new(2.0, 0.2, 0.8), 1e-15);
    assert_vec_close("k_m_dot", &d.upper_rate, &Vec3::new(0.0, -0.8, 0.0), 1e-15);
    assert_vec_close("k_n_dot", &d.lower_rate, &Vec3::new(-1.8, 0.0, -0.6), 1e-15);
}

#[test]
fn matches_eq33_literally_and_derivatives_are_exact() {
    // docs/model.md §2.1's x_d = [sin(2t) e^(−0.2t), 0.5 sin t, 0.2 sin t] with the case-1 bounds,
    // at several t; derivatives against a fourth-order central difference (δ = 1e-3:
    // truncation ~δ⁴/30 · |x⁽⁵⁾| ≤ 1e-12 · 32, rounding 1e-16/δ): 1e-9.
    let p = ControllerParams::default();
    let e = |t: f64| (-t).exp();
    for k in 0..50 {
        let t = 0.2 * k as f64;
        let r = builtin_reference(&p, t);
        let x_d = Vec3::new(
            (2.0 * t).sin() * (-0.2 * t).exp(),
            0.5 * t.sin(),
            0.2 * t.sin(),
        );
        assert_vec_close("x_d", &r.x_d, &x_d, 1e-15);
        let upper = p.a_u * e(t) + x_d + p.a_o;
        let lower = -p.a_l * e(t) + x_d - p.a_o;
        assert_vec_close("k_upper", &r.k_upper, &upper, 1e-15);
        assert_vec_close("k_lower", &r.k_lower, &lower, 1e-15);
        let delta = 1e-3;
        let fd = |f: &dyn Fn(&Reference) -> Vec3| {
            let at = |s: f64| f(&builtin_reference(&p, t + s * delta));
            (-at(2.0) + at(1.0) * 8.0 - at(-1.0) * 8.0 + at(-2.0)) / (12.0 * delta)
        };
        assert_vec_close("x_d_dot", &r.x_d_dot, &fd(&|r| r.x_d), 1e-9);
        assert_vec_close("k_upper_dot", &r.k_upper_dot, &fd(&|r| r.k_upper), 1e-9);
        assert_vec_close("k_lower_dot", &r.k_lower_dot, &fd(&|r| r.k_lower), 1e-9);
    }
}

#[test]
fn external_reference_is_used_when_selected() {
    let external = Reference {
        x_d: Vec3::repeat(0.3),
        x_d_dot: Vec3::repeat(-1.0),
        k_upper: Vec3::repeat(0.5),
        k_lower: Vec3::repeat(0.0),
        k_upper_dot: Vec3::zeros(),
        k_lower_dot: Vec3::repeat(0.1),
    };
    let builtin = ControllerParams::default();
    let selected = ControllerParams {
        external_reference: true,
        ..builtin
    };
    assert_eq!(reference_in_use(&selected, 1.0, &external), external);
    assert_eq!(
        reference_in_use(&builtin, 1.0, &external),
        builtin_reference(&builtin, 1.0)
    );
    // Distances from the given bounds (docs/model.md §2.1): k_m = 0.5 − 0.3, k_n = 0.3 − 0,
    // k̇_m = 0 − (−1), k̇_n = −1 − 0.1.
    let d = BarrierDistances::of(&external);
    assert_vec_close("k_m", &d.upper, &Vec3::repeat(0.2), 1e-15);
    assert_vec_close("k_n", &d.lower, &Vec3::repeat(0.3), 1e-15);
    assert_vec_close("k_m_dot", &d.upper_rate, &Vec3::repeat(1.0), 1e-15);
    assert_vec_close("k_n_dot", &d.lower_rate, &Vec3::repeat(-1.1), 1e-15);
}
