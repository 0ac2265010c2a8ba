//! `documentation/licenses/license.txt` of an FMU: the project's license, then every crate
//! linked into the FMU's binary with its version and license expression, then the license and
//! notice files of those crates, each distinct text once.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

use crate::linked::CrateVersion;
use crate::metadata::{Metadata, Package};

/// Whether a file name is a license or notice file's: LICENSE*, LICENCE*, COPYING*, NOTICE*,
/// UNLICENSE* (any case).
fn is_license_file_name(name: &str) -> bool {
    let upper = name.to_ascii_uppercase();
    ["LICENSE", "LICENCE", "COPYING", "NOTICE", "UNLICENSE"]
        .iter()
        .any(|prefix| upper.starts_with(prefix))
}

/// The license and notice files of the package in `dir` (and the file its manifest names),
/// by path relative to `dir`, sorted. A `LICENSES` directory (the REUSE layout) counts with
/// all its files.
fn license_files(dir: &Path, named: Option<&Path>) -> Result<Vec<PathBuf>, String> {
    let mut found = BTreeSet::new();
    let entries = fs::read_dir(dir).map_err(|e| format!("cannot list {}: {e}", dir.display()))?;
    for entry in entries {
        let entry = entry.map_err(|e| format!("cannot list {}: {e}", dir.display()))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if !is_license_file_name(&name) {
            continue;
        }
        let path = entry.path();
        if path.is_file() {
            found.insert(PathBuf::from(&name));
        } else if path.is_dir() {
            let inner =
                fs::read_dir(&path).map_err(|e| format!("cannot list {}: {e}", path.display()))?;
            for file in inner {
                let file = file.map_err(|e| format!("cannot list {}: {e}", path.display()))?;
                if file.path().is_file() {
                    found.insert(PathBuf::from(&name).join(file.file_name()));
                }
            }
        }
    }
    if let Some(named) = named {
        found.insert(named.to_path_buf());
    }
    Ok(found.into_iter().collect())
}

/// A text as it is compared and written: line endings and trailing white space normalized.
fn normalized(text: &str) -> String {
    let lines: Vec<&str> = text.lines().map(str::trim_end).collect();
    let mut joined = lines.join("\n");
    let trimmed_len = joined.trim_end().len();
    joined.truncate(trimmed_len);
    joined.push('\n');
    joined
}

/// The distinct texts, in order of first appearance, each with where it comes from.
#[derive(Default)]
struct Texts {
    texts: Vec<(String, Vec<String>)>,
}

impl Texts {
    /// Adds `text` from `origin`; returns its number (from 1).
    fn add(&mut self, text: String, origin: String) -> usize {
        if let Some(index) = self.texts.iter().position(|(known, _)| *known == text) {
            self.texts[index].1.push(origin);
            return index + 1;
        }
        self.texts.push((text, vec![origin]));
        self.texts.len()
    }
}

fn read_text(path: &Path) -> Result<String, String> {
    let bytes = fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    Ok(normalized(&String::from_utf8_lossy(&bytes)))
}

/// `text` with its words on lines of at most `width` characters (a longer word on its own).
fn wrapped(text: &str, width: usize) -> String {
    let mut out = String::new();
    let mut line_len = 0;
    for word in text.split_whitespace() {
        if line_len > 0 && line_len + 1 + word.len() > width {
            out.push('\n');
            line_len = 0;
        } else if line_len > 0 {
            out.push(' ');
            line_len += 1;
        }
        out.push_str(word);
        line_len += word.len();
    }
    out.push('\n');
    out
}

const RULE: &str = "================================================================";

fn heading(out: &mut String, title: &str) {
    let _ = write!(out, "\n{RULE}\n{title}\n{RULE}\n\n");
}

