//! Criterion micro-benchmarks (`cargo bench -p fmu_benches`; CI runs `-- --test`, one pass of
//! each). Every FMU figure goes through the C ABI of the packaged `target/fmu/*.fmu` (its `.so`
//! loaded by the thin importer `fmi2_conformance::thin`), replaying case 1 from the monolithic
//! loop so that a unit sees exactly the states and inputs of the closed loop:
//!
//! - `controller/output_evaluation`: fmi2SetReal(q, qd, I) + fmi2GetReal(U), the direct
//!   feedthrough evaluation at t_k;
//! - `controller/eval+do_step`: the same plus fmi2DoStep(t_k, h): the controller's whole cost
//!   per communication step (target ≤ 1 µs);
//! - `plant/do_step/h=1e-4` and `h=1e-3`: fmi2SetReal(U) + fmi2DoStep (target ≤ 2 µs at 1e-4);
//!   `plant/set_real_U` alone, to subtract;
//! - `controller_fmi3/*` and `plant_fmi3/*`: the same replay through the FMI 3.0 binaries of
//!   `target/fmu/fmi3/*.fmu` (`binaries/x86_64-linux/<id>.so`, over the thin importer
//!   `fmi3_conformance::thin`): `event_mode/output_evaluation` (fmi3EnterEventMode,
//!   fmi3SetFloat64(q, qd, I), fmi3GetFloat64(U), fmi3UpdateDiscreteStates, fmi3EnterStepMode)
//!   and `event_mode/eval+do_step` (the same plus fmi3DoStep), the controller's communication
//!   step with Event Mode; `step_mode/set+do_step+get` (fmi3SetFloat64(q, qd, I), fmi3DoStep,
//!   fmi3GetFloat64(U)), its step in Step Mode only; `plant_fmi3/do_step/h=1e-4`
//!   (fmi3SetFloat64(U) + fmi3DoStep) and `plant_fmi3/set_float64_U` alone;
//! - `closed_loop/sampled_step`: one step of the monolithic loop
//!   (`system_tests::closed_loop::sampled_step`), the floor;
//! - `pure/*`: `plant_model::step` and `controller_model::evaluate` called directly.
//!
//! Without the packaged FMUs (`cargo fmu` not run) the FMU groups are skipped with a message.

use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use controller_fmu::ControllerFmu;
use controller_model::HoldFactors;
use controller_model::{advance_adaptation, evaluate, reference_in_use, Measurement};
use criterion::{criterion_group, criterion_main, Criterion};
use fmi2_conformance::thin::{Fmu, Instance, Scalar};
use fmi3_conformance::Subject;
use fmu_benches::thin_fmi3::fmi3_subject;
use fmu_benches::{measured, packaged_fmu, per_joint, Replay};
use nalgebra::Vector3;
use plant_fmu::PlantFmu;
use plant_model::{PlantInputs, PlantState};
use system_tests::closed_loop::{sampled_step, ClosedLoopSetup};
use system_tests::scenario::Scenario;

/// Simulated time replayed (then the instance restarts at t = 0, untimed): the whole of case 1.
const REPLAY_SECONDS: f64 = 10.0;

fn replay() -> Replay {
    Replay::case1(REPLAY_SECONDS).unwrap_or_else(|e| panic!("monolithic loop: {e}"))
}

fn fmu(id: &str) -> Option<PathBuf> {
    match packaged_fmu(id) {
        Ok(path) => Some(path),
        Err(message) => {
            eprintln!("fmu_calls: skipping the {id} benchmarks: {message}");
            None
        }
    }
}

fn initialized<'a>(fmu: &'a Fmu, name: &str) -> Instance<'a> {
    let mut instance = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    instance
        .enter_initialization(REPLAY_SECONDS + 1.0)
        .and_then(|()| instance.exit_initialization())
        .unwrap_or_else(|e| panic!("{e}"));
    instance
}

/// A plant instance started at t_k from the closed loop's state x(t_k) (q0, qd0, I0).
fn plant_at<'a>(fmu: &'a Fmu, replay: &Replay, k: usize) -> Instance<'a> {
    let mut instance = fmu.instantiate("plant").unwrap_or_else(|e| panic!("{e}"));
    let names = ["q0", "qd0", "I0"].iter().flat_map(|b| per_joint(b));
    instance
        .enter_initialization_at(k as f64 * replay.h, REPLAY_SECONDS + 1.0)
        .unwrap_or_else(|e| panic!("{e}"));
    for (name, value) in names.zip(replay.x[k]) {
        instance
            .set_by_name(&name, Scalar::Real(value))
            .unwrap_or_else(|e| panic!("{e}"));
    }
    instance
        .exit_initialization()
        .unwrap_or_else(|e| panic!("{e}"));
    instance
}

