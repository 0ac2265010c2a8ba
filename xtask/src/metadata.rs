//! What Cargo knows of the workspace's packages (`cargo metadata --format-version 1`, for the
//! target the binaries are built for): their versions, licenses, directories and targets, and
//! the resolved dependency graph with the kind of every edge.

use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::process::Command;

use serde::Deserialize;

use crate::build::TRIPLE;
use crate::layout::Layout;

#[derive(Debug, Deserialize)]
pub struct Package {
    pub id: String,
    pub name: String,
    pub version: String,
    /// The SPDX license expression of its manifest.
    pub license: Option<String>,
    /// A license file its manifest names, relative to its directory.
    pub license_file: Option<PathBuf>,
    pub manifest_path: PathBuf,
    pub targets: Vec<Target>,
}

#[derive(Debug, Deserialize)]
pub struct Target {
    pub name: String,
    pub kind: Vec<String>,
}

impl Package {
    /// The directory of its manifest: the unpacked crate, for a registry package.
    pub fn dir(&self) -> &Path {
        self.manifest_path.parent().unwrap_or(Path::new("."))
    }

    /// A procedural macro runs in the compiler, so nothing of it is linked.
    pub fn is_proc_macro(&self) -> bool {
        self.targets
            .iter()
            .any(|target| target.kind.iter().any(|kind| kind == "proc-macro"))
    }

    /// The name of its cdylib target, the stem of the `lib<name>.so` it builds.
    pub fn cdylib_name(&self) -> Option<&str> {
        self.targets
            .iter()
            .find(|target| target.kind.iter().any(|kind| kind == "cdylib"))
            .map(|target| target.name.as_str())
    }
}

#[derive(Debug, Deserialize)]
struct Document {
    packages: Vec<Package>,
    workspace_members: Vec<String>,
    resolve: Resolve,
}

#[derive(Debug, Deserialize)]
struct Resolve {
    nodes: Vec<Node>,
}

#[derive(Debug, Deserialize)]
struct Node {
    id: String,
    deps: Vec<NodeDep>,
}

#[derive(Debug, Deserialize)]
struct NodeDep {
    pkg: String,
    dep_kinds: Vec<DepKind>,
}

/// `kind` is `None` for a normal dependency, `"build"` or `"dev"` otherwise.
#[derive(Debug, Deserialize)]
struct DepKind {
    kind: Option<String>,
}

pub struct Metadata {
    packages: HashMap<String, Package>,
    workspace_members: BTreeSet<String>,
    /// Package id -> the ids of its normal dependencies.
    normal_deps: HashMap<String, Vec<String>>,
}

impl Metadata {
    /// Runs `cargo metadata` on the workspace, its graph filtered to the binaries' target.
    pub fn of_workspace(layout: &Layout) -> Result<Metadata, String> {
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let output = Command::new(&cargo)
            .args([
                "metadata",
                "--format-version",
                "1",
                "--filter-platform",
                TRIPLE,
            ])
            .arg("--manifest-path")
            .arg(layout.root.join("Cargo.toml"))
            .output()
            .map_err(|e| format!("cannot run cargo metadata: {e}"))?;
        if !output.status.success() {
            return Err(format!(
                "cargo metadata failed ({}): {}",
                output.status,
                String::from_utf8_lossy(&output.stderr).trim()
            ));
        }
        Metadata::parse(&String::from_utf8_lossy(&output.stdout))
    }

    pub fn parse(json: &str) -> Result<Metadata, String> {
        let document: Document = serde_json::from_str(json)
            .map_err(|e| format!("cannot read the output of cargo metadata: {e}"))?;
        let normal_deps = document
            .resolve
            .nodes
            .into_iter()
            .map(|node| {
                let normal = node
                    .deps
                    .into_iter()
                    .filter(|dep| dep.dep_kinds.iter().any(|kind| kind.kind.is_none()))
                    .map(|dep| dep.pkg)
                    .collect();
                (node.id, normal)
            })
            .collect();
        Ok(Metadata {
            packages: document
                .packages
                .into_iter()
                .map(|package| (package.id.clone(), package))
                .collect(),
            workspace_members: document.workspace_members.into_iter().collect(),
            normal_deps,
        })
    }

    pub fn is_workspace_member(&self, package: &Package) -> bool {
        self.workspace_members.contains(&package.id)
    }

    /// The workspace member called `name`.
    pub fn member(&self, name: &str) -> Result<&Package, String> {
        self.workspace_members
            .iter()
            .filter_map(|id| self.packages.get(id))
            .find(|package| package.name == name)
            .ok_or_else(|| format!("the workspace has no package {name}"))
    }

    /// The package `name` at `version` (as `cargo tree` names them).
    pub fn package(&self, name: &str, version: &str) -> Result<&Package, String> {
        let mut found = self
            .packages
            .values()
            .filter(|package| package.name == name && package.version == version);
        match (found.next(), found.next()) {
            (Some(package), None) => Ok(package),
            (None, _) => Err(format!("cargo metadata lists no package {name} {version}")),
            (Some(_), Some(_)) => Err(format!(
                "cargo metadata lists {name} {version} from more than one source"
            )),
        }
    }

    /// Every package called `name`.
    #[cfg(test)]
    pub fn named(&self, name: &str) -> Vec<&Package> {
        self.packages
            .values()
            .filter(|package| package.name == name)
            .collect()
    }

