//! The trait an FMU's model implements: the whole author-facing API of the runtimes.
//!
//! The runtimes (`fmi2`, `fmi3`) own everything FMI: the calling-sequence state machine, time
//! bookkeeping, value references (through the model's [`VariableTable`]), set rules by
//! causality, variability and state, NaN/inf refusal, per-element rules, lazy outputs behind a
//! dirty flag, transactional steps, FMU states and logging. The model only says what its
//! variables are and how to compute.

use serde::{de::DeserializeOwned, Serialize};

use crate::parameter::ParameterError;
use crate::table::VariableTable;

/// Where the instance is when the runtime asks the model for outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// In Initialization Mode: parameters may still change, the initial state is whatever the
    /// parameters say.
    Initialization,
    /// After ExitInitializationMode.
    Stepping,
}

/// A failure the model reports; its text is what the user reads in the log.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter breaks its rule (at ExitInitializationMode).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// Anything else, as a message that says what was wrong and what to do.
    #[error("{0}")]
    Message(String),
}

impl ModelError {
    pub fn new(message: impl Into<String>) -> Self {
        ModelError::Message(message.into())
    }
}

/// One FMU's model. `Default` is a fresh instance holding every start value (Reset returns to
/// exactly `Default::default()`). `Clone` must not allocate when the model holds no heap data:
/// the runtime steps on a copy and commits on success. Serde gives the serialized FMU state.
pub trait FmuModel: Default + Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The variable table: value references, accessors, start values, rules and the model
    /// descriptions, in one place.
    fn table() -> &'static VariableTable<Self>;

    /// Called at ExitInitializationMode, with every parameter final: check the rules that
    /// involve several variables, and set the initial state from the parameters. An `Err` is a
    /// refused call: the instance stays in Initialization Mode, so the master can correct the
    /// parameter and try again.
    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError>;

    /// Bring every output up to date with the current inputs, parameters and state at `time`.
    /// The runtime calls it before an output is read (or a step is taken) when something it
    /// depends on has changed since the last call (a set, entering or leaving initialization, a
    /// step). An `Err` is a failed computation: the runtime keeps the last good outputs and
    /// calls this no more until the instance is reset or restored. In
    /// [`Phase::Initialization`] the state is not initialized yet (`exit_initialization` has not
    /// run): compute the outputs from the parameters.
    fn update_outputs(&mut self, time: f64, phase: Phase) -> Result<(), ModelError>;

    /// Advance from `time` to `time + step` with the inputs held, outputs up to date at `time`
    /// (the runtime calls `update_outputs` first). `time` is the master's communication point
    /// (within 1e-9·max(1, |t|) of the instance's time) and `step` is finite and > 0; the
    /// instance's new time is `time + step`. An `Err` (a failed computation) leaves the
    /// committed instance as it was. Must not allocate: the runtime allocates nothing around it.
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError>;

    /// The model's promise that [`FmuModel::update_outputs`] and [`FmuModel::do_step`] leave
    /// `self` unchanged whenever they return `Err` (they compute into locals and assign only
    /// once every check has passed). The runtime then calls them in place; without the promise
    /// it calls them on a copy and commits the copy on success. Either way a failed computation
    /// changes nothing, so a model that makes the promise must keep it: each model's tests
    /// check it, for targeted failures and for random ones.
    const TRANSACTIONAL: bool = false;
}
