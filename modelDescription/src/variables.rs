//! The variable table: the one source of truth for an FMU's variables.
//!
//! Each FMU builds one [`VariableTable`] over its data type `M`. The same table gives the value
//! references, the accessors the runtime uses for fmi2Get*/fmi2Set*, the start values (read off
//! `M::default()`, so they cannot disagree with what a fresh instance holds), the per-variable
//! value rules checked at Set, and everything `modelDescription.xml` says about a variable.

use crate::units::{JointUnits, Unit};

/// `causality` of FMI 2.0 (the ones these FMUs use).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

/// `variability` of FMI 2.0 (the ones these FMUs use).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Set before ExitInitializationMode only.
    Fixed,
    /// May also be set between steps; takes effect at the next DoStep.
    Tunable,
    Discrete,
    Continuous,
}

/// What values a Real accepts at fmi2SetReal (non-finite values are always refused).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ValueRule {
    /// Any finite value.
    Finite,
    /// `> 0`
    Positive,
    /// `>= 0`
    NonNegative,
    /// `abs(value) < bound`
    AbsBelow(f64),
}

impl ValueRule {
    /// `None` when `value` satisfies the rule, else the rule in words for the error message.
    pub fn violation(self, value: f64) -> Option<String> {
        if !value.is_finite() {
            return Some("must be finite".to_owned());
        }
        match self {
            ValueRule::Finite => None,
            ValueRule::Positive if value > 0.0 => None,
            ValueRule::Positive => Some("must be > 0".to_owned()),
            ValueRule::NonNegative if value >= 0.0 => None,
            ValueRule::NonNegative => Some("must be >= 0".to_owned()),
            ValueRule::AbsBelow(bound) if value.abs() < bound => None,
            ValueRule::AbsBelow(bound) => Some(format!("must satisfy abs(value) < {bound}")),
        }
    }
}

/// What an output depends on, for `<ModelStructure>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dependencies {
    /// `dependencies=""`: a function of the state only (no direct feedthrough).
    Nothing,
    /// Every input of the FMU.
    AllInputs,
    /// The inputs of the variable's own joint: every input whose structured name ends in the
    /// same `[i]` as the output's.
    OwnJointInputs,
}

/// Reads a variable: `get(model, index)`; `index` is the 0-based joint of a per-joint variable
/// and 0 for a scalar.
pub type Getter<M, T> = fn(&M, usize) -> T;
/// Writes a variable: `set(model, index, value)`.
pub type Setter<M, T> = fn(&mut M, usize, T);

/// The typed part of a variable.
pub enum VariableType<M> {
    Real {
        unit: Unit,
        rule: ValueRule,
        get: Getter<M, f64>,
        set: Option<Setter<M, f64>>,
    },
    Integer {
        /// Inclusive range accepted at Set.
        min: i32,
        max: i32,
        get: Getter<M, i32>,
        set: Option<Setter<M, i32>>,
    },
    Boolean {
        get: Getter<M, bool>,
        set: Option<Setter<M, bool>>,
    },
}

/// The FMI 2.0 base type of a variable, used to index the per-type value-reference spaces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
}

/// One scalar variable of `<ModelVariables>`.
pub struct Variable<M> {
    /// Structured name, 1-based per joint: `q[1]`.
    pub name: String,
    /// Value reference, unique within the variable's base type.
    pub value_reference: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub description: String,
    /// Argument passed to the accessors.
    pub index: usize,
    pub dependencies: Dependencies,
    pub value_type: VariableType<M>,
}

impl<M> VariableType<M> {
    pub fn base_type(&self) -> BaseType {
        match self {
            VariableType::Real { .. } => BaseType::Real,
            VariableType::Integer { .. } => BaseType::Integer,
            VariableType::Boolean { .. } => BaseType::Boolean,
        }
    }
}

impl<M> Variable<M> {
    pub fn base_type(&self) -> BaseType {
        self.value_type.base_type()
    }

    /// Parameters and inputs carry a `start` (read off the default instance); outputs do not.
    pub fn has_start(&self) -> bool {
        self.causality != Causality::Output
    }
}

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// What the model description says of the FMU as a whole.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInfo {
    /// `modelIdentifier` = crate name = `binaries/linux64/<id>.so`.
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub default_experiment: DefaultExperiment,
}

/// The FMI log categories both FMUs offer, with their descriptions.
pub const LOG_CATEGORIES: [(&str, &str); 4] = [
    (
        "logStatusError",
        "Calls that return fmi2Error or fmi2Fatal, with the reason",
    ),
    (
        "logStatusWarning",
        "Calls that return fmi2Warning, with the reason",
    ),
    (
        "logEvents",
        "Lifecycle: instantiation, initialization, reset, termination, FMU states",
    ),
    ("logAll", "Every call"),
];

