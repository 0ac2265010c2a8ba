//! Everything written from a [`VariableTable`]: `modelDescription.xml`, its GUID, the FMU's
//! `documentation/index.html`, and the checks a table must pass before it is packaged.
//!
//! The description follows the element order of the FMI 2.0 schema (`fmi2ModelDescription.xsd`)
//! and INTERFACE.md "Model description rules": inputs and parameters carry a `start` read off the
//! table's default instance through the variable's own getter, outputs carry none, and no
//! variable has an `initial` attribute (the FMI defaults are the ones wanted). It has no
//! `generationDateAndTime`, so the same table always gives the same bytes, and the GUID is a hash
//! of those bytes (written without the `guid` attribute): the description with its GUID is
//! reproducible byte for byte, and any change to the interface changes the GUID.

use std::collections::BTreeMap;
use std::io;

use quick_xml::events::{BytesDecl, BytesText, Event};
use quick_xml::Writer;
use sha2::{Digest, Sha256};

use crate::units::Unit;
use crate::variables::{
    BaseType, Causality, Dependencies, ValueRule, Variability, Variable, VariableTable,
    VariableType, LOG_CATEGORIES,
};

/// `generationTool` of the description. It is part of the hashed text, so a new version of this
/// crate is a new GUID, which is what it should be: the writer may have changed the bytes.
pub const GENERATION_TOOL: &str = concat!("model_description ", env!("CARGO_PKG_VERSION"));

/// Spaces per indentation level, in the description and the documentation.
const INDENT: usize = 2;

/// `modelDescription.xml` of the table's FMU, with its GUID.
pub fn model_description_xml<M>(table: &VariableTable<M>) -> String {
    let guid = guid(table);
    in_memory(write_description(table, Some(&guid)))
}

/// The GUID: SHA-256 of the description written without its `guid` attribute, its first 16
/// bytes as `{8-4-4-4-12}` lower-case hex.
pub fn guid<M>(table: &VariableTable<M>) -> String {
    let digest = Sha256::digest(in_memory(write_description(table, None)).as_bytes());
    let hex: String = digest[..16]
        .iter()
        .map(|byte| format!("{byte:02x}"))
        .collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// A Real as the description writes it: the shortest text that parses back to the same `f64`
/// (Rust's `{:?}`: `0.0001`, `1e-5`, `10.0`), which is also an `xs:double`; the non-finite values
/// in their `xs:double` spelling (a table whose start value is non-finite fails [`problems`]).
pub fn format_real(value: f64) -> String {
    if value.is_nan() {
        "NaN".to_owned()
    } else if value == f64::INFINITY {
        "INF".to_owned()
    } else if value == f64::NEG_INFINITY {
        "-INF".to_owned()
    } else {
        format!("{value:?}")
    }
}

/// Every unit the table's Reals use, by name (the order of `<UnitDefinitions>`).
pub fn units_used<M>(table: &VariableTable<M>) -> BTreeMap<&'static str, Unit> {
    let mut units = BTreeMap::new();
    for variable in table.variables() {
        if let VariableType::Real { unit, .. } = &variable.value_type {
            units.entry(unit.name).or_insert(*unit);
        }
    }
    units
}

/// The 1-based `<ModelVariables>` indices an output depends on, for `<ModelStructure>`.
///
/// `OwnJointInputs` of a variable without a `[i]` suffix has no joint to pick: it falls back to
/// every input, which is always a correct (if coarse) answer, and [`problems`] reports it.
pub fn dependency_indices<M>(table: &VariableTable<M>, variable: &Variable<M>) -> Vec<usize> {
    let inputs = table
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, candidate)| candidate.causality == Causality::Input);
    match variable.dependencies {
        Dependencies::Nothing => Vec::new(),
        Dependencies::AllInputs => inputs.map(|(position, _)| position + 1).collect(),
        Dependencies::OwnJointInputs => match joint_suffix(&variable.name) {
            Some(suffix) => inputs
                .filter(|(_, input)| joint_suffix(&input.name) == Some(suffix))
                .map(|(position, _)| position + 1)
                .collect(),
            None => inputs.map(|(position, _)| position + 1).collect(),
        },
    }
}

