//! The sampled controller of a scenario, callable from C (`dipc.h` beside
//! this file; docs/rig.md, "Run it on your rig"). Native only: the library
//! is built by `cargo rustc --lib --crate-type cdylib --crate-type
//! staticlib`, so the package stays one crate and the web build is as it
//! was.
//!
//! Every function returns a [`Status`]; a message for anything but `Ok` is
//! this thread's last error. No panic crosses the boundary (each call
//! catches its own), and a step allocates nothing: its checks write their
//! messages into a fixed buffer, and the controller is made ready for real
//! time when it is created ([`crate::control::rig_loop::Firmware::new`]).

mod handles;
mod live;
mod message;

use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

pub use live::{Live, Status, READINGS};

/// `status` as the C side reads it, with `why` as this thread's last error.
fn fail(status: Status, why: std::fmt::Arguments<'_>) -> c_int {
    message::set(why);
    status as c_int
}

/// A handle that names no controller.
fn no_controller(h: u64) -> c_int {
    fail(
        Status::BadHandle,
        format_args!("handle {h:#x} names no controller: never created, freed, or stale"),
    )
}

/// A panic caught at the boundary.
fn internal_error() -> c_int {
    fail(
        Status::Failed,
        format_args!("internal error (please report it)"),
    )
}

/// Runs `f` on the controller of `h`, catching a panic.
fn on(h: u64, f: impl FnOnce(&mut Live) -> c_int) -> c_int {
    match catch_unwind(AssertUnwindSafe(|| handles::with(h, f))) {
        Ok(Some(code)) => code,
        Ok(None) => no_controller(h),
        Err(_) => internal_error(),
    }
}

/// Builds the controller of a scenario's JSON text.
///
/// # Safety
/// `scenario_json` is null or a NUL-terminated string; `out` is null or
/// points to a writable handle.
#[no_mangle]
pub unsafe extern "C" fn dipc_create(scenario_json: *const c_char, out: *mut u64) -> c_int {
    if scenario_json.is_null() || out.is_null() {
        return fail(
            Status::BadArgument,
            format_args!("dipc_create: the scenario text and the handle's place must not be null"),
        );
    }
    // SAFETY: non-null and NUL-terminated, as the caller promises.
    let text = unsafe { CStr::from_ptr(scenario_json) };
    let Ok(text) = text.to_str() else {
        return fail(
            Status::BadScenario,
            format_args!("the scenario is not UTF-8 text"),
        );
    };
    match catch_unwind(|| Live::create(text)) {
        Ok(Ok(live)) => {
            // SAFETY: non-null and writable, as the caller promises.
            unsafe { *out = handles::insert(Box::new(live)) };
            Status::Ok as c_int
        }
        Ok(Err(why)) => fail(Status::BadScenario, format_args!("{why}")),
        Err(_) => fail(
            Status::Failed,
            format_args!("internal error building the scenario (please report it)"),
        ),
    }
}

/// How many readings a step of `h` takes (3 or 6).
///
/// # Safety
/// `count` is null or points to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn dipc_readings(h: u64, count: *mut usize) -> c_int {
    if count.is_null() {
        return fail(
            Status::BadArgument,
            format_args!("dipc_readings: count is null"),
        );
    }
    on(h, |live| {
        // SAFETY: non-null and writable, as the caller promises.
        unsafe { *count = live.readings() };
        Status::Ok as c_int
    })
}

/// The sample period of `h` (s).
///
/// # Safety
/// `seconds` is null or points to a writable double.
#[no_mangle]
pub unsafe extern "C" fn dipc_period(h: u64, seconds: *mut f64) -> c_int {
    if seconds.is_null() {
        return fail(
            Status::BadArgument,
            format_args!("dipc_period: seconds is null"),
        );
    }
    on(h, |live| {
        // SAFETY: non-null and writable, as the caller promises.
        unsafe { *seconds = live.period() };
        Status::Ok as c_int
    })
}

