//! `cargo fmu`: builds the release cdylibs and writes `target/fmu/<id>.fmu`.
//!
//! For each FMU of the workspace, from its variable table (the one source of truth):
//! 1. generate `modelDescription.xml` and compare it with the committed `<id>/modelDescription.xml`
//!    (a stale one is an error; `--update` rewrites it, to be reviewed and committed);
//! 2. build the release cdylibs for glibc 2.17, so that the shipped `.so` loads on old Linux
//!    systems too (`cargo zigbuild --release --lib --target x86_64-unknown-linux-gnu.2.17
//!    -p fmu_plant -p fmu_controller`; cargo-zigbuild and zig come from PyPI, installed into
//!    `.venv` by `scripts/setup.sh`); `--target-glibc host` builds with plain `cargo build`;
//! 3. check that the `.so` exports only `fmi2*` symbols (with `nm -D`, where it is installed);
//! 4. write `target/fmu/<id>.fmu`: a zip of `modelDescription.xml`,
//!    `binaries/linux64/<id>.so` (from `target/x86_64-unknown-linux-gnu/release/lib<id>.so`, or
//!    `target/release/` for a host build) and `documentation/index.html`, with fixed time stamps
//!    so the same inputs give the same bytes.

use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use model_description::documentation::documentation_html;
use model_description::fmi2::model_description_xml;
use model_description::guid::guid;
use model_description::lint::problems;
use model_description::{Standard, VariableTable};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

const USAGE: &str = "\
usage: cargo fmu [--update] [--no-build] [--target-glibc VERSION|host] [--out DIR]

  --update                 rewrite the committed <id>/modelDescription.xml when it is stale
                           (review the diff and commit it: the interface changed)
  --no-build               package the cdylibs already in target/ instead of building them
  --target-glibc VERSION   the oldest glibc the .so must load with (default 2.17): built with
                           `cargo zigbuild --target x86_64-unknown-linux-gnu.VERSION`, which needs
                           cargo-zigbuild and zig (`bash scripts/setup.sh` installs both into
                           .venv from PyPI; found on PATH or in .venv/bin)
  --target-glibc host      plain `cargo build`: the .so needs the build machine's glibc or newer
  --out DIR                where to write the .fmu files (default: <target>/fmu)";

/// The glibc the shipped `.so` is built for by default: RHEL/CentOS 7 era (2014).
const DEFAULT_TARGET_GLIBC: &str = "2.17";
/// The host triple, and so the target of the glibc-versioned build.
const TRIPLE: &str = "x86_64-unknown-linux-gnu";

/// The cdylib crates `cargo fmu` builds; each one's crate name is its modelIdentifier.
const FMU_CRATES: [&str; 2] = ["fmu_plant", "fmu_controller"];

/// One FMU, with everything its table gives.
#[derive(Clone, Debug)]
struct Prepared {
    model_identifier: &'static str,
    guid: String,
    model_description: String,
    documentation: String,
}

/// Generates what goes into the FMU from its table; a table with problems is refused.
fn prepare<M>(table: &VariableTable<M>) -> Result<Prepared, String> {
    let id = table.info.model_identifier;
    let found = problems(table);
    if !found.is_empty() {
        return Err(format!(
            "the variable table of {id} has problems:\n  {}",
            found.join("\n  ")
        ));
    }
    Ok(Prepared {
        model_identifier: id,
        guid: guid(table),
        model_description: model_description_xml(table),
        documentation: documentation_html(table, Standard::Fmi2),
    })
}

/// The FMUs of the workspace, from their tables. The one place that names them: `cargo fmu`
/// and the staleness test both read this list.
fn workspace_fmus() -> Result<Vec<Prepared>, String> {
    let fmus: Vec<Prepared> = vec![
        prepare(plant_fmu::table())?,
        prepare(controller_fmu::table())?,
    ];
    for fmu in &fmus {
        if !FMU_CRATES.contains(&fmu.model_identifier) {
            return Err(format!(
                "modelIdentifier {} is not one of the cdylib crates {FMU_CRATES:?}",
                fmu.model_identifier
            ));
        }
    }
    Ok(fmus)
}