/// The license file of the FMU of `package`, whose binary (`binary_entry` in the FMU) links
/// `linked`. `project_root` holds the project's own license files.
pub fn license_text(
    metadata: &Metadata,
    package: &str,
    binary_entry: &str,
    linked: &BTreeSet<CrateVersion>,
    project_root: &Path,
) -> Result<String, String> {
    let root = metadata.member(package)?;
    let project_license = root.license.as_deref().unwrap_or("(none declared)");
    let mut ours: Vec<&Package> = Vec::new();
    let mut theirs: Vec<&Package> = Vec::new();
    for (name, version) in linked {
        let crate_package = metadata.package(name, version)?;
        if metadata.is_workspace_member(crate_package) {
            ours.push(crate_package);
        } else {
            theirs.push(crate_package);
        }
    }

    let mut out = String::new();
    let _ = writeln!(out, "Licenses of {binary_entry}");
    let introduction = format!(
        "This FMU is licensed under {project_license} (the project's license texts follow). Its \
         binary links in the Rust crates listed below, taken from Cargo.lock: each is under the \
         license expression its manifest declares, and the license and notice files it ships \
         follow the list, each distinct text once. Not listed: the Rust standard library and \
         the toolchain's runtime support, which come with the compiler, under their own \
         licenses."
    );
    let _ = write!(out, "\n{}", wrapped(&introduction, 80));

    heading(&mut out, &format!("This project: {project_license}"));
    for crate_package in &ours {
        let license = crate_package
            .license
            .as_deref()
            .unwrap_or("(none declared)");
        let _ = writeln!(
            out,
            "{} {}: {license}",
            crate_package.name, crate_package.version
        );
    }
    let project_files = license_files(project_root, None)?;
    if project_files.is_empty() {
        return Err(format!(
            "{} has no license files (LICENSE-MIT, LICENSE-APACHE)",
            project_root.display()
        ));
    }
    for file in &project_files {
        let text = read_text(&project_root.join(file))?;
        let _ = write!(out, "\n---- {} ----\n\n{text}", file.display());
    }

    heading(&mut out, "Third-party crates linked in");
    let mut texts = Texts::default();
    for crate_package in &theirs {
        let license = crate_package
            .license
            .as_deref()
            .unwrap_or("(none declared)");
        let files = license_files(crate_package.dir(), crate_package.license_file.as_deref())?;
        let mut shipped = Vec::new();
        for file in &files {
            let origin = format!(
                "{} {} {}",
                crate_package.name,
                crate_package.version,
                file.display()
            );
            let number = texts.add(read_text(&crate_package.dir().join(file))?, origin);
            shipped.push(format!("{} [{number}]", file.display()));
        }
        let shipped = if shipped.is_empty() {
            "no license file in the package".to_owned()
        } else {
            shipped.join(", ")
        };
        let _ = writeln!(
            out,
            "{} {}: {license}; {shipped}",
            crate_package.name, crate_package.version
        );
    }

    heading(
        &mut out,
        "License and notice files of the third-party crates",
    );
    for (index, (text, origins)) in texts.texts.iter().enumerate() {
        let _ = write!(
            out,
            "---- [{}] {} ----\n\n{text}\n",
            index + 1,
            origins.join(", ")
        );
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmus::{FMI2, FMUS};
    use crate::layout::Layout;
    use crate::linked::linked_crates;
    use crate::test_fixtures::scratch;

    #[test]
    fn license_file_names() {
        for name in [
            "LICENSE",
            "LICENSE-MIT.md",
            "license.txt",
            "COPYING",
            "NOTICE",
            "UNLICENSE",
        ] {
            assert!(is_license_file_name(name), "{name}");
        }
        for name in ["README.md", "Cargo.toml", "src", "MY-LICENSE"] {
            assert!(!is_license_file_name(name), "{name}");
        }
    }

    #[test]
    fn wraps_words_to_the_width() {
        assert_eq!(wrapped("aa bb cc dddddd e", 5), "aa bb\ncc\ndddddd\ne\n");
        assert_eq!(wrapped("one", 80), "one\n");
    }

    #[test]
    fn normalizes_line_endings_and_trailing_space() {
        assert_eq!(normalized("a  \r\nb\r\n\r\n\n"), "a\nb\n");
        assert_eq!(normalized("a\nb"), "a\nb\n");
    }

    /// A workspace with a crate, its license files (one text twice), a crate without files, and
    /// the project's own texts, written to disk: the file lists every crate with its license
    /// and each distinct text once.
    #[test]
    fn writes_each_crate_and_each_distinct_text_once() -> Result<(), String> {
        let dir = scratch("licenses")?;
        let write = |path: &Path, text: &str| -> Result<(), String> {
            if let Some(parent) = path.parent() {
                fs::create_dir_all(parent).map_err(|e| e.to_string())?;
            }
            fs::write(path, text).map_err(|e| e.to_string())
        };
        let ws = dir.join("ws");
        write(&ws.join("LICENSE-MIT"), "Project MIT text\n")?;
        write(&ws.join("app/Cargo.toml"), "")?;
        let apache = "Apache License\nVersion 2.0\n";
        write(&dir.join("reg/lib-2.0.0/LICENSE-APACHE"), apache)?;
        write(&dir.join("reg/lib-2.0.0/LICENSES/Zlib.txt"), "zlib text")?;
        write(&dir.join("reg/lib-2.0.0/README.md"), "not a license")?;
        write(
            &dir.join("reg/other-1.0.0/LICENSE"),
            "Apache License\r\nVersion 2.0\r\n\r\n",
        )?;
        write(&dir.join("reg/bare-0.1.0/Cargo.toml"), "")?;
        let package = |id: &str, license: &str, manifest: &Path| {
            format!(
                r#"{{"id": "{id}", "name": "{}", "version": "{}", "license": "{license}",
                "license_file": null, "manifest_path": {:?},
                "targets": [{{"name": "{}", "kind": ["lib"]}}]}}"#,
                id.split(' ').next().unwrap_or(""),
                id.split(' ').nth(1).unwrap_or(""),
                manifest.display().to_string(),
                id.split(' ').next().unwrap_or(""),
            )
        };
        let json = format!(
            r#"{{"packages": [{}, {}, {}, {}], "workspace_members": ["app 1.0.0"],
                "resolve": {{"nodes": []}}}}"#,
            package("app 1.0.0", "MIT", &ws.join("app/Cargo.toml")),
            package(
                "lib 2.0.0",
                "Apache-2.0 OR Zlib",
                &dir.join("reg/lib-2.0.0/Cargo.toml")
            ),
            package(
                "other 1.0.0",
                "Apache-2.0",
                &dir.join("reg/other-1.0.0/Cargo.toml")
            ),
            package("bare 0.1.0", "MIT", &dir.join("reg/bare-0.1.0/Cargo.toml")),
        );
        let metadata = Metadata::parse(&json)?;
        let linked: BTreeSet<CrateVersion> = [
            ("app", "1.0.0"),
            ("bare", "0.1.0"),
            ("lib", "2.0.0"),
            ("other", "1.0.0"),
        ]
        .iter()
        .map(|(n, v)| (n.to_string(), v.to_string()))
        .collect();
        let text = license_text(&metadata, "app", "binaries/linux64/app.so", &linked, &ws)?;

        assert!(
            text.starts_with("Licenses of binaries/linux64/app.so\n"),
            "{text}"
        );
        assert!(text.contains("licensed under MIT"), "{text}");
        assert!(text.lines().take(8).all(|line| line.len() <= 80), "{text}");
        assert!(text.contains("app 1.0.0: MIT\n"), "{text}");
        assert!(
            text.contains("---- LICENSE-MIT ----\n\nProject MIT text\n"),
            "{text}"
        );
        assert!(
            text.contains("bare 0.1.0: MIT; no license file in the package\n"),
            "{text}"
        );
        assert!(
            text.contains(
                "lib 2.0.0: Apache-2.0 OR Zlib; LICENSE-APACHE [1], LICENSES/Zlib.txt [2]\n"
            ),
            "{text}"
        );
        assert!(
            text.contains("other 1.0.0: Apache-2.0; LICENSE [1]\n"),
            "{text}"
        );
        assert_eq!(
            text.matches("Apache License\nVersion 2.0\n").count(),
            1,
            "{text}"
        );
        assert!(
            text.contains("---- [1] lib 2.0.0 LICENSE-APACHE, other 1.0.0 LICENSE ----"),
            "{text}"
        );
        assert!(text.contains("---- [2] lib 2.0.0 LICENSES/Zlib.txt ----\n\nzlib text\n"));
        assert!(!text.contains("not a license"));
        let _ = fs::remove_dir_all(&dir);
        Ok(())
    }

    /// The plant's license file names nalgebra, its version from Cargo.lock and its license,
    /// with the Apache 2.0 text nalgebra ships; the build-time crates are absent.
    #[test]
    fn plant_license_file_lists_nalgebra_and_not_build_crates() -> Result<(), String> {
        let layout = Layout::of_this_workspace();
        let lock = fs::read_to_string(layout.root.join("Cargo.lock")).map_err(|e| e.to_string())?;
        let nalgebra_version = lock
            .split("[[package]]")
            .find(|entry| entry.contains("name = \"nalgebra\"\n"))
            .and_then(|entry| entry.lines().find_map(|l| l.strip_prefix("version = \"")))
            .and_then(|v| v.strip_suffix('"'))
            .ok_or("Cargo.lock has no nalgebra")?;
        let plant = FMUS
            .iter()
            .find(|fmu| fmu.package == "fmu_plant")
            .ok_or("no fmu_plant row")?;
        let trees = linked_crates(&layout, &[plant.package])?;
        let metadata = Metadata::of_workspace(&layout)?;
        let text = license_text(
            &metadata,
            plant.package,
            &FMI2.binary_entry("fmu_plant"),
            &trees["fmu_plant"],
            &layout.root,
        )?;
        let line = format!("nalgebra {nalgebra_version}: Apache-2.0; LICENSE [");
        assert!(text.contains(&line), "no {line:?} in\n{text}");
        let origin = format!("nalgebra {nalgebra_version} LICENSE");
        assert!(text.contains(&origin), "{text}");
        assert!(text.contains("Apache License\n") && text.contains("Version 2.0, January 2004"));
        assert!(
            text.contains("---- LICENSE-APACHE ----") && text.contains("---- LICENSE-MIT ----")
        );
        assert!(
            text.contains("fmu_plant 0.1.0: MIT OR Apache-2.0\n"),
            "{text}"
        );
        for build_only in ["bindgen ", "cc ", "syn ", "proc-macro2 ", "criterion "] {
            assert!(
                !text.lines().any(|l| l.starts_with(build_only)),
                "{build_only} listed in\n{text}"
            );
        }
        Ok(())
    }
}
