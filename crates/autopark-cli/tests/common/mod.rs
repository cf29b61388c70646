//! Helpers shared by the CLI tests: run the binary, find shipped files, check failures.
#![allow(dead_code)] // each test binary uses its own subset

pub mod broker;
pub mod browser;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A path relative to the repository root.
pub fn repo(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel)
}

/// Runs the `autopark` binary with `args`.
pub fn autopark(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_autopark"))
        .args(args)
        .output()
        .expect("the autopark binary runs")
}

/// A fresh scratch directory for one test.
pub fn tmp(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Asserts a non-zero exit whose stderr names `needle` and shows no panic.
pub fn fails_naming(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "expected failure, stderr: {err}");
    assert!(err.contains(needle), "stderr should name `{needle}`: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
}

/// Whether `p` starts with the PNG signature.
pub fn is_png(p: &Path) -> bool {
    std::fs::read(p).is_ok_and(|b| b.starts_with(b"\x89PNG\r\n\x1a\n"))
}
