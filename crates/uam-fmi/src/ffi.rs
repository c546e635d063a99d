//! The generic functions behind the 34 exported `fmi2*` symbols.
//!
//! [`crate::export_fmi2!`] turns each of these into a `#[no_mangle] extern "C"` function for a
//! concrete model. All the logic lives here, written once:
//!
//! * **Panic boundary**: every function runs inside `catch_unwind`; a panic is logged and
//!   becomes `fmi2Error` (state Error), or NULL for `fmi2Instantiate`.
//! * **Argument checks**: NULL component and NULL pointer arguments (arrays only when
//!   `nvr > 0`), unknown value references, type mismatches, non-finite Reals, values outside
//!   `[min, max]`, variables that may not be set in the current state.
//! * **State machine** ([`crate::state_machine`]): a call in a state where the spec does not
//!   allow it logs `"Illegal call sequence: fmi2X not allowed in state Y"`.
//! * **Error state**: FMI 2.0.4 section 2.1.3 says that after `fmi2Error` "the simulation
//!   cannot be continued" except by `fmi2SetFMUstate`, `fmi2Reset` or `fmi2FreeInstance`. So
//!   every call that returns `fmi2Error` moves the instance to State Error, from where only
//!   those (and the getters, for debugging) are allowed.
//!
//! * **Hot path**: `fmi2Instantiate` derives small tables indexed by value reference from the
//!   variable table (`FastPaths`: the input checks of `fmi2Set*` — base type and one
//!   interval — and the getters and setters of the Real variables), so that setting an input
//!   or reading a Real costs a bounds check, a few comparisons and the model's function;
//!   everything these tables do not cover (parameters, start values, unknown or wrongly typed
//!   value references, refused values) takes the full check against the variable table,
//!   which logs why. `tests/harness.rs` checks that both paths agree.
//!
//! The get/set/do-step paths allocate nothing of their own (only when a message is logged).
//!
//! # Safety
//!
//! Every function here is `unsafe`: the caller (the C master) must pass pointers that are
//! valid as described by the FMI 2.0 standard for the corresponding C function — a component
//! returned by `fmi2Instantiate` of the same model and not yet freed, arrays of at least
//! `nvr` elements, NUL-terminated strings. Within that contract the functions never cause
//! undefined behaviour and never unwind into C. As a best effort against mix-ups, components
//! and FMU states carry a magic number that is checked before use, and FMU states are only
//! accepted if they were created by (and are still registered with) the same instance.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use serde::{Deserialize, Serialize};

use crate::logging::Logger;
use crate::state_machine::{Function, State};
use crate::types::*;
use crate::variables::{find, is_sorted_by_vr, BaseType, RealVar, ScalarVariable, VarType};
use crate::{Fmi2Model, StepError, StepOutcome};

/// Relative tolerance for comparing `currentCommunicationPoint` with the instance's time.
const TIME_TOLERANCE: f64 = 1e-9;

/// Whether two times agree within `TIME_TOLERANCE * max(1, |t|)`.
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

/// FNV-1a, for magic numbers and the serialized-state header.
const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    hash
}

fn instance_magic<M: Fmi2Model>() -> u64 {
    fnv1a(M::GUID.as_bytes()) ^ 0x494e_5354_414e_4345 // "INSTANCE"
}

fn state_magic<M: Fmi2Model>() -> u64 {
    fnv1a(M::GUID.as_bytes()) ^ 0x464d_5553_5441_5445 // "FMUSTATE"
}

/// Everything of an instance that an FMU state saves besides the model (section 2.1.8).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Progress {
    state: State,
    /// The current communication point.
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    tolerance: Option<f64>,
    experiment_set_up: bool,
    /// The model asked to end the simulation (`fmi2GetBooleanStatus(fmi2Terminated)`).
    terminated: bool,
    /// The first step size, enforced when `CAN_HANDLE_VARIABLE_STEP` is false.
    fixed_step: Option<f64>,
}

impl Progress {
    const fn new() -> Progress {
        Progress {
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            experiment_set_up: false,
            terminated: false,
            fixed_step: None,
        }
    }
}

/// An FMU state (`fmi2FMUstate` points to one).
#[repr(C)]
struct SavedState<M> {
    magic: u64,
    progress: Progress,
    model: M,
}

/// One FMU instance (`fmi2Component` points to one). `magic` comes first so that it can be
/// checked at a fixed offset.
#[repr(C)]
struct Instance<M: Fmi2Model> {
    magic: u64,
    progress: Progress,
    model: M,
    logger: Logger,
    resource_location: Option<String>,
    /// FMU states created by this instance and not yet freed.
    saved: Vec<*mut SavedState<M>>,
    /// The hot paths' tables (apart from `model`, so that a setter found in them can run on it).
    fast: FastPaths<M>,
}

/// The tables of the `fmi2Get*`/`fmi2Set*` hot paths, by value reference, derived from the
/// variable table ([`Fmi2Model::variables`]) in `fmi2Instantiate`.
struct FastPaths<M> {
    /// The input checks of `fmi2Set*`.
    inputs: InputChecks,
    /// The getters of the Real variables (`fmi2GetReal`).
    real_getters: RealGetters<M>,
    /// The setters of the Real variables (`fmi2SetReal`).
    real_setters: RealSetters<M>,
    /// Plans of the last vr lists `fmi2GetReal` was called with.
    get_plans: Plans<GetStep<M>>,
    /// Plans of the last vr lists `fmi2SetReal` was called with.
    set_plans: Plans<SetStep<M>>,
}

/// How many vr lists per function a plan is kept for (a master usually sends a few lists,
/// the same at every step).
const PLANS: usize = 4;

/// One value of a get plan.
type GetStep<M> = Fast<fn(&M) -> f64>;

/// One value of a set plan: the interval a value must lie in to be set at once, and how.
struct SetStep<M> {
    lo: f64,
    hi: f64,
    set: Fast<RealSetFn<M>>,
}

impl<M> Clone for SetStep<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for SetStep<M> {}

/// The steps for one vr list, resolved once: the hot path compares the list and runs them.
/// The buffers are allocated in `fmi2Instantiate`, with room for as many values as the model
/// has variables, and reused: making a plan never allocates.
struct Plan<S> {
    /// Holds a plan (else the slot is free).
    valid: bool,
    vrs: Vec<fmi2ValueReference>,
    steps: Vec<S>,
    /// The offset of every value, when all of them are fields (`Fast::At`).
    offsets: Vec<usize>,
    all_at: bool,
    /// Every value is accepted as it is (a set plan of inputs without `[min, max]` that accept
    /// NaN and ±inf: the full check would pass any value).
    unchecked: bool,
}

struct Plans<S> {
    plans: [Plan<S>; PLANS],
    next: usize,
}

impl<S: Copy> Plans<S> {
    /// Room for plans of lists of up to `capacity` value references.
    fn new(capacity: usize) -> Self {
        Plans {
            plans: std::array::from_fn(|_| Plan {
                valid: false,
                vrs: Vec::with_capacity(capacity),
                steps: Vec::with_capacity(capacity),
                offsets: Vec::with_capacity(capacity),
                all_at: false,
                unchecked: false,
            }),
            next: 0,
        }
    }

    /// The plan for exactly the list `vrs`, else a new one made with `step` and `offset` (see
    /// [`Self::make`]).
    #[inline(always)]
    fn get(
        &mut self,
        vrs: &[fmi2ValueReference],
        step: impl Fn(fmi2ValueReference) -> Option<S>,
        offset: impl Fn(&S) -> Option<usize>,
        unchecked: impl Fn(&S) -> bool,
    ) -> Option<&Plan<S>> {
        let i = match self.plans.iter().position(|p| p.valid && *p.vrs == *vrs) {
            Some(i) => i,
            None => self.make(vrs, step, offset, unchecked)?,
        };
        Some(&self.plans[i])
    }

