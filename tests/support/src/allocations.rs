//! A global allocator that counts the allocations of each thread, for the tests that prove a hot
//! path allocates nothing. A test binary installs it and measures a stretch of code with
//! [`allocations_during`] (or two readings of [`allocations_on_this_thread`]):
//!
//! ```
//! #[global_allocator]
//! static ALLOCATOR: test_support::CountingAllocator = test_support::CountingAllocator;
//!
//! let (sum, allocations) = test_support::allocations_during(|| (1..=10).sum::<i32>());
//! assert_eq!((sum, allocations), (55, 0));
//! let (_, allocations) = test_support::allocations_during(|| vec![0u8; 64]);
//! assert_eq!(allocations, 1);
//! ```
//!
//! Counting per thread keeps the figure free of what the test harness and the other tests'
//! threads allocate meanwhile (output capture, timers); code under test that runs on the calling
//! thread (a linked-in FMU called through its C functions included) is counted.
//!
//! Implementing `GlobalAlloc` takes `unsafe`: this module is the crate's only `unsafe` code.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting every allocation and reallocation of the calling thread.
pub struct CountingAllocator;

thread_local! {
    // A const-initialized `Cell` without a destructor: reading or bumping it allocates nothing,
    // so the allocator can use it from inside an allocation.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    // `try_with`: while a thread is torn down its slot may be gone; those allocations belong to
    // no measurement.
    let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
}

/// Allocations and reallocations counted on this thread so far (0 unless [`CountingAllocator`]
/// is the global allocator).
pub fn allocations_on_this_thread() -> usize {
    ALLOCATIONS.try_with(Cell::get).unwrap_or(0)
}

/// Runs `f` and returns its value with the number of allocations it made on this thread.
pub fn allocations_during<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = allocations_on_this_thread();
    let value = f();
    (value, allocations_on_this_thread() - before)
}

// SAFETY: every method forwards its arguments unchanged to `System`, which upholds the
// `GlobalAlloc` contract; counting touches only a thread-local integer, never the memory handed
// out, and allocates nothing itself.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: our caller upholds `alloc`'s contract for `layout` (non-zero size).
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: our caller upholds `alloc_zeroed`'s contract for `layout` (non-zero size).
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by this allocator, i.e. by `System`, with `layout`
        // (our caller's guarantee).
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        // SAFETY: `ptr` came from `System` with `layout`, and `new_size` is valid for it (our
        // caller's guarantees, forwarded).
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[global_allocator]
    static ALLOCATOR: CountingAllocator = CountingAllocator;

    #[test]
    fn an_allocation_on_this_thread_is_counted() {
        let (vector, counted) = allocations_during(|| std::hint::black_box(vec![1.0_f64; 16]));
        drop(vector);
        assert!(counted >= 1, "a Vec of 16 f64 was not counted");
        let (_, grown) = allocations_during(|| {
            let mut grown = std::hint::black_box(Vec::<u8>::with_capacity(1));
            grown.extend_from_slice(&[0; 64]);
            grown
        });
        assert!(
            grown >= 2,
            "an allocation and a reallocation: {grown} counted"
        );
    }

    #[test]
    fn arithmetic_is_not_counted() {
        let (sum, counted) = allocations_during(|| (1..1000u64).map(|k| k * k).sum::<u64>());
        assert_eq!(sum, 332_833_500);
        assert_eq!(counted, 0);
    }

    #[test]
    fn another_threads_allocations_are_not_counted_here() {
        let before = allocations_on_this_thread();
        let there = std::thread::spawn(|| {
            allocations_during(|| (0..100).map(|k| vec![k; 8]).collect::<Vec<_>>()).1
        })
        .join()
        .unwrap_or(0);
        // Spawning and joining allocate a few times here; the thread's 100 vectors must not.
        let here = allocations_on_this_thread() - before;
        assert!(
            there >= 100,
            "the thread counted {there} of its 100 vectors"
        );
        assert!(
            here < 100,
            "{here} allocations counted here, the thread's among them"
        );
    }
}
