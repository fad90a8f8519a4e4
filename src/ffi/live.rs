//! One controller as the C side drives it: its checks on every reading,
//! the firmware's step, and the copy it resets to.

use crate::control::rig_loop::{Firmware, Sensed};
use crate::sim::json::read_scenario;

/// What went wrong, as the header's `dipc_status` numbers it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(i32)]
pub enum Status {
    /// Done.
    Ok = 0,
    /// A null pointer, a wrong number of readings, an empty buffer.
    BadArgument = 1,
    /// Not a scenario, or one that cannot run here.
    BadScenario = 2,
    /// A reading or time that is not finite, or a time not after the last.
    BadReading = 3,
    /// No controller has this handle (never made, freed, stale).
    BadHandle = 4,
    /// The controller stopped on an internal error.
    Failed = 5,
}

/// The names of the readings, in the order `dipc_step` takes them.
pub const READINGS: [&str; 6] = ["x", "th1", "th2", "xdot", "th1dot", "th2dot"];

/// A controller and what it checks its readings against.
#[derive(Debug)]
pub struct Live {
    firmware: Firmware,
    /// The controller as created ([`Live::reset`] goes back to it).
    pristine: Firmware,
    /// One count of each encoder (m, rad, rad), if all three axes have one.
    counts: Option<[f64; 3]>,
    /// The last sample's time (s).
    last_t: f64,
    /// A step panicked: the state is not to be trusted.
    failed: bool,
}

impl Live {
    /// The controller of a scenario's JSON text, or why there is none.
    pub fn create(json: &str) -> Result<Self, String> {
        let scn = read_scenario(json)?;
        let firmware = scn.firmware().map_err(|e| e.to_string())?;
        let counts = scn
            .realism
            .rig()
            .and_then(|r| r.encoders)
            .map(|e| e.resolution())
            .filter(|res| res.iter().all(|r| *r > 0.0));
        Ok(Self {
            pristine: firmware.clone(),
            firmware,
            counts,
            last_t: f64::NEG_INFINITY,
            failed: false,
        })
    }

    /// How many readings a step takes: positions, and rates where the
    /// sensors read them.
    pub fn readings(&self) -> usize {
        if self.firmware.part().reads_rates() {
            6
        } else {
            3
        }
    }

    /// The sample period (s).
    pub fn period(&self) -> f64 {
        self.firmware.part().period()
    }

    /// One sample from readings in [`READINGS`]' order; the commands sent.
    /// Errors are written by `why` (no allocation).
    pub fn step(
        &mut self,
        t: f64,
        readings: &[f64],
        why: &mut dyn FnMut(std::fmt::Arguments<'_>),
    ) -> Result<[f64; 2], Status> {
        if self.failed {
            why(format_args!(
                "this controller stopped on an internal error earlier: free it"
            ));
            return Err(Status::Failed);
        }
        let n = self.readings();
        if readings.len() != n {
            why(format_args!(
                "this scenario's step takes {n} readings ({}), got {}",
                if n == 3 {
                    "x, th1, th2: encoders"
                } else {
                    "x, th1, th2, xdot, th1dot, th2dot"
                },
                readings.len()
            ));
            return Err(Status::BadArgument);
        }
        if !t.is_finite() {
            why(format_args!("the time must be a finite number, got {t}"));
            return Err(Status::BadReading);
        }
        if t <= self.last_t {
            why(format_args!(
                "the time must be after the last sample's ({} s), got {t} s",
                self.last_t
            ));
            return Err(Status::BadReading);
        }
        if let Some((i, v)) = readings.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            why(format_args!(
                "reading {i} ({}) must be a finite number, got {v}",
                READINGS[i]
            ));
            return Err(Status::BadReading);
        }
        let sensed = Sensed {
            positions: [readings[0], readings[1], readings[2]],
            rates: (n == 6).then(|| [readings[3], readings[4], readings[5]]),
        };
        let firmware = &mut self.firmware;
        let stepped =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| firmware.step(t, &sensed)));
        match stepped {
            Ok(c) => {
                self.last_t = t;
                Ok(c.sent)
            }
            Err(_) => {
                self.failed = true;
                why(format_args!(
                    "the controller stopped on an internal error at t = {t} s (please report it with the scenario and the readings): free it"
                ));
                Err(Status::Failed)
            }
        }
    }

    /// One sample from encoder counts (cart, joint 1, joint 2).
    pub fn step_counts(
        &mut self,
        t: f64,
        counts: [i64; 3],
        why: &mut dyn FnMut(std::fmt::Arguments<'_>),
    ) -> Result<[f64; 2], Status> {
        let Some(res) = self.counts else {
            why(format_args!(
                "counts need encoders on all three axes (enc_cart and enc_counts): give positions to dipc_step"
            ));
            return Err(Status::BadArgument);
        };
        // n·res is the position a count stands for, to the bit the
        // simulated encoders read (round(v/res)·res).
        let q: [f64; 3] = std::array::from_fn(|i| counts[i] as f64 * res[i]);
        self.step(t, &q, why)
    }

    /// The mode's name and why it was entered.
    pub fn mode(&self) -> (&'static str, &'static str) {
        (self.firmware.mode().as_str(), self.firmware.reason())
    }

    /// Back to the controller as created.
    pub fn reset(&mut self) {
        self.firmware.clone_from(&self.pristine);
        self.last_t = f64::NEG_INFINITY;
        self.failed = false;
    }
}
