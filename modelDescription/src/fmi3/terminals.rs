//! `terminalsAndIcons/terminalsAndIcons.xml` for FMI 3.0, in the element and attribute order of
//! `fmi3TerminalsAndIcons.xsd` and `fmi3Terminal.xsd`: each terminal of the table is a plug whose
//! members are signals named as the variables, so that a tool connects the two FMUs' loop by
//! terminal (the same terminal kind on both sides) instead of by name.

use std::io;

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::table::VariableTable;
use crate::xml::in_memory;
use crate::INDENT;

/// The path of the file inside the FMU.
pub const TERMINALS_AND_ICONS_PATH: &str = "terminalsAndIcons/terminalsAndIcons.xml";

/// Every member must find the member of the same `memberName` on the other side.
pub const MATCHING_RULE: &str = "plug";

/// The members are causal signals (an output connected to an input).
pub const VARIABLE_KIND: &str = "signal";

/// `terminalsAndIcons.xml` of the table's FMU.
pub fn terminals_and_icons_xml<M>(table: &VariableTable<M>) -> String {
    in_memory(write_terminals_and_icons(table))
}

/// The file, from `table.info.terminals`. Without terminals it is the bare root: `<Terminals>`
/// must hold at least one `<Terminal>` when present.
pub fn write_terminals_and_icons<M>(table: &VariableTable<M>) -> io::Result<Vec<u8>> {
    let terminals = table.info.terminals;
    let mut writer = Writer::new_with_indent(Vec::new(), b' ', INDENT);
    writer.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let root = writer
        .create_element("fmiTerminalsAndIcons")
        .with_attribute(("fmiVersion", "3.0"));
    if terminals.is_empty() {
        root.write_empty()?;
    } else {
        root.write_inner_content(|writer| {
            writer
                .create_element("Terminals")
                .write_inner_content(|writer| {
                    for terminal in terminals {
                        writer
                            .create_element("Terminal")
                            .with_attribute(("name", terminal.name))
                            .with_attribute(("matchingRule", MATCHING_RULE))
                            .with_attribute(("terminalKind", terminal.kind))
                            .with_attribute(("description", terminal.description))
                            .write_inner_content(|writer| {
                                for member in terminal.members {
                                    writer
                                        .create_element("TerminalMemberVariable")
                                        .with_attribute(("variableName", *member))
                                        .with_attribute(("memberName", *member))
                                        .with_attribute(("variableKind", VARIABLE_KIND))
                                        .write_empty()?;
                                }
                                Ok(())
                            })?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    }
    let mut bytes = writer.into_inner();
    bytes.push(b'\n');
    Ok(bytes)
}
