//! The FMI 2.0 conformance suite: checks any FMI 2.0 Co-Simulation FMU built on the `fmi2`
//! runtime through its exported C functions only, as a master would call them. No FMU links
//! this crate; its importer ([`Api`]) is the one hand-written FMI 2.0 importer of the project.
//!
//! The same suite runs on the toy model of this crate's tests (functions linked into the test
//! binary, [`linked_api!`](crate::linked_api)) and on the packaged plant and controller
//! (`binaries/linux64/<id>.so`, [`Api::load`]):
//!
//! ```ignore
//! use fmi2_conformance::{Api, Subject};
//! let api = Api::load_workspace_fmu("target/fmu/unpacked/binaries/linux64/fmu_plant.so")?;
//! let subject = Subject::from_table(api, guid, plant_fmu::table());
//! fmi2_conformance::run_all(&subject)?; // Err lists every failed check
//! ```
//!
//! The illegal calls are generated from [`fmi2::state::TABLE`]; the variables to set, get and
//! break come from the FMU's variable table. Messages are recorded through a real variadic C
//! logger (`logger.c`), which also checks that every `%` arrives doubled.
//!
//! Checks that need a failed computation or a panic run only when the subject says how to
//! provoke one ([`Subject::provoke_failure`], [`Subject::provoke_panic`]); otherwise they pass
//! trivially and [`skipped`] names them.
//!
//! [`thin`] is the same importer without the suite: a packaged `.fmu` loaded and called through
//! the plain function pointers, safe to use, for masters that measure the FMUs.

#![allow(unsafe_code)]

mod api;
mod checks;
mod recorder;
mod session;
pub mod thin;

pub use api::{Api, Symbols};
pub use checks::{foreign_instance_handles_refused, CHECKS};
pub use recorder::{LogEntry, LogRecorder};
pub use session::{expect, status, Session};

use model_description::{BaseType, Causality, Rule, Value, Variability, VariableTable};

/// What the suite knows of one variable (from the FMU's variable table).
#[derive(Clone, Debug)]
pub struct VariableInfo {
    pub name: String,
    pub vr: u32,
    pub base: BaseType,
    pub causality: Causality,
    pub variability: Variability,
    /// Real: the rule checked at Set.
    pub rule: Rule,
    /// Integer: the inclusive range accepted at Set.
    pub range: (i32, i32),
    /// The value in a fresh instance (Integer and Boolean as f64).
    pub start: f64,
    /// The variable has a setter.
    pub settable: bool,
}

impl VariableInfo {
    /// A valid value that differs from the start value (`None` if there is none at hand).
    pub fn other_value(&self) -> Option<f64> {
        match self.base {
            BaseType::Real => {
                let candidates = [
                    self.start * 1.5,
                    self.start + 1.0,
                    self.start * 0.5,
                    self.start - 1.0,
                ];
                candidates
                    .into_iter()
                    .find(|&v| v != self.start && self.rule.violation(&self.name, v).is_none())
            }
            BaseType::Integer => {
                let start = self.start as i32;
                [start.checked_add(1), start.checked_sub(1)]
                    .into_iter()
                    .flatten()
                    .find(|v| (self.range.0..=self.range.1).contains(v))
                    .map(f64::from)
            }
            BaseType::Boolean => Some(if self.start != 0.0 { 0.0 } else { 1.0 }),
        }
    }
}

/// A provoker: takes a session in StepComplete and leaves its instance in the Error state
/// (failed computation) or the Fatal state (panic), returning `Err` if it could not.
pub type Provoker = fn(&mut Session<'_>) -> Result<(), String>;

/// The FMU under test.
pub struct Subject {
    pub api: Api,
    /// The GUID of its modelDescription.xml.
    pub guid: String,
    pub model_identifier: String,
    pub variables: Vec<VariableInfo>,
    /// Communication step of the runs (the DefaultExperiment stepSize).
    pub step_size: f64,
    /// Steps per comparison run.
    pub steps: usize,
    pub provoke_failure: Option<Provoker>,
    pub provoke_panic: Option<Provoker>,
}

impl Subject {
    /// The subject described by the FMU's variable table.
    pub fn from_table<M>(api: Api, guid: impl Into<String>, table: &VariableTable<M>) -> Subject {
        let fresh = (table.default_instance)();
        let variables = table
            .fmi2()
            .scalars()
            .iter()
            .map(|scalar| {
                let variable = &table.variables()[scalar.variable];
                let element = scalar.element;
                let (rule, range, start) = match &variable.value {
                    Value::Real { rule, access, .. } => {
                        (rule.of(element), (0, 0), (access.get)(&fresh, element))
                    }
                    Value::Integer { min, max, access } => {
                        let narrow = |value: i64| i32::try_from(value).unwrap_or(i32::MAX);
                        (
                            Rule::Finite,
                            (narrow(*min), narrow(*max)),
                            (access.get)(&fresh, element) as f64,
                        )
                    }
                    Value::Enumeration {
                        declared_type,
                        access,
                    } => {
                        let (min, max) = declared_type.range();
                        let narrow = |value: i64| i32::try_from(value).unwrap_or(i32::MAX);
                        (
                            Rule::Finite,
                            (narrow(min), narrow(max)),
                            (access.get)(&fresh, element) as f64,
                        )
                    }
                    Value::Boolean { access } => (
                        Rule::Finite,
                        (0, 1),
                        f64::from(u8::from((access.get)(&fresh, element))),
                    ),
                };
                VariableInfo {
                    name: scalar.name.clone(),
                    vr: scalar.value_reference,
                    base: scalar.base_type,
                    causality: variable.causality,
                    variability: variable.variability,
                    rule,
                    range,
                    start,
                    settable: variable.value.has_setter(),
                }
            })
            .collect();
        Subject {
            api,
            guid: guid.into(),
            model_identifier: table.info.model_identifier.to_owned(),
            variables,
            step_size: table.info.default_experiment.step_size,
            steps: 20,
            provoke_failure: None,
            provoke_panic: None,
        }
    }

    /// The value references of base type `base` whose variable satisfies `keep`.
    pub fn vrs(&self, base: BaseType, keep: impl Fn(&VariableInfo) -> bool) -> Vec<u32> {
        self.variables
            .iter()
            .filter(|v| v.base == base && keep(v))
            .map(|v| v.vr)
            .collect()
    }

    /// One value reference past the largest of base type `base` (0 when there is none).
    pub fn unknown_vr(&self, base: BaseType) -> u32 {
        self.variables
            .iter()
            .filter(|v| v.base == base)
            .map(|v| v.vr.saturating_add(1))
            .max()
            .unwrap_or(0)
    }
}

/// One check of the suite.
pub type Check = fn(&Subject) -> Result<(), String>;

/// Runs every check of [`CHECKS`]; `Err` lists each failed one with its reason.
pub fn run_all(subject: &Subject) -> Result<(), String> {
    let failures: Vec<String> = CHECKS
        .iter()
        .filter_map(|(name, check)| check(subject).err().map(|e| format!("{name}: {e}")))
        .collect();
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n\n"))
    }
}

/// The checks that pass trivially for this subject (no provoker for them).
pub fn skipped(subject: &Subject) -> Vec<&'static str> {
    let mut names = Vec::new();
    if subject.provoke_failure.is_none() {
        names.push("failed_computation_enters_error_state");
        names.push("illegal_calls_from_the_table (state Error)");
    }
    if subject.provoke_panic.is_none() {
        names.push("panic_is_fatal_and_contained");
        names.push("illegal_calls_from_the_table (state Fatal)");
    }
    names
}
