//! The FMI 3.0 description of the toy table, parsed back and compared with what the table says
//! (fmi3ModelDescription.xsd and the FMI 3.0 standard): arrays with their dimensions, one value
//! reference space with `time` at 0, units only where they hold for every element, an
//! enumeration type, and dependencies lifted to whole arrays.

mod common;

use std::collections::{BTreeMap, BTreeSet};

use common::{datum, parse, toy_default, Element, TOY, TOY_METHOD, TOY_WITH_EVENT_MODE};
use model_description::fmi3::{model_description_xml, Fmi3Reference, TIME_VALUE_REFERENCE};
use model_description::{Shape, VariableTable};

fn description_of<M>(table: &VariableTable<M>) -> (String, Element) {
    let xml = model_description_xml(table);
    let root = parse(&xml);
    (xml, root)
}

fn description() -> (String, Element) {
    description_of(&TOY)
}

fn variables(root: &Element) -> &[Element] {
    &root.child("ModelVariables").children
}

fn variable<'a>(root: &'a Element, name: &str) -> &'a Element {
    variables(root)
        .iter()
        .find(|v| v.attribute("name") == Some(name))
        .unwrap_or_else(|| panic!("no {name}"))
}

#[test]
fn root_attributes_and_schema_element_order() {
    let (xml, root) = description();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"));
    assert!(xml.ends_with(">\n"), "one final newline");
    assert_eq!(root.name, "fmiModelDescription");
    // fmi3ModelDescription.xsd, attributes of fmiModelDescription in schema order (those
    // written).
    assert_eq!(
        root.attribute_names(),
        [
            "fmiVersion",
            "modelName",
            "instantiationToken",
            "description",
            "author",
            "version",
            "generationTool",
            "variableNamingConvention"
        ]
    );
    assert_eq!(root.attribute("fmiVersion"), Some("3.0"));
    assert_eq!(root.attribute("modelName"), Some("Toy"));
    assert_eq!(
        root.attribute("description"),
        Some("A toy unit for the writer's tests: <gain> & friends")
    );
    assert_eq!(
        root.attribute("variableNamingConvention"),
        Some("structured")
    );
    assert!(!xml.contains("generationDateAndTime"));
    assert!(
        !xml.contains("numberOfEventIndicators"),
        "an FMI 2.0 attribute"
    );
    // fmi3ModelDescription.xsd: ModelExchange?, CoSimulation?, ScheduledExecution?,
    // UnitDefinitions?, TypeDefinitions?, LogCategories?, DefaultExperiment?, Annotations?,
    // ModelVariables, ModelStructure.
    assert_eq!(
        root.child_names(),
        [
            "CoSimulation",
            "UnitDefinitions",
            "TypeDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "ModelVariables",
            "ModelStructure"
        ]
    );
}