/// The start value of a variable as the description writes it (`None` for outputs).
pub fn start_text<M>(variable: &Variable<M>, instance: &M) -> Option<String> {
    if !variable.has_start() {
        return None;
    }
    Some(match &variable.value_type {
        VariableType::Real { get, .. } => format_real(get(instance, variable.index)),
        VariableType::Integer { get, .. } => get(instance, variable.index).to_string(),
        VariableType::Boolean { get, .. } => get(instance, variable.index).to_string(),
    })
}

/// What is wrong with a table, in words; empty when it can be packaged. The writer writes any
/// table; the packager refuses one with problems.
pub fn problems<M>(table: &VariableTable<M>) -> Vec<String> {
    let mut problems = Vec::new();
    let info = &table.info;
    if !is_c_identifier(info.model_identifier) {
        problems.push(format!(
            "modelIdentifier \"{}\" is not a C identifier (it names the .so and its symbols' prefix)",
            info.model_identifier
        ));
    }
    let experiment = info.default_experiment;
    if !(experiment.start_time.is_finite()
        && experiment.stop_time.is_finite()
        && experiment.start_time < experiment.stop_time)
    {
        problems.push(format!(
            "DefaultExperiment: startTime {} must be finite and below stopTime {}",
            experiment.start_time, experiment.stop_time
        ));
    }
    if !(experiment.step_size.is_finite() && experiment.step_size > 0.0) {
        problems.push(format!(
            "DefaultExperiment: stepSize {} must be finite and > 0",
            experiment.step_size
        ));
    }

    let mut units: BTreeMap<&str, Unit> = BTreeMap::new();
    let mut names: BTreeMap<&str, usize> = BTreeMap::new();
    let instance = (table.default_instance)();
    for (position, variable) in table.variables().iter().enumerate() {
        let name = variable.name.as_str();
        if let Some(first) = names.insert(name, position) {
            problems.push(format!(
                "variable name \"{name}\" is used twice (positions {} and {})",
                first + 1,
                position + 1
            ));
        }
        if !is_structured_name(name) {
            problems.push(format!(
                "\"{name}\" is not a structured name (identifier, optionally `[n]`, dot-separated)"
            ));
        }
        if table
            .lookup(variable.base_type(), variable.value_reference)
            .map(|v| v.name.as_str())
            != Some(name)
        {
            problems.push(format!(
                "\"{name}\": value reference {} does not lead back to it",
                variable.value_reference
            ));
        }
        if variable.causality == Causality::Output
            && variable.dependencies == Dependencies::OwnJointInputs
            && joint_suffix(name).is_none()
        {
            problems.push(format!(
                "output \"{name}\" depends on its own joint's inputs but has no `[i]` suffix"
            ));
        }
        if variable.base_type() != BaseType::Real && variable.variability == Variability::Continuous
        {
            problems.push(format!("\"{name}\" is not a Real and cannot be continuous"));
        }
        if variable.causality == Causality::Parameter
            && !matches!(
                variable.variability,
                Variability::Fixed | Variability::Tunable
            )
        {
            problems.push(format!("parameter \"{name}\" must be fixed or tunable"));
        }
        if variable.causality == Causality::Input
            && !matches!(
                variable.variability,
                Variability::Continuous | Variability::Discrete
            )
        {
            problems.push(format!("input \"{name}\" must be continuous or discrete"));
        }
        match &variable.value_type {
            VariableType::Real {
                unit, rule, get, ..
            } => {
                if let Some(known) = units.insert(unit.name, *unit) {
                    if known != *unit {
                        problems.push(format!(
                            "unit \"{}\" has two definitions: {:?} and {:?}",
                            unit.name, known.base, unit.base
                        ));
                    }
                }
                if variable.has_start() {
                    let start = get(&instance, variable.index);
                    if let Some(violation) = rule.violation(start) {
                        problems.push(format!(
                            "start value of \"{name}\" is {start}, which breaks its own rule: {violation}"
                        ));
                    }
                }
            }
            VariableType::Integer { min, max, get, .. } => {
                if min > max {
                    problems.push(format!("\"{name}\": empty range {min}..={max}"));
                }
                let start = get(&instance, variable.index);
                if variable.has_start() && !(*min..=*max).contains(&start) {
                    problems.push(format!(
                        "start value of \"{name}\" is {start}, outside {min}..={max}"
                    ));
                }
            }
            VariableType::Boolean { .. } => {}
        }
    }
    problems
}

