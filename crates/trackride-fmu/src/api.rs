//! The FMI 3.0 C API (fmi3Functions.h, fmi3FunctionTypes.h,
//! fmi3PlatformTypes.h of the standard), every function of it exported with
//! its standard name and signature: the co-simulation interface over
//! [`Instance`], the rest answering `fmi3Error` (or `NULL` for the other
//! instantiation functions) with a logged message.
//!
//! No panic crosses the boundary: every body runs under `catch_unwind`, a
//! panic is logged and returned as `fmi3Error`, and the instance is failed.
//! Null pointers and array lengths are checked before use.

#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use crate::config::{CONFIG_FILE, VEHICLE_FILE};
use crate::description::LOG_CATEGORIES;
use crate::instance::{Instance, Snapshot, State};
use crate::model::{ExportedModel, FmuError};

/// `fmi3Status`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi3Status {
    /// `fmi3OK`.
    Ok = 0,
    /// `fmi3Warning`.
    Warning = 1,
    /// `fmi3Discard`.
    Discard = 2,
    /// `fmi3Error`.
    Error = 3,
    /// `fmi3Fatal`.
    Fatal = 4,
}

/// `fmi3DependencyKind`'s `fmi3Dependent`: no particular structure.
pub const FMI3_DEPENDENT: i32 = 5;

/// `fmi3LogMessageCallback`.
pub type LogMessageCallback = Option<
    unsafe extern "C" fn(
        instance_environment: *mut c_void,
        status: Fmi3Status,
        category: *const c_char,
        message: *const c_char,
    ),
>;

/// `fmi3ValueReference`.
pub type ValueReference = u32;

/// The FMI version this binary implements.
static VERSION: &CStr = c"3.0";

/// An instance with the importer's logger.
struct Handle {
    instance: Instance,
    log: Logger,
}

/// The importer's `logMessage` and `instanceEnvironment`.
#[derive(Clone, Copy)]
struct Logger {
    callback: LogMessageCallback,
    environment: *mut c_void,
}

impl Logger {
    fn log(&self, status: Fmi3Status, category: &str, message: &str) {
        if let Some(f) = self.callback {
            let category = CString::new(category).unwrap_or_default();
            let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
            // SAFETY: the importer's callback, with valid C strings that
            // outlive the call.
            unsafe {
                f(
                    self.environment,
                    status,
                    category.as_ptr(),
                    message.as_ptr(),
                )
            };
        }
    }

    fn error(&self, message: &str) {
        self.log(Fmi3Status::Error, "logStatusError", message);
    }
}

/// The message of a caught panic.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Run `body` on the instance behind `instance` (`fmi3Instance`): a null
/// instance is `fmi3Error`; an `Err(message)` is logged and `fmi3Error`; a
/// panic is logged, fails the instance and is `fmi3Error`.
unsafe fn with_instance(
    instance: *mut c_void,
    call: &str,
    body: impl FnOnce(&mut Handle) -> Result<Fmi3Status, String>,
) -> Fmi3Status {
    if instance.is_null() {
        return Fmi3Status::Error;
    }
    let handle = instance.cast::<Handle>();
    // SAFETY: a non-null instance is one fmi3InstantiateCoSimulation
    // returned and fmi3FreeInstance has not freed (the importer's duty).
    let result = catch_unwind(AssertUnwindSafe(|| body(unsafe { &mut *handle })));
    // SAFETY: as above; the body's borrow has ended.
    let h = unsafe { &mut *handle };
    match result {
        Ok(Ok(status)) => status,
        Ok(Err(message)) => {
            h.log
                .error(&format!("{}: {call}: {message}", h.instance.name));
            Fmi3Status::Error
        }
        Err(payload) => {
            h.instance.fail();
            h.log.error(&format!(
                "{}: {call}: internal error (a bug in trackride-fmu): {}",
                h.instance.name,
                panic_message(payload.as_ref())
            ));
            Fmi3Status::Error
        }
    }
}

