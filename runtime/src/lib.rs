//! What the FMI 2.0 and FMI 3.0 runtimes share, written once: the registry of live instances,
//! the panic boundary, the checks of C arguments, the time rule, the format of a serialized FMU
//! state, and the two kinds of failure.
#![allow(unsafe_code)]

pub mod c_args;
pub mod fault;
pub mod fmu_state;
pub mod guard;
pub mod registry;
pub mod time_rule;

pub use fault::{refused, Fault};
