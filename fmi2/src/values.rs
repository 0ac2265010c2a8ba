//! The three FMI 2.0 base types as the runtime reads and writes them: one implementation of
//! the shared [`ValueKind`] each, so that fmi2Get*/fmi2Set* are one generic function.

use fmi_sys::fmi2 as sys;
use fmu_runtime::ValueKind;
use model_description::{BaseType, Value, Variable};

/// `fmi2Real`: NaN, infinities and rule violations are refused.
pub(crate) struct Real;
/// `fmi2Integer`: values outside an integer's range or an enumeration's items are refused.
pub(crate) struct Integer;
/// `fmi2Boolean`: a value other than fmi2True (1) or fmi2False (0) is refused (it is almost
/// always a wrong array or an uninitialized value).
pub(crate) struct Boolean;

impl ValueKind for Real {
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
        if let Value::Real {
            access: model_description::Access { set: Some(set), .. },
            ..
        } = value
        {
            set(model, element, c);
        }
    }
}

impl ValueKind for Integer {
    type C = i32;
    const BASE: BaseType = BaseType::Integer;

    fn read<M>(value: &Value<M>, model: &M, element: usize) -> Option<i32> {
        match value {
            // The range of an FMI 2.0 integer fits an fmi2Integer (the lint checks it).
            Value::Integer { access, .. } | Value::Enumeration { access, .. } => {
                i32::try_from((access.get)(model, element)).ok()
            }
            _ => None,
        }
    }

    fn check<M>(variable: &Variable<M>, _: usize, _: &str, value: i32) -> Result<(), String> {
        match &variable.value {
            Value::Integer { min, max, .. } if !(*min..=*max).contains(&i64::from(value)) => {
                Err(format!("must be in {min}..={max}"))
            }
            Value::Enumeration { declared_type, .. } => {
                let (min, max) = declared_type.range();
                if declared_type.item(i64::from(value)).is_some() {
                    Ok(())
                } else {
                    Err(format!(
                        "must be in {min}..={max} ({})",
                        declared_type.items_text()
                    ))
                }
            }
            _ => Ok(()),
        }
    }

    fn write<M>(value: &Value<M>, model: &mut M, element: usize, c: i32) {
        if let Value::Integer { access, .. } | Value::Enumeration { access, .. } = value {
            if let Some(set) = access.set {
                set(model, element, i64::from(c));
            }
        }
    }
}

impl ValueKind for Boolean {
    type C = sys::fmi2Boolean;
    const BASE: BaseType = BaseType::Boolean;

    fn read<M>(value: &Value<M>, model: &M, element: usize) -> Option<sys::fmi2Boolean> {
        match value {
            Value::Boolean { access } => Some(sys::fmi2Boolean::from((access.get)(model, element))),
            _ => None,
        }
    }

    fn check<M>(_: &Variable<M>, _: usize, _: &str, value: sys::fmi2Boolean) -> Result<(), String> {
        match value {
            0 | 1 => Ok(()),
            _ => Err("an fmi2Boolean must be fmi2True (1) or fmi2False (0)".to_owned()),
        }
    }

    fn write<M>(value: &Value<M>, model: &mut M, element: usize, c: sys::fmi2Boolean) {
        if let Value::Boolean {
            access: model_description::Access { set: Some(set), .. },
        } = value
        {
            set(model, element, c != 0);
        }
    }
}
