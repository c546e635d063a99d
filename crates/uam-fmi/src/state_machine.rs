//! The FMI 2.0 Co-Simulation state machine as data.
//!
//! FMI 2.0.4 section 4.2.4 ("State Machine of Calling Sequence from Master to Slave") draws the
//! states of a slave and, in its table, marks for every function the states in which a call is
//! allowed. [`Function::allowed_states`] is that table, one [`StateMask`] per function, and
//! [`Function::next_state`] holds the transitions a successful call makes. The entry points in
//! [`crate::ffi`] check the mask before doing anything else: an illegal call is logged as
//! `"Illegal call sequence: fmi2X not allowed in state Y"` and returns `fmi2Error`.
//!
//! The chart's pseudo-state "start and end" (no instance exists) is not a [`State`]: only
//! `fmi2Instantiate`, `fmi2GetTypesPlatform` and `fmi2GetVersion` can be called there, and
//! they take no instance. `StepInProgress` exists for completeness but is never entered:
//! `fmi2DoStep` runs synchronously (`canRunAsynchronuously="false"`).

use serde::{Deserialize, Serialize};

/// A state of the slave (section 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`: start values and `fmi2SetupExperiment`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for the next `fmi2DoStep` (the chart's "slaveInitialized/stepComplete").
    StepComplete,
    /// An asynchronous `fmi2DoStep` is running (never entered by this harness).
    StepInProgress,
    /// `fmi2DoStep` returned `fmi2Discard`.
    StepFailed,
    /// `fmi2CancelStep` was called (never entered by this harness).
    StepCanceled,
    /// After `fmi2Terminate`.
    Terminated,
    /// A function returned `fmi2Error`.
    Error,
    /// A function returned `fmi2Fatal`.
    Fatal,
}

impl State {
    /// Every state, in declaration order.
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// The state's name as used in log messages.
    pub const fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::StepInProgress => "StepInProgress",
            State::StepFailed => "StepFailed",
            State::StepCanceled => "StepCanceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    /// Whether inputs may be set in this state (section 4.2.4: before and during
    /// initialization, and between steps).
    #[inline]
    pub const fn accepts_inputs(self) -> bool {
        matches!(
            self,
            State::Instantiated | State::InitializationMode | State::StepComplete
        )
    }

    const fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

/// A set of [`State`]s.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateMask(u16);

impl StateMask {
    /// No state.
    pub const NONE: StateMask = StateMask(0);

    /// The set of the given states.
    pub const fn of(states: &[State]) -> StateMask {
        let mut bits = 0;
        let mut i = 0;
        while i < states.len() {
            bits |= states[i].bit();
            i += 1;
        }
        StateMask(bits)
    }

