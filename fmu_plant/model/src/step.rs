//! One communication step of the plant: inputs held from t to exactly t + h (docs/model.md §4),
//! integrated by the Dormand–Prince 5(4) pair of `integrator.rs`.

use crate::dynamics::derivative;
use crate::integrator::{integrate, IntegrationFailure, IntegrationStats, MAX_SUBSTEP_ATTEMPTS};
use crate::params::{PlantParams, Q2_LIMIT};
use crate::state::{component_name, PlantInputs, PlantState, StateVector};

/// Why [`step`] refused or failed. Joints are 1-based, times in s.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// A state value is NaN or infinite at the step's start, or becomes so within the step
    /// (overflow: the state is diverging).
    #[error(
        "plant state {quantity}[{joint}] is not finite, or becomes non-finite, at t = {time} s \
         (NaN/inf given, or the state diverges)"
    )]
    NonFiniteState {
        /// `q`, `qd` or `I`.
        quantity: &'static str,
        /// 1-based joint.
        joint: usize,
        /// Time at which it happened.
        time: f64,
    },
    /// |q2| reached π/2 − [`crate::Q2_SINGULARITY_MARGIN`], where M(q) becomes singular.
    #[error(
        "joint {joint}: q[2] = {q2} rad reached abs(q[2]) >= pi/2 - 1e-6 at t = {time} s; \
         the inertia matrix M(q) is singular at abs(q[2]) = pi/2 (M11 = A cos^2 q2, eq. (1))"
    )]
    SingularInertia {
        /// Always 2: the elevation joint.
        joint: usize,
        /// The value of q2 reached.
        q2: f64,
        /// Time at which it was reached.
        time: f64,
    },
    /// An input is NaN or infinite.
    #[error("plant input {input}[{joint}] = {value} is not finite at t = {time} s")]
    NonFiniteInput {
        /// `U` or `f_ext`.
        input: &'static str,
        /// 1-based joint.
        joint: usize,
        /// The value.
        value: f64,
        /// Step start time.
        time: f64,
    },
    /// The error control could not keep the local error within tolerance with any sub-step that
    /// still advances time: the state is diverging (numerically blowing up).
    #[error(
        "plant integration failed at t = {time} s: the error of {quantity}[{joint}] stays above \
         tolerance even with a sub-step of {substep} s (the state is diverging)"
    )]
    StepSizeUnderflow {
        /// `q`, `qd` or `I` of the component with the largest error.
        quantity: &'static str,
        /// 1-based joint.
        joint: usize,
        /// Time reached.
        time: f64,
        /// The last sub-step tried.
        substep: f64,
    },
    /// The sub-step budget of one call ([`MAX_SUBSTEP_ATTEMPTS`]) was used up.
    #[error(
        "plant integration used {attempts} sub-steps and reached only t = {time} s of the step \
         to t = {t_end} s (raise max_substep or rtol/atol, or use a shorter step)"
    )]
    TooManySubsteps {
        /// Sub-step attempts made.
        attempts: u32,
        /// Time reached.
        time: f64,
        /// Intended end of the step.
        t_end: f64,
    },
    /// t is not finite, or h is not finite and > 0 (or too small to advance t).
    #[error("invalid plant step from t = {time} s with h = {h} s: t must be finite, h finite and > 0 (and t + h > t)")]
    InvalidStep {
        /// Step start time.
        time: f64,
        /// Step size.
        h: f64,
    },
    /// An integrator setting is outside its range ([`crate::IntegratorSettings::out_of_range`]).
    #[error(
        "invalid plant integrator setting {setting} = {value} (rtol must be in [1e-14, 1e-2], \
         atol and max_substep finite and > 0)"
    )]
    InvalidSettings {
        /// `rtol`, `atol` or `max_substep`.
        setting: &'static str,
        value: f64,
    },
    /// The step needs more sub-steps of `max_substep` than one call may take: it would fail
    /// only after the whole budget (a second or more), so it fails at once, with the same
    /// outcome.
    #[error(
        "plant integration cannot cover h = {h} s from t = {time} s: it needs at least \
         {needed:.3e} sub-steps of max_substep = {max_substep:e} s, more than the {budget} of one \
         step (raise max_substep or use a shorter step)"
    )]
    SubstepBudget {
        time: f64,
        h: f64,
        max_substep: f64,
        /// h / max_substep.
        needed: f64,
        /// [`MAX_SUBSTEP_ATTEMPTS`].
        budget: u32,
    },
}