/// A replaying instance: `k` is the next step. At the end of the replay it starts over with a
/// fresh instance at t = 0; with `segment` > 0 (plant only) it restarts every `segment` steps
/// from the closed loop's state there. Restarts are outside the timed part.
struct Cursor<'a> {
    fmu: &'a Fmu,
    name: &'static str,
    instance: Instance<'a>,
    k: usize,
    end: usize,
    stride: usize,
    segment: usize,
    segment_end: usize,
}

impl<'a> Cursor<'a> {
    fn new(fmu: &'a Fmu, name: &'static str, end: usize, stride: usize) -> Self {
        Cursor {
            fmu,
            name,
            instance: initialized(fmu, name),
            k: 0,
            end,
            stride,
            segment: 0,
            segment_end: end,
        }
    }

    /// Restarts when the replay (or the segment) is used up.
    fn wrap(&mut self, replay: &Replay) {
        if self.k + self.stride > self.end {
            self.instance = initialized(self.fmu, self.name);
            self.k = 0;
            self.segment_end = if self.segment > 0 {
                self.segment
            } else {
                self.end
            };
        } else if self.k + self.stride > self.segment_end {
            self.instance = plant_at(self.fmu, replay, self.k);
            self.segment_end = (self.k + self.segment).min(self.end);
        }
    }

    /// Steps left before the next restart.
    fn left(&self) -> usize {
        (self.segment_end.min(self.end) - self.k) / self.stride
    }
}

fn controller_benches(c: &mut Criterion, replay: &Replay) {
    let Some(path) = fmu("fmu_controller") else {
        return;
    };
    let fmu = Fmu::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let inputs = fmu.reals(&measured()).unwrap_or_else(|e| panic!("{e}"));
    let u_vr = fmu.reals(&per_joint("U")).unwrap_or_else(|e| panic!("{e}"));
    let h = replay.h;
    let end = replay.steps();
    let mut group = c.benchmark_group("controller");

    // Output evaluation at t_k along the closed loop: SetReal marks the outputs stale, GetReal
    // recomputes them. The fmi2DoStep that moves to t_k+1 is outside the timed part (each
    // evaluation is timed on its own, so its figure includes two clock reads).
    let mut cursor = Cursor::new(&fmu, "controller", end, 1);
    let mut u = [0.0; 3];
    group.bench_function("output_evaluation", |b| {
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            for _ in 0..iters {
                cursor.wrap(replay);
                let k = cursor.k;
                let inst = &mut cursor.instance;
                let started = Instant::now();
                inst.set_real(&inputs, &replay.x[k])
                    .unwrap_or_else(|e| panic!("{e}"));
                inst.get_real(&u_vr, &mut u)
                    .unwrap_or_else(|e| panic!("{e}"));
                elapsed += started.elapsed();
                inst.do_step(k as f64 * h, h)
                    .unwrap_or_else(|e| panic!("{e}"));
                cursor.k += 1;
            }
            black_box(&u);
            elapsed
        })
    });

    // The controller's whole communication step: evaluation, then fmi2DoStep (adaptation).
    let mut cursor = Cursor::new(&fmu, "controller", end, 1);
    group.bench_function("eval+do_step", |b| {
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            let mut left = iters;
            while left > 0 {
                cursor.wrap(replay);
                let chunk = left.min(cursor.left() as u64) as usize;
                let start = cursor.k;
                let inst = &mut cursor.instance;
                let started = Instant::now();
                for k in start..start + chunk {
                    inst.set_real(&inputs, &replay.x[k])
                        .unwrap_or_else(|e| panic!("{e}"));
                    inst.get_real(&u_vr, &mut u)
                        .unwrap_or_else(|e| panic!("{e}"));
                    inst.do_step(k as f64 * h, h)
                        .unwrap_or_else(|e| panic!("{e}"));
                }
                elapsed += started.elapsed();
                black_box(&u);
                cursor.k += chunk;
                left -= chunk as u64;
            }
            elapsed
        })
    });
    group.finish();
}

