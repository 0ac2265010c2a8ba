//! The vocabulary of the FMUs, free of any FMI binding and of `unsafe`: the variable table each
//! FMU is built on (its one source of truth), the model trait the runtimes serve, the rules
//! and parameter errors, and everything written from a table: the FMI 2.0 and FMI 3.0
//! descriptions with their GUID and instantiation token, the lint, and the documentation page.

pub mod documentation;
pub mod fmi2;
pub mod fmi3;
pub mod guid;
pub mod lint;
pub mod model;
pub mod parameter;
pub mod rule;
pub mod table;
pub mod units;
pub mod variable;
pub mod xml;

/// Spaces per indentation level, in the descriptions and the documentation.
const INDENT: usize = 2;

pub use model::{FmuModel, ModelError, Phase};
pub use parameter::{check_rules, first_violation, ParameterError};
pub use rule::Rule;
pub use table::{
    DefaultExperiment, LogCategory, ModelInfo, Terminal, VariableTable, LOG_CATEGORIES,
};
pub use variable::*;
