//! What the tests of the writers share: toy variable tables declared as statics (struct
//! literals, as the FMUs' tables are), and an XML reader that gives back the tree the writers
//! wrote, so that each test compares it with what the table says.

// Each test file uses a part of this module.
#![allow(dead_code)]

use model_description::units::{
    Unit, CONVENTIONAL_ONE, JOINT_POSITION, JOINT_VELOCITY, ONE, PER_SECOND, SECOND, VOLT,
};
use model_description::{
    field, Access,
    Causality::{self, Input, Output, Parameter},
    DefaultExperiment, Dependencies, Dependency, EnumerationType, ModelInfo, OutputDependencies,
    PerElement::{Joints, Same},
    Rule::{AbsBelow, Finite, NonNegative, Positive, Within},
    Shape::{Joints as JOINTS, Matrix, Scalar},
    Standards::{Both, Fmi3Only},
    Terminal, Value,
    Variability::{Continuous, Discrete, Fixed, Tunable},
    Variable, VariableTable,
};
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;

/// The data of the toy FMU: every kind of variable the tables can declare.
#[derive(Clone, Debug, PartialEq)]
pub struct Toy {
    pub command: [f64; 3],
    pub measured: [f64; 3],
    pub gain: f64,
    pub tiny: f64,
    pub weights0: [f64; 6],
    pub limit: f64,
    pub offset0: [f64; 3],
    pub estimate: [f64; 3],
    pub enabled: bool,
    pub mode: i64,
    pub method: i64,
    pub position: [f64; 3],
    pub velocity: [f64; 3],
    pub norm: f64,
    pub weights: [f64; 6],
    pub ticks: i64,
    pub healthy: bool,
}

/// The start values. Chosen so that no two elements of an array are equal (a writer that
/// wrote element 0 three times would be seen) and with values whose shortest text is not their
/// `{}` text (1e-5, 1e-14).
pub fn toy_default() -> Toy {
    Toy {
        command: [0.0, 0.5, -1.25],
        measured: [0.1, -0.2, 0.05],
        gain: 2.5,
        tiny: 1e-4,
        weights0: [0.5, -0.25, 1e-5, 3.0, 0.0, -7.5],
        limit: 1e-6,
        offset0: [0.25, -0.5, 0.125],
        estimate: [0.0, 1.0, 2.0],
        enabled: true,
        mode: 2,
        method: 1,
        position: [0.0; 3],
        velocity: [0.0; 3],
        norm: 0.0,
        weights: [0.0; 6],
        ticks: 0,
        healthy: true,
    }
}

/// How the toy advances (an Enumeration in FMI 3.0, an Integer with the items' range in 2.0).
pub static TOY_METHOD: EnumerationType = EnumerationType {
    name: "ToyMethod",
    description: "how the toy advances",
    items: &[
        ("hold", 0, "keep the value"),
        ("ramp", 1, "move linearly"),
        ("jump", 2, "move at once"),
    ],
};

/// The bound of `command`: a symmetric rule, declared as `min="-100.0" max="100.0"`.
pub const COMMAND_BOUND: f64 = 100.0;
/// The bound of `offset0[1]`, `offset0[2]`.
pub const OFFSET_BOUND: f64 = 1.5;
/// The range of `offset0[3]` (the prismatic joint) and of `limit`.
pub const OFFSET3_RANGE: (f64, f64) = (0.0, 0.5);
pub const LIMIT_RANGE: (f64, f64) = (1e-14, 0.01);
/// The range of `ticks`: the FMI 2.0 Integer's, so FMI 2.0 writes no min/max and FMI 3.0
/// (Int64) does.
pub const TICKS_RANGE: (i64, i64) = (i32::MIN as i64, i32::MAX as i64);

pub const COMMAND: Variable<Toy> = Variable {
    name: "command",
    description: "Commanded voltage",
    shape: JOINTS,
    causality: Input,
    variability: Continuous,
    value: Value::real(
        Same(VOLT),
        Same(AbsBelow {
            bound: COMMAND_BOUND,
            bound_text: "100",
            reason: "the amplifier's range",
        }),
        field!(command[i]),
    ),
    standards: Both,
};

pub const MEASURED: Variable<Toy> = Variable {
    name: "measured",
    description: "Measured position",
    shape: JOINTS,
    causality: Input,
    variability: Continuous,
    value: Value::real(JOINT_POSITION, Same(Finite), field!(measured[i])),
    standards: Both,
};