    /// Resolves `vrs` with `step` and keeps the plan in place of the oldest, if every value
    /// has a hot path (`step` gives `None` for one that has none) and the list fits.
    #[cold]
    fn make(
        &mut self,
        vrs: &[fmi2ValueReference],
        step: impl Fn(fmi2ValueReference) -> Option<S>,
        offset: impl Fn(&S) -> Option<usize>,
        unchecked: impl Fn(&S) -> bool,
    ) -> Option<usize> {
        let i = self.next;
        let plan = &mut self.plans[i];
        let room = plan
            .vrs
            .capacity()
            .min(plan.steps.capacity())
            .min(plan.offsets.capacity());
        if vrs.is_empty() || vrs.len() > room || !vrs.iter().all(|&r| step(r).is_some()) {
            return None;
        }
        plan.vrs.clear();
        plan.vrs.extend_from_slice(vrs);
        plan.steps.clear();
        plan.steps.extend(vrs.iter().filter_map(|&r| step(r)));
        plan.offsets.clear();
        plan.offsets.extend(plan.steps.iter().filter_map(&offset));
        plan.all_at = plan.offsets.len() == plan.steps.len();
        plan.unchecked = plan.steps.iter().all(unchecked);
        plan.valid = true;
        self.next = (i + 1) % PLANS;
        Some(i)
    }
}

/// How the hot path reaches a Real variable: an `f64` at a byte offset in the model (a
/// variable declared with [`ScalarVariable::real_field`] or
/// [`ScalarVariable::setter_field`]), or the model's function `F`.
#[derive(Clone, Copy)]
enum Fast<F> {
    At(usize),
    Call(F),
}

impl<F> Fast<F> {
    /// The byte offset, for a field.
    fn offset(&self) -> Option<usize> {
        match *self {
            Fast::At(offset) => Some(offset),
            Fast::Call(_) => None,
        }
    }
}

impl<M> Fast<fn(&M) -> f64> {
    /// The value in `m`.
    ///
    /// # Safety
    /// An `At` offset comes from [`real_getters`] for this `M`.
    #[inline(always)]
    unsafe fn read(self, m: &M) -> f64 {
        match self {
            // SAFETY: the offset of a `real_field` (forwarded contract).
            Fast::At(offset) => unsafe { read_at(m, offset) },
            Fast::Call(get) => get(m),
        }
    }
}

impl<M> Fast<RealSetFn<M>> {
    /// Sets `x` in `m`.
    ///
    /// # Safety
    /// An `At` offset comes from [`real_setters`] for this `M`.
    #[inline(always)]
    unsafe fn write(self, m: &mut M, x: f64) -> Result<(), String> {
        match self {
            Fast::At(offset) => {
                // SAFETY: the offset of a `setter_field` (forwarded contract).
                unsafe { write_at(m, offset, x) };
                Ok(())
            }
            Fast::Call(set) => set(m, x),
        }
    }
}

/// Getters of Real variables by value reference.
type RealGetters<M> = Box<[Option<Fast<fn(&M) -> f64>>]>;

/// A model's setter of a Real variable.
type RealSetFn<M> = fn(&mut M, f64) -> Result<(), String>;

/// Setters of Real variables by value reference.
type RealSetters<M> = Box<[Option<Fast<RealSetFn<M>>>]>;

/// The byte offset of `place` in `m`, if it lies inside `m` (a field of the model, not a
/// place behind a pointer) at an `f64`'s alignment.
fn offset_in<M>(m: &M, place: *const f64) -> Option<usize> {
    let at = place as usize;
    let offset = at.checked_sub(m as *const M as usize)?;
    let fits = offset.checked_add(std::mem::size_of::<f64>())? <= std::mem::size_of::<M>();
    (fits && at.is_multiple_of(std::mem::align_of::<f64>())).then_some(offset)
}

/// The `f64` at byte `offset` of `m`.
///
/// # Safety
/// `offset` must come from [`offset_in`] for the place that the field function of a
/// [`ScalarVariable::real_field`] or [`ScalarVariable::setter_field`] returned on a value of
/// `M`: by their contract the same place holds an
/// `f64` in every value of `M`.
#[inline(always)]
unsafe fn read_at<M>(m: &M, offset: usize) -> f64 {
    // SAFETY: in bounds and aligned (`offset_in`), an `f64` in every value of `M` (contract).
    unsafe { (m as *const M).cast::<u8>().add(offset).cast::<f64>().read() }
}

/// Writes the `f64` at byte `offset` of `m`.
///
/// # Safety
/// As for [`read_at`].
#[inline(always)]
unsafe fn write_at<M>(m: &mut M, offset: usize, x: f64) {
    // SAFETY: as in `read_at`; `m` is borrowed mutably for the whole model.
    unsafe { (m as *mut M).cast::<u8>().add(offset).cast::<f64>().write(x) }
}

/// The hot paths' getters of the Real variables of `model`'s table.
fn real_getters<M: Fmi2Model>(model: &M) -> RealGetters<M> {
    real_by_vr(M::variables(), |r| match (r.get.function(), r.get.field()) {
        (Some(get), _) => Some(Fast::Call(get)),
        (None, Some(field)) => offset_in(model, field(model)).map(Fast::At),
        (None, None) => None,
    })
}

/// The hot paths' setters of the Real variables of `model`'s table (`model` is only used
/// to find the offsets of the fields).
fn real_setters<M: Fmi2Model>(model: &mut M) -> RealSetters<M> {
    real_by_vr(M::variables(), |r| {
        let set = r.set?;
        match (set.function(), set.field()) {
            (Some(set), _) => Some(Fast::Call(set)),
            (None, Some(field)) => {
                let place: *const f64 = field(model);
                offset_in(model, place).map(Fast::At)
            }
            (None, None) => None,
        }
    })
}

/// Value references above this many entries are left to the variable-table lookup by the
/// by-value-reference tables (a sparse table would otherwise make a large array).
const MAX_BY_VR: usize = 1 << 16;

/// The length of a table indexed by value reference that holds every variable of `table`
/// whose value reference is below [`MAX_BY_VR`].
fn by_vr_len<M>(table: &[ScalarVariable<M>]) -> usize {
    table
        .iter()
        .map(|v| v.value_reference as usize + 1)
        .filter(|&n| n <= MAX_BY_VR)
        .max()
        .unwrap_or(0)
}

/// `pick` of each of `table`'s Real variables, indexed by value reference (`None` elsewhere
/// and where `pick` gives `None`), so that a hot path finds it with one bounds check; value
/// references beyond [`MAX_BY_VR`] take the table lookup.
fn real_by_vr<M, F: Copy>(
    table: &[ScalarVariable<M>],
    mut pick: impl FnMut(&RealVar<M>) -> Option<F>,
) -> Box<[Option<F>]> {
    let mut by_vr = vec![None; by_vr_len(table)];
    for v in table {
        if let (Some(slot), VarType::Real(r)) = (by_vr.get_mut(v.value_reference as usize), &v.ty) {
            *slot = pick(r);
        }
    }
    by_vr.into_boxed_slice()
}

/// What `fmi2Set*` checks for an input, by value reference, derived once per instance from
/// the variable table ([`Fmi2Model::variables`]) so that setting an input costs a few
/// instructions: the base type and the interval `[lo, hi]` a value must lie in, which is
/// `[min, max]` (±∞ when absent, Integer bounds as `f64`) narrowed to the finite numbers
/// unless the variable accepts NaN/±∞. NaN lies in no interval, so an accepted NaN takes the
/// full check too. Everything not found here (parameters, unknown value references, refused
/// values) takes the full check, which logs why.
struct InputChecks(Box<[InputCheck]>);

#[derive(Clone, Copy)]
struct InputCheck {
    /// `None`: not an input with a setter (or no variable has this value reference).
    base: Option<BaseType>,
    lo: f64,
    hi: f64,
}

impl InputChecks {
    fn new<M>(table: &[ScalarVariable<M>]) -> InputChecks {
        let none = InputCheck {
            base: None,
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        };
        let mut checks = vec![none; by_vr_len(table)];
        for v in table {
            let Some(c) = checks.get_mut(v.value_reference as usize) else {
                continue;
            };
            if v.causality != crate::variables::Causality::Input || !v.ty.has_setter() {
                continue;
            }
            let (min, max, accepts_non_finite) = match &v.ty {
                VarType::Real(r) => (r.min, r.max, r.accepts_non_finite),
                VarType::Integer(i) => (i.min.map(f64::from), i.max.map(f64::from), false),
                VarType::Boolean(_) | VarType::String(_) => (None, None, false),
            };
            let (mut lo, mut hi) = (min.unwrap_or(f64::NEG_INFINITY), max.unwrap_or(f64::INFINITY));
            if !accepts_non_finite {
                (lo, hi) = (lo.max(f64::MIN), hi.min(f64::MAX));
            }
            *c = InputCheck {
                base: Some(v.ty.base()),
                lo,
                hi,
            };
        }
        InputChecks(checks.into_boxed_slice())
    }

