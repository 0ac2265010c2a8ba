//! The packaged FMUs (`target/fmu/*.fmu`, written by `cargo fmu`) loaded with the `fmi` crate's
//! importer as a master would, against the pure model crates, the golden data and the
//! monolithic continuous loop.
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::sync::OnceLock;

use fmi::fmi2::instance::{CoSimulation, Common};
use plant_model::{step, PlantInputs, Vec3};
use system_tests::closed_loop::{
    continuous_settings, run_continuous, run_sampled, ClosedLoopSetup, Record,
};
use system_tests::golden::Golden;
use system_tests::master::{measured, per_joint, run_cosimulation, Ordering, Trajectory, Unit};
use system_tests::scenario::Scenario;

fn units() -> (Unit, Unit) {
    (
        Unit::load("fmu_plant").expect("plant FMU (run `cargo fmu`)"),
        Unit::load("fmu_controller").expect("controller FMU (run `cargo fmu`)"),
    )
}

fn scenario(name: &str) -> Scenario {
    Scenario::builtin(name).expect("scenario file")
}

/// The continuous loop of a case, recorded every 1 ms, computed once per test binary.
fn continuous(case: &'static str) -> &'static Record {
    static CASE1: OnceLock<Record> = OnceLock::new();
    static CASE2: OnceLock<Record> = OnceLock::new();
    let cell = if case == "case1" { &CASE1 } else { &CASE2 };
    cell.get_or_init(|| {
        let setup = ClosedLoopSetup::from_scenario(&scenario(case)).expect("setup");
        let record = run_continuous(&setup, 1e-3, &continuous_settings());
        assert!(record.failure.is_none(), "{:?}", record.failure);
        record
    })
}

/// max |Δq| between a co-simulation and the continuous loop at the 1 ms points, over
/// [from, until).
fn q_error(trajectory: &Trajectory, reference: &Record, from: f64, until: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for sample in &reference.samples {
        if sample.time < from || sample.time >= until {
            continue;
        }
        if let Some(k) = trajectory
            .time
            .iter()
            .position(|t| (t - sample.time).abs() < 1e-9)
        {
            for i in 0..3 {
                worst = worst.max((trajectory.q[k][i] - sample.plant.q[i]).abs());
            }
        }
    }
    worst
}

#[test]
fn plant_fmu_steps_like_the_pure_model() {
    // Same code, same compiler, same operations: the FMU's states agree with plant_model::step
    // to rounding (1e-12 relative allows for a different inlining/ordering in the cdylib).
    let (plant, _) = units();
    let mut instance = plant.instantiate("plant").expect("instantiate");
    instance
        .setup_experiment(None, 0.0, Some(1.0))
        .expect("setup");
    instance.enter_initialization_mode().expect("enter");
    instance.exit_initialization_mode().expect("exit");
    let u_refs = plant.real_references(&per_joint("U")).expect("U");
    let out_refs: Vec<u32> = ["q", "qd", "I"]
        .iter()
        .flat_map(|b| plant.real_references(&per_joint(b)).expect("outputs"))
        .collect();
    let model = plant_fmu::PlantFmu::default();
    let mut state = model.state;
    let h = 1e-4;
    for k in 0..2000 {
        let t = k as f64 * h;
        // A schedule of several volts, changing every 10 ms.
        let u = Vec3::new(
            3.0 * ((k / 100) as f64).sin(),
            -2.0 + (k / 100 % 3) as f64,
            1.5,
        );
        instance.set_real(&u_refs, u.as_slice()).expect("set U");
        instance.do_step(t, h, true).expect("step");
        state = step(
            &model.params,
            t,
            h,
            &state,
            &PlantInputs {
                u,
                f_ext: Vec3::zeros(),
            },
        )
        .expect("pure step");
    }
    let mut values = [0.0; 9];
    instance.get_real(&out_refs, &mut values).expect("get");
    let expected = state.to_vector();
    for (got, want) in values.iter().zip(expected.iter()) {
        assert!(
            (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
            "FMU {got} vs pure model {want}"
        );
    }
}

#[test]
fn case1_through_the_fmus_equals_the_monolithic_sampled_loop() {
    // The compiled master over the packaged FMUs runs exactly the operations of the monolithic
    // sampled loop: agreement to rounding (1e-10 in q over 10 s of a contracting loop).
    let (plant, controller) = units();
    let case1 = scenario("case1");
    let cosim = run_cosimulation(&plant, &controller, &case1, 1e-4, Ordering::GaussSeidel, 10);
    assert!(cosim.failure.is_none(), "{:?}", cosim.failure);
    let setup = ClosedLoopSetup::from_scenario(&case1).expect("setup");
    let sampled = run_sampled(&setup, 10);
    let mut worst: f64 = 0.0;
    for (k, sample) in sampled.samples.iter().enumerate().take(cosim.time.len()) {
        assert!((cosim.time[k] - sample.time).abs() < 1e-12);
        for i in 0..3 {
            worst = worst.max((cosim.q[k][i] - sample.plant.q[i]).abs());
            worst = worst.max((cosim.u_sat[k][i] - sample.output.u_sat[i]).abs() * 1e-3);
        }
    }
    println!("FMUs vs monolithic sampled loop: max |dq| (and |dU|/1000) = {worst:e}");
    assert!(worst <= 1e-10, "max difference {worst:e}");
}

#[test]
fn case1_through_the_fmus_with_euler_adaptation_matches_the_golden_cosimulation() {
    // tests/golden/README.md, like for like (explicit Euler adaptation at t_k): max |Δq| ≤ 1e-6,
    // max |ΔU| ≤ 1e-3 V.
    let (plant, controller) = units();
    let mut case1 = scenario("case1");
    case1
        .controller
        .insert("adaptation_method".to_owned(), toml::Value::Integer(1));
    let cosim = run_cosimulation(&plant, &controller, &case1, 1e-4, Ordering::GaussSeidel, 10);
    assert!(cosim.failure.is_none(), "{:?}", cosim.failure);
    let golden = Golden::load("case1_cosim_h1e-4.csv.gz").expect("golden");
    let (mut dq, mut du): (f64, f64) = (0.0, 0.0);
    for (row, t) in golden.column("time").iter().enumerate() {
        let k = (t / 1e-3).round() as usize;
        assert!((cosim.time[k] - t).abs() < 1e-9);
        for i in 0..3 {
            dq = dq.max((cosim.q[k][i] - golden.column(&format!("q{}", i + 1))[row]).abs());
            du = du.max((cosim.u_sat[k][i] - golden.column(&format!("U{}", i + 1))[row]).abs());
        }
    }
    println!(
        "FMUs (Euler adaptation) vs golden co-simulation: max |dq| = {dq:e}, max |dU| = {du:e}"
    );
    assert!(dq <= 1e-6, "max |dq| = {dq:e}");
    assert!(du <= 1e-3, "max |dU| = {du:e}");
}

#[test]
fn cosimulation_converges_to_the_continuous_loop_at_first_order() {
    // Zero-order hold of U over h: the co-simulation's error against the continuous loop is
    // O(h) + O(h²). Halving h must divide the error by about 2: each ratio within [1.7, 2.5]
    // (above 2 at the coarser pairs, where the O(h²) term still shows after 2 s), and the
    // finest ratio within [1.8, 2.2]. h = 2e-4 is left out: too close to the stability limit of
    // docs/model.md §4 to be in the asymptotic range.
    let (plant, controller) = units();
    let case1 = scenario("case1");
    let reference = continuous("case1");
    let steps: [f64; 4] = [1e-4, 5e-5, 2.5e-5, 1.25e-5];
    let mut errors = Vec::new();
    for h in steps {
        let every = (1e-3 / h).round() as usize;
        let cosim = run_cosimulation(&plant, &controller, &case1, h, Ordering::GaussSeidel, every);
        assert!(cosim.failure.is_none(), "h = {h}: {:?}", cosim.failure);
        let early = q_error(&cosim, reference, 0.0, 2.0);
        let late = q_error(&cosim, reference, 2.0, f64::INFINITY);
        println!("h = {h:e}: max |dq| = {early:e} (t < 2 s), {late:e} (t >= 2 s)");
        errors.push((early, late));
    }
    let mut ratios = Vec::new();
    for pair in errors.windows(2) {
        for (coarse, fine) in [(pair[0].0, pair[1].0), (pair[0].1, pair[1].1)] {
            let ratio = coarse / fine;
            println!("ratio {ratio:.3}");
            assert!(
                (1.7..=2.5).contains(&ratio),
                "error ratio {ratio} is not first order"
            );
            ratios.push(ratio);
        }
    }
    for ratio in &ratios[ratios.len() - 2..] {
        assert!(
            (1.8..=2.2).contains(ratio),
            "finest ratio {ratio} is not first order"
        );
    }
    // tests/golden/README.md: at h = 1e-4 max |Δq| ≤ 2e-3 before 2 s and ≤ 1e-5 after.
    assert!(
        errors[0].0 <= 2e-3 && errors[0].1 <= 1e-5,
        "{:?}",
        errors[0]
    );
}

#[test]
fn case2_through_the_fmus_agrees_with_the_continuous_loop() {
    // First order in h (previous test): at h = 1e-4 case 1 differs from the continuous loop by
    // ≤ 2e-3 before 2 s and ≤ 1e-5 after; case 2 starts near x_d with narrow bands, so the same
    // bounds hold with room. The claims: every margin positive all run.
    let (plant, controller) = units();
    let case2 = scenario("case2");
    let cosim = run_cosimulation(&plant, &controller, &case2, 1e-4, Ordering::GaussSeidel, 10);
    assert!(cosim.failure.is_none(), "{:?}", cosim.failure);
    let reference = continuous("case2");
    let early = q_error(&cosim, reference, 0.0, 2.0);
    let late = q_error(&cosim, reference, 2.0, f64::INFINITY);
    println!("case 2 at h = 1e-4: max |dq| = {early:e} (t < 2 s), {late:e} (t >= 2 s)");
    assert!(
        early <= 2e-3 && late <= 1e-5,
        "early {early:e}, late {late:e}"
    );
    // Margins of the continuous reference, from its bounds.
    let min_margin = reference
        .samples
        .iter()
        .flat_map(|s| {
            (0..3).map(move |i| {
                (s.output.k_upper[i] - s.plant.q[i]).min(s.plant.q[i] - s.output.k_lower[i])
            })
        })
        .fold(f64::INFINITY, f64::min);
    println!("case 2 continuous: min margin {min_margin:e}");
    assert!(min_margin > 0.0);
}

#[test]
fn a_too_large_step_stops_with_the_controller_constraint_message() {
    // docs/model.md §4: h = 1e-3 drives case 1 out of the joint-2 bound at t ≈ 0.52 s.
    let (plant, controller) = units();
    let mut case1 = scenario("case1");
    case1.stop_time = 2.0;
    let cosim = run_cosimulation(&plant, &controller, &case1, 1e-3, Ordering::GaussSeidel, 1);
    let failure = cosim.failure.expect("h = 1e-3 must fail");
    println!("{failure}");
    assert!(failure.contains("controller"), "{failure}");
    let last = *cosim.time.last().expect("some steps recorded");
    assert!((0.4..0.7).contains(&last), "stopped at {last}");
}

#[test]
fn controller_fmu_at_t0_of_case1_reproduces_the_golden_first_row() {
    // The golden file carries 11 significant digits: 1e-9 relative is 100 times its rounding.
    let (_, controller) = units();
    let golden = Golden::load("case1_cosim_h1e-4.csv.gz").expect("golden");
    assert_eq!(golden.column("time")[0], 0.0);
    let mut instance = controller.instantiate("controller").expect("instantiate");
    instance
        .setup_experiment(None, 0.0, Some(10.0))
        .expect("setup");
    instance.enter_initialization_mode().expect("enter");
    instance.exit_initialization_mode().expect("exit");
    let inputs = controller.real_references(&measured()).expect("inputs");
    let case1_state = [-1.8, 0.8, -0.6, 0.0, 0.0, 0.0, 0.1, 0.1, 0.1];
    instance
        .set_real(&inputs, &case1_state)
        .expect("set inputs");
    for (base, column) in [("U", "U"), ("T_d", "T_d"), ("u", "u")] {
        let refs = controller
            .real_references(&per_joint(base))
            .expect("outputs");
        let mut values = [0.0; 3];
        instance.get_real(&refs, &mut values).expect("get outputs");
        for (i, value) in values.iter().enumerate() {
            let want = golden.column(&format!("{column}{}", i + 1))[0];
            let relative = (value - want).abs() / want.abs().max(1e-300);
            println!(
                "{base}[{}] = {value:.12e}, golden {want:.12e}, relative {relative:e}",
                i + 1
            );
            assert!(
                relative <= 1e-9,
                "{base}[{}]: {value} vs golden {want}",
                i + 1
            );
        }
    }
}
