//! A thin importer of packaged FMI 2.0 FMUs, for masters that measure the FMUs (the
//! benchmarks of `fmu_benches`): the exported C functions called through the plain function
//! pointers of [`Api`], with nothing in between (no per-call allocation, no status translation
//! beyond `!= fmi2OK`), so that what is measured is the FMU's own cost plus one indirect call.
//! Its callers keep no `unsafe` of their own: every `unsafe` block is here.
//!
//! Messages go to the suite's real variadic C logger ([`LogRecorder`]); a failed call reports
//! what the FMU logged. [`Fmu::load`] unpacks the archive and reads `modelDescription.xml` with
//! the `fmi` crate (into a temporary folder, removed on drop) for the GUID, the model identifier
//! and the value references, and loads `binaries/linux64/<id>.so`.
//!
//! Loading an FMU runs its binary, which is trusted to implement the FMI 2.0 C functions with
//! their signatures, as every master trusts the FMUs it is given: load only FMUs you would run.

use std::collections::HashMap;
use std::ffi::CString;
use std::path::Path;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::schema::ScalarVariableElement;
use fmi::traits::FmiImport;
use fmi2::status::Status;
use fmi_sys::fmi2 as sys;
use model_description::BaseType;

use crate::{Api, LogRecorder, Symbols};

/// Set to echo everything each instance logged when it is freed (not only with a failed call).
pub const ECHO_LOG_VARIABLE: &str = "FMU_BENCHES_ECHO_LOG";

/// One value to set by name, of the type of the variable it goes to (an Enumeration takes an
/// Integer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scalar {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

/// A loaded FMU (its unpacked folder lives as long as it does).
pub struct Fmu {
    api: Api,
    /// The unpacked archive, held for its folder (removed when this is dropped).
    _unpacked: Fmi2Import,
    pub guid: String,
    pub model_identifier: String,
    /// name -> (value reference, type) of every Real, Integer (Enumeration as Integer) and
    /// Boolean variable.
    variables: HashMap<String, (u32, BaseType)>,
    resource_uri: CString,
}

/// Opens a shared library with RTLD_NOW | RTLD_GLOBAL and keeps it loaded, so that a library
/// loaded later can use its symbols (the pythonfmu export library expects libpython's symbols
/// to be there). Loading runs the library's initializers: name only a library you would run.
pub fn preload_global(path: &Path) -> Result<(), String> {
    // SAFETY: loading a library runs its initializers, which is what the caller asks for (the
    // contract above); nothing of the library is called or read here.
    let library = unsafe {
        libloading::os::unix::Library::open(
            Some(path),
            libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_GLOBAL,
        )
    }
    .map_err(|e| format!("{}: {e}", path.display()))?;
    // Never unloaded: the symbols stay available for the process's lifetime.
    std::mem::forget(library);
    Ok(())
}