    /// Whether `vr` is an input of type `ty` (in a state where inputs may be set) whose value
    /// `x` passes the checks; `false` means "take the full check".
    #[inline(always)]
    fn accepts(&self, vr: fmi2ValueReference, ty: BaseType, x: f64) -> bool {
        match self.0.get(vr as usize) {
            Some(c) => c.base == Some(ty) && x >= c.lo && x <= c.hi,
            None => false,
        }
    }
}

impl<M: Fmi2Model> Instance<M> {
    fn owns(&self, state: fmi2FMUstate) -> bool {
        self.saved.iter().any(|&s| s.cast() == state)
    }

    /// The saved state behind `state`, if this instance created it and it is alive.
    fn saved_state(&self, state: fmi2FMUstate) -> Option<&SavedState<M>> {
        if state.is_null() || !self.owns(state) {
            return None;
        }
        // SAFETY: `state` is one of our live boxes (registered in `saved`).
        let s = unsafe { &*(state as *const SavedState<M>) };
        (s.magic == state_magic::<M>()).then_some(s)
    }

    fn snapshot(&self) -> SavedState<M> {
        SavedState {
            magic: state_magic::<M>(),
            progress: self.progress,
            model: self.model.clone(),
        }
    }

    fn log_bad_state(&self, function: Function) {
        self.logger.error(format_args!(
            "{}: the FMU state is NULL, was not created by this instance or was already freed",
            function.name()
        ));
    }
}

/// The instance behind `c`, or `None` for NULL, misaligned or foreign pointers.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `fmi2Instantiate` for `M` and not yet freed.
unsafe fn instance<'a, M: Fmi2Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    let p = c as *mut Instance<M>;
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: by the contract above `p` points to a live instance; the magic number guards
    // against some mix-ups (e.g. an fmi2FMUstate passed as component).
    if unsafe { ptr::addr_of!((*p).magic).read() } != instance_magic::<M>() {
        return None;
    }
    Some(unsafe { &mut *p })
}

/// Runs `body` for the instance behind `c` with the state check, the panic boundary and
/// the Error-state rule.
///
/// # Safety
/// See [`instance`].
unsafe fn with_instance<M: Fmi2Model>(
    c: fmi2Component,
    function: Function,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return fmi2Status::Error;
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        inst.logger
            .trace(|| format!("{} (state {})", function.name(), inst.progress.state.name()));
        let state = inst.progress.state;
        if !function.allowed_states().contains(state) {
            inst.logger.error(format_args!(
                "Illegal call sequence: {} not allowed in state {}",
                function.name(),
                state.name()
            ));
            return fmi2Status::Error;
        }
        let status = body(inst);
        if status <= fmi2Status::Warning {
            inst.progress.state = function.next_state(inst.progress.state);
        }
        status
    }));
    let status = match result {
        Ok(status) => status,
        Err(payload) => {
            let message = panic_message(&*payload);
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.logger
                    .error(format_args!("{}: the model panicked: {message}", function.name()));
            }));
            fmi2Status::Error
        }
    };
    if status >= fmi2Status::Error && inst.progress.state != State::Fatal {
        inst.progress.state = State::Error;
    }
    status
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> &str {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s
    } else {
        "(no message)"
    }
}

/// Logs `message` as an error and returns `fmi2Error`.
fn fail(logger: &Logger, function: Function, message: std::fmt::Arguments<'_>) -> fmi2Status {
    logger.error(format_args!("{}: {message}", function.name()));
    fmi2Status::Error
}

/// `nvr` elements at `p` as a slice, `Err` (logged) for NULL or absurd sizes.
///
/// # Safety
/// If `n > 0` and `p` is not NULL, `p` must point to `n` valid elements.
unsafe fn array<'a, T>(
    logger: &Logger,
    function: Function,
    what: &str,
    p: *const T,
    n: usize,
) -> Result<&'a [T], fmi2Status> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(fail(
            logger,
            function,
            format_args!("{what} is NULL but {n} elements were requested"),
        ));
    }
    if n > isize::MAX as usize / size_of::<T>().max(1) || !p.is_aligned() {
        return Err(fail(
            logger,
            function,
            format_args!("{what}: invalid array ({n} elements)"),
        ));
    }
    // SAFETY: non-NULL, aligned, and by contract `n` valid elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Mutable counterpart of [`array`].
///
/// # Safety
/// If `n > 0` and `p` is not NULL, `p` must point to `n` writable elements.
unsafe fn array_mut<'a, T>(
    logger: &Logger,
    function: Function,
    what: &str,
    p: *mut T,
    n: usize,
) -> Result<&'a mut [T], fmi2Status> {
    // SAFETY: forwarded contract; the shared slice is only used for the checks.
    unsafe { array(logger, function, what, p.cast_const(), n)? };
    if n == 0 {
        return Ok(&mut []);
    }
    // SAFETY: checked non-NULL, aligned and sized above.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// `s` as `&str`, `None` for NULL or invalid UTF-8.
///
/// # Safety
/// `s` must be NULL or a NUL-terminated string.
unsafe fn opt_str<'a>(s: *const c_char) -> Option<Result<&'a str, std::str::Utf8Error>> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by contract.
        Some(unsafe { CStr::from_ptr(s) }.to_str())
    }
}

// ---------------------------------------------------------------------------------------------
// Inquiry and logging (section 2.1.4, 2.1.5)
// ---------------------------------------------------------------------------------------------

