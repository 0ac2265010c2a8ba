//! State x = [q, q̇, I] (docs/model.md §1.4) and the inputs held over a step.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::Vec3;

/// The 9 state values stacked as one vector, `[q, q̇, I]`, as the integrator sees them.
pub type StateVector = SVector<f64, 9>;

/// x = [q, q̇, I] (docs/model.md §1.4): joint positions (rad, rad, m), velocities (rad/s, rad/s,
/// m/s) and armature currents (A).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// q: azimuth q1, elevation q2 (rad), slider q3 (m, r = L2 + q3).
    pub q: Vec3,
    /// q̇.
    pub qd: Vec3,
    /// I, armature currents.
    pub i: Vec3,
}

/// Name of the state quantity of a component index of [`StateVector`] (0..9): `q`, `qd`, `I`.
const QUANTITY_NAMES: [&str; 3] = ["q", "qd", "I"];

impl PlantState {
    /// Stacks the state as `[q, q̇, I]`.
    pub fn to_vector(&self) -> StateVector {
        StateVector::from_fn(|row, _| match row {
            0..=2 => self.q[row],
            3..=5 => self.qd[row - 3],
            _ => self.i[row - 6],
        })
    }

    /// Inverse of [`PlantState::to_vector`].
    pub fn from_vector(x: &StateVector) -> Self {
        Self {
            q: x.fixed_rows::<3>(0).into_owned(),
            qd: x.fixed_rows::<3>(3).into_owned(),
            i: x.fixed_rows::<3>(6).into_owned(),
        }
    }

    /// True when all nine values are finite.
    pub fn is_finite(&self) -> bool {
        self.q
            .iter()
            .chain(self.qd.iter())
            .chain(self.i.iter())
            .all(|v| v.is_finite())
    }

    /// The first non-finite component as (quantity name `q`/`qd`/`I`, 1-based joint).
    pub fn first_non_finite(&self) -> Option<(&'static str, usize)> {
        self.to_vector()
            .iter()
            .position(|v| !v.is_finite())
            .map(component_name)
    }
}

/// (quantity, 1-based joint) of a [`StateVector`] component index.
pub(crate) fn component_name(index: usize) -> (&'static str, usize) {
    (QUANTITY_NAMES[(index / 3).min(2)], index % 3 + 1)
}

/// Inputs held constant over a communication step (zero-order hold, docs/model.md §4).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantInputs {
    /// U (V), armature voltages, eq. (2).
    pub u: Vec3,
    /// f_ext (N·m; N for joint 3), external generalized force, positive along the joint:
    /// M q̈ + C q̇ + G = K_N I − d_r − f + f_ext (docs/interface.md).
    pub f_ext: Vec3,
}