/// The variable table of one FMU over its data type `M`.
pub struct VariableTable<M> {
    pub info: ModelInfo,
    /// A fresh instance: every start value. Reset returns to exactly this.
    pub default_instance: fn() -> M,
    variables: Vec<Variable<M>>,
    /// Per base type: value reference -> position in `variables`.
    by_reference: [Vec<usize>; 3],
}

impl<M> VariableTable<M> {
    pub fn new(info: ModelInfo, default_instance: fn() -> M) -> Self {
        VariableTable {
            info,
            default_instance,
            variables: Vec::new(),
            by_reference: [Vec::new(), Vec::new(), Vec::new()],
        }
    }

    /// Every variable, in `<ModelVariables>` order (the 1-based `ModelStructure` index of
    /// `variables()[k]` is `k + 1`).
    pub fn variables(&self) -> &[Variable<M>] {
        &self.variables
    }

    /// The variable of base type `base` with value reference `vr`, if there is one.
    pub fn lookup(&self, base: BaseType, vr: u32) -> Option<&Variable<M>> {
        let positions = &self.by_reference[base as usize];
        let position = *positions.get(usize::try_from(vr).ok()?)?;
        self.variables.get(position)
    }

    /// Position of the variable named `name`.
    pub fn position_of(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// Adds one scalar Real.
    #[allow(clippy::too_many_arguments)]
    pub fn real(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        unit: Unit,
        description: &str,
        get: Getter<M, f64>,
        set: Option<Setter<M, f64>>,
    ) -> Group<'_, M> {
        let first = self.variables.len();
        self.push(
            name.to_owned(),
            causality,
            variability,
            description,
            0,
            VariableType::Real {
                unit,
                rule: ValueRule::Finite,
                get,
                set,
            },
        );
        self.group(first)
    }

    /// Adds `name[1]`, `name[2]`, `name[3]`: one Real per joint.
    #[allow(clippy::too_many_arguments)]
    pub fn real_per_joint(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        units: JointUnits,
        description: &str,
        get: Getter<M, f64>,
        set: Option<Setter<M, f64>>,
    ) -> Group<'_, M> {
        let first = self.variables.len();
        for (joint, unit) in units.iter().enumerate() {
            self.push(
                format!("{name}[{}]", joint + 1),
                causality,
                variability,
                &format!("{description}, joint {}", joint + 1),
                joint,
                VariableType::Real {
                    unit: *unit,
                    rule: ValueRule::Finite,
                    get,
                    set,
                },
            );
        }
        self.group(first)
    }

    /// Adds one scalar Boolean.
    pub fn boolean(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        description: &str,
        get: Getter<M, bool>,
        set: Option<Setter<M, bool>>,
    ) -> Group<'_, M> {
        let first = self.variables.len();
        self.push(
            name.to_owned(),
            causality,
            variability,
            description,
            0,
            VariableType::Boolean { get, set },
        );
        self.group(first)
    }

    /// Adds one scalar Integer accepting `min..=max` at Set.
    #[allow(clippy::too_many_arguments)]
    pub fn integer(
        &mut self,
        name: &str,
        causality: Causality,
        variability: Variability,
        description: &str,
        range: (i32, i32),
        get: Getter<M, i32>,
        set: Option<Setter<M, i32>>,
    ) -> Group<'_, M> {
        let first = self.variables.len();
        self.push(
            name.to_owned(),
            causality,
            variability,
            description,
            0,
            VariableType::Integer {
                min: range.0,
                max: range.1,
                get,
                set,
            },
        );
        self.group(first)
    }

    fn push(
        &mut self,
        name: String,
        causality: Causality,
        variability: Variability,
        description: &str,
        index: usize,
        value_type: VariableType<M>,
    ) {
        let base = value_type.base_type();
        let references = &mut self.by_reference[base as usize];
        let value_reference = u32::try_from(references.len()).unwrap_or(u32::MAX);
        references.push(self.variables.len());
        let dependencies = match causality {
            Causality::Output => Dependencies::AllInputs,
            _ => Dependencies::Nothing,
        };
        self.variables.push(Variable {
            name,
            value_reference,
            causality,
            variability,
            description: description.to_owned(),
            index,
            dependencies,
            value_type,
        });
    }

    fn group(&mut self, first: usize) -> Group<'_, M> {
        Group {
            variables: &mut self.variables[first..],
        }
    }
}

/// The variables just added, to refine them: `table.real(...).rule(ValueRule::Positive)`.
pub struct Group<'a, M> {
    variables: &'a mut [Variable<M>],
}

impl<M> Group<'_, M> {
    /// The value rule checked at fmi2SetReal (Real variables only).
    pub fn rule(self, new_rule: ValueRule) -> Self {
        for variable in self.variables.iter_mut() {
            if let VariableType::Real { rule, .. } = &mut variable.value_type {
                *rule = new_rule;
            }
        }
        self
    }

    /// What these outputs depend on.
    pub fn depends_on(self, dependencies: Dependencies) -> Self {
        for variable in self.variables.iter_mut() {
            variable.dependencies = dependencies;
        }
        self
    }
}