fn check_inputs(t: f64, inp: &PlantInputs) -> Result<(), PlantError> {
    for (input, values) in [("U", &inp.u), ("f_ext", &inp.f_ext)] {
        if let Some(index) = values.iter().position(|v| !v.is_finite()) {
            return Err(PlantError::NonFiniteInput {
                input,
                joint: index + 1,
                value: values[index],
                time: t,
            });
        }
    }
    Ok(())
}

/// The state checks of every accepted sub-step: finite, and |q2| below [`Q2_LIMIT`].
fn check_state(t: f64, x: &StateVector) -> Result<(), PlantError> {
    if let Some(index) = x.iter().position(|v| !v.is_finite()) {
        let (quantity, joint) = component_name(index);
        return Err(PlantError::NonFiniteState {
            quantity,
            joint,
            time: t,
        });
    }
    let q2 = x[1];
    if q2.abs() >= Q2_LIMIT {
        return Err(PlantError::SingularInertia {
            joint: 2,
            q2,
            time: t,
        });
    }
    Ok(())
}

/// Advances the plant from x(t) to x(t + h) with the inputs held (zero-order hold), landing
/// exactly on t + h.
///
/// Integration: Dormand–Prince 5(4) with the error control of `p.integrator` (see
/// [`crate::integrator::integrate`]). The call is a pure function of its arguments (no hidden
/// integrator state) and allocates nothing.
///
/// Refuses (returns `Err`, never a non-finite state): a non-finite t, h ≤ 0 or non-finite, a
/// non-finite state or input, invalid integrator settings, a step longer than the sub-step
/// budget can cover, and any accepted sub-step whose state is not finite or has
/// |q2| ≥ π/2 − 1e-6 ([`crate::Q2_LIMIT`]). The other parameters are assumed physical (masses
/// and motor constants > 0, docs/interface.md); others still give an `Err` or a finite state,
/// never a panic or a hang.
pub fn step(
    p: &PlantParams,
    t: f64,
    h: f64,
    x: &PlantState,
    inp: &PlantInputs,
) -> Result<PlantState, PlantError> {
    step_with_stats(p, t, h, x, inp).map(|(x_end, _stats)| x_end)
}

/// [`step`], also returning the integrator's counts (sub-steps accepted and rejected,
/// right-hand-side evaluations), for diagnostics and cost measurements.
pub fn step_with_stats(
    p: &PlantParams,
    t: f64,
    h: f64,
    x: &PlantState,
    inp: &PlantInputs,
) -> Result<(PlantState, IntegrationStats), PlantError> {
    let t_end = t + h;
    if !(t.is_finite() && h.is_finite() && h > 0.0 && t_end > t) {
        return Err(PlantError::InvalidStep { time: t, h });
    }
    if let Some((setting, value)) = p.integrator.out_of_range() {
        return Err(PlantError::InvalidSettings { setting, value });
    }
    let needed = h / p.integrator.max_substep;
    if needed > f64::from(MAX_SUBSTEP_ATTEMPTS) {
        return Err(PlantError::SubstepBudget {
            time: t,
            h,
            max_substep: p.integrator.max_substep,
            needed,
            budget: MAX_SUBSTEP_ATTEMPTS,
        });
    }
    check_inputs(t, inp)?;
    let x0 = x.to_vector();
    check_state(t, &x0)?;
    let rhs = |time: f64, y: &StateVector| {
        derivative(p, time, &PlantState::from_vector(y), inp).to_vector()
    };
    match integrate(rhs, check_state, t, t_end, &x0, &p.integrator) {
        Ok((x_end, stats)) => Ok((PlantState::from_vector(&x_end), stats)),
        Err(IntegrationFailure::Refused(error)) => Err(error),
        Err(IntegrationFailure::StepSizeUnderflow {
            time,
            substep,
            worst_component,
            non_finite,
        }) => {
            let (quantity, joint) = component_name(worst_component);
            Err(if non_finite {
                PlantError::NonFiniteState {
                    quantity,
                    joint,
                    time,
                }
            } else {
                PlantError::StepSizeUnderflow {
                    quantity,
                    joint,
                    time,
                    substep,
                }
            })
        }
        Err(IntegrationFailure::TooManySubsteps { time }) => Err(PlantError::TooManySubsteps {
            attempts: MAX_SUBSTEP_ATTEMPTS,
            time,
            t_end,
        }),
        Err(IntegrationFailure::InvalidInterval { .. }) => {
            Err(PlantError::InvalidStep { time: t, h })
        }
    }
}
