//! A thin FMI 2.0 Co-Simulation importer on `libloading`: the exported C functions of a packaged
//! `.fmu` called through plain function pointers, with nothing in between (no per-call
//! allocation, no status translation beyond `!= fmi2OK`). What the benchmarks measure is then the
//! FMU's own cost plus one indirect call.
//!
//! [`Fmu::load`] extracts the zip into a private temporary folder (removed on drop), reads
//! `modelDescription.xml` for the GUID, the model identifier and the value references, and
//! resolves the `fmi2*` symbols of `binaries/linux64/<id>.so`.

use std::collections::HashMap;
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use quick_xml::events::Event;

/// `fmi2Status` values.
pub const FMI2_OK: c_int = 0;
pub const FMI2_WARNING: c_int = 1;
const STATUS_NAMES: [&str; 6] = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"];
const FMI2_COSIMULATION: c_int = 1;

/// The FMI 2.0 logger, declared without its trailing `...`: Rust cannot define a C-variadic
/// function on stable, and a callee that never reads the variadic part is ABI-compatible on
/// x86-64 System V (the caller passes the fixed arguments in the same registers either way). The
/// message is printed unformatted (its printf arguments are not read).
type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);
type Allocate = unsafe extern "C" fn(usize, usize) -> *mut c_void;
type Free = unsafe extern "C" fn(*mut c_void);

/// `fmi2CallbackFunctions`.
#[repr(C)]
struct Callbacks {
    logger: Logger,
    allocate_memory: Allocate,
    free_memory: Free,
    step_finished: *const c_void,
    component_environment: *mut c_void,
}

/// Messages the FMUs logged with a status above Warning, counted (the master checks the status
/// of each call; the count is for diagnostics).
static LOGGED: AtomicU64 = AtomicU64::new(0);

unsafe extern "C" fn logger(
    _env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    LOGGED.fetch_add(1, Ordering::Relaxed);
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings (FMI 2.0, 2.1.5).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    if status > FMI2_WARNING || std::env::var_os("FMU_BENCHES_ECHO_LOG").is_some() {
        let name = usize::try_from(status)
            .ok()
            .and_then(|s| STATUS_NAMES.get(s))
            .copied()
            .unwrap_or("?");
        eprintln!(
            "[{}] {name} {}: {}",
            text(instance),
            text(category),
            text(message)
        );
    }
}

unsafe extern "C" fn allocate(count: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc with any sizes is defined (NULL on failure).
    unsafe { libc::calloc(count, size) }
}

unsafe extern "C" fn free(p: *mut c_void) {
    // SAFETY: p came from `allocate` (calloc) or is NULL.
    unsafe { libc::free(p) }
}

static CALLBACKS: Callbacks = Callbacks {
    logger,
    allocate_memory: allocate,
    free_memory: free,
    step_finished: std::ptr::null(),
    component_environment: std::ptr::null_mut(),
};

// SAFETY: the struct is immutable and holds only function pointers and NULLs.
unsafe impl Sync for Callbacks {}

type Component = *mut c_void;
type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Callbacks,
    c_int,
    c_int,
) -> Component;
type FreeInstance = unsafe extern "C" fn(Component);
type SetupExperiment = unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int;
type Plain = unsafe extern "C" fn(Component) -> c_int;
type GetReal = unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> c_int;
type SetReal = unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> c_int;
type GetInt = unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> c_int;
type SetInt = unsafe extern "C" fn(Component, *const c_uint, usize, *const c_int) -> c_int;
type DoStep = unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int;

/// The resolved functions (copied out of the library, which the [`Fmu`] keeps loaded).
#[derive(Clone, Copy)]
struct Functions {
    instantiate: Instantiate,
    free_instance: FreeInstance,
    setup_experiment: SetupExperiment,
    enter_initialization_mode: Plain,
    exit_initialization_mode: Plain,
    terminate: Plain,
    get_real: GetReal,
    set_real: SetReal,
    set_integer: SetInt,
    set_boolean: SetInt,
    get_integer: GetInt,
    do_step: DoStep,
}

/// The type of a variable of the model description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    Other,
}

/// A loaded FMU (its extracted folder lives as long as it does).
pub struct Fmu {
    functions: Functions,
    /// Kept loaded for `functions`; dropped before the folder is removed.
    library: Option<libloading::Library>,
    pub guid: String,
    pub model_identifier: String,
    variables: HashMap<String, (u32, VarType)>,
    dir: PathBuf,
    resource_uri: String,
}

static EXTRACTIONS: AtomicU64 = AtomicU64::new(0);

