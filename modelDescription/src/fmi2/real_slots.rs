//! The FMI 2.0 Real scalars as the runtime's fmi2SetReal and fmi2GetReal use them: one record
//! per value reference with everything a call needs to accept, write or read that element (its
//! accessors, its rule, its causality and when it may be set), all taken from the table, so that
//! the hot path reads one record per value and the table stays the one source of the rules.

use super::Fmi2View;
use crate::rule::Rule;
use crate::variable::{BaseType, Causality, Getter, Setter, Value, Variability, Variable};

/// When a Real may be set, from its causality, variability and setter (docs/interface.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Settable {
    /// An input, or a tunable parameter: whenever fmi2SetReal is allowed at all.
    Always,
    /// A fixed parameter: only in the states that accept fixed parameters (before
    /// fmi2ExitInitializationMode).
    BeforeExitInitialization,
    /// An output, or a variable without a setter.
    Never,
}

/// One FMI 2.0 Real scalar: element `element` of a variable of the table.
pub struct RealSlot<M: 'static> {
    pub get: Getter<M, f64>,
    pub set: Option<Setter<M, f64>>,
    pub element: usize,
    pub rule: Rule,
    pub causality: Causality,
    pub settable: Settable,
}

impl<M> RealSlot<M> {
    /// Whether `value` may be set now, `fixed_parameters_accepted` telling whether the state
    /// accepts fixed parameters: the settable rule, then the element's rule. A `false` is worded
    /// by the general path (`check_set` of the runtime), which decides the same.
    #[inline]
    pub fn accepts(&self, value: f64, fixed_parameters_accepted: bool) -> bool {
        let settable = match self.settable {
            Settable::Always => true,
            Settable::BeforeExitInitialization => fixed_parameters_accepted,
            Settable::Never => false,
        };
        settable && self.rule.admits(value)
    }
}

/// Every Real scalar of `view`, indexed by its value reference.
pub(crate) fn real_slots<M>(view: &Fmi2View, variables: &[Variable<M>]) -> Vec<RealSlot<M>> {
    let mut slots: Vec<(u32, RealSlot<M>)> = view
        .scalars()
        .iter()
        .filter(|scalar| scalar.base_type == BaseType::Real)
        .filter_map(|scalar| {
            let variable = &variables[scalar.variable];
            let Value::Real { rule, access, .. } = &variable.value else {
                return None;
            };
            let settable = match variable.causality {
                Causality::Output(_) => Settable::Never,
                _ if access.set.is_none() => Settable::Never,
                Causality::Input => Settable::Always,
                Causality::Parameter if variable.variability == Variability::Tunable => {
                    Settable::Always
                }
                Causality::Parameter => Settable::BeforeExitInitialization,
            };
            let slot = RealSlot {
                get: access.get,
                set: access.set,
                element: scalar.element,
                rule: rule.of(scalar.element),
                causality: variable.causality,
                settable,
            };
            Some((scalar.value_reference, slot))
        })
        .collect();
    slots.sort_by_key(|(value_reference, _)| *value_reference);
    debug_assert!(slots
        .iter()
        .enumerate()
        .all(|(index, (vr, _))| *vr as usize == index));
    slots.into_iter().map(|(_, slot)| slot).collect()
}
