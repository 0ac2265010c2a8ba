//! The writer on a toy table: the XML is parsed back with quick-xml and compared, element by
//! element, with what the table says.

use std::collections::BTreeSet;

use model_description::units::{self, JOINT_POSITION, JOINT_VELOCITY};
use model_description::writer::{
    documentation_html, format_real, guid, model_description_xml, problems,
};
use model_description::{
    Causality, DefaultExperiment, Dependencies, ModelInfo, ValueRule, Variability, VariableTable,
};
use quick_xml::events::Event;
use quick_xml::reader::Reader;
use sha2::{Digest, Sha256};

#[derive(Clone, Debug)]
struct Toy {
    gain: f64,
    tiny: f64,
    enabled: bool,
    mode: i32,
    command: [f64; 3],
    measured: [f64; 3],
    position: [f64; 3],
    velocity: [f64; 3],
    norm: f64,
}

fn toy_default() -> Toy {
    Toy {
        gain: 2.5,
        tiny: 1e-4,
        enabled: true,
        mode: 2,
        command: [0.0, 0.5, -1.25],
        measured: [0.0; 3],
        position: [0.1, 0.2, 0.3],
        velocity: [0.0; 3],
        norm: 0.0,
    }
}

fn toy_info() -> ModelInfo {
    ModelInfo {
        model_identifier: "fmu_toy",
        model_name: "Toy",
        description: "A toy unit for the writer's tests: <gain> & friends",
        author: "tests",
        version: "0.1.0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 1e-4,
        },
    }
}

/// The toy table; `gain_description` lets a test change one variable.
fn toy_table_with(gain_description: &str) -> VariableTable<Toy> {
    let mut table = VariableTable::new(toy_info(), toy_default);
    table
        .real_per_joint(
            "command",
            Causality::Input,
            Variability::Continuous,
            units::EVERY_JOINT_VOLT,
            "Commanded voltage",
            |m, i| m.command[i],
            Some(|m, i, v| m.command[i] = v),
        )
        .rule(ValueRule::AbsBelow(100.0));
    table.real_per_joint(
        "measured",
        Causality::Input,
        Variability::Continuous,
        JOINT_POSITION,
        "Measured position",
        |m, i| m.measured[i],
        Some(|m, i, v| m.measured[i] = v),
    );
    table
        .real(
            "gain",
            Causality::Parameter,
            Variability::Tunable,
            units::ONE,
            gain_description,
            |m, _| m.gain,
            Some(|m, _, v| m.gain = v),
        )
        .rule(ValueRule::Positive);
    table.real(
        "tiny",
        Causality::Parameter,
        Variability::Fixed,
        units::SECOND,
        "A small time",
        |m, _| m.tiny,
        Some(|m, _, v| m.tiny = v),
    );
    table.boolean(
        "enabled",
        Causality::Parameter,
        Variability::Fixed,
        "Switch",
        |m, _| m.enabled,
        Some(|m, _, v| m.enabled = v),
    );
    table.integer(
        "mode",
        Causality::Parameter,
        Variability::Fixed,
        "Mode",
        (0, 3),
        |m, _| m.mode,
        Some(|m, _, v| m.mode = v),
    );
    table
        .real_per_joint(
            "position",
            Causality::Output,
            Variability::Continuous,
            JOINT_POSITION,
            "Position",
            |m, i| m.position[i],
            None,
        )
        .depends_on(Dependencies::Nothing);
    table
        .real_per_joint(
            "velocity",
            Causality::Output,
            Variability::Continuous,
            JOINT_VELOCITY,
            "Velocity",
            |m, i| m.velocity[i],
            None,
        )
        .depends_on(Dependencies::OwnJointInputs);
    table.real(
        "norm",
        Causality::Output,
        Variability::Continuous,
        units::ONE,
        "A norm",
        |m, _| m.norm,
        None,
    );
    table
}

fn toy_table() -> VariableTable<Toy> {
    toy_table_with("Gain")
}

/// A parsed element: name, attributes in document order, children.
#[derive(Debug)]
struct Element {
    name: String,
    attributes: Vec<(String, String)>,
    children: Vec<Element>,
}

