//! What is wrong with a table, in words: the packager refuses a table with problems, and the
//! writers may assume a table without any.

use std::collections::{BTreeMap, BTreeSet};

use crate::table::VariableTable;
use crate::units::Unit;
use crate::variable::{
    Causality, Dependencies, EnumerationType, PerElement, Shape, Standards, Value, Variability,
    Variable,
};
use crate::xml::start_text;

/// Every problem of the table; empty when it can be packaged.
pub fn problems<M>(table: &VariableTable<M>) -> Vec<String> {
    let mut problems = Vec::new();
    identity_problems(table, &mut problems);
    let mut units: BTreeMap<&str, Unit> = BTreeMap::new();
    let mut names: BTreeMap<&str, usize> = BTreeMap::new();
    let instance = (table.default_instance)();
    for (position, variable) in table.variables().iter().enumerate() {
        let name = variable.name;
        if let Some(first) = names.insert(name, position) {
            problems.push(format!(
                "variable name \"{name}\" is used twice (positions {} and {})",
                first + 1,
                position + 1
            ));
        }
        if !is_c_identifier(name) || name == "time" {
            problems.push(format!(
                "\"{name}\" is not a plain identifier other than `time` (the FMI 3.0 name, and \
                 the base of the FMI 2.0 structured names)"
            ));
        }
        variable_problems(table, variable, &instance, &mut problems);
        if let Value::Real { units: per, .. } = &variable.value {
            for element in 0..variable.elements() {
                let unit = per.of(element);
                if let Some(known) = units.insert(unit.name, unit) {
                    if known.base != unit.base {
                        problems.push(format!(
                            "unit \"{}\" has two definitions: {:?} and {:?}",
                            unit.name, known.base, unit.base
                        ));
                    }
                }
            }
        }
    }
    enumeration_type_problems(table, &mut problems);
    for scalar in table.fmi2().scalars() {
        if table
            .fmi2()
            .lookup(scalar.base_type, scalar.value_reference)
            .map(|found| found.name.as_str())
            != Some(scalar.name.as_str())
        {
            problems.push(format!(
                "\"{}\": FMI 2.0 value reference {} does not lead back to it",
                scalar.name, scalar.value_reference
            ));
        }
    }
    terminal_problems(table, &mut problems);
    problems
}

fn identity_problems<M>(table: &VariableTable<M>, problems: &mut Vec<String>) {
    let info = &table.info;
    if !is_c_identifier(info.model_identifier) {
        problems.push(format!(
            "modelIdentifier \"{}\" is not a C identifier (it names the binary)",
            info.model_identifier
        ));
    }
    let experiment = info.default_experiment;
    if !(experiment.start_time.is_finite()
        && experiment.stop_time.is_finite()
        && experiment.start_time < experiment.stop_time)
    {
        problems.push(format!(
            "DefaultExperiment: startTime {} must be finite and below stopTime {}",
            experiment.start_time, experiment.stop_time
        ));
    }
    if !(experiment.step_size.is_finite() && experiment.step_size > 0.0) {
        problems.push(format!(
            "DefaultExperiment: stepSize {} must be finite and > 0",
            experiment.step_size
        ));
    }
}

