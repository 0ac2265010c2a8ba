//! The FMI 2.0 Co-Simulation calling sequence, in one table.
//!
//! [`TABLE`] holds, for every FMI 2.0 common and Co-Simulation function, the set of states it may
//! be called in (FMI 2.0.x, section 4.2.4, the state machine of a Co-Simulation slave; the same
//! masks as modelica/Reference-FMUs' `fmi2Functions.c`). Every entry point checks it first: an
//! illegal call returns `fmi2Error`, logs `"fmi2X: illegal call in state Y"` and changes nothing.
//!
//! Transitions (made by the functions themselves, in `instance.rs`):
//!
//! | from | call | to |
//! | --- | --- | --- |
//! | StartAndEnd | fmi2Instantiate | Instantiated |
//! | Instantiated | fmi2SetupExperiment | Instantiated |
//! | Instantiated | fmi2EnterInitializationMode | InitializationMode |
//! | InitializationMode | fmi2ExitInitializationMode (model accepts) | StepComplete |
//! | StepComplete | fmi2DoStep (success) | StepComplete |
//! | StepComplete | fmi2DoStep (failed computation) | Error |
//! | InitializationMode, StepComplete, Terminated | fmi2Get* of an output whose computation fails | Error |
//! | StepComplete, StepFailed | fmi2Terminate | Terminated |
//! | all but StartAndEnd, StepInProgress, Fatal | fmi2Reset | Instantiated |
//! | the states of SetFMUstate's mask | fmi2SetFMUstate(s) | the state `s` was taken in |
//! | any | a panic caught at the boundary | Fatal |
//! | all but StartAndEnd, StepInProgress | fmi2FreeInstance | StartAndEnd |
//!
//! This runtime never returns `fmi2Discard` or `fmi2Pending` from fmi2DoStep, so StepFailed,
//! StepInProgress and StepCanceled are never entered; they are in the table so that it is the
//! whole FMI table. Fatal accepts only fmi2FreeInstance (FMI 2.0 allows nothing at all there,
//! but a host must be able to release the instance).

use serde::{Deserialize, Serialize};

/// A state of the FMI 2.0 Co-Simulation state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum State {
    /// No instance (before fmi2Instantiate, after fmi2FreeInstance).
    StartAndEnd,
    Instantiated,
    InitializationMode,
    StepComplete,
    /// An asynchronous fmi2DoStep is running (never entered: steps are synchronous).
    StepInProgress,
    /// fmi2DoStep returned fmi2Discard (never entered: a failed step is fmi2Error).
    StepFailed,
    /// fmi2CancelStep was called (never entered).
    StepCanceled,
    Terminated,
    /// A failed computation (docs/interface.md "Runtime rules"): only Get*, FMU states, Reset,
    /// FreeInstance (and logging control) are accepted.
    Error,
    /// A panic was caught: only fmi2FreeInstance is accepted.
    Fatal,
}

