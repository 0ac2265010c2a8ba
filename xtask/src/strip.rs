//! The shipped binary is stripped of its symbol table and debug information; they go to a
//! separate debug file (`objcopy --only-keep-debug`) that the binary names in its
//! `.gnu_debuglink` section, so that debuggers and profilers given the file still see function
//! names and source lines. The exported functions stay in the dynamic symbol table either way.

use std::ffi::OsStr;
use std::fs;
use std::path::Path;

use crate::tools::run_tool;

/// Writes the debug file of the binary at `so_path` to `debug_path` and returns the stripped
/// binary, which names `debug_path`'s file name in its debug link.
pub fn strip(so_path: &Path, debug_path: &Path) -> Result<Vec<u8>, String> {
    if let Some(dir) = debug_path.parent() {
        fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    run_tool(
        "objcopy",
        &[
            OsStr::new("--only-keep-debug"),
            so_path.as_os_str(),
            debug_path.as_os_str(),
        ],
    )?;
    let stripped = debug_path.with_extension("stripped.partial");
    let mut link = OsStr::new("--add-gnu-debuglink=").to_os_string();
    link.push(debug_path);
    let result = run_tool(
        "objcopy",
        &[
            OsStr::new("--strip-all"),
            &link,
            so_path.as_os_str(),
            stripped.as_os_str(),
        ],
    )
    .and_then(|_| {
        fs::read(&stripped).map_err(|e| format!("cannot read {}: {e}", stripped.display()))
    });
    let _ = fs::remove_file(&stripped);
    result
}
