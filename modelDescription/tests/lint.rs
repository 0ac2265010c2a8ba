//! The lint on good and bad tables: the toy table has no problem, and each problem planted in a
//! bad table is reported once, in words that name it, with no report of anything else.

mod common;

use common::{
    toy_default, Toy, COMMAND, ENABLED, ESTIMATE, GAIN, HEALTHY, LIMIT, MEASURED, METHOD, MODE,
    NORM, OFFSET0, POSITION, TICKS, TINY, TOY, TOY_INFO, TOY_METHOD, TOY_OTHER_DESCRIPTION,
    TOY_OTHER_FMI3_ONLY_START, TOY_OTHER_START, TOY_VARIABLES, TOY_WITH_EVENT_MODE, VELOCITY,
    WEIGHTS, WEIGHTS0,
};
use model_description::lint::{is_c_identifier, problems};
use model_description::units::{BaseUnit, Unit, JOINT_POSITION, ONE};
use model_description::{
    field, Access, Causality, DefaultExperiment, Dependencies, Dependency, EnumerationType,
    ModelInfo, OutputDependencies,
    PerElement::{Joints, Same},
    Rule::Finite,
    Shape, Standards, Value, Variability, Variable, VariableTable,
};

/// Asserts that `found` holds exactly one problem containing each of `expected`, and nothing
/// else.
fn assert_problems(found: &[String], expected: &[&str]) {
    let text = found.join("\n");
    for fragment in expected {
        let matching = found.iter().filter(|p| p.contains(fragment)).count();
        assert_eq!(matching, 1, "{fragment:?} in:\n{text}");
    }
    assert_eq!(
        found.len(),
        expected.len(),
        "unexpected problems in:\n{text}"
    );
}

#[test]
fn the_toy_tables_have_no_problems() {
    for table in [
        &TOY,
        &TOY_WITH_EVENT_MODE,
        &TOY_OTHER_START,
        &TOY_OTHER_DESCRIPTION,
        &TOY_OTHER_FMI3_ONLY_START,
    ] {
        assert_eq!(problems(table), Vec::<String>::new());
    }
}

fn bad_default() -> Toy {
    let mut toy = toy_default();
    toy.gain = -1.0;
    toy.mode = 7;
    toy.method = 5;
    toy.offset0[2] = 0.75;
    toy.measured[0] = f64::NAN;
    toy
}

/// Item values 0 and 2: not contiguous.
static GAPPY: EnumerationType = EnumerationType {
    name: "Gappy",
    description: "items with a gap",
    items: &[("a", 0, "first"), ("c", 2, "third")],
};

const NOTHING: OutputDependencies = OutputDependencies {
    stepping: Dependencies::Nothing,
    initial: Dependencies::Nothing,
};

/// A Real parameter on `gain` with no rule to break, to be given one problem each.
const PLAIN: Variable<Toy> = Variable {
    name: "plain",
    description: "A plain parameter",
    shape: Shape::Scalar,
    causality: Causality::Parameter,
    variability: Variability::Fixed,
    value: Value::real(Same(ONE), Same(Finite), field!(gain)),
    standards: Standards::Both,
};

/// A scalar output on `norm`, to be given one problem each.
const PLAIN_OUTPUT: Variable<Toy> = Variable {
    name: "plain_output",
    description: "A plain output",
    shape: Shape::Scalar,
    causality: Causality::Output(NOTHING),
    variability: Variability::Continuous,
    value: Value::real(Same(ONE), Same(Finite), Access::read(|m, _| m.norm)),
    standards: Standards::Both,
};

