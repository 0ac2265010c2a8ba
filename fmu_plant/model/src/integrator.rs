//! Embedded Runge–Kutta pair of Dormand and Prince, 5(4) with local extrapolation (the method of
//! MATLAB `ode45` and scipy `RK45`), generic over the state size `N` so that the same core is
//! tested on problems with known solutions (`tests/integrator_order.rs`) and drives the plant.
//!
//! [`integrate`] advances from t0 to exactly t_end with error control: every accepted sub-step
//! has a local error estimate within `atol + rtol·|y|` component-wise (max norm). It allocates
//! nothing (statically sized vectors) and keeps no state between calls: a call is a pure
//! function of its arguments, which keeps FMU state save/restore and determinism trivial.

use nalgebra::SVector;

use crate::params::IntegratorSettings;

// Butcher tableau (Dormand & Prince 1980; Hairer, Nørsett, Wanner, "Solving ODEs I", Table 5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (= the 7th stage's row: first same as last).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights: 5th-order minus embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Safety factor on the optimal step-size change (Hairer et al. use 0.9).
const SAFETY: f64 = 0.9;
/// Largest step growth after an accepted sub-step.
const MAX_GROWTH: f64 = 5.0;
/// Largest step shrink after a rejected sub-step with a finite error estimate.
const MIN_SHRINK: f64 = 0.2;
/// Shrink after a sub-step whose trial state or error estimate is not finite (overflow).
const NON_FINITE_SHRINK: f64 = 0.1;
/// The final sub-step is stretched by up to this factor to land on t_end instead of leaving a
/// sliver of a sub-step.
const STRETCH_TO_END: f64 = 1.01;
/// Sub-steps below `MIN_SUBSTEP_ULPS · ε · max(|t|, 1)` cannot advance t reliably: failure.
const MIN_SUBSTEP_ULPS: f64 = 64.0;
/// Upper bound on sub-step attempts (accepted + rejected) per call, so a call always ends.
pub const MAX_SUBSTEP_ATTEMPTS: u32 = 1_000_000;

/// One Dormand–Prince sub-step from (t, y) of length dt.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DormandPrinceStep<const N: usize> {
    /// 5th-order solution at t + dt.
    pub y_new: SVector<f64, N>,
    /// y_new minus the embedded 4th-order solution: the local error estimate.
    pub error_estimate: SVector<f64, N>,
    /// f(t + dt, y_new): the first stage of the next sub-step (FSAL).
    pub f_new: SVector<f64, N>,
}

/// One sub-step of the Dormand–Prince 5(4) pair (7 stages, the first given as `f0` = f(t, y)).
pub fn dormand_prince_step<const N: usize, F>(
    rhs: &mut F,
    t: f64,
    dt: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
) -> DormandPrinceStep<N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let k1 = *f0;
    let k2 = rhs(t + C2 * dt, &(y + k1 * (dt * A21)));
    let k3 = rhs(t + C3 * dt, &(y + (k1 * A31 + k2 * A32) * dt));
    let k4 = rhs(t + C4 * dt, &(y + (k1 * A41 + k2 * A42 + k3 * A43) * dt));
    let k5 = rhs(
        t + C5 * dt,
        &(y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * dt),
    );
    let k6 = rhs(
        t + dt,
        &(y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * dt),
    );
    let y_new = y + (k1 * B1 + k3 * B3 + k4 * B4 + k5 * B5 + k6 * B6) * dt;
    let k7 = rhs(t + dt, &y_new);
    let error_estimate = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * dt;
    DormandPrinceStep {
        y_new,
        error_estimate,
        f_new: k7,
    }
}

/// Counts of one [`integrate`] call (for the cost measurements and tests).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct IntegrationStats {
    /// Accepted sub-steps.
    pub accepted: u32,
    /// Rejected sub-steps.
    pub rejected: u32,
    /// Evaluations of the right-hand side.
    pub rhs_evaluations: u32,
}