fn variable_problems<M>(
    table: &VariableTable<M>,
    variable: &Variable<M>,
    instance: &M,
    problems: &mut Vec<String>,
) {
    let name = variable.name;
    if variable.base_type() != crate::BaseType::Real
        && variable.variability == Variability::Continuous
    {
        problems.push(format!("\"{name}\" is not a Real and cannot be continuous"));
    }
    if !variable.causality.is_output() && !variable.value.has_setter() {
        problems.push(format!(
            "{} \"{name}\" has no setter: the description offers it to be set",
            variable.causality.name()
        ));
    }
    if let Value::Real { units, rule, .. } = &variable.value {
        // A per-joint property is read at the element's joint, clamped to the last one: on a
        // variable that is not per joint it would silently apply joint 3's to the rest.
        for (what, per_joint) in [
            ("units", matches!(units, PerElement::Joints(_))),
            ("rules", matches!(rule, PerElement::Joints(_))),
        ] {
            if per_joint && variable.shape != Shape::Joints {
                problems.push(format!(
                    "\"{name}\" gives its {what} per joint but is not per joint: use Same"
                ));
            }
        }
    }
    match variable.causality {
        Causality::Parameter => {
            if !matches!(
                variable.variability,
                Variability::Fixed | Variability::Tunable
            ) {
                problems.push(format!("parameter \"{name}\" must be fixed or tunable"));
            }
        }
        Causality::Input => {
            if !matches!(
                variable.variability,
                Variability::Continuous | Variability::Discrete
            ) {
                problems.push(format!("input \"{name}\" must be continuous or discrete"));
            }
        }
        Causality::Output(dependencies) => {
            if variable.value.has_setter() {
                problems.push(format!("output \"{name}\" has a setter"));
            }
            for (what, list, allowed) in [
                ("stepping", dependencies.stepping, "an input"),
                ("initial", dependencies.initial, "an input or a parameter"),
            ] {
                dependency_problems(table, variable, what, list, allowed, problems);
            }
        }
    }
    if matches!(variable.shape, Shape::Matrix { .. }) && variable.standards != Standards::Fmi3Only {
        problems.push(format!(
            "\"{name}\" is a matrix: it must be marked FMI 3.0 only (FMI 2.0 has no such \
             variables here)"
        ));
    }
    for element in 0..variable.elements() {
        if !variable.has_start() {
            break;
        }
        match &variable.value {
            Value::Real { rule, access, .. } => {
                let start = (access.get)(instance, element);
                let element_name = variable.element_name(element);
                if let Some(violation) = rule.of(element).violation(&element_name, start) {
                    problems.push(format!(
                        "start value of \"{element_name}\" is {start}, which breaks its own \
                         rule: {violation}"
                    ));
                }
            }
            Value::Enumeration {
                declared_type,
                access,
            } => {
                let start = (access.get)(instance, element);
                if declared_type.item(start).is_none() {
                    problems.push(format!(
                        "start value of \"{}\" is {start}, not an item of {}",
                        variable.element_name(element),
                        declared_type.name
                    ));
                }
            }
            Value::Integer { min, max, access } => {
                let start = (access.get)(instance, element);
                if !(*min..=*max).contains(&start) {
                    problems.push(format!(
                        "start value of \"{}\" is {start}, outside {min}..={max}",
                        variable.element_name(element)
                    ));
                }
            }
            Value::Boolean { .. } => {}
        }
        if start_text(variable, element, instance).is_none() {
            problems.push(format!("\"{name}\" has no start value"));
        }
    }
    if let Value::Integer { min, max, .. } = &variable.value {
        if min > max {
            problems.push(format!("\"{name}\": empty range {min}..={max}"));
        }
        let fits = |value: i64| i32::try_from(value).is_ok();
        if variable.in_fmi2() && !(fits(*min) && fits(*max)) {
            problems.push(format!(
                "\"{name}\": range {min}..={max} does not fit an FMI 2.0 Integer (32 bits)"
            ));
        }
    }
    if let Value::Enumeration { declared_type, .. } = &variable.value {
        let (min, max) = declared_type.range();
        let contiguous = declared_type
            .items
            .iter()
            .enumerate()
            .all(|(k, (_, value, _))| *value == min + k as i64);
        if declared_type.items.is_empty()
            || !contiguous
            || max - min + 1 != declared_type.items.len() as i64
        {
            problems.push(format!(
                "enumeration {} must have contiguous ascending item values",
                declared_type.name
            ));
        }
    }
}