/// `documentation/index.html`: what the unit is, its variables and the paper it implements.
pub fn documentation_html<M>(table: &VariableTable<M>, paper_reference: &str) -> String {
    in_memory(write_documentation(table, paper_reference))
}

fn write_description<M>(table: &VariableTable<M>, guid: Option<&str>) -> io::Result<Vec<u8>> {
    let info = &table.info;
    let experiment = info.default_experiment;
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', INDENT);
    writer.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;

    let mut root = writer
        .create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", "2.0"))
        .with_attribute(("modelName", info.model_name));
    if let Some(guid) = guid {
        root = root.with_attribute(("guid", guid));
    }
    root.with_attribute(("description", info.description))
        .with_attribute(("author", info.author))
        .with_attribute(("version", info.version))
        .with_attribute(("generationTool", GENERATION_TOOL))
        .with_attribute(("variableNamingConvention", "structured"))
        .with_attribute(("numberOfEventIndicators", "0"))
        .write_inner_content(|writer| {
            writer
                .create_element("CoSimulation")
                .with_attribute(("modelIdentifier", info.model_identifier))
                .with_attribute(("needsExecutionTool", "false"))
                .with_attribute(("canHandleVariableCommunicationStepSize", "true"))
                .with_attribute(("canInterpolateInputs", "false"))
                .with_attribute(("maxOutputDerivativeOrder", "0"))
                .with_attribute(("canRunAsynchronuously", "false"))
                .with_attribute(("canBeInstantiatedOnlyOncePerProcess", "false"))
                .with_attribute(("canNotUseMemoryManagementFunctions", "true"))
                .with_attribute(("canGetAndSetFMUstate", "true"))
                .with_attribute(("canSerializeFMUstate", "true"))
                .with_attribute(("providesDirectionalDerivative", "false"))
                .write_empty()?;
            write_unit_definitions(writer, table)?;
            writer
                .create_element("LogCategories")
                .write_inner_content(|writer| {
                    for (name, description) in LOG_CATEGORIES {
                        writer
                            .create_element("Category")
                            .with_attribute(("name", name))
                            .with_attribute(("description", description))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            writer
                .create_element("DefaultExperiment")
                .with_attribute(("startTime", format_real(experiment.start_time).as_str()))
                .with_attribute(("stopTime", format_real(experiment.stop_time).as_str()))
                .with_attribute(("stepSize", format_real(experiment.step_size).as_str()))
                .write_empty()?;
            write_model_variables(writer, table)?;
            write_model_structure(writer, table)?;
            Ok(())
        })?;
    let mut bytes = writer.into_inner();
    bytes.push(b'\n');
    Ok(bytes)
}

fn write_unit_definitions<M>(
    writer: &mut Writer<Vec<u8>>,
    table: &VariableTable<M>,
) -> io::Result<()> {
    let units = units_used(table);
    if units.is_empty() {
        return Ok(());
    }
    writer
        .create_element("UnitDefinitions")
        .write_inner_content(|writer| {
            for unit in units.values() {
                writer
                    .create_element("Unit")
                    .with_attribute(("name", unit.name))
                    .write_inner_content(|writer| {
                        // Schema order of the exponents: kg, m, s, A, K, mol, cd, rad. Zero exponents
                        // are the default and left out, so a dimensionless unit is `<BaseUnit/>`:
                        // defined, with every exponent 0 (no BaseUnit would mean "not defined").
                        let base = unit.base;
                        let exponents = [
                            ("kg", base.kg),
                            ("m", base.m),
                            ("s", base.s),
                            ("A", base.a),
                            ("rad", base.rad),
                        ];
                        let texts: Vec<(&str, String)> = exponents
                            .iter()
                            .filter(|(_, exponent)| *exponent != 0)
                            .map(|(name, exponent)| (*name, exponent.to_string()))
                            .collect();
                        writer
                            .create_element("BaseUnit")
                            .with_attributes(
                                texts.iter().map(|(name, text)| (*name, text.as_str())),
                            )
                            .write_empty()?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_model_variables<M>(
    writer: &mut Writer<Vec<u8>>,
    table: &VariableTable<M>,
) -> io::Result<()> {
    let instance = (table.default_instance)();
    writer
        .create_element("ModelVariables")
        .write_inner_content(|writer| {
            for (position, variable) in table.variables().iter().enumerate() {
                // The 1-based index that <ModelStructure> refers to, for the reader of the file.
                writer.write_event(Event::Comment(BytesText::from_escaped(format!(
                    " index {} ",
                    position + 1
                ))))?;
                let reference = variable.value_reference.to_string();
                let mut element = writer
                    .create_element("ScalarVariable")
                    .with_attribute(("name", variable.name.as_str()))
                    .with_attribute(("valueReference", reference.as_str()));
                if !variable.description.is_empty() {
                    element =
                        element.with_attribute(("description", variable.description.as_str()));
                }
                element
                    .with_attribute(("causality", causality_name(variable.causality)))
                    .with_attribute(("variability", variability_name(variable.variability)))
                    .write_inner_content(|writer| {
                        let start = start_text(variable, &instance);
                        let typed = match &variable.value_type {
                            VariableType::Real { unit, .. } => writer
                                .create_element("Real")
                                .with_attribute(("unit", unit.name)),
                            VariableType::Integer { min, max, .. } => {
                                let mut element = writer.create_element("Integer");
                                if (*min, *max) != (i32::MIN, i32::MAX) {
                                    element = element
                                        .with_attribute(("min", min.to_string().as_str()))
                                        .with_attribute(("max", max.to_string().as_str()));
                                }
                                element
                            }
                            VariableType::Boolean { .. } => writer.create_element("Boolean"),
                        };
                        match &start {
                            Some(start) => typed.with_attribute(("start", start.as_str())),
                            None => typed,
                        }
                        .write_empty()?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_model_structure<M>(
    writer: &mut Writer<Vec<u8>>,
    table: &VariableTable<M>,
) -> io::Result<()> {
    let outputs: Vec<(usize, &Variable<M>)> = table
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, variable)| variable.causality == Causality::Output)
        .map(|(position, variable)| (position + 1, variable))
        .collect();
    writer
        .create_element("ModelStructure")
        .write_inner_content(|writer| {
            // Both lists must have at least one element when present: leave them out when empty.
            if outputs.is_empty() {
                return Ok(());
            }
            writer
                .create_element("Outputs")
                .write_inner_content(|writer| {
                    for (index, variable) in &outputs {
                        let dependencies = dependency_indices(table, variable)
                            .iter()
                            .map(usize::to_string)
                            .collect::<Vec<_>>()
                            .join(" ");
                        writer
                            .create_element("Unknown")
                            .with_attribute(("index", index.to_string().as_str()))
                            .with_attribute(("dependencies", dependencies.as_str()))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            // Exactly the outputs (initial="calculated" by default), dependencies omitted: each
            // depends on all knowns at initialization.
            writer
                .create_element("InitialUnknowns")
                .write_inner_content(|writer| {
                    for (index, _) in &outputs {
                        writer
                            .create_element("Unknown")
                            .with_attribute(("index", index.to_string().as_str()))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    Ok(())
}

fn write_documentation<M>(table: &VariableTable<M>, paper_reference: &str) -> io::Result<Vec<u8>> {
    let info = &table.info;
    let experiment = info.default_experiment;
    let guid = guid(table);
    let instance = (table.default_instance)();
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', INDENT);
    writer.write_event(Event::DocType(BytesText::from_escaped("html")))?;
    writer
        .create_element("html")
        .with_attribute(("lang", "en"))
        .write_inner_content(|writer| {
            writer
                .create_element("head")
                .write_inner_content(|writer| {
                    writer
                        .create_element("meta")
                        .with_attribute(("charset", "utf-8"))
                        .write_empty()?;
                    writer
                        .create_element("title")
                        .write_text_content(BytesText::new(&format!(
                            "{}: {}",
                            info.model_identifier, info.model_name
                        )))?;
                    writer
                        .create_element("style")
                        .write_text_content(BytesText::from_escaped(
                            "body{font-family:sans-serif;max-width:70em;margin:2em auto} \
                 table{border-collapse:collapse} \
                 th,td{border:1px solid #999;padding:.2em .5em;text-align:left} \
                 code{font-size:95%}",
                        ))?;
                    Ok(())
                })?;
            writer
                .create_element("body")
                .write_inner_content(|writer| {
                    writer
                        .create_element("h1")
                        .write_text_content(BytesText::new(info.model_name))?;
                    writer
                        .create_element("p")
                        .write_text_content(BytesText::new(info.description))?;
                    writer
                        .create_element("table")
                        .write_inner_content(|writer| {
                            let facts = [
                                ("Standard", "FMI 2.0 Co-Simulation, linux64".to_owned()),
                                ("modelIdentifier", info.model_identifier.to_owned()),
                                (
                                    "Binary",
                                    format!("binaries/linux64/{}.so", info.model_identifier),
                                ),
                                ("GUID", guid.clone()),
                                ("Version", info.version.to_owned()),
                                ("Author", info.author.to_owned()),
                                (
                                    "Default experiment",
                                    format!(
                                        "startTime {}, stopTime {}, stepSize {}",
                                        format_real(experiment.start_time),
                                        format_real(experiment.stop_time),
                                        format_real(experiment.step_size)
                                    ),
                                ),
                                ("Generated by", GENERATION_TOOL.to_owned()),
                            ];
                            for (what, value) in &facts {
                                writer.create_element("tr").write_inner_content(|writer| {
                                    writer
                                        .create_element("th")
                                        .write_text_content(BytesText::new(what))?;
                                    writer
                                        .create_element("td")
                                        .write_text_content(BytesText::new(value))?;
                                    Ok(())
                                })?;
                            }
                            Ok(())
                        })?;

                    writer
                        .create_element("h2")
                        .write_text_content(BytesText::new("Variables"))?;
                    writer.create_element("p").write_text_content(BytesText::new(
                "Structured names, 1-based per joint. Inputs and parameters show their start \
                 value; outputs are calculated. Accepted values are checked at fmi2Set*; \
                 non-finite values are always refused.",
            ))?;
                    writer
                        .create_element("table")
                        .write_inner_content(|writer| {
                            writer.create_element("tr").write_inner_content(|writer| {
                                for heading in [
                                    "name",
                                    "value reference",
                                    "type",
                                    "causality",
                                    "variability",
                                    "unit",
                                    "start",
                                    "accepted values",
                                    "description",
                                ] {
                                    writer
                                        .create_element("th")
                                        .write_text_content(BytesText::new(heading))?;
                                }
                                Ok(())
                            })?;
                            for variable in table.variables() {
                                let (type_name, unit, accepted) = match &variable.value_type {
                                    VariableType::Real { unit, rule, .. } => {
                                        ("Real", unit.name.to_owned(), rule_text(*rule))
                                    }
                                    VariableType::Integer { min, max, .. } => {
                                        ("Integer", String::new(), format!("{min} … {max}"))
                                    }
                                    VariableType::Boolean { .. } => {
                                        ("Boolean", String::new(), "true, false".to_owned())
                                    }
                                };
                                let accepted = if variable.causality == Causality::Output {
                                    String::new()
                                } else {
                                    accepted
                                };
                                let cells = [
                                    variable.name.clone(),
                                    variable.value_reference.to_string(),
                                    type_name.to_owned(),
                                    causality_name(variable.causality).to_owned(),
                                    variability_name(variable.variability).to_owned(),
                                    unit,
                                    start_text(variable, &instance).unwrap_or_default(),
                                    accepted,
                                    variable.description.clone(),
                                ];
                                writer.create_element("tr").write_inner_content(|writer| {
                                    for (column, cell) in cells.iter().enumerate() {
                                        let element = writer.create_element("td");
                                        if column == 0 {
                                            element.write_inner_content(|writer| {
                                                writer
                                                    .create_element("code")
                                                    .write_text_content(BytesText::new(cell))?;
                                                Ok(())
                                            })?;
                                        } else {
                                            element.write_text_content(BytesText::new(cell))?;
                                        }
                                    }
                                    Ok(())
                                })?;
                            }
                            Ok(())
                        })?;

                    writer
                        .create_element("h2")
                        .write_text_content(BytesText::new("Reference"))?;
                    writer
                        .create_element("p")
                        .write_text_content(BytesText::new(paper_reference))?;
                    Ok(())
                })?;
            Ok(())
        })?;
    let mut bytes = writer.into_inner();
    bytes.push(b'\n');
    Ok(bytes)
}

/// The writers above write into a `Vec<u8>`, whose `io::Write` never fails, from `&str`s only.
fn in_memory(written: io::Result<Vec<u8>>) -> String {
    #[allow(clippy::expect_used)] // infallible: io::Write for Vec<u8> never returns an error
    let bytes = written.expect("writing XML into a Vec<u8> cannot fail");
    String::from_utf8_lossy(&bytes).into_owned()
}

fn causality_name(causality: Causality) -> &'static str {
    match causality {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

fn variability_name(variability: Variability) -> &'static str {
    match variability {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn rule_text(rule: ValueRule) -> String {
    match rule {
        ValueRule::Finite => "finite".to_owned(),
        ValueRule::Positive => "> 0".to_owned(),
        ValueRule::NonNegative => "≥ 0".to_owned(),
        ValueRule::AbsBelow(bound) => format!("|value| < {}", format_real(bound)),
    }
}

/// `"[2]"` of `"q[2]"`: the joint a per-joint variable belongs to.
fn joint_suffix(name: &str) -> Option<&str> {
    let open = name.rfind('[')?;
    let suffix = &name[open..];
    let digits = suffix.strip_prefix('[')?.strip_suffix(']')?;
    (!digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())).then_some(suffix)
}

fn is_c_identifier(text: &str) -> bool {
    let mut bytes = text.bytes();
    matches!(bytes.next(), Some(b) if b == b'_' || b.is_ascii_alphabetic())
        && bytes.all(|b| b == b'_' || b.is_ascii_alphanumeric())
}

/// The `structured` naming convention of FMI 2.0 without quoted names and `der(...)`:
/// `name[1]`, `a.b[2].c`, `a[1,2]`.
fn is_structured_name(name: &str) -> bool {
    name.split('.').all(|part| {
        let (identifier, indices) = match part.find('[') {
            Some(open) => (&part[..open], Some(&part[open..])),
            None => (part, None),
        };
        is_c_identifier(identifier)
            && indices.is_none_or(|indices| {
                indices
                    .strip_prefix('[')
                    .and_then(|rest| rest.strip_suffix(']'))
                    .is_some_and(|list| {
                        list.split(',').all(|index| {
                            !index.is_empty() && index.bytes().all(|b| b.is_ascii_digit())
                        })
                    })
            })
    })
}
