//! The FMI 3.0 Co-Simulation calling sequence, in one table.
//!
//! [`TABLE`] holds, for every function of `fmi3Functions.h`, the set of states it may be called
//! in (FMI 3.0, section 2.3 "State Machine and Semantics" and section 4.2 "State Machine for
//! Co-Simulation"). Every entry point checks it first: an illegal call returns `fmi3Error`,
//! logs `"fmi3X: illegal call in state Y"` and, as every fmi3Error does, moves the instance to
//! Terminated. The conformance suite derives its illegal calls from the same table.
//!
//! Transitions (made by the functions themselves, in `instance.rs`):
//!
//! | from | call | to |
//! | --- | --- | --- |
//! | StartAndEnd | fmi3InstantiateCoSimulation | Instantiated |
//! | Instantiated | fmi3EnterInitializationMode | InitializationMode |
//! | InitializationMode | fmi3ExitInitializationMode | StepMode, or EventMode when instantiated with eventModeUsed |
//! | StepMode | fmi3EnterEventMode (eventModeUsed only) | EventMode |
//! | EventMode | fmi3EnterStepMode | StepMode |
//! | EventMode, StepMode | fmi3Terminate | Terminated |
//! | any state of the super state FMU State Setable | a call that returns fmi3Error | Terminated (keeping the last good outputs) |
//! | any state of FMU State Setable | fmi3Reset | Instantiated |
//! | any state of FMU State Setable | fmi3SetFMUState(s) | the state `s` was taken in |
//! | any | a panic caught at the boundary | Fatal |
//! | any state of FMU State Setable, Fatal | fmi3FreeInstance | StartAndEnd |
//!
//! The super state FMU State Setable is every state from Instantiated to Terminated. This FMU has
//! no structural parameters, clocks or intermediate updates, so ConfigurationMode,
//! ReconfigurationMode and IntermediateUpdateMode are never entered; they are in the table so
//! that it is the whole Co-Simulation table. The Model Exchange and Scheduled Execution
//! functions are allowed in no state of a Co-Simulation instance. Fatal accepts only
//! fmi3FreeInstance (FMI 3.0 leaves the super state on fmi3Fatal; a host must still be able to
//! release the instance).

use serde::{Deserialize, Serialize};

/// A state of the FMI 3.0 Co-Simulation state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum State {
    /// No instance (before instantiation, after fmi3FreeInstance).
    StartAndEnd,
    Instantiated,
    /// Setting structural parameters (never entered: there are none).
    ConfigurationMode,
    InitializationMode,
    /// The controller's feedthrough: inputs set, outputs computed at the current time.
    EventMode,
    StepMode,
    /// Inside an intermediate-update callback (never entered: there is none).
    IntermediateUpdateMode,
    /// Setting tunable structural parameters (never entered: there are none).
    ReconfigurationMode,
    Terminated,
    /// Terminated because a call returned fmi3Error: the same row of the table as Terminated,
    /// but the outputs keep their last good values instead of being computed again.
    TerminatedByError,
    /// A panic was caught: only fmi3FreeInstance is accepted.
    Fatal,
}

impl State {
    /// Every state of the FMI table, in its order (TerminatedByError shares Terminated's row).
    pub const ALL: [State; 10] = [
        State::StartAndEnd,
        State::Instantiated,
        State::ConfigurationMode,
        State::InitializationMode,
        State::EventMode,
        State::StepMode,
        State::IntermediateUpdateMode,
        State::ReconfigurationMode,
        State::Terminated,
        State::Fatal,
    ];