    /// Whether `state` is in the set.
    #[inline]
    pub const fn contains(self, state: State) -> bool {
        self.0 & state.bit() != 0
    }
}

use State::*;

/// Every state in which an instance exists, except `Fatal` (the table's row for
/// `fmi2SetDebugLogging`).
const ALIVE: StateMask = StateMask::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// `ALIVE` without `StepInProgress` (the row for `fmi2FreeInstance`, `fmi2Reset` and the FMU
/// state functions).
const NOT_BUSY: StateMask = StateMask::of(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// The row for the `fmi2Get{Real,Integer,Boolean,String}` functions and
/// `fmi2GetDirectionalDerivative`. In `StepFailed`, `StepCanceled`, `Terminated` and `Error`
/// the values are "for debugging only" but the call is legal.
const READABLE: StateMask = StateMask::of(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// The row for the `fmi2Set{Real,Integer,Boolean,String}` functions. Which *variables* may be
/// set in each state is decided per variable in [`crate::variables::ScalarVariable::settable_in`].
const WRITABLE: StateMask = StateMask::of(&[Instantiated, InitializationMode, StepComplete]);
/// The row for the `fmi2Get*Status` functions.
const STATUS: StateMask = StateMask::of(&[StepComplete, StepInProgress, StepFailed, Terminated]);

/// The FMI 2.0 Co-Simulation functions (all 34 that a CS FMU exports).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Function {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    /// All 34 functions, in the order of `fmi2Functions.h`.
    pub const ALL: [Function; 34] = [
        Function::GetTypesPlatform,
        Function::GetVersion,
        Function::SetDebugLogging,
        Function::Instantiate,
        Function::FreeInstance,
        Function::SetupExperiment,
        Function::EnterInitializationMode,
        Function::ExitInitializationMode,
        Function::Terminate,
        Function::Reset,
        Function::GetReal,
        Function::GetInteger,
        Function::GetBoolean,
        Function::GetString,
        Function::SetReal,
        Function::SetInteger,
        Function::SetBoolean,
        Function::SetString,
        Function::GetFMUstate,
        Function::SetFMUstate,
        Function::FreeFMUstate,
        Function::SerializedFMUstateSize,
        Function::SerializeFMUstate,
        Function::DeSerializeFMUstate,
        Function::GetDirectionalDerivative,
        Function::SetRealInputDerivatives,
        Function::GetRealOutputDerivatives,
        Function::DoStep,
        Function::CancelStep,
        Function::GetStatus,
        Function::GetRealStatus,
        Function::GetIntegerStatus,
        Function::GetBooleanStatus,
        Function::GetStringStatus,
    ];

    /// The exported C symbol, e.g. `"fmi2DoStep"`.
    pub const fn name(self) -> &'static str {
        match self {
            Function::GetTypesPlatform => "fmi2GetTypesPlatform",
            Function::GetVersion => "fmi2GetVersion",
            Function::SetDebugLogging => "fmi2SetDebugLogging",
            Function::Instantiate => "fmi2Instantiate",
            Function::FreeInstance => "fmi2FreeInstance",
            Function::SetupExperiment => "fmi2SetupExperiment",
            Function::EnterInitializationMode => "fmi2EnterInitializationMode",
            Function::ExitInitializationMode => "fmi2ExitInitializationMode",
            Function::Terminate => "fmi2Terminate",
            Function::Reset => "fmi2Reset",
            Function::GetReal => "fmi2GetReal",
            Function::GetInteger => "fmi2GetInteger",
            Function::GetBoolean => "fmi2GetBoolean",
            Function::GetString => "fmi2GetString",
            Function::SetReal => "fmi2SetReal",
            Function::SetInteger => "fmi2SetInteger",
            Function::SetBoolean => "fmi2SetBoolean",
            Function::SetString => "fmi2SetString",
            Function::GetFMUstate => "fmi2GetFMUstate",
            Function::SetFMUstate => "fmi2SetFMUstate",
            Function::FreeFMUstate => "fmi2FreeFMUstate",
            Function::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Function::SerializeFMUstate => "fmi2SerializeFMUstate",
            Function::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Function::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Function::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Function::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Function::DoStep => "fmi2DoStep",
            Function::CancelStep => "fmi2CancelStep",
            Function::GetStatus => "fmi2GetStatus",
            Function::GetRealStatus => "fmi2GetRealStatus",
            Function::GetIntegerStatus => "fmi2GetIntegerStatus",
            Function::GetBooleanStatus => "fmi2GetBooleanStatus",
            Function::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states in which a call is allowed: the table of section 4.2.4.
    ///
    /// `fmi2FreeInstance` is listed as the spec has it, but the harness frees an instance in
    /// every state (freeing is always the safe thing to do).
    #[inline]
    pub const fn allowed_states(self) -> StateMask {
        match self {
            // No instance involved; the chart allows them everywhere (and before instantiation).
            Function::GetTypesPlatform | Function::GetVersion => StateMask::of(&State::ALL),
            // Only in "start and end", which is not an instance state.
            Function::Instantiate => StateMask::NONE,
            Function::SetDebugLogging => ALIVE,
            Function::FreeInstance | Function::Reset => NOT_BUSY,
            Function::SetupExperiment | Function::EnterInitializationMode => StateMask::of(&[Instantiated]),
            Function::ExitInitializationMode => StateMask::of(&[InitializationMode]),
            Function::Terminate => StateMask::of(&[StepComplete, StepFailed]),
            Function::GetReal
            | Function::GetInteger
            | Function::GetBoolean
            | Function::GetString
            | Function::GetDirectionalDerivative => READABLE,
            Function::SetReal | Function::SetInteger | Function::SetBoolean | Function::SetString => WRITABLE,
            Function::GetFMUstate
            | Function::SetFMUstate
            | Function::FreeFMUstate
            | Function::SerializedFMUstateSize
            | Function::SerializeFMUstate
            | Function::DeSerializeFMUstate => NOT_BUSY,
            Function::SetRealInputDerivatives => WRITABLE,
            Function::GetRealOutputDerivatives => {
                StateMask::of(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            Function::DoStep => StateMask::of(&[StepComplete]),
            Function::CancelStep => StateMask::of(&[StepInProgress]),
            Function::GetStatus
            | Function::GetRealStatus
            | Function::GetIntegerStatus
            | Function::GetBooleanStatus
            | Function::GetStringStatus => STATUS,
        }
    }

    /// The state after a call that returned `fmi2OK` (or `fmi2Warning`) in state `from`.
    ///
    /// Outcomes other than success are handled by the caller: `fmi2Error` always leads to
    /// [`State::Error`], `fmi2Discard` from `fmi2DoStep` to [`State::StepFailed`].
    #[inline]
    pub const fn next_state(self, from: State) -> State {
        match self {
            Function::EnterInitializationMode => InitializationMode,
            Function::ExitInitializationMode | Function::DoStep => StepComplete,
            Function::Terminate => Terminated,
            Function::Reset => Instantiated,
            _ => from,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_prefixed() {
        let mut names: Vec<&str> = Function::ALL.iter().map(|f| f.name()).collect();
        assert!(names.iter().all(|n| n.starts_with("fmi2")));
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), 34);
    }

    #[test]
    fn table_rows_match_the_spec_chart() {
        // Spot checks of section 4.2.4, one per distinct row.
        assert!(Function::DoStep.allowed_states().contains(StepComplete));
        assert!(!Function::DoStep.allowed_states().contains(InitializationMode));
        assert!(!Function::GetReal.allowed_states().contains(Instantiated));
        assert!(Function::GetReal.allowed_states().contains(Error));
        assert!(Function::SetReal.allowed_states().contains(Instantiated));
        assert!(!Function::SetReal.allowed_states().contains(Terminated));
        assert!(Function::Terminate.allowed_states().contains(StepFailed));
        assert!(!Function::Terminate.allowed_states().contains(Instantiated));
        assert!(Function::Reset.allowed_states().contains(Error));
        assert!(!Function::Reset.allowed_states().contains(Fatal));
        assert!(!Function::GetStatus.allowed_states().contains(Error));
        assert!(Function::GetFMUstate.allowed_states().contains(Error));
        assert!(!Function::SetDebugLogging.allowed_states().contains(Fatal));
        assert!(!Function::CancelStep.allowed_states().contains(StepComplete));
        for s in State::ALL {
            assert!(!Function::Instantiate.allowed_states().contains(s));
            assert!(Function::GetVersion.allowed_states().contains(s));
        }
    }

    #[test]
    fn transitions() {
        assert_eq!(
            Function::EnterInitializationMode.next_state(Instantiated),
            InitializationMode
        );
        assert_eq!(
            Function::ExitInitializationMode.next_state(InitializationMode),
            StepComplete
        );
        assert_eq!(Function::Reset.next_state(Error), Instantiated);
        assert_eq!(Function::SetReal.next_state(StepComplete), StepComplete);
    }
}
