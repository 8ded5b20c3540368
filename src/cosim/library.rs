//! The FMU archives this process has loaded: each unpacked and loaded once, however many runs and
//! threads instantiate it (issue 25). Keyed by the archive's content digest (SHA-256), so the same
//! archive under two paths is one entry and a rebuilt archive at the same path is a new one.
//!
//! Only what instantiating needs is unpacked — `modelDescription.xml`, this platform's binaries and
//! `resources/` — into one folder per process under [`root`], `<temp>/quadrotor-fmu-loaded/<pid>`,
//! which the process holds locked. [`unload_all`] unloads every library and deletes the folder
//! (Rust statics are never dropped at exit: the main command, `batch` and the bindings call it); a
//! folder whose lock nobody holds belongs to a process that died, and the next process to load an
//! FMU sweeps it.

use std::collections::HashMap;
use std::ffi::CString;
use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::SystemTime;

use fmi::fmi2::binding::{self, fmi2Component, fmi2Status, Fmi2Binding};
use fmi::fmi2::import::Fmi2Import;
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;
use sha2::{Digest, Sha256};

use super::structure::output_dependencies;
use super::CosimError;

/// The type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
    Other,
}

/// What the master needs to know of one variable.
#[derive(Debug, Clone)]
pub struct VarInfo {
    pub value_reference: u32,
    pub kind: Kind,
    pub causality: Causality,
    /// Declared start value of a Real variable.
    pub start: Option<f64>,
    /// Position in `<ModelVariables>`, 1-based (the `index` of `<ModelStructure>`).
    pub index: usize,
}

/// `fmi2SetReal` / `fmi2GetReal` / `fmi2DoStep` of a loaded library.
pub type SetReal = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const f64) -> fmi2Status;
pub type GetReal = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut f64) -> fmi2Status;
pub type DoStep = unsafe extern "C" fn(fmi2Component, f64, f64, binding::fmi2Boolean) -> fmi2Status;

/// One unpacked and loaded FMU archive, shared by every instance made from it. Dropping the last
/// reference unloads the library, then deletes the unpacked files (field order).
pub struct Loaded {
    pub binding: Fmi2Binding,
    /// The per-step calls, resolved once from `binding`'s library.
    pub set_real: SetReal,
    pub get_real: GetReal,
    pub do_step: DoStep,
    pub import: Fmi2Import,
    pub vars: HashMap<String, VarInfo>,
    /// Output value reference → the value references of the inputs it depends on (`None`: every
    /// input), from `<ModelStructure><Outputs>` ([`super::structure`]).
    pub output_dependencies: HashMap<u32, Option<Vec<u32>>>,
    /// `fmi2Instantiate`'s GUID and resource location.
    pub guid: CString,
    pub resources: CString,
}

/// The archive `path` loaded, from this process's cache if its content was loaded before.
pub fn load(path: &Path) -> Result<Arc<Loaded>, CosimError> {
    let io = |source| CosimError::Io {
        path: path.display().to_string(),
        source,
    };
    let stamp = Stamp::of(path).map_err(io)?;
    let mut cache = cache().lock().unwrap_or_else(|e| e.into_inner());
    let digest = match cache.digests.get(&stamp) {
        Some(d) => *d,
        None => {
            let d = digest(path).map_err(io)?;
            cache.digests.insert(stamp, d);
            d
        }
    };
    if let Some(loaded) = cache.loaded.get(&digest) {
        return Ok(Arc::clone(loaded));
    }
    // Under the lock: another thread asking for the same archive waits and then finds it loaded.
    let loaded = Arc::new(unpack_and_load(path, &digest, &mut cache)?);
    cache.loaded.insert(digest, Arc::clone(&loaded));
    Ok(loaded)
}

/// Unloads every FMU library this process loaded and deletes their unpacked files (instances still
/// alive keep theirs until they are dropped). Call it when done: statics are not dropped at exit.
pub fn unload_all() {
    let mut cache = cache().lock().unwrap_or_else(|e| e.into_inner());
    cache.loaded.clear();
    cache.digests.clear();
    if let Some(folder) = cache.folder.take() {
        drop(folder.lock);
        let _ = std::fs::remove_dir_all(&folder.path);
    }
}

/// This process's folder under [`root`] (made and locked on first use, the folders of dead
/// processes swept then): where it unpacks FMUs, and where a caller may keep files that should go
/// with them (the Dask workers' copies of a campaign's archives), deleted by [`unload_all`].
pub fn process_dir() -> std::io::Result<PathBuf> {
    let mut cache = cache().lock().unwrap_or_else(|e| e.into_inner());
    process_folder(&mut cache)
}

