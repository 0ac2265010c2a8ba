//! The command line of `cargo fmu`.

use std::path::PathBuf;

use model_description::Standard;

pub const USAGE: &str = "\
usage: cargo fmu [--fmi 2|3] [--update] [--no-build] [--target-glibc VERSION|host] [--out DIR]
                 [--unstripped]

  --fmi 2|3                package the FMUs of one standard only (default: both): FMI 2.0 to
                           DIR/<id>.fmu, FMI 3.0 to DIR/fmi3/<id>.fmu
  --update                 rewrite a committed modelDescription.xml when it is stale
                           (review the diff and commit it: the interface changed)
  --no-build               package the cdylibs already in target/ instead of building them
  --target-glibc VERSION   the oldest glibc the .so must load with (default 2.17): built with
                           `cargo zigbuild --target x86_64-unknown-linux-gnu.VERSION`, which needs
                           cargo-zigbuild and zig (`bash scripts/setup.sh` installs both into
                           .venv from PyPI; found on PATH or in .venv/bin)
  --target-glibc host      plain `cargo build`: the .so needs the build machine's glibc or newer
  --out DIR                where to write the .fmu files (default: <target>/fmu)
  --unstripped             keep the symbols and debug information in the binaries, for profilers
                           that see only the FMU (e.g. `cargo fmu --no-build --unstripped --out
                           target/fmu-unstripped`, then FMU_DIR=target/fmu-unstripped for
                           scripts/callgrind_counts.sh)

Each binary is shipped stripped; its symbols and debug information go to DIR/debug/<id>.so.debug
(DIR/fmi3/debug/ for FMI 3.0). Needs binutils (nm, readelf, objcopy).";

/// The glibc the shipped `.so` is built for by default: RHEL/CentOS 7 era (2014).
pub const DEFAULT_TARGET_GLIBC: &str = "2.17";

#[derive(Debug, PartialEq)]
pub struct Options {
    /// The standards to package, in packaging order.
    pub standards: Vec<Standard>,
    pub update: bool,
    pub build: bool,
    /// `Some(version)`: `cargo zigbuild` for that glibc; `None`: a host `cargo build`.
    pub target_glibc: Option<String>,
    pub out: Option<PathBuf>,
    /// Strip the binaries (their symbols and debug information go to a separate file).
    pub strip: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            standards: vec![Standard::Fmi2, Standard::Fmi3],
            update: false,
            build: true,
            target_glibc: Some(DEFAULT_TARGET_GLIBC.to_owned()),
            out: None,
            strip: true,
        }
    }
}

/// The options of `args` (without the program name); `Err` is the message to print, the usage
/// for `--help`.
pub fn parse_options(args: impl IntoIterator<Item = String>) -> Result<Options, String> {
    let mut options = Options::default();
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--fmi" => {
                let version = args.next().ok_or("--fmi needs a standard: 2 or 3")?;
                options.standards = match version.as_str() {
                    "2" => vec![Standard::Fmi2],
                    "3" => vec![Standard::Fmi3],
                    other => {
                        return Err(format!(
                            "--fmi {other}: expected 2 (FMI 2.0) or 3 (FMI 3.0)"
                        ))
                    }
                };
            }
            "--update" => options.update = true,
            "--no-build" => options.build = false,
            "--target-glibc" => {
                let version = args
                    .next()
                    .ok_or("--target-glibc needs a version, e.g. 2.17, or host")?;
                if version == "host" {
                    options.target_glibc = None;
                    continue;
                }
                let valid = !version.is_empty()
                    && version
                        .split('.')
                        .all(|part| !part.is_empty() && part.bytes().all(|b| b.is_ascii_digit()));
                if !valid {
                    return Err(format!(
                        "--target-glibc {version}: expected a version like 2.17, or host"
                    ));
                }
                options.target_glibc = Some(version);
            }
            "--unstripped" => options.strip = false,
            "--out" => options.out = Some(args.next().ok_or("--out needs a directory")?.into()),
            "-h" | "--help" => return Err(USAGE.to_owned()),
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    Ok(options)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Result<Options, String> {
        parse_options(args.iter().map(|a| a.to_string()))
    }

    #[test]
    fn options() -> Result<(), String> {
        assert_eq!(
            parse(&[])?,
            Options {
                standards: vec![Standard::Fmi2, Standard::Fmi3],
                update: false,
                build: true,
                target_glibc: Some("2.17".to_owned()),
                out: None,
                strip: true,
            }
        );
        assert_eq!(parse(&["--target-glibc", "host"])?.target_glibc, None);
        assert_eq!(
            parse(&["--target-glibc", "2.28"])?.target_glibc.as_deref(),
            Some("2.28")
        );
        let all = parse(&[
            "--update",
            "--no-build",
            "--target-glibc",
            "2.17",
            "--out",
            "x",
            "--fmi",
            "2",
            "--unstripped",
        ])?;
        assert!(all.update && !all.build && !all.strip);
        assert_eq!(all.target_glibc.as_deref(), Some("2.17"));
        assert_eq!(all.out, Some(PathBuf::from("x")));
        assert_eq!(all.standards, [Standard::Fmi2]);
        assert_eq!(parse(&["--fmi", "3"])?.standards, [Standard::Fmi3]);
        assert!(parse(&["--target-glibc"]).is_err());
        assert!(parse(&["--target-glibc", "2.x"]).is_err());
        assert!(parse(&["--bogus"]).is_err());
        assert!(parse(&["--fmi"]).is_err());
        let wrong = parse(&["--fmi", "2.0"]).err().unwrap_or_default();
        assert!(wrong.contains("expected 2 (FMI 2.0) or 3"), "{wrong}");
        Ok(())
    }
}
