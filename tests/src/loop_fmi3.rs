//! The closed loop of docs/fmi3.md ("The closed loop") through the shipped FMI 3.0 binaries,
//! driven with the importer of `fmi3_conformance`:
//!
//! - with Event Mode (the controller instantiated with eventModeUsed): at each communication
//!   point read the plant's q, qd, I; fmi3EnterEventMode on the controller (at t0 it is there
//!   already); set its inputs; read U; fmi3UpdateDiscreteStates; fmi3EnterStepMode; set the
//!   plant's U; step both (the FMI 2.0 Gauss–Seidel loop);
//! - without (Step Mode only): step both, then exchange, so that the controller's U over
//!   [t_k, t_k+1] comes from the measurements of t_k-1 (the FMI 2.0 Jacobi loop). Its first U,
//!   before any step, is read in Initialization Mode with the plant's initial measurements set.

use fmi3::state::State;
use fmi3::Status;
use fmi3_conformance::{expect, Session, Subject};

/// The value references a loop exchanges.
fn vr(subject: &Subject, name: &str) -> Result<u32, String> {
    subject
        .named(name)
        .map(|v| v.vr)
        .ok_or_else(|| format!("{} has no {name}", subject.model_identifier))
}

/// One closed loop of plant and controller instances.
pub struct Fmi3Loop<'s> {
    pub plant: Session<'s>,
    pub controller: Session<'s>,
    pub event_mode: bool,
    measured: (Vec<u32>, Vec<u32>),
    voltages: (u32, u32),
    /// The controller is in Event Mode (only at t0, after initialization).
    controller_in_event_mode: bool,
    /// The measurements read last and the U to hold over the next step (Jacobi).
    y: Vec<f64>,
    u: Vec<f64>,
    /// Every value exchanged, as bits: y (9) then U (3) per step.
    pub trace: Vec<u64>,
}

impl<'s> Fmi3Loop<'s> {
    /// Both units initialized, the plant starting from q0[1] = `q0_1` (its start value when
    /// `None`).
    pub fn new(
        plant: &'s Subject,
        controller: &'s Subject,
        q0_1: Option<f64>,
        event_mode: bool,
    ) -> Result<Self, String> {
        let mut p = Session::in_state(plant, State::InitializationMode)?;
        if let Some(q0_1) = q0_1 {
            let q0 = plant.named("q0").ok_or("the plant has no q0")?;
            let mut values = q0.start.clone();
            values[0] = q0_1;
            expect(p.set_float64(&[q0.vr], &values), Status::Ok, "plant q0")?;
        }
        let names = ["q", "qd", "I"];
        let measured = (
            names
                .iter()
                .map(|n| vr(plant, n))
                .collect::<Result<Vec<_>, _>>()?,
            names
                .iter()
                .map(|n| vr(controller, n))
                .collect::<Result<Vec<_>, _>>()?,
        );
        let voltages = (vr(controller, "U")?, vr(plant, "U")?);
        let mut c = Session::named(controller, "controller", false, event_mode)?;
        expect(
            c.enter_initialization(0.0, None),
            Status::Ok,
            "controller fmi3EnterInitializationMode",
        )?;
        let mut u = vec![0.0; 3];
        if !event_mode {
            // The first U of a Jacobi master: the controller's output at t0 for the plant's
            // initial measurements, read in Initialization Mode.
            let y = p
                .get_float64(&measured.0)
                .map_err(|s| p.failed("plant fmi3GetFloat64 in Initialization Mode", s))?;
            expect(
                c.set_float64(&measured.1, &y),
                Status::Ok,
                "controller fmi3SetFloat64 in Initialization Mode",
            )?;
            u = c
                .get_float64(&[voltages.0])
                .map_err(|s| c.failed("controller fmi3GetFloat64(U) in Initialization Mode", s))?;
        }
        for (session, what) in [(&mut p, "plant"), (&mut c, "controller")] {
            let got = session.exit_initialization();
            expect(
                got,
                Status::Ok,
                &format!("{what} fmi3ExitInitializationMode"),
            )
            .map_err(|e| format!("{e}; log:\n{}", session.log.dump()))?;
        }
        let mut y = Vec::new();
        if !event_mode {
            // The initial exchange of a Jacobi master: read, then set.
            y = p
                .get_float64(&measured.0)
                .map_err(|s| p.failed("plant fmi3GetFloat64", s))?;
            let got = c.set_float64(&measured.1, &y);
            Self::ok(&c, got, "controller fmi3SetFloat64")?;
            let got = p.set_float64(&[voltages.1], &u);
            Self::ok(&p, got, "plant fmi3SetFloat64(U)")?;
        }
        Ok(Fmi3Loop {
            plant: p,
            controller: c,
            event_mode,
            measured,
            voltages,
            controller_in_event_mode: event_mode,
            y,
            u,
            trace: Vec::new(),
        })
    }

