//! The variable table: the one source of truth for an FMU's variables.
//!
//! Each FMU declares one [`VariableTable`] over its data type `M`. The same table gives the
//! value references of both standards, the accessors the runtimes use for Get/Set, the start
//! values (read off `M::default()`, so they cannot disagree with what a fresh instance holds),
//! the per-element rules checked at Set, and everything both descriptions say.

use std::sync::OnceLock;

use crate::fmi2::{real_slots, Fmi2View, RealSlot};
use crate::fmi3::Fmi3View;
use crate::variable::Variable;

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// A terminal of FMI 3.0's `terminalsAndIcons.xml`: a named group of variables a tool connects
/// in one gesture (FMI 3.0 only).
#[derive(Debug, PartialEq)]
pub struct Terminal {
    pub name: &'static str,
    /// The reverse-DNS `terminalKind`, the same on both sides of a connection.
    pub kind: &'static str,
    pub description: &'static str,
    /// The member variables, by name.
    pub members: &'static [&'static str],
}

/// What the descriptions say of the FMU as a whole.
#[derive(Debug, PartialEq)]
pub struct ModelInfo {
    /// `modelIdentifier`: the name of the binary in the FMU and the prefix of nothing (the
    /// symbols are not prefixed).
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    /// What the FMU implements, for its documentation page.
    pub reference: &'static str,
    pub default_experiment: DefaultExperiment,
    /// FMI 3.0 `hasEventMode`: Event Mode is offered (for an output with direct feedthrough).
    pub event_mode: bool,
    /// FMI 3.0 `providesDirectionalDerivatives`: the model computes them
    /// ([`crate::FmuModel::directional_derivative`]).
    pub directional_derivatives: bool,
    /// FMI 3.0 terminals.
    pub terminals: &'static [Terminal],
}

/// A log category both FMUs offer, with its description in each standard's words.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogCategory {
    pub name: &'static str,
    pub fmi2: &'static str,
    pub fmi3: &'static str,
}

/// The FMI log categories of both FMUs.
pub const LOG_CATEGORIES: [LogCategory; 4] = [
    LogCategory {
        name: "logStatusError",
        fmi2: "Calls that return fmi2Error or fmi2Fatal, with the reason",
        fmi3: "Calls that return fmi3Error or fmi3Fatal, with the reason",
    },
    LogCategory {
        name: "logStatusWarning",
        fmi2: "Calls that return fmi2Warning, with the reason",
        fmi3: "Calls that return fmi3Warning, with the reason",
    },
    LogCategory {
        name: "logEvents",
        fmi2: "Lifecycle: instantiation, initialization, reset, termination, FMU states",
        fmi3: "Lifecycle: instantiation, initialization, modes, reset, termination, FMU states",
    },
    LogCategory {
        name: "logAll",
        fmi2: "Every call",
        fmi3: "Every call",
    },
];

/// The variable table of one FMU over its data type `M`.
pub struct VariableTable<M: 'static> {
    pub info: ModelInfo,
    /// A fresh instance: every start value. Reset returns to exactly this.
    pub default_instance: fn() -> M,
    variables: &'static [Variable<M>],
    fmi2: OnceLock<Fmi2View>,
    fmi2_reals: OnceLock<Vec<RealSlot<M>>>,
    fmi3: OnceLock<Fmi3View>,
}

impl<M> VariableTable<M> {
    pub const fn new(
        info: ModelInfo,
        default_instance: fn() -> M,
        variables: &'static [Variable<M>],
    ) -> Self {
        VariableTable {
            info,
            default_instance,
            variables,
            fmi2: OnceLock::new(),
            fmi2_reals: OnceLock::new(),
            fmi3: OnceLock::new(),
        }
    }

    /// Every variable, in table order (both standards, FMI 3.0-only ones included).
    pub fn variables(&self) -> &'static [Variable<M>] {
        self.variables
    }

    /// The variable named `name` (its FMI 3.0 name, e.g. `q`) and its position.
    pub fn find(&self, name: &str) -> Option<(usize, &'static Variable<M>)> {
        self.variables
            .iter()
            .enumerate()
            .find(|(_, variable)| variable.name == name)
    }

    /// The FMI 2.0 view: one scalar per element, value references per base type.
    pub fn fmi2(&self) -> &Fmi2View {
        self.fmi2.get_or_init(|| Fmi2View::of(self.variables))
    }

    /// The FMI 2.0 Real scalars indexed by value reference, as fmi2SetReal and fmi2GetReal use
    /// them (one record per value).
    pub fn fmi2_reals(&self) -> &[RealSlot<M>] {
        self.fmi2_reals
            .get_or_init(|| real_slots(self.fmi2(), self.variables))
    }

    /// The FMI 3.0 view: one value reference per variable, `time` first.
    pub fn fmi3(&self) -> &Fmi3View {
        self.fmi3.get_or_init(|| Fmi3View::of(self.variables))
    }
}
