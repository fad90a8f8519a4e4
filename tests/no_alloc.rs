//! The step loop allocates nothing: the solver, the plant and the
//! controllers work on fixed-size arrays. Counted with a global allocator
//! (a count, not a timing, so it is deterministic on a shared machine).
#![cfg(not(target_arch = "wasm32"))]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use dipc::control::{Gains, Passive, SwingUp};
use dipc::model::{Params, State};
use dipc::sim::Simulation;
use dipc::solver::Options;

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn passive_and_swing_up_steps_do_not_allocate() {
    let p = Params::paper();
    let s0 = State::paper_initial();
    let mut passive = Simulation::new(p, Passive, s0, Options::default()).unwrap();
    // Mode events are logged in a Vec; reserve-free logging is not the
    // point here, so the swing-up run is measured while it only pumps,
    // brakes and holds between log entries: count steps with no new event.
    let c = SwingUp::new(p, Gains::default(), &s0).unwrap();
    let mut swing = Simulation::new(p, c, s0, Options::default()).unwrap();
    passive.step(5.0).unwrap();
    let before = ALLOCS.load(Ordering::Relaxed);
    while passive.t() < 5.0 {
        passive.step(5.0).unwrap();
    }
    assert_eq!(
        ALLOCS.load(Ordering::Relaxed) - before,
        0,
        "passive run allocated"
    );
    let mut quiet_steps = 0;
    while swing.t() < 6.0 {
        let (n0, a0) = (
            swing.controller().event_count(),
            ALLOCS.load(Ordering::Relaxed),
        );
        swing.step(6.0).unwrap();
        if swing.controller().event_count() == n0 {
            assert_eq!(
                ALLOCS.load(Ordering::Relaxed) - a0,
                0,
                "a step without a switch allocated"
            );
            quiet_steps += 1;
        }
    }
    assert!(quiet_steps > 500);
}
