//! What the packager's tests share: a toy variable table, scratch directories, archive reading,
//! and real shared libraries compiled from C to check, strip and package.

use std::fs;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use model_description::units;
use model_description::{
    field, Access, Causality, DefaultExperiment, Dependencies, ModelInfo, OutputDependencies,
    PerElement::Same, Rule, Shape, Standards, Value, Variability, Variable, VariableTable,
};

use crate::layout::Layout;

#[derive(Clone, Debug, Default)]
pub struct Toy {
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

/// A table of one parameter and one output, modelIdentifier `fmu_toy`.
pub fn toy_table() -> &'static VariableTable<Toy> {
    &TOY
}

fn bad_default() -> Toy {
    Toy {
        gain: f64::NAN,
        output: 0.0,
    }
}

static BAD: VariableTable<Toy> = VariableTable::new(TOY_INFO, bad_default, &TOY_VARIABLES);

/// The toy table with a start value its rule refuses.
pub fn bad_table() -> &'static VariableTable<Toy> {
    &BAD
}

/// A fresh directory under the system temp dir, unique to this process and test.
pub fn scratch(name: &str) -> Result<PathBuf, String> {
    let dir = std::env::temp_dir().join(format!("xtask_{}_{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    Ok(dir)
}

/// One archive entry: name, contents, unix mode.
pub type ArchiveEntry = (String, Vec<u8>, Option<u32>);

pub fn read_entries(path: &Path) -> Result<Vec<ArchiveEntry>, String> {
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

/// How to link a toy library.
pub struct ToyLibrary<'a> {
    /// The functions it defines (each `void f(void) {}`).
    pub functions: &'a [&'a str],
    /// Linked with the FMI 2.0 version script `fmi2/exports.map`, which hides everything else.
    pub version_script: bool,
    pub nodelete: bool,
}

/// Compiles `library` with the C compiler (`$CC`, else `cc`, which the workspace's own build
/// scripts need too) into `dir/<name>.so`, with debug information.
pub fn compile_toy_library(
    dir: &Path,
    name: &str,
    library: &ToyLibrary<'_>,
) -> Result<PathBuf, String> {
    let source = dir.join(format!("{name}.c"));
    let mut code = String::from("int toy_helper(int x) { return 2 * x; }\n");
    for function in library.functions {
        code.push_str(&format!("void {function}(void) {{}}\n"));
    }
    fs::write(&source, code).map_err(|e| e.to_string())?;
    let so = dir.join(format!("{name}.so"));
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    let mut command = Command::new(&compiler);
    command
        .args(["-shared", "-fPIC", "-g", "-O1", "-o"])
        .arg(&so)
        .arg(&source);
    if library.version_script {
        let map = Layout::of_this_workspace().root.join("fmi2/exports.map");
        command.arg(format!("-Wl,--version-script={}", map.display()));
    }
    if library.nodelete {
        command.arg("-Wl,-z,nodelete");
    }
    let output = command
        .output()
        .map_err(|e| format!("cannot run the C compiler {compiler}: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "{compiler} failed: {}",
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    Ok(so)
}
