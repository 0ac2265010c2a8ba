//! The logic of one instance that both standards share, in safe Rust: its time and experiment,
//! lazy outputs behind a dirty flag, the set rules by causality and variability, the rules of
//! the values, the transactional step, and what an FMU state captures. Each runtime keeps its
//! own calling-sequence state (`S`) and says through [`Mode`] what that state allows.

use std::fmt::{Debug, Display};

use model_description::{
    first_violation, BaseType, Causality, FmuModel, ModelError, Phase, Setter, Value, Variability,
    Variable,
};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::fault::{refused, Fault};
use crate::time_rule::{check_experiment, check_step};

/// What the engine needs to know of a runtime's calling-sequence state.
pub trait Mode:
    Copy + Eq + Debug + Display + Serialize + DeserializeOwned + Send + 'static
{
    /// The phase in which outputs are computed when read in this state; `None` where the last
    /// good outputs are kept (after a failure, and in states never entered).
    fn output_phase(self) -> Option<Phase>;

    /// Whether a parameter of variability fixed may be set in this state.
    fn accepts_fixed_parameters(self) -> bool;

    /// Whether an FMU state may hold this state (a deserialized one is checked against it).
    fn holds_fmu_state(self) -> bool;

    /// The name of the function that leaves Initialization Mode, for messages.
    const EXIT_INITIALIZATION: &'static str;
}

/// How the values of one C type cross the boundary: reading, checking and writing element
/// `element` of a variable of the matching base type.
pub trait ValueKind {
    /// The C type of a value.
    type C: Copy + Display;
    const BASE: BaseType;

    /// The value of element `element`, if the variable is of this kind.
    fn read<M>(value: &Value<M>, model: &M, element: usize) -> Option<Self::C>;

    /// The rule `value` breaks, in words, for element `element` named `name`.
    fn check<M>(
        variable: &Variable<M>,
        element: usize,
        name: &str,
        value: Self::C,
    ) -> Result<(), String>;

    /// Whether `value` satisfies the rule of element `element` (words are made only on failure,
    /// so this allocates nothing).
    fn admits<M>(variable: &Variable<M>, element: usize, value: Self::C) -> bool {
        Self::check(variable, element, "", value).is_ok()
    }

    fn write<M>(value: &Value<M>, model: &mut M, element: usize, c: Self::C);
}

/// Everything an FMU state captures: the whole instance but its identity, logger and the FMU
/// states it holds.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: FmuModel, S: Mode")]
pub struct Core<M, S> {
    /// The calling-sequence state (setting an FMU state returns to the state it was taken in).
    pub state: S,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// Outputs are out of date with the inputs, parameters or state.
    pub dirty: bool,
    /// What was set since the last step (FMI 3.0's rule on a Get after a Set in Step Mode
    /// needs it, and it is part of an FMU state like the inputs themselves).
    pub set_since_step: SetSinceStep,
    pub model: M,
}

/// What was set since the last step, the strongest kind kept.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SetSinceStep {
    #[default]
    Nothing,
    Inputs,
    Parameters,
}

impl SetSinceStep {
    /// After a set of a variable of `causality`.
    pub fn and(self, causality: Causality) -> Self {
        match (self, causality) {
            (SetSinceStep::Parameters, _) | (_, Causality::Parameter) => SetSinceStep::Parameters,
            _ => SetSinceStep::Inputs,
        }
    }
}

impl<M: FmuModel, S: Mode> Core<M, S> {
    /// A fresh instance in `state`: every start value, time 0.
    pub fn fresh(state: S) -> Self {
        Core {
            state,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            dirty: true,
            set_since_step: SetSinceStep::Nothing,
            model: M::default(),
        }
    }

