//! WindDisturbance's `csv_file` is read with a bound whatever the path names (issue #22, item 1),
//! through the REAL built shared library: a FIFO without a writer, `/dev/stdin` on a pipe that stays
//! open, `/dev/zero` and a symlink to it are refused by `fmi2ExitInitializationMode` with fmi2Error
//! and a message, instead of blocking forever or reading until memory runs out.
//!
//! Each case runs in a child process (this test binary again, selecting [`child`]) under a 1 GiB
//! address-space limit; the parent kills it after a time bound and fails, so a regression shows as
//! a failed test, never as a hung or out-of-memory test run.
#![cfg(unix)]

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::*;

/// Set in the child: the `csv_file` value to initialise WindDisturbance with.
const CHILD_PATH: &str = "QFMU_CSV_CHILD_PATH";
/// How long a child may take: generous for a loaded machine, far below a hang.
const TIME_BOUND: Duration = Duration::from_secs(20);
/// The child's address-space limit [KiB] (`ulimit -v`): reading `/dev/zero` to its end exceeds it.
const ADDRESS_SPACE_KIB: u64 = 1 << 20;

/// The child's side: runs only when the parent set [`CHILD_PATH`] (otherwise it passes at once, as
/// `cargo test` runs it too). Exit initialisation must fail with a message saying why.
#[test]
fn child() {
    let Some(path) = std::env::var_os(CHILD_PATH) else {
        return;
    };
    let i = Fmu::new(WIND);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter_init(), OK);
    assert_eq!(i.set_string("csv_file", &path.to_string_lossy()), OK);
    assert_eq!(i.exit_init(), ERROR);
    let message = i.last_error();
    assert!(
        message.contains("'csv_file' = ") && message.contains("not a regular file"),
        "{message}"
    );
    println!("refused: {message}");
}

/// Runs [`child`] with `csv_file` = `path` (stdin a pipe kept open by the parent) and returns its
/// output; panics if it fails or does not finish within [`TIME_BOUND`].
fn run_child(path: &Path) -> String {
    let exe = std::env::current_exe().expect("the test binary");
    let script = format!("ulimit -v {ADDRESS_SPACE_KIB} && exec \"$0\" child --exact --nocapture --test-threads=1");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(script)
        .arg(&exe)
        .env(CHILD_PATH, path)
        .stdin(Stdio::piped()) // kept open, never written: /dev/stdin has no end
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn the child");
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait for the child") {
            break status;
        }
        if started.elapsed() > TIME_BOUND {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "csv_file = {}: fmi2ExitInitializationMode did not return within {TIME_BOUND:?}",
                path.display()
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut out = String::new();
    let mut err = String::new();
    let _ = child.stdout.take().map(|mut s| s.read_to_string(&mut out));
    let _ = child.stderr.take().map(|mut s| s.read_to_string(&mut err));
    assert!(
        status.success(),
        "csv_file = {}: the child failed ({status}):\n{out}\n{err}",
        path.display()
    );
    assert!(out.contains("refused: "), "the child did not run the case:\n{out}");
    out
}

/// A fresh directory for this test's files.
fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("qfmu-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

#[test]
fn a_fifo_without_a_writer_is_refused_without_blocking() {
    let fifo = scratch().join("fifo.csv");
    let _ = std::fs::remove_file(&fifo);
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    run_child(&fifo);
    std::fs::remove_file(&fifo).expect("remove the FIFO");
}

#[test]
fn stdin_on_an_open_pipe_is_refused_without_blocking() {
    run_child(Path::new("/dev/stdin"));
}

#[test]
fn endless_devices_are_refused_without_reading_them() {
    run_child(Path::new("/dev/zero"));
    run_child(Path::new("/dev/urandom"));
    let link = scratch().join("zero.csv");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink("/dev/zero", &link).expect("symlink");
    run_child(&link);
    std::fs::remove_file(&link).expect("remove the symlink");
}
