//! Algebraic identities of the rigid body (docs/model.md §1.1, Property 1), an independent check of
//! M and P against a point-mass/rod model of the arm, and the input and disturbance terms of
//! the derivative (docs/model.md §1.2, §1.3, docs/interface.md f_ext sign).

use nalgebra::{Matrix3, Vector3};
use plant_model::{
    armature_disturbance, coriolis_force, coriolis_matrix, derivative, friction_force,
    gravity_vector, inertia_matrix, kinetic_energy, potential_energy, rigid_body_disturbance, step,
    PlantInputs, PlantParams, PlantState, Vec3,
};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The workspace of the brief: any azimuth, |q2| < 1.5, q3 in [−0.6, 0.6].
fn random_configuration(rng: &mut ChaCha8Rng) -> Vec3 {
    Vec3::new(
        rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
        rng.random_range(-1.5..1.5),
        rng.random_range(-0.6..0.6),
    )
}

fn random_vector(rng: &mut ChaCha8Rng, scale: f64) -> Vec3 {
    Vec3::new(
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
    )
}

proptest! {
    /// M(q) symmetric positive definite on the workspace (Property 1).
    #[test]
    fn inertia_is_symmetric_positive_definite(
        q1 in -3.2_f64..3.2, q2 in -1.5_f64..1.5, q3 in -0.6_f64..0.6
    ) {
        let p = PlantParams::default();
        let m = inertia_matrix(&p, &Vec3::new(q1, q2, q3));
        // Exact symmetry: M is assembled diagonal, any off-diagonal value would be a bug.
        prop_assert_eq!(m, m.transpose());
        // Smallest eigenvalue bound: A ≥ m2 L2²/3 = 0.0341 and cos² q2 ≥ cos² 1.5 = 0.0050, so
        // λ_min ≥ 1.7e-4 > 1e-4 (a margin for the bound, not for rounding: these are products
        // of a few floats).
        let eigen = m.symmetric_eigen();
        prop_assert!(eigen.eigenvalues.min() > 1e-4, "eigenvalues {}", eigen.eigenvalues);
        prop_assert!(m.cholesky().is_some());
    }

    /// G(q) = ∂P/∂q (docs/model.md §1.1), central differences.
    #[test]
    fn gravity_is_gradient_of_potential(
        q1 in -3.2_f64..3.2, q2 in -1.5_f64..1.5, q3 in -0.6_f64..0.6
    ) {
        let p = PlantParams::default();
        let q = Vec3::new(q1, q2, q3);
        let g = gravity_vector(&p, &q);
        let eps = 1e-5;
        for j in 0..3 {
            let dq = Vec3::ith(j, eps);
            let numeric = (potential_energy(&p, &(q + dq)) - potential_energy(&p, &(q - dq)))
                / (2.0 * eps);
            // Central difference: truncation ε² P'''/6 ≈ 1e-10 (P''' = O(1) J), rounding
            // ≈ |P| 1e-16 / ε ≈ 1e-10 (P ≈ 8 J with its constant part): 1e-8 is 50x both.
            prop_assert!((numeric - g[j]).abs() <= 1e-8 * (1.0 + g[j].abs()),
                "joint {}: dP/dq = {numeric}, G = {}", j + 1, g[j]);
        }
    }

    /// C q̇ in closed form (used by the derivative) equals the matrix of docs/model.md §1.1 times q̇.
    #[test]
    fn coriolis_force_is_matrix_times_velocity(
        q1 in -3.2_f64..3.2, q2 in -1.5_f64..1.5, q3 in -0.6_f64..0.6,
        qd1 in -20.0_f64..20.0, qd2 in -20.0_f64..20.0, qd3 in -5.0_f64..5.0,
    ) {
        let p = PlantParams::default();
        let q = Vec3::new(q1, q2, q3);
        let qd = Vec3::new(qd1, qd2, qd3);
        let from_matrix = coriolis_matrix(&p, &q, &qd) * qd;
        let closed_form = coriolis_force(&p, &q, &qd);
        // Same products summed in a different order: a few ulp of the largest term.
        let scale = 1.0 + qd.norm_squared();
        prop_assert!((from_matrix - closed_form).amax() <= 1e-13 * scale,
            "{from_matrix} vs {closed_form}");
    }
}