/// Where the workspace and its build output are.
struct Layout {
    root: PathBuf,
    target: PathBuf,
}

impl Layout {
    fn of_this_workspace() -> Layout {
        // CARGO_MANIFEST_DIR is modelDescription/packager at compile time.
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let root = root.canonicalize().unwrap_or(root);
        let target = match std::env::var_os("CARGO_TARGET_DIR") {
            Some(dir) => root.join(dir),
            None => root.join("target"),
        };
        Layout { root, target }
    }

    fn committed_description(&self, id: &str) -> PathBuf {
        self.root.join(id).join("modelDescription.xml")
    }
}

#[derive(Debug, Default, PartialEq)]
struct Options {
    update: bool,
    build: bool,
    /// `Some(version)`: `cargo zigbuild` for that glibc; `None`: a host `cargo build`.
    target_glibc: Option<String>,
    out: Option<PathBuf>,
}

fn parse_options(args: impl IntoIterator<Item = String>) -> Result<Options, String> {
    let mut options = Options {
        build: true,
        target_glibc: Some(DEFAULT_TARGET_GLIBC.to_owned()),
        ..Options::default()
    };
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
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
            "--out" => options.out = Some(args.next().ok_or("--out needs a directory")?.into()),
            "-h" | "--help" => return Err(USAGE.to_owned()),
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    Ok(options)
}

/// Compares the generated description with the committed one; with `update`, rewrites it.
/// Returns what it did, in words.
fn check_committed(path: &Path, generated: &str, update: bool) -> Result<String, String> {
    let shown = path.display();
    let committed = match fs::read_to_string(path) {
        Ok(text) => Some(text),
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => None,
        Err(error) => return Err(format!("cannot read {shown}: {error}")),
    };
    match committed {
        Some(text) if text == generated => Ok(format!("{shown} is up to date")),
        _ if update => {
            fs::write(path, generated).map_err(|e| format!("cannot write {shown}: {e}"))?;
            Ok(format!(
                "{shown} rewritten from the variable table: review the diff and commit it"
            ))
        }
        None => Err(format!(
            "{shown} is missing. Generate it with `cargo fmu --update` and commit it."
        )),
        Some(text) => Err(format!(
            "{shown} is stale: the variable table changed the interface ({}). Run `cargo fmu \
             --update`, review the diff (value references, units, start values, GUID) and \
             commit it.",
            first_difference(&text, generated)
        )),
    }
}

fn first_difference(committed: &str, generated: &str) -> String {
    let mut committed_lines = committed.lines();
    let mut generated_lines = generated.lines();
    let mut number = 1;
    loop {
        match (committed_lines.next(), generated_lines.next()) {
            (Some(a), Some(b)) if a == b => number += 1,
            (None, None) => return "they differ only in line endings".to_owned(),
            (a, b) => {
                return format!(
                    "first difference at line {number}: committed {:?}, generated {:?}",
                    a.map(str::trim).unwrap_or("<end of file>"),
                    b.map(str::trim).unwrap_or("<end of file>")
                )
            }
        }
    }
}

/// The directory the `.so` files of a build land in.
fn so_dir(layout: &Layout, options: &Options) -> PathBuf {
    match &options.target_glibc {
        None => layout.target.join("release"),
        Some(_) => layout.target.join(TRIPLE).join("release"),
    }
}

/// The build command (not yet checked for cargo-zigbuild, see [`zigbuild_path`]).
///
/// The zigbuild runs from the target directory with `--manifest-path`: zig prints its include
/// directories relative to the working directory when they lie below it, and cargo-zigbuild
/// hands those to bindgen (fmi-sys' build script), which runs elsewhere and then cannot find
/// `stddef.h`. With zig in `<root>/.venv`, the workspace root is such a directory; the target
/// directory is not.
fn build_command(layout: &Layout, options: &Options) -> Command {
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
    for krate in FMU_CRATES {
        command.args(["-p", krate]);
    }
    command
}

