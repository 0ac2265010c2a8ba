//! The FMUs `cargo fmu` packages, one row each, and what each standard asks of its package.
//! Packaging another FMU, or an FMU in another standard, is adding a row to [`FMUS`].

use std::path::{Path, PathBuf};

use model_description::documentation::documentation_html;
use model_description::fmi3::{terminals_and_icons_xml, TERMINALS_AND_ICONS_PATH};
use model_description::guid::{guid, instantiation_token};
use model_description::lint::problems;
use model_description::{fmi2, fmi3, Standard, VariableTable};

use crate::exports::{FMI2_FUNCTIONS, FMI3_FUNCTIONS};
use crate::layout::Layout;
use crate::staleness::check_committed;

/// One FMU to package.
pub struct Fmu {
    pub standard: Standard,
    /// The cdylib package that cargo builds; its lib target has the package's name (checked
    /// against `cargo metadata`), so its binary is `lib<package>.so`, shipped as `<id>.so`.
    /// The FMI 3.0 packages are `<id>_fmi3`: two cdylibs of one name would overwrite each
    /// other's `lib<id>.so` in the shared target directory.
    pub package: &'static str,
    /// The committed description, relative to the workspace root.
    pub committed_description: &'static str,
    /// The committed `terminalsAndIcons.xml` (FMI 3.0), relative to the workspace root.
    pub committed_terminals: Option<&'static str>,
    /// Writes what goes into the FMU from its variable table.
    pub describe: fn(Standard) -> Result<Described, String>,
}

/// Every FMU of the workspace.
pub static FMUS: [Fmu; 4] = [
    Fmu {
        standard: Standard::Fmi2,
        package: "fmu_plant",
        committed_description: "fmu_plant/modelDescription.xml",
        committed_terminals: None,
        describe: |standard| describe(plant_fmu::table(), standard),
    },
    Fmu {
        standard: Standard::Fmi2,
        package: "fmu_controller",
        committed_description: "fmu_controller/modelDescription.xml",
        committed_terminals: None,
        describe: |standard| describe(controller_fmu::table(), standard),
    },
    Fmu {
        standard: Standard::Fmi3,
        package: "fmu_plant_fmi3",
        committed_description: "fmu_plant/fmi3/modelDescription.xml",
        committed_terminals: Some("fmu_plant/fmi3/terminalsAndIcons.xml"),
        describe: |standard| describe(plant_fmu::table(), standard),
    },
    Fmu {
        standard: Standard::Fmi3,
        package: "fmu_controller_fmi3",
        committed_description: "fmu_controller/fmi3/modelDescription.xml",
        committed_terminals: Some("fmu_controller/fmi3/terminalsAndIcons.xml"),
        describe: |standard| describe(controller_fmu::table(), standard),
    },
];

/// What packaging an FMU of one standard means.
pub struct StandardFacts {
    pub name: &'static str,
    /// Where its `.fmu` files go, below the output directory (`""`: the directory itself).
    pub out_subdir: &'static str,
    /// The folder of the binary inside the `.fmu`, for x86_64 Linux.
    pub binary_dir: &'static str,
    /// Exactly the functions the binary must export.
    pub exports: &'static [&'static str],
    /// Where its terminals file goes in the `.fmu`, if the standard has one.
    pub terminals_entry: Option<&'static str>,
}

pub const FMI2: StandardFacts = StandardFacts {
    name: "FMI 2.0",
    out_subdir: "",
    binary_dir: "binaries/linux64",
    exports: &FMI2_FUNCTIONS,
    terminals_entry: None,
};

pub const FMI3: StandardFacts = StandardFacts {
    name: "FMI 3.0",
    out_subdir: "fmi3",
    binary_dir: "binaries/x86_64-linux",
    exports: &FMI3_FUNCTIONS,
    terminals_entry: Some(TERMINALS_AND_ICONS_PATH),
};

pub fn facts(standard: Standard) -> &'static StandardFacts {
    match standard {
        Standard::Fmi2 => &FMI2,
        Standard::Fmi3 => &FMI3,
    }
}

impl StandardFacts {
    /// The directory of this standard's `.fmu` files.
    pub fn out_dir(&self, out: &Path) -> PathBuf {
        match self.out_subdir {
            "" => out.to_path_buf(),
            subdir => out.join(subdir),
        }
    }

    /// `<out>/[fmi3/]<id>.fmu`.
    pub fn fmu_path(&self, out: &Path, model_identifier: &str) -> PathBuf {
        self.out_dir(out).join(format!("{model_identifier}.fmu"))
    }

    /// `<out>/[fmi3/]debug/<id>.so.debug`: the symbols and debug information stripped from the
    /// shipped binary.
    pub fn debug_path(&self, out: &Path, model_identifier: &str) -> PathBuf {
        self.out_dir(out)
            .join("debug")
            .join(format!("{model_identifier}.so.debug"))
    }

    /// The binary's name inside the `.fmu`.
    pub fn binary_entry(&self, model_identifier: &str) -> String {
        format!("{}/{model_identifier}.so", self.binary_dir)
    }
}

/// What one FMU's table gives its package.
#[derive(Clone, Debug)]
pub struct Described {
    pub model_identifier: &'static str,
    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0).
    pub identity: String,
    pub model_description: String,
    pub documentation: String,
    /// `terminalsAndIcons.xml` (FMI 3.0, when the table has terminals).
    pub terminals: Option<String>,
}