/// Ṁ along q̇ by central differences: dM/dt = Σ_i ∂M/∂q_i q̇_i ≈ (M(q + ε q̇) − M(q − ε q̇)) / 2ε.
fn inertia_rate(p: &PlantParams, q: &Vec3, qd: &Vec3, eps: f64) -> Matrix3<f64> {
    (inertia_matrix(p, &(q + qd * eps)) - inertia_matrix(p, &(q - qd * eps))) / (2.0 * eps)
}

/// xᵀ(Ṁ − 2C)x = 0 for every x: Ṁ − 2C is skew-symmetric (Property 1), checked along random
/// open-loop trajectories (states reached by `step` under random held voltages).
#[test]
fn inertia_rate_minus_twice_coriolis_is_skew_along_trajectories() {
    let p = PlantParams::default();
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0001);
    let mut checked = 0;
    for _trajectory in 0..20 {
        let mut x = PlantState {
            q: random_configuration(&mut rng) * 0.8,
            qd: random_vector(&mut rng, 3.0),
            i: random_vector(&mut rng, 1.0),
        };
        let mut t = 0.0;
        for _ in 0..50 {
            let input = PlantInputs {
                u: random_vector(&mut rng, 5.0),
                f_ext: Vec3::zeros(),
            };
            let h = 1e-3;
            match step(&p, t, h, &x, &input) {
                Ok(next) => x = next,
                Err(_) => break, // the open-loop arm may leave the workspace: stop there
            }
            t += h;
            if x.q[1].abs() > 1.5 {
                break;
            }
            let eps = 1e-6;
            let n = inertia_rate(&p, &x.q, &x.qd, eps) - coriolis_matrix(&p, &x.q, &x.qd) * 2.0;
            let scale = 1.0 + x.qd.norm() * (1.0 + x.qd.norm());
            for _ in 0..5 {
                let v = random_vector(&mut rng, 1.0);
                let quadratic_form = v.dot(&(n * v));
                // FD of M: truncation ε² |q̇|³ M''' ≈ 1e-12·|q̇|³, rounding 1e-16 |M| / ε ≈
                // 1e-11; the C terms are O(|q̇|): 1e-9 · scale is 100x the worst of those.
                assert!(
                    quadratic_form.abs() <= 1e-9 * scale,
                    "x^T (Mdot - 2C) x = {quadratic_form} at q = {}, qd = {}",
                    x.q,
                    x.qd
                );
            }
            // The stronger statement: N + Nᵀ = 0 element-wise.
            assert!(
                (n + n.transpose()).amax() <= 1e-9 * scale,
                "N + N^T = {}",
                n + n.transpose()
            );
            checked += 1;
        }
    }
    assert!(checked >= 200, "only {checked} states checked");
}

/// Position of a point at distance `s` along link 2 from the joint-2 axis (s = r for the slider):
/// (s c2 cos q1, s c2 sin q1, L1 + s s2), the Stanford-arm geometry of docs/model.md §1.1.
fn point_on_link2(p: &PlantParams, q: &Vec3, s: f64) -> Vector3<f64> {
    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    Vector3::new(s * c2 * c1, s * c2 * s1, p.l1 + s * s2)
}