/// `fmi2GetTypesPlatform`: `"default"`.
pub fn fmi2_get_types_platform() -> *const c_char {
    FMI2_TYPES_PLATFORM.as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
pub fn fmi2_get_version() -> *const c_char {
    FMI2_VERSION.as_ptr()
}

/// `fmi2SetDebugLogging` (section 2.1.5): with `nCategories = 0`, switch all categories;
/// otherwise switch the named ones. An unknown category is an error (and nothing changes).
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_set_debug_logging<M: Fmi2Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let f = Function::SetDebugLogging;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            let on = logging_on != FMI2_FALSE;
            let names = match array(&inst.logger, f, "categories[]", categories, n_categories) {
                Ok(names) => names,
                Err(status) => return status,
            };
            if names.is_empty() {
                inst.logger.set_all(on);
                return fmi2Status::OK;
            }
            for &name in names {
                match opt_str(name) {
                    None => return fail(&inst.logger, f, format_args!("a category is NULL")),
                    Some(Ok(n)) if inst.logger.has_category(n) => {}
                    Some(Ok(n)) => return fail(&inst.logger, f, format_args!("unknown log category {n:?}")),
                    Some(Err(_)) => return fail(&inst.logger, f, format_args!("a category is not UTF-8")),
                }
            }
            for &name in names {
                if let Some(Ok(n)) = opt_str(name) {
                    inst.logger.set_category(n, on);
                }
            }
            fmi2Status::OK
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Creation, destruction, initialization (section 2.1.5, 2.1.6)
// ---------------------------------------------------------------------------------------------

/// `fmi2Instantiate` (section 2.1.5). Returns NULL (with a log message when a logger is
/// given) if `functions` or `instanceName` is NULL, `instanceName` is empty, `fmuType` is not
/// `fmi2CoSimulation`, the
/// GUID does not match, the resource location is not UTF-8, the variable table is not sorted
/// by value reference, or the model fails to instantiate. `fmuResourceLocation` may be NULL;
/// `allocateMemory`/`freeMemory` are never used and may be NULL; `logger` may be NULL (then
/// nothing is logged). `loggingOn` switches all log categories on or off; `visible` is
/// accepted and only traced, since the harness has no user interface.
///
/// # Safety
/// `functions` must be NULL or point to a valid `fmi2CallbackFunctions`; the strings must be
/// NULL or NUL-terminated.
pub unsafe fn fmi2_instantiate<M: Fmi2Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let f = Function::Instantiate;
    let result = catch_unwind(AssertUnwindSafe(|| -> fmi2Component {
        if functions.is_null() || !functions.is_aligned() {
            return ptr::null_mut();
        }
        // SAFETY: non-NULL and valid by contract.
        let callbacks = unsafe { *functions };
        let name = if instance_name.is_null() {
            None
        } else {
            // SAFETY: NUL-terminated by contract.
            Some(unsafe { CStr::from_ptr(instance_name) }.to_owned())
        };
        let logger = Logger::new(
            callbacks.logger,
            callbacks.component_environment,
            name.clone().unwrap_or_else(|| c"(NULL)".to_owned()),
            M::extra_log_categories(),
            logging_on != FMI2_FALSE,
        );
        let refuse = |message: std::fmt::Arguments<'_>| {
            fail(&logger, f, message);
            ptr::null_mut()
        };
        match &name {
            None => return refuse(format_args!("instanceName is NULL")),
            // FMI 2.0.4 section 2.1.5: "instanceName … must be a non-empty string".
            Some(n) if n.is_empty() => {
                return refuse(format_args!(
                    "instanceName is empty (FMI 2.0 requires a non-empty name)"
                ))
            }
            Some(_) => {}
        }
        if fmu_type != FMI2_CO_SIMULATION {
            let kind = if fmu_type == FMI2_MODEL_EXCHANGE {
                "fmi2ModelExchange"
            } else {
                "an unknown fmuType"
            };
            return refuse(format_args!(
                "{} supports only fmi2CoSimulation, but {kind} ({fmu_type}) was requested",
                M::MODEL_IDENTIFIER
            ));
        }
        // SAFETY: NULL or NUL-terminated by contract.
        match unsafe { opt_str(guid) } {
            Some(Ok(g)) if g == M::GUID => {}
            Some(Ok(g)) => return refuse(format_args!("GUID {g:?} does not match the FMU's GUID {:?}", M::GUID)),
            _ => return refuse(format_args!("fmuGUID is NULL or not UTF-8")),
        }
        // SAFETY: NULL or NUL-terminated by contract.
        let resource_location = match unsafe { opt_str(resource_location) } {
            None => None,
            Some(Ok(r)) => Some(r.to_owned()),
            Some(Err(_)) => return refuse(format_args!("fmuResourceLocation is not UTF-8")),
        };
        if !is_sorted_by_vr(M::variables()) {
            return refuse(format_args!(
                "internal error: the variable table is not sorted by value reference"
            ));
        }
        let mut model = match M::instantiate(resource_location.as_deref()) {
            Ok(model) => model,
            Err(e) => return refuse(format_args!("the model could not be instantiated: {e}")),
        };
        logger.trace(|| {
            format!(
                "fmi2Instantiate: resource location {resource_location:?}, visible={}, loggingOn={}",
                visible != FMI2_FALSE,
                logging_on != FMI2_FALSE
            )
        });
        // The fields' offsets are the same in the boxed model (a move keeps the layout).
        let fast = FastPaths {
            inputs: InputChecks::new(M::variables()),
            real_getters: real_getters(&model),
            real_setters: real_setters(&mut model),
            get_plans: Plans::new(M::variables().len()),
            set_plans: Plans::new(M::variables().len()),
        };
        let instance = Box::new(Instance {
            magic: instance_magic::<M>(),
            progress: Progress::new(),
            model,
            logger,
            resource_location,
            saved: Vec::new(),
            fast,
        });
        Box::into_raw(instance).cast()
    }));
    result.unwrap_or(ptr::null_mut())
}

/// `fmi2FreeInstance`: frees the instance and every FMU state it still owns. Works in every
/// state; NULL (or a foreign pointer) is ignored.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_free_instance<M: Fmi2Model>(c: fmi2Component) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: forwarded contract.
        let Some(inst) = (unsafe { instance::<M>(c) }) else {
            return;
        };
        inst.logger.trace(|| "fmi2FreeInstance".to_owned());
        inst.magic = 0;
        // SAFETY: `c` came from Box::into_raw in fmi2_instantiate and is freed exactly once
        // (the magic number is cleared first).
        let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
        for s in &inst.saved {
            // SAFETY: each registered state is a live Box::into_raw pointer.
            drop(unsafe { Box::from_raw(*s) });
        }
        drop(inst);
    }));
}

/// `fmi2SetupExperiment` (section 2.1.6): checks the times (finite, `stopTime >= startTime`,
/// `tolerance > 0`) and sets the instance's time to `startTime`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_setup_experiment<M: Fmi2Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let f = Function::SetupExperiment;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            let tolerance = (tolerance_defined != FMI2_FALSE).then_some(tolerance);
            let stop = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
            if !start_time.is_finite() {
                return fail(&inst.logger, f, format_args!("startTime {start_time} is not finite"));
            }
            if let Some(stop) = stop {
                if !(stop.is_finite() && stop >= start_time) {
                    return fail(
                        &inst.logger,
                        f,
                        format_args!("stopTime {stop} must be finite and >= startTime {start_time}"),
                    );
                }
            }
            if let Some(tol) = tolerance {
                if !(tol.is_finite() && tol > 0.0) {
                    return fail(&inst.logger, f, format_args!("tolerance {tol} must be finite and > 0"));
                }
            }
            if let Err(e) = inst.model.setup_experiment(start_time, stop, tolerance) {
                return fail(&inst.logger, f, format_args!("{e}"));
            }
            let p = &mut inst.progress;
            p.time = start_time;
            p.start_time = start_time;
            p.stop_time = stop;
            p.tolerance = tolerance;
            p.experiment_set_up = true;
            fmi2Status::OK
        })
    }
}

/// `fmi2EnterInitializationMode`. If `fmi2SetupExperiment` was not called, the model's
/// `setup_experiment(0.0, None, None)` is called here.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_enter_initialization_mode<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    let f = Function::EnterInitializationMode;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            if !inst.progress.experiment_set_up {
                if let Err(e) = inst.model.setup_experiment(0.0, None, None) {
                    return fail(&inst.logger, f, format_args!("{e}"));
                }
                inst.progress.experiment_set_up = true;
            }
            inst.logger.event(format_args!(
                "entering initialization mode at t = {}",
                inst.progress.time
            ));
            fmi2Status::OK
        })
    }
}

/// `fmi2ExitInitializationMode`: calls the model's `exit_initialization_mode`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_exit_initialization_mode<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    let f = Function::ExitInitializationMode;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| match inst.model.exit_initialization_mode(&inst.logger) {
            Ok(()) => {
                inst.logger.event(format_args!("initialization done"));
                fmi2Status::OK
            }
            Err(e) => fail(&inst.logger, f, format_args!("{e}")),
        })
    }
}

/// `fmi2Terminate`: calls the model's `terminate`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_terminate<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    let f = Function::Terminate;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| match inst.model.terminate() {
            Ok(()) => {
                inst.logger
                    .event(format_args!("terminated at t = {}", inst.progress.time));
                fmi2Status::OK
            }
            Err(e) => fail(&inst.logger, f, format_args!("{e}")),
        })
    }
}

/// `fmi2Reset`: a fresh model (`M::instantiate` again) in state Instantiated. Log settings
/// and saved FMU states are kept.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_reset<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    let f = Function::Reset;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| match M::instantiate(inst.resource_location.as_deref()) {
            Ok(model) => {
                inst.model = model;
                inst.progress = Progress::new();
                inst.logger.event(format_args!("reset"));
                fmi2Status::OK
            }
            Err(e) => fail(
                &inst.logger,
                f,
                format_args!("the model could not be re-instantiated: {e}"),
            ),
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Getting and setting variable values (section 2.1.7)
// ---------------------------------------------------------------------------------------------

