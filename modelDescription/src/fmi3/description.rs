//! `modelDescription.xml` for FMI 3.0 Co-Simulation, in the element order of
//! `fmi3ModelDescription.xsd`, from the same table as the FMI 2.0 one (docs/fmi3.md): a
//! per-joint quantity is one array variable, value references form one space with `time` at 0,
//! an enumeration is declared as a type, and dependencies are lifted to whole arrays.

use std::collections::BTreeSet;
use std::io;

use quick_xml::events::BytesDecl;
use quick_xml::events::Event;
use quick_xml::Writer;

use crate::guid::instantiation_token;
use crate::table::{VariableTable, LOG_CATEGORIES};
use crate::units::{Unit, SECOND};
use crate::variable::{Causality, Dependencies, EnumerationType, Shape, Value, Variable};
use crate::xml::{format_real, in_memory, start_text, write_unit_definitions, GENERATION_TOOL};
use crate::INDENT;

/// The description of the independent variable `time`.
pub const TIME_DESCRIPTION: &str = "simulation time";

/// `modelDescription.xml` of the table's FMU for FMI 3.0, with its instantiation token.
pub fn model_description_xml<M>(table: &VariableTable<M>) -> String {
    let token = instantiation_token(table);
    in_memory(write_description(table, Some(&token)))
}

/// The unit an FMI 3.0 variable declares: the common unit of its elements, unless the elements
/// differ (joint 3 is prismatic) or the unit "1" is only a convention for a gain whose true
/// unit is mixed or undefined.
pub fn unit_of<M>(variable: &Variable<M>) -> Option<Unit> {
    match &variable.value {
        Value::Real { units, .. } => units.common().filter(|unit| !unit.conventional),
        _ => None,
    }
}

/// The description as FMI 3.0 gives it: for an array whose elements have different units,
/// those units are named in the text since the XML cannot carry them.
fn description_of<M>(variable: &Variable<M>) -> String {
    match &variable.value {
        Value::Real { units, .. } if units.common().is_none() => {
            let names: Vec<&str> = (0..variable.elements())
                .map(|element| units.of(element).name)
                .collect();
            format!(
                "{} (units per joint: {})",
                variable.description,
                names.join(", ")
            )
        }
        _ => variable.description.to_owned(),
    }
}