/// Writes a step's result: the commands, or the status and its message.
///
/// # Safety
/// `commands` points to two writable doubles.
unsafe fn answer(result: Result<[f64; 2], Status>, commands: *mut f64) -> c_int {
    match result {
        Ok(u) => {
            // SAFETY: the caller checked it is non-null; two doubles.
            unsafe { std::ptr::copy_nonoverlapping(u.as_ptr(), commands, 2) };
            Status::Ok as c_int
        }
        Err(s) => s as c_int,
    }
}

/// One control sample from readings (`dipc.h`).
///
/// # Safety
/// `readings` is null or points to `count` doubles; `commands` is null or
/// points to two writable doubles.
#[no_mangle]
pub unsafe extern "C" fn dipc_step(
    h: u64,
    t: f64,
    readings: *const f64,
    count: usize,
    commands: *mut f64,
) -> c_int {
    if readings.is_null() || commands.is_null() {
        return fail(
            Status::BadArgument,
            format_args!("dipc_step: readings and commands must not be null"),
        );
    }
    // SAFETY: `count` doubles, as the caller promises.
    let readings = unsafe { std::slice::from_raw_parts(readings, count) };
    on(h, |live| {
        let result = live.step(t, readings, &mut |why| message::set(why));
        // SAFETY: non-null, two doubles.
        unsafe { answer(result, commands) }
    })
}

/// One control sample from encoder counts (`dipc.h`).
///
/// # Safety
/// `counts` is null or points to three int64; `commands` is null or points
/// to two writable doubles.
#[no_mangle]
pub unsafe extern "C" fn dipc_step_counts(
    h: u64,
    t: f64,
    counts: *const i64,
    commands: *mut f64,
) -> c_int {
    if counts.is_null() || commands.is_null() {
        return fail(
            Status::BadArgument,
            format_args!("dipc_step_counts: counts and commands must not be null"),
        );
    }
    // SAFETY: three int64, as the caller promises.
    let counts = unsafe { std::ptr::read(counts.cast::<[i64; 3]>()) };
    on(h, |live| {
        let result = live.step_counts(t, counts, &mut |why| message::set(why));
        // SAFETY: non-null, two doubles.
        unsafe { answer(result, commands) }
    })
}

/// The mode's name and the reason it was entered (`dipc.h`).
///
/// # Safety
/// `mode` and `reason` are null or point to buffers of the lengths given.
#[no_mangle]
pub unsafe extern "C" fn dipc_mode(
    h: u64,
    mode: *mut c_char,
    mode_len: usize,
    reason: *mut c_char,
    reason_len: usize,
) -> c_int {
    if mode.is_null() || reason.is_null() || mode_len == 0 || reason_len == 0 {
        return fail(
            Status::BadArgument,
            format_args!("dipc_mode: the buffers must not be null or of length 0"),
        );
    }
    on(h, |live| {
        let (name, why) = live.mode();
        // SAFETY: writable buffers of these lengths, as the caller promises.
        let (m, r) = unsafe {
            (
                std::slice::from_raw_parts_mut(mode.cast::<u8>(), mode_len),
                std::slice::from_raw_parts_mut(reason.cast::<u8>(), reason_len),
            )
        };
        message::copy(name, m);
        message::copy(why, r);
        Status::Ok as c_int
    })
}

/// Back to the controller as created.
#[no_mangle]
pub extern "C" fn dipc_reset(h: u64) -> c_int {
    on(h, |live| {
        live.reset();
        Status::Ok as c_int
    })
}

/// Frees the controller of `h`.
#[no_mangle]
pub extern "C" fn dipc_free(h: u64) -> c_int {
    match catch_unwind(|| handles::remove(h)) {
        Ok(true) => Status::Ok as c_int,
        Ok(false) => no_controller(h),
        Err(_) => internal_error(),
    }
}

/// This thread's last error, NUL-terminated and cut to `len`; its full
/// length in bytes.
///
/// # Safety
/// `buf` is null or points to `len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn dipc_last_error(buf: *mut c_char, len: usize) -> usize {
    let out: &mut [u8] = if buf.is_null() {
        &mut []
    } else {
        // SAFETY: `len` writable bytes, as the caller promises.
        unsafe { std::slice::from_raw_parts_mut(buf.cast::<u8>(), len) }
    };
    message::last(out)
}
