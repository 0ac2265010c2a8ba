//! FMI 2.0 Co-Simulation runtime: the one crate of the project with `unsafe`.
//!
//! An FMU is a cdylib crate whose whole FMI side is one line:
//!
//! ```ignore
//! fmi2::export_fmu!(plant_model::fmu::PlantFmu);
//! ```
//!
//! The model type implements [`FmuModel`] (its variable table, `exit_initialization`,
//! `update_outputs`, `do_step`); everything FMI lives here:
//!
//! - [`ffi`]: the [`export_fmu!`] macro emits one thin `#[no_mangle] extern "C"` shim per
//!   FMI 2.0 common and Co-Simulation function, each checked at compile time against the
//!   `fmi-sys` typedef and forwarding to a generic function of [`ffi`], compiled once per model.
//!   That function NULL-checks the instance, runs inside `catch_unwind` (a panic is `fmi2Fatal`,
//!   poisons the instance and is logged), checks the calling sequence against the one table of
//!   [`state`], then calls the safe logic of `instance`.
//! - [`state`]: the FMI 2.0 CS calling-sequence table (allowed-state mask per function).
//! - `instance`: lifecycle, time rule, set rules, lazy outputs, transactional steps, FMU states.
//! - [`logger`]: logging through the FMI callback only, with categories and `%` escaping.
//! - [`fmu_state`]: the serialized FMU state (magic, version, GUID, length, CRC-32, JSON).
//! - [`guid()`]: the GUID the instance checks at `fmi2Instantiate`.
//! - `conformance` (feature `conformance`): the runtime conformance suite, runnable against
//!   any FMU built on this runtime, linked in or loaded from a `.so`.
#![allow(unsafe_code)]

pub mod ffi;
pub mod fmu_state;
pub mod guid;
mod instance;
pub mod logger;
pub mod model;
pub mod state;
pub mod status;

#[cfg(feature = "conformance")]
pub mod conformance;

pub use fmi_sys;
pub use guid::guid;
pub use model::{FmuModel, ModelError, Phase};
pub use model_description;
pub use state::{Function, State};
pub use status::Status;
