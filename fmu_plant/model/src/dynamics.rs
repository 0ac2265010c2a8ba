//! Rigid body of eq. (1) (Stanford-arm RRP, docs/model.md §1.1), motors of eq. (2) (docs/model.md §1.2) and
//! the state derivative ẋ = F(t, x, U, f_ext).
//!
//! Notation (docs/model.md §1.1): c2 = cos q2, s2 = sin q2, r = L2 + q3 (signed slider radius),
//! A = m2 L2²/3 + m3 r².

use nalgebra::Matrix3;

use crate::disturbances::{
    armature_disturbance_with, friction_force_with, rigid_body_disturbance_with,
};
use crate::params::PlantParams;
use crate::state::{PlantInputs, PlantState};
use crate::Vec3;

/// Configuration-dependent terms shared by M, C and G.
struct Geometry {
    s2: f64,
    c2: f64,
    /// r = L2 + q3.
    radius: f64,
    /// A = m2 L2²/3 + m3 r².
    a: f64,
}

impl Geometry {
    fn new(p: &PlantParams, q: &Vec3) -> Self {
        let (s2, c2) = q[1].sin_cos();
        let radius = p.l2 + q[2];
        let a = p.m2 * p.l2 * p.l2 / 3.0 + p.m3 * radius * radius;
        Self { s2, c2, radius, a }
    }
}

/// M(q) = diag(A c2², A, m3), the inertia matrix of eq. (1) (docs/model.md §1.1). Positive definite
/// for |q2| < π/2 (Property 1); singular at |q2| = π/2.
pub fn inertia_matrix(p: &PlantParams, q: &Vec3) -> Matrix3<f64> {
    Matrix3::from_diagonal(&inertia_diagonal(p, q))
}

/// The diagonal of M(q) (docs/model.md §1.1): [A c2², A, m3].
pub fn inertia_diagonal(p: &PlantParams, q: &Vec3) -> Vec3 {
    let geo = Geometry::new(p, q);
    Vec3::new(geo.a * geo.c2 * geo.c2, geo.a, p.m3)
}

/// C(q, q̇), the Coriolis/centrifugal matrix of eq. (1) from the Christoffel symbols of M
/// (docs/model.md §1.1), so that Ṁ − 2C is skew-symmetric (Property 1).
pub fn coriolis_matrix(p: &PlantParams, q: &Vec3, qd: &Vec3) -> Matrix3<f64> {
    let geo = Geometry::new(p, q);
    let (qd1, qd2, qd3) = (qd[0], qd[1], qd[2]);
    let a_s2_c2 = geo.a * geo.s2 * geo.c2;
    let m3_r = p.m3 * geo.radius;
    let m3_r_c2sq = m3_r * geo.c2 * geo.c2;
    Matrix3::new(
        -a_s2_c2 * qd2 + m3_r_c2sq * qd3,
        -a_s2_c2 * qd1,
        m3_r_c2sq * qd1,
        a_s2_c2 * qd1,
        m3_r * qd3,
        m3_r * qd2,
        -m3_r_c2sq * qd1,
        -m3_r * qd2,
        0.0,
    )
}

/// C(q, q̇) q̇ in closed form (docs/model.md §1.1 multiplied out), what [`derivative`] uses:
/// [2 q̇1 (m3 r c2² q̇3 − A s2 c2 q̇2), A s2 c2 q̇1² + 2 m3 r q̇2 q̇3, −m3 r (c2² q̇1² + q̇2²)].
pub fn coriolis_force(p: &PlantParams, q: &Vec3, qd: &Vec3) -> Vec3 {
    coriolis_force_with(p, &Geometry::new(p, q), qd)
}

fn coriolis_force_with(p: &PlantParams, geo: &Geometry, qd: &Vec3) -> Vec3 {
    let (qd1, qd2, qd3) = (qd[0], qd[1], qd[2]);
    let a_s2_c2 = geo.a * geo.s2 * geo.c2;
    let m3_r = p.m3 * geo.radius;
    let c2sq = geo.c2 * geo.c2;
    Vec3::new(
        2.0 * qd1 * (m3_r * c2sq * qd3 - a_s2_c2 * qd2),
        a_s2_c2 * qd1 * qd1 + 2.0 * m3_r * qd2 * qd3,
        -m3_r * (c2sq * qd1 * qd1 + qd2 * qd2),
    )
}

