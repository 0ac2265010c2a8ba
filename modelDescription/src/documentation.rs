//! `documentation/index.html` of an FMU: what the unit is, its variables as the standard of the
//! FMU names them, and what it implements.

use std::io;

use quick_xml::events::{BytesText, Event};
use quick_xml::Writer;

use crate::guid::{guid, instantiation_token};
use crate::table::VariableTable;
use crate::units::SECOND;
use crate::variable::{Standard, Value, Variable};
use crate::xml::{format_real, in_memory, start_text, GENERATION_TOOL};
use crate::{fmi3, INDENT};

/// The documentation page of the table's FMU in `standard`.
pub fn documentation_html<M>(table: &VariableTable<M>, standard: Standard) -> String {
    in_memory(write_documentation(table, standard))
}

/// One row of the variables table.
struct Row {
    name: String,
    value_reference: String,
    type_name: &'static str,
    causality: &'static str,
    variability: &'static str,
    unit: String,
    start: String,
    accepted: String,
    description: String,
}

fn accepted<M>(variable: &Variable<M>, element: Option<usize>) -> String {
    if variable.causality.is_output() {
        return String::new();
    }
    match &variable.value {
        Value::Real { rule, .. } => match element {
            Some(element) => rule.of(element).text(),
            None => match rule.common() {
                Some(rule) => rule.text(),
                None => (0..variable.elements())
                    .map(|element| rule.of(element).text())
                    .collect::<Vec<_>>()
                    .join("; "),
            },
        },
        Value::Integer { min, max, .. } => format!("{min} … {max}"),
        Value::Enumeration { declared_type, .. } => declared_type.items_text(),
        Value::Boolean { .. } => "true, false".to_owned(),
    }
}

fn type_name<M>(variable: &Variable<M>, standard: Standard) -> &'static str {
    match (&variable.value, standard) {
        (Value::Real { .. }, Standard::Fmi2) => "Real",
        (Value::Real { .. }, Standard::Fmi3) => "Float64",
        (Value::Integer { .. }, Standard::Fmi2) => "Integer",
        (Value::Integer { .. }, Standard::Fmi3) => "Int64",
        (Value::Enumeration { .. }, Standard::Fmi2) => "Integer",
        (Value::Enumeration { .. }, Standard::Fmi3) => "Enumeration",
        (Value::Boolean { .. }, _) => "Boolean",
    }
}

fn rows<M>(table: &VariableTable<M>, standard: Standard) -> Vec<Row> {
    let instance = (table.default_instance)();
    let variables = table.variables();
    match standard {
        Standard::Fmi2 => table
            .fmi2()
            .scalars()
            .iter()
            .map(|scalar| {
                let variable = &variables[scalar.variable];
                Row {
                    name: scalar.name.clone(),
                    value_reference: scalar.value_reference.to_string(),
                    type_name: type_name(variable, standard),
                    causality: variable.causality.name(),
                    variability: variable.variability.name(),
                    unit: match &variable.value {
                        Value::Real { units, .. } => units.of(scalar.element).name.to_owned(),
                        _ => String::new(),
                    },
                    start: start_text(variable, scalar.element, &instance).unwrap_or_default(),
                    accepted: accepted(variable, Some(scalar.element)),
                    description: scalar.description.clone(),
                }
            })
            .collect(),
        Standard::Fmi3 => std::iter::once(time_row())
            .chain(variables.iter().enumerate().map(|(position, variable)| {
                let dimensions = variable.shape.dimensions();
                let shape = if dimensions.is_empty() {
                    String::new()
                } else {
                    let sizes: Vec<String> = dimensions.iter().map(usize::to_string).collect();
                    format!(" [{}]", sizes.join("×"))
                };
                let starts: Vec<String> = (0..variable.elements())
                    .filter_map(|element| start_text(variable, element, &instance))
                    .collect();
                Row {
                    name: format!("{}{shape}", variable.name),
                    value_reference: table.fmi3().value_reference(position).to_string(),
                    type_name: type_name(variable, standard),
                    causality: variable.causality.name(),
                    variability: variable.variability.name(),
                    unit: match &variable.value {
                        Value::Real { units, .. } => match fmi3::unit_of(variable) {
                            Some(unit) => unit.name.to_owned(),
                            // Units that differ per element are listed, as the description
                            // names them; a "1" that is only a convention is no unit here,
                            // as in the description.
                            None if units.common().is_none() => (0..variable.elements())
                                .map(|element| units.of(element).name)
                                .collect::<Vec<_>>()
                                .join(", "),
                            None => String::new(),
                        },
                        _ => String::new(),
                    },
                    start: starts.join(" "),
                    accepted: accepted(variable, None),
                    description: variable.description.to_owned(),
                }
            }))
            .collect(),
    }
}