fn plant_benches(c: &mut Criterion, replay: &Replay) {
    let Some(path) = fmu("fmu_plant") else {
        return;
    };
    let fmu = Fmu::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let u_vr = fmu.reals(&per_joint("U")).unwrap_or_else(|e| panic!("{e}"));
    let end = replay.steps();
    let mut group = c.benchmark_group("plant");

    let mut cursor = Cursor::new(&fmu, "plant", end, 1);
    group.bench_function("set_real_U", |b| {
        b.iter(|| {
            cursor
                .instance
                .set_real(&u_vr, black_box(&replay.u[0]))
                .unwrap_or_else(|e| panic!("{e}"))
        })
    });

    // h = 1e-4: U replayed step by step, the states are the closed loop's. h = 1e-3: U of every
    // tenth step held over 1e-3 s (open loop between samples: the closed loop itself leaves the
    // constraints at h = 1e-3), restarted from the closed loop's state every 0.1 s so that the
    // states stay near case 1's.
    for (label, stride, segment) in [("do_step/h=1e-4", 1usize, 0), ("do_step/h=1e-3", 10, 1000)] {
        let h = replay.h * stride as f64;
        let mut cursor = Cursor::new(&fmu, "plant", end, stride);
        cursor.segment = segment;
        cursor.segment_end = if segment > 0 { segment } else { end };
        group.bench_function(label, |b| {
            b.iter_custom(|iters| {
                let mut elapsed = Duration::ZERO;
                let mut left = iters;
                while left > 0 {
                    cursor.wrap(replay);
                    let chunk = left.min(cursor.left() as u64) as usize;
                    let start = cursor.k;
                    let inst = &mut cursor.instance;
                    let started = Instant::now();
                    for j in 0..chunk {
                        let k = start + j * stride;
                        inst.set_real(&u_vr, &replay.u[k])
                            .unwrap_or_else(|e| panic!("{e}"));
                        inst.do_step(k as f64 * replay.h, h)
                            .unwrap_or_else(|e| panic!("{e}"));
                    }
                    elapsed += started.elapsed();
                    cursor.k += chunk * stride;
                    left -= chunk as u64;
                }
                elapsed
            })
        });
    }
    group.finish();
}

fn fmi3_fmu(id: &str) -> Option<Subject> {
    match fmi3_subject(id, None) {
        Ok(subject) => Some(subject),
        Err(message) => {
            eprintln!("fmu_calls: skipping the FMI 3.0 {id} benchmarks: {message}");
            None
        }
    }
}

/// An FMI 3.0 instance initialized at t = 0 and in Step Mode (with Event Mode: entered after
/// initialization, so that every timed step starts as the later ones do, in Step Mode).
fn initialized3<'s>(
    subject: &'s Subject,
    name: &str,
    event_mode: bool,
) -> fmi3_conformance::thin::Instance<'s> {
    let mut instance = fmi3_conformance::thin::Instance::instantiate(subject, name, event_mode)
        .unwrap_or_else(|e| panic!("{e}"));
    instance
        .enter_initialization(0.0, Some(REPLAY_SECONDS + 1.0))
        .and_then(|()| instance.exit_initialization())
        .unwrap_or_else(|e| panic!("{e}"));
    if event_mode {
        instance.enter_step_mode().unwrap_or_else(|e| panic!("{e}"));
    }
    instance
}

/// A replaying FMI 3.0 instance: `k` is the next step; at the end of the replay it starts over
/// with a fresh instance at t = 0 (outside the timed part).
struct Cursor3<'s> {
    subject: &'s Subject,
    name: &'static str,
    event_mode: bool,
    instance: fmi3_conformance::thin::Instance<'s>,
    k: usize,
    end: usize,
}

impl<'s> Cursor3<'s> {
    fn new(subject: &'s Subject, name: &'static str, event_mode: bool, end: usize) -> Self {
        Cursor3 {
            subject,
            name,
            event_mode,
            instance: initialized3(subject, name, event_mode),
            k: 0,
            end,
        }
    }

    /// Restarts when the replay is used up.
    fn wrap(&mut self) {
        if self.k >= self.end {
            self.instance = initialized3(self.subject, self.name, self.event_mode);
            self.k = 0;
        }
    }

    /// Steps left before the next restart.
    fn left(&self) -> usize {
        self.end - self.k
    }
}

/// The value references of the FMI 3.0 arrays `names`.
fn fmi3_vrs(subject: &Subject, names: &[&str]) -> Vec<u32> {
    names
        .iter()
        .map(|name| {
            subject
                .named(name)
                .unwrap_or_else(|| panic!("{} has no {name}", subject.model_identifier))
                .vr
        })
        .collect()
}