/// The variable behind `vr` if it has the expected type, else a logged error. Inlined into
/// the get/set loops (it runs once per value); the error path is out of line.
#[inline(always)]
fn lookup<'t, M: Fmi2Model>(
    logger: &Logger,
    function: Function,
    table: &'t [ScalarVariable<M>],
    vr: fmi2ValueReference,
    ty: BaseType,
) -> Result<&'t ScalarVariable<M>, fmi2Status> {
    match find(table, vr) {
        Some(v) if v.ty.base() == ty => Ok(v),
        other => Err(lookup_failed(logger, function, vr, other, ty)),
    }
}

#[cold]
#[inline(never)]
fn lookup_failed<M>(
    logger: &Logger,
    function: Function,
    vr: fmi2ValueReference,
    found: Option<&ScalarVariable<M>>,
    ty: BaseType,
) -> fmi2Status {
    match found {
        None => fail(logger, function, format_args!("unknown value reference {vr}")),
        Some(v) => fail(
            logger,
            function,
            format_args!(
                "value reference {vr} ({:?}) is of type {}, not {}",
                v.name,
                v.ty.name(),
                ty.name()
            ),
        ),
    }
}

/// The common body of the four getters: `planned` may answer the whole call from the
/// instance's plan for this vr list (`fmi2GetReal`); otherwise `fast` gives the hot path's
/// getter of a value reference (`None` for the types without such a table); a value
/// reference without one is looked up in the variable table, and `read` gets the value of a
/// variable of the right type.
///
/// # Safety
/// See the [module documentation](self).
#[allow(clippy::too_many_arguments)]
unsafe fn get_values<M: Fmi2Model, T>(
    c: fmi2Component,
    f: Function,
    ty: BaseType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    fast: impl Fn(&FastPaths<M>, &M, fmi2ValueReference) -> Option<T>,
    read: impl Fn(&VarType<M>, &M) -> Option<T>,
    planned: impl FnOnce(&mut FastPaths<M>, &M, &[fmi2ValueReference], &mut [T]) -> bool,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            let vrs = match array(&inst.logger, f, "vr[]", vr, nvr) {
                Ok(v) => v,
                Err(status) => return status,
            };
            let values = match array_mut(&inst.logger, f, "value[]", value, nvr) {
                Ok(v) => v,
                Err(status) => return status,
            };
            if planned(&mut inst.fast, &inst.model, vrs, values) {
                return fmi2Status::OK;
            }
            let table = M::variables();
            for (&r, out) in vrs.iter().zip(values.iter_mut()) {
                if let Some(x) = fast(&inst.fast, &inst.model, r) {
                    *out = x;
                    continue;
                }
                let var = match lookup(&inst.logger, f, table, r, ty) {
                    Ok(v) => v,
                    Err(status) => return status,
                };
                match read(&var.ty, &inst.model) {
                    Some(x) => *out = x,
                    None => return fail(&inst.logger, f, format_args!("type mismatch for {:?}", var.name)),
                }
            }
            fmi2Status::OK
        })
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_real<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        get_values::<M, fmi2Real>(
            c,
            Function::GetReal,
            BaseType::Real,
            vr,
            nvr,
            value,
            // SAFETY: the instance's own tables (`real_getters`).
            |fast, m, r| Some(fast.real_getters.get(r as usize).copied().flatten()?.read(m)),
            |ty, m| match ty {
                VarType::Real(r) => Some(r.get.read(m)),
                _ => None,
            },
            |fast, m, vrs, values| {
                let getters = &fast.real_getters;
                let step = |r: fmi2ValueReference| getters.get(r as usize).copied().flatten();
                let Some(plan) = fast.get_plans.get(vrs, step, GetStep::offset, |_| false) else {
                    return false;
                };
                if plan.all_at {
                    for (&offset, out) in plan.offsets.iter().zip(values) {
                        // SAFETY: the offset of a `real_field` (`real_getters`).
                        *out = read_at(m, offset);
                    }
                    return true;
                }
                for (step, out) in plan.steps.iter().zip(values) {
                    // SAFETY: the instance's own tables (`real_getters`).
                    *out = step.read(m);
                }
                true
            },
        )
    }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_integer<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        get_values::<M, fmi2Integer>(
            c,
            Function::GetInteger,
            BaseType::Integer,
            vr,
            nvr,
            value,
            |_, _, _| None,
            |ty, m| match ty {
                VarType::Integer(i) => Some((i.get)(m)),
                _ => None,
            },
            |_, _, _, _| false,
        )
    }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_boolean<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        get_values::<M, fmi2Boolean>(
            c,
            Function::GetBoolean,
            BaseType::Boolean,
            vr,
            nvr,
            value,
            |_, _, _| None,
            |ty, m| match ty {
                VarType::Boolean(b) => Some(if (b.get)(m) { FMI2_TRUE } else { FMI2_FALSE }),
                _ => None,
            },
            |_, _, _, _| false,
        )
    }
}

/// `fmi2GetString`: the returned pointers point into the model and stay valid until the
/// variable changes (the spec guarantees only until the next call).
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_string<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        get_values::<M, fmi2String>(
            c,
            Function::GetString,
            BaseType::String,
            vr,
            nvr,
            value,
            |_, _, _| None,
            |ty, m| match ty {
                VarType::String(s) => Some((s.get)(m).as_ptr()),
                _ => None,
            },
            |_, _, _, _| false,
        )
    }
}

/// The common body of the four setters. Two passes: first every value reference, permission
/// and value is checked (so a rejected call changes nothing the harness can check), then the
/// model's setters run in order.
///
/// The hot path: an input, set in a state that allows inputs, whose value passes the
/// instance's [`InputChecks`] is accepted at once. `valid` gives the value as `f64` for the
/// interval check (`None`: always take the full check, e.g. a NULL or non-UTF-8 string).
/// Anything else takes the full check ([`validate`]: value reference, permission by
/// causality, variability and initial, then `check` with its message).
/// The setters then run: the one `fast_set` gives by value reference (`None` for the types
/// without such a table), else `apply` calls the variable table's.
///
/// Before all that, `planned` may take the whole call from the instance's plan for this vr
/// list (`fmi2SetReal`: every value checked against its interval before any is set, then set
/// at its field offset or by its setter); it returns [`Planned::No`] with nothing changed when
/// the state does not accept inputs, the list has no plan or a value needs the full check.
///
/// # Safety
/// See the [module documentation](self).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
unsafe fn set_values<M: Fmi2Model, T: Copy>(
    c: fmi2Component,
    f: Function,
    ty: BaseType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    valid: impl Fn(T) -> Option<f64>,
    fast_set: impl Fn(&FastPaths<M>, &mut M, fmi2ValueReference, T) -> Option<Result<(), String>>,
    check: impl Fn(&VarType<M>, T) -> Result<(), String>,
    apply: impl Fn(&VarType<M>, &mut M, T) -> Result<(), String>,
    planned: impl FnOnce(&mut FastPaths<M>, &mut M, State, &[fmi2ValueReference], &[T]) -> Planned,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            let vrs = match array(&inst.logger, f, "vr[]", vr, nvr) {
                Ok(v) => v,
                Err(status) => return status,
            };
            let values = match array(&inst.logger, f, "value[]", value, nvr) {
                Ok(v) => v,
                Err(status) => return status,
            };
            let table = M::variables();
            let state = inst.progress.state;
            match planned(&mut inst.fast, &mut inst.model, state, vrs, values) {
                Planned::Done => return fmi2Status::OK,
                Planned::Failed(r, why) => return set_failed(&inst.logger, f, table, r, &why),
                Planned::No => {}
            }
            let inputs_settable = state.accepts_inputs();
            for (&r, &x) in vrs.iter().zip(values) {
                let fast = match valid(x) {
                    Some(v) => inputs_settable && inst.fast.inputs.accepts(r, ty, v),
                    None => false,
                };
                if !fast {
                    let found = find(table, r);
                    if let Err(status) = validate(&inst.logger, f, ty, state, r, found, |v| check(&v.ty, x)) {
                        return status;
                    }
                }
            }
            for (&r, &x) in vrs.iter().zip(values) {
                let result = match fast_set(&inst.fast, &mut inst.model, r, x) {
                    Some(result) => result,
                    None => match find(table, r) {
                        Some(var) => apply(&var.ty, &mut inst.model, x),
                        None => return fmi2Status::Error,
                    },
                };
                if let Err(why) = result {
                    return set_failed(&inst.logger, f, table, r, &why);
                }
            }
            fmi2Status::OK
        })
    }
}

