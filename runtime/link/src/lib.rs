//! The link arguments every shipped FMU cdylib gets from its build script.
//!
//! - Only the standard's functions are exported: the shared linker version script of the
//!   runtime (`fmi2/exports.map`, `fmi3/exports.map`; the comment there says why it names
//!   symbols, and why it needs lld, Rust's default linker on x86_64 Linux).
//! - The library is marked NODELETE (`-z nodelete`): `dlclose` then leaves it mapped. On glibc
//!   older than 2.18 (the shipped binary's target is 2.17) Rust registers thread-local
//!   destructors as pthread-key destructors, which would run in unmapped code when a thread
//!   that called the FMU exits after the host unloaded it (rust-lang/rust#91979).
//!
//! Other targets than Linux keep rustc's own export list. `cargo fmu` checks both properties of
//! every binary it packages (`nm -D`, `readelf -d`).

use std::path::{Path, PathBuf};

/// The runtime's version scripts, one per standard.
#[derive(Clone, Copy, Debug)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    /// The version script of the standard, in the workspace.
    pub fn version_script(self) -> PathBuf {
        let file = match self {
            Standard::Fmi2 => "fmi2/exports.map",
            Standard::Fmi3 => "fmi3/exports.map",
        };
        workspace_root().join(file)
    }
}

/// The workspace root: this crate lives in `<root>/runtime/link`.
fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The `cargo::` lines of a shipped FMU cdylib of `standard` for a target OS `target_os`.
pub fn link_instructions(standard: Standard, target_os: &str) -> Vec<String> {
    let map = standard.version_script();
    let mut lines = vec![format!("cargo::rerun-if-changed={}", map.display())];
    if target_os == "linux" {
        lines.push(format!(
            "cargo::rustc-cdylib-link-arg=-Wl,--version-script={}",
            map.display()
        ));
        // rustc passes --no-undefined-version; a name of the map that is not linked in must
        // not fail the link.
        lines.push("cargo::rustc-cdylib-link-arg=-Wl,--undefined-version".to_owned());
        lines.push("cargo::rustc-cdylib-link-arg=-Wl,-z,nodelete".to_owned());
    }
    lines
}

/// Prints the link instructions of a shipped FMU cdylib of `standard`; call it from the
/// cdylib's build script.
pub fn ship_cdylib(standard: Standard) {
    let target_os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    for line in link_instructions(standard, &target_os) {
        println!("{line}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linux_gets_the_version_script_and_nodelete() {
        for standard in [Standard::Fmi2, Standard::Fmi3] {
            assert!(standard.version_script().is_file(), "{standard:?}");
            let lines = link_instructions(standard, "linux");
            assert_eq!(lines.len(), 4);
            assert!(lines[1].ends_with("exports.map"), "{}", lines[1]);
            assert!(lines.iter().any(|l| l.ends_with("-Wl,-z,nodelete")));
        }
        assert!(link_instructions(Standard::Fmi3, "linux")[1].contains("fmi3"));
    }

    #[test]
    fn other_targets_keep_rustcs_export_list() {
        assert_eq!(link_instructions(Standard::Fmi2, "macos").len(), 1);
    }
}
