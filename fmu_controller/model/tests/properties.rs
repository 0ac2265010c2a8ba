//! Properties for arbitrary inputs: saturation bounds, finiteness, behaviour near and at the
//! constraint |ξ| = 1, and the violation report.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure should stop the test

mod common;

use common::{case1_initial_measurement, case2_params, q_at_xi};
use controller_model::{
    builtin_reference, evaluate, AdaptiveState, ConstraintViolation, ControllerOutput,
    ControllerParams, Measurement, Reference, Vec3, ViolationKind, ViolationPhase, Weights,
};
use proptest::prelude::*;

fn all_finite(out: &ControllerOutput) -> bool {
    let vectors = [
        out.u_sat,
        out.u,
        out.tau_d,
        out.t_d,
        out.e1,
        out.e2,
        out.e3,
        out.xi,
        out.alpha,
        out.x_d,
        out.k_upper,
        out.k_lower,
    ];
    vectors.iter().all(|v| v.iter().all(|x| x.is_finite()))
        && out
            .h1
            .iter()
            .all(|x| x.is_finite() && (0.0..=1.0).contains(x))
        && out
            .h2
            .iter()
            .all(|x| x.is_finite() && (0.0..=1.0).contains(x))
}

/// The saturations hold exactly: tanh ∈ [−1, 1] in f64 (it rounds to ±1 for large
/// arguments, never beyond), and b · tanh(·) with |tanh| ≤ 1 cannot exceed b.
fn within_saturation(p: &ControllerParams, out: &ControllerOutput) -> bool {
    (0..3).all(|i| out.u_sat[i].abs() <= p.u_m[i] && out.t_d[i].abs() <= p.tau_m[i])
}

fn vec3(range: std::ops::Range<f64>) -> impl Strategy<Value = Vec3> {
    [range.clone(), range.clone(), range].prop_map(|[a, b, c]| Vec3::new(a, b, c))
}

/// A magnitude spread over many decades, either sign: ±10^k, k ∈ [−5, 300].
fn huge() -> impl Strategy<Value = f64> {
    (-5.0f64..300.0, any::<bool>())
        .prop_map(|(k, neg)| if neg { -(10f64.powf(k)) } else { 10f64.powf(k) })
}

fn adaptive_strategy(w: f64, d: f64) -> impl Strategy<Value = AdaptiveState> {
    (
        proptest::collection::vec(-w..w, 60),
        vec3(0.0..d),
        vec3(0.0..d),
    )
        .prop_map(|(weights, dr, da)| AdaptiveState {
            w1: Weights::from_fn(|j, i| weights[3 * j + i]),
            w2: Weights::from_fn(|j, i| weights[30 + 3 * j + i]),
            dr,
            da,
        })
}