/// `<temp>/quadrotor-fmu-loaded`: one folder per process below it.
pub fn root() -> PathBuf {
    std::env::temp_dir().join("quadrotor-fmu-loaded")
}

/// SHA-256 of an archive's bytes.
type Sha = [u8; 32];

/// A file's identity without reading it: path, length and modification time. A digest is computed
/// once per stamp, so a run costs one `stat` per FMU, not a read of the archive.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct Stamp {
    path: PathBuf,
    len: u64,
    modified: Option<SystemTime>,
}

impl Stamp {
    fn of(path: &Path) -> std::io::Result<Stamp> {
        let meta = std::fs::metadata(path)?;
        Ok(Stamp {
            path: std::path::absolute(path)?,
            len: meta.len(),
            modified: meta.modified().ok(),
        })
    }
}

/// This process's folder and the lock that says it is alive.
struct Folder {
    path: PathBuf,
    lock: File,
}

#[derive(Default)]
struct Cache {
    digests: HashMap<Stamp, Sha>,
    loaded: HashMap<Sha, Arc<Loaded>>,
    folder: Option<Folder>,
}

fn cache() -> &'static Mutex<Cache> {
    static CACHE: OnceLock<Mutex<Cache>> = OnceLock::new();
    CACHE.get_or_init(Default::default)
}

fn digest(path: &Path) -> std::io::Result<Sha> {
    let mut file = File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            break;
        }
        hasher.update(&buf[..n]);
    }
    Ok(hasher.finalize().into())
}

/// This process's folder under [`root`], made (and the folders of dead processes swept) on first use.
fn process_folder(cache: &mut Cache) -> std::io::Result<PathBuf> {
    if let Some(folder) = &cache.folder {
        return Ok(folder.path.clone());
    }
    let root = root();
    std::fs::create_dir_all(&root)?;
    sweep(&root);
    let path = root.join(std::process::id().to_string());
    std::fs::create_dir_all(&path)?;
    let lock = File::create(path.join(".lock"))?;
    lock.lock()?;
    cache.folder = Some(Folder {
        path: path.clone(),
        lock,
    });
    Ok(path)
}

