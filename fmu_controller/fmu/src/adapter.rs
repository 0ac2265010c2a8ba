//! `controller_model` behind the runtimes' model trait: the outputs of one evaluation at the
//! current inputs, the adaptive states advanced over each step with those outputs held.

use controller_model::{
    advance_adaptation_held, check_representable, evaluate, reference_in_use, AdaptiveState,
    ConstraintViolation, HoldFactors, ViolationKind, ViolationPhase,
};
use model_description::{check_rules, FmuModel, ModelError, ParameterError, Phase, VariableTable};

use crate::{table, ControllerFmu};

impl ControllerFmu {
    /// The message of a violation: with the measurement inputs never set, the cause is almost
    /// certainly a master that did not connect them, not the step size or the bounds.
    fn violation_message(&self, violation: &ConstraintViolation, phase: ViolationPhase) -> String {
        if !self.measured && violation.kind == ViolationKind::OutsideBounds {
            return format!(
                "{}. The measurement inputs q, qd, I of this controller have not been set since \
                 it was instantiated (or reset): they still hold their start values, which \
                 cannot follow the moving bounds. Connect the plant's outputs q, qd, I to them.",
                violation.facts()
            );
        }
        violation.message(phase)
    }

    /// The initial adaptive states from W1_0 ... and a check that their norms are outputs a
    /// float can hold.
    fn initial_adaptive(&self) -> Result<AdaptiveState, ModelError> {
        let adaptive = AdaptiveState::initial(&self.params);
        check_representable(&adaptive).map_err(|e| {
            ModelError::new(format!(
                "initial weights W1_0 = {}, W2_0 = {}: {e}",
                self.params.w1_0, self.params.w2_0
            ))
        })?;
        Ok(adaptive)
    }
}

impl FmuModel for ControllerFmu {
    // update_outputs and do_step compute into locals and assign only when every check passed.
    const TRANSACTIONAL: bool = true;

    fn table() -> &'static VariableTable<Self> {
        table()
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        check_rules(table(), self)?;
        let (min, max) = (self.params.nn_center_min, self.params.nn_center_max);
        // Both finite here; (max − min) must also be finite, or the centres overflow.
        if min >= max || !(max - min).is_finite() {
            return Err(ParameterError {
                variable: "nn_center_max".to_owned(),
                value: max,
                rule: format!(
                    "must be greater than nn_center_min = {min} (and their difference finite)"
                ),
            }
            .into());
        }
        self.adaptive = self.initial_adaptive()?;
        self.start_time = start_time;
        // Feasibility is not checked here: masters such as fmpy set the inputs only after
        // initialization (docs/interface.md); it is checked whenever outputs are computed.
        Ok(())
    }

    fn update_outputs(&mut self, time: f64, phase: Phase) -> Result<(), ModelError> {
        // W1_0 ... may still change in Initialization Mode: the adaptive states are then
        // whatever they say; while stepping they are the instance's own, read in place.
        let initial = match phase {
            Phase::Initialization => Some(self.initial_adaptive()?),
            Phase::Stepping => None,
        };
        let adaptive = initial.as_ref().unwrap_or(&self.adaptive);
        let reference = reference_in_use(&self.params, time, &self.external);
        let start_time = initial.as_ref().map_or(self.start_time, |_| time);
        let output = evaluate(&self.params, adaptive, &self.measurement, &reference, time)
            .map_err(|violation| {
                let phase = if time <= start_time {
                    ViolationPhase::Initial
                } else {
                    ViolationPhase::DuringRun
                };
                ModelError::new(self.violation_message(&violation, phase))
            })?;
        if let Some(initial) = initial {
            self.adaptive = initial;
            self.start_time = start_time;
        }
        self.output = output;
        Ok(())
    }

    fn do_step(&mut self, time: f64, step_size: f64) -> Result<(), ModelError> {
        // The runtime brought the outputs up to date at `time`: e2, e3, h1, h2 held over the step.
        let fresh = (!self.hold.belong_to(&self.params, step_size))
            .then(|| HoldFactors::new(&self.params, step_size));
        let hold = fresh.as_ref().unwrap_or(&self.hold);
        let next =
            advance_adaptation_held(&self.params, &self.adaptive, &self.output, step_size, hold);
        // Extreme gains (Gamma*, 1/sigma*) or step sizes can overflow the adaptive states; the
        // step is then a failed computation (the runtime keeps the last good values).
        check_representable(&next).map_err(|e| {
            ModelError::new(format!(
                "the adaptive states overflow over the step to t = {} s: {e} (check Gamma*, \
                 sigma* and the step size for extreme magnitudes)",
                time + step_size
            ))
        })?;
        self.adaptive = next;
        if let Some(fresh) = fresh {
            self.hold = fresh;
        }
        Ok(())
    }
}
