//! Scenario files (`scenarios/*.toml`, format in `scenarios/README.md`), read with serde, and
//! applied to the FMUs' own data through their variable tables, so that a name means here
//! exactly what it means to an FMI master.

use std::collections::BTreeMap;
use std::path::Path;

use fmi2::model_description::{Causality, VariableTable, VariableType};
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

/// Sets every entry of `entries` on `model` through `table`, by the rules of
/// `scenarios/README.md`; an unknown name, a wrong type, a non-finite value, an array of the
/// wrong length or a value that breaks the variable's rule is an error naming it.
pub fn apply<M>(
    table: &VariableTable<M>,
    entries: &BTreeMap<String, toml::Value>,
    model: &mut M,
) -> Result<(), String> {
    for (key, value) in entries {
        match value {
            toml::Value::Array(items) => {
                let names: Vec<String> = (1..=items.len()).map(|i| format!("{key}[{i}]")).collect();
                if table
                    .position_of(&format!("{key}[{}]", items.len() + 1))
                    .is_some()
                    || names.iter().any(|n| table.position_of(n).is_none())
                {
                    return Err(format!(
                        "{}: `{key}` is not an array parameter of {} elements",
                        table.info.model_identifier,
                        items.len()
                    ));
                }
                for (name, item) in names.iter().zip(items) {
                    set_one(table, name, item, model)?;
                }
            }
            scalar => set_one(table, key, scalar, model)?,
        }
    }
    Ok(())
}

fn set_one<M>(
    table: &VariableTable<M>,
    name: &str,
    value: &toml::Value,
    model: &mut M,
) -> Result<(), String> {
    let id = table.info.model_identifier;
    let variable = table
        .position_of(name)
        .map(|p| &table.variables()[p])
        .filter(|v| v.causality == Causality::Parameter)
        .ok_or_else(|| format!("{id}: `{name}` is not a parameter"))?;
    let wrong_type = |expected: &str| format!("{id}: `{name}` takes {expected}, not `{value}`");
    match (&variable.value_type, value) {
        (VariableType::Real { rule, set, .. }, toml::Value::Float(_) | toml::Value::Integer(_)) => {
            // TOML integers are i64; every value a parameter here takes fits f64 exactly.
            let x = value
                .as_float()
                .or(value.as_integer().map(|i| i as f64))
                .unwrap_or(f64::NAN);
            if let Some(problem) = rule.violation(x) {
                return Err(format!("{id}: `{name}` = {x} {problem}"));
            }
            if let Some(set) = set {
                set(model, variable.index, x);
            }
        }
        (VariableType::Integer { min, max, set, .. }, toml::Value::Integer(i)) => {
            let v = i32::try_from(*i)
                .ok()
                .filter(|v| (*min..=*max).contains(v))
                .ok_or_else(|| format!("{id}: `{name}` = {i} must be in {min}..={max}"))?;
            if let Some(set) = set {
                set(model, variable.index, v);
            }
        }
        (VariableType::Boolean { set, .. }, toml::Value::Boolean(b)) => {
            if let Some(set) = set {
                set(model, variable.index, *b);
            }
        }
        (VariableType::Real { .. }, _) => return Err(wrong_type("a number")),
        (VariableType::Integer { .. }, _) => return Err(wrong_type("an integer")),
        (VariableType::Boolean { .. }, _) => return Err(wrong_type("true or false")),
    }
    Ok(())
}