impl Element {
    fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(key, _)| key == name)
            .map(|(_, value)| value.as_str())
    }

    fn child(&self, name: &str) -> &Element {
        let found = self.children.iter().find(|c| c.name == name);
        assert!(found.is_some(), "<{}> has no <{name}>", self.name);
        found.unwrap_or(self)
    }

    fn child_names(&self) -> Vec<&str> {
        self.children.iter().map(|c| c.name.as_str()).collect()
    }

    fn walk<'a>(&'a self, out: &mut Vec<&'a Element>) {
        out.push(self);
        for child in &self.children {
            child.walk(out);
        }
    }
}

fn element_of(start: &quick_xml::events::BytesStart<'_>) -> Element {
    let attributes = start
        .attributes()
        .map(|attribute| {
            let attribute = attribute.unwrap_or_else(|e| panic!("bad attribute: {e}"));
            let key = attribute.key.as_ref().to_owned();
            let value = attribute
                .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                .unwrap_or_else(|e| panic!("bad attribute value: {e}"))
                .into_owned();
            (key, value)
        })
        .collect();
    Element {
        name: start.name().as_ref().to_owned(),
        attributes,
        children: Vec::new(),
    }
}

/// Parses the whole document; panics (fails the test) on malformed XML.
fn parse(xml: &str) -> Element {
    let mut reader = Reader::from_str(xml);
    let mut stack: Vec<Element> = vec![Element {
        name: "#document".to_owned(),
        attributes: Vec::new(),
        children: Vec::new(),
    }];
    loop {
        match reader.read_event() {
            Ok(Event::Start(start)) => stack.push(element_of(&start)),
            Ok(Event::Empty(start)) => {
                let element = element_of(&start);
                if let Some(parent) = stack.last_mut() {
                    parent.children.push(element);
                }
            }
            Ok(Event::End(_)) => {
                let element = stack.pop();
                match (element, stack.last_mut()) {
                    (Some(element), Some(parent)) => parent.children.push(element),
                    _ => panic!("unbalanced end tag"),
                }
            }
            Ok(Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("malformed XML at {}: {e}", reader.buffer_position()),
        }
    }
    assert_eq!(stack.len(), 1, "unclosed elements");
    let mut document = stack.pop().unwrap_or_else(|| panic!("empty stack"));
    assert_eq!(document.children.len(), 1, "one root element");
    document.children.remove(0)
}

fn parsed_toy() -> (String, Element) {
    let xml = model_description_xml(&toy_table());
    let root = parse(&xml);
    (xml, root)
}

#[test]
fn root_attributes_and_schema_element_order() {
    let (xml, root) = parsed_toy();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"));
    assert_eq!(root.name, "fmiModelDescription");
    let keys: Vec<&str> = root.attributes.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(
        keys,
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
    assert!(!xml.contains("generationDateAndTime"));
    // fmi2ModelDescription.xsd: ModelExchange?, CoSimulation?, UnitDefinitions?,
    // TypeDefinitions?, LogCategories?, DefaultExperiment?, VendorAnnotations?, ModelVariables,
    // ModelStructure.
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
    let (_, root) = parsed_toy();
    let cs = root.child("CoSimulation");
    assert_eq!(cs.attribute("modelIdentifier"), Some("fmu_toy"));
    for (flag, value) in [
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ] {
        assert_eq!(cs.attribute(flag), Some(value), "{flag}");
    }
    let experiment = root.child("DefaultExperiment");
    assert_eq!(experiment.attribute("startTime"), Some("0.0"));
    assert_eq!(experiment.attribute("stopTime"), Some("10.0"));
    assert_eq!(experiment.attribute("stepSize"), Some("0.0001"));
    let categories: Vec<&str> = root
        .child("LogCategories")
        .children
        .iter()
        .filter_map(|c| c.attribute("name"))
        .collect();
    let expected: Vec<&str> = model_description::LOG_CATEGORIES
        .iter()
        .map(|(n, _)| *n)
        .collect();
    assert_eq!(categories, expected);
}

#[test]
fn every_real_has_a_declared_unit_and_every_declared_unit_is_used() {
    let (_, root) = parsed_toy();
    let declared: Vec<&str> = root
        .child("UnitDefinitions")
        .children
        .iter()
        .map(|u| u.attribute("name").unwrap_or(""))
        .collect();
    let mut used = BTreeSet::new();
    for variable in &root.child("ModelVariables").children {
        let typed = &variable.children[0];
        if typed.name == "Real" {
            let unit = typed.attribute("unit");
            assert!(
                unit.is_some(),
                "{:?} has no unit",
                variable.attribute("name")
            );
            used.insert(unit.unwrap_or(""));
        } else {
            assert_eq!(typed.attribute("unit"), None);
        }
    }
    let declared_set: BTreeSet<&str> = declared.iter().copied().collect();
    assert_eq!(declared_set, used);
    assert_eq!(
        declared.len(),
        declared_set.len(),
        "each unit declared once"
    );
    assert!(
        declared.windows(2).all(|w| w[0] < w[1]),
        "sorted by name: {declared:?}"
    );
}

#[test]
fn base_units_carry_nonzero_exponents_only() {
    let (_, root) = parsed_toy();
    let units = &root.child("UnitDefinitions").children;
    let base_of = |name: &str| -> Vec<(String, String)> {
        let unit = units.iter().find(|u| u.attribute("name") == Some(name));
        assert!(unit.is_some(), "unit {name} missing");
        unit.map(|u| u.child("BaseUnit").attributes.clone())
            .unwrap_or_default()
    };
    // V = kg·m²·s⁻³·A⁻¹, in schema order.
    assert_eq!(
        base_of("V"),
        [("kg", "1"), ("m", "2"), ("s", "-3"), ("A", "-1")]
            .map(|(k, v)| (k.to_owned(), v.to_owned()))
    );
    assert_eq!(
        base_of("rad/s"),
        [("s", "-1"), ("rad", "1")].map(|(k, v)| (k.to_owned(), v.to_owned()))
    );
    // Dimensionless: a BaseUnit with every exponent at its default 0.
    assert_eq!(base_of("1"), Vec::<(String, String)>::new());
}

#[test]
fn variables_attributes_and_start_values() {
    let (xml, root) = parsed_toy();
    let table = toy_table();
    let variables = &root.child("ModelVariables").children;
    assert_eq!(variables.len(), table.variables().len());
    assert!(!xml.contains("initial="), "no initial attribute anywhere");
    let expected_keys = [
        "name",
        "valueReference",
        "description",
        "causality",
        "variability",
    ];
    let instance = toy_default();
    for (parsed, variable) in variables.iter().zip(table.variables()) {
        let keys: Vec<&str> = parsed.attributes.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, expected_keys);
        assert_eq!(parsed.attribute("name"), Some(variable.name.as_str()));
        assert_eq!(
            parsed.attribute("valueReference"),
            Some(variable.value_reference.to_string().as_str())
        );
        let typed = &parsed.children[0];
        assert_eq!(parsed.children.len(), 1);
        let start = typed.attribute("start");
        match parsed.attribute("causality") {
            Some("output") => assert_eq!(start, None, "{} has a start", variable.name),
            Some("input" | "parameter") => {
                assert!(start.is_some(), "{} has no start", variable.name)
            }
            other => panic!("unexpected causality {other:?}"),
        }
    }
    // Start values are read off the default instance through the getters and round-trip.
    let start_of = |name: &str| {
        variables
            .iter()
            .find(|v| v.attribute("name") == Some(name))
            .and_then(|v| v.children[0].attribute("start"))
            .map(str::to_owned)
    };
    for (joint, value) in instance.command.iter().enumerate() {
        let text = start_of(&format!("command[{}]", joint + 1));
        let parsed: Option<f64> = text.as_deref().and_then(|t| t.parse().ok());
        assert_eq!(parsed.map(f64::to_bits), Some(value.to_bits()));
    }
    assert_eq!(start_of("gain").as_deref(), Some("2.5"));
    assert_eq!(start_of("tiny").as_deref(), Some("0.0001"));
    assert_eq!(start_of("enabled").as_deref(), Some("true"));
    assert_eq!(start_of("mode").as_deref(), Some("2"));
    let mode = variables
        .iter()
        .find(|v| v.attribute("name") == Some("mode"));
    let mode_type = mode.map(|v| &v.children[0]);
    assert_eq!(mode_type.map(|t| t.name.as_str()), Some("Integer"));
    assert_eq!(mode_type.and_then(|t| t.attribute("min")), Some("0"));
    assert_eq!(mode_type.and_then(|t| t.attribute("max")), Some("3"));
    let enabled = variables
        .iter()
        .find(|v| v.attribute("name") == Some("enabled"));
    assert_eq!(
        enabled.map(|v| v.children[0].name.as_str()),
        Some("Boolean")
    );
    assert_eq!(
        enabled.and_then(|v| v.attribute("variability")),
        Some("fixed")
    );
    let gain = variables
        .iter()
        .find(|v| v.attribute("name") == Some("gain"));
    assert_eq!(
        gain.and_then(|v| v.attribute("variability")),
        Some("tunable")
    );
}

#[test]
fn model_structure_indices_and_dependencies() {
    let (_, root) = parsed_toy();
    let variables = &root.child("ModelVariables").children;
    let index_of = |name: &str| {
        variables
            .iter()
            .position(|v| v.attribute("name") == Some(name))
            .map(|p| (p + 1).to_string())
            .unwrap_or_else(|| panic!("no {name}"))
    };
    let outputs: Vec<String> = variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.attribute("causality") == Some("output"))
        .map(|(p, _)| (p + 1).to_string())
        .collect();
    let structure = root.child("ModelStructure");
    assert_eq!(structure.child_names(), ["Outputs", "InitialUnknowns"]);
    let unknowns = &structure.child("Outputs").children;
    let listed: Vec<&str> = unknowns
        .iter()
        .filter_map(|u| u.attribute("index"))
        .collect();
    assert_eq!(listed, outputs);
    let dependencies_of = |name: &str| {
        let index = index_of(name);
        unknowns
            .iter()
            .find(|u| u.attribute("index") == Some(index.as_str()))
            .and_then(|u| u.attribute("dependencies"))
            .map(str::to_owned)
    };
    // Nothing: dependencies="" (no direct feedthrough).
    assert_eq!(dependencies_of("position[2]").as_deref(), Some(""));
    // OwnJointInputs: the inputs ending in the same [i].
    assert_eq!(
        dependencies_of("velocity[2]"),
        Some(format!(
            "{} {}",
            index_of("command[2]"),
            index_of("measured[2]")
        ))
    );
    // AllInputs (the default of an output): every input, ascending.
    let all_inputs: Vec<String> = ["command", "measured"]
        .iter()
        .flat_map(|n| (1..=3).map(move |j| format!("{n}[{j}]")))
        .map(|n| index_of(&n))
        .collect();
    assert_eq!(dependencies_of("norm"), Some(all_inputs.join(" ")));
    for unknown in unknowns {
        assert_eq!(unknown.attribute("dependenciesKind"), None);
    }
    let initial: Vec<&Element> = structure.child("InitialUnknowns").children.iter().collect();
    let initial_indices: Vec<&str> = initial
        .iter()
        .filter_map(|u| u.attribute("index"))
        .collect();
    assert_eq!(
        initial_indices, outputs,
        "InitialUnknowns are exactly the outputs"
    );
    for unknown in initial {
        assert_eq!(
            unknown.attributes.len(),
            1,
            "no dependencies on InitialUnknowns"
        );
    }
}