    /// The name used in log messages.
    pub const fn name(self) -> &'static str {
        match self {
            State::StartAndEnd => "StartAndEnd",
            State::Instantiated => "Instantiated",
            State::ConfigurationMode => "ConfigurationMode",
            State::InitializationMode => "InitializationMode",
            State::EventMode => "EventMode",
            State::StepMode => "StepMode",
            State::IntermediateUpdateMode => "IntermediateUpdateMode",
            State::ReconfigurationMode => "ReconfigurationMode",
            State::Terminated | State::TerminatedByError => "Terminated",
            State::Fatal => "Fatal",
        }
    }

    /// Whether the state is in the super state FMU State Setable (Instantiated to Terminated),
    /// where an fmi3Error leads to Terminated.
    pub const fn is_setable(self) -> bool {
        !matches!(self, State::StartAndEnd | State::Fatal)
    }

    const fn bit(self) -> u16 {
        let column = match self {
            State::TerminatedByError => State::Terminated,
            other => other,
        };
        1 << (column as u16)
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

/// Every function of `fmi3Functions.h`, in the header's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function {
    GetVersion,
    SetDebugLogging,
    InstantiateModelExchange,
    InstantiateCoSimulation,
    InstantiateScheduledExecution,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat32,
    GetFloat64,
    GetInt8,
    GetUInt8,
    GetInt16,
    GetUInt16,
    GetInt32,
    GetUInt32,
    GetInt64,
    GetUInt64,
    GetBoolean,
    GetString,
    GetBinary,
    GetClock,
    SetFloat32,
    SetFloat64,
    SetInt8,
    SetUInt8,
    SetInt16,
    SetUInt16,
    SetInt32,
    SetUInt32,
    SetInt64,
    SetUInt64,
    SetBoolean,
    SetString,
    SetBinary,
    SetClock,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetShiftDecimal,
    GetShiftFraction,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    ActivateModelPartition,
}

/// One row of the calling-sequence table.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    pub function: Function,
    /// The C name, `fmi3DoStep`.
    pub name: &'static str,
    /// The states the function may be called in.
    pub allowed: States,
    /// Whether the function takes an instance (`fmi3Instance`) argument.
    pub takes_instance: bool,
}

use State::{
    ConfigurationMode as Configuration, EventMode as Event, Fatal, InitializationMode as Init,
    Instantiated, IntermediateUpdateMode as IntermediateUpdate,
    ReconfigurationMode as Reconfiguration, StartAndEnd, StepMode as Step, Terminated,
};

const EVERY_STATE: States = States::of(&State::ALL);
const START: States = States::of(&[StartAndEnd]);
/// The super state FMU State Setable.
const SETABLE: States = States::of(&[
    Instantiated,
    Configuration,
    Init,
    Event,
    Step,
    IntermediateUpdate,
    Reconfiguration,
    Terminated,
]);
const SETABLE_OR_FATAL: States = SETABLE.union(States::of(&[Fatal]));
const GET: States = States::of(&[
    Configuration,
    Init,
    Event,
    Step,
    IntermediateUpdate,
    Reconfiguration,
    Terminated,
]);
const SET: States = States::of(&[
    Instantiated,
    Configuration,
    Init,
    Event,
    Step,
    IntermediateUpdate,
    Reconfiguration,
]);
const DERIVATIVES: States = States::of(&[Init, Event, Step, Terminated]);
const CLOCK_TIMING: States = States::of(&[Init, Event]);
const NONE: States = States::NONE;

const fn row(function: Function, name: &'static str, allowed: States) -> Row {
    Row {
        function,
        name,
        allowed,
        takes_instance: true,
    }
}

