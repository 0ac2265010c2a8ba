//! `fmi3Status`, ordered so that combining statuses is a `max`.

use fmi_sys::fmi3 as sys;

/// The statuses this runtime returns, ordered OK < Warning < Discard < Error < Fatal.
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
    pub const fn to_c(self) -> sys::fmi3Status {
        match self {
            Status::Ok => sys::fmi3Status_fmi3OK,
            Status::Warning => sys::fmi3Status_fmi3Warning,
            Status::Discard => sys::fmi3Status_fmi3Discard,
            Status::Error => sys::fmi3Status_fmi3Error,
            Status::Fatal => sys::fmi3Status_fmi3Fatal,
        }
    }

    /// The status a C value stands for (`None` outside the enum).
    pub const fn from_c(value: sys::fmi3Status) -> Option<Status> {
        match value {
            sys::fmi3Status_fmi3OK => Some(Status::Ok),
            sys::fmi3Status_fmi3Warning => Some(Status::Warning),
            sys::fmi3Status_fmi3Discard => Some(Status::Discard),
            sys::fmi3Status_fmi3Error => Some(Status::Error),
            sys::fmi3Status_fmi3Fatal => Some(Status::Fatal),
            _ => None,
        }
    }

    /// The C name, for messages.
    pub const fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi3OK",
            Status::Warning => "fmi3Warning",
            Status::Discard => "fmi3Discard",
            Status::Error => "fmi3Error",
            Status::Fatal => "fmi3Fatal",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_and_c_values_are_the_header_ones() {
        let all = [
            Status::Ok,
            Status::Warning,
            Status::Discard,
            Status::Error,
            Status::Fatal,
        ];
        for (value, status) in all.into_iter().enumerate() {
            assert_eq!(status.to_c(), value as sys::fmi3Status);
            assert_eq!(Status::from_c(value as sys::fmi3Status), Some(status));
        }
        assert!(all.windows(2).all(|pair| pair[0] < pair[1]));
        assert_eq!(Status::from_c(5), None);
    }
}