fn dependency_problems<M>(
    table: &VariableTable<M>,
    variable: &Variable<M>,
    what: &str,
    list: Dependencies,
    allowed: &str,
    problems: &mut Vec<String>,
) {
    let name = variable.name;
    match list {
        Dependencies::SameJointInputs if variable.shape != Shape::Joints => problems.push(format!(
            "output \"{name}\" depends on its own joint's inputs but is not per joint"
        )),
        Dependencies::On(dependencies) => {
            for dependency in dependencies {
                let on = dependency.variable();
                match table.find(on) {
                    None => problems.push(format!(
                        "output \"{name}\": {what} dependency \"{on}\" is not a variable"
                    )),
                    Some((_, known)) => {
                        let fits = match known.causality {
                            Causality::Input => true,
                            Causality::Parameter => what == "initial",
                            Causality::Output(_) => false,
                        };
                        if !fits {
                            problems.push(format!(
                                "output \"{name}\": {what} dependency \"{on}\" is not {allowed}"
                            ));
                        }
                        if variable.in_fmi2() && !known.in_fmi2() {
                            problems.push(format!(
                                "output \"{name}\" exists in FMI 2.0 but depends on \"{on}\", \
                                 which does not"
                            ));
                        }
                    }
                }
            }
        }
        _ => {}
    }
}

/// FMI 3.0 declares each enumeration type once, by name: two different types must not share one.
fn enumeration_type_problems<M>(table: &VariableTable<M>, problems: &mut Vec<String>) {
    let mut types: BTreeMap<&str, &EnumerationType> = BTreeMap::new();
    for variable in table.variables() {
        if let Value::Enumeration { declared_type, .. } = &variable.value {
            let known = *types.entry(declared_type.name).or_insert(declared_type);
            if !std::ptr::eq(known, *declared_type) && known != *declared_type {
                problems.push(format!(
                    "two enumeration types are named \"{}\" (\"{}\" uses the second): \
                     rename one",
                    declared_type.name, variable.name
                ));
            }
        }
    }
}

fn terminal_problems<M>(table: &VariableTable<M>, problems: &mut Vec<String>) {
    let mut names: BTreeMap<&str, usize> = BTreeMap::new();
    for (position, terminal) in table.info.terminals.iter().enumerate() {
        let name = terminal.name;
        if let Some(first) = names.insert(name, position) {
            problems.push(format!(
                "terminal name \"{name}\" is used twice (terminals {} and {})",
                first + 1,
                position + 1
            ));
        }
        if terminal.members.is_empty() {
            problems.push(format!("terminal \"{name}\" has no member"));
        }
        // A plug matches the members of both sides by memberName (the variable's name here).
        let mut members = BTreeSet::new();
        for member in terminal.members {
            if !members.insert(*member) {
                problems.push(format!(
                    "terminal \"{name}\": member \"{member}\" is listed twice"
                ));
            }
            if table.find(member).is_some() {
                continue;
            }
            // Terminals are FMI 3.0's: a member is an FMI 3.0 variable, never the FMI 2.0
            // name of one of its elements.
            let fmi2_element = table
                .fmi2()
                .find(member)
                .map(|(_, scalar)| table.variables()[scalar.variable].name);
            problems.push(match fmi2_element {
                Some(variable) => format!(
                    "terminal \"{name}\": member \"{member}\" is an FMI 2.0 name; terminals \
                     exist in FMI 3.0 only, where it is an element of \"{variable}\": name \
                     \"{variable}\" instead"
                ),
                None => format!("terminal \"{name}\": member \"{member}\" is not a variable"),
            });
        }
    }
}

/// A C identifier: a letter or `_`, then letters, digits and `_`.
pub fn is_c_identifier(text: &str) -> bool {
    let mut bytes = text.bytes();
    matches!(bytes.next(), Some(b) if b == b'_' || b.is_ascii_alphabetic())
        && bytes.all(|b| b == b'_' || b.is_ascii_alphanumeric())
}
