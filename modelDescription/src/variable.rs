//! One variable of an FMU, as its table declares it: the FMI vocabulary both standards share,
//! with what differs between FMI 2.0 and FMI 3.0 marked on the variable itself.
//!
//! A per-joint quantity is declared once, with [`Shape::Joints`]: FMI 3.0 gives it as one array
//! variable of dimension 3 (`q`), FMI 2.0 as three scalars (`q[1]` … `q[3]`). Units and rules
//! may differ per element, because joint 3 of the arm is prismatic.

use crate::rule::Rule;
use crate::units::Unit;

/// The number of joints of the arm, and so the length of every per-joint variable.
pub const JOINTS: usize = 3;

/// `causality` (the ones these FMUs use). An output carries what it depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Causality {
    Parameter,
    Input,
    Output(OutputDependencies),
}

impl Causality {
    pub fn is_output(self) -> bool {
        matches!(self, Causality::Output(_))
    }

    /// Whether this is an output that may depend directly on an input while stepping (a listed
    /// dependency counts as one: the list is not resolved here).
    pub fn feeds_through(self) -> bool {
        match self {
            Causality::Output(dependencies) => dependencies.stepping != Dependencies::Nothing,
            Causality::Parameter | Causality::Input => false,
        }
    }

    /// The FMI spelling.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output(_) => "output",
        }
    }
}

/// `variability` (the ones these FMUs use).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Set before ExitInitializationMode only.
    Fixed,
    /// May also be set between steps; takes effect at the next step.
    Tunable,
    /// Changes only at communication points (a counter, a flag).
    Discrete,
    Continuous,
}

impl Variability {
    /// The FMI spelling.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// The elements of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Scalar,
    /// One element per joint: an array of [`JOINTS`] in FMI 3.0, `name[1]` … `name[3]` in FMI 2.0.
    Joints,
    /// A `rows × columns` matrix, elements in row-major order (FMI 3.0 only: FMI 2.0 has no
    /// such variables in these FMUs).
    Matrix {
        rows: usize,
        columns: usize,
    },
}

impl Shape {
    /// How many scalar values the variable holds.
    pub const fn elements(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Joints => JOINTS,
            Shape::Matrix { rows, columns } => rows * columns,
        }
    }

    /// The array dimensions (empty for a scalar).
    pub fn dimensions(self) -> Vec<usize> {
        match self {
            Shape::Scalar => Vec::new(),
            Shape::Joints => vec![JOINTS],
            Shape::Matrix { rows, columns } => vec![rows, columns],
        }
    }
}

/// A property that is the same for every element, or given per joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PerElement<T> {
    Same(T),
    Joints([T; JOINTS]),
}

impl<T: Copy + PartialEq> PerElement<T> {
    /// The property of element `element` (0-based).
    #[inline]
    pub fn of(&self, element: usize) -> T {
        match self {
            PerElement::Same(value) => *value,
            PerElement::Joints(values) => values[element.min(JOINTS - 1)],
        }
    }

    /// The common value when every element has the same one.
    pub fn common(&self) -> Option<T> {
        match self {
            PerElement::Same(value) => Some(*value),
            PerElement::Joints(values) => values[1..]
                .iter()
                .all(|value| *value == values[0])
                .then_some(values[0]),
        }
    }
}

/// Reads element `element` of a variable (0 for a scalar).
pub type Getter<M, T> = fn(&M, usize) -> T;
/// Writes element `element` of a variable.
pub type Setter<M, T> = fn(&mut M, usize, T);

/// How the runtime reads and writes a variable's elements in the model's data.
pub struct Access<M: 'static, T: 'static> {
    pub get: Getter<M, T>,
    /// `None` for outputs (computed by the model).
    pub set: Option<Setter<M, T>>,
}

impl<M, T> Access<M, T> {
    /// Read-only access: an output, computed by the model.
    pub const fn read(get: Getter<M, T>) -> Self {
        Access { get, set: None }
    }
}

/// Read-write access to a field of the model's data: `field!(params.m1)` for a scalar,
/// `field!(params.r[i])` for element `i` of an array field. One path for both directions, so
/// the getter and the setter cannot name different fields.
#[macro_export]
macro_rules! field {
    ($($path:ident).+ [i]) => {
        $crate::Access {
            get: |m, i| m.$($path).+[i],
            set: Some(|m, i, v| m.$($path).+[i] = v),
        }
    };
    ($($path:ident).+) => {
        $crate::Access {
            get: |m, _| m.$($path).+,
            set: Some(|m, _, v| m.$($path).+ = v),
        }
    };
}

impl<M, T> Clone for Access<M, T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M, T> Copy for Access<M, T> {}

/// An enumeration: FMI 3.0 declares it as an `<EnumerationType>` and the variable with
/// `<Enumeration declaredType>`; FMI 2.0 writes the variable as an `<Integer>` with the items'
/// range, so the type itself exists in FMI 3.0 only.
#[derive(Debug, PartialEq)]
pub struct EnumerationType {
    pub name: &'static str,
    pub description: &'static str,
    /// `(name, value, description)`, values ascending and contiguous.
    pub items: &'static [(&'static str, i64, &'static str)],
}

