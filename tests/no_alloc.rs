//! The step loop allocates nothing: the solver, the plant and the
//! controllers work on fixed-size arrays; nor does a step of the C ABI's
//! controller, catches, mode switches and refused readings included.
//! Counted with a global allocator, per thread (a count, not a timing, so
//! it is deterministic on a shared machine).
#![cfg(not(target_arch = "wasm32"))]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use dipc::control::{Gains, Passive, SwingUp};
use dipc::model::{Params, State};
use dipc::sim::Simulation;
use dipc::solver::Options;

struct Counting;

thread_local! {
    /// Allocations made by this thread (the tests run side by side).
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

/// This thread's allocations so far.
fn allocs() -> usize {
    ALLOCS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // Not counted while the thread is being torn down.
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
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
    let before = allocs();
    while passive.t() < 5.0 {
        passive.step(5.0).unwrap();
    }
    assert_eq!(allocs() - before, 0, "passive run allocated");
    let mut quiet_steps = 0;
    while swing.t() < 6.0 {
        let (n0, a0) = (swing.controller().event_count(), allocs());
        swing.step(6.0).unwrap();
        if swing.controller().event_count() == n0 {
            assert_eq!(allocs() - a0, 0, "a step without a switch allocated");
            quiet_steps += 1;
        }
    }
    assert!(quiet_steps > 500);
}

#[test]
fn a_step_of_the_c_abi_does_not_allocate() {
    use dipc::ffi::{dipc_create, dipc_mode, dipc_step, dipc_step_counts, Status};
    use dipc::rig::RigLog;
    use dipc::sim::{json, Perturbation, Preset};
    let mut paper = Preset::Paper.scenario();
    paper.realism.control_rate = Some(1000.0);
    let mut held = Preset::Rig.scenario();
    held.perturbations = vec![Perturbation::parse("hold", "joint2:0.5:2.5").unwrap()];
    // The baseline balancing, knocked out of its catch region by a push.
    let mut baseline = paper.clone();
    baseline.controller = dipc::control::ControllerKind::CART_ENERGY;
    baseline.initial = State::upright();
    baseline.perturbations = vec![Perturbation::parse("push", "tip2:0.5:1.0").unwrap()];
    for scn in [
        baseline,
        paper,
        Preset::Rig.scenario(),
        Preset::Robust.scenario(),
        held,
    ] {
        let mut sim = scn.build_recording(true).unwrap();
        while sim.t() < scn.t_end {
            sim.step(scn.t_end).unwrap();
        }
        let c = sim.controller();
        let log = RigLog::from_readings(c.readings(), c.reads_rates());
        let mut top = serde_json::Map::new();
        top.insert("scenario".into(), json::scenario(&scn).into());
        let text = std::ffi::CString::new(serde_json::Value::Object(top).to_string()).unwrap();
        let mut h = 0;
        // SAFETY: a NUL-terminated string and a handle's place.
        assert_eq!(unsafe { dipc_create(text.as_ptr(), &mut h) }, 0);
        let (mut u, mut name, mut why) = ([0.0; 2], [0u8; 32], [0u8; 256]);
        let mut modes = 0;
        for k in 0..log.len() {
            let mut r = vec![log.q[0][k], log.q[1][k], log.q[2][k]];
            if let Some(rates) = &log.rates {
                r.extend([rates[0][k], rates[1][k], rates[2][k]]);
            }
            let a0 = allocs();
            // SAFETY: buffers of their lengths.
            unsafe {
                assert_eq!(
                    dipc_step(h, log.t[k], r.as_ptr(), r.len(), u.as_mut_ptr()),
                    0
                );
                dipc_mode(
                    h,
                    name.as_mut_ptr().cast(),
                    32,
                    why.as_mut_ptr().cast(),
                    256,
                );
            }
            // A refused reading writes its message without allocating.
            let refused = [f64::NAN; 6];
            // SAFETY: as above.
            let rc = unsafe {
                dipc_step(
                    h,
                    log.t[k] + 1e-9,
                    refused.as_ptr(),
                    r.len(),
                    u.as_mut_ptr(),
                )
            };
            assert_eq!(rc, Status::BadReading as i32);
            // SAFETY: as above; counts on a scenario with all three encoders only.
            let _ = unsafe { dipc_step_counts(h, f64::NAN, [0i64; 3].as_ptr(), u.as_mut_ptr()) };
            assert_eq!(
                allocs() - a0,
                0,
                "sample {k} at t = {} s allocated",
                log.t[k]
            );
            modes += usize::from(name[0] != 0);
        }
        assert_eq!(modes, log.len());
    }
}
