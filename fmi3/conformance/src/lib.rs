//! The FMI 3.0 conformance suite: checks any FMI 3.0 Co-Simulation FMU built on the `fmi3`
//! runtime through its exported C functions only, as a master would call them. No FMU links
//! this crate; its importer ([`Api`]: the 75 functions of `fmi3Functions.h`, typed by the
//! fmi-sys typedefs) is the one hand-written FMI 3.0 importer of the project.
//!
//! The same suite runs on the toy model of this crate's tests (functions linked into the test
//! binary, [`linked_api!`](crate::linked_api)) and on the packaged plant and controller
//! (`binaries/x86_64-linux/<id>.so`, [`Api::load`]):
//!
//! ```ignore
//! use fmi3_conformance::{Api, Subject};
//! let api = Api::load_workspace_fmu("…/binaries/x86_64-linux/fmu_plant.so")?;
//! let subject = Subject::from_table(api, token, plant_fmu::table());
//! fmi3_conformance::run_all(&subject)?; // Err lists every failed check
//! ```
//!
//! The illegal and allowed calls are generated from [`fmi3::state::TABLE`]; the variables to
//! set, get and break come from the FMU's variable table, in its FMI 3.0 view (one value
//! reference per variable, arrays whole, `time` = 0). Messages are recorded through a Rust
//! `fmi3LogMessageCallback` ([`LogRecorder`]), which also checks that every `#` arrives doubled.
//!
//! FMI 3.0 ends a run at every fmi3Error (the instance goes to Terminated), so a check that
//! provokes a refusal brings the instance back (fmi3Reset, fmi3SetFMUState) or uses a new one.
//! The state an instance is in is read without disturbing it ([`Session::reported_state`]).
//!
//! Checks that need a failed computation or a panic run only when the subject says how to
//! provoke one ([`Subject::provoke_failure`], [`Subject::provoke_panic`]); otherwise they pass
//! trivially and [`skipped`] names them. Checks that need Event Mode run on an FMU with
//! `hasEventMode = true`; on one without, they check that Event Mode is refused.
//!
//! [`thin`] is the same importer without the suite: an instance of a subject called through the
//! plain function pointers, safe to use, for masters that measure the FMUs.

#![allow(unsafe_code)]

mod api;
mod calls;
mod checks;
mod recorder;
mod session;
pub mod thin;

pub use api::{Api, Inner, Of, Symbols, NAMES};
pub use calls::{call_benign, Benign};
pub use checks::{
    expected_when_allowed, foreign_instance_handles_refused, reachable, state_after, unsupported,
    CHECKS,
};
pub use recorder::{LogEntry, LogRecorder};
pub use session::{expect, state_named, status, Session, StepResult};

use model_description::{BaseType, Causality, Rule, Value, Variability, VariableTable};

/// What the suite knows of one FMI 3.0 variable (from the FMU's variable table).
#[derive(Clone, Debug)]
pub struct VariableInfo {
    pub name: String,
    pub vr: u32,
    pub base: BaseType,
    /// The FMI 3.0 type its Get/Set functions are named after: Float64, Int64 or Boolean.
    pub type_name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    /// The names of its elements in messages (`q[2]`, `W1[3,2]`, or the name of a scalar).
    pub element_names: Vec<String>,
    /// Float64: the rule of each element, checked at Set.
    pub rules: Vec<Rule>,
    /// Int64: the inclusive range accepted at Set (an enumeration's items are contiguous).
    pub range: (i64, i64),
    /// The value of each element in a fresh instance (Int64 and Boolean as f64).
    pub start: Vec<f64>,
    /// The variable has a setter.
    pub settable: bool,
}

impl VariableInfo {
    /// How many values it holds (1 for a scalar).
    pub fn elements(&self) -> usize {
        self.start.len()
    }

    /// A valid value of element `element` that differs from its start (`None` if there is none
    /// at hand).
    pub fn other_value(&self, element: usize) -> Option<f64> {
        let start = self.start[element];
        match self.base {
            BaseType::Real => {
                let rule = self.rules[element];
                [start * 1.5, start + 1.0, start * 0.5, start - 1.0]
                    .into_iter()
                    .find(|&v| {
                        v != start && rule.violation(&self.element_names[element], v).is_none()
                    })
            }
            BaseType::Integer => {
                let start = start as i64;
                [start.checked_add(1), start.checked_sub(1)]
                    .into_iter()
                    .flatten()
                    .find(|v| (self.range.0..=self.range.1).contains(v))
                    .map(|v| v as f64)
            }
            BaseType::Boolean => Some(if start != 0.0 { 0.0 } else { 1.0 }),
        }
    }

    /// Valid values that differ from the start in every element, when there are.
    pub fn other_values(&self) -> Option<Vec<f64>> {
        (0..self.elements()).map(|e| self.other_value(e)).collect()
    }
}