static BAD_VARIABLES: [Variable<Toy>; 35] = [
    COMMAND,
    MEASURED,
    GAIN,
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
    // Position 18: the name of position 3.
    Variable {
        name: "gain",
        description: "Duplicate",
        ..PLAIN
    },
    Variable {
        name: "time",
        ..PLAIN
    },
    Variable {
        name: "q[1]",
        ..PLAIN
    },
    Variable {
        name: "volts",
        value: Value::real(
            Same(Unit {
                name: "V",
                base: BaseUnit {
                    kg: 0,
                    m: 0,
                    s: 0,
                    a: 0,
                    rad: 0,
                },
                conventional: false,
            }),
            Same(Finite),
            field!(gain),
        ),
        ..PLAIN
    },
    Variable {
        name: "continuous_parameter",
        variability: Variability::Continuous,
        ..PLAIN
    },
    Variable {
        name: "fixed_input",
        causality: Causality::Input,
        ..PLAIN
    },
    Variable {
        name: "continuous_switch",
        causality: Causality::Input,
        variability: Variability::Continuous,
        value: Value::Boolean {
            access: field!(enabled),
        },
        ..PLAIN
    },
    Variable {
        name: "matrix_both",
        standards: Standards::Both,
        ..WEIGHTS0
    },
    Variable {
        name: "wide",
        value: Value::Integer {
            min: 0,
            max: i64::MAX,
            access: field!(mode),
        },
        ..PLAIN
    },
    Variable {
        name: "empty",
        value: Value::Integer {
            min: 5,
            max: 1,
            access: field!(ticks),
        },
        ..PLAIN
    },
    Variable {
        name: "gappy",
        value: Value::Enumeration {
            declared_type: &GAPPY,
            access: field!(ticks),
        },
        ..PLAIN
    },
    Variable {
        name: "settable",
        value: Value::real(Same(ONE), Same(Finite), field!(norm)),
        ..PLAIN_OUTPUT
    },
    Variable {
        name: "scalar_own",
        causality: Causality::Output(OutputDependencies {
            stepping: Dependencies::SameJointInputs,
            initial: Dependencies::Nothing,
        }),
        ..PLAIN_OUTPUT
    },
    Variable {
        name: "lost",
        causality: Causality::Output(OutputDependencies {
            stepping: Dependencies::On(&[Dependency::Whole("nowhere")]),
            initial: Dependencies::On(&[Dependency::Whole("position")]),
        }),
        ..PLAIN_OUTPUT
    },
    Variable {
        name: "fed_by_parameter",
        causality: Causality::Output(OutputDependencies {
            stepping: Dependencies::On(&[Dependency::SameJoint("gain")]),
            initial: Dependencies::Nothing,
        }),
        ..PLAIN_OUTPUT
    },
    Variable {
        name: "on_fmi3_only",
        causality: Causality::Output(OutputDependencies {
            stepping: Dependencies::Nothing,
            initial: Dependencies::On(&[Dependency::Whole("weights0")]),
        }),
        ..PLAIN_OUTPUT
    },
    // The same dependency from an FMI 3.0-only output is fine.
    Variable {
        name: "fmi3_only_on_fmi3_only",
        causality: Causality::Output(OutputDependencies {
            stepping: Dependencies::Nothing,
            initial: Dependencies::On(&[Dependency::Whole("weights0")]),
        }),
        standards: Standards::Fmi3Only,
        ..PLAIN_OUTPUT
    },
    Variable {
        name: "on_itself",
        causality: Causality::Output(OutputDependencies {
            stepping: Dependencies::On(&[Dependency::Whole("on_itself")]),
            initial: Dependencies::Nothing,
        }),
        ..PLAIN_OUTPUT
    },
];

static BAD: VariableTable<Toy> = VariableTable::new(TOY_INFO, bad_default, &BAD_VARIABLES);

#[test]
fn bad_variables_are_each_reported_once() {
    assert_problems(
        &problems(&BAD),
        &[
            "variable name \"gain\" is used twice (positions 3 and 18)",
            "\"time\" is not a plain identifier other than `time`",
            "\"q[1]\" is not a plain identifier",
            "start value of \"measured[1]\" is NaN, which breaks its own rule: must be finite",
            "start value of \"gain\" is -1, which breaks its own rule: must be > 0",
            "start value of \"offset0[3]\" is 0.75, which breaks its own rule: must be in [0.0, 0.5]",
            "start value of \"mode\" is 7, outside 0..=3",
            "start value of \"method\" is 5, not an item of ToyMethod",
            "unit \"V\" has two definitions",
            "parameter \"continuous_parameter\" must be fixed or tunable",
            "input \"fixed_input\" must be continuous or discrete",
            "\"continuous_switch\" is not a Real and cannot be continuous",
            "\"matrix_both\" is a matrix: it must be marked FMI 3.0 only",
            "\"wide\": range 0..=9223372036854775807 does not fit an FMI 2.0 Integer (32 bits)",
            "\"empty\": empty range 5..=1",
            "start value of \"empty\" is 0, outside 5..=1",
            "enumeration Gappy must have contiguous ascending item values",
            "output \"settable\" has a setter",
            "output \"scalar_own\" depends on its own joint's inputs but is not per joint",
            "output \"lost\": stepping dependency \"nowhere\" is not a variable",
            "output \"lost\": initial dependency \"position\" is not an input or a parameter",
            "output \"fed_by_parameter\": stepping dependency \"gain\" is not an input",
            "output \"on_fmi3_only\" exists in FMI 2.0 but depends on \"weights0\", which does not",
            "output \"on_itself\": stepping dependency \"on_itself\" is not an input",
        ],
    );
}