/// The slice behind a C array of `n` elements; empty for `n = 0` (a null
/// pointer allowed then).
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("{what} is NULL for {n} elements"))
    } else {
        // SAFETY: the importer passes an array of n elements.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// As [`slice`], mutable.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("{what} is NULL for {n} elements"))
    } else {
        // SAFETY: the importer passes an array of n elements.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A C string argument, `None` when null or not UTF-8.
unsafe fn text<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the importer passes a NUL-terminated string.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// Write through an output pointer when it is not null.
unsafe fn put<T>(p: *mut T, v: T) {
    if !p.is_null() {
        // SAFETY: the importer passes a valid pointer or NULL.
        unsafe { p.write(v) };
    }
}

/// `fmi3GetVersion`: `"3.0"`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// `fmi3SetDebugLogging`: `logEvents` (each step) on or off; with
/// categories, only those named (all of them must be declared ones).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: *mut c_void,
    loggingOn: bool,
    nCategories: usize,
    categories: *const *const c_char,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3SetDebugLogging", |h| {
            let cats = slice(categories, nCategories, "categories")?;
            let mut events = nCategories == 0;
            for &c in cats {
                let name = text(c).ok_or("a category is NULL or not UTF-8")?;
                if !LOG_CATEGORIES.iter().any(|(n, _)| *n == name) {
                    return Err(format!("unknown log category {name:?}"));
                }
                events |= name == "logEvents";
            }
            h.instance.debug = loggingOn && events;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// The resources folder from `resourcePath` (a native path, normally with
/// a trailing separator; a `file://` URI is accepted too).
fn resource_dir(path: &str) -> PathBuf {
    let path = path.strip_prefix("file://").unwrap_or(path);
    PathBuf::from(path)
}

/// Read a resource file.
fn read_resource(dir: &Path, name: &str) -> Result<String, FmuError> {
    let path = dir.join(name);
    std::fs::read_to_string(&path).map_err(|e| FmuError::Read {
        path: path.display().to_string(),
        reason: e.to_string(),
    })
}

/// The model of the resources in `dir`, its token checked against `token`.
fn load_resources(dir: &Path, token: &str) -> Result<ExportedModel, FmuError> {
    let vehicle = read_resource(dir, VEHICLE_FILE)?;
    let config = read_resource(dir, CONFIG_FILE)?;
    let label = dir.join(VEHICLE_FILE).display().to_string();
    let model = ExportedModel::load(&vehicle, &label, &config)?;
    if model.token != token {
        return Err(FmuError::Token {
            given: token.to_string(),
            expected: model.token,
        });
    }
    Ok(model)
}

/// `fmi3InstantiateCoSimulation`: read `resources/vehicle.toml` and
/// `resources/trackride-fmu.toml`, check `instantiationToken` against them,
/// prepare the vehicle at rest. `NULL` (with the reason logged) on failure.
/// Event mode, early return and intermediate updates are not provided:
/// `eventModeUsed` and `earlyReturnAllowed` are ignored (the model
/// description says so) and `intermediateUpdate` is never called.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: *const c_char,
    instantiationToken: *const c_char,
    resourcePath: *const c_char,
    _visible: bool,
    loggingOn: bool,
    _eventModeUsed: bool,
    _earlyReturnAllowed: bool,
    _requiredIntermediateVariables: *const ValueReference,
    _nRequiredIntermediateVariables: usize,
    instanceEnvironment: *mut c_void,
    logMessage: LogMessageCallback,
    _intermediateUpdate: *const c_void,
) -> *mut c_void {
    let log = Logger {
        callback: logMessage,
        environment: instanceEnvironment,
    };
    let made = catch_unwind(AssertUnwindSafe(|| -> Result<Box<Handle>, String> {
        // SAFETY: C strings from the importer, or NULL.
        let (name, token, resources) = unsafe {
            (
                text(instanceName),
                text(instantiationToken),
                text(resourcePath),
            )
        };
        let name = name.ok_or("instanceName is NULL or not UTF-8")?;
        let token = token.ok_or("instantiationToken is NULL or not UTF-8")?;
        let resources = resources.ok_or(
            "resourcePath is NULL: the FMU needs its resources/ folder (vehicle.toml, trackride-fmu.toml)",
        )?;
        let model =
            load_resources(&resource_dir(resources), token).map_err(|e| format!("{name}: {e}"))?;
        for w in &model.warnings {
            log.log(
                Fmi3Status::Warning,
                "logStatusWarning",
                &format!("{name}: {w}"),
            );
        }
        let mut instance = Instance::new(name.to_string(), model);
        instance.debug = loggingOn;
        Ok(Box::new(Handle { instance, log }))
    }));
    match made {
        Ok(Ok(h)) => Box::into_raw(h).cast(),
        Ok(Err(message)) => {
            log.error(&format!("fmi3InstantiateCoSimulation: {message}"));
            std::ptr::null_mut()
        }
        Err(payload) => {
            log.error(&format!(
                "fmi3InstantiateCoSimulation: internal error (a bug in trackride-fmu): {}",
                panic_message(payload.as_ref())
            ));
            std::ptr::null_mut()
        }
    }
}

