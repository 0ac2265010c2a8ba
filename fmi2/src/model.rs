//! The trait an FMU implements: the whole author-facing API of this runtime.
//!
//! The runtime owns everything FMI: the calling-sequence state machine, time bookkeeping, value
//! references (through the model's [`VariableTable`]), set rules by causality/variability and
//! state, NaN/inf refusal, per-variable value rules, lazy outputs behind a dirty flag,
//! transactional steps, FMU states and logging. The model only says what its variables are and
//! how to compute.

use model_description::VariableTable;
use serde::{de::DeserializeOwned, Serialize};

/// Where the instance is when the runtime asks the model for outputs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode: parameters may still
    /// change, the initial state is whatever the parameters say.
    Initialization,
    /// After fmi2ExitInitializationMode.
    Stepping,
}

/// A failure the model reports: the message is what the user reads in the log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelError {
    pub message: String,
}

impl ModelError {
    pub fn new(message: impl Into<String>) -> Self {
        ModelError {
            message: message.into(),
        }
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ModelError {}

/// One FMU's model. `Default` is a fresh instance holding every start value (fmi2Reset returns
/// to exactly `Default::default()`). `Clone` must not allocate when the model holds no heap
/// data: the runtime steps on a copy and commits on success. Serde gives the serialized FMU
/// state.
pub trait FmuModel: Default + Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The variable table: value references, accessors, start values, value rules and the
    /// model description, in one place.
    fn table() -> &'static VariableTable<Self>;

    /// Called at fmi2ExitInitializationMode, with every parameter final: check the rules that
    /// involve several variables, and set the initial state from the parameters. An `Err` is a
    /// refused call: the instance stays in Initialization Mode, so the master can correct the
    /// parameter and try again.
    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError>;

    /// Bring every output up to date with the current inputs, parameters and state at `time`.
    /// The runtime calls it before an output is read (or a step is taken) when something it
    /// depends on has changed since the last call (a set, entering or leaving initialization, a
    /// step), always on a copy. An `Err` is a failed computation: the runtime keeps the last
    /// good outputs and enters the FMI Error state, where it calls this no more. In
    /// [`Phase::Initialization`] the state is not initialized yet (`exit_initialization` has not
    /// run): compute the outputs from the parameters.
    fn update_outputs(&mut self, time: f64, phase: Phase) -> Result<(), ModelError>;

    /// Advance from `time` to `time + step` with the inputs held, outputs up to date at `time`
    /// (the runtime calls `update_outputs` first). `time` is the master's
    /// currentCommunicationPoint (within 1e-9·max(1, |t|) of the instance's time) and `step` is
    /// finite and > 0; the instance's new time is `time + step`. Runs on a copy: an `Err` (a
    /// failed computation) leaves the committed instance as it was and enters the Error state.
    /// Must not allocate: the runtime allocates nothing around it.
    fn do_step(&mut self, time: f64, step: f64) -> Result<(), ModelError>;
}
