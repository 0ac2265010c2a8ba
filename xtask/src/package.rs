//! `cargo fmu` from end to end: for the chosen standards, the FMUs' descriptions (a stale
//! committed one fails before the slow build), the build, and for each FMU the checked and
//! stripped binary with its description, documentation and licenses in the `.fmu`.

use std::fs;
use std::path::{Path, PathBuf};

use model_description::Standard;

use crate::archive::{write_fmu, Entry};
use crate::build::{build, so_dir};
use crate::exports::check_exports;
use crate::fmus::{committed_descriptions, facts, Described, Fmu, StandardFacts, FMUS};
use crate::layout::Layout;
use crate::licenses::license_text;
use crate::linked::{check_against_metadata, linked_crates};
use crate::metadata::Metadata;
use crate::nodelete::check_nodelete;
use crate::options::Options;
use crate::strip::strip;

/// Where the license file goes in the `.fmu` (FMI 2.0.4 and 3.0: `documentation/licenses/`).
pub const LICENSE_ENTRY: &str = "documentation/licenses/license.txt";

/// Packages one FMU of `standard` below `out`: checks the binary at `so_path` (exactly the
/// standard's exports, NODELETE), with `stripped` strips it into
/// `<out>/[fmi3/]debug/<id>.so.debug`, and writes `<out>/[fmi3/]<id>.fmu`, whose path it
/// returns.
pub fn package_fmu(
    standard: &StandardFacts,
    described: &Described,
    so_path: &Path,
    licenses: &str,
    out: &Path,
    stripped: bool,
) -> Result<PathBuf, String> {
    let id = described.model_identifier;
    check_exports(so_path, standard)?;
    check_nodelete(so_path)?;
    let binary = if stripped {
        strip(so_path, &standard.debug_path(out, id))?
    } else {
        fs::read(so_path).map_err(|e| format!("cannot read {}: {e}", so_path.display()))?
    };
    let mut entries = vec![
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
        Entry {
            name: LICENSE_ENTRY.to_owned(),
            contents: licenses.as_bytes(),
            mode: 0o644,
        },
    ];
    match (standard.terminals_entry, &described.terminals) {
        (Some(name), Some(terminals)) => entries.push(Entry {
            name: name.to_owned(),
            contents: terminals.as_bytes(),
            mode: 0o644,
        }),
        (None, Some(_)) => {
            return Err(format!(
                "{id} has terminals, but {} has no terminals file",
                standard.name
            ))
        }
        (_, None) => {}
    }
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

    let metadata = Metadata::of_workspace(&layout)?;
    for (fmu, _) in &described {
        let cdylib = metadata.member(fmu.package)?.cdylib_name();
        if cdylib != Some(fmu.package) {
            return Err(format!(
                "package {} builds the cdylib {cdylib:?}: xtask/src/fmus.rs expects \
                 lib{}.so (leave the [lib] target its package's name)",
                fmu.package, fmu.package
            ));
        }
    }

    let out = options
        .out
        .clone()
        .unwrap_or_else(|| layout.target.join("fmu"));
    let so_dir = if options.build {
        let packages: Vec<&str> = described.iter().map(|(fmu, _)| fmu.package).collect();
        build(&layout, options, &packages)?
    } else {
        so_dir(&layout, options)
    };
    for &standard in &options.standards {
        package_standard(
            &layout, options, &metadata, &described, standard, &so_dir, &out,
        )?;
    }
    Ok(())
}