/// `fmi3InstantiateModelExchange`: not provided (co-simulation only): `NULL`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: *const c_char,
    _instantiationToken: *const c_char,
    _resourcePath: *const c_char,
    _visible: bool,
    _loggingOn: bool,
    instanceEnvironment: *mut c_void,
    logMessage: LogMessageCallback,
) -> *mut c_void {
    Logger {
        callback: logMessage,
        environment: instanceEnvironment,
    }
    .error("fmi3InstantiateModelExchange: this FMU provides co-simulation only");
    std::ptr::null_mut()
}

/// `fmi3InstantiateScheduledExecution`: not provided (co-simulation only): `NULL`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: *const c_char,
    _instantiationToken: *const c_char,
    _resourcePath: *const c_char,
    _visible: bool,
    _loggingOn: bool,
    instanceEnvironment: *mut c_void,
    logMessage: LogMessageCallback,
    _clockUpdate: *const c_void,
    _lockPreemption: *const c_void,
    _unlockPreemption: *const c_void,
) -> *mut c_void {
    Logger {
        callback: logMessage,
        environment: instanceEnvironment,
    }
    .error("fmi3InstantiateScheduledExecution: this FMU provides co-simulation only");
    std::ptr::null_mut()
}

/// `fmi3FreeInstance`: the instance and everything it holds (NULL is a no-op).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: *mut c_void) {
    if instance.is_null() {
        return;
    }
    // SAFETY: an instance fmi3InstantiateCoSimulation returned, freed once.
    let h = unsafe { Box::from_raw(instance.cast::<Handle>()) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(h)));
}

/// `fmi3EnterInitializationMode`: the time starts at `startTime`; the
/// tolerance and stop time are not used (the export fixes the solver).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: *mut c_void,
    _toleranceDefined: bool,
    _tolerance: f64,
    startTime: f64,
    _stopTimeDefined: bool,
    _stopTime: f64,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3EnterInitializationMode", |h| {
            h.instance.enter_initialization(startTime)?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3ExitInitializationMode`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: *mut c_void) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3ExitInitializationMode", |h| {
            h.instance.exit_initialization()?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3Terminate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(instance: *mut c_void) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3Terminate", |h| {
            h.instance.terminate()?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3Reset`: back to Instantiated, at rest, every input and the speed
