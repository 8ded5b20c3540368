//! FMU states: in-memory snapshots (`fmi2GetFMUstate`/`fmi2SetFMUstate`/`fmi2FreeFMUstate`) and their
//! versioned byte format (`fmi2SerializeFMUstate`/`fmi2DeSerializeFMUstate`).
//!
//! Byte format, version 1 (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `b"RFMI2ST\0"` |
//! | 4 | format version (`u32`) |
//! | 2 + n | `MODEL_IDENTIFIER` (`u16` length + UTF-8) |
//! | 2 + n | `GUID` (`u16` length + UTF-8) |
//! | 8 | payload length (`u64`) |
//! | payload | postcard encoding of ([`RuntimeState`], model) |
//! | 4 | CRC-32 (IEEE) of everything before it |
//!
//! A blob that is larger than [`MAX_SERIALIZED_SIZE`], is truncated, has trailing bytes, fails the
//! checksum, or comes from another FMU (identifier/GUID) or format version is rejected with a message
//! saying which. The checksum guards against accidents, not against a crafted blob: a decoded state
//! must also pass [`Snapshot::validate`] — the runtime's invariants, the table's bounds and the
//! model's own [`CoSimModel::validate_state`] — before it may replace anything.

use fmi_sys::fmi2::{fmi2Status_fmi2Error, fmi2Status_fmi2OK};

use super::contract::{CoSimModel, Restored};
use super::instance::{fnv1a, RuntimeState};
use super::state::Phase;
use super::values::check_values;

/// The largest serialized FMU state `fmi2DeSerializeFMUstate` accepts (1 MiB). This runtime's
/// states are a few kilobytes; the cap bounds what a blob can make the FMU allocate.
pub const MAX_SERIALIZED_SIZE: usize = 1 << 20;

/// First bytes of every serialized FMU state of this runtime.
pub const MAGIC: &[u8; 8] = b"RFMI2ST\0";
/// Current version of the byte format.
pub const FORMAT_VERSION: u32 = 1;

/// A saved FMU state: runtime bookkeeping plus a clone of the model.
pub struct Snapshot<M: CoSimModel> {
    /// State machine, time, experiment at the moment of saving.
    pub rt: RuntimeState,
    /// The model value at the moment of saving.
    pub model: M,
}

impl<M: CoSimModel> Snapshot<M> {
    /// The cookie of a live FMU state of model `M` (see [`super::handle`]).
    pub const TAG: u64 = fnv1a(M::GUID.as_bytes()) ^ 0x464d_5553_5441_5445; // "FMUSTATE"

    /// A snapshot of `rt` and `model`.
    pub fn new(rt: RuntimeState, model: M) -> Self {
        Snapshot { rt, model }
    }

    /// Encodes this snapshot in the versioned byte format.
    pub fn encode(&self) -> Result<Vec<u8>, String> {
        let payload = postcard::to_allocvec(&(&self.rt, &self.model))
            .map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
        let mut out = Vec::with_capacity(payload.len() + 64);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        put_str(&mut out, M::MODEL_IDENTIFIER)?;
        put_str(&mut out, M::GUID)?;
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        let crc = crc32fast::hash(&out);
        out.extend_from_slice(&crc.to_le_bytes());
        Ok(out)
    }

