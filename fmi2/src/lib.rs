#![doc = include_str!("../README.md")]
#![allow(unsafe_code)]

pub mod ffi;
pub mod guid;
mod instance;
pub mod logger;
#[cfg(test)]
mod real_slots_agree;
pub mod state;
pub mod status;
mod values;

pub use fmi_sys;
pub use fmu_runtime;
pub use guid::guid;
pub use model_description;
pub use model_description::{FmuModel, ModelError, Phase};
pub use state::{Function, State};
pub use status::Status;