/// parameter at their start values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(instance: *mut c_void) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3Reset", |h| {
            h.instance.reset();
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3DoStep`: advance from `currentCommunicationPoint` (the instance's
/// time) by `communicationStepSize` with the inputs set now, the road
/// heights moving on at the road velocities and the forces held. Never
/// asks for event handling, never terminates, never returns early.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: *mut c_void,
    currentCommunicationPoint: f64,
    communicationStepSize: f64,
    _noSetFMUStatePriorToCurrentPoint: bool,
    eventHandlingNeeded: *mut bool,
    terminateSimulation: *mut bool,
    earlyReturn: *mut bool,
    lastSuccessfulTime: *mut f64,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3DoStep", |h| {
            put(eventHandlingNeeded, false);
            put(terminateSimulation, false);
            put(earlyReturn, false);
            let t = h
                .instance
                .do_step(currentCommunicationPoint, communicationStepSize);
            put(
                lastSuccessfulTime,
                *t.as_ref().unwrap_or(&currentCommunicationPoint),
            );
            t?;
            if h.instance.debug {
                h.log
                    .log(Fmi3Status::Ok, "logEvents", &h.instance.stats_line());
            }
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3GetFloat64`: time, the speed parameter, inputs and outputs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: *mut c_void,
    valueReferences: *const ValueReference,
    nValueReferences: usize,
    values: *mut f64,
    nValues: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3GetFloat64", |h| {
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            let out = slice_mut(values, nValues, "values")?;
            h.instance.get_float64(vrs, out)?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3SetFloat64`: the inputs, and the speed parameter before Step Mode.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: *mut c_void,
    valueReferences: *const ValueReference,
    nValueReferences: usize,
    values: *const f64,
    nValues: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3SetFloat64", |h| {
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            let v = slice(values, nValues, "values")?;
            h.instance.set_float64(vrs, v)?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3GetString`: the vehicle's name and hash.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetString(
    instance: *mut c_void,
    valueReferences: *const ValueReference,
    nValueReferences: usize,
    values: *mut *const c_char,
    nValues: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3GetString", |h| {
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            let out = slice_mut(values, nValues, "values")?;
            h.instance.get_string(vrs, out)?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3SetString`: refused (the String variables are constants).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetString(
    instance: *mut c_void,
    valueReferences: *const ValueReference,
    nValueReferences: usize,
    _values: *const *const c_char,
    _nValues: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3SetString", |h| {
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            h.instance.set_string(vrs)?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// A getter or setter of a type the FMU has no variable of: `fmi3OK` for
/// no value references, otherwise `fmi3Error` naming the first.
unsafe fn no_variable_of_type(
    instance: *mut c_void,
    call: &str,
    type_name: &str,
    valueReferences: *const ValueReference,
    nValueReferences: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, call, |_| {
            let vrs = slice(valueReferences, nValueReferences, "valueReferences")?;
            match vrs.first() {
                None => Ok(Fmi3Status::Ok),
                Some(vr) => Err(format!(
                    "value reference {vr} is not a variable of type {type_name}: the FMU has Float64 and String variables only"
                )),
            }
        })
    }
}

/// Getters and setters of the types the FMU has no variable of.
macro_rules! absent_type_accessors {
    ($($get:ident, $set:ident, $t:ty, $name:literal;)*) => {$(
        #[doc = concat!("`", stringify!($get), "`: the FMU has no ", $name, " variable.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            instance: *mut c_void,
            valueReferences: *const ValueReference,
            nValueReferences: usize,
            _values: *mut $t,
            _nValues: usize,
        ) -> Fmi3Status {
            unsafe {
                no_variable_of_type(instance, stringify!($get), $name, valueReferences, nValueReferences)
            }
        }

        #[doc = concat!("`", stringify!($set), "`: the FMU has no ", $name, " variable.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            instance: *mut c_void,
            valueReferences: *const ValueReference,
            nValueReferences: usize,
            _values: *const $t,
            _nValues: usize,
        ) -> Fmi3Status {
            unsafe {
                no_variable_of_type(instance, stringify!($set), $name, valueReferences, nValueReferences)
            }
        }
    )*};
}

absent_type_accessors! {
    fmi3GetFloat32, fmi3SetFloat32, f32, "Float32";
    fmi3GetInt8, fmi3SetInt8, i8, "Int8";
    fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8";
    fmi3GetInt16, fmi3SetInt16, i16, "Int16";
    fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16";
    fmi3GetInt32, fmi3SetInt32, i32, "Int32";
    fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32";
    fmi3GetInt64, fmi3SetInt64, i64, "Int64";
    fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64";
    fmi3GetBoolean, fmi3SetBoolean, bool, "Boolean";
}

/// `fmi3GetBinary`: the FMU has no Binary variable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: *mut c_void,
    valueReferences: *const ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    _values: *mut *const u8,
    _nValues: usize,
) -> Fmi3Status {
    unsafe {
        no_variable_of_type(
            instance,
            "fmi3GetBinary",
            "Binary",
            valueReferences,
            nValueReferences,
        )
    }
}

/// `fmi3SetBinary`: the FMU has no Binary variable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: *mut c_void,
    valueReferences: *const ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const *const u8,
    _nValues: usize,
) -> Fmi3Status {
    unsafe {
        no_variable_of_type(
            instance,
            "fmi3SetBinary",
            "Binary",
            valueReferences,
            nValueReferences,
        )
    }
}

/// `fmi3GetClock`: the FMU has no Clock variable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetClock(
    instance: *mut c_void,
    valueReferences: *const ValueReference,
    nValueReferences: usize,
    _values: *mut bool,
) -> Fmi3Status {
    unsafe {
        no_variable_of_type(
            instance,
            "fmi3GetClock",
            "Clock",
            valueReferences,
            nValueReferences,
        )
    }
}

/// `fmi3SetClock`: the FMU has no Clock variable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetClock(
    instance: *mut c_void,
    valueReferences: *const ValueReference,
    nValueReferences: usize,
    _values: *const bool,
) -> Fmi3Status {
    unsafe {
        no_variable_of_type(
            instance,
            "fmi3SetClock",
            "Clock",
            valueReferences,
            nValueReferences,
        )
    }
}

/// `fmi3GetNumberOfVariableDependencies`: of an output, its direct
/// dependencies on the inputs (as the model structure lists them).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: *mut c_void,
    valueReference: ValueReference,
    nDependencies: *mut usize,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3GetNumberOfVariableDependencies", |h| {
            if nDependencies.is_null() {
                return Err("nDependencies is NULL".into());
            }
            let n = h.instance.dependencies(valueReference)?.len();
            put(nDependencies, n);
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3GetVariableDependencies`: the inputs of an output, scalar element
/// indices 0, kind `fmi3Dependent`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: *mut c_void,
    dependent: ValueReference,
    elementIndicesOfDependent: *mut usize,
    independents: *mut ValueReference,
    elementIndicesOfIndependents: *mut usize,
    dependencyKinds: *mut i32,
    nDependencies: usize,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3GetVariableDependencies", |h| {
            let deps = h.instance.dependencies(dependent)?;
            if nDependencies != deps.len() {
                return Err(format!(
                    "nDependencies = {nDependencies}, but value reference {dependent} has {} (fmi3GetNumberOfVariableDependencies)",
                    deps.len()
                ));
            }
            let n = deps.len();
            let e_dep = slice_mut(elementIndicesOfDependent, n, "elementIndicesOfDependent")?;
            let ind = slice_mut(independents, n, "independents")?;
            let e_ind = slice_mut(
                elementIndicesOfIndependents,
                n,
                "elementIndicesOfIndependents",
            )?;
            let kinds = slice_mut(dependencyKinds, n, "dependencyKinds")?;
            for (i, &vr) in deps.iter().enumerate() {
                e_dep[i] = 0;
                ind[i] = vr;
                e_ind[i] = 0;
                kinds[i] = FMI3_DEPENDENT;
            }
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3GetFMUState`: a copy of everything that moves; into `*FMUState`
/// when it holds one already, else a new one.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: *mut c_void,
    FMUState: *mut *mut c_void,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3GetFMUState", |h| {
            if FMUState.is_null() {
                return Err("FMUState is NULL".into());
            }
            let snapshot = h.instance.snapshot();
            let old = *FMUState;
            if old.is_null() {
                *FMUState = Box::into_raw(Box::new(snapshot)).cast();
            } else {
                // SAFETY: a state this function made and the importer has not freed.
                *old.cast::<Snapshot>() = snapshot;
            }
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3SetFMUState`: back to a saved state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: *mut c_void,
    FMUState: *mut c_void,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3SetFMUState", |h| {
            if FMUState.is_null() {
                return Err("FMUState is NULL".into());
            }
            // SAFETY: a state fmi3GetFMUState made and the importer has not freed.
            h.instance.restore(&*FMUState.cast::<Snapshot>());
            Ok(Fmi3Status::Ok)
        })
    }
}

