//! A parameter that breaks its rule, and the check of every settable value against the rules
//! of the table: written once, in the table, and applied at Set, at ExitInitializationMode and
//! to every FMU state read back.

use crate::table::VariableTable;
use crate::variable::Value;

/// A value that breaks its rule: which variable (element), the value, and the rule in words.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("invalid parameter {variable} = {value}: {rule}")]
pub struct ParameterError {
    /// The element, named as FMI 2.0 does (`"R[1]"`, `"m2"`).
    pub variable: String,
    pub value: f64,
    /// What the rule requires (`"must be > 0"`).
    pub rule: String,
}

/// The first parameter or input element of `model` whose value breaks its rule (or, for an
/// enumeration, is not one of its items).
pub fn first_violation<M>(table: &VariableTable<M>, model: &M) -> Option<ParameterError> {
    for variable in table.variables() {
        if variable.causality.is_output() {
            continue;
        }
        for element in 0..variable.elements() {
            let broken = match &variable.value {
                Value::Real { rule, access, .. } => {
                    let value = (access.get)(model, element);
                    let name = variable.element_name(element);
                    rule.of(element)
                        .violation(&name, value)
                        .map(|rule| (name, value, rule))
                }
                Value::Enumeration {
                    declared_type,
                    access,
                } => {
                    let value = (access.get)(model, element);
                    declared_type.item(value).is_none().then(|| {
                        (
                            variable.element_name(element),
                            value as f64,
                            format!("must be one of {}", declared_type.items_text()),
                        )
                    })
                }
                Value::Integer { min, max, access } => {
                    let value = (access.get)(model, element);
                    (!(*min..=*max).contains(&value)).then(|| {
                        (
                            variable.element_name(element),
                            value as f64,
                            format!("must be in {min}..={max}"),
                        )
                    })
                }
                Value::Boolean { .. } => None,
            };
            if let Some((variable, value, rule)) = broken {
                return Some(ParameterError {
                    variable,
                    value,
                    rule,
                });
            }
        }
    }
    None
}

/// [`first_violation`] as a `Result`, for a model's ExitInitializationMode.
pub fn check_rules<M>(table: &VariableTable<M>, model: &M) -> Result<(), ParameterError> {
    first_violation(table, model).map_or(Ok(()), Err)
}
