//! The Dormand–Prince core on problems with known solutions: order of convergence of the 5th-
//! and embedded 4th-order solutions, and the adaptive driver's accuracy and landing on t_end.

use nalgebra::{SVector, Vector1, Vector2};
use plant_model::integrator::{dormand_prince_step, integrate, IntegrationFailure};
use plant_model::IntegratorSettings;

/// Integrates with `n` fixed sub-steps from 0 to `t_end`; returns (5th-order, embedded 4th-order)
/// end values, each propagated by itself.
fn fixed_steps<const N: usize>(
    mut rhs: impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    y0: SVector<f64, N>,
    t_end: f64,
    n: usize,
) -> (SVector<f64, N>, SVector<f64, N>) {
    let dt = t_end / n as f64;
    let (mut y5, mut y4) = (y0, y0);
    for k in 0..n {
        let t = k as f64 * dt;
        let f5 = rhs(t, &y5);
        y5 = dormand_prince_step(&mut rhs, t, dt, &y5, &f5).y_new;
        let f4 = rhs(t, &y4);
        let s4 = dormand_prince_step(&mut rhs, t, dt, &y4, &f4);
        y4 = s4.y_new - s4.error_estimate;
    }
    (y5, y4)
}

/// Observed orders log2(e(dt) / e(dt/2)) over a sequence of halvings.
fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

fn assert_orders(name: &str, errors: &[f64], expected: f64) {
    let orders = observed_orders(errors);
    // The step counts keep every error in the asymptotic range and far above rounding
    // (≥ 1e-13). There the observed order of a p-th order method approaches p (here from above:
    // the leading error terms of the next orders add up at the coarser steps). So: the finest
    // halving within ±0.2 of p, and no halving below p − 0.3 (a lower order would show as an
    // observed order near p − 1 at every halving).
    eprintln!("{name}: observed orders {orders:?}");
    let finest = orders[orders.len() - 1];
    assert!(
        (finest - expected).abs() <= 0.2 && orders.iter().all(|o| *o >= expected - 0.3),
        "{name}: observed orders {orders:?} (errors {errors:?}), expected {expected}"
    );
}

/// y' = λ y, y(0) = 1, λ = −2, on [0, 2]: y = e^(λt).
#[test]
fn order_on_linear_decay() {
    let lambda = -2.0;
    let rhs = |_t: f64, y: &Vector1<f64>| y * lambda;
    let exact = (lambda * 2.0_f64).exp();
    let (mut e5, mut e4) = (Vec::new(), Vec::new());
    for n in [16, 32, 64, 128] {
        let (y5, y4) = fixed_steps(rhs, Vector1::new(1.0), 2.0, n);
        e5.push((y5[0] - exact).abs());
        e4.push((y4[0] - exact).abs());
    }
    assert_orders("linear decay, 5th order", &e5, 5.0);
    assert_orders("linear decay, embedded 4th order", &e4, 4.0);
}

/// Harmonic oscillator y'' = −ω² y (ω = 3) as a system, on [0, 2]: y = cos ωt.
#[test]
fn order_on_harmonic_oscillator() {
    let omega = 3.0;
    let rhs = |_t: f64, y: &Vector2<f64>| Vector2::new(y[1], -omega * omega * y[0]);
    let exact = Vector2::new((omega * 2.0).cos(), -omega * (omega * 2.0).sin());
    let (mut e5, mut e4) = (Vec::new(), Vec::new());
    for n in [48, 96, 192, 384] {
        let (y5, y4) = fixed_steps(rhs, Vector2::new(1.0, 0.0), 2.0, n);
        e5.push((y5 - exact).amax());
        e4.push((y4 - exact).amax());
    }
    assert_orders("oscillator, 5th order", &e5, 5.0);
    assert_orders("oscillator, embedded 4th order", &e4, 4.0);
}