/// Writes what goes into the FMU from its table in `standard`; a table with problems is refused.
pub fn describe<M>(table: &VariableTable<M>, standard: Standard) -> Result<Described, String> {
    let id = table.info.model_identifier;
    let found = problems(table);
    if !found.is_empty() {
        return Err(format!(
            "the variable table of {id} has problems:\n  {}",
            found.join("\n  ")
        ));
    }
    let (identity, model_description, terminals) = match standard {
        Standard::Fmi2 => (guid(table), fmi2::model_description_xml(table), None),
        Standard::Fmi3 => (
            instantiation_token(table),
            fmi3::model_description_xml(table),
            (!table.info.terminals.is_empty()).then(|| terminals_and_icons_xml(table)),
        ),
    };
    Ok(Described {
        model_identifier: id,
        identity,
        model_description,
        documentation: documentation_html(table, standard),
        terminals,
    })
}

/// Describes `fmus` and checks (with `update`: rewrites) their committed descriptions; returns
/// each FMU with its description, or every stale one's message.
pub fn committed_descriptions<'a>(
    layout: &Layout,
    fmus: impl IntoIterator<Item = &'a Fmu>,
    update: bool,
) -> Result<Vec<(&'a Fmu, Described)>, String> {
    let mut described = Vec::new();
    let mut stale = Vec::new();
    for fmu in fmus {
        let description = (fmu.describe)(fmu.standard)?;
        let mut check = |file: &str, generated: &str| match check_committed(
            &layout.root.join(file),
            generated,
            update,
        ) {
            Ok(done) => println!("cargo fmu: {done}"),
            Err(error) => stale.push(error),
        };
        check(fmu.committed_description, &description.model_description);
        match (fmu.committed_terminals, &description.terminals) {
            (Some(file), Some(generated)) => check(file, generated),
            (None, None) => {}
            (Some(file), None) => stale.push(format!(
                "{file} is named for {}, but its table has no terminals",
                fmu.package
            )),
            (None, Some(_)) => stale.push(format!(
                "the table of {} has terminals, but its row in xtask/src/fmus.rs names no \
                 committed terminalsAndIcons.xml",
                fmu.package
            )),
        }
        described.push((fmu, description));
    }
    if stale.is_empty() {
        Ok(described)
    } else {
        Err(stale.join("\n"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_fixtures::{bad_table, toy_table};

    #[test]
    fn paths_of_each_standard() {
        let out = Path::new("target/fmu");
        assert_eq!(
            FMI2.fmu_path(out, "fmu_plant"),
            Path::new("target/fmu/fmu_plant.fmu")
        );
        assert_eq!(
            FMI3.fmu_path(out, "fmu_plant"),
            Path::new("target/fmu/fmi3/fmu_plant.fmu")
        );
        assert_eq!(
            FMI2.debug_path(out, "fmu_plant"),
            Path::new("target/fmu/debug/fmu_plant.so.debug")
        );
        assert_eq!(
            FMI3.debug_path(out, "fmu_plant"),
            Path::new("target/fmu/fmi3/debug/fmu_plant.so.debug")
        );
        assert_eq!(
            FMI2.binary_entry("fmu_plant"),
            "binaries/linux64/fmu_plant.so"
        );
        assert_eq!(
            FMI3.binary_entry("fmu_plant"),
            "binaries/x86_64-linux/fmu_plant.so"
        );
    }

    /// Each row names its own package and committed file, and its table's modelIdentifier is the
    /// package's (FMI 2.0) or the package without the `_fmi3` suffix (FMI 3.0).
    #[test]
    fn rows_are_distinct_and_consistent() -> Result<(), String> {
        for (index, fmu) in FMUS.iter().enumerate() {
            let id = (fmu.describe)(fmu.standard)?.model_identifier;
            let expected_package = match fmu.standard {
                Standard::Fmi2 => id.to_owned(),
                Standard::Fmi3 => format!("{id}_fmi3"),
            };
            assert_eq!(fmu.package, expected_package);
            let expected_file = match fmu.standard {
                Standard::Fmi2 => format!("{id}/modelDescription.xml"),
                Standard::Fmi3 => format!("{id}/fmi3/modelDescription.xml"),
            };
            assert_eq!(fmu.committed_description, expected_file);
            let expected_terminals = match fmu.standard {
                Standard::Fmi2 => None,
                Standard::Fmi3 => Some(format!("{id}/fmi3/terminalsAndIcons.xml")),
            };
            assert_eq!(
                fmu.committed_terminals.map(str::to_owned),
                expected_terminals
            );
            for other in &FMUS[index + 1..] {
                assert_ne!(fmu.package, other.package);
                assert_ne!(fmu.committed_description, other.committed_description);
            }
        }
        Ok(())
    }

    #[test]
    fn describes_both_standards_and_refuses_a_table_with_problems() -> Result<(), String> {
        let two = describe(toy_table(), Standard::Fmi2)?;
        let three = describe(toy_table(), Standard::Fmi3)?;
        assert_eq!(two.identity, guid(toy_table()));
        assert_eq!(three.identity, instantiation_token(toy_table()));
        assert!(two.model_description.contains("fmiVersion=\"2.0\""));
        assert!(three.model_description.contains("fmiVersion=\"3.0\""));
        assert!(two.model_description.contains(&two.identity));
        assert!(three.model_description.contains(&three.identity));

        let error = describe(bad_table(), Standard::Fmi2)
            .err()
            .unwrap_or_default();
        assert!(error.contains("start value of \"gain\""), "{error}");
        Ok(())
    }
}
