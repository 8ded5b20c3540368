//! The pointers this FMU hands to a master — instances (`fmi2Component`, `fmi3Instance`) and FMU
//! states — and how they are checked when they come back.
//!
//! Each object lives in a [`Cell`]: a cookie word followed by the object. A live cell's cookie is
//! its type's tag (derived from the model's GUID). Freeing an object drops it — every byte it owns
//! is released — and clears the cookie, but the cell itself (a few hundred bytes) goes to a pool for
//! the next object of that type instead of back to the allocator. A stale or double-freed pointer
//! therefore still points into memory this library owns, whose cookie no longer matches, so checking
//! a pointer is a NULL test, one load and one compare: no registry, no lock, no thread-local. A
//! pointer to another FMU's instance or state (a cell of another copy of this runtime) carries that
//! FMU's cookie. What the check cannot make harmless is a pointer to memory that is not readable at
//! all; no FMI master produces one except by corrupting its own memory.
//!
//! The cookie is an atomic word read with `Acquire` (an ordinary load on x86-64 and one `ldar` on
//! arm64): a stale pointer may be used on one thread while another thread reuses its cell, and then
//! the load must see either the old cleared cookie or the new one with the object it guards.
//!
//! Why the cells are kept: returned to the allocator instead, the same cookie check reads freed memory,
//! and `scripts/valgrind.sh` fails (`examples/valgrind_cycles.rs` reuses a freed FMU state and a freed
//! instance: "Invalid read of size 8"); without the cookie, the stale- and foreign-pointer rows of
//! `tests/conformance_bad_input.rs` fail.
//!
//! FMU states also record the instance that made them ([`adopt`]), so that freeing the instance
//! frees those the master did not free (spec 2.1.6: it frees "all the allocated memory").

use std::any::TypeId;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

/// An object handed to a master, behind its cookie. `#[repr(C)]` keeps the cookie first, where a
/// cell of another FMU (another copy of this runtime) has its own.
#[repr(C)]
pub struct Cell<T> {
    cookie: AtomicU64,
    value: Option<T>,
}

/// Retired cells, by the type of the cell, ready for reuse (never freed: see the module docs).
static POOL: Mutex<Vec<(TypeId, usize)>> = Mutex::new(Vec::new());

/// (FMU state, instance that owns it).
static OWNERS: Mutex<Vec<(usize, usize)>> = Mutex::new(Vec::new());

