//! Soak: one hour of simulated time through the app's own stepping loop
//! (`Live::advance`, 4× speed at 60 frames per second, headless), with the
//! heap in use measured by a counting allocator after the first minute and
//! at the end. The snapshots and the event logs are bounded, so the heap
//! besides the trace must stay flat; the trace keeps every sample, within
//! its capacity. Prints the numbers (`-- --nocapture`).
#![cfg(all(feature = "app", not(target_arch = "wasm32")))]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

use dipc::app::{Live, Scenario};

struct Counting;

static IN_USE: AtomicIsize = AtomicIsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        IN_USE.fetch_add(layout.size() as isize, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        IN_USE.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        IN_USE.fetch_add(
            new_size as isize - layout.size() as isize,
            Ordering::Relaxed,
        );
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn in_use() -> isize {
    IN_USE.load(Ordering::Relaxed)
}

#[test]
fn an_hour_of_the_app_loop_keeps_memory_flat() {
    let before = in_use();
    let mut live = Live::new(&Scenario::default()).unwrap();
    let frame = 4.0 / 60.0;
    let mut at_minute = None;
    while live.t() < 3600.0 {
        live.advance(frame);
        assert!(live.failure.is_none(), "{:?}", live.failure);
        if at_minute.is_none() && live.t() >= 120.0 {
            at_minute = Some(in_use() - before - live.trace().heap_bytes() as isize);
        }
    }
    let start = at_minute.unwrap();
    let trace = live.trace();
    let end = in_use() - before - trace.heap_bytes() as isize;
    eprintln!(
        "soak: heap in use by the run besides the trace {start} B at t = 120 s, {end} B at t = 3600 s; trace {} samples, {} B",
        trace.len(),
        trace.heap_bytes()
    );
    assert!(live.metrics().stabilised());
    assert!(
        (end - start).abs() < start / 20,
        "heap grew: {start} -> {end} bytes"
    );
    assert_eq!(trace.dropped(), 0, "an hour of the paper's run is all kept");
    assert!(trace.heap_bytes() <= trace.capacity() * std::mem::size_of::<dipc::sim::Sample>());
}