/// `fmi3FreeFMUState`: free a saved state and set `*FMUState` to NULL.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: *mut c_void,
    FMUState: *mut *mut c_void,
) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3FreeFMUState", |_| {
            if FMUState.is_null() || (*FMUState).is_null() {
                return Ok(Fmi3Status::Ok);
            }
            // SAFETY: a state fmi3GetFMUState made, freed once.
            drop(Box::from_raw((*FMUState).cast::<Snapshot>()));
            *FMUState = std::ptr::null_mut();
            Ok(Fmi3Status::Ok)
        })
    }
}

/// A function of an interface or capability the FMU does not provide:
/// `fmi3Error` with a message.
unsafe fn not_provided(instance: *mut c_void, call: &str, why: &str) -> Fmi3Status {
    unsafe { with_instance(instance, call, |_| Err(format!("not provided: {why}"))) }
}

/// Functions the FMU does not provide, with their FMI 3.0 arguments.
macro_rules! not_provided {
    ($($name:ident($($arg:ident: $t:ty),*) => $why:literal;)*) => {$(
        #[doc = concat!("`", stringify!($name), "`: not provided (", $why, "): `fmi3Error`.")]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: *mut c_void, $($arg: $t),*) -> Fmi3Status {
            $(let _ = $arg;)*
            unsafe { not_provided(instance, stringify!($name), $why) }
        }
    )*};
}

