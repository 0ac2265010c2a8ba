//! What the FMI 2.0 and FMI 3.0 runtimes share, written once: the instance logic (experiment,
//! lazy outputs, set rules, the transactional step, FMU states and their serialized format),
//! the registry of live instances, the panic boundary, the checks of C arguments, the time
//! rule, the log categories, and the two kinds of failure.
#![allow(unsafe_code)]

pub mod c_args;
pub mod engine;
pub mod entry;
pub mod fault;
pub mod fmu_state;
pub mod fmu_states;
pub mod guard;
pub mod identity;
pub mod log;
pub mod registry;
pub mod time_rule;

pub use engine::{Core, Mode, ValueKind};
pub use fault::{refused, Fault};
pub use fmu_states::FmuStates;