fn extract(fmu: &Path) -> Result<PathBuf, String> {
    let stem = fmu
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "fmu".to_owned());
    let dir = std::env::temp_dir().join(format!(
        "fmu_benches-{}-{}-{stem}",
        std::process::id(),
        EXTRACTIONS.fetch_add(1, Ordering::Relaxed)
    ));
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
    archive
        .extract(&dir)
        .map_err(|e| format!("extracting {}: {e}", fmu.display()))?;
    Ok(dir)
}

/// (guid, modelIdentifier of CoSimulation, name -> (valueReference, type)).
type Description = (String, String, HashMap<String, (u32, VarType)>);

fn read_description(xml: &str) -> Result<Description, String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut guid = String::new();
    let mut model_identifier = String::new();
    let mut variables = HashMap::new();
    let mut current: Option<(String, u32)> = None;
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("modelDescription.xml: {e}"))?;
        let (element, is_start) = match &event {
            Event::Start(e) => (e, true),
            Event::Empty(e) => (e, false),
            Event::End(e) if e.name().as_ref() == "ScalarVariable" => {
                current = None;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        #[allow(deprecated)] // unescape_value: the descriptions here are plain XML 1.0
        let attribute = |name: &str| -> Option<String> {
            element
                .attributes()
                .flatten()
                .find(|a| AsRef::<str>::as_ref(&a.key) == name)
                .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
        };
        match AsRef::<str>::as_ref(&element.name()) {
            "fmiModelDescription" => guid = attribute("guid").unwrap_or_default(),
            "CoSimulation" => model_identifier = attribute("modelIdentifier").unwrap_or_default(),
            "ScalarVariable" => {
                let name = attribute("name").unwrap_or_default();
                let vr = attribute("valueReference")
                    .and_then(|v| v.parse::<u32>().ok())
                    .ok_or_else(|| format!("variable {name}: no valueReference"))?;
                if is_start {
                    current = Some((name, vr));
                }
            }
            kind @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration") => {
                if let Some((name, vr)) = current.take() {
                    let t = match kind {
                        "Real" => VarType::Real,
                        "Integer" => VarType::Integer,
                        "Boolean" => VarType::Boolean,
                        _ => VarType::Other,
                    };
                    variables.insert(name, (vr, t));
                }
            }
            _ => {}
        }
    }
    if guid.is_empty() || model_identifier.is_empty() {
        return Err("modelDescription.xml: no guid or no CoSimulation modelIdentifier".to_owned());
    }
    Ok((guid, model_identifier, variables))
}

/// Opens a shared library with RTLD_NOW | RTLD_GLOBAL (so that a library loaded later can use
/// its symbols: the pythonfmu export library expects libpython's symbols to be there).
pub fn preload_global(path: &Path) -> Result<(), String> {
    // SAFETY: loading a library runs its initializers; the caller names a trusted library.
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
    /// Extracts and loads `fmu` (a `.fmu` zip).
    pub fn load(fmu: &Path) -> Result<Self, String> {
        let dir = extract(fmu)?;
        let xml = std::fs::read_to_string(dir.join("modelDescription.xml"))
            .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
        let (guid, model_identifier, variables) = read_description(&xml)?;
        let so = dir
            .join("binaries/linux64")
            .join(format!("{model_identifier}.so"));
        // SAFETY: loading the FMU's library runs its initializers: the FMU is trusted code.
        let library = unsafe { libloading::Library::new(&so) }
            .map_err(|e| format!("{}: {e}", so.display()))?;
        macro_rules! symbol {
            ($name:literal) => {
                // SAFETY: the symbol is the FMI 2.0 function of that name, whose C signature
                // the alias type spells out (fmi2Functions.h).
                *unsafe { library.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|e| format!("{}: {}: {e}", so.display(), $name))?
            };
        }
        let functions = Functions {
            instantiate: symbol!("fmi2Instantiate"),
            free_instance: symbol!("fmi2FreeInstance"),
            setup_experiment: symbol!("fmi2SetupExperiment"),
            enter_initialization_mode: symbol!("fmi2EnterInitializationMode"),
            exit_initialization_mode: symbol!("fmi2ExitInitializationMode"),
            terminate: symbol!("fmi2Terminate"),
            get_real: symbol!("fmi2GetReal"),
            set_real: symbol!("fmi2SetReal"),
            set_integer: symbol!("fmi2SetInteger"),
            set_boolean: symbol!("fmi2SetBoolean"),
            get_integer: symbol!("fmi2GetInteger"),
            do_step: symbol!("fmi2DoStep"),
        };
        let resource_uri = format!("file://{}/resources", dir.display());
        Ok(Fmu {
            functions,
            library: Some(library),
            guid,
            model_identifier,
            variables,
            dir,
            resource_uri,
        })
    }

    /// The value reference and type of a variable.
    pub fn variable(&self, name: &str) -> Result<(u32, VarType), String> {
        self.variables
            .get(name)
            .copied()
            .ok_or_else(|| format!("{}: no variable {name}", self.model_identifier))
    }

    /// Value references of Real variables.
    pub fn reals(&self, names: &[String]) -> Result<Vec<u32>, String> {
        names
            .iter()
            .map(|n| match self.variable(n)? {
                (vr, VarType::Real) => Ok(vr),
                _ => Err(format!("{}: {n} is not a Real", self.model_identifier)),
            })
            .collect()
    }

    /// fmi2Instantiate (Co-Simulation, not visible, logging off).
    pub fn instantiate(&self, name: &str) -> Result<Instance<'_>, String> {
        let c_name = CString::new(name).map_err(|e| e.to_string())?;
        let guid = CString::new(self.guid.as_str()).map_err(|e| e.to_string())?;
        let resources = CString::new(self.resource_uri.as_str()).map_err(|e| e.to_string())?;
        // SAFETY: every pointer is valid for the call; the callbacks are 'static.
        let component = unsafe {
            (self.functions.instantiate)(
                c_name.as_ptr(),
                FMI2_COSIMULATION,
                guid.as_ptr(),
                resources.as_ptr(),
                &CALLBACKS,
                0,
                0,
            )
        };
        if component.is_null() {
            return Err(format!("{}: fmi2Instantiate failed", self.model_identifier));
        }
        Ok(Instance {
            functions: self.functions,
            component,
            fmu: self,
            name: name.to_owned(),
        })
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // Some FMUs (pythonfmu's) keep threads or interpreter state that an unload would pull
        // out from under them: keep the library mapped, only remove the folder.
        if let Some(library) = self.library.take() {
            std::mem::forget(library);
        }
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// A failed call: which, and its status.
fn failed(name: &str, call: &str, status: c_int) -> String {
    let status_name = usize::try_from(status)
        .ok()
        .and_then(|s| STATUS_NAMES.get(s))
        .copied()
        .unwrap_or("?");
    format!("[{name}] {call} returned fmi2{status_name}")
}

/// One instance. The hot calls are `#[inline]` and allocate nothing.
pub struct Instance<'a> {
    functions: Functions,
    component: Component,
    fmu: &'a Fmu,
    name: String,
}

