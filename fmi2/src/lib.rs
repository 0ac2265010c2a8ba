#![doc = include_str!("../README.md")]
#![allow(unsafe_code)]

pub mod ffi;
pub mod fmu_state;
pub mod guid;
mod instance;
pub mod logger;
pub mod model;
mod panic;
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
