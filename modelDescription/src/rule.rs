//! The rule a Real accepts: written once per variable in its table, checked at Set, at
//! ExitInitializationMode and on every FMU state read back, and declared as `min`/`max` in the
//! descriptions where it has a bound.

use crate::xml::format_real;

/// What values a Real accepts (non-finite values are always refused).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// Any finite value.
    Finite,
    /// `> 0`.
    Positive,
    /// `>= 0`.
    NonNegative,
    /// `abs(value) < bound`; `bound_text` says where the bound comes from (`"pi/2 - 1e-6"`) and
    /// `reason` why it exists.
    AbsBelow {
        bound: f64,
        bound_text: &'static str,
        reason: &'static str,
    },
    /// `min <= value <= max`.
    Within { min: f64, max: f64 },
}

impl Rule {
    /// Whether `value` satisfies the rule: the check of every fmi*SetFloat64/fmi2SetReal, kept
    /// small so that it inlines; [`Rule::violation`] words a failure.
    #[inline]
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Rule::Finite => true,
                Rule::Positive => value > 0.0,
                Rule::NonNegative => value >= 0.0,
                Rule::AbsBelow { bound, .. } => value.abs() < bound,
                Rule::Within { min, max } => (min..=max).contains(&value),
            }
    }

    /// `Ok` when `value` satisfies the rule, else what the rule requires, in words (see
    /// [`Rule::violation`]).
    #[inline]
    pub fn check(self, variable: &str, value: f64) -> Result<(), String> {
        if self.admits(value) {
            Ok(())
        } else {
            Err(self.violation(variable, value).unwrap_or_default())
        }
    }

    /// `None` when `value` satisfies the rule, else what the rule requires, in words, naming
    /// `variable` where the words need it (`"must be > 0"`, `"abs(q0[2]) must be < pi/2 - …"`).
    #[cold]
    pub fn violation(self, variable: &str, value: f64) -> Option<String> {
        if self.admits(value) {
            return None;
        }
        if !value.is_finite() {
            return Some(match self {
                Rule::Finite => "must be finite".to_owned(),
                Rule::Positive => "must be finite and > 0".to_owned(),
                Rule::NonNegative => "must be finite and >= 0".to_owned(),
                Rule::Within { min, max } => format!(
                    "must be finite and in [{}, {}]",
                    format_real_short(min),
                    format_real_short(max)
                ),
                Rule::AbsBelow { .. } => format!(
                    "must be finite, and {}",
                    self.violation(variable, f64::MAX).unwrap_or_default()
                ),
            });
        }
        match self {
            Rule::Finite => None,
            Rule::Positive => Some("must be > 0".to_owned()),
            Rule::NonNegative => Some("must be >= 0".to_owned()),
            Rule::AbsBelow {
                bound,
                bound_text,
                reason,
            } => {
                let value_text = if bound_text.parse::<f64>() == Ok(bound) {
                    String::new()
                } else {
                    format!(" = {}", format_real(bound))
                };
                let reason_text = if reason.is_empty() {
                    String::new()
                } else {
                    format!(" ({reason})")
                };
                Some(format!(
                    "abs({variable}) must be < {bound_text}{value_text}{reason_text}"
                ))
            }
            Rule::Within { min, max } => Some(format!(
                "must be in [{}, {}]",
                format_real_short(min),
                format_real_short(max)
            )),
        }
    }

    /// The `min` and `max` a description declares. `min` is inclusive in FMI, so `> 0` declares
    /// `min="0"` and the FMU refuses 0 itself.
    pub fn bounds(self) -> (Option<f64>, Option<f64>) {
        match self {
            Rule::Finite => (None, None),
            Rule::Positive | Rule::NonNegative => (Some(0.0), None),
            Rule::AbsBelow { bound, .. } => (Some(-bound), Some(bound)),
            Rule::Within { min, max } => (Some(min), Some(max)),
        }
    }

    /// The rule as a table cell of the documentation page.
    pub fn text(self) -> String {
        match self {
            Rule::Finite => "finite".to_owned(),
            Rule::Positive => "> 0".to_owned(),
            Rule::NonNegative => "≥ 0".to_owned(),
            Rule::AbsBelow { bound_text, .. } => format!("|value| < {bound_text}"),
            Rule::Within { min, max } => {
                format!("{} … {}", format_real_short(min), format_real_short(max))
            }
        }
    }
}

/// A bound as a rule is read: `1e-14` and `1e-2` in exponent form, `0.5` and `30.0` plain.
fn format_real_short(value: f64) -> String {
    if value != 0.0 && (value.abs() <= 1e-2 || value.abs() >= 1e6) {
        format!("{value:e}")
    } else {
        format_real(value)
    }
}
