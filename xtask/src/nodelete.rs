//! Unload safety: a shipped binary is linked with `-z nodelete`, so that `dlclose` leaves it
//! mapped.
//!
//! Rust registers the destructors of its thread-locals with glibc's `__cxa_thread_atexit_impl`
//! where it exists (glibc 2.18 and later), which keeps the library loaded until every thread
//! that used it has exited. The binaries are built for glibc 2.17, which lacks it; Rust then
//! falls back to pthread-key destructors, and a host that unloads the FMU while a thread that
//! called into it still lives crashes when that thread exits, in code that is gone
//! (rust-lang/rust#91979). NODELETE makes the unload a no-op instead.

use std::ffi::OsStr;
use std::path::Path;

use crate::tools::run_tool;

/// Whether `readelf -d` output shows the NODELETE flag in `FLAGS_1`.
fn has_nodelete(readelf_dynamic: &str) -> bool {
    readelf_dynamic
        .lines()
        .filter(|line| line.contains("(FLAGS_1)"))
        .any(|line| line.split_whitespace().any(|word| word == "NODELETE"))
}

/// Checks that the binary at `so_path` is marked NODELETE.
pub fn check_nodelete(so_path: &Path) -> Result<(), String> {
    let args = [OsStr::new("-d"), OsStr::new("-W"), so_path.as_os_str()];
    if has_nodelete(&run_tool("readelf", &args)?) {
        return Ok(());
    }
    Err(format!(
        "{} is not linked with -z nodelete (readelf -d shows no NODELETE in FLAGS_1): a host \
         that unloads it while a thread that called it still runs would crash when that thread \
         exits (rust-lang/rust#91979). The crate's build.rs must pass \
         cargo::rustc-cdylib-link-arg=-Wl,-z,nodelete.",
        so_path.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_flags_1_of_readelf_output() {
        let marked = "\
 0x000000000000000e (SONAME)             Library soname: [libfmu_plant.so]
 0x000000000000001e (FLAGS)              BIND_NOW
 0x000000006ffffffb (FLAGS_1)            Flags: NOW NODELETE
";
        assert!(has_nodelete(marked));
        let unmarked = "\
 0x000000000000001e (FLAGS)              BIND_NOW
 0x000000006ffffffb (FLAGS_1)            Flags: NOW
 0x0000000000000001 (NEEDED)             Shared library: [libNODELETE.so]
";
        assert!(!has_nodelete(unmarked));
        assert!(!has_nodelete(""));
    }
}
