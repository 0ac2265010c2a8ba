//! `cargo fmu` from end to end: for the chosen standards, the FMUs' descriptions (a stale
//! committed one fails before the slow build), the build, and for each FMU the checked binary
//! with its description and documentation in the `.fmu`.

use std::fs;
use std::path::{Path, PathBuf};

use model_description::Standard;

use crate::archive::{write_fmu, Entry};
use crate::build::{build, so_dir};
use crate::exports::check_exports;
use crate::fmus::{committed_descriptions, facts, Described, Fmu, StandardFacts, FMUS};
use crate::layout::Layout;
use crate::options::Options;

/// Packages one FMU of `standard` below `out`: checks that the binary at `so_path` exports
/// exactly the standard's functions and writes `<out>/[fmi3/]<id>.fmu`, whose path it returns.
pub fn package_fmu(
    standard: &StandardFacts,
    described: &Described,
    so_path: &Path,
    out: &Path,
) -> Result<PathBuf, String> {
    let id = described.model_identifier;
    check_exports(so_path, standard)?;
    let binary =
        fs::read(so_path).map_err(|e| format!("cannot read {}: {e}", so_path.display()))?;
    let entries = [
        Entry {
            name: "modelDescription.xml".to_owned(),
            contents: described.model_description.as_bytes(),
            mode: 0o644,
        },
        Entry {
            name: standard.binary_entry(id),
            contents: &binary,
            mode: 0o755,
        },
        Entry {
            name: "documentation/index.html".to_owned(),
            contents: described.documentation.as_bytes(),
            mode: 0o644,
        },
    ];
    let fmu_path = standard.fmu_path(out, id);
    write_fmu(&fmu_path, &entries)?;
    Ok(fmu_path)
}

pub fn run(options: &Options) -> Result<(), String> {
    let layout = Layout::of_this_workspace();
    let selected = FMUS
        .iter()
        .filter(|fmu| options.standards.contains(&fmu.standard));
    let described = committed_descriptions(&layout, selected, options.update)?;
    if described.is_empty() {
        let names: Vec<&str> = options.standards.iter().map(|s| facts(*s).name).collect();
        return Err(format!(
            "no {} FMU is in the list of xtask/src/fmus.rs yet",
            names.join(" or ")
        ));
    }
    let out = options
        .out
        .clone()
        .unwrap_or_else(|| layout.target.join("fmu"));
    for &standard in &options.standards {
        package_standard(&layout, options, &described, standard, &out)?;
    }
    Ok(())
}

/// Builds and packages the FMUs of one standard (their cdylibs in one cargo build).
fn package_standard(
    layout: &Layout,
    options: &Options,
    described: &[(&Fmu, Described)],
    standard: Standard,
    out: &Path,
) -> Result<(), String> {
    let standard_facts = facts(standard);
    let group: Vec<_> = described
        .iter()
        .filter(|(fmu, _)| fmu.standard == standard)
        .collect();
    if group.is_empty() {
        println!(
            "cargo fmu: no {} FMU in the list yet, none packaged",
            standard_facts.name
        );
        return Ok(());
    }
    let packages: Vec<&str> = group.iter().map(|(fmu, _)| fmu.package).collect();
    let so_dir = if options.build {
        build(layout, options, standard_facts, &packages)?
    } else {
        so_dir(layout, options, standard_facts)
    };
    for (_, description) in group {
        let id = description.model_identifier;
        let so_path = so_dir.join(format!("lib{id}.so"));
        let fmu_path = package_fmu(standard_facts, description, &so_path, out)?;
        println!(
            "cargo fmu: wrote {} ({}, identity {}): modelDescription.xml, {} (from {}), \
             documentation/index.html",
            fmu_path.display(),
            standard_facts.name,
            description.identity,
            standard_facts.binary_entry(id),
            so_path.display(),
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::ffi::OsStr;

    use model_description::fmi2::model_description_xml;
    use model_description::guid::guid;

    use super::*;
    use crate::exports::FMI2_FUNCTIONS;
    use crate::fmus::{describe, FMI2};
    use crate::test_fixtures::{compile_toy_library, read_entries, scratch, toy_table, ToyLibrary};
    use crate::tools::run_tool;

    const SHIPPED: ToyLibrary<'static> = ToyLibrary {
        functions: &FMI2_FUNCTIONS,
        version_script: true,
    };

    fn dynamic_symbols(path: &Path) -> Result<String, String> {
        run_tool(
            "nm",
            &[
                OsStr::new("-D"),
                OsStr::new("--defined-only"),
                path.as_os_str(),
            ],
        )
    }

    #[test]
    fn packages_a_toy_table_and_library_into_an_fmu_zip() -> Result<(), String> {
        let dir = scratch("zip")?;
        let so = compile_toy_library(&dir, "libfmu_toy", &SHIPPED)?;
        let table = toy_table();
        let described = describe(table, Standard::Fmi2)?;
        let out = dir.join("fmu");
        let path = package_fmu(&FMI2, &described, &so, &out)?;
        assert_eq!(path, out.join("fmu_toy.fmu"));

        let entries = read_entries(&path)?;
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
        let html = String::from_utf8_lossy(&entries[2].1).into_owned();
        assert!(html.contains("The paper") && html.contains(&guid(table)));
        assert_eq!(entries[1].2.map(|mode| mode & 0o777), Some(0o755));
        assert_eq!(entries[0].2.map(|mode| mode & 0o777), Some(0o644));
        assert!(!path.with_extension("fmu.partial").exists());
        assert_eq!(dynamic_symbols(&so)?.lines().count(), FMI2_FUNCTIONS.len());

        // Same inputs, same bytes: the archive has fixed time stamps.
        let first = fs::read(&path).map_err(|e| e.to_string())?;
        package_fmu(&FMI2, &described, &so, &out)?;
        assert_eq!(first, fs::read(&path).map_err(|e| e.to_string())?);
        let _ = fs::remove_dir_all(&dir);
        Ok(())
    }

    #[test]
    fn refuses_binaries_with_other_exports() -> Result<(), String> {
        let dir = scratch("refuse")?;
        let described = describe(toy_table(), Standard::Fmi2)?;
        let out = dir.join("fmu");
        let refusal = |so: &Path| {
            package_fmu(&FMI2, &described, so, &out)
                .err()
                .unwrap_or_default()
        };

        let missing: Vec<&str> = FMI2_FUNCTIONS
            .iter()
            .copied()
            .filter(|name| *name != "fmi2CancelStep")
            .collect();
        let short = ToyLibrary {
            functions: &missing,
            ..SHIPPED
        };
        let error = refusal(&compile_toy_library(&dir, "short", &short)?);
        assert!(
            error.contains("does not export [\"fmi2CancelStep\"]"),
            "{error}"
        );

        let unscripted = ToyLibrary {
            version_script: false,
            ..SHIPPED
        };
        let error = refusal(&compile_toy_library(&dir, "unscripted", &unscripted)?);
        assert!(
            error.contains("\"toy_helper\"") && error.contains("besides"),
            "{error}"
        );

        let not_elf = dir.join("libnot_elf.so");
        fs::write(&not_elf, b"\x7fELF nothing here").map_err(|e| e.to_string())?;
        let error = refusal(&not_elf);
        assert!(
            error.contains("nm -D --defined-only") && error.contains("failed"),
            "{error}"
        );
        let error = refusal(&dir.join("nope.so"));
        assert!(error.contains("nope.so"), "{error}");

        assert!(!out.join("fmu_toy.fmu").exists());
        let _ = fs::remove_dir_all(&dir);
        Ok(())
    }
}
