//! The controllers the C side holds, behind generation-counted handles: a
//! slot's generation grows when its controller is freed, so a stale or
//! freed handle names no controller (a return code, not a dangling pointer).

use std::sync::{Mutex, MutexGuard};

use super::live::Live;

/// A slot: its generation (from 1), and its controller while one lives.
struct Slot {
    generation: u32,
    live: Option<Box<Live>>,
}

/// Every slot ever used; freed ones are used again.
static SLOTS: Mutex<Vec<Slot>> = Mutex::new(Vec::new());

/// The table, whatever a panic elsewhere left (each call catches its own
/// panics inside the lock, so a poisoned lock means nothing half done).
fn slots() -> MutexGuard<'static, Vec<Slot>> {
    SLOTS.lock().unwrap_or_else(|e| e.into_inner())
}

/// The handle of slot `index` at `generation`: never 0.
fn handle(index: usize, generation: u32) -> u64 {
    (u64::from(generation) << 32) | (index as u64 + 1)
}

/// Keeps `live`; its handle.
pub fn insert(live: Box<Live>) -> u64 {
    let mut slots = slots();
    if let Some((i, s)) = slots
        .iter_mut()
        .enumerate()
        .find(|(_, s)| s.live.is_none() && s.generation != 0)
    {
        s.live = Some(live);
        return handle(i, s.generation);
    }
    slots.push(Slot {
        generation: 1,
        live: Some(live),
    });
    handle(slots.len() - 1, 1)
}

/// Runs `f` on the controller of `h`; `None` if `h` names none.
pub fn with<R>(h: u64, f: impl FnOnce(&mut Live) -> R) -> Option<R> {
    let mut slots = slots();
    let (index, generation) = ((h & 0xffff_ffff) as usize, (h >> 32) as u32);
    let slot = slots.get_mut(index.checked_sub(1)?)?;
    if slot.generation != generation {
        return None;
    }
    slot.live.as_deref_mut().map(f)
}

/// Frees the controller of `h`; false if `h` names none.
pub fn remove(h: u64) -> bool {
    let live = {
        let mut slots = slots();
        let (index, generation) = ((h & 0xffff_ffff) as usize, (h >> 32) as u32);
        let Some(slot) = index.checked_sub(1).and_then(|i| slots.get_mut(i)) else {
            return false;
        };
        if slot.generation != generation || slot.live.is_none() {
            return false;
        }
        // A slot used 2³² times is retired rather than wrapped round.
        slot.generation = slot.generation.checked_add(1).unwrap_or(0);
        slot.live.take()
    };
    // Dropped outside the lock.
    drop(live);
    true
}
