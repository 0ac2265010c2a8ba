//! The tangent barrier: active barrier distance k_b, barrier coordinate ξ (6), the BLF (5), and
//! the trigonometric factors of (10), (11), (16) evaluated without loss near |ξ| → 1.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::reference::Reference;
use crate::{Vec3, N_JOINTS};

/// Barrier distances and rates (docs/model.md §2.1): k_m = k̄_o − x_d, k_n = x_d − k̲_o.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarrierDistances {
    /// k_m, distance from x_d up to the upper bound.
    pub upper: Vec3,
    /// k_n, distance from x_d down to the lower bound (positive: docs/model.md §2.1's sign choice).
    pub lower: Vec3,
    /// k̇_m.
    pub upper_rate: Vec3,
    /// k̇_n.
    pub lower_rate: Vec3,
}

impl BarrierDistances {
    /// The barrier distances of docs/model.md §2.1: k_m = k̄_o − x_d, k_n = x_d − k̲_o (both
    /// positive when the reference lies inside its bounds) and their rates.
    pub fn of(r: &Reference) -> BarrierDistances {
        BarrierDistances {
            upper: r.k_upper - r.x_d,
            lower: r.x_d - r.k_lower,
            upper_rate: r.k_upper_dot - r.x_d_dot,
            lower_rate: r.x_d_dot - r.k_lower_dot,
        }
    }
}

/// (k_b, k̇_b) of eqs. (5)–(6): k_b = k_m if e1 > 0, else k_n (μ(0) = 0: e1 = 0 uses k_n).
#[inline]
pub fn active_barrier(e1: f64, k_m: f64, k_m_dot: f64, k_n: f64, k_n_dot: f64) -> (f64, f64) {
    if e1 > 0.0 {
        (k_m, k_m_dot)
    } else {
        (k_n, k_n_dot)
    }
}

/// ξ_i = e1,i / k_b,i, eq. (6) (negative when e1 < 0).
#[inline]
pub fn barrier_coordinate(e1: f64, k_b: f64) -> f64 {
    e1 / k_b
}

/// Maclaurin coefficients of 1 − sinc(s) = Σ_{k≥1} (−1)^{k+1} s^{2k} / (2k+1)!, k = 1..9.
const ONE_MINUS_SINC_SERIES: [f64; 9] = [
    1.0 / 6.0,
    -1.0 / 120.0,
    1.0 / 5040.0,
    -1.0 / 362_880.0,
    1.0 / 39_916_800.0,
    -1.0 / 6_227_020_800.0,
    1.0 / 1_307_674_368_000.0,
    -1.0 / 355_687_428_096_000.0,
    1.0 / 121_645_100_408_832_000.0,
];

/// Below this |s| the series is used. At |s| = 1 the first omitted term, s^20/21!, is 2e-20,
/// far below the f64 resolution of 1 − sinc(1) ≈ 0.159; above it 1 − sin(s)/s loses at most a
/// factor 1/0.159 ≈ 6 to cancellation (relative error ≤ 1e-15).
const SERIES_LIMIT: f64 = 1.0;

/// 1 − sinc(s) = 1 − sin(s)/s from the Maclaurin series for |s| < 1 (no 0/0 and no
/// cancellation at small s), from the closed form above.
#[inline]
pub fn one_minus_sinc(s: f64) -> f64 {
    if s.abs() < SERIES_LIMIT {
        let x = s * s;
        let mut acc = 0.0;
        for c in ONE_MINUS_SINC_SERIES.iter().rev() {
            acc = acc * x + c;
        }
        acc * x
    } else {
        1.0 - s.sin() / s
    }
}

/// sinc(s) = sin(s)/s with sinc(0) = 1 (Maclaurin series for |s| < 1).
#[inline]
pub fn sinc(s: f64) -> f64 {
    if s.abs() < SERIES_LIMIT {
        1.0 - one_minus_sinc(s)
    } else {
        s.sin() / s
    }
}

