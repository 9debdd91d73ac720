//! A global allocator that counts every allocation, per thread (shared by the no-allocation
//! and step-cap tests). Included with `#[path]` by exactly the test crates that count, never
//! from `common/mod.rs`: every crate that includes this file gets it as its global allocator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Counts every allocation, per thread, and forwards it to the system allocator.
pub struct CountingAllocator;

thread_local! {
    /// Allocations made by this thread. Per thread, because the test harness's own thread
    /// allocates (reporting a finished test) while the next test runs; a process-wide count
    /// made a test fail at random.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Allocations made so far by the calling thread.
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: a thread being torn down may still allocate; it is not counted.
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// The counting allocator, installed for the whole test crate that includes this file.
#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;
