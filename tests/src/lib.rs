//! Support for the end-to-end tests in `tests/`: locating the real `dammp` binary that
//! `cargo test --workspace` builds alongside the test executables.

use std::path::PathBuf;
use std::process::Command;

/// Path of the `dammp` binary in the same target directory as the running test
/// (`target/<profile>/deps/<test>` -> `target/<profile>/dammp`).
pub fn dammp_bin() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let profile_dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("test executable lives in target/<profile>/deps");
    let bin = profile_dir.join(format!("dammp{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.is_file(),
        "{} is missing: run the tests with `cargo test --workspace`, which builds it",
        bin.display()
    );
    bin
}

/// Runs `dammp` with `args`; returns the exit code and standard output.
pub fn run_dammp(args: &[&str]) -> (i32, String) {
    let out = Command::new(dammp_bin())
        .args(args)
        .output()
        .expect("dammp starts");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("utf-8 output"),
    )
}

pub mod server;
