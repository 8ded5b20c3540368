//! `fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`, `fmi2SerializedFMUstateSize`,
//! `fmi2SerializeFMUstate`, `fmi2DeSerializeFMUstate`.
//!
//! An FMU state is a [`Snapshot<M>`] (model clone + runtime state, including the state-machine
//! state) in a cell of its own, owned by the master until `fmi2FreeFMUstate` (or, if the master
//! forgets, until `fmi2FreeInstance` of the instance that made it). Every state pointer is checked
//! by its cell's cookie before use, so stale and foreign pointers are rejected. Restoring a state restores
//! its state-machine state too: a state saved in `StepComplete` brings an instance back from
//! `StepFailed` (or `Error`) to `StepComplete`.

use std::ptr::null_mut;

use fmi_sys::fmi2::{fmi2Byte, fmi2Component, fmi2FMUstate, fmi2Status, fmi2Status_fmi2OK};

use super::super::contract::CoSimModel;
use super::super::fmu_state::{Snapshot, MAX_SERIALIZED_SIZE};
use super::super::guard::{out, slice, slice_mut, usage, with_instance, Failure};
use super::super::handle;
use super::super::instance::Instance;
use super::super::state::Func;
use super::c_ptr;

/// The snapshot behind `state`; NULL, foreign, freed and double-freed pointers are rejected by the
/// cookie of its cell ([`handle`]).
///
/// # Safety
/// `state` must be NULL or a pointer some FMU handed out; no other call may be using the same FMU
/// state concurrently.
unsafe fn snapshot<'a, M: CoSimModel>(state: fmi2FMUstate) -> Result<&'a mut Snapshot<M>, Failure> {
    if state.is_null() {
        return usage("FMUstate is NULL");
    }
    // SAFETY: forwarded contract.
    match unsafe { handle::get::<Snapshot<M>>(state, Snapshot::<M>::TAG) } {
        Some(s) => Ok(s),
        None => usage(format!(
            "FMUstate {} is not an FMU state of '{}' (or was already freed)",
            c_ptr(state),
            M::MODEL_IDENTIFIER
        )),
    }
}

/// The owner id of an instance (the address of its cell, which the master holds as `c`).
fn owner_of(c: fmi2Component) -> usize {
    c as usize
}

/// Stores `snap` into `*slot`: a new cell (owned by `owner`) if `*slot` is NULL, else overwriting
/// the state there (which `owner` then owns).
///
/// # Safety
/// As for [`snapshot`].
unsafe fn store<M: CoSimModel>(slot: &mut fmi2FMUstate, snap: Snapshot<M>, owner: usize) -> Result<(), Failure> {
    if slot.is_null() {
        *slot = handle::alloc(Snapshot::<M>::TAG, snap).cast();
    } else {
        // SAFETY: forwarded contract.
        *unsafe { snapshot::<M>(*slot) }? = snap;
    }
    handle::adopt(*slot as usize, owner);
    Ok(())
}

/// Frees every FMU state made by the instance `owner` that the master has not freed
/// (called by `fmi2FreeInstance`).
pub(crate) fn free_states_of<M: CoSimModel>(owner: usize) {
    for p in handle::take_owned_by(owner) {
        // SAFETY: owned states are cells handed out by `store`; `free` skips any already freed.
        unsafe { handle::free::<Snapshot<M>>(p as fmi2FMUstate, Snapshot::<M>::TAG) };
    }
}

/// `fmi2GetFMUstate`: saves model and runtime state; reuses `*FMUstate` if it is not NULL.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn get_fmu_state<M: CoSimModel>(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: a non-NULL `FMUstate` is writable (forwarded contract).
        let slot = unsafe { out(fmu_state, "FMUstate") }?;
        // SAFETY: `*slot` is NULL or a state handed out by an FMU (forwarded contract).
        unsafe { store(slot, Snapshot::new(inst.rt.clone(), inst.model.clone()), owner_of(c)) }?;
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::GetFMUstate, || format!("FMUstate={}", c_ptr(fmu_state)), body) }
}