/// y' = cos(t) y, y(0) = 1: y = e^(sin t). Non-autonomous, so the stage times c_i matter (a wrong
/// c_i drops the order); the plant's d_r, d_a depend on t the same way.
#[test]
fn order_on_time_dependent_problem() {
    let rhs = |t: f64, y: &Vector1<f64>| y * t.cos();
    let t_end: f64 = 3.0;
    let exact = t_end.sin().exp();
    let mut e5 = Vec::new();
    for n in [12, 24, 48, 96] {
        let (y5, _) = fixed_steps(rhs, Vector1::new(1.0), t_end, n);
        e5.push((y5[0] - exact).abs());
    }
    assert_orders("time-dependent, 5th order", &e5, 5.0);
}

/// The adaptive driver: global error on the oscillator over 10 periods shrinks with the
/// tolerance, stays within a small multiple of it, and the last accepted point is exactly t_end.
#[test]
fn adaptive_error_follows_tolerance_and_lands_on_t_end() {
    let omega = 2.0 * std::f64::consts::PI;
    let rhs = |_t: f64, y: &Vector2<f64>| Vector2::new(y[1], -omega * omega * y[0]);
    let t_end = 10.0 + 1.0 / 7.0; // not a multiple of any sub-step the driver would choose
    let exact = Vector2::new((omega * t_end).cos(), -omega * (omega * t_end).sin());
    let mut previous_error = f64::INFINITY;
    for rtol in [1e-6, 1e-8, 1e-10] {
        let settings = IntegratorSettings {
            rtol,
            atol: rtol,
            max_substep: 0.1,
        };
        let mut last_time = f64::NAN;
        let result = integrate(
            rhs,
            |t: f64, _y: &Vector2<f64>| -> Result<(), ()> {
                last_time = t;
                Ok(())
            },
            0.0,
            t_end,
            &Vector2::new(1.0, 0.0),
            &settings,
        );
        let Ok((y, stats)) = result else {
            panic!("integration failed at rtol {rtol}: {result:?}");
        };
        assert_eq!(
            last_time.to_bits(),
            t_end.to_bits(),
            "must land exactly on t_end"
        );
        let error = (y - exact).amax() / omega; // velocity scaled to position units
                                                // Local error ≤ tol per sub-step, ~100–1000 sub-steps, 5th-order propagation (local
                                                // extrapolation): the global error stays below 100·tol on this well-conditioned problem.
        assert!(
            error <= 100.0 * rtol,
            "rtol {rtol}: global error {error} ({stats:?})"
        );
        assert!(error < previous_error, "error must shrink with rtol");
        previous_error = error;
    }
}

/// A refusal by the acceptance check stops the integration and is passed through.
#[test]
fn acceptance_check_stops_the_integration() {
    let rhs = |_t: f64, _y: &Vector1<f64>| Vector1::new(1.0); // y = t
    let settings = IntegratorSettings {
        rtol: 1e-10,
        atol: 1e-10,
        max_substep: 0.01,
    };
    let result = integrate(
        rhs,
        |t: f64, y: &Vector1<f64>| if y[0] >= 0.5 { Err(t) } else { Ok(()) },
        0.0,
        1.0,
        &Vector1::new(0.0),
        &settings,
    );
    match result {
        // Sub-steps of at most 0.01: refused at the first end point with y ≥ 0.5.
        Err(IntegrationFailure::Refused(t)) => assert!((0.5..0.51 + 1e-12).contains(&t), "{t}"),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

/// A right-hand side that overflows makes the driver fail with `non_finite`, not loop or panic.
#[test]
fn blow_up_is_reported_not_looped() {
    let rhs = |_t: f64, y: &Vector1<f64>| Vector1::new(y[0] * y[0]); // y = 1/(1 − t)
    let settings = IntegratorSettings {
        rtol: 1e-10,
        atol: 1e-10,
        max_substep: 0.01,
    };
    let result = integrate(
        rhs,
        |_t: f64, _y: &Vector1<f64>| -> Result<(), ()> { Ok(()) },
        0.0,
        2.0,
        &Vector1::new(1.0),
        &settings,
    );
    match result {
        Err(IntegrationFailure::StepSizeUnderflow { time, .. }) => {
            // The pole is at t = 1; the driver cannot pass it.
            assert!(time > 0.9 && time < 1.0, "stopped at {time}");
        }
        other => panic!("expected a step-size underflow, got {other:?}"),
    }
}