pub const GAIN: Variable<Toy> = Variable {
    name: "gain",
    description: "Gain",
    shape: Scalar,
    causality: Parameter,
    variability: Tunable,
    value: Value::real(Same(ONE), Same(Positive), field!(gain)),
    standards: Both,
};

pub const TINY: Variable<Toy> = Variable {
    name: "tiny",
    description: "A small time",
    shape: Scalar,
    causality: Parameter,
    variability: Fixed,
    value: Value::real(Same(SECOND), Same(NonNegative), field!(tiny)),
    standards: Both,
};

/// FMI 3.0 only, between two Reals of both standards: FMI 2.0's Real value references must
/// not leave a gap for it, and its unit (used by no other variable) must not be declared there.
pub const WEIGHTS0: Variable<Toy> = Variable {
    name: "weights0",
    description: "Initial weights",
    shape: Matrix {
        rows: 2,
        columns: 3,
    },
    causality: Parameter,
    variability: Fixed,
    value: Value::real(Same(PER_SECOND), Same(Finite), field!(weights0[i])),
    standards: Fmi3Only,
};

pub const LIMIT: Variable<Toy> = Variable {
    name: "limit",
    description: "A relative tolerance",
    shape: Scalar,
    causality: Parameter,
    variability: Fixed,
    value: Value::real(
        Same(ONE),
        Same(Within {
            min: LIMIT_RANGE.0,
            max: LIMIT_RANGE.1,
        }),
        field!(limit),
    ),
    standards: Both,
};

/// Per-element units and rules: joints 1 and 2 revolute, joint 3 prismatic.
pub const OFFSET0: Variable<Toy> = Variable {
    name: "offset0",
    description: "Initial position",
    shape: JOINTS,
    causality: Parameter,
    variability: Fixed,
    value: Value::real(
        JOINT_POSITION,
        Joints([
            AbsBelow {
                bound: OFFSET_BOUND,
                bound_text: "1.5",
                reason: "",
            },
            AbsBelow {
                bound: OFFSET_BOUND,
                bound_text: "1.5",
                reason: "",
            },
            Within {
                min: OFFSET3_RANGE.0,
                max: OFFSET3_RANGE.1,
            },
        ]),
        field!(offset0[i]),
    ),
    standards: Both,
};

/// A gain whose unit is "1" only by convention: FMI 3.0 declares none.
pub const ESTIMATE: Variable<Toy> = Variable {
    name: "estimate",
    description: "An estimate of mixed unit",
    shape: JOINTS,
    causality: Parameter,
    variability: Tunable,
    value: Value::real(
        Same(CONVENTIONAL_ONE),
        Same(NonNegative),
        field!(estimate[i]),
    ),
    standards: Both,
};

pub const ENABLED: Variable<Toy> = Variable {
    name: "enabled",
    description: "Switch",
    shape: Scalar,
    causality: Parameter,
    variability: Fixed,
    value: Value::Boolean {
        access: field!(enabled),
    },
    standards: Both,
};

pub const MODE: Variable<Toy> = Variable {
    name: "mode",
    description: "Mode",
    shape: Scalar,
    causality: Parameter,
    variability: Fixed,
    value: Value::Integer {
        min: 0,
        max: 3,
        access: field!(mode),
    },
    standards: Both,
};

pub const METHOD: Variable<Toy> = Variable {
    name: "method",
    description: "Method",
    shape: Scalar,
    causality: Parameter,
    variability: Fixed,
    value: Value::Enumeration {
        declared_type: &TOY_METHOD,
        access: field!(method),
    },
    standards: Both,
};

/// No feedthrough; at the start, the same joint's `offset0`.
pub const POSITION: Variable<Toy> = Variable {
    name: "position",
    description: "Position",
    shape: JOINTS,
    causality: Output(OutputDependencies {
        stepping: Dependencies::Nothing,
        initial: Dependencies::On(&[Dependency::SameJoint("offset0")]),
    }),
    variability: Continuous,
    value: Value::real(
        JOINT_POSITION,
        Same(Finite),
        Access::read(|m, i| m.position[i]),
    ),
    standards: Both,
};

/// The same joint's inputs; at the start, the same joint's `measured` and the scalar `gain`
/// (a same-joint dependency on a scalar is on the scalar).
pub const VELOCITY: Variable<Toy> = Variable {
    name: "velocity",
    description: "Velocity",
    shape: JOINTS,
    causality: Output(OutputDependencies {
        stepping: Dependencies::SameJointInputs,
        initial: Dependencies::On(&[
            Dependency::SameJoint("measured"),
            Dependency::SameJoint("gain"),
        ]),
    }),
    variability: Continuous,
    value: Value::real(
        JOINT_VELOCITY,
        Same(Finite),
        Access::read(|m, i| m.velocity[i]),
    ),
    standards: Both,
};