fn controller_fmi3_benches(c: &mut Criterion, replay: &Replay) {
    let Some(subject) = fmi3_fmu("fmu_controller") else {
        return;
    };
    let inputs = fmi3_vrs(&subject, &["q", "qd", "I"]);
    let u_vr = fmi3_vrs(&subject, &["U"]);
    let h = replay.h;
    let end = replay.steps();
    let mut group = c.benchmark_group("controller_fmi3");
    let mut u = [0.0; 3];

    // The output evaluation at t_k with Event Mode, timed on its own as the FMI 2.0 one (two
    // clock reads included); the fmi3DoStep to t_k+1 is outside the timed part.
    let mut cursor = Cursor3::new(&subject, "controller", true, end);
    group.bench_function("event_mode/output_evaluation", |b| {
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            for _ in 0..iters {
                cursor.wrap();
                let k = cursor.k;
                let inst = &mut cursor.instance;
                let started = Instant::now();
                inst.enter_event_mode()
                    .and_then(|()| inst.set_float64(&inputs, &replay.x[k]))
                    .and_then(|()| inst.get_float64(&u_vr, &mut u))
                    .and_then(|()| inst.update_discrete_states())
                    .and_then(|()| inst.enter_step_mode())
                    .unwrap_or_else(|e| panic!("{e}"));
                elapsed += started.elapsed();
                inst.do_step(k as f64 * h, h)
                    .unwrap_or_else(|e| panic!("{e}"));
                cursor.k += 1;
            }
            black_box(&u);
            elapsed
        })
    });

    // The controller's whole communication step with Event Mode: evaluation, then fmi3DoStep.
    let mut cursor = Cursor3::new(&subject, "controller", true, end);
    group.bench_function("event_mode/eval+do_step", |b| {
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            let mut left = iters;
            while left > 0 {
                cursor.wrap();
                let chunk = left.min(cursor.left() as u64) as usize;
                let start = cursor.k;
                let inst = &mut cursor.instance;
                let started = Instant::now();
                for k in start..start + chunk {
                    inst.enter_event_mode()
                        .and_then(|()| inst.set_float64(&inputs, &replay.x[k]))
                        .and_then(|()| inst.get_float64(&u_vr, &mut u))
                        .and_then(|()| inst.update_discrete_states())
                        .and_then(|()| inst.enter_step_mode())
                        .and_then(|()| inst.do_step(k as f64 * h, h))
                        .unwrap_or_else(|e| panic!("{e}"));
                }
                elapsed += started.elapsed();
                black_box(&u);
                cursor.k += chunk;
                left -= chunk as u64;
            }
            elapsed
        })
    });

    // Step Mode only (a Jacobi master): set the inputs, step, read the output of t_k+1.
    let mut cursor = Cursor3::new(&subject, "controller", false, end);
    group.bench_function("step_mode/set+do_step+get", |b| {
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            let mut left = iters;
            while left > 0 {
                cursor.wrap();
                let chunk = left.min(cursor.left() as u64) as usize;
                let start = cursor.k;
                let inst = &mut cursor.instance;
                let started = Instant::now();
                for k in start..start + chunk {
                    inst.set_float64(&inputs, &replay.x[k])
                        .and_then(|()| inst.do_step(k as f64 * h, h))
                        .and_then(|()| inst.get_float64(&u_vr, &mut u))
                        .unwrap_or_else(|e| panic!("{e}"));
                }
                elapsed += started.elapsed();
                black_box(&u);
                cursor.k += chunk;
                left -= chunk as u64;
            }
            elapsed
        })
    });
    group.finish();
}

