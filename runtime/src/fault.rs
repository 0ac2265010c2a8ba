//! Why a call fails, in the two kinds both runtimes distinguish (docs/interface.md, "Runtime
//! rules"): a refused call changes nothing; a failed computation leaves the committed values as
//! they were and moves the instance to the standard's state after an error (FMI 2.0 Error,
//! FMI 3.0 Terminated).

/// Why a call returns an error status.
#[derive(Debug, PartialEq)]
pub enum Fault {
    /// Bad input or a call out of place: nothing changed, the instance stays usable.
    Refused(String),
    /// The model could not compute.
    Failed(String),
}

/// A refused call with `message`.
pub fn refused<T>(message: impl Into<String>) -> Result<T, Fault> {
    Err(Fault::Refused(message.into()))
}
