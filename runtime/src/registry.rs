//! The instances alive in this library, so that a handle can be checked before anything behind
//! it is read: a freed, foreign or made-up handle is recognized without touching the memory it
//! points to (a master that frees an instance twice, as some do after a failed run, must not
//! make the library read freed memory).
//!
//! The handle a master receives is the address of a slot of a fixed table in this library, not
//! the address of the instance: a slot holds the instance's address while it lives and 0 once
//! it is freed. Checking a handle is a range check and one atomic load, with no lock, so it
//! costs nothing measurable per call. Slots are taken round-robin, so a freed slot is reused
//! only after [`CAPACITY`] more instantiations: a stale handle used that much later would name
//! the newer instance, which is the only case not caught.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Instances of one FMU library alive at once.
pub const CAPACITY: usize = 16_384;

/// One slot: the address of a live instance, or 0.
struct Slot(AtomicUsize);

#[allow(clippy::declare_interior_mutable_const)] // the initializer of each slot of the array
const FREE: Slot = Slot(AtomicUsize::new(0));

static SLOTS: [Slot; CAPACITY] = [FREE; CAPACITY];
static NEXT: AtomicUsize = AtomicUsize::new(0);

/// The slot a handle names, if it names one.
fn slot_of(handle: usize) -> Option<&'static Slot> {
    let base = SLOTS.as_ptr() as usize;
    let size = size_of::<Slot>();
    let offset = handle.checked_sub(base)?;
    if offset % size != 0 {
        return None;
    }
    SLOTS.get(offset / size)
}

/// Registers a live instance at address `instance` (non-zero) and returns the handle for the
/// master, or `None` when [`CAPACITY`] instances are alive already.
pub fn register(instance: usize) -> Option<usize> {
    if instance == 0 {
        return None;
    }
    for _ in 0..CAPACITY {
        let index = NEXT.fetch_add(1, Ordering::Relaxed) % CAPACITY;
        let slot = &SLOTS[index];
        if slot
            .0
            .compare_exchange(0, instance, Ordering::AcqRel, Ordering::Relaxed)
            .is_ok()
        {
            return Some(slot as *const Slot as usize);
        }
    }
    None
}

/// The address of the live instance behind `handle`, if there is one.
pub fn lookup(handle: usize) -> Option<usize> {
    let instance = slot_of(handle)?.0.load(Ordering::Acquire);
    (instance != 0).then_some(instance)
}

/// Unregisters the instance behind `handle` and returns its address, once: a second call with
/// the same handle returns `None`.
pub fn unregister(handle: usize) -> Option<usize> {
    let instance = slot_of(handle)?.0.swap(0, Ordering::AcqRel);
    (instance != 0).then_some(instance)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_handle_names_its_instance_until_it_is_unregistered_once() {
        let handle = register(0x1000).unwrap();
        assert_eq!(lookup(handle), Some(0x1000));
        assert_eq!(unregister(handle), Some(0x1000));
        assert_eq!(lookup(handle), None);
        assert_eq!(unregister(handle), None);
    }

    #[test]
    fn foreign_and_misaligned_handles_name_nothing() {
        let handle = register(0x2000).unwrap();
        for bad in [
            0,
            1,
            handle + 1,
            handle - 1,
            usize::MAX,
            &NEXT as *const _ as usize,
        ] {
            assert_eq!(lookup(bad), None, "{bad:#x}");
            assert_eq!(unregister(bad), None, "{bad:#x}");
        }
        assert_eq!(unregister(handle), Some(0x2000));
    }

    #[test]
    fn a_freed_slot_is_not_reused_by_the_next_registration() {
        let first = register(0x3000).unwrap();
        unregister(first);
        let second = register(0x4000).unwrap();
        assert_ne!(first, second);
        assert_eq!(lookup(first), None);
        unregister(second);
    }

    #[test]
    fn instances_registered_from_many_threads_get_distinct_handles() {
        let handles: Vec<usize> = std::thread::scope(|scope| {
            let workers: Vec<_> = (1..=8)
                .map(|k| scope.spawn(move || register(0x10_0000 * k).unwrap()))
                .collect();
            workers.into_iter().map(|w| w.join().unwrap()).collect()
        });
        let mut sorted = handles.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), handles.len());
        for handle in handles {
            assert!(unregister(handle).is_some());
        }
    }
}