#[test]
fn guid_is_the_hash_of_the_description_without_it() {
    let table = toy_table();
    let xml = model_description_xml(&table);
    let id = guid(&table);
    let groups: Vec<usize> = id
        .trim_start_matches('{')
        .trim_end_matches('}')
        .split('-')
        .map(str::len)
        .collect();
    assert_eq!(groups, [8, 4, 4, 4, 12], "{id}");
    assert!(id.starts_with('{') && id.ends_with('}'));
    assert_eq!(parse(&xml).attribute("guid"), Some(id.as_str()));
    // Take the attribute out again: what is left hashes to the GUID.
    let without = xml.replacen(&format!(" guid=\"{id}\""), "", 1);
    assert_ne!(without, xml);
    let digest = Sha256::digest(without.as_bytes());
    let hex: String = digest[..16].iter().map(|b| format!("{b:02x}")).collect();
    assert_eq!(id.replace(['{', '}', '-'], ""), hex);
}

#[test]
fn output_is_deterministic_and_guid_follows_the_interface() {
    let first = model_description_xml(&toy_table());
    let second = model_description_xml(&toy_table());
    assert_eq!(first, second);
    assert_eq!(guid(&toy_table()), guid(&toy_table()));
    assert_ne!(guid(&toy_table()), guid(&toy_table_with("Another gain")));
}

