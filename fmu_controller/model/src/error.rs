//! Why a controller evaluation cannot proceed: a joint outside its time-varying bounds, bounds
//! that do not enclose the reference, or an intermediate value that is not finite.

use std::fmt;

/// Why [`crate::evaluate`] stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViolationKind {
    /// |ξ_i| ≥ 1: q_i is on or outside the bounds k̲_o,i < q_i < k̄_o,i (Lemma 4). The barrier
    /// (5) and the controller (10), (16) are undefined there.
    OutsideBounds,
    /// k_m,i = k̄_o,i − x_d,i or k_n,i = x_d,i − k̲_o,i is not positive: the reference does not lie
    /// strictly inside its own bounds (possible only with an external reference).
    DegenerateBounds,
    /// An intermediate value overflowed (or was NaN) although the joint is inside its bounds:
    /// the inputs or parameters are too large for f64 arithmetic. `quantity` names it.
    NonFinite {
        /// The quantity that was not finite, e.g. `"tau_d"`, `"u"`, `"alpha"`.
        quantity: &'static str,
    },
}

/// When the violation happened: the FMU decides (from the time) which message to report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViolationPhase {
    /// At the start time: the initial position is infeasible.
    Initial,
    /// After the start: the closed loop drove a joint out.
    DuringRun,
}

/// The controller cannot produce outputs at this point. Carries the data for a message a user
/// can act on; see [`ConstraintViolation::initial_infeasibility_message`] and
/// [`ConstraintViolation::run_time_message`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstraintViolation {
    /// The joint, 1-based.
    pub joint: usize,
    /// Time of the evaluation (s).
    pub t: f64,
    /// q_i, the measured position of that joint.
    pub q: f64,
    /// k̲_o,i, the lower bound in use.
    pub lower: f64,
    /// k̄_o,i, the upper bound in use.
    pub upper: f64,
    /// ξ_i, eq. (6) (|ξ_i| ≥ 1 for [`ViolationKind::OutsideBounds`]; may be non-finite for the
    /// other kinds).
    pub xi: f64,
    /// What went wrong.
    pub kind: ViolationKind,
}

/// Unit of joint `joint` (1-based): joint 3 is prismatic.
fn position_unit(joint: usize) -> &'static str {
    if joint == 3 {
        "m"
    } else {
        "rad"
    }
}

impl ConstraintViolation {
    /// The facts: which joint, when, q, the bounds, ξ and how far outside.
    pub fn facts(&self) -> String {
        let j = self.joint;
        let unit = position_unit(j);
        match self.kind {
            ViolationKind::OutsideBounds => {
                let (side, by) = if self.q >= self.upper {
                    ("above the upper", self.q - self.upper)
                } else if self.q <= self.lower {
                    ("below the lower", self.lower - self.q)
                } else {
                    // Only on round-off: |ξ| = 1 to the last bit while q prints inside.
                    ("on the", 0.0)
                };
                format!(
                    "joint {j} is outside its constraint at t = {t} s: q[{j}] = {q} {unit}, \
                     allowed k_lower < q < k_upper with k_lower = {lo} {unit}, k_upper = {up} \
                     {unit} ({by:.3e} {unit} {side} bound; barrier coordinate xi[{j}] = {xi}, \
                     |xi| must stay < 1)",
                    t = self.t,
                    q = self.q,
                    lo = self.lower,
                    up = self.upper,
                    xi = self.xi,
                )
            }
            ViolationKind::DegenerateBounds => format!(
                "joint {j}: at t = {t} s the bounds k_lower = {lo} {unit}, k_upper = {up} {unit} \
                 do not enclose the reference strictly (the barrier needs k_lower < x_d < \
                 k_upper); q[{j}] = {q} {unit}",
                t = self.t,
                q = self.q,
                lo = self.lower,
                up = self.upper,
            ),
            ViolationKind::NonFinite { quantity } => format!(
                "joint {j}: at t = {t} s the controller's {quantity}[{j}] is not finite \
                 (q[{j}] = {q} {unit}, bounds ({lo}, {up}) {unit}, xi[{j}] = {xi}): inputs or \
                 parameters too large for floating-point arithmetic",
                t = self.t,
                q = self.q,
                lo = self.lower,
                up = self.upper,
                xi = self.xi,
            ),
        }
    }

    /// What to change for this kind, at the start time.
    fn initial_advice(&self) -> String {
        let j = self.joint;
        match self.kind {
            ViolationKind::OutsideBounds => {
                let knob = if self.q >= self.upper {
                    format!("a_u[{j}] (k_upper = a_u e^(-t) + x_d + a_o)")
                } else {
                    format!("a_l[{j}] (k_lower = -a_l e^(-t) + x_d - a_o)")
                };
                format!(
                    "The initial position must lie strictly inside the bounds of eq. (33): \
                     enlarge {knob}, or a_o[{j}], or move the plant's initial position q0[{j}] \
                     (with external_reference, widen ref_k_upper/ref_k_lower)."
                )
            }
            ViolationKind::DegenerateBounds => self.degenerate_advice(),
            ViolationKind::NonFinite { .. } => self.non_finite_advice(),
        }
    }

    fn degenerate_advice(&self) -> String {
        "Check the ref_k_upper/ref_k_lower inputs (external_reference) or a_o (> 0).".to_owned()
    }

    fn non_finite_advice(&self) -> String {
        "Check the inputs and the gains (k*, KN, Gamma*, 1/eta*) for extreme magnitudes.".to_owned()
    }

    /// The message for an infeasible initial position: the facts, then what to change (a_u/a_l
    /// of eq. (33), a_o, or q0).
    pub fn initial_infeasibility_message(&self) -> String {
        format!("{}. {}", self.facts(), self.initial_advice())
    }

    /// The message for a joint that left its bounds during the run: the facts, then that the
    /// communication step is probably too large (docs/model.md §4).
    pub fn run_time_message(&self) -> String {
        let advice = match self.kind {
            ViolationKind::OutsideBounds => "The communication step size is probably too large: \
                 the voltage held over each step destabilises the fast electro-mechanical mode of \
                 the motors and arm (for the paper's arm h <= 2e-4 s works, h = 1e-4 s is the \
                 default, h = 1e-3 s fails; see docs/model.md §4 in the \
                 fmu-barrier-control repository). Use a smaller step."
                .to_owned(),
            ViolationKind::DegenerateBounds => self.degenerate_advice(),
            ViolationKind::NonFinite { .. } => self.non_finite_advice(),
        };
        format!("{}. {}", self.facts(), advice)
    }

    /// [`Self::initial_infeasibility_message`] or [`Self::run_time_message`].
    pub fn message(&self, phase: ViolationPhase) -> String {
        match phase {
            ViolationPhase::Initial => self.initial_infeasibility_message(),
            ViolationPhase::DuringRun => self.run_time_message(),
        }
    }
}

impl fmt::Display for ConstraintViolation {
    /// The facts and both remedies; the FMU uses [`ConstraintViolation::message`] to pick one.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            ViolationKind::OutsideBounds => write!(
                f,
                "{}. At the start time: change a_u/a_l/a_o of eq. (33) or q0. During the run: \
                 the communication step is probably too large (for the paper's arm h <= 2e-4 s \
                 works; docs/model.md §4 in the fmu-barrier-control repository).",
                self.facts()
            ),
            ViolationKind::DegenerateBounds => {
                write!(f, "{}. {}", self.facts(), self.degenerate_advice())
            }
            ViolationKind::NonFinite { .. } => {
                write!(f, "{}. {}", self.facts(), self.non_finite_advice())
            }
        }
    }
}

impl std::error::Error for ConstraintViolation {}
