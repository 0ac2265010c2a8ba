//! FMI 2.0 Co-Simulation runtime: the one crate of the project with `unsafe`.
#![allow(unsafe_code)]

pub mod model;

pub use model::{FmuModel, ModelError, Phase};
pub use model_description;