/// T and P of docs/model.md §1.1 against an independent model: the slider as a point mass and link 2
/// as a uniform rod (Gauss–Legendre points along it), velocities by differentiating positions.
/// This checks the Stanford-arm M and the heights behind G, not only their internal consistency.
#[test]
fn energies_match_a_point_mass_model_of_the_arm() {
    let p = PlantParams::default();
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0002);
    // 3-point Gauss–Legendre on [0, L2]: exact for the rod's quadratic-in-s kinetic energy.
    let nodes = [-(0.6_f64.sqrt()), 0.0, 0.6_f64.sqrt()];
    let weights = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
    for _ in 0..200 {
        let q = random_configuration(&mut rng);
        let qd = random_vector(&mut rng, 5.0);
        let eps = 1e-6;
        let velocity = |s: f64| {
            (point_on_link2(&p, &(q + qd * eps), s) - point_on_link2(&p, &(q - qd * eps), s))
                / (2.0 * eps)
        };
        let slider_radius = p.l2 + q[2];
        // The slider's radius changes with q3 at rate q̇3: its velocity has that radial part.
        let slider_velocity = (point_on_link2(&p, &(q + qd * eps), p.l2 + q[2] + qd[2] * eps)
            - point_on_link2(&p, &(q - qd * eps), p.l2 + q[2] - qd[2] * eps))
            / (2.0 * eps);
        let mut rod_kinetic = 0.0;
        let mut rod_height = 0.0;
        for (node, weight) in nodes.iter().zip(weights) {
            let s = 0.5 * p.l2 * (1.0 + node);
            let dm = p.m2 * 0.5 * weight; // mass element of the rod (weights sum to 2)
            rod_kinetic += 0.5 * dm * velocity(s).norm_squared();
            rod_height += dm * point_on_link2(&p, &q, s)[2];
        }
        let kinetic = rod_kinetic + 0.5 * p.m3 * slider_velocity.norm_squared();
        let potential = p.g
            * (p.m1 * p.l1 / 2.0 + rod_height + p.m3 * point_on_link2(&p, &q, slider_radius)[2]);
        // FD velocities: relative truncation ε² ≈ 1e-12, rounding 1e-16/ε ≈ 1e-10 relative.
        let t_model = kinetic_energy(&p, &q, &qd);
        assert!(
            (t_model - kinetic).abs() <= 1e-8 * (1.0 + kinetic),
            "T = {t_model}, point model {kinetic} at q = {q}, qd = {qd}"
        );
        // Same sums of a few products: rounding only.
        let p_model = potential_energy(&p, &q);
        assert!(
            (p_model - potential).abs() <= 1e-12 * (1.0 + potential.abs()),
            "P = {p_model}, point model {potential}"
        );
    }
}

fn sample_state() -> PlantState {
    PlantState {
        q: Vec3::new(-1.8, 0.8, -0.6),
        qd: Vec3::new(0.7, -1.3, 0.4),
        i: Vec3::new(0.3, -0.2, 0.5),
    }
}

/// f_ext enters with a plus sign: M q̈ = … + f_ext (docs/interface.md), so a force F on joint j adds
/// exactly F / M_jj to q̈_j and nothing elsewhere; U adds U/L to İ.
#[test]
fn external_force_and_voltage_enter_with_their_signs() {
    let p = PlantParams::default();
    let x = sample_state();
    let t = 0.37;
    let base = derivative(&p, t, &x, &PlantInputs::default());
    let m = inertia_matrix(&p, &x.q);
    for j in 0..3 {
        let force = PlantInputs {
            u: Vec3::zeros(),
            f_ext: Vec3::ith(j, 2.5),
        };
        let pushed = derivative(&p, t, &x, &force);
        let expected = Vec3::ith(j, 2.5 / m[(j, j)]);
        // One rounding of the sum of forces, relative to the largest force term (≈ 30 N).
        assert!(
            (pushed.qd - base.qd - expected).amax() <= 1e-12 * (1.0 + base.qd.amax()),
            "joint {}: {} vs {}",
            j + 1,
            pushed.qd - base.qd,
            expected
        );
        assert_eq!(pushed.q, base.q);
        assert_eq!(pushed.i, base.i);
        let voltage = PlantInputs {
            u: Vec3::ith(j, 1.2),
            f_ext: Vec3::zeros(),
        };
        let driven = derivative(&p, t, &x, &voltage);
        assert!(
            (driven.i - base.i - Vec3::ith(j, 1.2 / p.la[j])).amax() <= 1e-12 * base.i.amax(),
            "joint {}",
            j + 1
        );
        assert_eq!(driven.qd, base.qd);
    }
}