/// Every input; at the start, every element of `offset0` and (a scalar's same joint being
/// every joint) of `measured`. Its rule has a bound, which an output does not declare.
pub const NORM: Variable<Toy> = Variable {
    name: "norm",
    description: "A norm",
    shape: Scalar,
    causality: Output(OutputDependencies {
        stepping: Dependencies::AllInputs,
        initial: Dependencies::On(&[
            Dependency::Whole("offset0"),
            Dependency::SameJoint("measured"),
        ]),
    }),
    variability: Continuous,
    value: Value::real(Same(ONE), Same(NonNegative), Access::read(|m, _| m.norm)),
    standards: Both,
};

/// FMI 3.0 only: a matrix output, on the FMI 3.0-only matrix parameter.
pub const WEIGHTS: Variable<Toy> = Variable {
    name: "weights",
    description: "Learned weights",
    shape: Matrix {
        rows: 2,
        columns: 3,
    },
    causality: Output(OutputDependencies {
        stepping: Dependencies::Nothing,
        initial: Dependencies::On(&[Dependency::Whole("weights0")]),
    }),
    variability: Continuous,
    value: Value::real(
        Same(CONVENTIONAL_ONE),
        Same(Finite),
        Access::read(|m, i| m.weights[i]),
    ),
    standards: Fmi3Only,
};

pub const TICKS: Variable<Toy> = Variable {
    name: "ticks",
    description: "Steps taken",
    shape: Scalar,
    causality: Output(OutputDependencies {
        stepping: Dependencies::Nothing,
        initial: Dependencies::Nothing,
    }),
    variability: Discrete,
    value: Value::Integer {
        min: TICKS_RANGE.0,
        max: TICKS_RANGE.1,
        access: Access::read(|m, _| m.ticks),
    },
    standards: Both,
};

/// On the whole of `command` while stepping, on every input at the start.
pub const HEALTHY: Variable<Toy> = Variable {
    name: "healthy",
    description: "Whether the last step succeeded",
    shape: Scalar,
    causality: Output(OutputDependencies {
        stepping: Dependencies::On(&[Dependency::Whole("command")]),
        initial: Dependencies::AllInputs,
    }),
    variability: Discrete,
    value: Value::Boolean {
        access: Access::read(|m, _| m.healthy),
    },
    standards: Both,
};

pub const TOY_TERMINALS: [Terminal; 2] = [
    Terminal {
        name: "commands",
        kind: "org.example.toy.commands",
        description: "what the toy is told (inputs)",
        members: &["command", "measured"],
    },
    Terminal {
        name: "results",
        kind: "org.example.toy.results",
        description: "what the toy says & computes (outputs)",
        members: &["position", "velocity", "norm"],
    },
];

pub const TOY_INFO: ModelInfo = ModelInfo {
    model_identifier: "fmu_toy",
    model_name: "Toy",
    description: "A toy unit for the writer's tests: <gain> & friends",
    author: "tests",
    version: "0.1.0",
    reference: "Paper & co, <2024>",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 1e-4,
    },
    event_mode: false,
    directional_derivatives: false,
    terminals: &TOY_TERMINALS,
};

/// The toy's variables, in table order.
pub static TOY_VARIABLES: [Variable<Toy>; 17] = [
    COMMAND, MEASURED, GAIN, TINY, WEIGHTS0, LIMIT, OFFSET0, ESTIMATE, ENABLED, MODE, METHOD,
    POSITION, VELOCITY, NORM, WEIGHTS, TICKS, HEALTHY,
];

pub static TOY: VariableTable<Toy> = VariableTable::new(TOY_INFO, toy_default, &TOY_VARIABLES);

/// The toy with Event Mode and directional derivatives (FMI 3.0 capabilities from ModelInfo).
pub static TOY_WITH_EVENT_MODE: VariableTable<Toy> = VariableTable::new(
    ModelInfo {
        event_mode: true,
        directional_derivatives: true,
        ..TOY_INFO
    },
    toy_default,
    &TOY_VARIABLES,
);

/// The toy with one start value changed.
pub static TOY_OTHER_START: VariableTable<Toy> =
    VariableTable::new(TOY_INFO, other_start, &TOY_VARIABLES);

