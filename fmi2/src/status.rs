//! `fmi2Status`, ordered so that combining statuses is a `max`.

use fmi_sys::fmi2 as sys;

/// The statuses this runtime returns, ordered OK < Warning < Discard < Error < Fatal
/// (`fmi2Pending` is never returned: no step runs asynchronously).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Status {
    /// The C value.
    pub const fn to_c(self) -> sys::fmi2Status {
        match self {
            Status::Ok => sys::fmi2Status_fmi2OK,
            Status::Warning => sys::fmi2Status_fmi2Warning,
            Status::Discard => sys::fmi2Status_fmi2Discard,
            Status::Error => sys::fmi2Status_fmi2Error,
            Status::Fatal => sys::fmi2Status_fmi2Fatal,
        }
    }

    /// The status a C value stands for (`None` for `fmi2Pending` and values outside the enum).
    pub const fn from_c(value: sys::fmi2Status) -> Option<Status> {
        match value {
            sys::fmi2Status_fmi2OK => Some(Status::Ok),
            sys::fmi2Status_fmi2Warning => Some(Status::Warning),
            sys::fmi2Status_fmi2Discard => Some(Status::Discard),
            sys::fmi2Status_fmi2Error => Some(Status::Error),
            sys::fmi2Status_fmi2Fatal => Some(Status::Fatal),
            _ => None,
        }
    }

    /// The C name, for messages.
    pub const fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statuses_are_ordered_and_round_trip_through_c() {
        let all = [
            Status::Ok,
            Status::Warning,
            Status::Discard,
            Status::Error,
            Status::Fatal,
        ];
        for pair in all.windows(2) {
            assert!(pair[0] < pair[1]);
        }
        for status in all {
            assert_eq!(Status::from_c(status.to_c()), Some(status));
        }
        assert_eq!(Status::from_c(sys::fmi2Status_fmi2Pending), None);
        assert_eq!(Status::Warning.max(Status::Error), Status::Error);
    }
}