/// The independent variable of FMI 3.0, first in its description.
fn time_row() -> Row {
    Row {
        name: "time".to_owned(),
        value_reference: fmi3::TIME_VALUE_REFERENCE.to_string(),
        type_name: "Float64",
        causality: "independent",
        variability: "continuous",
        unit: SECOND.name.to_owned(),
        start: String::new(),
        accepted: String::new(),
        description: fmi3::TIME_DESCRIPTION.to_owned(),
    }
}

fn write_documentation<M>(table: &VariableTable<M>, standard: Standard) -> io::Result<Vec<u8>> {
    let info = &table.info;
    let experiment = info.default_experiment;
    let (standard_text, binary, identity_name, identity) = match standard {
        Standard::Fmi2 => (
            "FMI 2.0 Co-Simulation, linux64",
            format!("binaries/linux64/{}.so", info.model_identifier),
            "GUID",
            guid(table),
        ),
        Standard::Fmi3 => (
            "FMI 3.0 Co-Simulation, x86_64-linux",
            format!("binaries/x86_64-linux/{}.so", info.model_identifier),
            "instantiationToken",
            instantiation_token(table),
        ),
    };
    let facts = [
        ("Standard", standard_text.to_owned()),
        ("modelIdentifier", info.model_identifier.to_owned()),
        ("Binary", binary),
        (identity_name, identity),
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
        (
            "Licenses",
            "documentation/licenses/license.txt: this project's license and the notices of \
             every crate linked into the binary"
                .to_owned(),
        ),
    ];
    let naming = match standard {
        Standard::Fmi2 => {
            "Structured names, 1-based per joint (joint 3 is prismatic: its elements have their \
             own units). Inputs and parameters show their start value; outputs are calculated. \
             Accepted values are checked at fmi2Set*; non-finite values are always refused."
        }
        Standard::Fmi3 => {
            "A per-joint quantity is one array of dimension 3 (joint 3 is prismatic: where its \
             unit differs, the array declares none and the units are listed). Inputs and \
             parameters show their start values; outputs are calculated. Accepted values are \
             checked at fmi3Set*; non-finite values are always refused."
        }
    };
    let rows = rows(table, standard);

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
                    writer
                        .create_element("p")
                        .write_text_content(BytesText::new(naming))?;
                    write_variables(writer, &rows)?;
                    writer
                        .create_element("h2")
                        .write_text_content(BytesText::new("Reference"))?;
                    writer
                        .create_element("p")
                        .write_text_content(BytesText::new(info.reference))?;
                    Ok(())
                })?;
            Ok(())
        })?;
    let mut bytes = writer.into_inner();
    bytes.push(b'\n');
    Ok(bytes)
}

fn write_variables(writer: &mut Writer<Vec<u8>>, rows: &[Row]) -> io::Result<()> {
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
            for row in rows {
                let cells = [
                    &row.value_reference,
                    &row.type_name.to_owned(),
                    &row.causality.to_owned(),
                    &row.variability.to_owned(),
                    &row.unit,
                    &row.start,
                    &row.accepted,
                    &row.description,
                ];
                writer.create_element("tr").write_inner_content(|writer| {
                    writer.create_element("td").write_inner_content(|writer| {
                        writer
                            .create_element("code")
                            .write_text_content(BytesText::new(&row.name))?;
                        Ok(())
                    })?;
                    for cell in cells {
                        writer
                            .create_element("td")
                            .write_text_content(BytesText::new(cell))?;
                    }
                    Ok(())
                })?;
            }
            Ok(())
        })?;
    Ok(())
}
