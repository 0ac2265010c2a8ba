//! `modelDescription.xml` for FMI 2.0 Co-Simulation, in the element order of
//! `fmi2ModelDescription.xsd` and by the rules of docs/interface.md ("Model description rules"):
//! inputs and parameters carry a `start` read off the table's default instance, outputs carry
//! none, no variable has an `initial` attribute (the FMI defaults are the ones wanted), and a
//! rule with a bound is declared as `min`/`max`.

use std::collections::BTreeSet;
use std::io;

use quick_xml::events::{BytesDecl, BytesText, Event};
use quick_xml::Writer;

use crate::guid::guid;
use crate::table::{VariableTable, LOG_CATEGORIES};
use crate::variable::{Causality, Dependencies, Dependency, Shape, Value};
use crate::xml::{format_real, in_memory, start_text, write_unit_definitions, GENERATION_TOOL};
use crate::INDENT;

/// `modelDescription.xml` of the table's FMU, with its GUID.
pub fn model_description_xml<M>(table: &VariableTable<M>) -> String {
    let guid = guid(table);
    in_memory(write_description(table, Some(&guid)))
}

/// The 1-based `<ModelVariables>` indices `dependencies` resolves to, for the scalar at
/// `position` of the FMI 2.0 view, ascending.
pub fn dependency_indices<M>(
    table: &VariableTable<M>,
    position: usize,
    dependencies: Dependencies,
) -> Vec<usize> {
    let scalars = table.fmi2().scalars();
    let variables = table.variables();
    let of = &scalars[position];
    let is_input = |index: usize| variables[scalars[index].variable].causality == Causality::Input;
    let mut indices = BTreeSet::new();
    match dependencies {
        Dependencies::Nothing => {}
        Dependencies::AllInputs => indices.extend((0..scalars.len()).filter(|&k| is_input(k))),
        Dependencies::SameJointInputs => indices.extend((0..scalars.len()).filter(|&k| {
            is_input(k)
                && variables[scalars[k].variable].shape == Shape::Joints
                && scalars[k].element == of.element
        })),
        Dependencies::On(list) => {
            let own_shape = variables[of.variable].shape;
            for dependency in list {
                for (k, scalar) in scalars.iter().enumerate() {
                    let variable = &variables[scalar.variable];
                    if variable.name != dependency.variable() {
                        continue;
                    }
                    let same_joint_only = matches!(dependency, Dependency::SameJoint(_))
                        && own_shape == Shape::Joints
                        && variable.shape == Shape::Joints;
                    if !same_joint_only || scalar.element == of.element {
                        indices.insert(k);
                    }
                }
            }
        }
    }
    indices.into_iter().map(|k| k + 1).collect()
}

/// The description, with the `guid` attribute when one is given (the GUID is the hash of the
/// description written without it).
pub fn write_description<M>(table: &VariableTable<M>, guid: Option<&str>) -> io::Result<Vec<u8>> {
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
            let units = table.fmi2().scalars().iter().filter_map(|scalar| {
                match &table.variables()[scalar.variable].value {
                    Value::Real { units, .. } => Some(units.of(scalar.element)),
                    _ => None,
                }
            });
            write_unit_definitions(writer, units)?;
            writer
                .create_element("LogCategories")
                .write_inner_content(|writer| {
                    for category in LOG_CATEGORIES {
                        writer
                            .create_element("Category")
                            .with_attribute(("name", category.name))
                            .with_attribute(("description", category.fmi2))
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

fn write_model_variables<M>(
    writer: &mut Writer<Vec<u8>>,
    table: &VariableTable<M>,
) -> io::Result<()> {
    let instance = (table.default_instance)();
    writer
        .create_element("ModelVariables")
        .write_inner_content(|writer| {
            for (position, scalar) in table.fmi2().scalars().iter().enumerate() {
                let variable = &table.variables()[scalar.variable];
                // The 1-based index that <ModelStructure> refers to, for the reader of the file.
                writer.write_event(Event::Comment(BytesText::from_escaped(format!(
                    " index {} ",
                    position + 1
                ))))?;
                let reference = scalar.value_reference.to_string();
                let mut element = writer
                    .create_element("ScalarVariable")
                    .with_attribute(("name", scalar.name.as_str()))
                    .with_attribute(("valueReference", reference.as_str()));
                if !scalar.description.is_empty() {
                    element = element.with_attribute(("description", scalar.description.as_str()));
                }
                element
                    .with_attribute(("causality", variable.causality.name()))
                    .with_attribute(("variability", variable.variability.name()))
                    .write_inner_content(|writer| {
                        let start = start_text(variable, scalar.element, &instance);
                        let mut attributes: Vec<(&str, String)> = Vec::new();
                        let type_name = match &variable.value {
                            Value::Real { units, rule, .. } => {
                                attributes.push(("unit", units.of(scalar.element).name.to_owned()));
                                if variable.has_start() {
                                    let (min, max) = rule.of(scalar.element).bounds();
                                    if let Some(min) = min {
                                        attributes.push(("min", format_real(min)));
                                    }
                                    if let Some(max) = max {
                                        attributes.push(("max", format_real(max)));
                                    }
                                }
                                "Real"
                            }
                            Value::Integer { min, max, .. } => {
                                if (*min, *max) != (i64::from(i32::MIN), i64::from(i32::MAX)) {
                                    attributes.push(("min", min.to_string()));
                                    attributes.push(("max", max.to_string()));
                                }
                                "Integer"
                            }
                            Value::Enumeration { declared_type, .. } => {
                                let (min, max) = declared_type.range();
                                attributes.push(("min", min.to_string()));
                                attributes.push(("max", max.to_string()));
                                "Integer"
                            }
                            Value::Boolean { .. } => "Boolean",
                        };
                        if let Some(start) = start {
                            attributes.push(("start", start));
                        }
                        writer
                            .create_element(type_name)
                            .with_attributes(
                                attributes.iter().map(|(name, text)| (*name, text.as_str())),
                            )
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
    let outputs: Vec<(usize, crate::variable::OutputDependencies)> = table
        .fmi2()
        .scalars()
        .iter()
        .enumerate()
        .filter_map(
            |(position, scalar)| match table.variables()[scalar.variable].causality {
                Causality::Output(dependencies) => Some((position, dependencies)),
                _ => None,
            },
        )
        .collect();
    let list = |indices: Vec<usize>| {
        indices
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(" ")
    };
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
                    for (position, dependencies) in &outputs {
                        let indices = dependency_indices(table, *position, dependencies.stepping);
                        writer
                            .create_element("Unknown")
                            .with_attribute(("index", (position + 1).to_string().as_str()))
                            .with_attribute(("dependencies", list(indices).as_str()))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            // Exactly the outputs (initial="calculated" by default), each with what it depends on
            // at initialization: an omitted list would mean every known, inputs included.
            writer
                .create_element("InitialUnknowns")
                .write_inner_content(|writer| {
                    for (position, dependencies) in &outputs {
                        let indices = dependency_indices(table, *position, dependencies.initial);
                        writer
                            .create_element("Unknown")
                            .with_attribute(("index", (position + 1).to_string().as_str()))
                            .with_attribute(("dependencies", list(indices).as_str()))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    Ok(())
}
