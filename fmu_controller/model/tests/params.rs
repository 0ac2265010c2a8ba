//! Parameter defaults and validation by INTERFACE.md's rules: errors name the FMU variable
//! (1-based), the value and the rule.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure should stop the test

use controller_model::{AdaptationMethod, ControllerParams, ParameterError, ValueRule, Vec3};

fn error_of(p: ControllerParams) -> ParameterError {
    p.validate().expect_err("parameters should be rejected")
}

#[test]
fn defaults_are_the_paper_values_and_valid() {
    let p = ControllerParams::default();
    p.validate().unwrap();
    // MODEL.md 2.8, section 3 (case 1) and INTERFACE.md trajectory defaults, exact literals.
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
fn errors_name_variable_value_and_rule() {
    let base = ControllerParams::default();
    let mut k1 = base;
    k1.k1[1] = -1.0;
    let e = error_of(k1);
    assert_eq!((e.variable.as_str(), e.value), ("k1[2]", -1.0));
    assert!(e.rule.contains("> 0"), "{}", e.rule);
    let shown = e.to_string();
    for needle in ["k1[2]", "-1", "> 0"] {
        assert!(shown.contains(needle), "{needle:?} missing from {shown}");
    }

    let mut a_o = base;
    a_o.a_o[2] = 0.0;
    let e = error_of(a_o);
    assert_eq!((e.variable.as_str(), e.value), ("a_o[3]", 0.0));

    let e = error_of(ControllerParams {
        gamma1: 0.0,
        ..base
    });
    assert_eq!(e.variable, "Gamma1");

    let e = error_of(ControllerParams {
        sigma_a: f64::NAN,
        ..base
    });
    assert_eq!(e.variable, "sigma_a");
    assert!(e.rule.contains("finite"));

    let mut a_u = base;
    a_u.a_u[0] = -0.1;
    let e = error_of(a_u);
    assert_eq!(
        (e.variable.as_str(), e.rule.as_str()),
        ("a_u[1]", "must be finite and >= 0")
    );

    let mut kn = base;
    kn.kn[2] = f64::INFINITY;
    assert_eq!(error_of(kn).variable, "KN[3]");
    let mut tau_m = base;
    tau_m.tau_m[0] = -30.0;
    assert_eq!(error_of(tau_m).variable, "tau_M[1]");
    let mut u_m = base;
    u_m.u_m[1] = 0.0;
    assert_eq!(error_of(u_m).variable, "u_M[2]");
    assert_eq!(
        error_of(ControllerParams { eta2: -0.1, ..base }).variable,
        "eta2"
    );
    assert_eq!(
        error_of(ControllerParams {
            nn_width: 0.0,
            ..base
        })
        .variable,
        "nn_width"
    );
    assert_eq!(
        error_of(ControllerParams {
            w2_0: f64::NAN,
            ..base
        })
        .variable,
        "W2_0"
    );
    let mut f_bar = base;
    f_bar.f_bar[0] = -1.0;
    assert_eq!(error_of(f_bar).variable, "f_bar[1]");
    let mut decay = base;
    decay.traj_decay[1] = f64::NEG_INFINITY;
    assert_eq!(error_of(decay).variable, "traj_decay[2]");

    let e = error_of(ControllerParams {
        nn_center_min: 3.0,
        nn_center_max: 3.0,
        ..base
    });
    assert_eq!((e.variable.as_str(), e.value), ("nn_center_max", 3.0));
    assert!(
        e.rule.contains("greater than nn_center_min = 3"),
        "{}",
        e.rule
    );
}

#[test]
fn allowed_edge_values_pass() {
    // a_u, a_l = 0 (case 1 uses them), f̄ = 0, any finite initial weights and trajectory.
    let p = ControllerParams {
        a_u: Vec3::zeros(),
        a_l: Vec3::zeros(),
        f_bar: Vec3::zeros(),
        w1_0: -1e6,
        dr_0: -3.0,
        traj_decay: Vec3::repeat(-1.0),
        ..ControllerParams::default()
    };
    p.validate().unwrap();
}

#[test]
fn value_rules_per_variable() {
    assert_eq!(
        ValueRule::for_parameter("a_u"),
        Some(ValueRule::NonNegative)
    );
    assert_eq!(
        ValueRule::for_parameter("Gamma2"),
        Some(ValueRule::Positive)
    );
    assert_eq!(ValueRule::for_parameter("W1_0"), Some(ValueRule::Finite));
    assert_eq!(ValueRule::for_parameter("q"), None);
    let e = ValueRule::Positive.check("eta1", 0.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid controller parameter eta1 = 0: must be finite and > 0"
    );
    assert_eq!(
        AdaptationMethod::from_index(AdaptationMethod::ExplicitEuler.to_index()),
        Some(AdaptationMethod::ExplicitEuler)
    );
    assert_eq!(AdaptationMethod::from_index(2), None);
}