/// The PATH under which `cargo zigbuild` works: the current one, or the current one with the
/// project's `.venv/bin` (where scripts/setup.sh installs cargo-zigbuild and, as the Python
/// package ziglang, zig) in front. An error says how to get it.
fn zigbuild_path(layout: &Layout, version: &str) -> Result<std::ffi::OsString, String> {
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
        "building the .so for glibc {version} needs cargo-zigbuild and zig, found neither on PATH          nor in {}: run `bash scripts/setup.sh` (it installs both from PyPI into .venv,          requirements-interop.txt), or `cargo install --locked cargo-zigbuild` plus          `pip install ziglang`; or build for this machine's glibc only with          `cargo fmu --target-glibc host`",
        venv_bin.display()
    ))
}

fn build(layout: &Layout, options: &Options) -> Result<PathBuf, String> {
    let mut command = build_command(layout, options);
    if let Some(version) = &options.target_glibc {
        command.env("PATH", zigbuild_path(layout, version)?);
        fs::create_dir_all(&layout.target)
            .map_err(|e| format!("cannot create {}: {e}", layout.target.display()))?;
    }
    eprintln!("cargo fmu: {command:?}");
    let status = command
        .status()
        .map_err(|e| format!("cannot run {command:?}: {e}"))?;
    if !status.success() {
        return Err(format!("building the FMU cdylibs failed ({status})"));
    }
    Ok(so_dir(layout, options))
}

/// The defined dynamic symbols that are not `fmi2*`, from `nm -D --defined-only` output.
fn foreign_exports(nm_output: &str) -> Vec<String> {
    nm_output
        .lines()
        .filter_map(|line| line.split_whitespace().last())
        .filter(|symbol| !symbol.starts_with("fmi2"))
        .map(str::to_owned)
        .collect()
}

/// Checks that the `.so` is an FMU binary exporting `fmi2*` and nothing else of ours.
fn check_binary(so_path: &Path) -> Result<(), String> {
    let shown = so_path.display();
    let bytes = fs::read(so_path).map_err(|e| {
        format!("cannot read {shown}: {e} (was the cdylib built? try without --no-build)")
    })?;
    if !bytes
        .windows(16)
        .any(|window| window == b"fmi2Instantiate\0")
    {
        return Err(format!(
            "{shown} does not export fmi2Instantiate: does the crate's lib.rs export the FMI \
             functions through the fmi2 runtime?"
        ));
    }
    match Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(so_path)
        .output()
    {
        Ok(output) if output.status.success() => {
            let foreign = foreign_exports(&String::from_utf8_lossy(&output.stdout));
            if !foreign.is_empty() {
                return Err(format!(
                    "{shown} exports {foreign:?} besides fmi2*: the linker version script \
                     fmi2/exports.map (passed by the crate's build.rs) is not in effect or \
                     misses a name"
                ));
            }
        }
        // Without binutils the check is skipped, not failed: nm is a developer tool.
        Ok(output) => eprintln!(
            "cargo fmu: nm cannot read {shown} ({}): export list not checked",
            String::from_utf8_lossy(&output.stderr).trim()
        ),
        Err(error) => {
            eprintln!("cargo fmu: nm not available ({error}): export list of {shown} not checked")
        }
    }
    Ok(())
}

