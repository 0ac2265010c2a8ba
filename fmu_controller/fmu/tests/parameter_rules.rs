//! The parameter rules of docs/interface.md, "Bad input" (a_u, a_l, f_bar >= 0; a_o, tau_M,
//! u_M, eta*, nn_width, KN, k1, k2, k3, Gamma*, sigma* > 0; nn_center_min < nn_center_max;
//! every value finite), as the controller's table and ExitInitializationMode apply them: errors
//! name the FMU variable (1-based), the value and the rule.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure should stop the test

use controller_fmu::ControllerFmu;
use controller_model::{ControllerParams, Vec3};
use model_description::{FmuModel, ModelError, ParameterError};

/// What ExitInitializationMode says of these parameters.
fn validate(p: ControllerParams) -> Result<(), ParameterError> {
    let mut fmu = ControllerFmu {
        params: p,
        ..ControllerFmu::default()
    };
    match fmu.exit_initialization(0.0) {
        Ok(()) => Ok(()),
        Err(ModelError::Parameter(error)) => Err(error),
        Err(other) => panic!("a parameter rule gave a non-parameter error: {other}"),
    }
}

fn error_of(p: ControllerParams) -> ParameterError {
    validate(p).expect_err("parameters should be rejected")
}

#[test]
fn defaults_are_valid() {
    validate(ControllerParams::default()).unwrap();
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
        ("a_u[1]", "must be >= 0")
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
    validate(p).unwrap();
}