/// What a set plan did.
enum Planned {
    /// Every value was checked and set.
    Done,
    /// The model's setter refused the value of this vr (after the values before it were set).
    Failed(fmi2ValueReference, String),
    /// Nothing was set: no plan for this list, or a value needs the full check.
    No,
}

/// The full check of one value for `fmi2Set*` (the slow path: parameters, start values, and
/// everything refused), with the error logged: unknown or wrongly typed value reference,
/// `found` not settable in `state`, or the value itself (`check`).
#[cold]
#[inline(never)]
fn validate<M>(
    logger: &Logger,
    f: Function,
    ty: BaseType,
    state: State,
    r: fmi2ValueReference,
    found: Option<&ScalarVariable<M>>,
    check: impl FnOnce(&ScalarVariable<M>) -> Result<(), String>,
) -> Result<(), fmi2Status> {
    let var = match found {
        Some(v) if v.ty.base() == ty => v,
        other => return Err(lookup_failed(logger, f, r, other, ty)),
    };
    if let Err(why) = var.settable_in(state) {
        return Err(fail(
            logger,
            f,
            format_args!(
                "cannot set {:?} (vr {r}, causality={}, variability={}) in state {}: {why}",
                var.name,
                var.causality.as_str(),
                var.variability.as_str(),
                state.name()
            ),
        ));
    }
    check(var).map_err(|why| fail(logger, f, format_args!("{:?} (vr {r}): {why}", var.name)))
}

/// Logs that the model's setter refused the value of `r` and returns `fmi2Error`.
#[cold]
#[inline(never)]
fn set_failed<M>(
    logger: &Logger,
    f: Function,
    table: &[ScalarVariable<M>],
    r: fmi2ValueReference,
    why: &str,
) -> fmi2Status {
    let name = find(table, r).map_or("?", |v| v.name);
    fail(logger, f, format_args!("{name:?} (vr {r}): {why}"))
}

/// `fmi2SetReal`: rejects NaN/±inf and values outside `[min, max]`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_set_real<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        set_values::<M, fmi2Real>(
            c,
            Function::SetReal,
            BaseType::Real,
            vr,
            nvr,
            value,
            Some,
            // SAFETY: the instance's own tables (`real_setters`).
            |fast, m, r, x| Some(fast.real_setters.get(r as usize).copied().flatten()?.write(m, x)),
            |ty, x| match ty {
                VarType::Real(r) => {
                    if !x.is_finite() && !r.accepts_non_finite {
                        Err(format!("value {x} is not finite"))
                    } else if r.min.is_some_and(|lo| x < lo) || r.max.is_some_and(|hi| x > hi) {
                        Err(format!("value {x} is outside [{:?}, {:?}]", r.min, r.max))
                    } else {
                        Ok(())
                    }
                }
                _ => Err("not a Real variable".to_owned()),
            },
            |ty, m, x| match ty {
                VarType::Real(r) => r.set.map_or_else(|| Err("read-only".to_owned()), |set| set.apply(m, x)),
                _ => Err("not a Real variable".to_owned()),
            },
            |fast, m, state, vrs, values| {
                if !state.accepts_inputs() {
                    return Planned::No;
                }
                let (inputs, setters) = (&fast.inputs, &fast.real_setters);
                let step = |r: fmi2ValueReference| {
                    let check = inputs.0.get(r as usize)?;
                    let set = setters.get(r as usize).copied().flatten()?;
                    (check.base == Some(BaseType::Real)).then_some(SetStep {
                        lo: check.lo,
                        hi: check.hi,
                        set,
                    })
                };
                let at = |s: &SetStep<M>| s.set.offset();
                let free = |s: &SetStep<M>| s.lo == f64::NEG_INFINITY && s.hi == f64::INFINITY;
                let Some(plan) = fast.set_plans.get(vrs, step, at, free) else {
                    return Planned::No;
                };
                let steps = &plan.steps;
                if !plan.unchecked && !steps.iter().zip(values).all(|(s, &x)| x >= s.lo && x <= s.hi) {
                    return Planned::No;
                }
                if plan.all_at {
                    for (&offset, &x) in plan.offsets.iter().zip(values) {
                        // SAFETY: the offset of a `setter_field` (`real_setters`).
                        write_at(m, offset, x);
                    }
                    return Planned::Done;
                }
                for ((s, &x), &r) in steps.iter().zip(values).zip(vrs) {
                    // SAFETY: the instance's own tables (`real_setters`).
                    if let Err(why) = s.set.write(m, x) {
                        return Planned::Failed(r, why);
                    }
                }
                Planned::Done
            },
        )
    }
}

/// `fmi2SetInteger`: rejects values outside `[min, max]`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_set_integer<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        set_values::<M, fmi2Integer>(
            c,
            Function::SetInteger,
            BaseType::Integer,
            vr,
            nvr,
            value,
            |x| Some(f64::from(x)),
            |_, _, _, _| None,
            |ty, x| match ty {
                VarType::Integer(i) => {
                    if i.min.is_some_and(|lo| x < lo) || i.max.is_some_and(|hi| x > hi) {
                        Err(format!("value {x} is outside [{:?}, {:?}]", i.min, i.max))
                    } else {
                        Ok(())
                    }
                }
                _ => Err("not an Integer variable".to_owned()),
            },
            |ty, m, x| match ty {
                VarType::Integer(i) => i.set.map_or_else(|| Err("read-only".to_owned()), |set| set(m, x)),
                _ => Err("not an Integer variable".to_owned()),
            },
            |_, _, _, _, _| Planned::No,
        )
    }
}

/// `fmi2SetBoolean`: any non-zero value is true.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_set_boolean<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        set_values::<M, fmi2Boolean>(
            c,
            Function::SetBoolean,
            BaseType::Boolean,
            vr,
            nvr,
            value,
            |_| Some(0.0),
            |_, _, _, _| None,
            |ty, _| match ty {
                VarType::Boolean(_) => Ok(()),
                _ => Err("not a Boolean variable".to_owned()),
            },
            |ty, m, x| match ty {
                VarType::Boolean(b) => b
                    .set
                    .map_or_else(|| Err("read-only".to_owned()), |set| set(m, x != FMI2_FALSE)),
                _ => Err("not a Boolean variable".to_owned()),
            },
            |_, _, _, _, _| Planned::No,
        )
    }
}

/// `fmi2SetString`: rejects NULL strings and strings that are not UTF-8.
///
/// # Safety
/// See the [module documentation](self); every non-NULL string must be NUL-terminated.
pub unsafe fn fmi2_set_string<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        set_values::<M, fmi2String>(
            c,
            Function::SetString,
            BaseType::String,
            vr,
            nvr,
            value,
            |x| matches!(opt_str(x), Some(Ok(_))).then_some(0.0),
            |_, _, _, _| None,
            |ty, x| match ty {
                VarType::String(_) => match opt_str(x) {
                    None => Err("the string is NULL".to_owned()),
                    Some(Err(_)) => Err("the string is not UTF-8".to_owned()),
                    Some(Ok(_)) => Ok(()),
                },
                _ => Err("not a String variable".to_owned()),
            },
            |ty, m, x| match ty {
                VarType::String(s) if !x.is_null() => {
                    let text = CStr::from_ptr(x);
                    s.set.map_or_else(|| Err("read-only".to_owned()), |set| set(m, text))
                }
                _ => Err("not a String variable".to_owned()),
            },
            |_, _, _, _, _| Planned::No,
        )
    }
}

// ---------------------------------------------------------------------------------------------
// FMU state (section 2.1.8)
// ---------------------------------------------------------------------------------------------

