//! Port power balances over a simulated interval, with the inputs held per 10 ms
//! segment like an FMI master does:
//!
//! - mechanical: Δ(T + P) = ∫ q̇ᵀ (K_N I − d_r − f + f_ext) dt   (from eq. (1) and Property 1:
//!   q̇ᵀ(½Ṁ − C)q̇ = 0 and q̇ᵀG = dP/dt);
//! - electrical: Δ(½ Iᵀ L I) = ∫ Iᵀ (U − R I − K_e q̇ − d_a) dt   (from eq. (2)).
//!
//! The two do not add up to one balance: the converted powers q̇ᵀ K_N I and Iᵀ K_e q̇ differ
//! because K_N = 30 ≠ K_e = 0.19 in the paper's values. That is the model, not an error.

mod common;

use common::{input_schedule, scheduled_input, simulate_schedule, SEGMENT};
use plant_model::{
    armature_disturbance, friction_force, kinetic_energy, magnetic_energy, motor_torque,
    potential_energy, rigid_body_disturbance, PlantInputs, PlantParams, PlantState,
};

fn mechanical_power(p: &PlantParams, t: f64, x: &PlantState, inp: &PlantInputs) -> f64 {
    let force =
        motor_torque(p, &x.i) - rigid_body_disturbance(p, t, &x.q, &x.qd) - friction_force(p, &x.q)
            + inp.f_ext;
    x.qd.dot(&force)
}

fn electrical_power(p: &PlantParams, t: f64, x: &PlantState, inp: &PlantInputs) -> f64 {
    let voltage =
        inp.u - p.r.component_mul(&x.i) - p.ke.component_mul(&x.qd) - armature_disturbance(p, t);
    x.i.dot(&voltage)
}

/// Composite Simpson over each 10 ms input segment (the integrand jumps where U or f_ext does,
/// so no rule may straddle a segment boundary), from samples at every communication point.
/// Returns (∫ power dt, ∫ |power| dt) — the second as the scale for the tolerance.
fn integrate_power(
    p: &PlantParams,
    trajectory: &[(f64, PlantState)],
    schedule: &[PlantInputs],
    h: f64,
    power: fn(&PlantParams, f64, &PlantState, &PlantInputs) -> f64,
) -> (f64, f64) {
    let per_segment = (SEGMENT / h).round() as usize;
    assert_eq!(
        per_segment % 2,
        0,
        "Simpson needs an even number of intervals"
    );
    let segments = (trajectory.len() - 1) / per_segment;
    let (mut integral, mut magnitude) = (0.0, 0.0);
    for segment in 0..segments {
        let inp = scheduled_input(schedule, segment * per_segment, h);
        let mut sum = 0.0;
        let mut abs_sum = 0.0;
        for j in 0..=per_segment {
            let (t, x) = &trajectory[segment * per_segment + j];
            let weight = if j == 0 || j == per_segment {
                1.0
            } else if j % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let value = power(p, *t, x, &inp);
            sum += weight * value;
            abs_sum += weight * value.abs();
        }
        integral += sum * h / 3.0;
        magnitude += abs_sum * h / 3.0;
    }
    (integral, magnitude)
}

#[test]
fn mechanical_and_electrical_port_balances_close() {
    let p = PlantParams::default();
    // The scenario with a held external force, so all terms of both balances are exercised.
    let schedule = input_schedule("fext");
    // Fine samples for the quadrature: communication step 1.25e-5 s (the plant step itself is
    // error-controlled at rtol 1e-10, so the samples are the solution, not an approximation).
    let h = 1.25e-5;
    let duration = 0.2;
    let trajectory = match simulate_schedule(&p, &schedule, h, duration) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let (t0, x0) = trajectory[0];
    let (t1, x1) = trajectory[trajectory.len() - 1];
    assert!((t1 - duration).abs() < 1e-12 && t0 == 0.0);

    let mechanical_energy =
        |x: &PlantState| kinetic_energy(&p, &x.q, &x.qd) + potential_energy(&p, &x.q);
    let delta_mechanical = mechanical_energy(&x1) - mechanical_energy(&x0);
    let (work_mechanical, scale_mechanical) =
        integrate_power(&p, &trajectory, &schedule, h, mechanical_power);

    let delta_magnetic = magnetic_energy(&p, &x1.i) - magnetic_energy(&p, &x0.i);
    let (work_electrical, scale_electrical) =
        integrate_power(&p, &trajectory, &schedule, h, electrical_power);

    eprintln!(
        "mechanical: ΔE = {delta_mechanical:.12e}, ∫P = {work_mechanical:.12e}, ∫|P| = \
         {scale_mechanical:.3e}, rel. mismatch {:.2e}",
        (delta_mechanical - work_mechanical).abs() / scale_mechanical
    );
    eprintln!(
        "electrical: ΔE = {delta_magnetic:.12e}, ∫P = {work_electrical:.12e}, ∫|P| = \
         {scale_electrical:.3e}, rel. mismatch {:.2e}",
        (delta_magnetic - work_electrical).abs() / scale_electrical
    );
    // Tolerance 1e-9 of ∫|power|. The remaining mismatch is Simpson's quadrature error (it
    // shrinks 16x per halving of the sample spacing, as a fourth-order rule's does), so the
    // dynamics close both balances to the quadrature's level, well below 1e-9 at this spacing,
    // while a missing power term (f_ext's, d_a's) leaves a mismatch orders of magnitude above.
    assert!(
        (delta_mechanical - work_mechanical).abs() <= 1e-9 * scale_mechanical,
        "mechanical balance: ΔE = {delta_mechanical}, ∫ q̇ᵀ(K_N I − d_r − f + f_ext) dt = {work_mechanical}"
    );
    assert!(
        (delta_magnetic - work_electrical).abs() <= 1e-9 * scale_electrical,
        "electrical balance: ΔE = {delta_magnetic}, ∫ Iᵀ(U − R I − K_e q̇ − d_a) dt = {work_electrical}"
    );
    // Both balances are non-trivial: energy moved through each port.
    assert!(scale_mechanical > 1.0 && scale_electrical > 0.1);
}