    /// The packages `root` reaches through normal dependencies, itself included, without
    /// procedural macros (and what only they need): the crates that can be linked into its
    /// binary. A superset of what is linked: the graph's features are those of the whole
    /// workspace, so an optional dependency that another member enables is in it too.
    pub fn normal_closure(&self, root: &str) -> Result<Vec<&Package>, String> {
        let root = self.member(root)?;
        let mut seen = BTreeSet::from([root.id.as_str()]);
        let mut pending = vec![root.id.as_str()];
        while let Some(id) = pending.pop() {
            for dep in self.normal_deps.get(id).into_iter().flatten() {
                let Some(package) = self.packages.get(dep) else {
                    return Err(format!(
                        "cargo metadata's graph names an unknown package {dep}"
                    ));
                };
                if !package.is_proc_macro() && seen.insert(dep) {
                    pending.push(dep);
                }
            }
        }
        let mut closure: Vec<&Package> = seen
            .into_iter()
            .filter_map(|id| self.packages.get(id))
            .collect();
        closure.sort_by(|a, b| (&a.name, &a.version).cmp(&(&b.name, &b.version)));
        Ok(closure)
    }
}

#[cfg(test)]
pub mod tests {
    use super::*;

    /// A workspace `app` with a normal dependency `lib` (which needs `derive`, a procedural
    /// macro with its own dependency `syntax`), a build dependency `cc`, a dev dependency
    /// `proptest`, and `both`, a normal and build dependency at once.
    pub const SMALL_WORKSPACE: &str = r#"{
      "packages": [
        {"id": "app 1", "name": "app", "version": "1.0.0", "license": "MIT",
         "license_file": null, "manifest_path": "/ws/app/Cargo.toml",
         "targets": [{"name": "app", "kind": ["cdylib"]}, {"name": "build-script-build", "kind": ["custom-build"]}]},
        {"id": "lib 2", "name": "lib", "version": "2.0.0", "license": "Apache-2.0",
         "license_file": null, "manifest_path": "/reg/lib-2.0.0/Cargo.toml",
         "targets": [{"name": "lib", "kind": ["lib"]}]},
        {"id": "derive 1", "name": "derive", "version": "1.0.0", "license": "MIT",
         "license_file": null, "manifest_path": "/reg/derive-1.0.0/Cargo.toml",
         "targets": [{"name": "derive", "kind": ["proc-macro"]}]},
        {"id": "syntax 1", "name": "syntax", "version": "1.0.0", "license": "MIT",
         "license_file": null, "manifest_path": "/reg/syntax-1.0.0/Cargo.toml",
         "targets": [{"name": "syntax", "kind": ["lib"]}]},
        {"id": "cc 1", "name": "cc", "version": "1.0.0", "license": "MIT",
         "license_file": null, "manifest_path": "/reg/cc-1.0.0/Cargo.toml",
         "targets": [{"name": "cc", "kind": ["lib"]}]},
        {"id": "proptest 1", "name": "proptest", "version": "1.0.0", "license": "MIT",
         "license_file": null, "manifest_path": "/reg/proptest-1.0.0/Cargo.toml",
         "targets": [{"name": "proptest", "kind": ["lib"]}]},
        {"id": "both 1", "name": "both", "version": "1.0.0", "license": "Zlib",
         "license_file": "COPYRIGHT", "manifest_path": "/reg/both-1.0.0/Cargo.toml",
         "targets": [{"name": "both", "kind": ["lib"]}]}
      ],
      "workspace_members": ["app 1"],
      "resolve": {"nodes": [
        {"id": "app 1", "deps": [
          {"pkg": "lib 2", "dep_kinds": [{"kind": null, "target": null}]},
          {"pkg": "cc 1", "dep_kinds": [{"kind": "build", "target": null}]},
          {"pkg": "proptest 1", "dep_kinds": [{"kind": "dev", "target": null}]},
          {"pkg": "both 1", "dep_kinds": [{"kind": "build", "target": null}, {"kind": null, "target": "cfg(unix)"}]}
        ]},
        {"id": "lib 2", "deps": [{"pkg": "derive 1", "dep_kinds": [{"kind": null, "target": null}]}]},
        {"id": "derive 1", "deps": [{"pkg": "syntax 1", "dep_kinds": [{"kind": null, "target": null}]}]},
        {"id": "syntax 1", "deps": []},
        {"id": "cc 1", "deps": []},
        {"id": "proptest 1", "deps": []},
        {"id": "both 1", "deps": []}
      ]}
    }"#;

    #[test]
    fn normal_closure_leaves_out_build_dev_and_proc_macro_dependencies() -> Result<(), String> {
        let metadata = Metadata::parse(SMALL_WORKSPACE)?;
        let names: Vec<&str> = metadata
            .normal_closure("app")?
            .iter()
            .map(|package| package.name.as_str())
            .collect();
        assert_eq!(names, ["app", "both", "lib"]);
        assert_eq!(metadata.member("app")?.cdylib_name(), Some("app"));
        assert!(metadata.member("lib").is_err(), "not a workspace member");
        assert_eq!(
            metadata.package("lib", "2.0.0")?.dir(),
            Path::new("/reg/lib-2.0.0")
        );
        assert!(metadata.package("lib", "2.0.1").is_err());
        Ok(())
    }
}
