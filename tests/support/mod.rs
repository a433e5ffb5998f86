//! What the integration tests share: the shipped worlds, and running `nfnav`.
#![allow(dead_code)] // each test binary uses its own part

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::world::World;

/// A file of the repository.
pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A shipped world, `worlds/NAME.ron`.
pub fn world(name: &str) -> World {
    World::load(&repo(&format!("worlds/{name}.ron"))).unwrap()
}

/// A world from RON text (panics with the error if it is not valid).
pub fn world_from(text: &str) -> World {
    World::from_ron(text, "test.ron".as_ref()).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs `nfnav` with `args`, feeding `stdin`: (success, stdout, stderr).
pub fn nfnav(args: &[&str], stdin: &str) -> (bool, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_nfnav"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A command that fails early (bad arguments) may exit before reading its input: a broken
    // pipe here is part of that outcome, not a test failure.
    let _ = child.stdin.take().unwrap().write_all(stdin.as_bytes());
    let out = child.wait_with_output().unwrap();
    (out.status.success(), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}