fn params_strategy() -> impl Strategy<Value = ControllerParams> {
    any::<bool>().prop_map(|case1| {
        if case1 {
            ControllerParams::default()
        } else {
            case2_params()
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Inside the bounds, with moderate velocities, currents and adaptive states: the
    /// evaluation succeeds, |U| ≤ u_M, |T_d| ≤ τ_M, and every output is finite.
    #[test]
    fn inside_bounds_outputs_are_finite_and_saturated(
        p in params_strategy(),
        t in 0.0f64..25.0,
        xi in vec3(-0.999_999..0.999_999),
        qd in vec3(-1e3..1e3),
        current in vec3(-1e3..1e3),
        a in adaptive_strategy(1e3, 1e3),
    ) {
        let r = builtin_reference(&p, t);
        let m = Measurement { q: q_at_xi(&r, &xi), qd, i: current };
        let out = evaluate(&p, &a, &m, &r, t).unwrap();
        prop_assert!(all_finite(&out));
        prop_assert!(within_saturation(&p, &out));
    }

    /// Huge but finite velocities, currents and adaptive states (up to 1e300) with q inside the
    /// bounds: still finite and saturated (tanh saturates; the RBF of a huge Z is 0, not NaN).
    #[test]
    fn huge_inputs_stay_finite(
        p in params_strategy(),
        t in 0.0f64..25.0,
        xi in vec3(-0.999_999..0.999_999),
        qd in [huge(), huge(), huge()],
        current in [huge(), huge(), huge()],
        w in huge(),
    ) {
        let r = builtin_reference(&p, t);
        let m = Measurement {
            q: q_at_xi(&r, &xi),
            qd: Vec3::from(qd),
            i: Vec3::from(current),
        };
        let a = AdaptiveState {
            w1: Weights::repeat(w),
            w2: Weights::repeat(-w),
            dr: Vec3::repeat(w.abs()),
            da: Vec3::repeat(w.abs()),
        };
        let out = evaluate(&p, &a, &m, &r, t).unwrap();
        prop_assert!(all_finite(&out));
        prop_assert!(within_saturation(&p, &out));
    }

    /// Any finite input at all (q anywhere, up to ±1e300): either an all-finite output or an
    /// error, never a panic or a NaN; the error is OutsideBounds exactly when |ξ| ≥ 1.
    #[test]
    fn arbitrary_inputs_never_leak_non_finite(
        q in [huge(), huge(), huge()],
        qd in [huge(), huge(), huge()],
        current in [huge(), huge(), huge()],
        t in -10.0f64..1e3,
    ) {
        let p = ControllerParams::default();
        let r = builtin_reference(&p, t);
        let m = Measurement { q: Vec3::from(q), qd: Vec3::from(qd), i: Vec3::from(current) };
        let outside = (0..3).any(|i| {
            let e1 = m.q[i] - r.x_d[i];
            let k_b = if e1 > 0.0 { r.k_upper[i] - r.x_d[i] } else { r.x_d[i] - r.k_lower[i] };
            (e1 / k_b).abs() >= 1.0
        });
        match evaluate(&p, &AdaptiveState::initial(&p), &m, &r, t) {
            Ok(out) => {
                prop_assert!(!outside);
                prop_assert!(all_finite(&out));
                prop_assert!(within_saturation(&p, &out));
            }
            Err(v) => {
                prop_assert!(outside);
                prop_assert_eq!(v.kind, ViolationKind::OutsideBounds);
                prop_assert!(v.xi.abs() >= 1.0 || v.xi.is_nan());
            }
        }
    }
}

#[test]
fn near_the_bound_the_controller_grows_but_stays_finite() {
    // ξ = ±(1 − 10^−k), k = 1..15, then the largest f64 below 1: Ξ = e1 sec²(πξ²/2) grows like
    // 1/(π(1 − |ξ|))², so |τ_d| must grow monotonically and stay finite, while T_d and U stay
    // within their saturation bounds.
    let p = ControllerParams::default();
    let t = 0.3;
    let r = builtin_reference(&p, t);
    let a = AdaptiveState::initial(&p);
    let last_below_one = 1.0 - f64::EPSILON / 2.0;
    for joint in 0..3 {
        for sign in [1.0, -1.0] {
            let mut previous = 0.0;
            let gaps = (1..=15)
                .map(|k| 10f64.powi(-k))
                .chain([1.0 - last_below_one]);
            for gap in gaps {
                let mut xi = Vec3::repeat(0.1);
                xi[joint] = sign * (1.0 - gap);
                let m = Measurement {
                    q: q_at_xi(&r, &xi),
                    qd: Vec3::zeros(),
                    i: Vec3::zeros(),
                };
                let Ok(out) = evaluate(&p, &a, &m, &r, t) else {
                    // q = x_d + ξ k_b can round onto the bound for the very last gaps only.
                    assert!(
                        gap < 1e-15,
                        "joint {joint} ξ = 1 - {gap:e} reported outside"
                    );
                    continue;
                };
                assert!(all_finite(&out) && within_saturation(&p, &out));
                let growth = out.tau_d[joint].abs();
                assert!(growth > previous, "|tau_d| did not grow at gap {gap:e}");
                previous = growth;
                if gap <= 1e-12 {
                    // Ξ ≈ e1/(2π gap)² ≥ 0.2/(2π·1e-12)² ≈ 5e21, divided by K_N = 30.
                    assert!(growth > 1e20, "|tau_d| = {growth:e} at gap {gap:e}");
                    assert!(
                        (out.t_d[joint].abs() - p.tau_m[joint]).abs() <= 1e-12 * p.tau_m[joint]
                    );
                }
            }
        }
    }
}

fn case1_at_zero(q: Vec3) -> Result<ControllerOutput, ConstraintViolation> {
    let p = ControllerParams::default();
    let r = builtin_reference(&p, 0.0);
    let m = Measurement {
        q,
        ..case1_initial_measurement()
    };
    evaluate(&p, &AdaptiveState::initial(&p), &m, &r, 0.0)
}

#[test]
fn on_or_beyond_the_bound_is_a_violation() {
    // At t = 0 of case 1 the bounds are k_upper = (0.2, 1.0, 0.2), k_lower = (−2.0, −0.2, −0.8)
    // and x_d = 0, so q = k_upper gives ξ = 1 exactly.
    let on_upper = case1_at_zero(Vec3::new(-1.8, 1.0, -0.6)).unwrap_err();
    assert_eq!(on_upper.kind, ViolationKind::OutsideBounds);
    assert_eq!(on_upper.joint, 2);
    assert_eq!(on_upper.xi, 1.0);
    assert_eq!(
        (on_upper.q, on_upper.lower, on_upper.upper),
        (1.0, -0.2, 1.0)
    );

    let below = case1_at_zero(Vec3::new(-1.8, 0.8, -0.9)).unwrap_err();
    assert_eq!(below.joint, 3);
    assert!((below.xi - (-0.9 / 0.8)).abs() < 1e-15);

    // The first violating joint is reported.
    let both = case1_at_zero(Vec3::new(-2.5, 0.8, 5.0)).unwrap_err();
    assert_eq!(both.joint, 1);

    // Initial-infeasibility message: joint, q, bounds, what to change.
    let msg = below.initial_infeasibility_message();
    for needle in [
        "joint 3",
        "q[3] = -0.9 m",
        "k_lower = -0.8 m",
        "a_l[3]",
        "q0[3]",
        "eq. (33)",
    ] {
        assert!(msg.contains(needle), "{needle:?} missing from: {msg}");
    }
    let msg = on_upper.message(ViolationPhase::Initial);
    assert!(msg.contains("a_u[2]"), "{msg}");
    // Run-time message: joint, time, q, bounds, and that the step is probably too large.
    let msg = on_upper.run_time_message();
    for needle in [
        "joint 2",
        "t = 0 s",
        "q[2] = 1 rad",
        "k_upper = 1 rad",
        "communication step",
        "2e-4",
        "docs/model.md §4",
    ] {
        assert!(msg.contains(needle), "{needle:?} missing from: {msg}");
    }
    assert_eq!(on_upper.message(ViolationPhase::DuringRun), msg);
    let shown = on_upper.to_string();
    assert!(
        shown.contains("joint 2") && shown.contains("communication step"),
        "{shown}"
    );
}

#[test]
fn degenerate_and_overflowing_cases_are_reported_not_propagated() {
    let p = ControllerParams::default();
    let a = AdaptiveState::initial(&p);
    let m = Measurement {
        q: Vec3::zeros(),
        qd: Vec3::zeros(),
        i: Vec3::zeros(),
    };
    // An external reference whose upper bound is below x_d on joint 2.
    let r = Reference {
        x_d: Vec3::zeros(),
        x_d_dot: Vec3::zeros(),
        k_upper: Vec3::new(1.0, -0.1, 1.0),
        k_lower: Vec3::repeat(-1.0),
        k_upper_dot: Vec3::zeros(),
        k_lower_dot: Vec3::zeros(),
    };
    let v = evaluate(&p, &a, &m, &r, 2.0).unwrap_err();
    assert_eq!((v.kind, v.joint), (ViolationKind::DegenerateBounds, 2));
    assert!(v
        .run_time_message()
        .contains("do not enclose the reference"));

    // A valid but extreme K_N = 1e-300 (> 0) makes τ_d = (…)/K_N overflow: reported as
    // NonFinite, never returned as inf.
    let p_tiny_kn = ControllerParams {
        kn: Vec3::repeat(1e-300),
        ..p
    };
    let r = builtin_reference(&p_tiny_kn, 0.0);
    let m = Measurement {
        qd: Vec3::repeat(1e10),
        ..case1_initial_measurement()
    };
    let v = evaluate(&p_tiny_kn, &a, &m, &r, 0.0).unwrap_err();
    assert_eq!(v.kind, ViolationKind::NonFinite { quantity: "tau_d" });
    assert!(v.to_string().contains("tau_d[1]"), "{v}");

    // A negative decay and a far negative time overflow e^(−decay t) without the clamp: the
    // reference stays finite.
    let p_growing = ControllerParams {
        traj_decay: Vec3::repeat(-10.0),
        ..p
    };
    let r = builtin_reference(&p_growing, 1e3);
    assert!(r.x_d.iter().chain(r.x_d_dot.iter()).all(|x| x.is_finite()));
    let r = builtin_reference(&p, -1e6);
    assert!(r
        .k_upper
        .iter()
        .chain(r.k_lower_dot.iter())
        .all(|x| x.is_finite()));
}