/// Each switch removes exactly its term: d_r and f from the force balance (divided by M),
/// d_a from the armature balance (divided by L); switched off, the function is zero.
#[test]
fn disturbance_switches_remove_exactly_their_term() {
    let all_on = PlantParams::default();
    let x = sample_state();
    let t = 0.37;
    let inputs = PlantInputs {
        u: Vec3::new(1.0, -2.0, 3.0),
        f_ext: Vec3::new(0.1, 0.2, -0.3),
    };
    let m = inertia_matrix(&all_on, &x.q).diagonal();
    let with_all = derivative(&all_on, t, &x, &inputs);
    let d_r = rigid_body_disturbance(&all_on, t, &x.q, &x.qd);
    let d_a = armature_disturbance(&all_on, t);
    let f = friction_force(&all_on, &x.q);
    // docs/model.md §1.3 values at this state, written out.
    let expected_d_r = Vec3::new(2.0 * t.sin(), 3.0 * x.q.norm(), 6.0 * x.qd.norm());
    let expected_d_a = Vec3::new((-2.0 * t).exp(), 0.2 * t.sin(), 0.5 * (-5.0 * t).exp());
    let expected_f = Vec3::new(2.0 * x.q[0].sin(), 2.0 * x.q[1].cos(), x.q[2].sin());
    // d_a's exponentials come from e^(−t) powers: a few ulp.
    assert!((d_r - expected_d_r).amax() <= 1e-15 * expected_d_r.amax());
    assert!((d_a - expected_d_a).amax() <= 1e-15);
    assert!((f - expected_f).amax() <= 1e-15 * expected_f.amax());

    let tolerance = 1e-12 * (1.0 + with_all.qd.amax() + with_all.i.amax());
    let cases: [(&str, PlantParams, Vec3, Vec3); 3] = [
        (
            "d_r",
            PlantParams {
                enable_dr: false,
                ..all_on
            },
            d_r.component_div(&m),
            Vec3::zeros(),
        ),
        (
            "f",
            PlantParams {
                enable_f: false,
                ..all_on
            },
            f.component_div(&m),
            Vec3::zeros(),
        ),
        (
            "d_a",
            PlantParams {
                enable_da: false,
                ..all_on
            },
            Vec3::zeros(),
            d_a.component_div(&all_on.la),
        ),
    ];
    for (name, p, qdd_shift, idot_shift) in cases {
        let without = derivative(&p, t, &x, &inputs);
        // The disturbance is subtracted, so switching it off adds it back.
        assert!(
            (without.qd - with_all.qd - qdd_shift).amax() <= tolerance,
            "{name}: q̈ changed by {}, expected {qdd_shift}",
            without.qd - with_all.qd
        );
        assert!(
            (without.i - with_all.i - idot_shift).amax() <= tolerance,
            "{name}: İ changed by {}, expected {idot_shift}",
            without.i - with_all.i
        );
    }
    let all_off = PlantParams {
        enable_dr: false,
        enable_da: false,
        enable_f: false,
        ..all_on
    };
    assert_eq!(
        rigid_body_disturbance(&all_off, t, &x.q, &x.qd),
        Vec3::zeros()
    );
    assert_eq!(armature_disturbance(&all_off, t), Vec3::zeros());
    assert_eq!(friction_force(&all_off, &x.q), Vec3::zeros());
    // And in a step: switching d_r off changes the trajectory.
    let h = 1e-3;
    let on = step(&all_on, t, h, &x, &inputs);
    let off = step(&all_off, t, h, &x, &inputs);
    assert!(matches!((on, off), (Ok(a), Ok(b)) if a != b));
}
