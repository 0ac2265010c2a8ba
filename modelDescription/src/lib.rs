//! FMI 2.0 model-description vocabulary for the two FMUs: units, the variable table each FMU is
//! built on (its one source of truth), the `modelDescription.xml` writer and the GUID.
//!
//! This crate exports no `fmi2*` symbol, so the packager can depend on both FMUs' tables.

pub mod units;
pub mod variables;
pub mod writer;

pub use variables::*;