fn other_start() -> Toy {
    Toy {
        gain: 3.0,
        ..toy_default()
    }
}

/// The toy with one variable's description changed.
pub static TOY_OTHER_DESCRIPTION: VariableTable<Toy> =
    VariableTable::new(TOY_INFO, toy_default, &OTHER_DESCRIPTION_VARIABLES);

static OTHER_DESCRIPTION_VARIABLES: [Variable<Toy>; 17] = [
    COMMAND,
    MEASURED,
    Variable {
        description: "Another gain",
        ..GAIN
    },
    TINY,
    WEIGHTS0,
    LIMIT,
    OFFSET0,
    ESTIMATE,
    ENABLED,
    MODE,
    METHOD,
    POSITION,
    VELOCITY,
    NORM,
    WEIGHTS,
    TICKS,
    HEALTHY,
];

/// The units of element `element` of `variable`, when it is a Real.
pub fn unit_of_element(variable: &Variable<Toy>, element: usize) -> Option<Unit> {
    match &variable.value {
        Value::Real { units, .. } => Some(units.of(element)),
        _ => None,
    }
}

/// The causality's FMI name, for comparisons with the parsed XML.
pub fn causality_name(causality: Causality) -> &'static str {
    causality.name()
}

/// A parsed element: its name, its attributes in document order, its children, its own text
/// (unescaped, indentation included), and the comments directly inside it (with the number of
/// child elements before each).
#[derive(Debug, Clone)]
pub struct Element {
    pub name: String,
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub text: String,
    pub comments: Vec<(usize, String)>,
}

impl Element {
    fn new(name: &str) -> Element {
        Element {
            name: name.to_owned(),
            attributes: Vec::new(),
            children: Vec::new(),
            text: String::new(),
            comments: Vec::new(),
        }
    }

    /// The text of this element and its descendants, without the indentation around it.
    pub fn all_text(&self) -> String {
        let mut text = self.text.trim().to_owned();
        for child in &self.children {
            text.push_str(&child.all_text());
        }
        text
    }

    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(key, _)| key == name)
            .map(|(_, value)| value.as_str())
    }

    /// The attribute, which must be there.
    pub fn required(&self, name: &str) -> &str {
        self.attribute(name)
            .unwrap_or_else(|| panic!("<{}> has no {name}: {:?}", self.name, self.attributes))
    }

    pub fn attribute_names(&self) -> Vec<&str> {
        self.attributes
            .iter()
            .map(|(key, _)| key.as_str())
            .collect()
    }

    /// The one child of that name.
    pub fn child(&self, name: &str) -> &Element {
        let found: Vec<&Element> = self.children.iter().filter(|c| c.name == name).collect();
        assert_eq!(
            found.len(),
            1,
            "<{}> has {} <{name}>",
            self.name,
            found.len()
        );
        found[0]
    }

    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> {
        self.children.iter().filter(move |c| c.name == name)
    }

    pub fn child_names(&self) -> Vec<&str> {
        self.children.iter().map(|c| c.name.as_str()).collect()
    }

    /// This element and every descendant, in document order.
    pub fn walk<'a>(&'a self, out: &mut Vec<&'a Element>) {
        out.push(self);
        for child in &self.children {
            child.walk(out);
        }
    }
}

fn element_of(start: &BytesStart<'_>) -> Element {
    let mut element = Element::new(start.name().as_ref());
    for attribute in start.attributes() {
        let attribute = attribute.unwrap_or_else(|e| panic!("bad attribute: {e}"));
        let key = attribute.key.as_ref().to_owned();
        assert!(
            element.attribute(&key).is_none(),
            "<{}> has {key} twice",
            element.name
        );
        let value = attribute
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .unwrap_or_else(|e| panic!("bad value of {key}: {e}"))
            .into_owned();
        element.attributes.push((key, value));
    }
    element
}