/// The calling-sequence table: one row per function, in the order of [`Function`].
pub const TABLE: [Row; 75] = [
    Row {
        function: Function::GetVersion,
        name: "fmi3GetVersion",
        allowed: EVERY_STATE,
        takes_instance: false,
    },
    row(Function::SetDebugLogging, "fmi3SetDebugLogging", SETABLE),
    Row {
        function: Function::InstantiateModelExchange,
        name: "fmi3InstantiateModelExchange",
        allowed: START,
        takes_instance: false,
    },
    Row {
        function: Function::InstantiateCoSimulation,
        name: "fmi3InstantiateCoSimulation",
        allowed: START,
        takes_instance: false,
    },
    Row {
        function: Function::InstantiateScheduledExecution,
        name: "fmi3InstantiateScheduledExecution",
        allowed: START,
        takes_instance: false,
    },
    row(Function::FreeInstance, "fmi3FreeInstance", SETABLE_OR_FATAL),
    row(
        Function::EnterInitializationMode,
        "fmi3EnterInitializationMode",
        States::of(&[Instantiated]),
    ),
    row(
        Function::ExitInitializationMode,
        "fmi3ExitInitializationMode",
        States::of(&[Init]),
    ),
    row(
        Function::EnterEventMode,
        "fmi3EnterEventMode",
        States::of(&[Step]),
    ),
    row(
        Function::Terminate,
        "fmi3Terminate",
        States::of(&[Event, Step]),
    ),
    row(Function::Reset, "fmi3Reset", SETABLE),
    row(Function::GetFloat32, "fmi3GetFloat32", GET),
    row(Function::GetFloat64, "fmi3GetFloat64", GET),
    row(Function::GetInt8, "fmi3GetInt8", GET),
    row(Function::GetUInt8, "fmi3GetUInt8", GET),
    row(Function::GetInt16, "fmi3GetInt16", GET),
    row(Function::GetUInt16, "fmi3GetUInt16", GET),
    row(Function::GetInt32, "fmi3GetInt32", GET),
    row(Function::GetUInt32, "fmi3GetUInt32", GET),
    row(Function::GetInt64, "fmi3GetInt64", GET),
    row(Function::GetUInt64, "fmi3GetUInt64", GET),
    row(Function::GetBoolean, "fmi3GetBoolean", GET),
    row(Function::GetString, "fmi3GetString", GET),
    row(Function::GetBinary, "fmi3GetBinary", GET),
    row(Function::GetClock, "fmi3GetClock", States::of(&[Event])),
    row(Function::SetFloat32, "fmi3SetFloat32", SET),
    row(Function::SetFloat64, "fmi3SetFloat64", SET),
    row(Function::SetInt8, "fmi3SetInt8", SET),
    row(Function::SetUInt8, "fmi3SetUInt8", SET),
    row(Function::SetInt16, "fmi3SetInt16", SET),
    row(Function::SetUInt16, "fmi3SetUInt16", SET),
    row(Function::SetInt32, "fmi3SetInt32", SET),
    row(Function::SetUInt32, "fmi3SetUInt32", SET),
    row(Function::SetInt64, "fmi3SetInt64", SET),
    row(Function::SetUInt64, "fmi3SetUInt64", SET),
    row(Function::SetBoolean, "fmi3SetBoolean", SET),
    row(Function::SetString, "fmi3SetString", SET),
    row(Function::SetBinary, "fmi3SetBinary", SET),
    row(Function::SetClock, "fmi3SetClock", States::of(&[Event])),
    row(
        Function::GetNumberOfVariableDependencies,
        "fmi3GetNumberOfVariableDependencies",
        SETABLE,
    ),
    row(
        Function::GetVariableDependencies,
        "fmi3GetVariableDependencies",
        SETABLE,
    ),
    row(Function::GetFMUState, "fmi3GetFMUState", SETABLE),
    row(Function::SetFMUState, "fmi3SetFMUState", SETABLE),
    row(Function::FreeFMUState, "fmi3FreeFMUState", SETABLE),
    row(
        Function::SerializedFMUStateSize,
        "fmi3SerializedFMUStateSize",
        SETABLE,
    ),
    row(
        Function::SerializeFMUState,
        "fmi3SerializeFMUState",
        SETABLE,
    ),
    row(
        Function::DeserializeFMUState,
        "fmi3DeserializeFMUState",
        SETABLE,
    ),
    row(
        Function::GetDirectionalDerivative,
        "fmi3GetDirectionalDerivative",
        DERIVATIVES,
    ),
    row(
        Function::GetAdjointDerivative,
        "fmi3GetAdjointDerivative",
        DERIVATIVES,
    ),
    row(
        Function::EnterConfigurationMode,
        "fmi3EnterConfigurationMode",
        States::of(&[Instantiated, Event, Step]),
    ),
    row(
        Function::ExitConfigurationMode,
        "fmi3ExitConfigurationMode",
        States::of(&[Configuration, Reconfiguration]),
    ),
    row(
        Function::GetIntervalDecimal,
        "fmi3GetIntervalDecimal",
        CLOCK_TIMING,
    ),
    row(
        Function::GetIntervalFraction,
        "fmi3GetIntervalFraction",
        CLOCK_TIMING,
    ),
    row(
        Function::GetShiftDecimal,
        "fmi3GetShiftDecimal",
        CLOCK_TIMING,
    ),
    row(
        Function::GetShiftFraction,
        "fmi3GetShiftFraction",
        CLOCK_TIMING,
    ),
    row(
        Function::SetIntervalDecimal,
        "fmi3SetIntervalDecimal",
        CLOCK_TIMING,
    ),
    row(
        Function::SetIntervalFraction,
        "fmi3SetIntervalFraction",
        CLOCK_TIMING,
    ),
    row(
        Function::SetShiftDecimal,
        "fmi3SetShiftDecimal",
        CLOCK_TIMING,
    ),
    row(
        Function::SetShiftFraction,
        "fmi3SetShiftFraction",
        CLOCK_TIMING,
    ),
    row(
        Function::EvaluateDiscreteStates,
        "fmi3EvaluateDiscreteStates",
        States::of(&[Event]),
    ),
    row(
        Function::UpdateDiscreteStates,
        "fmi3UpdateDiscreteStates",
        States::of(&[Event]),
    ),
    row(
        Function::EnterContinuousTimeMode,
        "fmi3EnterContinuousTimeMode",
        NONE,
    ),
    row(
        Function::CompletedIntegratorStep,
        "fmi3CompletedIntegratorStep",
        NONE,
    ),
    row(Function::SetTime, "fmi3SetTime", NONE),
    row(
        Function::SetContinuousStates,
        "fmi3SetContinuousStates",
        NONE,
    ),
    row(
        Function::GetContinuousStateDerivatives,
        "fmi3GetContinuousStateDerivatives",
        NONE,
    ),
    row(Function::GetEventIndicators, "fmi3GetEventIndicators", NONE),
    row(
        Function::GetContinuousStates,
        "fmi3GetContinuousStates",
        NONE,
    ),
    row(
        Function::GetNominalsOfContinuousStates,
        "fmi3GetNominalsOfContinuousStates",
        NONE,
    ),
    row(
        Function::GetNumberOfEventIndicators,
        "fmi3GetNumberOfEventIndicators",
        NONE,
    ),
    row(
        Function::GetNumberOfContinuousStates,
        "fmi3GetNumberOfContinuousStates",
        NONE,
    ),
    row(
        Function::EnterStepMode,
        "fmi3EnterStepMode",
        States::of(&[Event]),
    ),
    row(
        Function::GetOutputDerivatives,
        "fmi3GetOutputDerivatives",
        States::of(&[Step, IntermediateUpdate, Terminated]),
    ),
    row(Function::DoStep, "fmi3DoStep", States::of(&[Step])),
    row(
        Function::ActivateModelPartition,
        "fmi3ActivateModelPartition",
        NONE,
    ),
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

    /// The C name, `fmi3DoStep`.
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

    /// FMI 3.0 sections 2.3 and 4.2, written out independently of [`TABLE`]: one row per
    /// function of `fmi3Functions.h` in its order, one column per state in the order of
    /// [`State::ALL`] (StartAndEnd, Instantiated, ConfigurationMode, InitializationMode,
    /// EventMode, StepMode, IntermediateUpdateMode, ReconfigurationMode, Terminated, Fatal).
    /// Deviation: fmi3FreeInstance in Fatal. Model Exchange and Scheduled Execution functions:
    /// no state of a Co-Simulation instance.
    const SPEC: [(&str, &str); 75] = [
        ("fmi3GetVersion", "xxxxxxxxxx"),
        ("fmi3SetDebugLogging", ".xxxxxxxx."),
        ("fmi3InstantiateModelExchange", "x........."),
        ("fmi3InstantiateCoSimulation", "x........."),
        ("fmi3InstantiateScheduledExecution", "x........."),
        ("fmi3FreeInstance", ".xxxxxxxxx"),
        ("fmi3EnterInitializationMode", ".x........"),
        ("fmi3ExitInitializationMode", "...x......"),
        ("fmi3EnterEventMode", ".....x...."),
        ("fmi3Terminate", "....xx...."),
        ("fmi3Reset", ".xxxxxxxx."),
        ("fmi3GetFloat32", "..xxxxxxx."),
        ("fmi3GetFloat64", "..xxxxxxx."),
        ("fmi3GetInt8", "..xxxxxxx."),
        ("fmi3GetUInt8", "..xxxxxxx."),
        ("fmi3GetInt16", "..xxxxxxx."),
        ("fmi3GetUInt16", "..xxxxxxx."),
        ("fmi3GetInt32", "..xxxxxxx."),
        ("fmi3GetUInt32", "..xxxxxxx."),
        ("fmi3GetInt64", "..xxxxxxx."),
        ("fmi3GetUInt64", "..xxxxxxx."),
        ("fmi3GetBoolean", "..xxxxxxx."),
        ("fmi3GetString", "..xxxxxxx."),
        ("fmi3GetBinary", "..xxxxxxx."),
        ("fmi3GetClock", "....x....."),
        ("fmi3SetFloat32", ".xxxxxxx.."),
        ("fmi3SetFloat64", ".xxxxxxx.."),
        ("fmi3SetInt8", ".xxxxxxx.."),
        ("fmi3SetUInt8", ".xxxxxxx.."),
        ("fmi3SetInt16", ".xxxxxxx.."),
        ("fmi3SetUInt16", ".xxxxxxx.."),
        ("fmi3SetInt32", ".xxxxxxx.."),
        ("fmi3SetUInt32", ".xxxxxxx.."),
        ("fmi3SetInt64", ".xxxxxxx.."),
        ("fmi3SetUInt64", ".xxxxxxx.."),
        ("fmi3SetBoolean", ".xxxxxxx.."),
        ("fmi3SetString", ".xxxxxxx.."),
        ("fmi3SetBinary", ".xxxxxxx.."),
        ("fmi3SetClock", "....x....."),
        ("fmi3GetNumberOfVariableDependencies", ".xxxxxxxx."),
        ("fmi3GetVariableDependencies", ".xxxxxxxx."),
        ("fmi3GetFMUState", ".xxxxxxxx."),
        ("fmi3SetFMUState", ".xxxxxxxx."),
        ("fmi3FreeFMUState", ".xxxxxxxx."),
        ("fmi3SerializedFMUStateSize", ".xxxxxxxx."),
        ("fmi3SerializeFMUState", ".xxxxxxxx."),
        ("fmi3DeserializeFMUState", ".xxxxxxxx."),
        ("fmi3GetDirectionalDerivative", "...xxx..x."),
        ("fmi3GetAdjointDerivative", "...xxx..x."),
        ("fmi3EnterConfigurationMode", ".x..xx...."),
        ("fmi3ExitConfigurationMode", "..x....x.."),
        ("fmi3GetIntervalDecimal", "...xx....."),
        ("fmi3GetIntervalFraction", "...xx....."),
        ("fmi3GetShiftDecimal", "...xx....."),
        ("fmi3GetShiftFraction", "...xx....."),
        ("fmi3SetIntervalDecimal", "...xx....."),
        ("fmi3SetIntervalFraction", "...xx....."),
        ("fmi3SetShiftDecimal", "...xx....."),
        ("fmi3SetShiftFraction", "...xx....."),
        ("fmi3EvaluateDiscreteStates", "....x....."),
        ("fmi3UpdateDiscreteStates", "....x....."),
        ("fmi3EnterContinuousTimeMode", ".........."),
        ("fmi3CompletedIntegratorStep", ".........."),
        ("fmi3SetTime", ".........."),
        ("fmi3SetContinuousStates", ".........."),
        ("fmi3GetContinuousStateDerivatives", ".........."),
        ("fmi3GetEventIndicators", ".........."),
        ("fmi3GetContinuousStates", ".........."),
        ("fmi3GetNominalsOfContinuousStates", ".........."),
        ("fmi3GetNumberOfEventIndicators", ".........."),
        ("fmi3GetNumberOfContinuousStates", ".........."),
        ("fmi3EnterStepMode", "....x....."),
        ("fmi3GetOutputDerivatives", ".....xx.x."),
        ("fmi3DoStep", ".....x...."),
        ("fmi3ActivateModelPartition", ".........."),
    ];

    #[test]
    fn table_is_the_fmi_3_0_co_simulation_table() {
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
    fn terminated_by_error_shares_the_row_of_terminated() {
        for row in &TABLE {
            assert_eq!(
                row.allowed.contains(State::TerminatedByError),
                row.allowed.contains(State::Terminated),
                "{}",
                row.name
            );
        }
        assert_eq!(State::TerminatedByError.name(), "Terminated");
    }

    #[test]
    fn only_free_instance_in_fatal_and_75_functions() {
        for row in TABLE.iter().filter(|row| row.takes_instance) {
            assert_eq!(
                row.allowed.contains(State::Fatal),
                row.function == Function::FreeInstance,
                "{}",
                row.name
            );
        }
        assert_eq!(Function::all().count(), 75);
        assert!(TABLE.iter().all(|row| row.name.starts_with("fmi3")));
    }
}