/// `fmi2GetFMUstate`: copies model and harness state into a new state (if `*FMUstate` is
/// NULL) or into the given one (which must belong to this instance).
///
/// # Safety
/// See the [module documentation](self); `fmu_state` must be NULL or point to an
/// `fmi2FMUstate` variable.
pub unsafe fn fmi2_get_fmu_state<M: Fmi2Model>(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status {
    let f = Function::GetFMUstate;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            if fmu_state.is_null() || !fmu_state.is_aligned() {
                return fail(&inst.logger, f, format_args!("FMUstate is NULL"));
            }
            let existing = *fmu_state;
            if existing.is_null() {
                let p = Box::into_raw(Box::new(inst.snapshot()));
                inst.saved.push(p);
                *fmu_state = p.cast();
            } else if inst.saved_state(existing).is_some() {
                *(existing as *mut SavedState<M>) = inst.snapshot();
            } else {
                inst.log_bad_state(f);
                return fmi2Status::Error;
            }
            fmi2Status::OK
        })
    }
}

/// `fmi2SetFMUstate`: restores model, time and state-machine state.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_set_fmu_state<M: Fmi2Model>(c: fmi2Component, fmu_state: fmi2FMUstate) -> fmi2Status {
    let f = Function::SetFMUstate;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            let Some(saved) = inst.saved_state(fmu_state) else {
                inst.log_bad_state(f);
                return fmi2Status::Error;
            };
            let (model, progress) = (saved.model.clone(), saved.progress);
            inst.model = model;
            inst.progress = progress;
            fmi2Status::OK
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to NULL; `*FMUstate == NULL` is
/// ignored. A state not owned by this instance (e.g. freed twice via a copy of the pointer)
/// is an error and is not touched.
///
/// # Safety
/// See the [module documentation](self); `fmu_state` must be NULL or point to an
/// `fmi2FMUstate` variable.
pub unsafe fn fmi2_free_fmu_state<M: Fmi2Model>(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status {
    let f = Function::FreeFMUstate;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            if fmu_state.is_null() || !fmu_state.is_aligned() {
                return fail(&inst.logger, f, format_args!("FMUstate is NULL"));
            }
            let s = *fmu_state;
            if s.is_null() {
                return fmi2Status::OK;
            }
            let Some(i) = inst.saved.iter().position(|&p| p.cast() == s) else {
                inst.log_bad_state(f);
                return fmi2Status::Error;
            };
            let p = inst.saved.swap_remove(i);
            drop(Box::from_raw(p));
            *fmu_state = ptr::null_mut();
            fmi2Status::OK
        })
    }
}

/// Layout of a serialized state: magic, format version, GUID hash, payload length, then the
/// bincode encoding of `(Progress, M)`.
const SERIAL_MAGIC: [u8; 8] = *b"UAMFMI2S";
const SERIAL_VERSION: u32 = 1;
const HEADER_LEN: usize = 8 + 4 + 8 + 8;

fn bincode_options() -> impl bincode::Options {
    bincode::DefaultOptions::new()
}

fn serialized_len<M: Fmi2Model>(saved: &SavedState<M>) -> Result<usize, String> {
    use bincode::Options;
    let payload = bincode_options()
        .serialized_size(&(&saved.progress, &saved.model))
        .map_err(|e| format!("cannot serialize the model: {e}"))?;
    usize::try_from(payload)
        .map(|p| p + HEADER_LEN)
        .map_err(|_| "state too large".to_owned())
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// See the [module documentation](self); `size` must be NULL or writable.
pub unsafe fn fmi2_serialized_fmu_state_size<M: Fmi2Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let f = Function::SerializedFMUstateSize;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            if size.is_null() || !size.is_aligned() {
                return fail(&inst.logger, f, format_args!("size is NULL"));
            }
            let Some(saved) = inst.saved_state(fmu_state) else {
                inst.log_bad_state(f);
                return fmi2Status::Error;
            };
            match serialized_len(saved) {
                Ok(n) => {
                    *size = n;
                    fmi2Status::OK
                }
                Err(e) => fail(&inst.logger, f, format_args!("{e}")),
            }
        })
    }
}

/// `fmi2SerializeFMUstate`: writes the state into `serializedState[0..size]`; `size` must be
/// at least what `fmi2SerializedFMUstateSize` returned.
///
/// # Safety
/// See the [module documentation](self); `serialized_state` must hold `size` bytes.
pub unsafe fn fmi2_serialize_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let f = Function::SerializeFMUstate;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            let Some(saved) = inst.saved_state(fmu_state) else {
                inst.log_bad_state(f);
                return fmi2Status::Error;
            };
            let needed = match serialized_len(saved) {
                Ok(n) => n,
                Err(e) => return fail(&inst.logger, f, format_args!("{e}")),
            };
            if size < needed {
                return fail(
                    &inst.logger,
                    f,
                    format_args!("buffer of {size} bytes is too small, {needed} needed"),
                );
            }
            let buf = match array_mut(&inst.logger, f, "serializedState", serialized_state.cast::<u8>(), size) {
                Ok(b) => b,
                Err(status) => return status,
            };
            let (header, payload) = buf.split_at_mut(HEADER_LEN);
            let payload_len = (needed - HEADER_LEN) as u64;
            header[0..8].copy_from_slice(&SERIAL_MAGIC);
            header[8..12].copy_from_slice(&SERIAL_VERSION.to_le_bytes());
            header[12..20].copy_from_slice(&fnv1a(M::GUID.as_bytes()).to_le_bytes());
            header[20..28].copy_from_slice(&payload_len.to_le_bytes());
            use bincode::Options;
            let mut writer = &mut payload[..needed - HEADER_LEN];
            match bincode_options().serialize_into(&mut writer, &(&saved.progress, &saved.model)) {
                Ok(()) => fmi2Status::OK,
                Err(e) => fail(&inst.logger, f, format_args!("cannot serialize the model: {e}")),
            }
        })
    }
}

/// Decodes a serialized state, checking header, GUID and length.
fn decode<M: Fmi2Model>(bytes: &[u8]) -> Result<(Progress, M), String> {
    use bincode::Options;
    if bytes.len() < HEADER_LEN {
        return Err(format!("{} bytes is too short for a serialized FMU state", bytes.len()));
    }
    let (header, rest) = bytes.split_at(HEADER_LEN);
    let word = |r: std::ops::Range<usize>| {
        let mut b = [0u8; 8];
        b[..r.len()].copy_from_slice(&header[r]);
        u64::from_le_bytes(b)
    };
    if header[0..8] != SERIAL_MAGIC {
        return Err("not a serialized FMU state of this harness (bad magic)".to_owned());
    }
    if word(8..12) != u64::from(SERIAL_VERSION) {
        return Err(format!("unsupported serialization format {}", word(8..12)));
    }
    if word(12..20) != fnv1a(M::GUID.as_bytes()) {
        return Err("the state was serialized by an FMU with another GUID".to_owned());
    }
    let payload_len = word(20..28);
    if payload_len > rest.len() as u64 {
        return Err(format!(
            "truncated state: {payload_len} payload bytes announced, {} present",
            rest.len()
        ));
    }
    let payload = &rest[..payload_len as usize];
    let (progress, model): (Progress, M) = bincode_options()
        .with_limit(payload_len)
        .deserialize(payload)
        .map_err(|e| format!("corrupt state: {e}"))?;
    if !progress.time.is_finite() {
        return Err("corrupt state: time is not finite".to_owned());
    }
    Ok((progress, model))
}

