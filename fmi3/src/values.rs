//! The three FMI 3.0 types of these FMUs' variables as the runtime reads and writes them: one
//! implementation of the shared [`ValueKind`] each. Float64 for every Real, Int64 for integers
//! and enumerations (FMI 3.0 section 2.2: an Enumeration is set and read with fmi3SetInt64 /
//! fmi3GetInt64), Boolean as the byte C gives (anything but 0 or 1 is refused: it is almost
//! always a wrong array).

use fmu_runtime::ValueKind;
use model_description::{BaseType, Value, Variable};

/// `fmi3Float64`: NaN, infinities and rule violations are refused.
pub(crate) struct Float64;
/// `fmi3Int64`: values outside an integer's range or an enumeration's items are refused.
pub(crate) struct Int64;
/// `fmi3Boolean`, as its byte.
pub(crate) struct Boolean;

impl ValueKind for Float64 {
    type C = f64;
    const BASE: BaseType = BaseType::Real;

    fn read<M>(value: &Value<M>, model: &M, element: usize) -> Option<f64> {
        match value {
            Value::Real { access, .. } => Some((access.get)(model, element)),
            _ => None,
        }
    }

    fn check<M>(
        variable: &Variable<M>,
        element: usize,
        name: &str,
        value: f64,
    ) -> Result<(), String> {
        match &variable.value {
            Value::Real { rule, .. } => rule.of(element).check(name, value),
            _ => Ok(()),
        }
    }

    fn write<M>(value: &Value<M>, model: &mut M, element: usize, c: f64) {
        if let Value::Real { access, .. } = value {
            if let Some(set) = access.set {
                set(model, element, c);
            }
        }
    }
}

impl ValueKind for Int64 {
    type C = i64;
    const BASE: BaseType = BaseType::Integer;

    fn read<M>(value: &Value<M>, model: &M, element: usize) -> Option<i64> {
        match value {
            Value::Integer { access, .. } | Value::Enumeration { access, .. } => {
                Some((access.get)(model, element))
            }
            _ => None,
        }
    }

    fn check<M>(variable: &Variable<M>, _: usize, _: &str, value: i64) -> Result<(), String> {
        match &variable.value {
            Value::Integer { min, max, .. } if !(*min..=*max).contains(&value) => {
                Err(format!("must be in {min}..={max}"))
            }
            Value::Enumeration { declared_type, .. } if declared_type.item(value).is_none() => {
                Err(format!(
                    "must be one of {} ({})",
                    declared_type.items_text(),
                    declared_type.name
                ))
            }
            _ => Ok(()),
        }
    }

    fn write<M>(value: &Value<M>, model: &mut M, element: usize, c: i64) {
        if let Value::Integer { access, .. } | Value::Enumeration { access, .. } = value {
            if let Some(set) = access.set {
                set(model, element, c);
            }
        }
    }
}

impl ValueKind for Boolean {
    type C = u8;
    const BASE: BaseType = BaseType::Boolean;

    fn read<M>(value: &Value<M>, model: &M, element: usize) -> Option<u8> {
        match value {
            Value::Boolean { access } => Some(u8::from((access.get)(model, element))),
            _ => None,
        }
    }

    fn check<M>(_: &Variable<M>, _: usize, _: &str, value: u8) -> Result<(), String> {
        match value {
            0 | 1 => Ok(()),
            _ => Err("an fmi3Boolean must be true (1) or false (0)".to_owned()),
        }
    }

    fn write<M>(value: &Value<M>, model: &mut M, element: usize, c: u8) {
        if let Value::Boolean { access } = value {
            if let Some(set) = access.set {
                set(model, element, c != 0);
            }
        }
    }
}
