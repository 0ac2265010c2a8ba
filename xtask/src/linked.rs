//! Which crates each binary links: the normal dependencies of its package for the binaries'
//! target, procedural macros and what only they need left out, with the features of the build
//! that `cargo fmu` runs (its packages together). `cargo tree` resolves them that way;
//! `cargo metadata`'s graph carries the features of the whole workspace, so it also holds
//! optional dependencies that only other members (the tests, the benchmarks) enable.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

use crate::build::TRIPLE;
use crate::layout::Layout;
use crate::metadata::Metadata;

/// A crate as `cargo tree` names it: name and version.
pub type CrateVersion = (String, String);

/// For each of `packages`, the crates its binary links (itself included).
pub fn linked_crates(
    layout: &Layout,
    packages: &[&str],
) -> Result<BTreeMap<String, BTreeSet<CrateVersion>>, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = Command::new(&cargo);
    command
        .arg("tree")
        .arg("--manifest-path")
        .arg(layout.root.join("Cargo.toml"))
        .args(["--edges", "normal,no-proc-macro", "--target", TRIPLE])
        .args(["--prefix", "depth", "--format", "{p}"])
        // Every tree in full: by default a subtree printed once is `(*)` in later trees.
        .arg("--no-dedupe");
    for package in packages {
        command.args(["--package", package]);
    }
    let output = command
        .output()
        .map_err(|e| format!("cannot run cargo tree: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "cargo tree failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    parse_tree(&String::from_utf8_lossy(&output.stdout))
}

/// Checks `crates`, what `package`'s binary links, against `cargo metadata`'s graph: each must
/// be reachable from it through normal dependencies (a build or dev dependency, or a procedural
/// macro, in the list would mean that `cargo tree` was misread).
pub fn check_against_metadata(
    metadata: &Metadata,
    package: &str,
    crates: &BTreeSet<CrateVersion>,
) -> Result<(), String> {
    let closure: BTreeSet<CrateVersion> = metadata
        .normal_closure(package)?
        .iter()
        .map(|p| (p.name.clone(), p.version.clone()))
        .collect();
    let outside: Vec<_> = crates.difference(&closure).collect();
    if outside.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "cargo tree lists {outside:?} for {package}, which are no normal dependencies of it \
             in cargo metadata's graph"
        ))
    }
}

/// Reads `cargo tree --prefix depth --format {p}` output: one tree per root package, each line
/// its depth then `name vVERSION`, a source in parentheses and `(*)` for a repeated subtree.
fn parse_tree(listing: &str) -> Result<BTreeMap<String, BTreeSet<CrateVersion>>, String> {
    let mut trees: BTreeMap<String, BTreeSet<CrateVersion>> = BTreeMap::new();
    let mut root: Option<String> = None;
    for line in listing.lines().filter(|line| !line.trim().is_empty()) {
        let rest = line.trim_start_matches(|c: char| c.is_ascii_digit());
        let depth = &line[..line.len() - rest.len()];
        let mut words = rest.split_whitespace();
        let (Some(name), Some(version)) = (words.next(), words.next()) else {
            return Err(format!("cannot read the cargo tree line {line:?}"));
        };
        let Some(version) = version.strip_prefix('v') else {
            return Err(format!(
                "cannot read the version in the cargo tree line {line:?}"
            ));
        };
        if depth == "0" {
            root = Some(name.to_owned());
        }
        let Some(root) = &root else {
            return Err(format!(
                "the cargo tree line {line:?} comes before any root"
            ));
        };
        trees
            .entry(root.clone())
            .or_default()
            .insert((name.to_owned(), version.to_owned()));
    }
    Ok(trees)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmus::FMUS;
    use model_description::Standard;

    fn crate_version(name: &str, version: &str) -> CrateVersion {
        (name.to_owned(), version.to_owned())
    }

    #[test]
    fn reads_one_tree_per_root() -> Result<(), String> {
        let listing = "\
0app v1.0.0 (/ws/app)
1lib v2.0.0
2shared v0.3.1
1shared v0.3.1 (*)

0other v1.0.0 (/ws/other)
1shared v0.3.1
";
        let trees = parse_tree(listing)?;
        assert_eq!(trees.len(), 2);
        assert_eq!(
            trees["app"],
            BTreeSet::from([
                crate_version("app", "1.0.0"),
                crate_version("lib", "2.0.0"),
                crate_version("shared", "0.3.1")
            ])
        );
        assert_eq!(
            trees["other"],
            BTreeSet::from([
                crate_version("other", "1.0.0"),
                crate_version("shared", "0.3.1")
            ])
        );
        assert!(parse_tree("1orphan v1.0.0\n").is_err());
        assert!(parse_tree("0app\n").is_err());
        assert!(parse_tree("0app 1.0.0\n").is_err());
        Ok(())
    }

    #[test]
    fn a_build_dependency_in_the_list_is_refused() -> Result<(), String> {
        let metadata = Metadata::parse(crate::metadata::tests::SMALL_WORKSPACE)?;
        let fine = BTreeSet::from([crate_version("app", "1.0.0"), crate_version("lib", "2.0.0")]);
        check_against_metadata(&metadata, "app", &fine)?;
        let wrong = BTreeSet::from([crate_version("app", "1.0.0"), crate_version("cc", "1.0.0")]);
        let error = check_against_metadata(&metadata, "app", &wrong)
            .err()
            .unwrap_or_default();
        assert!(
            error.contains("\"cc\"") && error.contains("no normal dependencies"),
            "{error}"
        );
        Ok(())
    }

    /// The FMI 2.0 binaries link nalgebra (the models' linear algebra) and not the build-time
    /// crates bindgen and cc (fmi-sys' build script); each list holds what `cargo tree` lists
    /// for its package alone (the build of both can only add features), and every crate of it
    /// is in `cargo metadata`'s normal-dependency closure of the same package, the wider set.
    #[test]
    fn fmu_binaries_link_their_normal_dependencies_only() -> Result<(), String> {
        let layout = Layout::of_this_workspace();
        let packages: Vec<&str> = FMUS
            .iter()
            .filter(|fmu| fmu.standard == Standard::Fmi2)
            .map(|fmu| fmu.package)
            .collect();
        let trees = linked_crates(&layout, &packages)?;
        let metadata = Metadata::of_workspace(&layout)?;
        for package in &packages {
            let linked = &trees[*package];
            let names: BTreeSet<&str> = linked.iter().map(|(name, _)| name.as_str()).collect();
            assert!(names.contains(package));
            assert!(names.contains("nalgebra"), "{package}: {names:?}");
            for build_only in ["bindgen", "cc", "syn", "proc-macro2"] {
                assert!(!names.contains(build_only), "{package} links {build_only}");
            }
            check_against_metadata(&metadata, package, linked)?;
            let alone = &linked_crates(&layout, &[package])?[*package];
            let lost: Vec<_> = alone.difference(linked).collect();
            assert!(lost.is_empty(), "{package} alone links {lost:?} too");
        }
        Ok(())
    }
}
