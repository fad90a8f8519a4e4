//! The controllers the C side holds, behind generation-counted handles: a
//! slot's generation grows when its controller is freed, so a stale or
//! freed handle names no controller (a return code, not a dangling pointer).

use std::sync::{Mutex, MutexGuard};

use super::live::Live;

/// A slot: its generation (from 1; 0 once retired), and its value while
/// one lives there.
struct Slot<T> {
    generation: u32,
    live: Option<Box<T>>,
}

/// Every slot ever used; freed ones are used again.
pub struct Table<T> {
    slots: Vec<Slot<T>>,
}

/// The handle of slot `index` at `generation`: never 0.
fn handle(index: usize, generation: u32) -> u64 {
    (u64::from(generation) << 32) | (index as u64 + 1)
}

/// The slot index and generation `h` names (index `None` for 0).
fn parts(h: u64) -> (Option<usize>, u32) {
    (
        ((h & 0xffff_ffff) as usize).checked_sub(1),
        (h >> 32) as u32,
    )
}

impl<T> Table<T> {
    /// No slots.
    pub const fn new() -> Self {
        Self { slots: Vec::new() }
    }

    /// Keeps `live` in a free slot (a new one if none is); its handle.
    pub fn insert(&mut self, live: Box<T>) -> u64 {
        let free = self
            .slots
            .iter_mut()
            .enumerate()
            .find(|(_, s)| s.live.is_none() && s.generation != 0);
        if let Some((i, s)) = free {
            s.live = Some(live);
            return handle(i, s.generation);
        }
        self.slots.push(Slot {
            generation: 1,
            live: Some(live),
        });
        handle(self.slots.len() - 1, 1)
    }

    /// The value `h` names, if it still lives.
    pub fn get(&mut self, h: u64) -> Option<&mut T> {
        let (index, generation) = parts(h);
        let slot = self.slots.get_mut(index?)?;
        if slot.generation != generation {
            return None;
        }
        slot.live.as_deref_mut()
    }

    /// Takes the value `h` names out, its slot's generation grown; `None`
    /// if `h` names none (a stale handle never frees the slot's new value).
    pub fn remove(&mut self, h: u64) -> Option<Box<T>> {
        let (index, generation) = parts(h);
        let slot = self.slots.get_mut(index?)?;
        if slot.generation != generation || slot.live.is_none() {
            return None;
        }
        // A slot used 2³² times is retired rather than wrapped round.
        slot.generation = slot.generation.checked_add(1).unwrap_or(0);
        slot.live.take()
    }
}

/// The C side's controllers.
static SLOTS: Mutex<Table<Live>> = Mutex::new(Table::new());

/// The table, whatever a panic elsewhere left (each call catches its own
/// panics inside the lock, so a poisoned lock means nothing half done).
fn slots() -> MutexGuard<'static, Table<Live>> {
    SLOTS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Keeps `live`; its handle.
pub fn insert(live: Box<Live>) -> u64 {
    slots().insert(live)
}

/// Runs `f` on the controller of `h`; `None` if `h` names none.
pub fn with<R>(h: u64, f: impl FnOnce(&mut Live) -> R) -> Option<R> {
    slots().get(h).map(f)
}

/// Frees the controller of `h`; false if `h` names none.
pub fn remove(h: u64) -> bool {
    let live = slots().remove(h);
    // Dropped outside the lock.
    live.is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_freed_slot_is_used_again_under_a_new_generation() {
        let mut t = Table::new();
        let a = t.insert(Box::new(1));
        let b = t.insert(Box::new(2));
        assert_eq!((a, b), (handle(0, 1), handle(1, 1)));
        assert_eq!(a, (1 << 32) | 1, "generation 1, slot 1");
        assert_eq!(t.remove(a).as_deref(), Some(&1));
        assert!(t.get(a).is_none() && t.remove(a).is_none(), "freed");
        let c = t.insert(Box::new(3));
        assert_eq!(c, handle(0, 2), "slot 0 again, generation 2");
        assert!(t.get(a).is_none(), "the stale handle names nothing");
        assert!(t.remove(a).is_none(), "nor frees the slot's new value");
        assert_eq!(t.get(c).copied(), Some(3));
        assert_eq!(t.get(b).copied(), Some(2));
        for never in [0, 3, handle(5, 1), handle(1, 2)] {
            assert!(
                t.get(never).is_none() && t.remove(never).is_none(),
                "{never:#x}"
            );
        }
        // Create and free as often as you like: the table does not grow.
        t.remove(c).unwrap();
        t.remove(b).unwrap();
        for k in 0..1000 {
            let h = t.insert(Box::new(k));
            assert_eq!(parts(h).0, Some(0));
            t.remove(h).unwrap();
        }
        assert_eq!(t.slots.len(), 2);
    }

    #[test]
    fn a_slot_used_two_to_the_32_times_is_retired() {
        let mut t = Table::new();
        let h = t.insert(Box::new(()));
        t.slots[0].generation = u32::MAX;
        let last = handle(0, u32::MAX);
        assert!(t.get(h).is_none());
        assert!(t.remove(last).is_some());
        assert_eq!(t.slots[0].generation, 0, "retired");
        assert_eq!(t.insert(Box::new(())), handle(1, 1), "a new slot instead");
    }
}