/// Why [`integrate`] stopped before t_end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegrationFailure<E> {
    /// The error control drove the sub-step below what can advance t: the solution is
    /// (numerically) blowing up. `worst_component` is the index with the largest scaled error;
    /// `non_finite` tells whether the last trial state was not finite.
    StepSizeUnderflow {
        /// Time reached.
        time: f64,
        /// The sub-step that was too small.
        substep: f64,
        /// Component with the largest scaled error (or the first non-finite one).
        worst_component: usize,
        /// The last trial produced a non-finite value.
        non_finite: bool,
    },
    /// t0 and t_end are not finite with t_end > t0.
    InvalidInterval {
        /// Start time.
        t0: f64,
        /// End time.
        t_end: f64,
    },
    /// [`MAX_SUBSTEP_ATTEMPTS`] were used up before t_end.
    TooManySubsteps {
        /// Time reached.
        time: f64,
    },
    /// The acceptance check given to [`integrate`] refused an accepted sub-step's state.
    Refused(E),
}

/// Largest scaled error max_k |e_k| / (atol + rtol·max(|y_k|, |y_new_k|)) and its index; NaN
/// when anything is not finite (then the index is the first non-finite component).
fn scaled_error<const N: usize>(
    settings: &IntegratorSettings,
    y: &SVector<f64, N>,
    step: &DormandPrinceStep<N>,
) -> (f64, usize) {
    let mut worst = 0.0_f64;
    let mut worst_index = 0;
    for k in 0..N {
        let scale = settings.atol + settings.rtol * y[k].abs().max(step.y_new[k].abs());
        let ratio = step.error_estimate[k].abs() / scale;
        if !(ratio.is_finite() && step.y_new[k].is_finite()) {
            return (f64::NAN, k);
        }
        if ratio > worst {
            worst = ratio;
            worst_index = k;
        }
    }
    (worst, worst_index)
}

/// Integrates y' = rhs(t, y) from (t0, y0) to exactly t_end (> t0) with error control.
///
/// `accept(t, y)` is called with every accepted sub-step's end point; an `Err` stops the
/// integration (the plant uses it to refuse |q2| → π/2). The first sub-step tried is
/// min(t_end − t0, `max_substep`); later ones follow the standard controller
/// dt ← dt · clamp(0.9 · err^(−1/5), 0.2, 5) (no growth right after a rejection).
pub fn integrate<const N: usize, F, A, E>(
    mut rhs: F,
    mut accept: A,
    t0: f64,
    t_end: f64,
    y0: &SVector<f64, N>,
    settings: &IntegratorSettings,
) -> Result<(SVector<f64, N>, IntegrationStats), IntegrationFailure<E>>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    A: FnMut(f64, &SVector<f64, N>) -> Result<(), E>,
{
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0) {
        return Err(IntegrationFailure::InvalidInterval { t0, t_end });
    }
    let mut stats = IntegrationStats::default();
    let mut t = t0;
    let mut y = *y0;
    let mut f = rhs(t, &y);
    stats.rhs_evaluations += 1;
    let mut dt = (t_end - t0).min(settings.max_substep);
    let mut just_rejected = false;
    loop {
        if stats.accepted + stats.rejected >= MAX_SUBSTEP_ATTEMPTS {
            return Err(IntegrationFailure::TooManySubsteps { time: t });
        }
        let remaining = t_end - t;
        let last = dt * STRETCH_TO_END >= remaining;
        if last {
            dt = remaining;
        }
        let step = dormand_prince_step(&mut rhs, t, dt, &y, &f);
        stats.rhs_evaluations += 6;
        let (error, worst_component) = scaled_error(settings, &y, &step);
        if error <= 1.0 {
            t = if last { t_end } else { t + dt };
            y = step.y_new;
            f = step.f_new;
            stats.accepted += 1;
            accept(t, &y).map_err(IntegrationFailure::Refused)?;
            if last {
                return Ok((y, stats));
            }
            let mut factor = if error > 0.0 {
                (SAFETY * error.powf(-0.2)).min(MAX_GROWTH)
            } else {
                MAX_GROWTH
            };
            if just_rejected {
                factor = factor.min(1.0);
            }
            just_rejected = false;
            dt = (dt * factor).min(settings.max_substep);
        } else {
            stats.rejected += 1;
            just_rejected = true;
            let factor = if error.is_finite() {
                (SAFETY * error.powf(-0.2)).max(MIN_SHRINK)
            } else {
                NON_FINITE_SHRINK
            };
            dt *= factor;
            if dt < MIN_SUBSTEP_ULPS * f64::EPSILON * t.abs().max(1.0) {
                return Err(IntegrationFailure::StepSizeUnderflow {
                    time: t,
                    substep: dt,
                    worst_component,
                    non_finite: !error.is_finite(),
                });
            }
        }
    }
}
