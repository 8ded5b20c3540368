//! `fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`, `fmi2SerializedFMUstateSize`,
//! `fmi2SerializeFMUstate`, `fmi2DeSerializeFMUstate`.
//!
//! An FMU state is a separate `Box<Snapshot<M>>` (model clone + runtime state, including the
//! state-machine state), owned by the master until `fmi2FreeFMUstate` (or, if the master forgets,
//! until `fmi2FreeInstance` of the instance that made it). Every state pointer is checked against
//! the registry of live pointers before use, so stale and foreign pointers are rejected unread. Restoring a state restores
//! its state-machine state too: a state saved in `StepComplete` brings an instance back from
//! `StepFailed` (or `Error`) to `StepComplete`.

use std::ptr::null_mut;

use fmi_sys::fmi2::{fmi2Byte, fmi2Component, fmi2FMUstate, fmi2Status, fmi2Status_fmi2OK};

use super::super::fmu_state::{Snapshot, MAX_SERIALIZED_SIZE};
use super::super::guard::{out, slice, slice_mut, usage, with_instance, Failure};
use super::super::instance::Instance;
use super::super::live;
use super::super::model::CoSimModel;
use super::super::state::Func;
use super::c_ptr;

/// The snapshot behind `state`, rejecting NULL, foreign, freed and double-freed pointers through
/// the registry of live pointers, without dereferencing them (the tag is a second check).
///
/// # Safety
/// No other call may be using the same FMU state concurrently.
unsafe fn snapshot<'a, M: CoSimModel>(state: fmi2FMUstate) -> Result<&'a mut Snapshot<M>, Failure> {
    if state.is_null() {
        return usage("FMUstate is NULL");
    }
    let p = state.cast::<Snapshot<M>>();
    let not_ours = || {
        usage(format!(
            "FMUstate {} is not an FMU state of '{}' (or was already freed)",
            c_ptr(state),
            M::MODEL_IDENTIFIER
        ))
    };
    if !live::is_live(p, Snapshot::<M>::TAG) {
        return not_ours();
    }
    // SAFETY: `p` is registered as a live snapshot of `M`.
    let s = unsafe { &mut *p };
    if s.tag_ok() {
        Ok(s)
    } else {
        not_ours()
    }
}

/// The registry owner id of an instance.
fn owner_of<M: CoSimModel>(inst: &Instance<M>) -> usize {
    inst as *const Instance<M> as usize
}

/// Stores `snap` into `*slot`: a new box (owned by `owner`) if `*slot` is NULL, else overwriting
/// the state there.
///
/// # Safety
/// As for [`snapshot`].
unsafe fn store<M: CoSimModel>(slot: &mut fmi2FMUstate, snap: Snapshot<M>, owner: usize) -> Result<(), Failure> {
    if slot.is_null() {
        let p = Box::into_raw(Box::new(snap));
        live::insert(p, Snapshot::<M>::TAG, owner);
        *slot = p.cast();
    } else {
        // SAFETY: forwarded contract.
        *unsafe { snapshot::<M>(*slot) }? = snap;
        live::set_owner(slot.cast::<Snapshot<M>>(), Snapshot::<M>::TAG, owner);
    }
    Ok(())
}

/// Frees every FMU state made by the instance `owner` that the master has not freed
/// (called by `fmi2FreeInstance`).
///
/// # Safety
/// No call may be using those states concurrently.
pub(crate) unsafe fn free_states_of<M: CoSimModel>(owner: usize) {
    for p in live::remove_owned_by(owner, Snapshot::<M>::TAG) {
        // SAFETY: registered snapshots come from `Box::into_raw` in `store` and were just removed
        // from the registry, so each is freed exactly once.
        let mut snap = unsafe { Box::from_raw(p as *mut Snapshot<M>) };
        snap.invalidate();
        drop(snap);
    }
}

/// `fmi2GetFMUstate`: saves model and runtime state; reuses `*FMUstate` if it is not NULL.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_fmu_state<M: CoSimModel>(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            Func::GetFMUstate,
            || format!("FMUstate={}", c_ptr(fmu_state)),
            |inst| {
                let slot = out(fmu_state, "FMUstate")?;
                store(slot, Snapshot::new(inst.rt.clone(), inst.model.clone()), owner_of(inst))?;
                Ok(fmi2Status_fmi2OK)
            },
        )
    }
}

