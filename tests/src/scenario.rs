//! Scenario files (`scenarios/*.toml`, format in `scenarios/README.md`), read with serde, and
//! applied to the FMUs' own data through their variable tables, so that a name means here
//! exactly what it means to an FMI master.

use std::collections::BTreeMap;
use std::path::Path;

use model_description::{Causality, Value, VariableTable};
use serde::Deserialize;

/// One scenario file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: Option<String>,
    pub description: Option<String>,
    #[serde(default = "default_stop_time")]
    pub stop_time: f64,
    #[serde(default = "default_step_size")]
    pub step_size: f64,
    #[serde(default)]
    pub plant: BTreeMap<String, toml::Value>,
    #[serde(default)]
    pub controller: BTreeMap<String, toml::Value>,
}

fn default_stop_time() -> f64 {
    10.0
}

fn default_step_size() -> f64 {
    1e-4
}

impl Scenario {
    pub fn from_file(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read scenario {}: {e}", path.display()))?;
        toml::from_str(&text).map_err(|e| format!("scenario {}: {e}", path.display()))
    }

    /// The repository's `scenarios/<name>.toml`.
    pub fn builtin(name: &str) -> Result<Self, String> {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../scenarios")
            .join(format!("{name}.toml"));
        Self::from_file(&path)
    }
}

/// One scalar value of a scenario, typed as the FMU variable it goes to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScalarValue {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

/// One FMI 2.0 scalar a scenario sets: its structured name, value reference and value.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    pub name: String,
    pub value_reference: u32,
    /// Position of its variable in the table, and its element.
    pub variable: usize,
    pub element: usize,
    pub value: ScalarValue,
}

/// The scalars a scenario section sets, in order, by the rules of `scenarios/README.md`,
/// resolved through the FMU's table: the one reading of a scenario that every Rust master
/// applies (to the model's data, or through the C ABI by value reference). An unknown name, a
/// wrong type, a non-finite value, an array of the wrong length or a value that breaks the
/// variable's rule is an error naming it.
pub fn assignments<M>(
    table: &VariableTable<M>,
    entries: &BTreeMap<String, toml::Value>,
) -> Result<Vec<Assignment>, String> {
    let id = table.info.model_identifier;
    let mut out = Vec::new();
    for (key, value) in entries {
        let array = table
            .find(key)
            .filter(|(_, variable)| variable.elements() > 1);
        match (value, array) {
            (toml::Value::Array(items), Some((_, variable))) => {
                if items.len() != variable.elements() {
                    return Err(format!(
                        "{id}: `{key}` is an array parameter of {} elements, not {}",
                        variable.elements(),
                        items.len()
                    ));
                }
                for (element, item) in items.iter().enumerate() {
                    out.push(one(table, &variable.element_name(element), item)?);
                }
            }
            (toml::Value::Array(items), None) => {
                return Err(format!(
                    "{id}: `{key}` is not an array parameter of {} elements",
                    items.len()
                ))
            }
            (scalar, _) => out.push(one(table, key, scalar)?),
        }
    }
    Ok(out)
}

fn one<M>(table: &VariableTable<M>, name: &str, value: &toml::Value) -> Result<Assignment, String> {
    let id = table.info.model_identifier;
    let (scalar, variable) = table
        .fmi2()
        .find(name)
        .map(|(_, scalar)| (scalar, &table.variables()[scalar.variable]))
        .filter(|(_, variable)| variable.causality == Causality::Parameter)
        .ok_or_else(|| format!("{id}: `{name}` is not a parameter"))?;
    let wrong_type = |expected: &str| format!("{id}: `{name}` takes {expected}, not `{value}`");
    let typed = match (&variable.value, value) {
        (Value::Real { rule, .. }, toml::Value::Float(_) | toml::Value::Integer(_)) => {
            // TOML integers are i64; every value a parameter here takes fits f64 exactly.
            let x = value
                .as_float()
                .or(value.as_integer().map(|i| i as f64))
                .unwrap_or(f64::NAN);
            if let Some(problem) = rule.of(scalar.element).violation(name, x) {
                return Err(format!("{id}: `{name}` = {x} {problem}"));
            }
            ScalarValue::Real(x)
        }
        (Value::Integer { min, max, .. }, toml::Value::Integer(i)) => {
            if !(*min..=*max).contains(i) {
                return Err(format!("{id}: `{name}` = {i} must be in {min}..={max}"));
            }
            ScalarValue::Integer(*i)
        }
        (Value::Enumeration { declared_type, .. }, toml::Value::Integer(i)) => {
            if declared_type.item(*i).is_none() {
                return Err(format!(
                    "{id}: `{name}` = {i} must be one of {}",
                    declared_type.items_text()
                ));
            }
            ScalarValue::Integer(*i)
        }
        (Value::Boolean { .. }, toml::Value::Boolean(b)) => ScalarValue::Boolean(*b),
        (Value::Real { .. }, _) => return Err(wrong_type("a number")),
        (Value::Integer { .. } | Value::Enumeration { .. }, _) => {
            return Err(wrong_type("an integer"))
        }
        (Value::Boolean { .. }, _) => return Err(wrong_type("true or false")),
    };
    Ok(Assignment {
        name: name.to_owned(),
        value_reference: scalar.value_reference,
        variable: scalar.variable,
        element: scalar.element,
        value: typed,
    })
}

/// Sets every entry of `entries` on `model`'s data through `table` ([`assignments`]).
pub fn apply<M>(
    table: &VariableTable<M>,
    entries: &BTreeMap<String, toml::Value>,
    model: &mut M,
) -> Result<(), String> {
    for assignment in assignments(table, entries)? {
        let element = assignment.element;
        match (
            &table.variables()[assignment.variable].value,
            assignment.value,
        ) {
            (Value::Real { access, .. }, ScalarValue::Real(x)) => {
                if let Some(set) = access.set {
                    set(model, element, x);
                }
            }
            (
                Value::Integer { access, .. } | Value::Enumeration { access, .. },
                ScalarValue::Integer(i),
            ) => {
                if let Some(set) = access.set {
                    set(model, element, i);
                }
            }
            (Value::Boolean { access }, ScalarValue::Boolean(b)) => {
                if let Some(set) = access.set {
                    set(model, element, b);
                }
            }
            _ => {}
        }
    }
    Ok(())
}
