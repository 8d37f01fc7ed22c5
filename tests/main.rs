//! The integration tests, as one test binary: each module is a former
//! tests/*.rs crate (same name, same tests). One binary links the library
//! once (with LTO in release) instead of once per file, which was most of
//! the test compile time. `util` holds the shared helpers.
//!
//! Cargo.toml sets `autotests = false`, so a file in tests/ is compiled only
//! if it is a module here (or its own `[[test]]`, like tests/memory.rs, whose
//! counting global allocator must not see other tests' allocations). A new
//! test file: add `mod name;` below.
//!
//! Tests that need the shared recordings (../shared/data beside the repo) are
//! `#[ignore = "needs ../shared/data"]`: scripts/test.d/10-native.sh runs them
//! with `--include-ignored` when that folder exists.

mod util;

mod allan;
mod allan_stable32;
mod answer;
mod cli;
mod cli_recordings;
mod cli_spec;
mod closed_forms;
mod formats;
mod gait_recordings;
mod identities;
mod import_answers;
mod import_formats;
mod measurement;
mod reproduce_cli;
mod require;
mod spec_roundtrip;
mod statistics;
mod stats_scipy;
mod studies;
mod tilt_heading;
mod vertical_from_acc;

/// With `autotests = false`, a tests/*.rs file that is neither a module here
/// nor a `[[test]]` of its own would silently never be compiled: name it.
#[test]
fn every_test_file_is_compiled() {
    let main = include_str!("main.rs");
    let own_binaries = ["main", "memory"];
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "rs") {
            let stem = path.file_stem().unwrap().to_str().unwrap();
            assert!(
                own_binaries.contains(&stem) || main.contains(&format!("\nmod {stem};")),
                "{} is not compiled: add `mod {stem};` to tests/main.rs",
                path.display()
            );
        }
    }
}
