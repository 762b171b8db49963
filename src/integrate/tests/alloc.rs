//! No allocation after construction: a counting global allocator (per thread, so tests running
//! in parallel do not disturb each other) around `System`.
//!
//! This registers the `#[global_allocator]` of the crate's unit-test binary; a crate can have
//! only one, so another module needing one must share this.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use super::*;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: never panic inside the allocator (e.g. during thread teardown).
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded unchanged to `System`; the counter is a const-initialised
// thread-local `Cell` without a destructor, so touching it never allocates or re-enters.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: the caller's contract is passed through to System.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: as above.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

#[test]
fn regress_no_allocation_after_new() {
    // start, steps (with rejections, restarts, landings, doubling), interpolate, state_at and
    // truncate_last_step, for every method and both controls: not one allocation.
    let probe = allocations();
    drop(std::hint::black_box(vec![0u8; 16]));
    assert_eq!(allocations(), probe + 1, "the counting allocator does not count");
    let orbit = Orbit::unit(0.6);
    let y0 = orbit.state(0.0);
    for m in Method::ALL {
        for control in [fixed(0.01), variable(1e-9, 1e-12, 0.01, 1.0)] {
            let mut it = Integrator::new(m, control, 6).unwrap();
            let mut sys = TwoBody { mu: 1.0 };
            let mut out = [0.0; 6];
            let before = allocations();
            it.start(&mut sys, 0.0, &y0).unwrap();
            for k in 0..300 {
                // Limits off the grid, so multistep methods also land by their polynomial.
                let limit = 0.0137 * (k + 1) as f64;
                while it.t() != limit {
                    it.step(&mut sys, limit).unwrap();
                }
                let mid = 0.5 * (it.t_prev() + it.t());
                it.interpolate(mid, &mut out);
                it.state_at(&mut sys, mid, &mut out).unwrap();
                if k % 50 == 49 {
                    it.truncate_last_step(&mut sys, mid).unwrap();
                }
            }
            let after = allocations();
            assert_eq!(
                after - before,
                0,
                "{m} {control:?}: {} allocations while integrating ({:?})",
                after - before,
                it.stats()
            );
        }
    }
}