static BAD_INFO: VariableTable<Toy> = VariableTable::new(
    ModelInfo {
        model_identifier: "fmu-toy",
        default_experiment: DefaultExperiment {
            start_time: 1.0,
            stop_time: 0.0,
            step_size: 0.0,
        },
        ..TOY_INFO
    },
    toy_default,
    &TOY_VARIABLES,
);

static NAN_EXPERIMENT: VariableTable<Toy> = VariableTable::new(
    ModelInfo {
        default_experiment: DefaultExperiment {
            start_time: f64::NAN,
            stop_time: 10.0,
            step_size: f64::INFINITY,
        },
        ..TOY_INFO
    },
    toy_default,
    &TOY_VARIABLES,
);

#[test]
fn bad_identity_and_experiment_are_reported() {
    assert_problems(
        &problems(&BAD_INFO),
        &[
            "modelIdentifier \"fmu-toy\" is not a C identifier (it names the binary)",
            "startTime 1 must be finite and below stopTime 0",
            "stepSize 0 must be finite and > 0",
        ],
    );
    assert_problems(
        &problems(&NAN_EXPERIMENT),
        &[
            "startTime NaN must be finite and below stopTime 10",
            "stepSize inf must be finite and > 0",
        ],
    );
}

#[test]
fn c_identifiers() {
    for good in ["fmu_plant", "_x", "a1", "Q"] {
        assert!(is_c_identifier(good), "{good}");
    }
    for bad in ["", "1a", "fmu-plant", "q[1]", "a b", "é"] {
        assert!(!is_c_identifier(bad), "{bad}");
    }
}

/// The name of the toy's enumeration type, with other items.
static IMPOSTOR: EnumerationType = EnumerationType {
    name: "ToyMethod",
    description: "another type of the same name",
    items: &[("only", 0, "the one item")],
};

/// Problems a table can have in the shape of what it declares: a per-joint property of a
/// variable that is not per joint (it would be read at the clamped joint 3 for every element
/// past it), a parameter or input that cannot be set although the description says it can,
/// an enumeration element outside its items (named by element), and two enumeration types of
/// the same name (FMI 3.0's TypeDefinitions would declare the name twice).
static BAD_SHAPE_VARIABLES: [Variable<Toy>; 22] = [
    COMMAND,
    MEASURED,
    GAIN,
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
    Variable {
        name: "scalar_per_joint",
        value: Value::real(JOINT_POSITION, Same(Finite), field!(gain)),
        ..PLAIN
    },
    Variable {
        name: "matrix_per_joint",
        value: Value::real(
            Same(ONE),
            Joints([Finite, Finite, Finite]),
            field!(weights0[i]),
        ),
        ..WEIGHTS0
    },
    Variable {
        name: "read_only",
        value: Value::real(Same(ONE), Same(Finite), Access::read(|m, _| m.gain)),
        ..PLAIN
    },
    Variable {
        name: "modes",
        shape: Shape::Joints,
        value: Value::Enumeration {
            declared_type: &TOY_METHOD,
            access: Access {
                get: |_, i| [0, 7, 1][i],
                set: Some(|_, _, _| {}),
            },
        },
        ..PLAIN
    },
    Variable {
        name: "impostor",
        value: Value::Enumeration {
            declared_type: &IMPOSTOR,
            access: field!(ticks),
        },
        ..PLAIN
    },
];

static BAD_SHAPES: VariableTable<Toy> =
    VariableTable::new(TOY_INFO, toy_default, &BAD_SHAPE_VARIABLES);

#[test]
fn per_joint_properties_setters_and_enumeration_types() {
    assert_problems(
        &problems(&BAD_SHAPES),
        &[
            "\"scalar_per_joint\" gives its units per joint but is not per joint",
            "\"matrix_per_joint\" gives its rules per joint but is not per joint",
            "parameter \"read_only\" has no setter",
            "start value of \"modes[2]\" is 7, not an item of ToyMethod",
            "two enumeration types are named \"ToyMethod\"",
        ],
    );
}
