//! The parameter defaults: the paper's values (docs/model.md §2.8 and section 3, case 1).
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure should stop the test

use controller_model::{AdaptationMethod, ControllerParams, Vec3};

#[test]
fn defaults_are_the_paper_values() {
    let p = ControllerParams::default();
    // docs/model.md §2.8, section 3 (case 1) and the trajectory defaults of docs/interface.md,
    // exact literals.
    assert_eq!(
        (p.k1, p.k2, p.k3),
        (Vec3::repeat(3.0), Vec3::repeat(1.0), Vec3::repeat(1.0))
    );
    assert_eq!((p.gamma1, p.gamma2), (100.0, 100.0));
    assert_eq!([p.sigma1, p.sigma2, p.sigma_r, p.sigma_a], [0.05; 4]);
    assert_eq!([p.eta1, p.eta2, p.eta3], [0.1; 3]);
    assert_eq!(p.f_bar, Vec3::new(2.0, 2.0, 1.0));
    assert_eq!(
        (p.tau_m, p.u_m),
        (Vec3::new(30.0, 30.0, 20.0), Vec3::new(30.0, 30.0, 20.0))
    );
    assert_eq!(p.kn, Vec3::repeat(30.0));
    assert_eq!(
        (p.nn_center_min, p.nn_center_max, p.nn_width),
        (-3.0, 3.0, 10.0)
    );
    assert_eq!([p.w1_0, p.w2_0, p.dr_0, p.da_0], [0.1; 4]);
    assert_eq!(p.a_u, Vec3::new(0.0, 0.8, 0.0));
    assert_eq!(p.a_l, Vec3::new(1.8, 0.0, 0.6));
    assert_eq!(p.a_o, Vec3::repeat(0.2));
    assert_eq!(p.traj_amp, Vec3::new(1.0, 0.5, 0.2));
    assert_eq!(p.traj_freq, Vec3::new(2.0, 1.0, 1.0));
    assert_eq!(p.traj_decay, Vec3::new(0.2, 0.0, 0.0));
    assert!(!p.external_reference);
    assert_eq!(p.adaptation, AdaptationMethod::ExactHold);
}

#[test]
fn adaptation_methods_are_numbered_0_and_1() {
    assert_eq!(AdaptationMethod::ExactHold.to_index(), 0);
    assert_eq!(
        AdaptationMethod::from_index(AdaptationMethod::ExplicitEuler.to_index()),
        Some(AdaptationMethod::ExplicitEuler)
    );
    assert_eq!(AdaptationMethod::from_index(2), None);
}
