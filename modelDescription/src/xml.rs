//! What both descriptions write the same way: numbers, start values, `<UnitDefinitions>`.

use std::collections::BTreeMap;
use std::io;

use quick_xml::Writer;

use crate::units::Unit;
use crate::variable::{Value, Variable};

/// `generationTool` of the descriptions. It is part of the hashed text, so a new version of this
/// crate is a new GUID, which is what it should be: the writer may have changed the bytes.
pub const GENERATION_TOOL: &str = concat!("model_description ", env!("CARGO_PKG_VERSION"));

/// A Real as the descriptions write it: the shortest text that parses back to the same `f64`
/// (Rust's `{:?}`: `0.0001`, `1e-5`, `10.0`), which is also an `xs:double`; the non-finite values
/// in their `xs:double` spelling (a table whose start value is non-finite fails the lint).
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

/// The start value of one element as the descriptions write it (`None` for outputs).
pub fn start_text<M>(variable: &Variable<M>, element: usize, instance: &M) -> Option<String> {
    if !variable.has_start() {
        return None;
    }
    Some(match &variable.value {
        Value::Real { access, .. } => format_real((access.get)(instance, element)),
        Value::Integer { access, .. } | Value::Enumeration { access, .. } => {
            (access.get)(instance, element).to_string()
        }
        Value::Boolean { access } => (access.get)(instance, element).to_string(),
    })
}

/// Every unit in `units`, once, by name (the order of `<UnitDefinitions>`).
pub fn units_by_name(units: impl Iterator<Item = Unit>) -> BTreeMap<&'static str, Unit> {
    let mut by_name = BTreeMap::new();
    for unit in units {
        by_name.entry(unit.name).or_insert(unit);
    }
    by_name
}

/// `<UnitDefinitions>` of the given units (left out when there are none).
pub fn write_unit_definitions(
    writer: &mut Writer<Vec<u8>>,
    units: impl Iterator<Item = Unit>,
) -> io::Result<()> {
    let units = units_by_name(units);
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
                        // Schema order of the exponents: kg, m, s, A, K, mol, cd, rad. Zero
                        // exponents are the default and left out, so a dimensionless unit is
                        // `<BaseUnit/>`: defined, with every exponent 0 (no BaseUnit would mean
                        // "not defined").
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

/// The writers write into a `Vec<u8>`, whose `io::Write` never fails, from `&str`s only.
pub fn in_memory(written: io::Result<Vec<u8>>) -> String {
    #[allow(clippy::expect_used)] // infallible: io::Write for Vec<u8> never returns an error
    let bytes = written.expect("writing XML into a Vec<u8> cannot fail");
    String::from_utf8_lossy(&bytes).into_owned()
}
