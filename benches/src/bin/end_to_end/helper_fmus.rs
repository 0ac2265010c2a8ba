//! The FMUs that `e2e.py` builds for the comparison rows: the C mock FMUs of
//! `tests/python/mocks/` ("trivial" ones that do nothing, the floor, and "model" ones, the
//! hand-written C reference of `models/c_model_*.c`) and the pythonfmu controller.

use std::path::{Path, PathBuf};

use fmi2_conformance::thin::preload_global;
use fmu_benches::repo_root;

use crate::python::E2e;

pub struct Mocks {
    pub trivial_plant: PathBuf,
    pub trivial_controller: PathBuf,
    pub model_plant: PathBuf,
    pub model_controller: PathBuf,
}

impl Mocks {
    /// Builds both flavours into `dir` (needs gcc).
    pub fn build(e2e: &E2e, dir: &Path) -> Result<Mocks, String> {
        let built = e2e.helper(&["build-mocks", &dir.to_string_lossy()])?;
        let path = |flavour: &str, i: usize| -> Result<PathBuf, String> {
            built[flavour][i]
                .as_str()
                .map(|p| repo_root().join(p))
                .ok_or_else(|| format!("build-mocks: no {flavour} path"))
        };
        Ok(Mocks {
            trivial_plant: path("trivial", 0)?,
            trivial_controller: path("trivial", 1)?,
            model_plant: path("model", 0)?,
            model_controller: path("model", 1)?,
        })
    }
}

/// Builds PyController.fmu into `work`, and makes the process ready to embed CPython for it
/// (the pythonfmu export library expects libpython's symbols in the process).
pub fn pythonfmu_controller(e2e: &E2e, work: &Path) -> Result<PathBuf, String> {
    let built = e2e.helper(&["build-pythonfmu", &work.to_string_lossy()])?;
    let fmu = built["fmu"]
        .as_str()
        .map(|p| repo_root().join(p))
        .ok_or("build-pythonfmu: no path")?;
    let info = e2e.helper(&["python-info"])?;
    let libpython = info["libpython"].as_str().unwrap_or_default();
    if libpython.is_empty() || info["shared"].as_bool() != Some(true) {
        return Err("this Python has no shared libpython to embed".to_owned());
    }
    preload_global(Path::new(libpython))?;
    if let Some(home) = info["home"].as_str() {
        std::env::set_var("PYTHONHOME", home);
    }
    Ok(fmu)
}