    /// Decodes a blob written by [`Snapshot::encode`] for the same model.
    pub fn decode(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader { bytes, pos: 0 };
        if r.take(MAGIC.len()).ok() != Some(&MAGIC[..]) {
            return Err("not a serialized FMU state of this runtime (bad magic bytes)".into());
        }
        let version = u32::from_le_bytes(r.array()?);
        let identifier = r.string()?;
        let guid = r.string()?;
        let payload_len = u64::from_le_bytes(r.array()?);
        let expected_total = (r.pos as u64)
            .checked_add(payload_len)
            .and_then(|n| n.checked_add(4))
            .ok_or("corrupted FMU state: payload length overflows")?;
        if expected_total != bytes.len() as u64 {
            return Err(format!(
                "truncated or padded FMU state: header announces {expected_total} bytes, got {}",
                bytes.len()
            ));
        }
        let body_end = bytes.len() - 4;
        let stored_crc = u32::from_le_bytes(bytes[body_end..].try_into().map_err(|_| "truncated FMU state")?);
        let crc = crc32fast::hash(&bytes[..body_end]);
        if crc != stored_crc {
            return Err(format!(
                "corrupted FMU state: checksum {crc:#010x} does not match stored {stored_crc:#010x}"
            ));
        }
        if version != FORMAT_VERSION {
            return Err(format!(
                "FMU state format version {version} is not supported (expected {FORMAT_VERSION})"
            ));
        }
        if identifier != M::MODEL_IDENTIFIER || guid != M::GUID {
            return Err(format!(
                "FMU state belongs to another FMU: '{identifier}' GUID {guid}, expected '{}' GUID {}",
                M::MODEL_IDENTIFIER,
                M::GUID
            ));
        }
        let payload = &bytes[r.pos..body_end];
        let ((rt, model), rest): ((RuntimeState, M), &[u8]) =
            postcard::take_from_bytes(payload).map_err(|e| format!("corrupted FMU state payload: {e}"))?;
        if !rest.is_empty() {
            return Err(format!(
                "corrupted FMU state payload: {} unexpected trailing bytes",
                rest.len()
            ));
        }
        Ok(Snapshot::new(rt, model))
    }

    /// Checks a decoded snapshot before it may replace anything: the runtime state is one this
    /// runtime can be in (not `Fatal`, finite times in order, a valid step status), every variable of
    /// the table holds what a master could have set ([`check_values`]), and the model accepts its own value
    /// ([`CoSimModel::validate_state`]). `Err` names the offending field.
    pub fn validate(&self) -> Result<(), String> {
        let rt = &self.rt;
        if rt.phase == Phase::Fatal {
            return Err("runtime state: phase Fatal cannot be restored".into());
        }
        if !rt.start_time.is_finite() {
            return Err(format!("runtime state: startTime = {} is not finite", rt.start_time));
        }
        if !(rt.time.is_finite() && rt.time >= rt.start_time) {
            return Err(format!(
                "runtime state: time = {} must be finite and >= startTime = {}",
                rt.time, rt.start_time
            ));
        }
        if let Some(stop) = rt.stop_time {
            if !(stop.is_finite() && stop >= rt.start_time) {
                return Err(format!(
                    "runtime state: stopTime = {stop} must be finite and >= startTime = {}",
                    rt.start_time
                ));
            }
        }
        if !(fmi2Status_fmi2OK..=fmi2Status_fmi2Error).contains(&rt.last_step_status) {
            return Err(format!(
                "runtime state: last fmi2DoStep status {} is not one fmi2DoStep returns",
                rt.last_step_status
            ));
        }
        let restored = Restored {
            initialized: matches!(rt.phase, Phase::StepComplete | Phase::StepFailed | Phase::StepCanceled),
            outputs_current: !rt.outputs_stale,
        };
        check_values(&self.model, restored.outputs_current).map_err(|e| format!("variables: {e}"))?;
        self.model.validate_state(restored)
    }
}

fn put_str(out: &mut Vec<u8>, s: &str) -> Result<(), String> {
    let len = u16::try_from(s.len()).map_err(|_| format!("string too long: {s:?}"))?;
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(s.as_bytes());
    Ok(())
}

/// Bounds-checked cursor over the header.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|e| *e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "truncated FMU state: header needs {} more bytes at offset {}",
                    n, self.pos
                )
            })?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let s = self.take(N)?;
        s.try_into().map_err(|_| "truncated FMU state".to_owned())
    }

    fn string(&mut self) -> Result<String, String> {
        let len = u16::from_le_bytes(self.array()?) as usize;
        let s = self.take(len)?;
        String::from_utf8(s.to_vec()).map_err(|_| "corrupted FMU state: header string is not UTF-8".to_owned())
    }
}
