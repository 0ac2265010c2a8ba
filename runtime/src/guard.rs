//! The panic boundary: `catch_unwind` around every entry point, and a panic hook that keeps
//! panics inside FMU calls off stderr (they are reported through the FMI logger instead).
//!
//! A cdylib links its own copy of `std`, so the hook installed here is the FMU library's own:
//! it sees only panics of code in this library. Panics outside an FMU call (none in an FMU
//! binary; a test harness's, when the runtime is linked into a test) go to the previous hook.

use std::any::Any;
use std::cell::{Cell, RefCell};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    /// How many guarded FMU calls are running on this thread.
    static DEPTH: Cell<usize> = const { Cell::new(0) };
    /// Where the last panic inside a guarded call happened.
    static LOCATION: RefCell<Option<String>> = const { RefCell::new(None) };
}

static INSTALL: Once = Once::new();

/// Installs the hook once per library (at the first fmi2Instantiate).
pub fn install_hook() {
    INSTALL.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let inside = DEPTH.try_with(Cell::get).unwrap_or(0) > 0;
            if inside {
                let location = info
                    .location()
                    .map(|l| format!("{}:{}:{}", l.file(), l.line(), l.column()));
                let _ = LOCATION.try_with(|slot| *slot.borrow_mut() = location);
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `body` as a guarded FMU call: a panic is caught and returned as its message (with
/// where it happened, when the hook saw it).
pub fn guarded<R>(body: impl FnOnce() -> R) -> Result<R, String> {
    let _ = DEPTH.try_with(|depth| depth.set(depth.get() + 1));
    let result = catch_unwind(AssertUnwindSafe(body));
    let _ = DEPTH.try_with(|depth| depth.set(depth.get().saturating_sub(1)));
    result.map_err(|payload| {
        let message = payload_message(&*payload);
        // Dropping a payload can itself panic; leak it rather than unwind from here.
        std::mem::forget(payload);
        match LOCATION
            .try_with(|slot| slot.borrow_mut().take())
            .ok()
            .flatten()
        {
            Some(location) => format!("{message} (at {location})"),
            None => message,
        }
    })
}

fn payload_message(payload: &(dyn Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        (*text).to_owned()
    } else if let Some(text) = payload.downcast_ref::<String>() {
        text.clone()
    } else {
        "(no message)".to_owned()
    }
}
