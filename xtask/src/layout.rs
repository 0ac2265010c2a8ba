//! Where the workspace and its build output are.

use std::path::{Path, PathBuf};

pub struct Layout {
    pub root: PathBuf,
    pub target: PathBuf,
}

impl Layout {
    pub fn of_this_workspace() -> Layout {
        // CARGO_MANIFEST_DIR is <root>/xtask at compile time.
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let root = root.canonicalize().unwrap_or(root);
        let target = match std::env::var_os("CARGO_TARGET_DIR") {
            Some(dir) => root.join(dir),
            None => root.join("target"),
        };
        Layout { root, target }
    }
}