#[test]
fn capabilities_follow_the_model_info() {
    // The FMUs' FMI 3.0 capabilities; hasEventMode and providesDirectionalDerivatives
    // from ModelInfo.
    for (table, event_mode, derivatives) in [
        (&TOY, "false", "false"),
        (&TOY_WITH_EVENT_MODE, "true", "true"),
    ] {
        let (_, root) = description_of(table);
        let cs = root.child("CoSimulation");
        assert_eq!(cs.attribute("modelIdentifier"), Some("fmu_toy"));
        for (flag, value) in [
            ("needsExecutionTool", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canGetAndSetFMUState", "true"),
            ("canSerializeFMUState", "true"),
            ("providesDirectionalDerivatives", derivatives),
            ("providesAdjointDerivatives", "false"),
            ("providesPerElementDependencies", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", "0"),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "false"),
            ("canReturnEarlyAfterIntermediateUpdate", "false"),
            ("hasEventMode", event_mode),
            ("providesEvaluateDiscreteStates", "false"),
        ] {
            assert_eq!(cs.attribute(flag), Some(value), "{flag}");
        }
        assert_eq!(
            cs.attributes.len(),
            15,
            "modelIdentifier and the fourteen flags"
        );
        // FMI 2.0 spellings must not leak in (FMUstate with a lower-case s).
        assert_eq!(cs.attribute("canGetAndSetFMUstate"), None);
    }
}

#[test]
fn experiment_and_log_categories() {
    let (_, root) = description();
    let experiment = root.child("DefaultExperiment");
    assert_eq!(experiment.attribute("startTime"), Some("0.0"));
    assert_eq!(experiment.attribute("stopTime"), Some("10.0"));
    assert_eq!(experiment.attribute("stepSize"), Some("0.0001"));
    let categories: Vec<(&str, &str)> = root
        .child("LogCategories")
        .children_named("Category")
        .map(|c| (c.required("name"), c.required("description")))
        .collect();
    let expected: Vec<(&str, &str)> = model_description::LOG_CATEGORIES
        .iter()
        .map(|category| (category.name, category.fmi3))
        .collect();
    assert_eq!(categories, expected);
    assert!(categories.iter().all(|(_, text)| !text.contains("fmi2")));
}

#[test]
fn time_is_the_independent_variable_at_value_reference_zero() {
    let (_, root) = description();
    let time = &variables(&root)[0];
    assert_eq!(time.name, "Float64");
    assert_eq!(time.attribute("name"), Some("time"));
    assert_eq!(time.attribute("valueReference"), Some("0"));
    assert_eq!(time.attribute("causality"), Some("independent"));
    assert_eq!(time.attribute("variability"), Some("continuous"));
    assert_eq!(time.attribute("unit"), Some("s"));
    // An independent variable has no start (fmi3ModelDescription: "start" not allowed).
    assert_eq!(time.attribute("start"), None);
    assert!(time.children.is_empty());
    let independents = variables(&root)
        .iter()
        .filter(|v| v.attribute("causality") == Some("independent"))
        .count();
    assert_eq!(independents, 1, "exactly one independent variable");
    assert_eq!(TIME_VALUE_REFERENCE, 0);
    assert_eq!(TOY.fmi3().lookup(0), Some(Fmi3Reference::Time));
}

#[test]
fn one_value_reference_per_variable_in_table_order() {
    let (_, root) = description();
    let parsed = &variables(&root)[1..];
    assert_eq!(
        parsed.len(),
        TOY.variables().len(),
        "every table row, FMI 3.0-only ones too"
    );
    let mut seen = BTreeSet::new();
    for (position, (element, variable)) in parsed.iter().zip(TOY.variables()).enumerate() {
        assert_eq!(element.attribute("name"), Some(variable.name));
        // time is 0, the table follows from 1.
        let reference = (position + 1).to_string();
        assert_eq!(
            element.attribute("valueReference"),
            Some(reference.as_str())
        );
        assert!(seen.insert(element.required("valueReference")), "unique");
        assert_eq!(
            element.attribute("causality"),
            Some(variable.causality.name())
        );
        assert_eq!(
            element.attribute("variability"),
            Some(variable.variability.name())
        );
        let vr: u32 = element
            .required("valueReference")
            .parse()
            .unwrap_or(u32::MAX);
        assert_eq!(
            TOY.fmi3().lookup(vr),
            Some(Fmi3Reference::Variable(position))
        );
    }
    assert_eq!(TOY.fmi3().lookup(18), None, "one past the last");
    // By hand: the FMI 3.0-only variables take their place in table order.
    assert_eq!(
        variable(&root, "weights0").attribute("valueReference"),
        Some("5")
    );
    assert_eq!(
        variable(&root, "limit").attribute("valueReference"),
        Some("6")
    );
    assert_eq!(
        variable(&root, "weights").attribute("valueReference"),
        Some("15")
    );
    assert_eq!(
        variable(&root, "healthy").attribute("valueReference"),
        Some("17")
    );
}

#[test]
fn types_dimensions_and_enumeration() {
    let (_, root) = description();
    for (name, type_name, dimensions) in [
        ("command", "Float64", vec!["3"]),
        ("gain", "Float64", vec![]),
        ("weights0", "Float64", vec!["2", "3"]),
        ("offset0", "Float64", vec!["3"]),
        ("enabled", "Boolean", vec![]),
        ("mode", "Int64", vec![]),
        ("method", "Enumeration", vec![]),
        ("position", "Float64", vec!["3"]),
        ("weights", "Float64", vec!["2", "3"]),
        ("ticks", "Int64", vec![]),
        ("healthy", "Boolean", vec![]),
    ] {
        let element = variable(&root, name);
        assert_eq!(element.name, type_name, "{name}");
        let found: Vec<&str> = element
            .children
            .iter()
            .map(|d| {
                assert_eq!(d.name, "Dimension");
                // A fixed size: start, not a valueReference to a structural parameter.
                assert_eq!(d.attribute_names(), ["start"]);
                d.required("start")
            })
            .collect();
        assert_eq!(found, dimensions, "{name}");
    }
    // Every row agrees with its shape.
    for table_variable in TOY.variables() {
        let element = variable(&root, table_variable.name);
        let expected: Vec<String> = match table_variable.shape {
            Shape::Scalar => vec![],
            Shape::Joints => vec!["3".to_owned()],
            Shape::Matrix { rows, columns } => vec![rows.to_string(), columns.to_string()],
        };
        let found: Vec<&str> = element
            .children
            .iter()
            .map(|d| d.required("start"))
            .collect();
        assert_eq!(found, expected, "{}", table_variable.name);
    }
    let method = variable(&root, "method");
    assert_eq!(method.attribute("declaredType"), Some("ToyMethod"));
    let types = root.child("TypeDefinitions");
    assert_eq!(types.child_names(), ["EnumerationType"], "declared once");
    let declared = types.child("EnumerationType");
    assert_eq!(declared.attribute("name"), Some(TOY_METHOD.name));
    assert_eq!(
        declared.attribute("description"),
        Some(TOY_METHOD.description)
    );
    let items: Vec<(&str, &str, &str)> = declared
        .children_named("Item")
        .map(|i| {
            (
                i.required("name"),
                i.required("value"),
                i.required("description"),
            )
        })
        .collect();
    assert_eq!(
        items,
        [
            ("hold", "0", "keep the value"),
            ("ramp", "1", "move linearly"),
            ("jump", "2", "move at once")
        ]
    );
}

#[test]
fn start_values_are_space_separated_and_read_off_the_default_instance() {
    let (_, root) = description();
    let instance = toy_default();
    for table_variable in TOY.variables() {
        let element = variable(&root, table_variable.name);
        let start = element.attribute("start");
        if table_variable.causality.is_output() {
            assert_eq!(
                start, None,
                "{}: outputs are calculated",
                table_variable.name
            );
            continue;
        }
        let start = start.unwrap_or_else(|| panic!("{} has no start", table_variable.name));
        let texts: Vec<&str> = start.split(' ').collect();
        assert_eq!(texts.len(), table_variable.elements(), "{start:?}");
        for (element, text) in texts.iter().enumerate() {
            let expected = datum(&instance, table_variable.name, element);
            assert!(
                expected.is_written_as(text),
                "{}[{element}]: {text:?} for {expected:?}",
                table_variable.name
            );
        }
    }
    // By hand: row-major order of the matrix, shortest texts.
    assert_eq!(
        variable(&root, "weights0").attribute("start"),
        Some("0.5 -0.25 1e-5 3.0 0.0 -7.5")
    );
    assert_eq!(
        variable(&root, "command").attribute("start"),
        Some("0.0 0.5 -1.25")
    );
    assert_eq!(variable(&root, "method").attribute("start"), Some("1"));
    assert_eq!(variable(&root, "enabled").attribute("start"), Some("true"));
}

#[test]
fn units_only_where_every_element_shares_one_that_is_not_a_convention() {
    let (_, root) = description();
    // By hand from the toy: measured, offset0, position, velocity are rad, rad, m (or the
    // velocities): no unit; estimate and weights are "1" by convention only: no unit.
    let expected: BTreeMap<&str, Option<&str>> = [
        ("time", Some("s")),
        ("command", Some("V")),
        ("measured", None),
        ("gain", Some("1")),
        ("tiny", Some("s")),
        ("weights0", Some("1/s")),
        ("limit", Some("1")),
        ("offset0", None),
        ("estimate", None),
        ("position", None),
        ("velocity", None),
        ("norm", Some("1")),
        ("weights", None),
    ]
    .into_iter()
    .collect();
    for element in variables(&root) {
        let name = element.required("name");
        if element.name == "Float64" {
            assert_eq!(element.attribute("unit"), expected[name], "{name}");
        } else {
            assert_eq!(element.attribute("unit"), None, "{name}");
        }
    }
    // Per-element units are named in the description, since the XML cannot carry them.
    for (name, text) in [
        (
            "measured",
            "Measured position (units per joint: rad, rad, m)",
        ),
        ("offset0", "Initial position (units per joint: rad, rad, m)"),
        ("velocity", "Velocity (units per joint: rad/s, rad/s, m/s)"),
        // A conventional unit is the same for every element: nothing to name.
        ("estimate", "An estimate of mixed unit"),
        ("command", "Commanded voltage"),
    ] {
        assert_eq!(variable(&root, name).attribute("description"), Some(text));
    }
    // Every unit used is declared, every declared unit is used, sorted, once.
    let declared: Vec<&str> = root
        .child("UnitDefinitions")
        .children_named("Unit")
        .map(|u| u.required("name"))
        .collect();
    let used: BTreeSet<&str> = variables(&root)
        .iter()
        .filter_map(|v| v.attribute("unit"))
        .collect();
    assert_eq!(declared.iter().copied().collect::<BTreeSet<_>>(), used);
    assert_eq!(declared, ["1", "1/s", "V", "s"]);
    let volt = root
        .child("UnitDefinitions")
        .children_named("Unit")
        .find(|u| u.attribute("name") == Some("V"))
        .map(|u| u.child("BaseUnit").attributes.clone());
    let expected_volt: Vec<(String, String)> = [("kg", "1"), ("m", "2"), ("s", "-3"), ("A", "-1")]
        .iter()
        .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
        .collect();
    assert_eq!(volt, Some(expected_volt));
}

#[test]
fn min_and_max_from_rules_that_hold_for_every_element() {
    let (_, root) = description();
    // An array has one min/max for all its elements: declared when the rule is the same for
    // every element (offset0's differ per joint, so it declares none). Enumerations declare
    // none (the type's items say it); an Int64 declares its range unless it is all of i64.
    let expected: BTreeMap<&str, (Option<&str>, Option<&str>)> = [
        ("command", (Some("-100.0"), Some("100.0"))),
        ("gain", (Some("0.0"), None)),
        ("tiny", (Some("0.0"), None)),
        ("limit", (Some("1e-14"), Some("0.01"))),
        ("estimate", (Some("0.0"), None)),
        ("mode", (Some("0"), Some("3"))),
        ("ticks", (Some("-2147483648"), Some("2147483647"))),
    ]
    .into_iter()
    .collect();
    for element in variables(&root) {
        let name = element.required("name");
        let found = (element.attribute("min"), element.attribute("max"));
        assert_eq!(
            found,
            expected.get(name).copied().unwrap_or((None, None)),
            "{name}"
        );
    }
}

#[test]
fn fmi3_only_variables_are_in_the_fmi3_description() {
    let (_, root) = description();
    for name in ["weights0", "weights"] {
        let element = variable(&root, name);
        assert_eq!(element.name, "Float64");
    }
    assert_eq!(
        variable(&root, "weights0").attribute("causality"),
        Some("parameter")
    );
    assert_eq!(
        variable(&root, "weights").attribute("causality"),
        Some("output")
    );
}

/// By hand from the toy, lifted to arrays: an array depends on another when any of its
/// elements does. Value references: command 1, measured 2, gain 3, weights0 5, offset0 7.
const STEPPING: [(&str, &str); 6] = [
    ("position", ""),
    // SameJointInputs: both per-joint inputs (element i on element i, lifted).
    ("velocity", "1 2"),
    // AllInputs.
    ("norm", "1 2"),
    ("weights", ""),
    ("ticks", ""),
    // Whole("command").
    ("healthy", "1"),
];
const INITIAL: [(&str, &str); 6] = [
    ("position", "7"),
    ("velocity", "2 3"),
    ("norm", "2 7"),
    ("weights", "5"),
    ("ticks", ""),
    ("healthy", "1 2"),
];

#[test]
fn model_structure_outputs_then_initial_unknowns_with_lifted_dependencies() {
    let (_, root) = description();
    let structure = root.child("ModelStructure");
    let names: Vec<&str> = structure.children.iter().map(|c| c.name.as_str()).collect();
    // fmi3ModelDescription.xsd: Output*, ContinuousStateDerivative*, ClockedState*,
    // InitialUnknown*, EventIndicator*.
    let expected_names: Vec<&str> = std::iter::repeat_n("Output", 6)
        .chain(std::iter::repeat_n("InitialUnknown", 6))
        .collect();
    assert_eq!(names, expected_names);
    let reference_of = |name: &str| variable(&root, name).required("valueReference").to_owned();
    for (kind, expected) in [("Output", STEPPING), ("InitialUnknown", INITIAL)] {
        let unknowns: Vec<&Element> = structure.children_named(kind).collect();
        assert_eq!(unknowns.len(), expected.len(), "exactly the outputs");
        for (unknown, (name, dependencies)) in unknowns.iter().zip(expected) {
            assert_eq!(
                unknown.attribute_names(),
                ["valueReference", "dependencies"]
            );
            assert_eq!(
                unknown.required("valueReference"),
                reference_of(name),
                "{kind} {name}"
            );
            assert_eq!(
                unknown.attribute("dependencies"),
                Some(dependencies),
                "{kind} {name}"
            );
        }
    }
    // Every output in table order, and nothing else.
    let outputs: Vec<String> = TOY
        .variables()
        .iter()
        .filter(|v| v.causality.is_output())
        .map(|v| reference_of(v.name))
        .collect();
    let listed: Vec<String> = structure
        .children_named("Output")
        .map(|u| u.required("valueReference").to_owned())
        .collect();
    assert_eq!(listed, outputs);
}

#[test]
fn lifted_dependencies_agree_with_the_fmi2_element_dependencies() {
    // A second derivation of the same structure: lift FMI 2.0's per-element indices to FMI 3.0
    // variables by name and compare (for the variables both standards have).
    let fmi2 = parse(&model_description::fmi2::model_description_xml(&TOY));
    let fmi2_names: Vec<String> = fmi2
        .child("ModelVariables")
        .children
        .iter()
        .map(|v| v.required("name").to_owned())
        .collect();
    let base = |index: u64| {
        common::split_element_name(&fmi2_names[index as usize - 1])
            .0
            .to_owned()
    };
    let (_, root) = description();
    let reference_of = |name: &str| -> u64 {
        variable(&root, name)
            .required("valueReference")
            .parse()
            .unwrap_or(u64::MAX)
    };
    let structure = fmi2.child("ModelStructure");
    for (fmi2_list, fmi3_kind) in [("Outputs", "Output"), ("InitialUnknowns", "InitialUnknown")] {
        let mut lifted: BTreeMap<String, BTreeSet<u64>> = BTreeMap::new();
        for unknown in &structure.child(fmi2_list).children {
            let index: u64 = unknown.required("index").parse().unwrap_or(0);
            let entry = lifted.entry(base(index)).or_default();
            for dependency in common::integers(unknown.required("dependencies")) {
                entry.insert(reference_of(&base(dependency)));
            }
        }
        for (name, references) in &lifted {
            let reference = reference_of(name).to_string();
            let fmi3_unknown = root
                .child("ModelStructure")
                .children_named(fmi3_kind)
                .find(|u| u.attribute("valueReference") == Some(reference.as_str()))
                .unwrap_or_else(|| panic!("{fmi3_kind} {name} missing"));
            let found: BTreeSet<u64> = common::integers(fmi3_unknown.required("dependencies"))
                .into_iter()
                .collect();
            assert_eq!(&found, references, "{fmi3_kind} {name}");
        }
    }
}

/// The toy's enumeration type again, at another address (a second static of the same content,
/// as a `const` used twice may also give).
static TOY_METHOD_AGAIN: model_description::EnumerationType = model_description::EnumerationType {
    name: "ToyMethod",
    description: "how the toy advances",
    items: &[
        ("hold", 0, "keep the value"),
        ("ramp", 1, "move linearly"),
        ("jump", 2, "move at once"),
    ],
};

static TWO_METHODS_VARIABLES: [model_description::Variable<common::Toy>; 2] = [
    common::METHOD,
    model_description::Variable {
        name: "method_again",
        value: model_description::Value::Enumeration {
            declared_type: &TOY_METHOD_AGAIN,
            access: model_description::field!(method),
        },
        ..common::METHOD
    },
];

static TWO_METHODS: VariableTable<common::Toy> = VariableTable::new(
    model_description::ModelInfo {
        terminals: &[],
        ..common::TOY_INFO
    },
    toy_default,
    &TWO_METHODS_VARIABLES,
);

#[test]
fn an_enumeration_type_is_declared_once_by_name() {
    // The lint accepts the same type given twice; the description must then declare it once
    // (FMI 3.0 type names are unique), and both variables name it.
    assert_eq!(
        model_description::lint::problems(&TWO_METHODS),
        Vec::<String>::new()
    );
    let (_, root) = description_of(&TWO_METHODS);
    let types = root.child("TypeDefinitions");
    assert_eq!(types.child_names(), ["EnumerationType"]);
    for name in ["method", "method_again"] {
        assert_eq!(
            variable(&root, name).attribute("declaredType"),
            Some("ToyMethod")
        );
    }
}
