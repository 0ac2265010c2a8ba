//! `cargo fmu` (the workspace's xtask): builds the FMU cdylibs and writes `target/fmu/<id>.fmu`
//! (FMI 2.0) and `target/fmu/fmi3/<id>.fmu` (FMI 3.0).
//!
//! For each FMU of [`fmus::FMUS`], from its variable table (the one source of truth):
//! 1. write its `modelDescription.xml` and compare it with the committed one (a stale one is an
//!    error; `--update` rewrites it, to be reviewed and committed) ([`staleness`]);
//! 2. build the release cdylibs of each standard for glibc 2.17 with `cargo zigbuild`, so that
//!    the shipped `.so` loads on old Linux systems too, or with `--target-glibc host` a plain
//!    `cargo build` ([`build`]);
//! 3. check that the `.so` exports exactly its standard's functions ([`exports`]) and is marked
//!    NODELETE ([`nodelete`]), then strip it, its symbols and debug information kept in a
//!    separate debug file ([`strip`]);
//! 4. list the crates linked into it with their licenses ([`linked`], [`licenses`]);
//! 5. write the `.fmu`: `modelDescription.xml`, the binary, `documentation/index.html` and
//!    `documentation/licenses/license.txt`, reproducible byte for byte ([`archive`]).

mod archive;
mod build;
mod exports;
mod fmus;
mod layout;
mod licenses;
mod linked;
mod metadata;
mod nodelete;
mod options;
mod package;
mod staleness;
mod strip;
#[cfg(test)]
mod test_fixtures;
mod tools;

use std::process::ExitCode;

fn main() -> ExitCode {
    let options = match options::parse_options(std::env::args().skip(1)) {
        Ok(options) => options,
        Err(message) => {
            eprintln!("{message}");
            return ExitCode::from(2);
        }
    };
    match package::run(&options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cargo fmu: error: {message}");
            ExitCode::FAILURE
        }
    }
}
