//! Exports only the `fmi3*` functions from the cdylib: links it with the shared linker version
//! script `fmi3/exports.map` (see the comment there for why it names symbols, and why it needs
//! lld, Rust's default linker on x86_64 Linux). Other targets keep rustc's own export list.

use std::path::Path;

fn main() {
    let Some(manifest_dir) = std::env::var_os("CARGO_MANIFEST_DIR") else {
        panic!("cargo sets CARGO_MANIFEST_DIR for build scripts");
    };
    let map = Path::new(&manifest_dir).join("../../fmi3/exports.map");
    println!("cargo::rerun-if-changed={}", map.display());
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!(
            "cargo::rustc-cdylib-link-arg=-Wl,--version-script={}",
            map.display()
        );
        // rustc passes --no-undefined-version; a name of the map that is not linked in (yet)
        // must not fail the link.
        println!("cargo::rustc-cdylib-link-arg=-Wl,--undefined-version");
    }
}