/// Deletes the folders under `root` whose lock no process holds (their process died without
/// [`unload_all`]). A folder being set up has no lock file yet and is left alone.
fn sweep(root: &Path) {
    let Ok(entries) = std::fs::read_dir(root) else {
        return;
    };
    for entry in entries.flatten() {
        let dir = entry.path();
        let Ok(lock) = File::options().read(true).write(true).open(dir.join(".lock")) else {
            continue;
        };
        if lock.try_lock().is_ok() {
            drop(lock);
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}

/// Whether the archive entry `name` is needed before this platform's binary: the model description
/// and the resources the FMU may read.
fn described(name: &str) -> bool {
    name == "modelDescription.xml" || name.starts_with("resources/")
}

/// Whether the archive entry `name` lies in the folder `folder` (e.g. `binaries/linux64`).
fn within(name: &str, folder: &str) -> bool {
    name.strip_prefix(folder).is_some_and(|rest| rest.starts_with('/'))
}

/// Extracts the files of the archive at `path` whose names `keep` into `dir`; an entry that would
/// leave `dir` is an error.
fn extract(
    archive: &mut zip::ZipArchive<File>,
    path: &Path,
    dir: &Path,
    keep: impl Fn(&str) -> bool,
) -> Result<(), CosimError> {
    let shown = || path.display().to_string();
    let io = |source| CosimError::Io { path: shown(), source };
    for k in 0..archive.len() {
        let mut entry = archive.by_index(k).map_err(|e| CosimError::Load {
            path: shown(),
            source: fmi::Error::from(e),
        })?;
        let Some(relative) = entry.enclosed_name() else {
            return Err(CosimError::Description {
                path: shown(),
                message: format!("archive entry {:?} leaves the archive", entry.name()),
            });
        };
        if entry.is_dir() || !keep(&relative.to_string_lossy().replace('\\', "/")) {
            continue;
        }
        let target = dir.join(&relative);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(io)?;
        }
        let mut out = File::create(&target).map_err(io)?;
        std::io::copy(&mut entry, &mut out).map_err(io)?;
    }
    Ok(())
}

fn unpack_and_load(path: &Path, digest: &Sha, cache: &mut Cache) -> Result<Loaded, CosimError> {
    let shown = || path.display().to_string();
    let load_err = |source| CosimError::Load { path: shown(), source };
    let io = |source| CosimError::Io { path: shown(), source };
    let description = |message| CosimError::Description { path: shown(), message };
    let folder = process_folder(cache).map_err(io)?;
    let hex: String = digest[..8].iter().map(|b| format!("{b:02x}")).collect();
    let dir = tempfile::Builder::new()
        .prefix(&format!("{hex}-"))
        .tempdir_in(&folder)
        .map_err(io)?;
    let mut archive = zip::ZipArchive::new(File::open(path).map_err(io)?).map_err(|e| load_err(fmi::Error::from(e)))?;
    extract(&mut archive, path, dir.path(), described)?;
    let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml")).map_err(io)?;
    let import = Fmi2Import::new(dir, &xml).map_err(load_err)?;
    let vars = variables(&import);
    let output_dependencies = dependencies_by_vr(&import, &xml).map_err(description)?;
    let model_identifier = match &import.model_description().co_simulation {
        Some(cs) => cs.model_identifier.clone(),
        None => return Err(load_err(fmi::Error::UnsupportedFmuType("CoSimulation".to_owned()))),
    };
    // This platform's binaries: the folder the `fmi` crate loads the library from.
    let library = import.shared_lib_path(&model_identifier).map_err(load_err)?;
    let binaries = library
        .parent()
        .map(|p| p.to_string_lossy().replace('\\', "/"))
        .unwrap_or_default();
    extract(&mut archive, path, import.archive_path(), |name| {
        within(name, &binaries)
    })?;
    let binding = import.binding(&model_identifier).map_err(load_err)?;
    let set_real = symbol(&binding.fmi2SetReal, "fmi2SetReal").map_err(description)?;
    let get_real = symbol(&binding.fmi2GetReal, "fmi2GetReal").map_err(description)?;
    let do_step = symbol(&binding.fmi2DoStep, "fmi2DoStep").map_err(description)?;
    let c_string =
        |s: String| CString::new(s).map_err(|_| description("a NUL byte in the GUID or resource path".into()));
    let guid = c_string(import.model_description().guid.clone())?;
    let resources = c_string(import.canonical_resource_path_string())?;
    Ok(Loaded {
        binding,
        set_real,
        get_real,
        do_step,
        import,
        vars,
        output_dependencies,
        guid,
        resources,
    })
}

/// The variables of `import`'s model description by name.
fn variables(import: &Fmi2Import) -> HashMap<String, VarInfo> {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let (kind, start) = match &v.elem {
                ScalarVariableElement::Real(r) => (Kind::Real, r.start),
                ScalarVariableElement::Integer(_) => (Kind::Integer, None),
                ScalarVariableElement::Boolean(_) => (Kind::Boolean, None),
                ScalarVariableElement::String => (Kind::String, None),
                _ => (Kind::Other, None),
            };
            let info = VarInfo {
                value_reference: v.value_reference,
                kind,
                causality: v.causality.clone(),
                start,
                index: i + 1,
            };
            (v.name.clone(), info)
        })
        .collect()
}

/// The function pointer `name` of a loaded library, or why it is missing.
fn symbol<F: Copy, E: std::fmt::Display>(loaded: &Result<F, E>, name: &str) -> Result<F, String> {
    loaded.as_ref().copied().map_err(|e| format!("{name}: {e}"))
}

/// [`output_dependencies`] of the model description `xml`, by value reference.
fn dependencies_by_vr(import: &Fmi2Import, xml: &str) -> Result<HashMap<u32, Option<Vec<u32>>>, String> {
    let vars = &import.model_description().model_variables.variables;
    let vr = |index: usize| {
        vars.get(index - 1)
            .map(|v| v.value_reference)
            .ok_or_else(|| format!("ModelStructure names variable {index}, but there are {}", vars.len()))
    };
    output_dependencies(xml)?
        .into_iter()
        .map(|(output, deps)| {
            let deps = deps
                .map(|d| d.into_iter().map(vr).collect::<Result<Vec<_>, _>>())
                .transpose()?;
            Ok((vr(output)?, deps))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_description_this_platforms_binaries_and_resources_are_unpacked() {
        for (name, described_, in_linux64) in [
            ("modelDescription.xml", true, false),
            ("resources/table.csv", true, false),
            ("binaries/linux64/Plant.so", false, true),
            ("binaries/linux64x/Plant.so", false, false),
            ("binaries/win64/Plant.dll", false, false),
            ("documentation/index.html", false, false),
            ("sources/model.c", false, false),
        ] {
            assert_eq!(described(name), described_, "{name}");
            assert_eq!(within(name, "binaries/linux64"), in_linux64, "{name}");
        }
    }
}