/// `fmi2DeSerializeFMUstate`: decodes into a new state (if `*FMUstate` is NULL) or into the
/// given one (which must belong to this instance).
///
/// # Safety
/// See the [module documentation](self); `serialized_state` must hold `size` bytes and
/// `fmu_state` must be NULL or point to an `fmi2FMUstate` variable.
pub unsafe fn fmi2_de_serialize_fmu_state<M: Fmi2Model>(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Function::DeSerializeFMUstate;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            if fmu_state.is_null() || !fmu_state.is_aligned() {
                return fail(&inst.logger, f, format_args!("FMUstate is NULL"));
            }
            let bytes = match array(&inst.logger, f, "serializedState", serialized_state.cast::<u8>(), size) {
                Ok(b) => b,
                Err(status) => return status,
            };
            let (progress, model) = match decode::<M>(bytes) {
                Ok(decoded) => decoded,
                Err(e) => return fail(&inst.logger, f, format_args!("{e}")),
            };
            let saved = SavedState {
                magic: state_magic::<M>(),
                progress,
                model,
            };
            let existing = *fmu_state;
            if existing.is_null() {
                let p = Box::into_raw(Box::new(saved));
                inst.saved.push(p);
                *fmu_state = p.cast();
            } else if inst.saved_state(existing).is_some() {
                *(existing as *mut SavedState<M>) = saved;
            } else {
                inst.log_bad_state(f);
                return fmi2Status::Error;
            }
            fmi2Status::OK
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Capabilities this harness does not provide
// ---------------------------------------------------------------------------------------------

/// Logs that `function` is not supported and returns `fmi2Error` (the instance is kept
/// alive only for the Error-state functions, as for every error).
///
/// # Safety
/// See [`instance`].
unsafe fn unsupported<M: Fmi2Model>(c: fmi2Component, function: Function, flag: &str) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, function, |inst| {
            fail(
                &inst.logger,
                function,
                format_args!("not supported by this FMU ({flag} in modelDescription.xml)"),
            )
        })
    }
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_directional_derivative<M: Fmi2Model>(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        unsupported::<M>(
            c,
            Function::GetDirectionalDerivative,
            "providesDirectionalDerivative=\"false\"",
        )
    }
}

/// `fmi2SetRealInputDerivatives`: not provided (`canInterpolateInputs="false"`).
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_set_real_input_derivatives<M: Fmi2Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { unsupported::<M>(c, Function::SetRealInputDerivatives, "canInterpolateInputs=\"false\"") }
}

/// `fmi2GetRealOutputDerivatives`: not provided (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_real_output_derivatives<M: Fmi2Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { unsupported::<M>(c, Function::GetRealOutputDerivatives, "maxOutputDerivativeOrder=\"0\"") }
}

/// `fmi2CancelStep`: there is never a step to cancel (`canRunAsynchronuously="false"`).
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_cancel_step<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { unsupported::<M>(c, Function::CancelStep, "canRunAsynchronuously=\"false\"") }
}

// ---------------------------------------------------------------------------------------------
// Simulating the slave (section 4.2.2) and its status (section 4.2.3)
// ---------------------------------------------------------------------------------------------

/// `fmi2DoStep`, strict: `currentCommunicationPoint` must equal the instance's time (within
/// 1e-9·max(1, |t|)), the step size must be finite and > 0, the step must not pass the stop
/// time, and without `CAN_HANDLE_VARIABLE_STEP` it must equal the first step size.
/// `noSetFMUStatePriorToCurrentPoint` is ignored.
///
/// The model's answer maps to the status: [`StepOutcome::Completed`] → `fmi2OK`,
/// [`StepOutcome::Warning`] → `fmi2Warning` (the step is complete, the time advances, the
/// reason is logged with status `fmi2Warning`), [`StepError::Discard`] and
/// [`StepError::Terminate`] → `fmi2Discard` (state StepFailed), [`StepError::Error`] →
/// `fmi2Error` (state Error).
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_do_step<M: Fmi2Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    let f = Function::DoStep;
    let (t, h) = (current_communication_point, communication_step_size);
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            let now = inst.progress.time;
            if !(h.is_finite() && h > 0.0) {
                return fail(
                    &inst.logger,
                    f,
                    format_args!("communicationStepSize {h} must be finite and > 0"),
                );
            }
            if !t.is_finite() || !same_time(t, now) {
                return fail(
                    &inst.logger,
                    f,
                    format_args!("currentCommunicationPoint {t} does not match the FMU's time {now}"),
                );
            }
            if let Some(stop) = inst.progress.stop_time {
                if t + h > stop && !same_time(t + h, stop) {
                    return fail(
                        &inst.logger,
                        f,
                        format_args!("a step to {} passes stopTime {stop}", t + h),
                    );
                }
            }
            if !M::CAN_HANDLE_VARIABLE_STEP {
                match inst.progress.fixed_step {
                    None => inst.progress.fixed_step = Some(h),
                    Some(h0) if same_time(h, h0) => {}
                    Some(h0) => {
                        return fail(
                            &inst.logger,
                            f,
                            format_args!(
                                "step size {h} differs from {h0}: this FMU needs a constant \
                                 communication step (canHandleVariableCommunicationStepSize=\"false\")"
                            ),
                        )
                    }
                }
            }
            match inst.model.do_step(t, h, &inst.logger) {
                Ok(StepOutcome::Completed) => {
                    inst.progress.time = t + h;
                    fmi2Status::OK
                }
                Ok(StepOutcome::Warning(why)) => {
                    inst.logger.status(
                        fmi2Status::Warning,
                        format_args!("{}: step from t = {t} completed with a warning: {why}", f.name()),
                    );
                    inst.progress.time = t + h;
                    fmi2Status::Warning
                }
                Err(StepError::Discard(why)) => {
                    inst.logger.status(
                        fmi2Status::Discard,
                        format_args!("{}: step at t = {t} discarded: {why}", f.name()),
                    );
                    inst.progress.state = State::StepFailed;
                    fmi2Status::Discard
                }
                Err(StepError::Terminate(why)) => {
                    inst.logger.status(
                        fmi2Status::Discard,
                        format_args!("{}: the model asks to terminate at t = {t}: {why}", f.name()),
                    );
                    inst.progress.terminated = true;
                    inst.progress.state = State::StepFailed;
                    fmi2Status::Discard
                }
                Err(StepError::Error(why)) => fail(&inst.logger, f, format_args!("at t = {t}: {why}")),
            }
        })
    }
}

/// Writes `v` through `out` unless NULL (logged error).
///
/// # Safety
/// `out` must be NULL or writable.
unsafe fn write_status<T>(logger: &Logger, f: Function, out: *mut T, v: T) -> fmi2Status {
    if out.is_null() || !out.is_aligned() {
        return fail(logger, f, format_args!("value is NULL"));
    }
    // SAFETY: non-NULL and writable by contract.
    unsafe { out.write(v) };
    fmi2Status::OK
}

fn check_kind(logger: &Logger, f: Function, kind: fmi2StatusKind) -> Result<(), fmi2Status> {
    if (FMI2_DO_STEP_STATUS..=FMI2_TERMINATED).contains(&kind) {
        Ok(())
    } else {
        Err(fail(logger, f, format_args!("invalid fmi2StatusKind {kind}")))
    }
}

/// `fmi2GetStatus`: no kind applies (steps are never pending), so `fmi2Discard`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_status<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    let f = Function::GetStatus;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| match check_kind(&inst.logger, f, s) {
            Ok(()) => fmi2Status::Discard,
            Err(status) => status,
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the end of the last completed step (the
/// instance's time); other kinds give `fmi2Discard`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_real_status<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let f = Function::GetRealStatus;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            if let Err(status) = check_kind(&inst.logger, f, s) {
                return status;
            }
            if s == FMI2_LAST_SUCCESSFUL_TIME {
                write_status(&inst.logger, f, value, inst.progress.time)
            } else {
                fmi2Status::Discard
            }
        })
    }
}

/// `fmi2GetIntegerStatus`: FMI 2.0 defines no Integer status, so `fmi2Discard`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_integer_status<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    let f = Function::GetIntegerStatus;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| match check_kind(&inst.logger, f, s) {
            Ok(()) => fmi2Status::Discard,
            Err(status) => status,
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` tells whether the model asked to end the
/// simulation; other kinds give `fmi2Discard`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_boolean_status<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let f = Function::GetBooleanStatus;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| {
            if let Err(status) = check_kind(&inst.logger, f, s) {
                return status;
            }
            if s == FMI2_TERMINATED {
                let v = if inst.progress.terminated {
                    FMI2_TRUE
                } else {
                    FMI2_FALSE
                };
                write_status(&inst.logger, f, value, v)
            } else {
                fmi2Status::Discard
            }
        })
    }
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` only applies to pending steps, so `fmi2Discard`.
///
/// # Safety
/// See the [module documentation](self).
pub unsafe fn fmi2_get_string_status<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    let f = Function::GetStringStatus;
    // SAFETY: forwarded contract.
    unsafe {
        with_instance::<M>(c, f, |inst| match check_kind(&inst.logger, f, s) {
            Ok(()) => fmi2Status::Discard,
            Err(status) => status,
        })
    }
}
