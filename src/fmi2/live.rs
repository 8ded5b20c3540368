//! The registry of live pointers this FMU has handed to the master: instances (`fmi2Component`)
//! and FMU states (`fmi2FMUstate`).
//!
//! Every entry point looks a pointer up here before dereferencing it, so a NULL, foreign, freed
//! (stale) or double-freed pointer is rejected with `fmi2Error` instead of being read — masters in
//! the wild do pass such pointers, and the FMU must not take the host process down. (The tags in
//! the objects themselves remain as a second check.) FMU states also record the instance that made
//! them, so that `fmi2FreeInstance` frees the states the master did not free (spec 2.1.6: it frees
//! "all the allocated memory" of the instance).
//!
//! One registry per shared library (it is a `static` of this crate); a mutex makes it safe for
//! masters that drive different instances from different threads (libcosim). Since every entry
//! point asks, each thread also remembers its last positive answer together with the registry's
//! generation (a counter bumped after every removal or insertion): while nothing was removed, asking
//! again about the same pointer costs two loads instead of a lock and a hash lookup. An instance
//! migrated to another thread is simply looked up there once.

use std::cell::Cell;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

/// A multiplicative hash for pointer keys: every entry point looks its component up, and SipHash
/// (the std default, built against adversarial keys) was a measurable share of a `fmi2GetReal`.
#[derive(Default)]
struct PtrHasher(u64);

impl Hasher for PtrHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = (self.0.rotate_left(5) ^ u64::from(*b)).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
        }
    }

    fn write_usize(&mut self, n: usize) {
        // Allocations are at least 8-byte aligned: drop the always-zero bits, then spread.
        self.0 = ((n as u64) >> 3).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

type PtrMap = HashMap<usize, Entry, BuildHasherDefault<PtrHasher>>;

/// What a live pointer is: the type tag of the object, and (for FMU states) the owning instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Entry {
    tag: u64,
    owner: usize,
}

static LIVE: Mutex<Option<PtrMap>> = Mutex::new(None);

/// Bumped after every change of the registry's contents (see the module documentation).
static GENERATION: AtomicU64 = AtomicU64::new(0);

thread_local! {
    /// This thread's last positive answer: (pointer, tag, generation read before the lookup).
    static LAST_LIVE: Cell<(usize, u64, u64)> = const { Cell::new((0, 0, u64::MAX)) };
}

fn registry() -> MutexGuard<'static, Option<PtrMap>> {
    // A panic while holding the lock cannot leave the map inconsistent (single insert/remove calls).
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Runs `change` on the registry, then invalidates every thread's remembered answer.
fn change<R>(change: impl FnOnce(&mut PtrMap) -> R) -> R {
    let r = change(registry().get_or_insert_with(PtrMap::default));
    GENERATION.fetch_add(1, Ordering::Release);
    r
}

/// Records `p` as a live object with `tag`, owned by `owner` (0 for instances).
pub fn insert<T>(p: *const T, tag: u64, owner: usize) {
    change(|m| m.insert(p as usize, Entry { tag, owner }));
}

/// Whether `p` is a live object with `tag`.
pub fn is_live<T>(p: *const T, tag: u64) -> bool {
    let key = (p as usize, tag, GENERATION.load(Ordering::Acquire));
    if LAST_LIVE.get() == key {
        return true;
    }
    let live = registry()
        .as_ref()
        .and_then(|m| m.get(&key.0))
        .is_some_and(|e| e.tag == tag);
    if live {
        LAST_LIVE.set(key);
    }
    live
}

/// Forgets `p` if it is a live object with `tag`; returns whether it was.
pub fn remove<T>(p: *const T, tag: u64) -> bool {
    change(|m| match m.get(&(p as usize)) {
        Some(e) if e.tag == tag => {
            m.remove(&(p as usize));
            true
        }
        _ => false,
    })
}

/// Forgets and returns every live object with `tag` owned by `owner`.
pub fn remove_owned_by(owner: usize, tag: u64) -> Vec<usize> {
    change(|m| {
        let owned: Vec<usize> = m
            .iter()
            .filter(|(_, e)| e.owner == owner && e.tag == tag)
            .map(|(p, _)| *p)
            .collect();
        for p in &owned {
            m.remove(p);
        }
        owned
    })
}

/// Re-assigns the FMU state `p` to `owner` (a state reused by another instance's `fmi2GetFMUstate`).
pub fn set_owner<T>(p: *const T, tag: u64, owner: usize) {
    if let Some(e) = registry().as_mut().and_then(|m| m.get_mut(&(p as usize))) {
        if e.tag == tag {
            e.owner = owner;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn insert_lookup_remove() {
        let a = Box::into_raw(Box::new(1u8));
        insert(a, 7, 0);
        assert!(is_live(a, 7));
        assert!(!is_live(a, 8));
        assert!(!remove(a, 8));
        assert!(remove(a, 7));
        assert!(!is_live(a, 7));
        assert!(!remove(a, 7));
        // SAFETY: `a` came from Box::into_raw above.
        drop(unsafe { Box::from_raw(a) });
    }

    #[test]
    fn a_remembered_answer_does_not_outlive_a_removal() {
        let a = Box::into_raw(Box::new(3u8));
        insert(a, 11, 0);
        assert!(is_live(a, 11));
        assert!(is_live(a, 11), "second ask (remembered)");
        assert!(!is_live(a, 12), "the tag is part of the question");
        assert!(remove(a, 11));
        assert!(!is_live(a, 11), "removed on this thread");
        insert(a, 11, 0);
        assert!(is_live(a, 11));
        let addr = a as usize;
        std::thread::spawn(move || assert!(remove(addr as *const u8, 11)))
            .join()
            .unwrap();
        assert!(!is_live(a, 11), "removed on another thread");
        // SAFETY: `a` came from Box::into_raw above.
        drop(unsafe { Box::from_raw(a) });
    }

    #[test]
    fn owned_objects_are_collected() {
        let owner = 0x1234usize;
        let (a, b) = (Box::into_raw(Box::new(1u8)), Box::into_raw(Box::new(2u8)));
        insert(a, 9, owner);
        insert(b, 9, owner + 1);
        assert_eq!(remove_owned_by(owner, 9), vec![a as usize]);
        assert!(!is_live(a, 9));
        assert!(remove(b, 9));
        // SAFETY: both came from Box::into_raw above.
        unsafe {
            drop(Box::from_raw(a));
            drop(Box::from_raw(b));
        }
    }
}
