//! What the workspace's tests share. One locator for the repository and its golden data, so that
//! every reader looks in the same place and a clone of the repository is all a test needs; and
//! one counting allocator for the tests that prove a hot path allocates nothing
//! ([`CountingAllocator`]).

mod allocations;

pub use allocations::{allocations_during, allocations_on_this_thread, CountingAllocator};

use std::path::{Path, PathBuf};

/// The environment variable that points the golden-data readers at another folder holding the
/// same files (the Python readers honour it too: `cosim.results.golden_dir`).
pub const GOLDEN_DIR_VARIABLE: &str = "FMU_GOLDEN_DIR";

/// The root of the repository (the folder of the workspace's `Cargo.toml`).
pub fn repo_root() -> PathBuf {
    // This crate sits at `<repo>/tests/support`; Cargo gives its folder as an absolute path, so
    // both parents exist (the fallback only keeps this free of a panic).
    let manifest_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest_dir
        .parent()
        .and_then(Path::parent)
        .map_or_else(|| manifest_dir.join("../.."), Path::to_path_buf)
}

/// The folder of the golden data: `$FMU_GOLDEN_DIR` when it is set (and not empty), else
/// `<repo>/tests/golden` (see its README for provenance and tolerances).
pub fn golden_dir() -> PathBuf {
    match std::env::var_os(GOLDEN_DIR_VARIABLE) {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => repo_root().join("tests").join("golden"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_repository_root_holds_the_workspace_manifest_and_this_crate() {
        let root = repo_root();
        let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap_or_default();
        assert!(manifest.contains("[workspace]"), "{}", root.display());
        assert!(root.join("tests/support/src/lib.rs").is_file());
        assert!(root
            .components()
            .all(|c| c != std::path::Component::ParentDir));
    }

    #[test]
    fn the_default_golden_folder_is_the_committed_one() {
        // Only meaningful when the variable is not set for this test run.
        if std::env::var_os(GOLDEN_DIR_VARIABLE).is_none() {
            let dir = golden_dir();
            assert_eq!(dir, repo_root().join("tests/golden"));
            assert!(dir.join("README.md").is_file(), "{}", dir.display());
        }
    }
}