impl EnumerationType {
    /// The smallest and largest item value.
    pub fn range(&self) -> (i64, i64) {
        let values = self.items.iter().map(|(_, value, _)| *value);
        let min = values.clone().min().unwrap_or(0);
        let max = values.max().unwrap_or(0);
        (min, max)
    }

    /// The item of `value`, if there is one.
    pub fn item(&self, value: i64) -> Option<&'static str> {
        self.items
            .iter()
            .find(|(_, item, _)| *item == value)
            .map(|(name, _, _)| *name)
    }

    /// The items in words, for messages: `0 (exact_hold), 1 (euler)`.
    pub fn items_text(&self) -> String {
        self.items
            .iter()
            .map(|(name, value, _)| format!("{value} ({name})"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The typed part of a variable.
pub enum Value<M: 'static> {
    Real {
        units: PerElement<Unit>,
        /// The values accepted at Set (non-finite values are always refused).
        rule: PerElement<Rule>,
        access: Access<M, f64>,
    },
    Boolean {
        access: Access<M, bool>,
    },
    /// An integer in `min..=max` (FMI 2.0 Integer, FMI 3.0 Int64).
    Integer {
        min: i64,
        max: i64,
        access: Access<M, i64>,
    },
    /// Accepted at Set: exactly the item values.
    Enumeration {
        declared_type: &'static EnumerationType,
        access: Access<M, i64>,
    },
}

impl<M> Value<M> {
    /// A Real: its units, the rule of its values, and how to read and write it.
    pub const fn real(
        units: PerElement<Unit>,
        rule: PerElement<Rule>,
        access: Access<M, f64>,
    ) -> Self {
        Value::Real {
            units,
            rule,
            access,
        }
    }
}

/// The base type of a value: Real/Float64, Integer/Int64/Enumeration, Boolean.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
}

impl<M> Value<M> {
    pub fn base_type(&self) -> BaseType {
        match self {
            Value::Real { .. } => BaseType::Real,
            Value::Integer { .. } | Value::Enumeration { .. } => BaseType::Integer,
            Value::Boolean { .. } => BaseType::Boolean,
        }
    }

    /// Whether the table gives a setter.
    pub fn has_setter(&self) -> bool {
        match self {
            Value::Real { access, .. } => access.set.is_some(),
            Value::Boolean { access } => access.set.is_some(),
            Value::Integer { access, .. } | Value::Enumeration { access, .. } => {
                access.set.is_some()
            }
        }
    }
}

/// Which standards a variable exists in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Standards {
    Both,
    /// In the FMI 3.0 description and runtime only (e.g. a matrix output).
    Fmi3Only,
}

/// What an output depends on, while stepping (`<Outputs>`) and at initialization
/// (`<InitialUnknowns>`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputDependencies {
    pub stepping: Dependencies,
    pub initial: Dependencies,
}

/// A set of knowns an unknown depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dependencies {
    /// A function of the internal state only (`dependencies=""`).
    Nothing,
    /// Every input of the FMU.
    AllInputs,
    /// The inputs of the output's own joint (element), for a per-joint output.
    SameJointInputs,
    /// The listed variables.
    On(&'static [Dependency]),
}

/// One known an unknown depends on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dependency {
    /// Every element of the variable of this name.
    Whole(&'static str),
    /// The element of the same joint, when both are per-joint variables (else every element).
    SameJoint(&'static str),
}

impl Dependency {
    pub fn variable(self) -> &'static str {
        match self {
            Dependency::Whole(name) | Dependency::SameJoint(name) => name,
        }
    }
}

/// One variable of `<ModelVariables>` (FMI 3.0) or one group of them (FMI 2.0 flattens an
/// array variable to one scalar per element).
pub struct Variable<M: 'static> {
    /// The FMI 3.0 name, and the base of the FMI 2.0 names (`q` gives `q[1]` … `q[3]`).
    pub name: &'static str,
    /// For an array, FMI 2.0 appends `, joint i` to each element's description.
    pub description: &'static str,
    pub shape: Shape,
    pub causality: Causality,
    pub variability: Variability,
    pub value: Value<M>,
    pub standards: Standards,
}

impl<M> Variable<M> {
    pub fn base_type(&self) -> BaseType {
        self.value.base_type()
    }

    pub fn elements(&self) -> usize {
        self.shape.elements()
    }

    /// Parameters and inputs carry a `start` (read off the default instance); outputs do not.
    pub fn has_start(&self) -> bool {
        !self.causality.is_output()
    }

    pub fn in_fmi2(&self) -> bool {
        self.standards == Standards::Both
    }

    /// The name of one element as FMI 2.0 and messages write it: `q[2]` for element 1 of a
    /// per-joint variable, `W1[3,2]` for a matrix element, the name itself for a scalar.
    pub fn element_name(&self, element: usize) -> String {
        match self.shape {
            Shape::Scalar => self.name.to_owned(),
            Shape::Joints => format!("{}[{}]", self.name, element + 1),
            Shape::Matrix { columns, .. } => format!(
                "{}[{},{}]",
                self.name,
                element / columns.max(1) + 1,
                element % columns.max(1) + 1
            ),
        }
    }
}

/// One of the two standards the FMUs ship in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Standard {
    Fmi2,
    Fmi3,
}
