#![doc = include_str!("../README.md")]

pub mod disturbances;
pub mod dynamics;
pub mod integrator;
pub mod params;
pub mod state;
pub mod step;

/// A 3-vector of joint quantities (statically sized: no heap).
pub type Vec3 = nalgebra::Vector3<f64>;

pub use disturbances::{armature_disturbance, friction_force, rigid_body_disturbance};
pub use dynamics::{
    coriolis_force, coriolis_matrix, derivative, gravity_vector, inertia_diagonal, inertia_matrix,
    kinetic_energy, magnetic_energy, motor_torque, potential_energy,
};
pub use integrator::IntegrationStats;
pub use params::{IntegratorSettings, PlantParams, Q2_LIMIT, Q2_SINGULARITY_MARGIN};
pub use state::{PlantInputs, PlantState, StateVector};
pub use step::{step, step_with_stats, PlantError};
