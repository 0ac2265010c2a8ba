//! The binutils programs the packager reads and strips the binaries with.

use std::ffi::OsStr;
use std::process::Command;

/// Runs `tool args...` and returns its standard output; an error says what failed and, when
/// the tool is missing, how to get it.
pub fn run_tool(tool: &str, args: &[&OsStr]) -> Result<String, String> {
    let output = Command::new(tool).args(args).output().map_err(|error| {
        format!(
            "cannot run {tool} ({error}): cargo fmu reads and strips the binaries with \
                 binutils (nm, readelf, objcopy); install it (Debian/Ubuntu: apt-get install \
                 binutils)"
        )
    })?;
    if !output.status.success() {
        let shown: Vec<_> = args.iter().map(|arg| arg.to_string_lossy()).collect();
        return Err(format!(
            "{tool} {} failed ({}): {}",
            shown.join(" "),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}