/// Packages the built FMUs of one standard.
fn package_standard(
    layout: &Layout,
    options: &Options,
    metadata: &Metadata,
    described: &[(&Fmu, Described)],
    standard: Standard,
    so_dir: &Path,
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
    let linked = linked_crates(layout, &packages)?;
    for (fmu, description) in group {
        let id = description.model_identifier;
        let binary_entry = standard_facts.binary_entry(id);
        let crates = linked
            .get(fmu.package)
            .ok_or_else(|| format!("cargo tree lists no package {}", fmu.package))?;
        check_against_metadata(metadata, fmu.package, crates)?;
        let licenses = license_text(metadata, fmu.package, &binary_entry, crates, &layout.root)?;
        let so_path = so_dir.join(format!("lib{}.so", fmu.package));
        let fmu_path = package_fmu(
            standard_facts,
            description,
            &so_path,
            &licenses,
            out,
            options.strip,
        )?;
        let binary = if options.strip {
            format!(
                "stripped; debug file {}",
                standard_facts.debug_path(out, id).display()
            )
        } else {
            "unstripped".to_owned()
        };
        println!(
            "cargo fmu: wrote {} ({}, identity {}): modelDescription.xml, {binary_entry} (from {}, \
             {binary}), documentation/index.html, {LICENSE_ENTRY} ({} crates){}",
            fmu_path.display(),
            standard_facts.name,
            description.identity,
            so_path.display(),
            crates.len(),
            standard_facts
                .terminals_entry
                .filter(|_| description.terminals.is_some())
                .map(|entry| format!(", {entry}"))
                .unwrap_or_default()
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
        nodelete: true,
    };

    fn section_names(path: &Path) -> Result<String, String> {
        run_tool(
            "readelf",
            &[OsStr::new("-S"), OsStr::new("-W"), path.as_os_str()],
        )
    }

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
        let path = package_fmu(&FMI2, &described, &so, "the licenses\n", &out, true)?;
        assert_eq!(path, out.join("fmu_toy.fmu"));

        let entries = read_entries(&path)?;
        let names: Vec<&str> = entries.iter().map(|(n, _, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/fmu_toy.so",
                "documentation/index.html",
                "documentation/licenses/license.txt"
            ]
        );
        assert_eq!(entries[0].1, model_description_xml(table).into_bytes());
        let html = String::from_utf8_lossy(&entries[2].1).into_owned();
        assert!(html.contains("The paper") && html.contains(&guid(table)));
        assert_eq!(entries[3].1, b"the licenses\n");
        assert_eq!(entries[1].2.map(|mode| mode & 0o777), Some(0o755));
        assert_eq!(entries[0].2.map(|mode| mode & 0o777), Some(0o644));
        assert!(!path.with_extension("fmu.partial").exists());

        // The shipped binary: no symbol table and no DWARF, the same exports, a debug link to
        // the debug file, which holds both.
        let shipped = dir.join("shipped.so");
        fs::write(&shipped, &entries[1].1).map_err(|e| e.to_string())?;
        let sections = section_names(&shipped)?;
        assert!(!sections.contains(".symtab") && !sections.contains(".debug_info"));
        assert!(sections.contains(".gnu_debuglink"), "{sections}");
        assert_eq!(dynamic_symbols(&shipped)?, dynamic_symbols(&so)?);
        let debug = out.join("debug").join("fmu_toy.so.debug");
        let debug_sections = section_names(&debug)?;
        assert!(debug_sections.contains(".symtab") && debug_sections.contains(".debug_info"));
        let original = fs::metadata(&so).map_err(|e| e.to_string())?.len();
        assert!((entries[1].1.len() as u64) < original);
        let link = run_tool(
            "readelf",
            &[
                OsStr::new("-p"),
                OsStr::new(".gnu_debuglink"),
                shipped.as_os_str(),
            ],
        )?;
        assert!(link.contains("fmu_toy.so.debug"), "{link}");

        // Same inputs, same bytes: fixed time stamps, a deterministic strip.
        let first = fs::read(&path).map_err(|e| e.to_string())?;
        let first_debug = fs::read(&debug).map_err(|e| e.to_string())?;
        package_fmu(&FMI2, &described, &so, "the licenses\n", &out, true)?;
        assert_eq!(first, fs::read(&path).map_err(|e| e.to_string())?);
        assert_eq!(first_debug, fs::read(&debug).map_err(|e| e.to_string())?);

        // Unstripped, for profilers: the binary as built, and no debug file.
        let unstripped_out = dir.join("unstripped");
        let path = package_fmu(&FMI2, &described, &so, "", &unstripped_out, false)?;
        let entries = read_entries(&path)?;
        assert_eq!(entries[1].0, "binaries/linux64/fmu_toy.so");
        assert_eq!(entries[1].1, fs::read(&so).map_err(|e| e.to_string())?);
        assert!(!unstripped_out.join("debug").exists());
        let _ = fs::remove_dir_all(&dir);
        Ok(())
    }

    #[test]
    fn refuses_binaries_with_other_exports_or_without_nodelete() -> Result<(), String> {
        let dir = scratch("refuse")?;
        let described = describe(toy_table(), Standard::Fmi2)?;
        let out = dir.join("fmu");
        let refusal = |so: &Path| {
            package_fmu(&FMI2, &described, so, "", &out, true)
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

        let unloadable = ToyLibrary {
            nodelete: false,
            ..SHIPPED
        };
        let error = refusal(&compile_toy_library(&dir, "unloadable", &unloadable)?);
        assert!(
            error.contains("-z nodelete") && error.contains("91979"),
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