/// A provoker: takes a session in Step Mode (instantiated with eventModeUsed = false) and leaves
/// its instance Terminated by a failed computation or Fatal by a panic, returning `Err` if it
/// could not.
pub type Provoker = fn(&mut Session<'_>) -> Result<(), String>;

/// The FMU under test.
pub struct Subject {
    pub api: Api,
    /// The instantiationToken of its modelDescription.xml.
    pub token: String,
    pub model_identifier: String,
    pub variables: Vec<VariableInfo>,
    /// `hasEventMode` of its modelDescription.xml.
    pub event_mode: bool,
    /// Communication step of the runs (the DefaultExperiment stepSize).
    pub step_size: f64,
    /// Steps per comparison run.
    pub steps: usize,
    pub provoke_failure: Option<Provoker>,
    pub provoke_panic: Option<Provoker>,
}

impl Subject {
    /// The subject described by the FMU's variable table (its FMI 3.0 view).
    pub fn from_table<M>(api: Api, token: impl Into<String>, table: &VariableTable<M>) -> Subject {
        let fresh = (table.default_instance)();
        let view = table.fmi3();
        let variables = table
            .variables()
            .iter()
            .enumerate()
            .map(|(position, variable)| {
                let n = variable.elements();
                let element_names = (0..n).map(|e| variable.element_name(e)).collect();
                let (type_name, rules, range, start): (_, Vec<Rule>, _, Vec<f64>) =
                    match &variable.value {
                        Value::Real { rule, access, .. } => (
                            "Float64",
                            (0..n).map(|e| rule.of(e)).collect(),
                            (0, 0),
                            (0..n).map(|e| (access.get)(&fresh, e)).collect(),
                        ),
                        Value::Integer { min, max, access } => (
                            "Int64",
                            Vec::new(),
                            (*min, *max),
                            (0..n).map(|e| (access.get)(&fresh, e) as f64).collect(),
                        ),
                        Value::Enumeration {
                            declared_type,
                            access,
                        } => (
                            "Int64",
                            Vec::new(),
                            declared_type.range(),
                            (0..n).map(|e| (access.get)(&fresh, e) as f64).collect(),
                        ),
                        Value::Boolean { access } => (
                            "Boolean",
                            Vec::new(),
                            (0, 1),
                            (0..n)
                                .map(|e| f64::from(u8::from((access.get)(&fresh, e))))
                                .collect(),
                        ),
                    };
                VariableInfo {
                    name: variable.name.to_owned(),
                    vr: view.value_reference(position),
                    base: variable.base_type(),
                    type_name,
                    causality: variable.causality,
                    variability: variable.variability,
                    element_names,
                    rules,
                    range,
                    start,
                    settable: variable.value.has_setter(),
                }
            })
            .collect();
        Subject {
            api,
            token: token.into(),
            model_identifier: table.info.model_identifier.to_owned(),
            variables,
            event_mode: table.info.event_mode,
            step_size: table.info.default_experiment.step_size,
            steps: 20,
            provoke_failure: None,
            provoke_panic: None,
        }
    }

    /// The variables of base type `base` that satisfy `keep`.
    pub fn select(
        &self,
        base: BaseType,
        keep: impl Fn(&VariableInfo) -> bool,
    ) -> Vec<&VariableInfo> {
        self.variables
            .iter()
            .filter(|v| v.base == base && keep(v))
            .collect()
    }

    /// The value references of base type `base` whose variable satisfies `keep`.
    pub fn vrs(&self, base: BaseType, keep: impl Fn(&VariableInfo) -> bool) -> Vec<u32> {
        self.select(base, keep).iter().map(|v| v.vr).collect()
    }

    /// The variable of value reference `vr`.
    pub fn variable(&self, vr: u32) -> Option<&VariableInfo> {
        self.variables.iter().find(|v| v.vr == vr)
    }

    /// The variable named `name`.
    pub fn named(&self, name: &str) -> Option<&VariableInfo> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// How many values `vrs` name (an array counts its elements, `time` and an unknown reference
    /// one each).
    pub fn elements_of(&self, vrs: &[u32]) -> usize {
        vrs.iter()
            .map(|&vr| self.variable(vr).map_or(1, VariableInfo::elements))
            .sum()
    }

    /// One value reference past the largest (FMI 3.0 has one space for all types).
    pub fn unknown_vr(&self) -> u32 {
        self.variables
            .iter()
            .map(|v| v.vr.saturating_add(1))
            .max()
            .unwrap_or(1)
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

/// Runs the check named `name`.
pub fn run_check(subject: &Subject, name: &str) -> Result<(), String> {
    let check = CHECKS
        .iter()
        .find(|(check, _)| *check == name)
        .map(|(_, check)| *check)
        .ok_or_else(|| format!("no check named {name}"))?;
    check(subject)
}

/// The checks that pass trivially for this subject (no provoker for them), or run in their
/// reduced form (no Event Mode: only its refusal is checked).
pub fn skipped(subject: &Subject) -> Vec<&'static str> {
    let mut names = Vec::new();
    if subject.provoke_failure.is_none() {
        names.push("failed_computation_terminates_keeping_the_last_good_values");
        names.push("illegal_calls_from_the_table (Terminated by an error)");
    }
    if subject.provoke_panic.is_none() {
        names.push("panic_is_fatal_and_contained");
        names.push("illegal_calls_from_the_table (state Fatal)");
    }
    if !subject.event_mode {
        names.push("event_mode_feedthrough (no Event Mode: its refusal is checked)");
    }
    names
}
