//! Exports only the `fmi2*` functions from the cdylib: links it with the shared linker version
//! script `fmi2/exports.map` (see the comment there for why it names symbols, and why it needs
//! lld, Rust's default linker on x86_64 Linux). Other targets keep rustc's own export list.
//!
//! Also marks the library NODELETE (`-z nodelete`): `dlclose` then leaves it mapped. On glibc
//! older than 2.18 (the shipped binary's target is 2.17) Rust registers thread-local
//! destructors as pthread-key destructors, which would run in unmapped code when a thread that
//! called the FMU exits after the host unloaded it (rust-lang/rust#91979).

use std::path::Path;

fn main() {
    let Some(manifest_dir) = std::env::var_os("CARGO_MANIFEST_DIR") else {
        panic!("cargo sets CARGO_MANIFEST_DIR for build scripts");
    };
    let map = Path::new(&manifest_dir).join("../fmi2/exports.map");
    println!("cargo::rerun-if-changed={}", map.display());
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!(
            "cargo::rustc-cdylib-link-arg=-Wl,--version-script={}",
            map.display()
        );
        // rustc passes --no-undefined-version; a name of the map that is not linked in (yet)
        // must not fail the link.
        println!("cargo::rustc-cdylib-link-arg=-Wl,--undefined-version");
        println!("cargo::rustc-cdylib-link-arg=-Wl,-z,nodelete");
    }
}