/// G(q) = [0, (m2 L2/2 + m3 r) g c2, m3 g s2], the gravity vector of eq. (1) (docs/model.md §1.1);
/// G = ∂P/∂q for [`potential_energy`].
pub fn gravity_vector(p: &PlantParams, q: &Vec3) -> Vec3 {
    gravity_vector_with(p, &Geometry::new(p, q))
}

fn gravity_vector_with(p: &PlantParams, geo: &Geometry) -> Vec3 {
    Vec3::new(
        0.0,
        (p.m2 * p.l2 / 2.0 + p.m3 * geo.radius) * p.g * geo.c2,
        p.m3 * p.g * geo.s2,
    )
}

/// P(q), potential energy (J) with the base as zero height: link 1's centre at L1/2, joint 2 at
/// L1, link 2's centre at height L1 + (L2/2) s2 and the slider at L1 + r s2:
/// P = g (m1 L1/2 + (m2 + m3) L1 + (m2 L2/2 + m3 r) s2). ∂P/∂q = G(q) (docs/model.md §1.1).
pub fn potential_energy(p: &PlantParams, q: &Vec3) -> f64 {
    let geo = Geometry::new(p, q);
    p.g * (p.m1 * p.l1 / 2.0
        + (p.m2 + p.m3) * p.l1
        + (p.m2 * p.l2 / 2.0 + p.m3 * geo.radius) * geo.s2)
}

/// T(q, q̇) = ½ q̇ᵀ M(q) q̇, kinetic energy (J) of the arm.
pub fn kinetic_energy(p: &PlantParams, q: &Vec3, qd: &Vec3) -> f64 {
    0.5 * inertia_diagonal(p, q).dot(&qd.component_mul(qd))
}

/// ½ Iᵀ L I, magnetic energy (J) stored in the armature inductances, eq. (2).
pub fn magnetic_energy(p: &PlantParams, i: &Vec3) -> f64 {
    0.5 * p.la.dot(&i.component_mul(i))
}

/// τ = K_N I, motor torque (N·m; N for joint 3), eq. (2).
pub fn motor_torque(p: &PlantParams, i: &Vec3) -> Vec3 {
    p.kn.component_mul(i)
}

/// ẋ = [q̇, q̈, İ] of the plant at time t with inputs held (eqs. (1), (2); docs/model.md §1.1–1.3):
///
/// M(q) q̈ = K_N I − d_r − f + f_ext − C(q, q̇) q̇ − G(q)   (f_ext: docs/interface.md),
/// L İ = U − R I − K_e q̇ − d_a.
///
/// M is diagonal, so q̈ is a component-wise division (no matrix inverse). At |q2| = π/2 the
/// first division is by zero and q̈1 is not finite; [`crate::step()`] refuses such states first.
pub fn derivative(p: &PlantParams, t: f64, x: &PlantState, inp: &PlantInputs) -> PlantState {
    let geo = Geometry::new(p, &x.q);
    let inertia = Vec3::new(geo.a * geo.c2 * geo.c2, geo.a, p.m3);
    // sin t is shared by d_r,1 and d_a,2, cos q2 by M, C, G and f (same values as the public
    // disturbance functions).
    let sin_t = if p.enable_dr || p.enable_da {
        t.sin()
    } else {
        0.0
    };
    let mut generalized_force = motor_torque(p, &x.i) + inp.f_ext
        - coriolis_force_with(p, &geo, &x.qd)
        - gravity_vector_with(p, &geo);
    if p.enable_dr {
        generalized_force -= rigid_body_disturbance_with(sin_t, &x.q, &x.qd);
    }
    if p.enable_f {
        generalized_force -= friction_force_with(&x.q, geo.c2);
    }
    let mut armature_voltage = inp.u - p.r.component_mul(&x.i) - p.ke.component_mul(&x.qd);
    if p.enable_da {
        armature_voltage -= armature_disturbance_with(sin_t, t);
    }
    PlantState {
        q: x.qd,
        qd: generalized_force.component_div(&inertia),
        i: armature_voltage.component_div(&p.la),
    }
}