fn plant_fmi3_benches(c: &mut Criterion, replay: &Replay) {
    let Some(subject) = fmi3_fmu("fmu_plant") else {
        return;
    };
    let u_vr = fmi3_vrs(&subject, &["U"]);
    let h = replay.h;
    let end = replay.steps();
    let mut group = c.benchmark_group("plant_fmi3");

    let mut cursor = Cursor3::new(&subject, "plant", false, end);
    group.bench_function("set_float64_U", |b| {
        b.iter(|| {
            cursor
                .instance
                .set_float64(&u_vr, black_box(&replay.u[0]))
                .unwrap_or_else(|e| panic!("{e}"))
        })
    });

    // U replayed step by step: the states are the closed loop's.
    let mut cursor = Cursor3::new(&subject, "plant", false, end);
    group.bench_function("do_step/h=1e-4", |b| {
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            let mut left = iters;
            while left > 0 {
                cursor.wrap();
                let chunk = left.min(cursor.left() as u64) as usize;
                let start = cursor.k;
                let inst = &mut cursor.instance;
                let started = Instant::now();
                for k in start..start + chunk {
                    inst.set_float64(&u_vr, &replay.u[k])
                        .and_then(|()| inst.do_step(k as f64 * h, h))
                        .unwrap_or_else(|e| panic!("{e}"));
                }
                elapsed += started.elapsed();
                cursor.k += chunk;
                left -= chunk as u64;
            }
            elapsed
        })
    });
    group.finish();
}

fn state_of(x: &[f64; 9]) -> PlantState {
    PlantState {
        q: Vector3::new(x[0], x[1], x[2]),
        qd: Vector3::new(x[3], x[4], x[5]),
        i: Vector3::new(x[6], x[7], x[8]),
    }
}

fn pure_benches(c: &mut Criterion, replay: &Replay) {
    let plant = PlantFmu::default();
    let controller = ControllerFmu::default();
    let end = replay.steps();
    let mut group = c.benchmark_group("pure");
    for (label, stride) in [
        ("plant_model::step/h=1e-4", 1usize),
        ("plant_model::step/h=1e-3", 10),
    ] {
        let h = replay.h * stride as f64;
        let mut k = 0;
        group.bench_function(label, |b| {
            b.iter(|| {
                if k + stride > end {
                    k = 0;
                }
                let inputs = PlantInputs {
                    u: Vector3::from(replay.u[k]),
                    f_ext: Vector3::zeros(),
                };
                let next = plant_model::step(
                    &plant.params,
                    k as f64 * replay.h,
                    h,
                    &state_of(&replay.x[k]),
                    &inputs,
                );
                k += stride;
                black_box(next)
            })
        });
    }
    // evaluate + advance_adaptation along the closed loop's measurements (the adaptive state
    // is the controller's own, as in the FMU).
    let params = controller.params;
    let mut adaptive = controller_model::AdaptiveState::initial(&params);
    let mut k = 0;
    group.bench_function("controller_model::evaluate+advance_adaptation", |b| {
        b.iter(|| {
            if k >= end {
                k = 0;
                adaptive = controller_model::AdaptiveState::initial(&params);
            }
            let t = k as f64 * replay.h;
            let x = &replay.x[k];
            let m = Measurement {
                q: Vector3::new(x[0], x[1], x[2]),
                qd: Vector3::new(x[3], x[4], x[5]),
                i: Vector3::new(x[6], x[7], x[8]),
            };
            let reference = reference_in_use(&params, t, &controller.external);
            let out =
                evaluate(&params, &adaptive, &m, &reference, t).unwrap_or_else(|v| panic!("{v}"));
            adaptive = advance_adaptation(&params, &adaptive, &out, replay.h);
            k += 1;
            black_box(out.u_sat)
        })
    });
    group.finish();

    // One step of the monolithic sampled loop, chained along case 1.
    let scenario = Scenario::builtin("case1").unwrap_or_else(|e| panic!("{e}"));
    let setup = ClosedLoopSetup::from_scenario(&scenario).unwrap_or_else(|e| panic!("{e}"));
    let mut group = c.benchmark_group("closed_loop");
    let mut plant_state = setup.plant.state;
    let mut adaptive = setup.controller.adaptive;
    let mut k = 0usize;
    let hold = HoldFactors::new(&setup.controller.params, setup.step_size);
    group.bench_function("sampled_step", |b| {
        b.iter(|| {
            if k >= end {
                k = 0;
                plant_state = setup.plant.state;
                adaptive = setup.controller.adaptive;
            }
            let out = sampled_step(
                &setup,
                &hold,
                k as f64 * setup.step_size,
                &mut plant_state,
                &mut adaptive,
            )
            .unwrap_or_else(|e| panic!("{e}"));
            k += 1;
            black_box(out.u_sat)
        })
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    let replay = replay();
    controller_benches(c, &replay);
    plant_benches(c, &replay);
    controller_fmi3_benches(c, &replay);
    plant_fmi3_benches(c, &replay);
    pure_benches(c, &replay);
}

criterion_group!(fmu_calls, benches);
criterion_main!(fmu_calls);
