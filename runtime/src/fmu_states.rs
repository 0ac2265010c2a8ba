//! The FMU states an instance has handed out: boxed copies of its [`Core`], identified by their
//! address only (a master's pointer is compared, never dereferenced, unless it is one of ours),
//! and their serialized form.

use std::ffi::c_void;

use model_description::FmuModel;

use crate::engine::{Core, Mode};
use crate::fault::{refused, Fault};
use crate::fmu_state::{self, Standard};

/// Every FMU state an instance handed out and has not freed.
pub struct FmuStates<M, S> {
    states: Vec<Box<Core<M, S>>>,
}

impl<M, S> Default for FmuStates<M, S> {
    fn default() -> Self {
        FmuStates { states: Vec::new() }
    }
}

impl<M: FmuModel, S: Mode> FmuStates<M, S> {
    /// Position of a handed-out FMU state, found by address only.
    fn find(&self, handle: *mut c_void) -> Option<usize> {
        self.states
            .iter()
            .position(|state| std::ptr::eq(&**state as *const Core<M, S> as *const c_void, handle))
    }

    fn owned(&self, handle: *mut c_void) -> Result<usize, Fault> {
        if handle.is_null() {
            return refused("the FMU state is NULL");
        }
        match self.find(handle) {
            Some(position) => Ok(position),
            None => refused(format!(
                "{handle:p} is not an FMU state of this instance (never handed out by it, or freed)"
            )),
        }
    }

    /// Stores `core`: overwrites `existing` when it is one of ours, else a new FMU state. A
    /// non-NULL `existing` that is not ours is refused.
    pub fn store(&mut self, existing: *mut c_void, core: Core<M, S>) -> Result<*mut c_void, Fault> {
        if existing.is_null() {
            let mut boxed = Box::new(core);
            let handle = &mut *boxed as *mut Core<M, S> as *mut c_void;
            self.states.push(boxed);
            return Ok(handle);
        }
        let position = self.owned(existing)?;
        *self.states[position] = core;
        Ok(existing)
    }

    /// A copy of the FMU state `handle`.
    pub fn get(&self, handle: *mut c_void) -> Result<Core<M, S>, Fault> {
        let position = self.owned(handle)?;
        Ok((*self.states[position]).clone())
    }

    /// Frees the FMU state `handle` (NULL is ignored, as both standards say).
    pub fn free(&mut self, handle: *mut c_void) -> Result<(), Fault> {
        if handle.is_null() {
            return Ok(());
        }
        let position = self.owned(handle)?;
        drop(self.states.swap_remove(position));
        Ok(())
    }

    /// The serialized form of the FMU state `handle`: the blob of `standard` with `identity`.
    pub fn serialize(
        &self,
        handle: *mut c_void,
        standard: Standard,
        identity: &str,
    ) -> Result<Vec<u8>, Fault> {
        let position = self.owned(handle)?;
        let core = &*self.states[position];
        let payload = match serde_json::to_vec(core) {
            Ok(payload) => payload,
            Err(error) => return refused(format!("the FMU state cannot be serialized: {error}")),
        };
        // JSON writes a non-finite number as `null`, which does not read back: reading the
        // payload back is what proves it holds only finite values.
        match serde_json::from_slice::<Core<M, S>>(&payload) {
            Ok(back) => back.validate()?,
            Err(error) => {
                return refused(format!(
                    "the FMU state holds a value JSON cannot carry (a NaN or an infinity?): {error}"
                ))
            }
        }
        Ok(fmu_state::encode(
            standard,
            fmu_state::FORMAT_VERSION,
            identity,
            &payload,
        ))
    }

    /// A blob of this FMU becomes an FMU state (`existing` overwritten when it is one of ours).
    /// Anything else is refused, and nothing changes: besides the checks of every FMU state,
    /// `fits_instance` refuses what the instance deserializing it could never be in.
    pub fn deserialize(
        &mut self,
        blob: &[u8],
        existing: *mut c_void,
        standard: Standard,
        identity: &str,
        fits_instance: impl FnOnce(&Core<M, S>) -> Result<(), Fault>,
    ) -> Result<*mut c_void, Fault> {
        if !existing.is_null() {
            self.owned(existing)?;
        }
        let payload = fmu_state::decode(blob, standard, identity).map_err(Fault::Refused)?;
        let core: Core<M, S> = match serde_json::from_slice(payload) {
            Ok(core) => core,
            Err(error) => {
                return refused(format!("the serialized FMU state does not decode: {error}"))
            }
        };
        core.validate()?;
        fits_instance(&core)?;
        self.store(existing, core)
    }
}
