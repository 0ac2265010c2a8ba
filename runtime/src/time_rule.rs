//! The time rule of both runtimes (docs/interface.md, "Runtime rules"): an experiment's times
//! are finite and ordered, a step starts at the instance's time (within a tolerance), has a
//! finite h > 0 that advances the time, and ends by the stop time.

/// The tolerance of the time rule: 1e-9·max(1, |t|).
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Checks an experiment's start and (optional) stop time; the message says what is wrong.
pub fn check_experiment(start_time: f64, stop_time: Option<f64>) -> Result<(), String> {
    if !start_time.is_finite() {
        return Err(format!("startTime = {start_time} must be finite"));
    }
    if let Some(stop) = stop_time {
        if !stop.is_finite() {
            return Err(format!("stopTime = {stop} must be finite"));
        }
        if stop < start_time {
            return Err(format!(
                "stopTime = {stop} is before startTime = {start_time}"
            ));
        }
    }
    Ok(())
}

/// Checks a step from the master's `point` by `step` of an instance at `time` with the stop
/// time `stop_time`, and returns where the step ends (`point + step`, never a running sum).
// `!(a <= b)` on purpose: it is true when either side is NaN.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn check_step(time: f64, stop_time: Option<f64>, point: f64, step: f64) -> Result<f64, String> {
    if !((point - time).abs() <= time_tolerance(time)) {
        return Err(format!(
            "currentCommunicationPoint = {point} is not the instance's time t = {time} \
             (tolerance 1e-9*max(1, |t|))"
        ));
    }
    // Written so that NaN fails: `h <= 0` would let a NaN through.
    if !(step > 0.0 && step.is_finite()) {
        return Err(format!(
            "communicationStepSize = {step} must be finite and > 0"
        ));
    }
    let end = point + step;
    if !end.is_finite() {
        return Err(format!(
            "the step from {point} by {step} ends at a non-finite time"
        ));
    }
    // A bad h, not a failed computation: at a large |t| a small h is lost to rounding.
    if !(end > point) {
        return Err(format!(
            "communicationStepSize = {step} does not advance the time from \
             currentCommunicationPoint = {point} (t + h rounds to t)"
        ));
    }
    if let Some(stop) = stop_time {
        if !(end <= stop + time_tolerance(stop)) {
            return Err(format!(
                "the step from t = {point} by h = {step} would end at {end}, past stopTime = {stop}"
            ));
        }
    }
    Ok(end)
}
