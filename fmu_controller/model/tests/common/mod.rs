//! Shared test helpers: case set-ups and random states inside the bounds.
#![allow(dead_code)] // each test binary uses a different subset

use controller_model::{
    builtin_reference, AdaptiveState, ControllerParams, Measurement, Reference, Vec3, Weights,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Case 1 initial plant state (docs/model.md §3): q = [−1.8, 0.8, −0.6], q̇ = 0, I = 0.1.
pub fn case1_initial_measurement() -> Measurement {
    Measurement {
        q: Vec3::new(-1.8, 0.8, -0.6),
        qd: Vec3::zeros(),
        i: Vec3::repeat(0.1),
    }
}

/// Case 2 bounds (docs/model.md §3) on top of the defaults.
pub fn case2_params() -> ControllerParams {
    ControllerParams {
        a_u: Vec3::new(0.0, 0.1, 0.0),
        a_l: Vec3::new(0.1, 0.0, 0.1),
        a_o: Vec3::new(0.005, 0.01, 0.008),
        ..ControllerParams::default()
    }
}

/// (k_b, k̇_b) for joint i computed from the paper's definitions in the test itself:
/// k_b = k̄_o − x_d if e1 > 0, else x_d − k̲_o (docs/model.md §2.1, §2.2).
pub fn barrier_of(r: &Reference, e1: f64, i: usize) -> (f64, f64) {
    if e1 > 0.0 {
        (r.k_upper[i] - r.x_d[i], r.k_upper_dot[i] - r.x_d_dot[i])
    } else {
        (r.x_d[i] - r.k_lower[i], r.x_d_dot[i] - r.k_lower_dot[i])
    }
}

/// q with the barrier coordinate ξ_i = xi[i] (up to rounding of q = x_d + ξ k_b).
pub fn q_at_xi(r: &Reference, xi: &Vec3) -> Vec3 {
    Vec3::from_fn(|i, _| {
        let k_b = if xi[i] > 0.0 {
            r.k_upper[i] - r.x_d[i]
        } else {
            r.x_d[i] - r.k_lower[i]
        };
        r.x_d[i] + xi[i] * k_b
    })
}

/// A random adaptive state with weights in [−w, w] and bound estimates in [0, d].
pub fn random_adaptive(rng: &mut ChaCha8Rng, w: f64, d: f64) -> AdaptiveState {
    AdaptiveState {
        w1: Weights::from_fn(|_, _| rng.random_range(-w..w)),
        w2: Weights::from_fn(|_, _| rng.random_range(-w..w)),
        dr: Vec3::from_fn(|_, _| rng.random_range(0.0..d)),
        da: Vec3::from_fn(|_, _| rng.random_range(0.0..d)),
    }
}

/// A random point of the closed loop inside the bounds: t ∈ [0, 5], |ξ_i| ∈ [xi_min, xi_max]
/// with random sign, q̇, I ∈ [−5, 5].
pub fn random_point(
    rng: &mut ChaCha8Rng,
    p: &ControllerParams,
    xi_min: f64,
    xi_max: f64,
) -> (f64, Reference, Measurement) {
    let t = rng.random_range(0.0..5.0);
    let r = builtin_reference(p, t);
    let xi = Vec3::from_fn(|_, _| {
        let magnitude = rng.random_range(xi_min..xi_max);
        if rng.random_bool(0.5) {
            magnitude
        } else {
            -magnitude
        }
    });
    let m = Measurement {
        q: q_at_xi(&r, &xi),
        qd: Vec3::from_fn(|_, _| rng.random_range(-5.0..5.0)),
        i: Vec3::from_fn(|_, _| rng.random_range(-5.0..5.0)),
    };
    (t, r, m)
}

pub fn seeded(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}
