//! Test support shared by the workspace's test suites (a dev-dependency only).
//!
//! [`Counting`] is a global allocator that counts, per thread, every allocation and reallocation and
//! forwards them to the system allocator; [`allocations`] runs a closure and returns how many it made. A
//! test binary that proves a hot path allocation-free installs it once:
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: rmc_test_support::Counting = rmc_test_support::Counting;
//! assert_eq!(rmc_test_support::allocations(|| step()), 0);
//! ```

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// A global allocator counting allocations per thread (so parallel tests do not see each other's).
pub struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to the system allocator; the counter is a thread-local Cell,
// which itself never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// How many allocations (and reallocations) `f` made on this thread; its result is kept alive
/// ([`std::hint::black_box`]) so the work is not optimized away. Only meaningful in a test binary whose
/// global allocator is [`Counting`].
pub fn allocations<R>(f: impl FnOnce() -> R) -> usize {
    let before = ALLOCS.with(Cell::get);
    std::hint::black_box(f());
    ALLOCS.with(Cell::get) - before
}
