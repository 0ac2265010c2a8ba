#![doc = include_str!("../README.md")]

pub mod adaptation;
pub mod barrier;
pub mod control;
pub mod error;
pub mod params;
pub mod rbf;
pub mod reference;
pub mod signals;

/// n, the number of joints of the RRP arm (docs/model.md §1).
pub const N_JOINTS: usize = 3;
/// l, the number of RBF nodes of each network, fixed at compile time (docs/model.md §2.6).
pub const N_NODES: usize = 10;

/// A per-joint vector (joint i is index i − 1).
pub type Vec3 = nalgebra::Vector3<f64>;
/// Ŵ ∈ R^{l×n}: column i is joint i's weight vector Ŵ_i of eq. (24).
pub type Weights = nalgebra::SMatrix<f64, N_NODES, N_JOINTS>;
/// The RBF basis vector h(Z) ∈ R^l, shared by all joints (docs/model.md §2.6).
pub type Basis = nalgebra::SVector<f64, N_NODES>;

pub use adaptation::{
    adaptation_rates, advance_adaptation, advance_adaptation_held, check_representable,
    frobenius_norm, HoldFactors,
};
pub use barrier::{
    active_barrier, barrier_coordinate, barrier_coupling, barrier_lyapunov, one_minus_sinc, sinc,
    BarrierDistances,
};
pub use control::evaluate;
pub use error::{ConstraintViolation, ViolationKind, ViolationPhase};
pub use params::{AdaptationMethod, ControllerParams};
pub use rbf::{rbf_basis, rbf_centre};
pub use reference::{builtin_reference, reference_in_use, Reference};
pub use signals::{AdaptiveState, ControllerOutput, Measurement};