impl Fmu {
    /// Unpacks and loads `fmu` (a `.fmu` zip).
    pub fn load(fmu: &Path) -> Result<Self, String> {
        let import: Fmi2Import = fmi::import::from_path(fmu)
            .map_err(|e| format!("cannot load {}: {e}", fmu.display()))?;
        let description = import.model_description();
        let guid = description.guid.clone();
        let model_identifier = description
            .co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.clone())
            .ok_or_else(|| format!("{}: not a Co-Simulation FMU", fmu.display()))?;
        let variables = description
            .get_model_variables()
            .filter_map(|variable| {
                let base = match variable.elem {
                    ScalarVariableElement::Real(_) => BaseType::Real,
                    ScalarVariableElement::Integer(_) | ScalarVariableElement::Enumeration => {
                        BaseType::Integer
                    }
                    ScalarVariableElement::Boolean(_) => BaseType::Boolean,
                    ScalarVariableElement::String => return None,
                };
                Some((variable.name.clone(), (variable.value_reference, base)))
            })
            .collect();
        let library = import
            .shared_lib_path(&model_identifier)
            .map(|relative| import.archive_path().join(relative))
            .map_err(|e| format!("{}: {e}", fmu.display()))?;
        // SAFETY: loading runs the library's initializers and trusts its `fmi2*` exports to
        // have the FMI 2.0 C signatures: the binary of an FMU archive the caller chose to load
        // (the contract of this module).
        let api = unsafe { Api::load(&library) }?;
        let resource_uri = CString::new(import.canonical_resource_path_string())
            .map_err(|e| format!("{}: resource location: {e}", fmu.display()))?;
        Ok(Fmu {
            api,
            _unpacked: import,
            guid,
            model_identifier,
            variables,
            resource_uri,
        })
    }

    /// The value reference and type of a Real, Integer or Boolean variable.
    pub fn variable(&self, name: &str) -> Result<(u32, BaseType), String> {
        self.variables.get(name).copied().ok_or_else(|| {
            format!(
                "{}: no Real, Integer or Boolean variable {name}",
                self.model_identifier
            )
        })
    }

    /// Value references of Real variables.
    pub fn reals(&self, names: &[String]) -> Result<Vec<u32>, String> {
        names
            .iter()
            .map(|n| match self.variable(n)? {
                (vr, BaseType::Real) => Ok(vr),
                _ => Err(format!("{}: {n} is not a Real", self.model_identifier)),
            })
            .collect()
    }

    /// fmi2Instantiate (Co-Simulation, not visible, logging off), with a logger of its own and
    /// calloc/free as memory functions (for FMUs that use them).
    pub fn instantiate(&self, name: &str) -> Result<Instance<'_>, String> {
        let c_name = CString::new(name).map_err(|e| e.to_string())?;
        let guid = CString::new(self.guid.as_str()).map_err(|e| e.to_string())?;
        let log = LogRecorder::with_memory_functions(Some(libc::calloc), Some(libc::free));
        // SAFETY: every pointer is valid for the call; the callbacks live in `log`, which the
        // instance owns and frees only after the component.
        let component = unsafe {
            (self.api.instantiate)(
                c_name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                self.resource_uri.as_ptr(),
                log.callbacks(),
                0,
                0,
            )
        };
        if component.is_null() {
            return Err(format!(
                "{}: fmi2Instantiate failed{}",
                self.model_identifier,
                logged(&log)
            ));
        }
        Ok(Instance {
            functions: *self.api,
            component,
            fmu: self,
            name: name.to_owned(),
            log,
        })
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // Some FMUs (pythonfmu's) keep threads or interpreter state that an unload would pull
        // out from under them: keep the library mapped (a leaked reference to it), and let the
        // unpacked archive remove only the folder.
        std::mem::forget(self.api.clone());
    }
}

/// What `log` recorded, as the tail of an error message ("" when nothing).
fn logged(log: &LogRecorder) -> String {
    let dump = log.dump();
    if dump.is_empty() {
        dump
    } else {
        format!("; the FMU logged:\n{dump}")
    }
}

/// One instance. The hot calls are `#[inline]` and allocate nothing.
pub struct Instance<'a> {
    /// Copied out of the [`Api`] so that a call loads its pointer from the instance itself.
    functions: Symbols,
    component: sys::fmi2Component,
    fmu: &'a Fmu,
    name: String,
    /// Outlives `component` (freed in `drop` before the fields are).
    log: LogRecorder,
}