impl Instance<'_> {
    fn check(&self, call: &str, status: c_int) -> Result<(), String> {
        if status <= FMI2_WARNING {
            Ok(())
        } else {
            Err(failed(&self.name, call, status))
        }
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

    /// Sets a parameter by name (Real, Integer or Boolean by its declared type).
    pub fn set_by_name(&mut self, name: &str, value: f64) -> Result<(), String> {
        let (vr, t) = self.fmu.variable(name)?;
        let vrs = [vr];
        // SAFETY: one value reference and one value.
        let status = unsafe {
            match t {
                VarType::Real => (self.functions.set_real)(self.component, vrs.as_ptr(), 1, &value),
                VarType::Integer => {
                    let v = value as c_int;
                    (self.functions.set_integer)(self.component, vrs.as_ptr(), 1, &v)
                }
                VarType::Boolean => {
                    let v = c_int::from(value != 0.0);
                    (self.functions.set_boolean)(self.component, vrs.as_ptr(), 1, &v)
                }
                VarType::Other => return Err(format!("{name}: unsupported type")),
            }
        };
        self.check("fmi2Set*", status)
    }

    /// Reads an Integer by name.
    pub fn get_integer_by_name(&mut self, name: &str) -> Result<i32, String> {
        let (vr, _) = self.fmu.variable(name)?;
        let mut v: c_int = 0;
        // SAFETY: one value reference and one value.
        let status = unsafe { (self.functions.get_integer)(self.component, &vr, 1, &mut v) };
        self.check("fmi2GetInteger", status)?;
        Ok(v)
    }

    #[inline]
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), String> {
        let n = vr.len().min(values.len());
        // SAFETY: both slices hold at least n elements.
        let status =
            unsafe { (self.functions.set_real)(self.component, vr.as_ptr(), n, values.as_ptr()) };
        if status == FMI2_OK {
            Ok(())
        } else {
            self.check("fmi2SetReal", status)
        }
    }

    #[inline]
    pub fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), String> {
        let n = vr.len().min(values.len());
        // SAFETY: both slices hold at least n elements.
        let status = unsafe {
            (self.functions.get_real)(self.component, vr.as_ptr(), n, values.as_mut_ptr())
        };
        if status == FMI2_OK {
            Ok(())
        } else {
            self.check("fmi2GetReal", status)
        }
    }

    #[inline]
    pub fn do_step(&mut self, time: f64, h: f64) -> Result<(), String> {
        // SAFETY: a live component of this library.
        let status = unsafe { (self.functions.do_step)(self.component, time, h, 1) };
        if status == FMI2_OK {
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
    }
}