    /// The experiment's times (fmi2SetupExperiment, fmi3EnterInitializationMode).
    pub fn set_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), Fault> {
        check_experiment(start_time, stop_time).map_err(Fault::Refused)?;
        self.start_time = start_time;
        self.time = start_time;
        self.stop_time = stop_time;
        Ok(())
    }

    /// The model checks its parameters and sets its initial state, on a copy; a refusal
    /// changes nothing (the runtime says what it means for the calling-sequence state).
    pub fn exit_initialization(&mut self) -> Result<(), ModelError> {
        let mut next = self.model.clone();
        next.exit_initialization(self.start_time)?;
        self.model = next;
        self.dirty = true;
        Ok(())
    }

    /// Brings the outputs up to date, on a copy; a failure is a failed computation. Where the
    /// state keeps the last good outputs ([`Mode::output_phase`] `None`), nothing is computed.
    pub fn refresh_outputs(&mut self) -> Result<(), Fault> {
        if !self.dirty {
            return Ok(());
        }
        let Some(phase) = self.state.output_phase() else {
            return Ok(());
        };
        let computed = if M::TRANSACTIONAL {
            self.model.update_outputs(self.time, phase)
        } else {
            let mut next = self.model.clone();
            next.update_outputs(self.time, phase)
                .map(|()| self.model = next)
        };
        match computed {
            Ok(()) => {
                self.dirty = false;
                Ok(())
            }
            Err(error) => Err(Fault::Failed(format!(
                "computing the outputs at t = {} failed: {error}",
                self.time
            ))),
        }
    }

    /// One step from the master's `point` by `step` (the time rule first); a failure changes
    /// nothing (in place for a [`FmuModel::TRANSACTIONAL`] model, else on a copy committed on
    /// success). The new time is `point + step`.
    pub fn step(&mut self, point: f64, step: f64) -> Result<(), Fault> {
        let time = self.time;
        let end = check_step(time, self.stop_time, point, step).map_err(Fault::Refused)?;
        if M::TRANSACTIONAL {
            step_model(&mut self.model, self.dirty, time, point, step)?;
        } else {
            let mut next = self.model.clone();
            step_model(&mut next, self.dirty, time, point, step)?;
            self.model = next;
        }
        self.time = end;
        self.dirty = true;
        self.set_since_step = SetSinceStep::Nothing;
        Ok(())
    }

    /// Element `element` of `variable` as a value of kind `K`.
    pub fn read<K: ValueKind>(&self, variable: &Variable<M>, element: usize) -> Option<K::C> {
        K::read(&variable.value, &self.model, element)
    }

    /// May `variable` be set to `value` now? Its causality and variability in this state, then
    /// its rule. `name` names the element in a refusal; it is called only then, so an accepted
    /// value costs no allocation.
    pub fn check_set<K: ValueKind>(
        &self,
        variable: &Variable<M>,
        element: usize,
        value: K::C,
        name: impl Fn() -> String,
    ) -> Result<(), Fault> {
        match variable.causality {
            Causality::Output(_) => {
                return refused(format!(
                    "{} is an output: outputs are computed by the FMU and cannot be set",
                    name()
                ))
            }
            _ if !variable.value.has_setter() => {
                return refused(format!("{} cannot be set", name()))
            }
            Causality::Input => {}
            Causality::Parameter => {
                if !self.state.accepts_fixed_parameters()
                    && variable.variability != Variability::Tunable
                {
                    return refused(format!(
                        "{} is a fixed parameter: it can be set only before {}, not in state {}",
                        name(),
                        S::EXIT_INITIALIZATION,
                        self.state
                    ));
                }
            }
        }
        if K::admits(variable, element, value) {
            return Ok(());
        }
        let name = name();
        K::check(variable, element, &name, value)
            .or_else(|rule| refused(format!("{name} = {value} refused: {rule}")))
    }

    /// Writes `value` through `set` (a setter of the table, for a value accepted by the same
    /// rules as [`Core::check_set`]'s), with the bookkeeping of [`Core::write`].
    #[inline]
    pub fn write_with(
        &mut self,
        set: Setter<M, f64>,
        element: usize,
        value: f64,
        causality: Causality,
    ) {
        set(&mut self.model, element, value);
        self.dirty = true;
        self.set_since_step = self.set_since_step.and(causality);
    }

    /// Writes element `element` of `variable` (checked with [`Core::check_set`] before).
    pub fn write<K: ValueKind>(&mut self, variable: &Variable<M>, element: usize, value: K::C) {
        K::write(&variable.value, &mut self.model, element, value);
        self.dirty = true;
        self.set_since_step = self.set_since_step.and(variable.causality);
    }

    /// What any FMU state of this FMU satisfies: a state an FMU state is taken in, finite
    /// times, every settable value within its rule, every Real finite.
    pub fn validate(&self) -> Result<(), Fault> {
        if !self.state.holds_fmu_state() {
            return refused(format!(
                "the FMU state is in state {}, where none is taken",
                self.state
            ));
        }
        let times = [("time", self.time), ("startTime", self.start_time)];
        for (name, value) in times
            .into_iter()
            .chain(self.stop_time.map(|stop| ("stopTime", stop)))
        {
            if !value.is_finite() {
                return refused(format!("the FMU state has {name} = {value}"));
            }
        }
        if let Some(broken) = first_violation(M::table(), &self.model) {
            return refused(format!(
                "the FMU state has {} = {}, which {}",
                broken.variable, broken.value, broken.rule
            ));
        }
        for variable in M::table().variables() {
            let Value::Real { access, .. } = &variable.value else {
                continue;
            };
            for element in 0..variable.elements() {
                let value = (access.get)(&self.model, element);
                if !value.is_finite() {
                    return refused(format!(
                        "the FMU state has {} = {value}, which must be finite",
                        variable.element_name(element)
                    ));
                }
            }
        }
        Ok(())
    }
}

/// The outputs at `time` when they are out of date, then the model's step. An outputs update
/// that succeeds before a failing step is left in place: the model's outputs are then those of
/// the committed state and inputs, which is what they would be recomputed to.
fn step_model<M: FmuModel>(
    model: &mut M,
    dirty: bool,
    time: f64,
    point: f64,
    step: f64,
) -> Result<(), Fault> {
    if dirty {
        if let Err(error) = model.update_outputs(time, Phase::Stepping) {
            return Err(Fault::Failed(format!(
                "computing the outputs at t = {time} before the step failed: {error}"
            )));
        }
    }
    model.do_step(point, step).map_err(|error| {
        Fault::Failed(format!(
            "the step from t = {point} with h = {step} failed: {error}"
        ))
    })
}