/// `fmi2SetFMUstate`: restores model and runtime state (time, experiment, state-machine state).
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi2Component, fmu_state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            Func::SetFMUstate,
            || format!("FMUstate={}", c_ptr(fmu_state)),
            |inst| {
                let snap = snapshot::<M>(fmu_state)?;
                let from = inst.rt.phase;
                inst.model = snap.model.clone();
                inst.rt = snap.rt.clone();
                inst.logger.call(|| {
                    format!(
                        "fmi2SetFMUstate: restored t = {}, state {from:?} -> {:?}",
                        inst.rt.time, inst.rt.phase
                    )
                });
                Ok(fmi2Status_fmi2OK)
            },
        )
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to NULL; `*FMUstate == NULL` is a no-op.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn free_fmu_state<M: CoSimModel>(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            Func::FreeFMUstate,
            || format!("FMUstate={}", c_ptr(fmu_state)),
            |_inst| {
                let slot = out(fmu_state, "FMUstate")?;
                if slot.is_null() {
                    return Ok(fmi2Status_fmi2OK);
                }
                let snap = snapshot::<M>(*slot)?;
                snap.invalidate();
                let p = (*slot).cast::<Snapshot<M>>();
                live::remove(p, Snapshot::<M>::TAG);
                drop(Box::from_raw(p));
                *slot = null_mut();
                Ok(fmi2Status_fmi2OK)
            },
        )
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            Func::SerializedFMUstateSize,
            || format!("FMUstate={}", c_ptr(fmu_state)),
            |_inst| {
                let size = out(size, "size")?;
                let bytes = snapshot::<M>(fmu_state)?.encode().map_err(Failure::Usage)?;
                *size = bytes.len();
                Ok(fmi2Status_fmi2OK)
            },
        )
    }
}

/// `fmi2SerializeFMUstate`: `size` must equal what `fmi2SerializedFMUstateSize` returned.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            Func::SerializeFMUstate,
            || format!("FMUstate={}, size={size}", c_ptr(fmu_state)),
            |_inst| {
                let bytes = snapshot::<M>(fmu_state)?.encode().map_err(Failure::Usage)?;
                if size != bytes.len() {
                    return usage(format!(
                        "buffer size {size} does not match the serialized size {} (call fmi2SerializedFMUstateSize)",
                        bytes.len()
                    ));
                }
                let dest = slice_mut(serialized_state, size, "serializedState")?;
                for (d, s) in dest.iter_mut().zip(&bytes) {
                    *d = *s as fmi2Byte;
                }
                Ok(fmi2Status_fmi2OK)
            },
        )
    }
}

/// `fmi2DeSerializeFMUstate`: rebuilds an FMU state from bytes, rejecting oversized, truncated,
/// corrupted, foreign and invalid blobs ([`Snapshot::validate`]); reuses `*FMUstate` if it is not
/// NULL. The instance itself is not touched; a rejected blob changes nothing.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn de_serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract (for every `unsafe` below).
    unsafe {
        with_instance::<M>(
            c,
            Func::DeSerializeFMUstate,
            || format!("size={size}, FMUstate={}", c_ptr(fmu_state)),
            |inst| {
                if size > MAX_SERIALIZED_SIZE {
                    return usage(format!(
                        "cannot deserialize: size = {size} bytes exceeds the largest FMU state this FMU accepts ({MAX_SERIALIZED_SIZE} bytes)"
                    ));
                }
                let slot = out(fmu_state, "FMUstate")?;
                let src = slice(serialized_state, size, "serializedState")?;
                let bytes: Vec<u8> = src.iter().map(|b| *b as u8).collect();
                let snap =
                    Snapshot::<M>::decode(&bytes).map_err(|e| Failure::Usage(format!("cannot deserialize: {e}")))?;
                snap.validate()
                    .map_err(|e| Failure::Usage(format!("cannot deserialize: invalid FMU state: {e}")))?;
                store(slot, snap, owner_of(inst))?;
                Ok(fmi2Status_fmi2OK)
            },
        )
    }
}