impl Instance<'_> {
    /// `Err` naming the call, its status and what the FMU logged, when `status` is neither
    /// fmi2OK nor fmi2Warning.
    fn check(&self, call: &str, status: sys::fmi2Status) -> Result<(), String> {
        if status <= sys::fmi2Status_fmi2Warning {
            return Ok(());
        }
        let status = Status::from_c(status)
            .map_or_else(|| format!("status {status}"), |s| s.name().to_owned());
        Err(format!(
            "[{}] {call} returned {status}{}",
            self.name,
            logged(&self.log)
        ))
    }

    /// fmi2SetupExperiment (no tolerance, start 0, the given stop time), then
    /// fmi2EnterInitializationMode.
    pub fn enter_initialization(&mut self, stop_time: f64) -> Result<(), String> {
        self.enter_initialization_at(0.0, stop_time)
    }

    /// fmi2SetupExperiment (no tolerance, the given start and stop time), then
    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_at(&mut self, start: f64, stop_time: f64) -> Result<(), String> {
        // SAFETY: a live component of this library.
        let status = unsafe {
            (self.functions.setup_experiment)(self.component, 0, 0.0, start, 1, stop_time)
        };
        self.check("fmi2SetupExperiment", status)?;
        // SAFETY: as above.
        let status = unsafe { (self.functions.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", status)
    }

    pub fn exit_initialization(&mut self) -> Result<(), String> {
        // SAFETY: a live component of this library.
        let status = unsafe { (self.functions.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", status)
    }

    /// Sets one variable by name, through the setter of its declared type; `value` must be of
    /// that type (an Enumeration takes an Integer).
    pub fn set_by_name(&mut self, name: &str, value: Scalar) -> Result<(), String> {
        let (vr, base) = self.fmu.variable(name)?;
        let id = &self.fmu.model_identifier;
        let status = match (base, value) {
            // SAFETY: one value reference and one value.
            (BaseType::Real, Scalar::Real(x)) => unsafe {
                (self.functions.set_real)(self.component, &vr, 1, &x)
            },
            (BaseType::Integer, Scalar::Integer(i)) => {
                let i = i32::try_from(i)
                    .map_err(|_| format!("{id}: {name} = {i} is not an fmi2Integer"))?;
                // SAFETY: one value reference and one value.
                unsafe { (self.functions.set_integer)(self.component, &vr, 1, &i) }
            }
            (BaseType::Boolean, Scalar::Boolean(b)) => {
                let b = sys::fmi2Boolean::from(b);
                // SAFETY: one value reference and one value.
                unsafe { (self.functions.set_boolean)(self.component, &vr, 1, &b) }
            }
            (base, value) => {
                return Err(format!(
                    "{id}: {name} is a {base:?} variable, not one to set to {value:?}"
                ))
            }
        };
        self.check("fmi2Set*", status)
    }

    /// fmi2SetReal of the first `min(vr.len(), values.len())` pairs.
    #[inline]
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), String> {
        let n = vr.len().min(values.len());
        // SAFETY: both slices hold at least n elements.
        let status =
            unsafe { (self.functions.set_real)(self.component, vr.as_ptr(), n, values.as_ptr()) };
        if status == sys::fmi2Status_fmi2OK {
            Ok(())
        } else {
            self.check("fmi2SetReal", status)
        }
    }

    /// fmi2GetReal of the first `min(vr.len(), values.len())` pairs.
    #[inline]
    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), String> {
        let n = vr.len().min(values.len());
        // SAFETY: both slices hold at least n elements.
        let status = unsafe {
            (self.functions.get_real)(self.component, vr.as_ptr(), n, values.as_mut_ptr())
        };
        if status == sys::fmi2Status_fmi2OK {
            Ok(())
        } else {
            self.check("fmi2GetReal", status)
        }
    }

    /// fmi2DoStep(time, h, noSetFMUStatePriorToCurrentPoint = true).
    #[inline]
    pub fn do_step(&mut self, time: f64, h: f64) -> Result<(), String> {
        // SAFETY: a live component of this library.
        let status = unsafe { (self.functions.do_step)(self.component, time, h, 1) };
        if status == sys::fmi2Status_fmi2OK {
            Ok(())
        } else {
            self.check("fmi2DoStep", status)
        }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: a live component, freed exactly once.
        unsafe {
            (self.functions.terminate)(self.component);
            (self.functions.free_instance)(self.component);
        }
        if std::env::var_os(ECHO_LOG_VARIABLE).is_some() {
            for line in self.log.dump().lines() {
                eprintln!("[{}] {line}", self.name);
            }
        }
    }
}