#[test]
fn guid_changes_with_a_start_value() {
    fn other_default() -> Toy {
        Toy {
            gain: 3.0,
            ..toy_default()
        }
    }
    let mut changed = toy_table();
    changed.default_instance = other_default;
    assert_ne!(guid(&toy_table()), guid(&changed));
}

#[test]
fn reals_print_so_they_round_trip() {
    for value in [
        0.0,
        -0.0,
        1e-4,
        1e-5,
        0.1,
        2.0 / 3.0,
        1e16,
        -1.5e-300,
        std::f64::consts::PI,
    ] {
        let text = format_real(value);
        let back: f64 = text.parse().unwrap_or(f64::NAN);
        assert_eq!(back.to_bits(), value.to_bits(), "{value} printed as {text}");
    }
    assert_eq!(format_real(1e-4), "0.0001");
    assert_eq!(format_real(10.0), "10.0");
    assert_eq!(format_real(f64::INFINITY), "INF");
    assert_eq!(format_real(f64::NAN), "NaN");
}

#[test]
fn toy_table_has_no_problems_and_bad_tables_do() {
    assert_eq!(problems(&toy_table()), Vec::<String>::new());

    fn bad_default() -> Toy {
        Toy {
            gain: -1.0,
            mode: 7,
            ..toy_default()
        }
    }
    let mut bad = toy_table();
    bad.default_instance = bad_default;
    bad.real(
        "gain",
        Causality::Parameter,
        Variability::Fixed,
        units::ONE,
        "Duplicate",
        |m, _| m.gain,
        None,
    );
    bad.real(
        "scalar_own",
        Causality::Output,
        Variability::Continuous,
        units::Unit {
            name: "V",
            base: units::BaseUnit::default(),
        },
        "An output with a conflicting unit",
        |m, _| m.norm,
        None,
    )
    .depends_on(Dependencies::OwnJointInputs);
    let found = problems(&bad).join("\n");
    for expected in [
        "\"gain\" is used twice",
        "start value of \"gain\" is -1",
        "start value of \"mode\" is 7",
        "unit \"V\" has two definitions",
        "\"scalar_own\" depends on its own joint's inputs but has no `[i]` suffix",
    ] {
        assert!(
            found.contains(expected),
            "missing {expected:?} in:\n{found}"
        );
    }
}

#[test]
fn documentation_lists_every_variable_and_the_paper() {
    let table = toy_table();
    let html = documentation_html(&table, "Paper & co, <2024>");
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("Paper &amp; co, &lt;2024&gt;"));
    assert!(html.contains(&guid(&table)));
    for variable in table.variables() {
        assert!(
            html.contains(&format!("<code>{}</code>", variable.name)),
            "{} missing",
            variable.name
        );
    }
    // Well-formed (XHTML-style), so the XML reader accepts it.
    let root = parse(html.trim_start_matches("<!DOCTYPE html>"));
    let mut all = Vec::new();
    root.walk(&mut all);
    let rows = all.iter().filter(|e| e.name == "tr").count();
    // facts table (8 rows) + header row + one row per variable.
    assert_eq!(rows, 8 + 1 + table.variables().len());
    assert_eq!(
        documentation_html(&table, "x"),
        documentation_html(&table, "x")
    );
}