not_provided! {
    fmi3EnterEventMode() => "hasEventMode is false";
    fmi3EnterConfigurationMode() => "the FMU has no structural parameters";
    fmi3ExitConfigurationMode() => "the FMU has no structural parameters";
    fmi3EvaluateDiscreteStates() => "hasEventMode is false";
    fmi3UpdateDiscreteStates(
        discreteStatesNeedUpdate: *mut bool,
        terminateSimulation: *mut bool,
        nominalsOfContinuousStatesChanged: *mut bool,
        valuesOfContinuousStatesChanged: *mut bool,
        nextEventTimeDefined: *mut bool,
        nextEventTime: *mut f64
    ) => "hasEventMode is false";
    fmi3SerializedFMUStateSize(FMUState: *mut c_void, size: *mut usize) => "canSerializeFMUState is false";
    fmi3SerializeFMUState(FMUState: *mut c_void, serializedState: *mut u8, size: usize) => "canSerializeFMUState is false";
    fmi3DeserializeFMUState(serializedState: *const u8, size: usize, FMUState: *mut *mut c_void) => "canSerializeFMUState is false";
    fmi3GetDirectionalDerivative(
        unknowns: *const ValueReference,
        nUnknowns: usize,
        knowns: *const ValueReference,
        nKnowns: usize,
        seed: *const f64,
        nSeed: usize,
        sensitivity: *mut f64,
        nSensitivity: usize
    ) => "providesDirectionalDerivatives is false";
    fmi3GetAdjointDerivative(
        unknowns: *const ValueReference,
        nUnknowns: usize,
        knowns: *const ValueReference,
        nKnowns: usize,
        seed: *const f64,
        nSeed: usize,
        sensitivity: *mut f64,
        nSensitivity: usize
    ) => "providesAdjointDerivatives is false";
    fmi3GetIntervalDecimal(
        valueReferences: *const ValueReference,
        nValueReferences: usize,
        intervals: *mut f64,
        qualifiers: *mut i32
    ) => "the FMU has no clocks";
    fmi3GetIntervalFraction(
        valueReferences: *const ValueReference,
        nValueReferences: usize,
        counters: *mut u64,
        resolutions: *mut u64,
        qualifiers: *mut i32
    ) => "the FMU has no clocks";
    fmi3GetShiftDecimal(
        valueReferences: *const ValueReference,
        nValueReferences: usize,
        shifts: *mut f64
    ) => "the FMU has no clocks";
    fmi3GetShiftFraction(
        valueReferences: *const ValueReference,
        nValueReferences: usize,
        counters: *mut u64,
        resolutions: *mut u64
    ) => "the FMU has no clocks";
    fmi3SetIntervalDecimal(
        valueReferences: *const ValueReference,
        nValueReferences: usize,
        intervals: *const f64
    ) => "the FMU has no clocks";
    fmi3SetIntervalFraction(
        valueReferences: *const ValueReference,
        nValueReferences: usize,
        counters: *const u64,
        resolutions: *const u64
    ) => "the FMU has no clocks";
    fmi3SetShiftDecimal(
        valueReferences: *const ValueReference,
        nValueReferences: usize,
        shifts: *const f64
    ) => "the FMU has no clocks";
    fmi3SetShiftFraction(
        valueReferences: *const ValueReference,
        nValueReferences: usize,
        counters: *const u64,
        resolutions: *const u64
    ) => "the FMU has no clocks";
    fmi3EnterContinuousTimeMode() => "co-simulation only, no model exchange";
    fmi3CompletedIntegratorStep(
        noSetFMUStatePriorToCurrentPoint: bool,
        enterEventMode: *mut bool,
        terminateSimulation: *mut bool
    ) => "co-simulation only, no model exchange";
    fmi3SetTime(time: f64) => "co-simulation only, no model exchange";
    fmi3SetContinuousStates(continuousStates: *const f64, nContinuousStates: usize) => "co-simulation only, no model exchange";
    fmi3GetContinuousStateDerivatives(derivatives: *mut f64, nContinuousStates: usize) => "co-simulation only, no model exchange";
    fmi3GetEventIndicators(eventIndicators: *mut f64, nEventIndicators: usize) => "co-simulation only, no model exchange";
    fmi3GetContinuousStates(continuousStates: *mut f64, nContinuousStates: usize) => "co-simulation only, no model exchange";
    fmi3GetNominalsOfContinuousStates(nominals: *mut f64, nContinuousStates: usize) => "co-simulation only, no model exchange";
    fmi3GetNumberOfEventIndicators(nEventIndicators: *mut usize) => "co-simulation only, no model exchange";
    fmi3GetNumberOfContinuousStates(nContinuousStates: *mut usize) => "co-simulation only, no model exchange";
    fmi3GetOutputDerivatives(
        valueReferences: *const ValueReference,
        nValueReferences: usize,
        orders: *const i32,
        values: *mut f64,
        nValues: usize
    ) => "maxOutputDerivativeOrder is 0";
    fmi3ActivateModelPartition(clockReference: ValueReference, activationTime: f64) => "co-simulation only, no scheduled execution";
}

/// `fmi3EnterStepMode`: `fmi3OK` in Step Mode (there is no event mode to
/// leave), `fmi3Error` elsewhere.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: *mut c_void) -> Fmi3Status {
    unsafe {
        with_instance(instance, "fmi3EnterStepMode", |h| {
            if h.instance.state() == State::Step {
                Ok(Fmi3Status::Ok)
            } else {
                Err(
                    "the FMU has no event mode: Step Mode follows fmi3ExitInitializationMode"
                        .into(),
                )
            }
        })
    }
}
