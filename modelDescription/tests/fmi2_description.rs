//! The FMI 2.0 description of the toy table, parsed back and compared, element by element, with
//! what the table says (fmi2ModelDescription.xsd and docs/interface.md, "Model description
//! rules").

mod common;

use std::collections::{BTreeMap, BTreeSet};

use common::{datum, parse, split_element_name, toy_default, Element, TOY, TOY_METHOD};
use model_description::fmi2::model_description_xml;
use model_description::{BaseType, Standards};

fn description() -> (String, Element) {
    let xml = model_description_xml(&TOY);
    let root = parse(&xml);
    (xml, root)
}

fn scalar_variables(root: &Element) -> Vec<&Element> {
    root.child("ModelVariables")
        .children_named("ScalarVariable")
        .collect()
}

/// The one typed child (`<Real>`, `<Integer>`, `<Boolean>`) of a ScalarVariable.
fn typed(variable: &Element) -> &Element {
    assert_eq!(variable.children.len(), 1, "{:?}", variable.attributes);
    &variable.children[0]
}

/// The 1-based ModelVariables index of each name.
fn indices(root: &Element) -> BTreeMap<String, usize> {
    scalar_variables(root)
        .iter()
        .enumerate()
        .map(|(position, variable)| (variable.required("name").to_owned(), position + 1))
        .collect()
}

#[test]
fn root_attributes_and_schema_element_order() {
    let (xml, root) = description();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"));
    assert!(xml.ends_with(">\n"), "one final newline");
    assert_eq!(root.name, "fmiModelDescription");
    // fmi2ModelDescription.xsd, attributes of fmiModelDescription in schema order (those
    // written).
    assert_eq!(
        root.attribute_names(),
        [
            "fmiVersion",
            "modelName",
            "guid",
            "description",
            "author",
            "version",
            "generationTool",
            "variableNamingConvention",
            "numberOfEventIndicators"
        ]
    );
    assert_eq!(root.attribute("fmiVersion"), Some("2.0"));
    assert_eq!(root.attribute("modelName"), Some(TOY.info.model_name));
    assert_eq!(root.attribute("author"), Some(TOY.info.author));
    assert_eq!(root.attribute("version"), Some(TOY.info.version));
    assert_eq!(
        root.attribute("variableNamingConvention"),
        Some("structured")
    );
    assert_eq!(root.attribute("numberOfEventIndicators"), Some("0"));
    assert_eq!(
        root.attribute("description"),
        Some("A toy unit for the writer's tests: <gain> & friends"),
        "special characters are escaped and read back"
    );
    assert!(
        root.required("generationTool")
            .starts_with("model_description "),
        "the writer names itself and its version"
    );
    // No time stamp: the file is reproducible byte for byte.
    assert!(!xml.contains("generationDateAndTime"));
    // fmi2ModelDescription.xsd: ModelExchange?, CoSimulation?, UnitDefinitions?,
    // TypeDefinitions?, LogCategories?, DefaultExperiment?, VendorAnnotations?, ModelVariables,
    // ModelStructure. FMI 2.0 has no enumeration type here: `method` is an Integer.
    assert_eq!(
        root.child_names(),
        [
            "CoSimulation",
            "UnitDefinitions",
            "LogCategories",
            "DefaultExperiment",
            "ModelVariables",
            "ModelStructure"
        ]
    );
}