/// `fmi2SetFMUstate`: restores model and runtime state (time, experiment, state-machine state).
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi2Component, fmu_state: fmi2FMUstate) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        // SAFETY: NULL or a state some FMU handed out (forwarded contract).
        let snap = unsafe { snapshot::<M>(fmu_state) }?;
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
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::SetFMUstate, || format!("FMUstate={}", c_ptr(fmu_state)), body) }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to NULL; `*FMUstate == NULL` is a no-op.
///
/// # Safety
/// Pointer arguments must be valid as the FMI 2.0 standard describes.
pub unsafe fn free_fmu_state<M: CoSimModel>(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status {
    let body = |_inst: &mut Instance<M>| {
        // SAFETY: a non-NULL `FMUstate` is writable (forwarded contract).
        let slot = unsafe { out(fmu_state, "FMUstate") }?;
        if slot.is_null() {
            return Ok(fmi2Status_fmi2OK);
        }
        // SAFETY: `*slot` is NULL or a state handed out by an FMU (forwarded contract).
        unsafe { snapshot::<M>(*slot) }?;
        handle::disown(*slot as usize);
        // SAFETY: a live state (checked above) of which no reference is kept.
        unsafe { handle::free::<Snapshot<M>>(*slot, Snapshot::<M>::TAG) };
        *slot = null_mut();
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe { with_instance::<M>(c, Func::FreeFMUstate, || format!("FMUstate={}", c_ptr(fmu_state)), body) }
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
    let body = |_inst: &mut Instance<M>| {
        // SAFETY: a non-NULL `size` is writable (forwarded contract).
        let size = unsafe { out(size, "size") }?;
        // SAFETY: NULL or a state some FMU handed out (forwarded contract).
        let bytes = unsafe { snapshot::<M>(fmu_state) }?.encode().map_err(Failure::Usage)?;
        *size = bytes.len();
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe {
        with_instance::<M>(
            c,
            Func::SerializedFMUstateSize,
            || format!("FMUstate={}", c_ptr(fmu_state)),
            body,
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
    let body = |_inst: &mut Instance<M>| {
        // SAFETY: NULL or a state some FMU handed out (forwarded contract).
        let bytes = unsafe { snapshot::<M>(fmu_state) }?.encode().map_err(Failure::Usage)?;
        if size != bytes.len() {
            return usage(format!(
                "buffer size {size} does not match the serialized size {} (call fmi2SerializedFMUstateSize)",
                bytes.len()
            ));
        }
        // SAFETY: `serializedState` has `size` writable bytes (forwarded contract).
        let dest = unsafe { slice_mut(serialized_state, size, "serializedState") }?;
        for (d, s) in dest.iter_mut().zip(&bytes) {
            *d = *s as fmi2Byte;
        }
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe {
        with_instance::<M>(
            c,
            Func::SerializeFMUstate,
            || format!("FMUstate={}, size={size}", c_ptr(fmu_state)),
            body,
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
    let body = |_inst: &mut Instance<M>| {
        if size > MAX_SERIALIZED_SIZE {
            return usage(format!(
                        "cannot deserialize: size = {size} bytes exceeds the largest FMU state this FMU accepts ({MAX_SERIALIZED_SIZE} bytes)"
                    ));
        }
        // SAFETY: a non-NULL `FMUstate` is writable (forwarded contract).
        let slot = unsafe { out(fmu_state, "FMUstate") }?;
        // SAFETY: `serializedState` has `size` readable bytes (forwarded contract).
        let src = unsafe { slice(serialized_state, size, "serializedState") }?;
        let bytes: Vec<u8> = src.iter().map(|b| *b as u8).collect();
        let snap = Snapshot::<M>::decode(&bytes).map_err(|e| Failure::Usage(format!("cannot deserialize: {e}")))?;
        snap.validate()
            .map_err(|e| Failure::Usage(format!("cannot deserialize: invalid FMU state: {e}")))?;
        // SAFETY: as in `get_fmu_state`.
        unsafe { store(slot, snap, owner_of(c)) }?;
        Ok(fmi2Status_fmi2OK)
    };
    // SAFETY: `c` is NULL or a pointer some FMU handed out (forwarded contract).
    unsafe {
        with_instance::<M>(
            c,
            Func::DeSerializeFMUstate,
            || format!("size={size}, FMUstate={}", c_ptr(fmu_state)),
            body,
        )
    }
}
