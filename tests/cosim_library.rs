//! Each FMU archive is unpacked and loaded once per process (src/cosim/library.rs, issue 25): the
//! same content under two paths is one entry, only what instantiating needs is unpacked, nothing is
//! left behind after `unload_all`, and the folders of dead processes are swept.
//! Needs `dist/` (`cargo build-fmu --platform linux64`).

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use quadrotor_fmu::cosim::library::{load, root, unload_all};
use quadrotor_fmu::cosim::slave::Slave;

fn dist(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("dist")
        .join(format!("{name}.fmu"))
}

/// Every file below `dir`, relative to it, sorted.
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_string_lossy().replace('\\', "/"));
            }
        }
    }
    out.sort();
    out
}

// One test: the cache is per process, so its steps must not interleave with another test's.
#[test]
fn archives_load_once_unpack_little_and_leave_nothing() {
    let plant = dist("QuadrotorAttitude");
    let first = load(&plant).expect("load");
    let again = load(&plant).expect("load again");
    assert!(Arc::ptr_eq(&first, &again), "the second load unpacked again");

    // The same bytes under another name: the same entry (keyed by content, not path).
    let copy = std::env::temp_dir().join(format!("copy-{}.fmu", std::process::id()));
    std::fs::copy(&plant, &copy).unwrap();
    assert!(Arc::ptr_eq(&first, &load(&copy).unwrap()));
    std::fs::remove_file(&copy).unwrap();

    // Only the model description and this platform's binary.
    let unpacked = first.archive_path().to_path_buf();
    let platform = if cfg!(windows) {
        "win64"
    } else if cfg!(target_os = "macos") {
        "darwin64"
    } else {
        "linux64"
    };
    assert_eq!(
        files(&unpacked),
        [
            format!("binaries/{platform}/QuadrotorAttitude{}", std::env::consts::DLL_SUFFIX),
            "modelDescription.xml".to_owned()
        ]
    );
    let process_folder = unpacked.parent().unwrap().to_path_buf();
    assert_eq!(process_folder, root().join(std::process::id().to_string()));

    // Instances of one loaded archive are independent: two at once, each freed on drop.
    let (a, b) = (Slave::load(&plant, "a").unwrap(), Slave::load(&plant, "b").unwrap());
    assert_eq!(a.outputs(), b.outputs());
    drop((a, b, first, again));

    // A dead process's folder (its lock held by nobody) is swept by the next load; a live one's
    // (locked, here by this test) is kept.
    unload_all();
    assert!(!process_folder.exists(), "unload_all left {}", process_folder.display());
    let dead = root().join("4000000001");
    let live = root().join("4000000002");
    for d in [&dead, &live] {
        std::fs::create_dir_all(d.join("abc")).unwrap();
        File::create(d.join(".lock")).unwrap();
    }
    let held = File::options().write(true).open(live.join(".lock")).unwrap();
    held.lock().unwrap();
    let _reloaded = load(&plant).unwrap();
    assert!(!dead.exists(), "the dead process's folder was not swept");
    assert!(live.exists(), "a live process's folder was swept");
    drop(held);
    drop(_reloaded);
    unload_all();
    std::fs::remove_dir_all(&live).unwrap();
}