#[test]
fn capabilities_experiment_and_log_categories() {
    let (_, root) = description();
    let cs = root.child("CoSimulation");
    assert_eq!(cs.attribute("modelIdentifier"), Some("fmu_toy"));
    assert!(cs.children.is_empty());
    // docs/interface.md: what the FMUs offer.
    for (flag, value) in [
        ("needsExecutionTool", "false"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", "false"),
        ("maxOutputDerivativeOrder", "0"),
        ("canRunAsynchronuously", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("providesDirectionalDerivative", "false"),
    ] {
        assert_eq!(cs.attribute(flag), Some(value), "{flag}");
    }
    assert_eq!(cs.attributes.len(), 11, "modelIdentifier and the ten flags");
    let experiment = root.child("DefaultExperiment");
    assert_eq!(
        experiment.attribute_names(),
        ["startTime", "stopTime", "stepSize"]
    );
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
        .map(|category| (category.name, category.fmi2))
        .collect();
    assert_eq!(categories, expected);
    // The FMI 2.0 words (fmi2Error), not FMI 3.0's.
    assert!(categories.iter().all(|(_, text)| !text.contains("fmi3")));
}

#[test]
fn every_real_has_a_declared_unit_and_every_declared_unit_is_used() {
    let (_, root) = description();
    let declared: Vec<&str> = root
        .child("UnitDefinitions")
        .children_named("Unit")
        .map(|u| u.required("name"))
        .collect();
    let mut used = BTreeSet::new();
    for variable in scalar_variables(&root) {
        let typed = typed(variable);
        if typed.name == "Real" {
            used.insert(typed.required("unit"));
        } else {
            assert_eq!(typed.attribute("unit"), None);
        }
    }
    let declared_set: BTreeSet<&str> = declared.iter().copied().collect();
    assert_eq!(declared_set, used);
    assert_eq!(declared.len(), declared_set.len(), "each unit once");
    assert!(
        declared.windows(2).all(|w| w[0] < w[1]),
        "sorted by name: {declared:?}"
    );
    // Worked out by hand from the toy: "1/s" is the unit of the FMI 3.0-only weights0 alone.
    assert_eq!(declared, ["1", "V", "m", "m/s", "rad", "rad/s", "s"]);
}

#[test]
fn base_units_carry_nonzero_exponents_only() {
    let (_, root) = description();
    let units = root.child("UnitDefinitions");
    let base_of = |name: &str| -> Vec<(String, String)> {
        let unit = units
            .children_named("Unit")
            .find(|u| u.attribute("name") == Some(name))
            .unwrap_or_else(|| panic!("unit {name} missing"));
        assert_eq!(unit.child_names(), ["BaseUnit"]);
        unit.child("BaseUnit").attributes.clone()
    };
    let pairs = |list: &[(&str, &str)]| -> Vec<(String, String)> {
        list.iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect()
    };
    // SI: V = kg·m²·s⁻³·A⁻¹, in the schema's order kg, m, s, A, K, mol, cd, rad.
    assert_eq!(
        base_of("V"),
        pairs(&[("kg", "1"), ("m", "2"), ("s", "-3"), ("A", "-1")])
    );
    assert_eq!(base_of("rad/s"), pairs(&[("s", "-1"), ("rad", "1")]));
    assert_eq!(base_of("m/s"), pairs(&[("m", "1"), ("s", "-1")]));
    assert_eq!(base_of("rad"), pairs(&[("rad", "1")]));
    assert_eq!(base_of("s"), pairs(&[("s", "1")]));
    // Dimensionless: a BaseUnit with every exponent at its default 0 (no BaseUnit would mean
    // "not defined").
    assert_eq!(base_of("1"), pairs(&[]));
}

#[test]
fn variable_attributes_and_start_values_read_off_the_default_instance() {
    let (xml, root) = description();
    let variables = scalar_variables(&root);
    let in_fmi2: Vec<_> = TOY
        .variables()
        .iter()
        .filter(|v| v.standards == Standards::Both)
        .collect();
    let element_count: usize = in_fmi2.iter().map(|v| v.elements()).sum();
    assert_eq!(variables.len(), element_count, "one scalar per element");
    assert!(!xml.contains("initial="), "no initial attribute anywhere");
    let instance = toy_default();
    let mut rows = variables.iter();
    for variable in &in_fmi2 {
        for element in 0..variable.elements() {
            let parsed = rows.next().unwrap_or_else(|| panic!("too few scalars"));
            assert_eq!(
                parsed.attribute_names(),
                [
                    "name",
                    "valueReference",
                    "description",
                    "causality",
                    "variability"
                ]
            );
            let name = parsed.required("name");
            assert_eq!(split_element_name(name), (variable.name, element));
            let description = if variable.elements() == 1 {
                variable.description.to_owned()
            } else {
                format!("{}, joint {}", variable.description, element + 1)
            };
            assert_eq!(parsed.attribute("description"), Some(description.as_str()));
            assert_eq!(
                parsed.attribute("causality"),
                Some(variable.causality.name())
            );
            assert_eq!(
                parsed.attribute("variability"),
                Some(variable.variability.name())
            );
            let start = typed(parsed).attribute("start");
            if variable.causality.is_output() {
                assert_eq!(start, None, "{name}: outputs are calculated");
            } else {
                let start = start.unwrap_or_else(|| panic!("{name} has no start"));
                let expected = datum(&instance, variable.name, element);
                assert!(
                    expected.is_written_as(start),
                    "{name}: start {start:?}, default instance {expected:?}"
                );
            }
        }
    }
    assert!(rows.next().is_none());
    // A few start texts by hand: the shortest text that parses back.
    let start_of = |name: &str| {
        variables
            .iter()
            .find(|v| v.attribute("name") == Some(name))
            .and_then(|v| typed(v).attribute("start"))
    };
    assert_eq!(start_of("command[3]"), Some("-1.25"));
    assert_eq!(start_of("gain"), Some("2.5"));
    assert_eq!(start_of("tiny"), Some("0.0001"));
    assert_eq!(start_of("limit"), Some("1e-6"));
    assert_eq!(start_of("enabled"), Some("true"));
    assert_eq!(start_of("mode"), Some("2"));
    assert_eq!(start_of("method"), Some("1"));
}

#[test]
fn types_and_variabilities() {
    let (_, root) = description();
    let variables = scalar_variables(&root);
    let of = |name: &str| {
        *variables
            .iter()
            .find(|v| v.attribute("name") == Some(name))
            .unwrap_or_else(|| panic!("no {name}"))
    };
    for (name, type_name, variability) in [
        ("command[1]", "Real", "continuous"),
        ("gain", "Real", "tunable"),
        ("tiny", "Real", "fixed"),
        ("estimate[2]", "Real", "tunable"),
        ("enabled", "Boolean", "fixed"),
        ("mode", "Integer", "fixed"),
        // FMI 2.0 has no enumeration variables here: an Integer with the items' range.
        ("method", "Integer", "fixed"),
        ("position[3]", "Real", "continuous"),
        ("ticks", "Integer", "discrete"),
        ("healthy", "Boolean", "discrete"),
    ] {
        assert_eq!(typed(of(name)).name, type_name, "{name}");
        assert_eq!(
            of(name).attribute("variability"),
            Some(variability),
            "{name}"
        );
    }
    assert_eq!(typed(of("method")).attribute("min"), Some("0"));
    let (_, last) = TOY_METHOD.range();
    assert_eq!(
        typed(of("method")).attribute("max"),
        Some(last.to_string().as_str())
    );
    assert_eq!(last, 2, "three items, 0 to 2");
}

#[test]
fn min_and_max_come_from_the_rules_of_parameters_and_inputs_only() {
    let (_, root) = description();
    // By hand from the toy's rules: Positive and NonNegative give min 0 (inclusive in FMI:
    // the FMU refuses 0 itself for Positive), AbsBelow ±bound, Within both, Finite none; the
    // Integer its range unless it is the whole 32-bit one; outputs none whatever their rule
    // (norm is NonNegative).
    let expected: BTreeMap<&str, (Option<&str>, Option<&str>)> = [
        ("command[1]", (Some("-100.0"), Some("100.0"))),
        ("command[2]", (Some("-100.0"), Some("100.0"))),
        ("command[3]", (Some("-100.0"), Some("100.0"))),
        ("gain", (Some("0.0"), None)),
        ("tiny", (Some("0.0"), None)),
        ("limit", (Some("1e-14"), Some("0.01"))),
        ("offset0[1]", (Some("-1.5"), Some("1.5"))),
        ("offset0[2]", (Some("-1.5"), Some("1.5"))),
        ("offset0[3]", (Some("0.0"), Some("0.5"))),
        ("estimate[1]", (Some("0.0"), None)),
        ("estimate[2]", (Some("0.0"), None)),
        ("estimate[3]", (Some("0.0"), None)),
        ("mode", (Some("0"), Some("3"))),
        ("method", (Some("0"), Some("2"))),
    ]
    .into_iter()
    .collect();
    for variable in scalar_variables(&root) {
        let name = variable.required("name");
        let typed = typed(variable);
        let found = (typed.attribute("min"), typed.attribute("max"));
        assert_eq!(
            found,
            expected.get(name).copied().unwrap_or((None, None)),
            "{name}"
        );
    }
}

#[test]
fn per_element_units_of_a_joints_variable() {
    let (_, root) = description();
    let variables = scalar_variables(&root);
    let unit_of = |name: &str| {
        variables
            .iter()
            .find(|v| v.attribute("name") == Some(name))
            .map(|v| typed(v).required("unit"))
            .unwrap_or_else(|| panic!("no {name}"))
    };
    // Joints 1 and 2 revolute, joint 3 prismatic (units::JOINT_POSITION, JOINT_VELOCITY).
    for (base, units) in [
        ("measured", ["rad", "rad", "m"]),
        ("offset0", ["rad", "rad", "m"]),
        ("position", ["rad", "rad", "m"]),
        ("velocity", ["rad/s", "rad/s", "m/s"]),
        ("command", ["V", "V", "V"]),
        // The conventional "1" is written as "1" in FMI 2.0.
        ("estimate", ["1", "1", "1"]),
    ] {
        for (joint, unit) in units.iter().enumerate() {
            let name = format!("{base}[{}]", joint + 1);
            assert_eq!(unit_of(&name), *unit, "{name}");
        }
    }
    // And every Real's unit is the table's unit of that element.
    for variable in &variables {
        let (base, element) = split_element_name(variable.required("name"));
        let (_, declared) = TOY.find(base).unwrap_or_else(|| panic!("{base}"));
        if let Some(unit) = common::unit_of_element(declared, element) {
            assert_eq!(typed(variable).attribute("unit"), Some(unit.name));
        }
    }
}

#[test]
fn value_references_per_base_type_without_fmi3_only_variables() {
    let (_, root) = description();
    let variables = scalar_variables(&root);
    assert!(
        variables
            .iter()
            .all(|v| !v.required("name").starts_with("weights")),
        "FMI 3.0-only variables are not in FMI 2.0"
    );
    // Per base type, the value references are 0, 1, 2, … in ModelVariables order: no gap for
    // the FMI 3.0-only weights0 (between tiny and limit) or weights (between norm and ticks).
    let mut next: BTreeMap<&str, u32> = BTreeMap::new();
    for variable in &variables {
        let type_name = typed(variable).name.as_str();
        let counter = next.entry(type_name).or_insert(0);
        let reference: u32 = variable
            .required("valueReference")
            .parse()
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(reference, *counter, "{:?}", variable.attribute("name"));
        *counter += 1;
        // The view the runtime serves Get/Set from agrees with the file.
        let base = match type_name {
            "Real" => BaseType::Real,
            "Integer" => BaseType::Integer,
            _ => BaseType::Boolean,
        };
        let scalar = TOY.fmi2().lookup(base, reference);
        assert_eq!(
            scalar.map(|s| s.name.as_str()),
            variable.attribute("name"),
            "{type_name} {reference}"
        );
    }
    // By hand: 22 Reals (6 inputs, 3 scalar and 6 joint parameters, 7 outputs), 3 Integers,
    // 2 Booleans.
    assert_eq!(next.get("Real"), Some(&22));
    assert_eq!(next.get("Integer"), Some(&3));
    assert_eq!(next.get("Boolean"), Some(&2));
    let reference_of = |name: &str| {
        variables
            .iter()
            .find(|v| v.attribute("name") == Some(name))
            .map(|v| v.required("valueReference"))
    };
    assert_eq!(reference_of("limit"), Some("8"));
    assert_eq!(reference_of("norm"), Some("21"));
    assert_eq!(reference_of("ticks"), Some("2"));
    assert_eq!(reference_of("healthy"), Some("1"));
    assert!(TOY.fmi2().lookup(BaseType::Real, 22).is_none());
}

#[test]
fn index_comments_name_the_model_structure_indices() {
    let (_, root) = description();
    let model_variables = root.child("ModelVariables");
    let expected: Vec<(usize, String)> = (0..model_variables.children.len())
        .map(|position| (position, format!(" index {} ", position + 1)))
        .collect();
    assert_eq!(model_variables.comments, expected);
}

/// The dependencies of each output scalar, by hand from the toy's table.
fn expected_dependencies(stepping: bool) -> Vec<(&'static str, Vec<&'static str>)> {
    let joint_inputs = |j: usize| match j {
        1 => vec!["command[1]", "measured[1]"],
        2 => vec!["command[2]", "measured[2]"],
        _ => vec!["command[3]", "measured[3]"],
    };
    let all_inputs = vec![
        "command[1]",
        "command[2]",
        "command[3]",
        "measured[1]",
        "measured[2]",
        "measured[3]",
    ];
    if stepping {
        vec![
            // Nothing: no direct feedthrough.
            ("position[1]", vec![]),
            ("position[2]", vec![]),
            ("position[3]", vec![]),
            // SameJointInputs: the inputs of the same joint.
            ("velocity[1]", joint_inputs(1)),
            ("velocity[2]", joint_inputs(2)),
            ("velocity[3]", joint_inputs(3)),
            // AllInputs: every input.
            ("norm", all_inputs),
            ("ticks", vec![]),
            // Whole("command"): every element of command.
            ("healthy", vec!["command[1]", "command[2]", "command[3]"]),
        ]
    } else {
        vec![
            // SameJoint("offset0"): the same element.
            ("position[1]", vec!["offset0[1]"]),
            ("position[2]", vec!["offset0[2]"]),
            ("position[3]", vec!["offset0[3]"]),
            // SameJoint("measured") and SameJoint on the scalar gain (which is the scalar).
            ("velocity[1]", vec!["measured[1]", "gain"]),
            ("velocity[2]", vec!["measured[2]", "gain"]),
            ("velocity[3]", vec!["measured[3]", "gain"]),
            // Whole("offset0") and, from a scalar, SameJoint("measured"): every element.
            (
                "norm",
                vec![
                    "measured[1]",
                    "measured[2]",
                    "measured[3]",
                    "offset0[1]",
                    "offset0[2]",
                    "offset0[3]",
                ],
            ),
            ("ticks", vec![]),
            ("healthy", all_inputs),
        ]
    }
}

fn check_unknowns(root: &Element, list: &str, stepping: bool) {
    let indices = indices(root);
    let unknowns: Vec<&Element> = root
        .child("ModelStructure")
        .child(list)
        .children
        .iter()
        .collect();
    let expected = expected_dependencies(stepping);
    assert_eq!(unknowns.len(), expected.len(), "exactly the outputs");
    for (unknown, (name, on)) in unknowns.iter().zip(&expected) {
        assert_eq!(unknown.name, "Unknown");
        // No dependenciesKind: the FMU gives no kinds (docs/interface.md).
        assert_eq!(unknown.attribute_names(), ["index", "dependencies"]);
        assert_eq!(
            unknown.required("index"),
            indices[*name].to_string(),
            "{name}"
        );
        let mut wanted: Vec<u64> = on.iter().map(|n| indices[*n] as u64).collect();
        wanted.sort_unstable();
        let found = common::integers(unknown.required("dependencies"));
        assert_eq!(found, wanted, "{list}: {name}");
    }
}

#[test]
fn outputs_with_their_stepping_dependencies() {
    let (_, root) = description();
    assert_eq!(
        root.child("ModelStructure").child_names(),
        ["Outputs", "InitialUnknowns"],
        "no Derivatives (Co-Simulation, no states exposed)"
    );
    check_unknowns(&root, "Outputs", true);
    // Spot check of the indices themselves: velocity[2] is index 23, on command[2] (2) and
    // measured[2] (5).
    let outputs = root.child("ModelStructure").child("Outputs");
    let velocity2 = outputs
        .children
        .iter()
        .find(|u| u.attribute("index") == Some("23"));
    assert_eq!(
        velocity2.and_then(|u| u.attribute("dependencies")),
        Some("2 5")
    );
}

#[test]
fn initial_unknowns_are_the_outputs_with_their_initial_dependencies() {
    let (_, root) = description();
    // An omitted dependencies list would mean "every known": each is written, "" included.
    check_unknowns(&root, "InitialUnknowns", false);
    let initial = root.child("ModelStructure").child("InitialUnknowns");
    let norm = initial
        .children
        .iter()
        .find(|u| u.attribute("index") == Some("25"));
    assert_eq!(
        norm.and_then(|u| u.attribute("dependencies")),
        Some("4 5 6 10 11 12")
    );
}

#[test]
fn the_index_of_a_dependency_is_never_an_output() {
    let (_, root) = description();
    let variables = scalar_variables(&root);
    for list in ["Outputs", "InitialUnknowns"] {
        for unknown in &root.child("ModelStructure").child(list).children {
            for index in common::integers(unknown.required("dependencies")) {
                let known = variables[index as usize - 1];
                assert_ne!(known.attribute("causality"), Some("output"), "{list}");
                if list == "Outputs" {
                    assert_eq!(known.attribute("causality"), Some("input"));
                }
            }
        }
    }
}
