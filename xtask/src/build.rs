//! Building the FMU cdylibs (both standards in one cargo build): the release build for an old glibc with
//! `cargo zigbuild` (found on PATH or in the project's `.venv`), or a plain host `cargo build`.

use std::ffi::OsString;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::layout::Layout;
use crate::options::Options;

/// The host triple, and so the target of the glibc-versioned build and of the license list.
pub const TRIPLE: &str = "x86_64-unknown-linux-gnu";

/// The directory the `.so` files of a build land in.
pub fn so_dir(layout: &Layout, options: &Options) -> PathBuf {
    let target = &layout.target;
    match &options.target_glibc {
        None => target.join("release"),
        Some(_) => target.join(TRIPLE).join("release"),
    }
}

/// The build command of `packages` (not yet checked for cargo-zigbuild, see [`zigbuild_path`]).
///
/// The zigbuild runs from the target directory with `--manifest-path`: zig prints its include
/// directories relative to the working directory when they lie below it, and cargo-zigbuild
/// hands those to bindgen (fmi-sys' build script), which runs elsewhere and then cannot find
/// `stddef.h`. With zig in `<root>/.venv`, the workspace root is such a directory; the target
/// directory is not.
pub fn build_command(layout: &Layout, options: &Options, packages: &[&str]) -> Command {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(&cargo);
    match &options.target_glibc {
        None => {
            command.current_dir(&layout.root);
            command.arg("build");
        }
        Some(version) => {
            command.current_dir(&layout.target);
            command.args(["zigbuild", "--target", &format!("{TRIPLE}.{version}")]);
            command.arg("--manifest-path");
            command.arg(layout.root.join("Cargo.toml"));
        }
    }
    command.args(["--release", "--lib"]);
    for package in packages {
        command.args(["-p", package]);
    }
    command
}

/// The PATH under which `cargo zigbuild` works: the current one, or the current one with the
/// project's `.venv/bin` (where scripts/setup.sh installs cargo-zigbuild and, as the Python
/// package ziglang, zig) in front. An error says how to get it.
fn zigbuild_path(layout: &Layout, version: &str) -> Result<OsString, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let current = std::env::var_os("PATH").unwrap_or_default();
    let venv_bin = layout.root.join(".venv").join("bin");
    let mut candidates = vec![current.clone()];
    let mut dirs = vec![venv_bin.clone()];
    dirs.extend(std::env::split_paths(&current));
    if let Ok(joined) = std::env::join_paths(dirs) {
        candidates.push(joined);
    }
    for path in candidates {
        let works = Command::new(&cargo)
            .args(["zigbuild", "--help"])
            .env("PATH", &path)
            .output()
            .is_ok_and(|output| output.status.success());
        // cargo-zigbuild finds zig as `zig` on PATH or as `python3 -m ziglang`.
        let zig = ["zig", "python3"].iter().any(|tool| {
            let mut probe = Command::new(tool);
            if *tool == "zig" {
                probe.arg("version");
            } else {
                probe.args(["-m", "ziglang", "version"]);
            }
            probe
                .env("PATH", &path)
                .output()
                .is_ok_and(|output| output.status.success())
        });
        if works && zig {
            return Ok(path);
        }
    }
    Err(format!(
        "building the .so for glibc {version} needs cargo-zigbuild and zig, found neither on \
         PATH nor in {}: run `bash scripts/setup.sh main` (it installs both from PyPI into .venv, \
         requirements.txt), or `cargo install --locked cargo-zigbuild` plus `pip \
         install ziglang`; or build for this machine's glibc only with `cargo fmu \
         --target-glibc host`",
        venv_bin.display()
    ))
}

/// Builds the cdylibs `packages`; returns the directory of their `.so` files.
pub fn build(layout: &Layout, options: &Options, packages: &[&str]) -> Result<PathBuf, String> {
    let mut command = build_command(layout, options, packages);
    if let Some(version) = &options.target_glibc {
        command.env("PATH", zigbuild_path(layout, version)?);
        create_dir(&layout.target)?;
    }
    eprintln!("cargo fmu: {command:?}");
    let status = command
        .status()
        .map_err(|e| format!("cannot run {command:?}: {e}"))?;
    if !status.success() {
        return Err(format!(
            "building the cdylibs {packages:?} failed ({status})"
        ));
    }
    Ok(so_dir(layout, options))
}

fn create_dir(dir: &Path) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::parse_options;

    fn args_of(command: &Command) -> Vec<String> {
        command
            .get_args()
            .map(|a| a.to_string_lossy().into_owned())
            .collect()
    }

    const FMI2_PACKAGES: [&str; 2] = ["fmu_plant", "fmu_controller"];

    #[test]
    fn build_command_is_the_glibc_2_17_release_build_of_the_cdylibs() -> Result<(), String> {
        let layout = Layout::of_this_workspace();
        let options = parse_options(Vec::new())?;
        let command = build_command(&layout, &options, &FMI2_PACKAGES);
        let manifest = layout
            .root
            .join("Cargo.toml")
            .to_string_lossy()
            .into_owned();
        assert_eq!(
            args_of(&command),
            [
                "zigbuild",
                "--target",
                "x86_64-unknown-linux-gnu.2.17",
                "--manifest-path",
                manifest.as_str(),
                "--release",
                "--lib",
                "-p",
                "fmu_plant",
                "-p",
                "fmu_controller"
            ]
        );
        // not from the workspace root: see build_command
        assert_eq!(command.get_current_dir(), Some(layout.target.as_path()));
        assert_eq!(
            so_dir(&layout, &options),
            layout
                .target
                .join("x86_64-unknown-linux-gnu")
                .join("release")
        );
        assert!(layout.root.join("Cargo.toml").exists());
        Ok(())
    }

    #[test]
    fn host_build_command_is_the_plain_release_build() -> Result<(), String> {
        let layout = Layout::of_this_workspace();
        let options = parse_options(["--target-glibc".to_owned(), "host".to_owned()])?;
        let command = build_command(&layout, &options, &FMI2_PACKAGES);
        assert_eq!(
            args_of(&command),
            [
                "build",
                "--release",
                "--lib",
                "-p",
                "fmu_plant",
                "-p",
                "fmu_controller"
            ]
        );
        assert_eq!(command.get_current_dir(), Some(layout.root.as_path()));
        assert_eq!(so_dir(&layout, &options), layout.target.join("release"));
        Ok(())
    }
}