/// The trigonometric factors of one joint at ξ with |ξ| < 1, computed from the gap
/// g = 1 − ξ² = (1 − |ξ|)(1 + |ξ|): cos(πξ²/2) = sin(πg/2), sin(πξ²/2) = cos(πg/2). Near
/// |ξ| → 1, cos(πξ²/2) is a small difference that the direct form would compute with an
/// absolute error of ~1e-16 (relative error 100 % at g ~ 1e-16); from g it keeps full relative
/// precision, so sec² stays accurate until the last representable ξ below 1.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BarrierTrig {
    /// sin(πξ²/2).
    pub sin_half: f64,
    /// cos(πξ²/2) > 0.
    pub cos_half: f64,
}

impl BarrierTrig {
    /// Requires |ξ| < 1 (checked by the caller).
    #[inline]
    pub fn new(xi: f64) -> Self {
        let magnitude = xi.abs();
        let gap = (1.0 - magnitude) * (1.0 + magnitude);
        let (sin_gap, cos_gap) = (FRAC_PI_2 * gap).sin_cos();
        BarrierTrig {
            sin_half: cos_gap,
            cos_half: sin_gap,
        }
    }

    /// sec²(πξ²/2), eqs. (11), (16).
    #[inline]
    pub fn sec_squared(&self) -> f64 {
        1.0 / (self.cos_half * self.cos_half)
    }

    /// tan(πξ²/2), eq. (5).
    #[inline]
    pub fn tan_half(&self) -> f64 {
        self.sin_half / self.cos_half
    }

    /// 1 − sinc(πξ²), the factor of the 0/0-free α (docs/model.md §2.3); sin(πξ²) = 2 sin cos of
    /// the half angle, so no further trigonometric call is needed off the series branch.
    #[inline]
    pub fn one_minus_sinc_of_pi_xi_squared(&self, xi: f64) -> f64 {
        let s = PI * xi * xi;
        if s < SERIES_LIMIT {
            one_minus_sinc(s)
        } else {
            1.0 - 2.0 * self.sin_half * self.cos_half / s
        }
    }
}

/// Ξ_i = e1,i sec²(πξ_i²/2), eq. (16), for |ξ| < 1 (NaN otherwise: the caller checks first).
#[inline]
pub fn barrier_coupling(e1: f64, xi: f64) -> f64 {
    if is_strictly_inside(xi) {
        e1 * BarrierTrig::new(xi).sec_squared()
    } else {
        f64::NAN
    }
}

/// |ξ| < 1 (Lemma 4); false for NaN.
#[inline]
pub(crate) fn is_strictly_inside(xi: f64) -> bool {
    xi.abs() < 1.0
}

/// x > 0 and finite; false for NaN.
#[inline]
pub(crate) fn is_positive(x: f64) -> bool {
    x > 0.0 && x.is_finite()
}

/// V1 = Σ_i (k_b,i²/π) tan(πξ_i²/2), eqs. (5), (7), for joint positions `q` and reference `r`.
/// `None` when a joint is on or outside its bounds (|ξ| ≥ 1, where V1 is infinite) or the bounds
/// do not enclose the reference.
pub fn barrier_lyapunov(q: &Vec3, r: &Reference) -> Option<f64> {
    let d = BarrierDistances::of(r);
    let mut v1 = 0.0;
    for i in 0..N_JOINTS {
        if !(is_positive(d.upper[i]) && is_positive(d.lower[i])) {
            return None;
        }
        let e1 = q[i] - r.x_d[i];
        let (k_b, _) = active_barrier(e1, d.upper[i], 0.0, d.lower[i], 0.0);
        let xi = barrier_coordinate(e1, k_b);
        if !is_strictly_inside(xi) {
            return None;
        }
        v1 += k_b * k_b / PI * BarrierTrig::new(xi).tan_half();
    }
    Some(v1)
}
