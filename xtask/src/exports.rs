//! The export check: a shipped binary exports exactly its standard's functions, read from its
//! dynamic symbol table with `nm -D --defined-only` (binutils).

use std::collections::BTreeSet;
use std::ffi::OsStr;
use std::path::Path;

use crate::fmus::StandardFacts;
use crate::tools::run_tool;

/// The FMI 2.0 common and Co-Simulation functions (fmi2Functions.h, in its order): every one of
/// them, and no Model Exchange function, since the FMUs are Co-Simulation only.
pub const FMI2_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Every function of fmi3Functions.h, in its order: an FMI 3.0 binary exports them all, each
/// interface type it does not offer answering with an error.
pub const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// The names of the defined dynamic symbols in `nm -D --defined-only` output.
fn exported_names(nm_output: &str) -> BTreeSet<&str> {
    nm_output
        .lines()
        .filter_map(|line| line.split_whitespace().last())
        .collect()
}

/// What is wrong with an export list, in words (`None`: it is exactly `expected`).
fn export_problem(nm_output: &str, expected: &[&str]) -> Option<String> {
    let exported = exported_names(nm_output);
    let expected: BTreeSet<&str> = expected.iter().copied().collect();
    let missing: Vec<&str> = expected.difference(&exported).copied().collect();
    let foreign: Vec<&str> = exported.difference(&expected).copied().collect();
    let mut problems = Vec::new();
    if !missing.is_empty() {
        problems.push(format!("does not export {missing:?}"));
    }
    if !foreign.is_empty() {
        problems.push(format!("exports {foreign:?} besides them"));
    }
    (!problems.is_empty()).then(|| problems.join(" and "))
}

/// Checks that the binary at `so_path` exports exactly the functions of `standard`.
pub fn check_exports(so_path: &Path, standard: &StandardFacts) -> Result<(), String> {
    let args = [
        OsStr::new("-D"),
        OsStr::new("--defined-only"),
        so_path.as_os_str(),
    ];
    let listing = run_tool("nm", &args)?;
    match export_problem(&listing, standard.exports) {
        None => Ok(()),
        Some(problem) => Err(format!(
            "{} {problem}: an {} binary exports exactly the {} functions of the standard. \
             Does the crate's lib.rs export the FMU through its runtime, and does its build.rs \
             pass the runtime's linker version script (fmi2/exports.map for FMI 2.0)? A binary \
             of the other standard means its cdylib overwrote this one (same lib name).",
            so_path.display(),
            standard.name,
            standard.exports.len()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn export_list_must_be_exactly_the_standard_set() {
        let all: String = FMI2_FUNCTIONS
            .iter()
            .map(|name| format!("0000000000011760 T {name}\n"))
            .collect();
        assert_eq!(export_problem(&all, &FMI2_FUNCTIONS), None);

        let foreign = format!("{all}0000000000011800 T callback_log\n");
        let problem = export_problem(&foreign, &FMI2_FUNCTIONS).unwrap_or_default();
        assert!(
            problem.contains("exports [\"callback_log\"] besides"),
            "{problem}"
        );

        let missing = all.replace("T fmi2CancelStep\n", "T fmi2EnterEventMode\n");
        let problem = export_problem(&missing, &FMI2_FUNCTIONS).unwrap_or_default();
        assert!(
            problem.contains("does not export [\"fmi2CancelStep\"]")
                && problem.contains("[\"fmi2EnterEventMode\"] besides"),
            "{problem}"
        );
        let problem = export_problem("", &FMI2_FUNCTIONS).unwrap_or_default();
        assert!(problem.contains("fmi2Instantiate"), "{problem}");
    }

    #[test]
    fn function_lists_have_no_duplicates() {
        let two: BTreeSet<&str> = FMI2_FUNCTIONS.iter().copied().collect();
        let three: BTreeSet<&str> = FMI3_FUNCTIONS.iter().copied().collect();
        assert_eq!(two.len(), FMI2_FUNCTIONS.len());
        assert_eq!(three.len(), FMI3_FUNCTIONS.len());
        assert!(two.iter().all(|name| name.starts_with("fmi2")));
        assert!(three.iter().all(|name| name.starts_with("fmi3")));
    }

    /// The function names `#define`d in a header of the standard (`fmi2Functions.h`,
    /// `fmi3Functions.h`), leaving out the section whose heading contains `skip_section`.
    fn defined_functions(header: &str, prefix: &str, skip_section: Option<&str>) -> Vec<String> {
        let full_name = format!("{prefix}FullName(");
        let mut skipping = false;
        let mut names = Vec::new();
        for line in header.lines() {
            if line.starts_with("Functions for") {
                skipping = skip_section.is_some_and(|skip| line.contains(skip));
            }
            let mut words = line.split_whitespace();
            if let (Some("#define"), Some(name), Some(value)) =
                (words.next(), words.next(), words.next())
            {
                if value.starts_with(&full_name) && !skipping {
                    names.push(name.to_owned());
                }
            }
        }
        names
    }

    /// The lists are the standards' own: the headers that fmi-sys (a dependency of the FMI
    /// runtime) ships, FMI 2.0 without its Model Exchange section.
    #[test]
    fn function_lists_are_the_headers() -> Result<(), String> {
        let layout = crate::layout::Layout::of_this_workspace();
        let metadata = crate::metadata::Metadata::of_workspace(&layout)?;
        let fmi_sys = metadata.named("fmi-sys");
        let [fmi_sys] = fmi_sys.as_slice() else {
            return Err(format!(
                "expected one fmi-sys package, found {}",
                fmi_sys.len()
            ));
        };
        let read = |path: &str| {
            let path = fmi_sys.dir().join(path);
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))
        };
        let fmi2 = read("fmi-standard2/headers/fmi2Functions.h")?;
        let fmi3 = read("fmi-standard3/headers/fmi3Functions.h")?;
        assert_eq!(
            defined_functions(&fmi2, "fmi2", Some("Model Exchange")),
            FMI2_FUNCTIONS
        );
        assert_eq!(defined_functions(&fmi2, "fmi2", None).len(), 44);
        assert_eq!(defined_functions(&fmi3, "fmi3", None), FMI3_FUNCTIONS);
        Ok(())
    }
}