/// The description, with the `instantiationToken` attribute when one is given (the token is
/// the hash of the description written without it).
pub fn write_description<M>(table: &VariableTable<M>, token: Option<&str>) -> io::Result<Vec<u8>> {
    let info = &table.info;
    let experiment = info.default_experiment;
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', INDENT);
    writer.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let mut root = writer
        .create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", "3.0"))
        .with_attribute(("modelName", info.model_name));
    if let Some(token) = token {
        root = root.with_attribute(("instantiationToken", token));
    }
    let flag = |value: bool| if value { "true" } else { "false" };
    root.with_attribute(("description", info.description))
        .with_attribute(("author", info.author))
        .with_attribute(("version", info.version))
        .with_attribute(("generationTool", GENERATION_TOOL))
        .with_attribute(("variableNamingConvention", "structured"))
        .write_inner_content(|writer| {
            writer
                .create_element("CoSimulation")
                .with_attribute(("modelIdentifier", info.model_identifier))
                .with_attribute(("needsExecutionTool", "false"))
                .with_attribute(("canBeInstantiatedOnlyOncePerProcess", "false"))
                .with_attribute(("canGetAndSetFMUState", "true"))
                .with_attribute(("canSerializeFMUState", "true"))
                .with_attribute((
                    "providesDirectionalDerivatives",
                    flag(info.directional_derivatives),
                ))
                .with_attribute(("providesAdjointDerivatives", "false"))
                .with_attribute(("providesPerElementDependencies", "false"))
                .with_attribute(("canHandleVariableCommunicationStepSize", "true"))
                .with_attribute(("maxOutputDerivativeOrder", "0"))
                .with_attribute(("providesIntermediateUpdate", "false"))
                .with_attribute(("mightReturnEarlyFromDoStep", "false"))
                .with_attribute(("canReturnEarlyAfterIntermediateUpdate", "false"))
                .with_attribute(("hasEventMode", flag(info.event_mode)))
                .with_attribute(("providesEvaluateDiscreteStates", "false"))
                .write_empty()?;
            let units = std::iter::once(SECOND).chain(table.variables().iter().filter_map(unit_of));
            write_unit_definitions(writer, units)?;
            write_type_definitions(writer, table)?;
            writer
                .create_element("LogCategories")
                .write_inner_content(|writer| {
                    for category in LOG_CATEGORIES {
                        writer
                            .create_element("Category")
                            .with_attribute(("name", category.name))
                            .with_attribute(("description", category.fmi3))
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

/// Every enumeration type the table's variables declare, once by name (the name is what
/// `declaredType` refers to; the same type may sit at two addresses, and the lint refuses two
/// different types of one name), in table order.
fn enumeration_types<M>(table: &VariableTable<M>) -> Vec<&'static EnumerationType> {
    let mut types: Vec<&'static EnumerationType> = Vec::new();
    for variable in table.variables() {
        if let Value::Enumeration { declared_type, .. } = &variable.value {
            if !types.iter().any(|known| known.name == declared_type.name) {
                types.push(declared_type);
            }
        }
    }
    types
}

fn write_type_definitions<M>(
    writer: &mut Writer<Vec<u8>>,
    table: &VariableTable<M>,
) -> io::Result<()> {
    let types = enumeration_types(table);
    if types.is_empty() {
        return Ok(());
    }
    writer
        .create_element("TypeDefinitions")
        .write_inner_content(|writer| {
            for declared in types {
                writer
                    .create_element("EnumerationType")
                    .with_attribute(("name", declared.name))
                    .with_attribute(("description", declared.description))
                    .write_inner_content(|writer| {
                        for (name, value, description) in declared.items {
                            writer
                                .create_element("Item")
                                .with_attribute(("name", *name))
                                .with_attribute(("value", value.to_string().as_str()))
                                .with_attribute(("description", *description))
                                .write_empty()?;
                        }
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
            writer
                .create_element("Float64")
                .with_attribute(("name", "time"))
                .with_attribute(("valueReference", "0"))
                .with_attribute(("description", TIME_DESCRIPTION))
                .with_attribute(("causality", "independent"))
                .with_attribute(("variability", "continuous"))
                .with_attribute(("unit", SECOND.name))
                .write_empty()?;
            for (position, variable) in table.variables().iter().enumerate() {
                let reference = table.fmi3().value_reference(position).to_string();
                let description = description_of(variable);
                let mut attributes: Vec<(&str, String)> = vec![
                    ("name", variable.name.to_owned()),
                    ("valueReference", reference),
                    ("description", description),
                    ("causality", variable.causality.name().to_owned()),
                    ("variability", variable.variability.name().to_owned()),
                ];
                let element_name = match &variable.value {
                    Value::Real { rule, .. } => {
                        if let Some(unit) = unit_of(variable) {
                            attributes.push(("unit", unit.name.to_owned()));
                        }
                        if variable.has_start() {
                            let (min, max) = rule.common().map(|r| r.bounds()).unwrap_or_default();
                            if let Some(min) = min {
                                attributes.push(("min", format_real(min)));
                            }
                            if let Some(max) = max {
                                attributes.push(("max", format_real(max)));
                            }
                        }
                        "Float64"
                    }
                    Value::Integer { min, max, .. } => {
                        if (*min, *max) != (i64::MIN, i64::MAX) {
                            attributes.push(("min", min.to_string()));
                            attributes.push(("max", max.to_string()));
                        }
                        "Int64"
                    }
                    Value::Enumeration { declared_type, .. } => {
                        attributes.push(("declaredType", declared_type.name.to_owned()));
                        "Enumeration"
                    }
                    Value::Boolean { .. } => "Boolean",
                };
                if variable.has_start() {
                    let starts: Vec<String> = (0..variable.elements())
                        .filter_map(|element| start_text(variable, element, &instance))
                        .collect();
                    attributes.push(("start", starts.join(" ")));
                }
                let element = writer
                    .create_element(element_name)
                    .with_attributes(attributes.iter().map(|(name, text)| (*name, text.as_str())));
                let dimensions = variable.shape.dimensions();
                if dimensions.is_empty() {
                    element.write_empty()?;
                } else {
                    element.write_inner_content(|writer| {
                        for size in &dimensions {
                            writer
                                .create_element("Dimension")
                                .with_attribute(("start", size.to_string().as_str()))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
                }
            }
            Ok(())
        })?;
    Ok(())
}

/// The value references `dependencies` resolves to for the variable at `position`, lifted to
/// whole arrays (an array depends on another when any of its elements does), ascending.
pub fn dependency_references<M>(
    table: &VariableTable<M>,
    position: usize,
    dependencies: Dependencies,
) -> Vec<u32> {
    let variables = table.variables();
    let view = table.fmi3();
    let inputs = variables
        .iter()
        .enumerate()
        .filter(|(_, variable)| variable.causality == Causality::Input);
    let mut references = BTreeSet::new();
    match dependencies {
        Dependencies::Nothing => {}
        Dependencies::AllInputs => {
            references.extend(inputs.map(|(k, _)| view.value_reference(k)));
        }
        Dependencies::SameJointInputs => {
            let own = variables[position].shape;
            references.extend(
                inputs
                    .filter(|(_, input)| own != Shape::Joints || input.shape == Shape::Joints)
                    .map(|(k, _)| view.value_reference(k)),
            );
        }
        Dependencies::On(list) => {
            for dependency in list {
                if let Some((k, _)) = table.find(dependency.variable()) {
                    references.insert(view.value_reference(k));
                }
            }
        }
    }
    references.into_iter().collect()
}

fn write_model_structure<M>(
    writer: &mut Writer<Vec<u8>>,
    table: &VariableTable<M>,
) -> io::Result<()> {
    let outputs: Vec<(usize, crate::variable::OutputDependencies)> = table
        .variables()
        .iter()
        .enumerate()
        .filter_map(|(position, variable)| match variable.causality {
            Causality::Output(dependencies) => Some((position, dependencies)),
            _ => None,
        })
        .collect();
    let list = |references: Vec<u32>| {
        references
            .iter()
            .map(u32::to_string)
            .collect::<Vec<_>>()
            .join(" ")
    };
    writer
        .create_element("ModelStructure")
        .write_inner_content(|writer| {
            for (position, dependencies) in &outputs {
                writer
                    .create_element("Output")
                    .with_attribute((
                        "valueReference",
                        table.fmi3().value_reference(*position).to_string().as_str(),
                    ))
                    .with_attribute((
                        "dependencies",
                        list(dependency_references(
                            table,
                            *position,
                            dependencies.stepping,
                        ))
                        .as_str(),
                    ))
                    .write_empty()?;
            }
            for (position, dependencies) in &outputs {
                writer
                    .create_element("InitialUnknown")
                    .with_attribute((
                        "valueReference",
                        table.fmi3().value_reference(*position).to_string().as_str(),
                    ))
                    .with_attribute((
                        "dependencies",
                        list(dependency_references(
                            table,
                            *position,
                            dependencies.initial,
                        ))
                        .as_str(),
                    ))
                    .write_empty()?;
            }
            Ok(())
        })?;
    Ok(())
}