impl State {
    /// Every state, in the order of the FMI table.
    pub const ALL: [State; 10] = [
        State::StartAndEnd,
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// The name used in log messages.
    pub const fn name(self) -> &'static str {
        match self {
            State::StartAndEnd => "StartAndEnd",
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    const fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

impl std::fmt::Display for State {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A set of states: one row of the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct States(u16);

impl States {
    pub const NONE: States = States(0);

    /// The set of the given states.
    pub const fn of(states: &[State]) -> States {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        States(bits)
    }

    pub const fn contains(self, state: State) -> bool {
        self.0 & state.bit() != 0
    }

    pub const fn union(self, other: States) -> States {
        States(self.0 | other.0)
    }
}

/// Every FMI 2.0 common and Co-Simulation function (Model Exchange functions are not exported).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

/// One row of the calling-sequence table.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    pub function: Function,
    /// The C name, `fmi2DoStep`.
    pub name: &'static str,
    /// The states the function may be called in.
    pub allowed: States,
    /// Whether the function takes an instance (`fmi2Component`) argument.
    pub takes_instance: bool,
}

use State::{
    Error, Fatal, InitializationMode as Init, Instantiated, StartAndEnd, StepCanceled,
    StepComplete, StepFailed, StepInProgress, Terminated,
};

const EVERY_STATE: States = States::of(&State::ALL);
/// Instantiated through Error, without StepInProgress: where FreeInstance, Reset and the FMU
/// state functions are allowed.
const LIVE: States = States::of(&[
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const LOGGING: States = States::of(&[
    Instantiated,
    Init,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const GET: States = States::of(&[
    Init,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const SET: States = States::of(&[Instantiated, Init, StepComplete]);
const STATUS: States = States::of(&[StepComplete, StepInProgress, StepFailed, Terminated]);

const fn row(function: Function, name: &'static str, allowed: States) -> Row {
    Row {
        function,
        name,
        allowed,
        takes_instance: true,
    }
}

/// The calling-sequence table: one row per function, in the order of [`Function`].
pub const TABLE: [Row; 34] = [
    Row {
        function: Function::GetTypesPlatform,
        name: "fmi2GetTypesPlatform",
        allowed: EVERY_STATE,
        takes_instance: false,
    },
    Row {
        function: Function::GetVersion,
        name: "fmi2GetVersion",
        allowed: EVERY_STATE,
        takes_instance: false,
    },
    row(Function::SetDebugLogging, "fmi2SetDebugLogging", LOGGING),
    Row {
        function: Function::Instantiate,
        name: "fmi2Instantiate",
        allowed: States::of(&[StartAndEnd]),
        takes_instance: false,
    },
    row(
        Function::FreeInstance,
        "fmi2FreeInstance",
        LIVE.union(States::of(&[Fatal])),
    ),
    row(
        Function::SetupExperiment,
        "fmi2SetupExperiment",
        States::of(&[Instantiated]),
    ),
    row(
        Function::EnterInitializationMode,
        "fmi2EnterInitializationMode",
        States::of(&[Instantiated]),
    ),
    row(
        Function::ExitInitializationMode,
        "fmi2ExitInitializationMode",
        States::of(&[Init]),
    ),
    row(
        Function::Terminate,
        "fmi2Terminate",
        States::of(&[StepComplete, StepFailed]),
    ),
    row(Function::Reset, "fmi2Reset", LIVE),
    row(Function::GetReal, "fmi2GetReal", GET),
    row(Function::GetInteger, "fmi2GetInteger", GET),
    row(Function::GetBoolean, "fmi2GetBoolean", GET),
    row(Function::GetString, "fmi2GetString", GET),
    row(Function::SetReal, "fmi2SetReal", SET),
    row(Function::SetInteger, "fmi2SetInteger", SET),
    row(Function::SetBoolean, "fmi2SetBoolean", SET),
    row(Function::SetString, "fmi2SetString", SET),
    row(Function::GetFMUstate, "fmi2GetFMUstate", LIVE),
    row(Function::SetFMUstate, "fmi2SetFMUstate", LIVE),
    row(Function::FreeFMUstate, "fmi2FreeFMUstate", LIVE),
    row(
        Function::SerializedFMUstateSize,
        "fmi2SerializedFMUstateSize",
        LIVE,
    ),
    row(Function::SerializeFMUstate, "fmi2SerializeFMUstate", LIVE),
    row(
        Function::DeSerializeFMUstate,
        "fmi2DeSerializeFMUstate",
        LIVE,
    ),
    row(
        Function::GetDirectionalDerivative,
        "fmi2GetDirectionalDerivative",
        GET,
    ),
    row(
        Function::SetRealInputDerivatives,
        "fmi2SetRealInputDerivatives",
        SET,
    ),
    row(
        Function::GetRealOutputDerivatives,
        "fmi2GetRealOutputDerivatives",
        States::of(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]),
    ),
    row(Function::DoStep, "fmi2DoStep", States::of(&[StepComplete])),
    row(
        Function::CancelStep,
        "fmi2CancelStep",
        States::of(&[StepInProgress]),
    ),
    row(Function::GetStatus, "fmi2GetStatus", STATUS),
    row(Function::GetRealStatus, "fmi2GetRealStatus", STATUS),
    row(Function::GetIntegerStatus, "fmi2GetIntegerStatus", STATUS),
    row(Function::GetBooleanStatus, "fmi2GetBooleanStatus", STATUS),
    row(Function::GetStringStatus, "fmi2GetStringStatus", STATUS),
];

// The table is indexed by `Function as usize`: check at compile time that the order agrees.
const _: () = {
    let mut i = 0;
    while i < TABLE.len() {
        assert!(TABLE[i].function as usize == i);
        i += 1;
    }
};

impl Function {
    /// Every function, in table order.
    pub fn all() -> impl Iterator<Item = Function> {
        TABLE.iter().map(|row| row.function)
    }

    /// This function's row of [`TABLE`].
    pub const fn row(self) -> &'static Row {
        &TABLE[self as usize]
    }

    /// The C name, `fmi2DoStep`.
    pub const fn name(self) -> &'static str {
        self.row().name
    }

    /// May this function be called in `state`?
    pub const fn allowed_in(self, state: State) -> bool {
        self.row().allowed.contains(state)
    }
}

impl std::fmt::Display for Function {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FMI 2.0.4 section 4.2.4 (Co-Simulation), written out independently of [`TABLE`]: one
    /// row per function, one column per state in the order of [`State::ALL`] (StartAndEnd,
    /// Instantiated, InitializationMode, StepComplete, StepInProgress, StepFailed,
    /// StepCanceled, Terminated, Error, Fatal). Deviation: fmi2FreeInstance in Fatal.
    const SPEC: [(&str, &str); 34] = [
        ("fmi2GetTypesPlatform", "xxxxxxxxxx"),
        ("fmi2GetVersion", "xxxxxxxxxx"),
        ("fmi2SetDebugLogging", ".xxxxxxxx."),
        ("fmi2Instantiate", "x........."),
        ("fmi2FreeInstance", ".xxx.xxxxx"),
        ("fmi2SetupExperiment", ".x........"),
        ("fmi2EnterInitializationMode", ".x........"),
        ("fmi2ExitInitializationMode", "..x......."),
        ("fmi2Terminate", "...x.x...."),
        ("fmi2Reset", ".xxx.xxxx."),
        ("fmi2GetReal", "..xx.xxxx."),
        ("fmi2GetInteger", "..xx.xxxx."),
        ("fmi2GetBoolean", "..xx.xxxx."),
        ("fmi2GetString", "..xx.xxxx."),
        ("fmi2SetReal", ".xxx......"),
        ("fmi2SetInteger", ".xxx......"),
        ("fmi2SetBoolean", ".xxx......"),
        ("fmi2SetString", ".xxx......"),
        ("fmi2GetFMUstate", ".xxx.xxxx."),
        ("fmi2SetFMUstate", ".xxx.xxxx."),
        ("fmi2FreeFMUstate", ".xxx.xxxx."),
        ("fmi2SerializedFMUstateSize", ".xxx.xxxx."),
        ("fmi2SerializeFMUstate", ".xxx.xxxx."),
        ("fmi2DeSerializeFMUstate", ".xxx.xxxx."),
        ("fmi2GetDirectionalDerivative", "..xx.xxxx."),
        ("fmi2SetRealInputDerivatives", ".xxx......"),
        ("fmi2GetRealOutputDerivatives", "...x.xxxx."),
        ("fmi2DoStep", "...x......"),
        ("fmi2CancelStep", "....x....."),
        ("fmi2GetStatus", "...xxx.x.."),
        ("fmi2GetRealStatus", "...xxx.x.."),
        ("fmi2GetIntegerStatus", "...xxx.x.."),
        ("fmi2GetBooleanStatus", "...xxx.x.."),
        ("fmi2GetStringStatus", "...xxx.x.."),
    ];

    #[test]
    fn table_is_the_fmi_2_0_co_simulation_table() {
        for (row, (name, marks)) in TABLE.iter().zip(SPEC) {
            assert_eq!(row.name, name);
            for (state, mark) in State::ALL.into_iter().zip(marks.chars()) {
                assert_eq!(
                    row.allowed.contains(state),
                    mark == 'x',
                    "{name} in {state}"
                );
            }
        }
    }

    #[test]
    fn table_agrees_with_the_fmi_2_0_co_simulation_state_machine() {
        // Spot checks against FMI 2.0.4 section 4.2.4 (one per kind of row).
        assert!(Function::DoStep.allowed_in(State::StepComplete));
        assert!(!Function::DoStep.allowed_in(State::Error));
        assert!(!Function::GetReal.allowed_in(State::Instantiated));
        assert!(Function::GetReal.allowed_in(State::Error));
        assert!(Function::SetReal.allowed_in(State::Instantiated));
        assert!(!Function::SetReal.allowed_in(State::Terminated));
        assert!(Function::Reset.allowed_in(State::Error));
        assert!(!Function::Reset.allowed_in(State::Fatal));
        assert!(Function::FreeInstance.allowed_in(State::Fatal));
        assert!(!Function::FreeInstance.allowed_in(State::StepInProgress));
        assert!(Function::Terminate.allowed_in(State::StepFailed));
        assert!(!Function::Terminate.allowed_in(State::InitializationMode));
        assert!(!Function::GetStatus.allowed_in(State::Error));
        assert!(Function::SetFMUstate.allowed_in(State::Error));
        assert!(!Function::SetDebugLogging.allowed_in(State::Fatal));
        for state in State::ALL {
            assert_eq!(
                Function::FreeInstance.allowed_in(state),
                state != State::StartAndEnd && state != State::StepInProgress
            );
        }
        // Only FreeInstance is accepted in Fatal, among the functions taking an instance.
        for row in TABLE.iter().filter(|row| row.takes_instance) {
            assert_eq!(
                row.allowed.contains(State::Fatal),
                row.function == Function::FreeInstance,
                "{}",
                row.name
            );
        }
        assert_eq!(Function::all().count(), 34);
        assert!(TABLE.iter().all(|row| row.name.starts_with("fmi2")));
    }
}