fn lock<T>(m: &'static Mutex<T>) -> MutexGuard<'static, T> {
    // A panic while holding the lock cannot leave the list inconsistent (single push/remove calls).
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Puts `value` into a cell (a retired one of the same type if there is one) marked with `tag`.
pub fn alloc<T: 'static>(tag: u64, value: T) -> *mut Cell<T> {
    let id = TypeId::of::<Cell<T>>();
    let retired = {
        let mut pool = lock(&POOL);
        pool.iter().rposition(|(t, _)| *t == id).map(|k| pool.swap_remove(k).1)
    };
    let p = match retired {
        Some(p) => p as *mut Cell<T>,
        None => Box::into_raw(Box::new(Cell {
            cookie: AtomicU64::new(0),
            value: None,
        })),
    };
    // SAFETY: `p` is a cell of this type that nobody else uses: fresh, or taken out of the pool
    // (retired cells are not live, so no entry point hands out a reference to them).
    unsafe { (*p).value = Some(value) };
    // SAFETY: as above; the cookie is atomic because stale pointers may read it concurrently.
    unsafe { &(*p).cookie }.store(tag, Ordering::Release);
    p
}

/// The object behind `p` if `p` is a live cell with `tag`; `None` for NULL, misaligned, stale and
/// foreign pointers.
///
/// # Safety
/// `p` must be NULL or point to at least 8 readable bytes (a cell handed out by [`alloc`], live or
/// retired, or another FMU's object); the caller must not let the returned reference overlap
/// another one to the same object (FMI 2.0: calls on one instance are not concurrent).
#[inline]
pub unsafe fn get<'a, T>(p: *mut std::ffi::c_void, tag: u64) -> Option<&'a mut T> {
    let p = p.cast::<Cell<T>>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: 8 readable bytes at `p` (forwarded contract); a live cell's cookie is an `AtomicU64`,
    // and anything else fails the comparison.
    if unsafe { &(*p).cookie }.load(Ordering::Acquire) != tag {
        return None;
    }
    // SAFETY: the cookie matched, so `p` is a live cell of `T` (the tag names the type).
    unsafe { (*p).value.as_mut() }
}

/// Drops the object in the live cell `p` and retires the cell; `false` (nothing done) if `p` is not
/// a live cell with `tag` (already freed, or foreign).
///
/// # Safety
/// As for [`get`]; no reference to the object may outlive this call.
pub unsafe fn free<T: 'static>(p: *mut std::ffi::c_void, tag: u64) -> bool {
    let p = p.cast::<Cell<T>>();
    if p.is_null() || !p.is_aligned() {
        return false;
    }
    // SAFETY: as in `get`. The exchange claims the cell: of two frees of one pointer only one wins.
    let claimed = unsafe { &(*p).cookie }.compare_exchange(tag, 0, Ordering::AcqRel, Ordering::Relaxed);
    if claimed.is_err() {
        return false;
    }
    // SAFETY: this call owns the claimed cell now; dropping the value frees what the object owns.
    drop(unsafe { (*p).value.take() });
    lock(&POOL).push((TypeId::of::<Cell<T>>(), p as usize));
    true
}

/// Records that the FMU state `state` belongs to the instance `owner` (replacing an earlier owner).
pub fn adopt(state: usize, owner: usize) {
    let mut owners = lock(&OWNERS);
    match owners.iter_mut().find(|(s, _)| *s == state) {
        Some(entry) => entry.1 = owner,
        None => owners.push((state, owner)),
    }
}

/// Forgets the owner of the FMU state `state` (it was freed).
pub fn disown(state: usize) {
    lock(&OWNERS).retain(|(s, _)| *s != state);
}

/// Forgets and returns the FMU states owned by `owner` (it is being freed).
pub fn take_owned_by(owner: usize) -> Vec<usize> {
    let mut owned = Vec::new();
    lock(&OWNERS).retain(|&(s, o)| {
        if o == owner {
            owned.push(s);
        }
        o != owner
    });
    owned
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_double_freed_and_foreign_pointers_are_rejected() {
        let p = alloc(7u64, String::from("live"));
        let c = p.cast::<std::ffi::c_void>();
        // SAFETY: `c` is a cell handed out above (live, then retired: never freed).
        unsafe {
            assert_eq!(get::<String>(c, 7).map(|s| s.as_str()), Some("live"));
            assert!(get::<String>(c, 8).is_none(), "another type's tag");
            assert!(!free::<String>(c, 8));
            assert!(free::<String>(c, 7));
            assert!(get::<String>(c, 7).is_none(), "stale");
            assert!(!free::<String>(c, 7), "double free");
            assert!(get::<String>(std::ptr::null_mut(), 7).is_none());
        }
        // The retired cell is reused for the next object of its type.
        let q = alloc(7u64, String::from("again"));
        assert_eq!(q, p);
        // SAFETY: as above.
        assert!(unsafe { free::<String>(q.cast(), 7) });
    }

    #[test]
    fn states_are_collected_by_their_owner() {
        adopt(0x10, 1);
        adopt(0x20, 2);
        adopt(0x20, 1);
        adopt(0x30, 2);
        disown(0x30);
        let mut mine = take_owned_by(1);
        mine.sort_unstable();
        assert_eq!(mine, [0x10, 0x20]);
        assert!(take_owned_by(2).is_empty());
    }
}
