//! The FMI 2.0 C types, declared in Rust.
//!
//! These mirror `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h` of the FMI 2.0 standard
//! (FMI 2.0.4, section 2.1.2 "Platform Dependent Definitions" and 2.1.3 "Status Returned by
//! Functions"). The type names are the C names so that they can be found next to the spec;
//! Rust-side field and variant names are snake/camel case as usual, the layout is what counts.
//!
//! Enumerations that the *master* passes in (`fmi2Type`, `fmi2StatusKind`) are plain `c_int`s
//! with constants: a C caller may pass any integer, and an out-of-range value in a Rust enum
//! would be undefined behaviour. [`fmi2Status`], which only the FMU produces, is a
//! `#[repr(C)]` enum.

#![allow(non_camel_case_types)]

use core::ffi::{c_char, c_int, c_uint, c_void, CStr};

/// Pointer to an FMU instance (`void*`).
pub type fmi2Component = *mut c_void;
/// Pointer to the master's environment, passed back in callbacks (`void*`).
pub type fmi2ComponentEnvironment = *mut c_void;
/// Pointer to a saved FMU state (`void*`).
pub type fmi2FMUstate = *mut c_void;
/// Value reference of a variable (`unsigned int`).
pub type fmi2ValueReference = c_uint;
/// `double`.
pub type fmi2Real = f64;
/// `int`.
pub type fmi2Integer = c_int;
/// `int`: [`FMI2_TRUE`] or [`FMI2_FALSE`].
pub type fmi2Boolean = c_int;
/// `char`.
pub type fmi2Char = c_char;
/// `const fmi2Char*`, NUL-terminated, UTF-8.
pub type fmi2String = *const fmi2Char;
/// `char`, used for serialized FMU states.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: fmi2Boolean = 0;

/// `fmi2TypesPlatform`, returned by `fmi2GetTypesPlatform` (section 2.1.2).
pub const FMI2_TYPES_PLATFORM: &CStr = c"default";
/// `fmi2Version`, returned by `fmi2GetVersion` (section 2.1.4).
pub const FMI2_VERSION: &CStr = c"2.0";

/// `fmi2Status` (section 2.1.3), ordered by severity.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi2Status {
    /// `fmi2OK`: all well.
    OK = 0,
    /// `fmi2Warning`: things are not quite right, but the computation can continue.
    Warning = 1,
    /// `fmi2Discard`: for co-simulation, the step was not (fully) completed.
    Discard = 2,
    /// `fmi2Error`: the instance cannot continue (state Error); only reset/free/get/restore.
    Error = 3,
    /// `fmi2Fatal`: model computations of all instances are corrupted.
    Fatal = 4,
    /// `fmi2Pending`: an asynchronous `fmi2DoStep` is running (never returned here).
    Pending = 5,
}

impl fmi2Status {
    /// The C name of the status, e.g. `"fmi2Error"`.
    pub const fn name(self) -> &'static str {
        match self {
            fmi2Status::OK => "fmi2OK",
            fmi2Status::Warning => "fmi2Warning",
            fmi2Status::Discard => "fmi2Discard",
            fmi2Status::Error => "fmi2Error",
            fmi2Status::Fatal => "fmi2Fatal",
            fmi2Status::Pending => "fmi2Pending",
        }
    }
}

/// `fmi2Type` as received from the master: [`FMI2_MODEL_EXCHANGE`] or [`FMI2_CO_SIMULATION`].
pub type fmi2Type = c_int;
/// `fmi2ModelExchange`.
pub const FMI2_MODEL_EXCHANGE: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: fmi2Type = 1;

/// `fmi2StatusKind` as received from the master (section 4.2.3).
pub type fmi2StatusKind = c_int;
/// `fmi2DoStepStatus`.
pub const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const FMI2_TERMINATED: fmi2StatusKind = 3;

/// `fmi2CallbackLogger` (section 2.1.5): `message` is a printf format string followed by its
/// arguments. This harness always calls it with the format `"%s"` and the message as the one
/// argument, so user text is never interpreted as a format.
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    component_environment: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    ...
);
/// `fmi2CallbackAllocateMemory` (`calloc`-like). Never used by this harness.
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory`. Never used by this harness.
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
/// `fmi2StepFinished`, for asynchronous `fmi2DoStep`. Never used by this harness.
pub type fmi2StepFinished = unsafe extern "C" fn(component_environment: fmi2ComponentEnvironment, status: fmi2Status);

/// `fmi2CallbackFunctions` (section 2.1.5). Every function pointer may be NULL (`None`): the
/// harness declares `canNotUseMemoryManagementFunctions="true"` and logs nothing without a
/// logger.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    /// `logger`.
    pub logger: Option<fmi2CallbackLogger>,
    /// `allocateMemory`.
    pub allocate_memory: Option<fmi2CallbackAllocateMemory>,
    /// `freeMemory`.
    pub free_memory: Option<fmi2CallbackFreeMemory>,
    /// `stepFinished`.
    pub step_finished: Option<fmi2StepFinished>,
    /// `componentEnvironment`, passed back as the first argument of `logger`.
    pub component_environment: fmi2ComponentEnvironment,
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::mem::{align_of, size_of};

    #[test]
    fn layout_matches_the_c_headers_on_this_platform() {
        assert_eq!(size_of::<fmi2Status>(), size_of::<c_int>());
        assert_eq!(size_of::<fmi2CallbackFunctions>(), 5 * size_of::<*mut c_void>());
        assert_eq!(align_of::<fmi2CallbackFunctions>(), align_of::<*mut c_void>());
        assert_eq!(size_of::<fmi2ValueReference>(), 4);
        assert_eq!(size_of::<fmi2Boolean>(), 4);
    }
}