    fn ok(session: &Session<'_>, got: Status, what: &str) -> Result<(), String> {
        expect(got, Status::Ok, what).map_err(|e| format!("{e}; log:\n{}", session.log.dump()))
    }

    /// One communication step; the values exchanged go to the trace.
    pub fn step(&mut self) -> Result<(), String> {
        if self.event_mode {
            let y = self
                .plant
                .get_float64(&self.measured.0)
                .map_err(|s| self.plant.failed("plant fmi3GetFloat64", s))?;
            if !self.controller_in_event_mode {
                let got = self.controller.enter_event_mode();
                Self::ok(&self.controller, got, "controller fmi3EnterEventMode")?;
            }
            let got = self.controller.set_float64(&self.measured.1, &y);
            Self::ok(&self.controller, got, "controller fmi3SetFloat64")?;
            let u = self
                .controller
                .get_float64(&[self.voltages.0])
                .map_err(|s| self.controller.failed("controller fmi3GetFloat64(U)", s))?;
            let (got, _, _) = self.controller.update_discrete_states();
            Self::ok(&self.controller, got, "controller fmi3UpdateDiscreteStates")?;
            let got = self.controller.enter_step_mode();
            Self::ok(&self.controller, got, "controller fmi3EnterStepMode")?;
            self.controller_in_event_mode = false;
            let got = self.plant.set_float64(&[self.voltages.1], &u);
            Self::ok(&self.plant, got, "plant fmi3SetFloat64(U)")?;
            let got = self.plant.step();
            Self::ok(&self.plant, got, "plant fmi3DoStep")?;
            let got = self.controller.step();
            Self::ok(&self.controller, got, "controller fmi3DoStep")?;
            self.trace.extend(y.iter().chain(&u).map(|v| v.to_bits()));
        } else {
            // Jacobi: the inputs of this step were set after the previous one (or at t0).
            self.trace
                .extend(self.y.iter().chain(&self.u).map(|v| v.to_bits()));
            let got = self.controller.step();
            Self::ok(&self.controller, got, "controller fmi3DoStep")?;
            let got = self.plant.step();
            Self::ok(&self.plant, got, "plant fmi3DoStep")?;
            // Read both, then set both: U computed from the old measurements.
            self.u = self
                .controller
                .get_float64(&[self.voltages.0])
                .map_err(|s| self.controller.failed("controller fmi3GetFloat64(U)", s))?;
            self.y = self
                .plant
                .get_float64(&self.measured.0)
                .map_err(|s| self.plant.failed("plant fmi3GetFloat64", s))?;
            let got = self.plant.set_float64(&[self.voltages.1], &self.u);
            Self::ok(&self.plant, got, "plant fmi3SetFloat64(U)")?;
            let got = self.controller.set_float64(&self.measured.1, &self.y);
            Self::ok(&self.controller, got, "controller fmi3SetFloat64")?;
        }
        Ok(())
    }
}
