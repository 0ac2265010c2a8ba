//! The table as FMI 3.0 sees it: one variable per table row (a per-joint quantity is one array
//! of dimension 3), value references in one space across all types, `time` first.

use crate::variable::Variable;

/// The value reference of the independent variable `time`.
pub const TIME_VALUE_REFERENCE: u32 = 0;

/// What an FMI 3.0 value reference names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi3Reference {
    /// The independent variable.
    Time,
    /// The table's variable at this position.
    Variable(usize),
}

/// Value reference <-> variable, O(1) both ways.
#[derive(Debug)]
pub struct Fmi3View {
    /// Per table position: its value reference.
    references: Vec<u32>,
}

impl Fmi3View {
    pub(crate) fn of<M>(variables: &[Variable<M>]) -> Fmi3View {
        // `time` is 0, then every variable in table order.
        let references = (1..=variables.len())
            .map(|reference| u32::try_from(reference).unwrap_or(u32::MAX))
            .collect();
        Fmi3View { references }
    }

    /// The value reference of the variable at table position `position`.
    pub fn value_reference(&self, position: usize) -> u32 {
        self.references[position]
    }

    /// What `vr` names, if anything.
    pub fn lookup(&self, vr: u32) -> Option<Fmi3Reference> {
        if vr == TIME_VALUE_REFERENCE {
            return Some(Fmi3Reference::Time);
        }
        let position = usize::try_from(vr).ok()? - 1;
        (position < self.references.len()).then_some(Fmi3Reference::Variable(position))
    }
}