/// Parses a whole document into its root element; panics (fails the test) on malformed XML,
/// unbalanced tags, text outside elements or more than one root.
pub fn parse(xml: &str) -> Element {
    let mut reader = Reader::from_str(xml);
    let mut stack: Vec<Element> = vec![Element::new("#document")];
    loop {
        let event = reader
            .read_event()
            .unwrap_or_else(|e| panic!("malformed XML at {}: {e}", reader.buffer_position()));
        match event {
            Event::Start(start) => stack.push(element_of(&start)),
            Event::Empty(start) => {
                let element = element_of(&start);
                if let Some(parent) = stack.last_mut() {
                    parent.children.push(element);
                }
            }
            Event::End(end) => {
                let element = stack.pop().unwrap_or_else(|| panic!("unbalanced end tag"));
                assert_eq!(element.name, end.name().as_ref(), "end tag does not match");
                let parent = stack
                    .last_mut()
                    .unwrap_or_else(|| panic!("end tag without start"));
                parent.children.push(element);
            }
            Event::Comment(text) => {
                if let Some(parent) = stack.last_mut() {
                    let text = (*text).to_owned();
                    parent.comments.push((parent.children.len(), text));
                }
            }
            Event::Text(text) => {
                let text = text.xml_content(quick_xml::XmlVersion::Implicit1_0);
                if stack.len() == 1 {
                    assert!(text.trim().is_empty(), "text outside the root: {text:?}");
                } else if let Some(element) = stack.last_mut() {
                    element.text.push_str(&text);
                }
            }
            Event::GeneralRef(reference) => {
                let character = match reference.resolve_char_ref() {
                    Ok(Some(character)) => character,
                    _ => match &*reference {
                        "amp" => '&',
                        "lt" => '<',
                        "gt" => '>',
                        "quot" => '"',
                        "apos" => '\'',
                        other => panic!("unexpected entity &{other};"),
                    },
                };
                if let Some(element) = stack.last_mut() {
                    element.text.push(character);
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(stack.len(), 1, "unclosed elements");
    let mut document = stack.remove(0);
    assert_eq!(document.children.len(), 1, "one root element");
    document.children.remove(0)
}

/// A Real attribute parsed back, bit for bit.
pub fn real(text: &str) -> f64 {
    text.parse()
        .unwrap_or_else(|e| panic!("{text:?} is not a number: {e}"))
}

/// A space-separated list of reals parsed back.
pub fn reals(text: &str) -> Vec<f64> {
    text.split(' ').map(real).collect()
}

/// A space-separated list of integers parsed back (empty text: empty list).
pub fn integers(text: &str) -> Vec<u64> {
    text.split_whitespace()
        .map(|t| t.parse().unwrap_or_else(|e| panic!("{t:?}: {e}")))
        .collect()
}

/// A value of the toy's data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Datum {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

impl Datum {
    /// Whether `text`, as a description writes a start value, reads back as exactly this value
    /// (reals bit for bit: the writers print the shortest text that round-trips).
    pub fn is_written_as(self, text: &str) -> bool {
        match self {
            Datum::Real(value) => text.parse::<f64>().map(f64::to_bits) == Ok(value.to_bits()),
            Datum::Integer(value) => text.parse::<i64>() == Ok(value),
            Datum::Boolean(value) => text == if value { "true" } else { "false" },
        }
    }
}

/// Element `element` of the field behind variable `name` in `toy`, read straight off the
/// struct (not through the table's accessors, which are what is under test).
pub fn datum(toy: &Toy, name: &str, element: usize) -> Datum {
    match name {
        "command" => Datum::Real(toy.command[element]),
        "measured" => Datum::Real(toy.measured[element]),
        "gain" => Datum::Real(toy.gain),
        "tiny" => Datum::Real(toy.tiny),
        "weights0" => Datum::Real(toy.weights0[element]),
        "limit" => Datum::Real(toy.limit),
        "offset0" => Datum::Real(toy.offset0[element]),
        "estimate" => Datum::Real(toy.estimate[element]),
        "enabled" => Datum::Boolean(toy.enabled),
        "mode" => Datum::Integer(toy.mode),
        "method" => Datum::Integer(toy.method),
        other => panic!("{other} has no start value"),
    }
}

/// An FMI 2.0 structured name split into its FMI 3.0 variable and 0-based element:
/// `q[2]` is (`q`, 1), `gain` is (`gain`, 0).
pub fn split_element_name(name: &str) -> (&str, usize) {
    match name.split_once('[') {
        None => (name, 0),
        Some((base, index)) => {
            let index: usize = index
                .trim_end_matches(']')
                .parse()
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(index >= 1, "{name}: FMI 2.0 indices are 1-based");
            (base, index - 1)
        }
    }
}

/// The toy with a start value of an FMI 3.0-only variable changed.
pub static TOY_OTHER_FMI3_ONLY_START: VariableTable<Toy> =
    VariableTable::new(TOY_INFO, other_fmi3_only_start, &TOY_VARIABLES);

fn other_fmi3_only_start() -> Toy {
    let mut toy = toy_default();
    toy.weights0[5] = 7.5;
    toy
}