/// Writes `out_path`: the FMU zip of `prepared` with the binary at `so_path`.
fn write_fmu(prepared: &Prepared, so_path: &Path, out_path: &Path) -> Result<(), String> {
    check_binary(so_path)?;
    let binary =
        fs::read(so_path).map_err(|e| format!("cannot read {}: {e}", so_path.display()))?;
    if let Some(dir) = out_path.parent() {
        fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    // Written beside the target and renamed, so a reader never sees half an FMU.
    let partial = out_path.with_extension("fmu.partial");
    let shown = partial.display();
    let file = fs::File::create(&partial).map_err(|e| format!("cannot create {shown}: {e}"))?;
    let mut zip = ZipWriter::new(file);
    // The default time stamp is fixed (1980-01-01): the same inputs give the same archive.
    let options = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let entries: [(String, &[u8], u32); 3] = [
        (
            "modelDescription.xml".to_owned(),
            prepared.model_description.as_bytes(),
            0o644,
        ),
        (
            format!("binaries/linux64/{}.so", prepared.model_identifier),
            &binary,
            0o755,
        ),
        (
            "documentation/index.html".to_owned(),
            prepared.documentation.as_bytes(),
            0o644,
        ),
    ];
    for (name, contents, mode) in entries {
        zip.start_file(name.as_str(), options.unix_permissions(mode))
            .map_err(|e| format!("{shown}: cannot add {name}: {e}"))?;
        zip.write_all(contents)
            .map_err(|e| format!("{shown}: cannot write {name}: {e}"))?;
    }
    zip.finish()
        .map_err(|e| format!("cannot finish {shown}: {e}"))?;
    fs::rename(&partial, out_path)
        .map_err(|e| format!("cannot rename {shown} to {}: {e}", out_path.display()))?;
    Ok(())
}

/// Packages one FMU: its table, the built `.so`, and the `.fmu` to write.
#[cfg_attr(not(test), allow(dead_code))] // `run` goes through `workspace_fmus` + `write_fmu`
fn package<M>(table: &VariableTable<M>, so_path: &Path, out_path: &Path) -> Result<(), String> {
    write_fmu(&prepare(table)?, so_path, out_path)
}

fn run(options: &Options) -> Result<(), String> {
    let layout = Layout::of_this_workspace();
    let fmus = workspace_fmus()?;

    // The committed descriptions first: a stale one fails before the (slow) build.
    let mut stale = Vec::new();
    for fmu in &fmus {
        let path = layout.committed_description(fmu.model_identifier);
        match check_committed(&path, &fmu.model_description, options.update) {
            Ok(done) => println!("cargo fmu: {done}"),
            Err(error) => stale.push(error),
        }
    }
    if !stale.is_empty() {
        return Err(stale.join("\n"));
    }

    let so_dir = if options.build {
        build(&layout, options)?
    } else {
        so_dir(&layout, options)
    };

    let out_dir = options
        .out
        .clone()
        .unwrap_or_else(|| layout.target.join("fmu"));
    if fmus.is_empty() {
        println!(
            "cargo fmu: no FMU table is wired into the packager yet (see TODO(tables) in \
             modelDescription/packager/src/main.rs); built the cdylibs, packaged nothing"
        );
        return Ok(());
    }
    for fmu in &fmus {
        let id = fmu.model_identifier;
        let so_path = so_dir.join(format!("lib{id}.so"));
        let out_path = out_dir.join(format!("{id}.fmu"));
        write_fmu(fmu, &so_path, &out_path)?;
        println!(
            "cargo fmu: wrote {} (GUID {}): modelDescription.xml, binaries/linux64/{id}.so from \
             {}, documentation/index.html",
            out_path.display(),
            fmu.guid,
            so_path.display()
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let options = match parse_options(std::env::args().skip(1)) {
        Ok(options) => options,
        Err(message) => {
            eprintln!("{message}");
            return ExitCode::from(2);
        }
    };
    match run(&options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cargo fmu: error: {message}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::units;
    use model_description::{
        field, Access, Causality, DefaultExperiment, Dependencies, ModelInfo, OutputDependencies,
        PerElement::Same, Rule, Shape, Standards, Value, Variability, Variable,
    };
    use std::io::Read as _;

    /// `cargo test` fails when a committed description is stale (`cargo fmu` fails too).
    #[test]
    fn committed_descriptions_are_current() -> Result<(), String> {
        let layout = Layout::of_this_workspace();
        for fmu in workspace_fmus()? {
            let path = layout.committed_description(fmu.model_identifier);
            check_committed(&path, &fmu.model_description, false)?;
        }
        Ok(())
    }

    #[derive(Clone, Debug, Default)]
    struct Toy {
        gain: f64,
        output: f64,
    }

    fn toy_default() -> Toy {
        Toy {
            gain: 1.5,
            output: 0.0,
        }
    }

    const TOY_INFO: ModelInfo = ModelInfo {
        model_identifier: "fmu_toy",
        model_name: "Toy",
        description: "Packager test unit",
        author: "tests",
        version: "0.1.0",
        reference: "The paper",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 1e-3,
        },
        event_mode: false,
        directional_derivatives: false,
        terminals: &[],
    };

    static TOY_VARIABLES: [Variable<Toy>; 2] = [
        Variable {
            name: "gain",
            description: "Gain",
            shape: Shape::Scalar,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            value: Value::real(Same(units::ONE), Same(Rule::Finite), field!(gain)),
            standards: Standards::Both,
        },
        Variable {
            name: "y",
            description: "Output",
            shape: Shape::Scalar,
            causality: Causality::Output(OutputDependencies {
                stepping: Dependencies::Nothing,
                initial: Dependencies::On(&[model_description::Dependency::Whole("gain")]),
            }),
            variability: Variability::Continuous,
            value: Value::real(
                Same(units::VOLT),
                Same(Rule::Finite),
                Access::read(|m, _| m.output),
            ),
            standards: Standards::Both,
        },
    ];

    static TOY: VariableTable<Toy> = VariableTable::new(TOY_INFO, toy_default, &TOY_VARIABLES);

    fn toy_table() -> &'static VariableTable<Toy> {
        &TOY
    }

    /// A fresh directory under the system temp dir, unique to this process and test.
    fn scratch(name: &str) -> Result<PathBuf, String> {
        let dir = std::env::temp_dir().join(format!("fmu_packager_{}_{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        Ok(dir)
    }

    /// One archive entry: name, contents, unix mode.
    type Entry = (String, Vec<u8>, Option<u32>);

    fn read_entries(path: &Path) -> Result<Vec<Entry>, String> {
        let file = fs::File::open(path).map_err(|e| e.to_string())?;
        let mut archive = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
        let mut entries = Vec::new();
        for index in 0..archive.len() {
            let mut entry = archive.by_index(index).map_err(|e| e.to_string())?;
            let mut contents = Vec::new();
            entry
                .read_to_end(&mut contents)
                .map_err(|e| e.to_string())?;
            let name = entry.name().map_err(|e| e.to_string())?.into_owned();
            entries.push((name, contents, entry.unix_mode()));
        }
        Ok(entries)
    }

    #[test]
    fn packages_a_toy_table_into_an_fmu_zip() -> Result<(), String> {
        let dir = scratch("zip")?;
        let so = dir.join("libfmu_toy.so");
        // Not a real ELF file: enough for the symbol-name check; `nm` fails on it and the
        // export check is skipped, as without binutils.
        fs::write(&so, b"\x7fELF... fmi2Instantiate\0 fmi2DoStep\0").map_err(|e| e.to_string())?;
        let out = dir.join("fmu").join("fmu_toy.fmu");
        let table = toy_table();
        package(table, &so, &out)?;

        let entries = read_entries(&out)?;
        let names: Vec<&str> = entries.iter().map(|(n, _, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/fmu_toy.so",
                "documentation/index.html"
            ]
        );
        assert_eq!(entries[0].1, model_description_xml(table).into_bytes());
        assert_eq!(entries[1].1, fs::read(&so).map_err(|e| e.to_string())?);
        assert_eq!(entries[1].2.map(|mode| mode & 0o777), Some(0o755));
        let html = String::from_utf8_lossy(&entries[2].1).into_owned();
        assert!(html.contains("The paper") && html.contains(&guid(table)));
        assert!(!out.with_extension("fmu.partial").exists());

        // Same inputs, same bytes: the archive has fixed time stamps.
        let first = fs::read(&out).map_err(|e| e.to_string())?;
        package(table, &so, &out)?;
        assert_eq!(first, fs::read(&out).map_err(|e| e.to_string())?);
        let _ = fs::remove_dir_all(&dir);
        Ok(())
    }

    #[test]
    fn refuses_a_binary_without_fmi_functions_and_a_table_with_problems() -> Result<(), String> {
        let dir = scratch("refuse")?;
        let so = dir.join("libfmu_toy.so");
        fs::write(&so, b"\x7fELF nothing here").map_err(|e| e.to_string())?;
        let out = dir.join("fmu_toy.fmu");
        let error = package(toy_table(), &so, &out).err().unwrap_or_default();
        assert!(error.contains("does not export fmi2Instantiate"), "{error}");
        let missing = package(toy_table(), &dir.join("nope.so"), &out)
            .err()
            .unwrap_or_default();
        assert!(missing.contains("cannot read"), "{missing}");
        assert!(!out.exists());

        fn bad_default() -> Toy {
            Toy {
                gain: f64::NAN,
                output: 0.0,
            }
        }
        static BAD: VariableTable<Toy> = VariableTable::new(TOY_INFO, bad_default, &TOY_VARIABLES);
        let error = prepare(&BAD).err().unwrap_or_default();
        assert!(error.contains("start value of \"gain\""), "{error}");
        let _ = fs::remove_dir_all(&dir);
        Ok(())
    }

    #[test]
    fn stale_missing_and_updated_descriptions() -> Result<(), String> {
        let dir = scratch("stale")?;
        let path = dir.join("modelDescription.xml");
        let generated = model_description_xml(toy_table());

        let missing = check_committed(&path, &generated, false)
            .err()
            .unwrap_or_default();
        assert!(
            missing.contains("is missing") && missing.contains("--update"),
            "{missing}"
        );

        let done = check_committed(&path, &generated, true)?;
        assert!(done.contains("rewritten"), "{done}");
        assert_eq!(
            fs::read_to_string(&path).map_err(|e| e.to_string())?,
            generated
        );
        assert!(check_committed(&path, &generated, false)?.contains("up to date"));

        let edited = generated.replace("start=\"1.5\"", "start=\"2.5\"");
        assert_ne!(edited, generated);
        fs::write(&path, &edited).map_err(|e| e.to_string())?;
        let stale = check_committed(&path, &generated, false)
            .err()
            .unwrap_or_default();
        assert!(
            stale.contains("is stale") && stale.contains("start=\\\"2.5\\\""),
            "{stale}"
        );
        assert_eq!(
            fs::read_to_string(&path).map_err(|e| e.to_string())?,
            edited,
            "untouched"
        );
        let _ = fs::remove_dir_all(&dir);
        Ok(())
    }

    #[test]
    fn export_list_check_reads_nm_output() {
        let nm = "\
0000000000011760 T fmi2DoStep
0000000000011770 T fmi2GetTypesPlatform
0000000000011800 T callback_log
";
        assert_eq!(foreign_exports(nm), ["callback_log"]);
        assert!(foreign_exports("0000000000011760 T fmi2DoStep\n").is_empty());
    }

    #[test]
    fn options() -> Result<(), String> {
        let parse = |args: &[&str]| parse_options(args.iter().map(|a| a.to_string()));
        assert_eq!(
            parse(&[])?,
            Options {
                build: true,
                target_glibc: Some("2.17".to_owned()),
                ..Options::default()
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
        ])?;
        assert!(all.update && !all.build);
        assert_eq!(all.target_glibc.as_deref(), Some("2.17"));
        assert_eq!(all.out, Some(PathBuf::from("x")));
        assert!(parse(&["--target-glibc"]).is_err());
        assert!(parse(&["--target-glibc", "2.x"]).is_err());
        assert!(parse(&["--bogus"]).is_err());
        Ok(())
    }

    fn args_of(command: &Command) -> Vec<String> {
        command
            .get_args()
            .map(|a| a.to_string_lossy().into_owned())
            .collect()
    }

    #[test]
    fn build_command_is_the_glibc_2_17_release_build_of_both_cdylibs() -> Result<(), String> {
        let layout = Layout::of_this_workspace();
        let options = parse_options(Vec::new())?;
        let command = build_command(&layout, &options);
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
        let command = build_command(&layout, &options);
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
