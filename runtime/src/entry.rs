//! The way into an instance from C, the same for both standards: a handle is looked up in the
//! registry of live instances (never read before), its model checked by the instance's tag,
//! then the call runs inside the panic boundary. A caught panic poisons the instance: the
//! standard's Fatal, and only FreeInstance afterwards.

use crate::fault::Fault;
use crate::guard::guarded;
use crate::registry;

/// What a runtime's instance type gives the entry points.
pub trait Entry: Sized {
    /// The runtime's function enum (for messages and the state check).
    type Function: Copy;
    /// The runtime's status.
    type Status: Copy;
    /// What a call with a handle that is not a live instance of this model returns (nothing is
    /// logged: there is no instance to log through).
    const NO_INSTANCE: Self::Status;
    /// What a caught panic returns.
    const FATAL: Self::Status;

    /// The tag of a live instance of this model.
    fn expected_tag() -> usize;

    /// The tag of the live instance at `this`, of whatever model.
    ///
    /// # Safety
    /// `this` points to a live instance of some model of the runtime (its first field is
    /// read).
    unsafe fn tag_at(this: *const Self) -> usize;

    /// The state check of the calling-sequence table, then `body`, then the logging.
    fn enter(
        &mut self,
        function: Self::Function,
        body: impl FnOnce(&mut Self) -> Result<Self::Status, Fault>,
    ) -> Self::Status;

    /// Marks the instance Fatal after a panic in `function`.
    fn poison(&mut self, function: Self::Function, panic_message: &str);
}

/// The instance behind a handle, if it is a live instance of this library and model.
pub fn instance_ptr<I: Entry>(handle: usize) -> Option<*mut I> {
    let instance = registry::lookup(handle)? as *mut I;
    // SAFETY: the registry holds only addresses of live instances (boxed at instantiation,
    // unregistered before they are freed); their first field is the tag, whatever the model.
    let tag = unsafe { I::tag_at(instance) };
    (tag == I::expected_tag()).then_some(instance)
}

/// Runs `body` on the instance behind `handle`: registry and model check, `catch_unwind`,
/// state check.
///
/// # Safety
/// The instance behind a live handle is not used by another thread during the call (both
/// standards forbid calling one instance's functions concurrently).
pub unsafe fn call<I: Entry>(
    handle: usize,
    function: I::Function,
    body: impl FnOnce(&mut I) -> Result<I::Status, Fault>,
) -> I::Status {
    let Some(instance) = instance_ptr::<I>(handle) else {
        return I::NO_INSTANCE;
    };
    let result = guarded(|| {
        // SAFETY: `instance` is live (registry) and this call has exclusive use of it (the
        // caller's contract).
        let instance = unsafe { &mut *instance };
        instance.enter(function, body)
    });
    match result {
        Ok(status) => status,
        Err(message) => {
            // Logging must not unwind either; if it does, the instance stays Fatal unlogged.
            let _ = guarded(|| {
                // SAFETY: as above; the borrow of the panicked closure has ended.
                let instance = unsafe { &mut *instance };
                instance.poison(function, &message);
            });
            I::FATAL
        }
    }
}

/// Registers a new instance and returns the handle for the master; `None` (the instance
/// dropped) when the registry is full.
pub fn register<I>(instance: I) -> Option<usize> {
    let address = Box::into_raw(Box::new(instance));
    match registry::register(address as usize) {
        Some(handle) => Some(handle),
        None => {
            // SAFETY: `address` came from `Box::into_raw` just above and was not handed out.
            drop(unsafe { Box::from_raw(address) });
            None
        }
    }
}

/// Frees the instance behind `handle` when `may_free` allows it (the state check and the
/// last log line, inside the panic boundary); a handle that is not a live instance of this
/// model is ignored, and a second free of the same handle finds nothing.
///
/// # Safety
/// As [`call`]; the master does not use the handle afterwards.
pub unsafe fn free<I: Entry>(handle: usize, may_free: impl FnOnce(&I) -> bool) {
    let Some(instance) = instance_ptr::<I>(handle) else {
        return;
    };
    let _ = guarded(|| {
        // SAFETY: live and exclusive, as in `call`.
        if !may_free(unsafe { &*instance }) {
            return;
        }
        // Unregistered before it is freed, and only once.
        if registry::unregister(handle).is_some() {
            // SAFETY: the address came from `Box::into_raw` in `register`, and the registry
            // hands it out to one unregister only.
            drop(unsafe { Box::from_raw(instance) });
        }
    });
}
