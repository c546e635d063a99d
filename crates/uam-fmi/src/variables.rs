//! The variable table: the one place where a model declares its variables.
//!
//! Every variable is declared once, as a [`ScalarVariable`] in a `static` table returned by
//! [`Fmi2Model::variables`]. The `<ModelVariables>` and `<ModelStructure>` of
//! modelDescription.xml, the HTML documentation, the value-reference lookup and the
//! `fmi2Get*`/`fmi2Set*` dispatch are all derived from that table.
//!
//! ```
//! # use std::ffi::CStr;
//! # use serde::{Deserialize, Serialize};
//! use uam_fmi::variables::ScalarVariable;
//!
//! #[derive(Clone, Serialize, Deserialize)]
//! struct Spring { x: f64, k: f64, force: f64 }
//!
//! type V = ScalarVariable<Spring>;
//! static VARIABLES: [V; 3] = [
//!     V::real(0, "x", |m| m.x).output().unit("m").description("Position"),
//!     V::real(1, "F", |m| m.force)
//!         .input()
//!         .setter(|m, v| { m.force = v; Ok(()) })
//!         .start(0.0)
//!         .unit("N"),
//!     V::real(2, "k", |m| m.k)
//!         .parameter()
//!         .tunable()
//!         .setter(|m, v| { m.k = v; Ok(()) })
//!         .start(10.0)
//!         .min(0.0)
//!         .unit("N/m"),
//! ];
//! # assert_eq!(VARIABLES[2].name, "k");
//! ```
//!
//! Rules of the table (checked by [`validate_table`], which every model's tests should call):
//! the table is sorted by strictly increasing value reference (lookup is O(1) when
//! `vr == index`, O(log n) otherwise, and never allocates), names are unique and follow the
//! "structured" naming convention, the causality/variability/initial combination is one of
//! the FMI 2.0 table (section 2.2.7), `start` is given exactly where the spec requires or
//! allows it, inputs and parameters have a setter and outputs have none, start values lie in
//! `[min, max]` and equal what the freshly instantiated model reports.
//!
//! The builder methods are `const fn`s, so a table is checked as far as possible at compile
//! time: calling `.start_int(..)` on a Real variable, say, fails the build. Unsuffixed
//! type-specific methods (`setter`, `start`, `min`, `max`, `unit`) are for Real; the
//! `_int`/`_bool`/`_str` forms are for Integer, Boolean and String:
//!
//! ```compile_fail
//! # use uam_fmi::variables::ScalarVariable;
//! struct Counter { n: i32 }
//! // error: evaluation panicked: ScalarVariable::start is only for Real variables
//! static N: ScalarVariable<Counter> = ScalarVariable::<Counter>::integer(0, "n", |m| m.n).start(1.0);
//! ```

use std::collections::HashSet;
use std::ffi::CStr;

use crate::state_machine::State;
use crate::Fmi2Model;

/// `causality` (section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    /// Independent parameter, set by the environment.
    Parameter,
    /// Computed from parameters during initialization.
    CalculatedParameter,
    /// Set by the environment, may change at communication points.
    Input,
    /// Read by the environment.
    Output,
    /// Internal, readable for debugging.
    Local,
    /// The independent variable (time); at most one.
    Independent,
}

impl Causality {
    /// The XML attribute value.
    pub const fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// `variability` (section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// Changes only at communication points when set by the environment.
    Tunable,
    /// Changes only at discrete instants (all non-Real variables are at most discrete).
    Discrete,
    /// Real variables only: may change continuously.
    Continuous,
}

impl Variability {
    /// The XML attribute value.
    pub const fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// `initial` (section 2.2.7): how the start value is used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    /// Initialized with the start value.
    Exact,
    /// An iteration variable that starts with the start value.
    Approx,
    /// Computed from other variables during initialization; no start value.
    Calculated,
}

impl Initial {
    /// The XML attribute value.
    pub const fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// The values of `initial` that FMI 2.0 allows for a causality/variability combination, the
/// default first (the tables of section 2.2.7).
///
/// `None`: the combination itself is not allowed. `Some(&[])`: allowed, but `initial` must not
/// be given (inputs and the independent variable).
pub const fn initial_options(c: Causality, v: Variability) -> Option<&'static [Initial]> {
    use Causality as C;
    use Initial::*;
    use Variability as V;
    match (c, v) {
        (C::Parameter, V::Fixed | V::Tunable) => Some(&[Exact]),
        (C::CalculatedParameter, V::Fixed | V::Tunable) => Some(&[Calculated, Approx]),
        (C::Input, V::Discrete | V::Continuous) => Some(&[]),
        (C::Output | C::Local, V::Constant) => Some(&[Exact]),
        (C::Output, V::Discrete | V::Continuous) => Some(&[Calculated, Exact, Approx]),
        (C::Local, V::Fixed | V::Tunable) => Some(&[Calculated, Approx]),
        (C::Local, V::Discrete | V::Continuous) => Some(&[Calculated, Exact, Approx]),
        (C::Independent, V::Continuous) => Some(&[]),
        _ => None,
    }
}

/// Setter of a Real variable. The harness has already checked finiteness and `[min, max]`;
/// the model may reject further values with a message (logged, `fmi2Error`).
pub type RealSetter<M> = fn(&mut M, f64) -> Result<(), String>;
/// Setter of an Integer variable (already checked against `[min, max]`).
pub type IntegerSetter<M> = fn(&mut M, i32) -> Result<(), String>;
/// Setter of a Boolean variable.
pub type BooleanSetter<M> = fn(&mut M, bool) -> Result<(), String>;
/// Setter of a String variable (the harness has checked it is UTF-8).
pub type StringSetter<M> = fn(&mut M, &CStr) -> Result<(), String>;

/// How a Real variable is read: a function, or an `f64` place of the model
/// ([`ScalarVariable::real_field`], the only way to make one: its `unsafe` contract is what
/// lets the `fmi2GetReal` hot path read the place at its offset, without a call).
pub struct RealGet<M: 'static>(Get<M>);

enum Get<M: 'static> {
    Value(fn(&M) -> f64),
    Field(fn(&M) -> &f64),
}

impl<M> Clone for RealGet<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for RealGet<M> {}
impl<M> Clone for Get<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Get<M> {}

impl<M> RealGet<M> {
    /// A function computes the value.
    pub const fn value(get: fn(&M) -> f64) -> Self {
        RealGet(Get::Value(get))
    }

    /// The value in `m`.
    #[inline]
    pub fn read(&self, m: &M) -> f64 {
        match self.0 {
            Get::Value(get) => get(m),
            Get::Field(field) => *field(m),
        }
    }

    /// The function, if the value is computed by one.
    pub(crate) fn function(&self) -> Option<fn(&M) -> f64> {
        match self.0 {
            Get::Value(get) => Some(get),
            Get::Field(_) => None,
        }
    }

    /// The place, if the variable is a field declared with [`ScalarVariable::real_field`].
    pub(crate) fn field(&self) -> Option<fn(&M) -> &f64> {
        match self.0 {
            Get::Value(_) => None,
            Get::Field(field) => Some(field),
        }
    }
}

/// How a Real variable is written: a function, or an `f64` place of the model that only
/// stores the value ([`ScalarVariable::setter_field`], the only way to make one: its `unsafe`
/// contract is what lets the `fmi2SetReal` hot path write the place at its offset).
pub struct RealSet<M: 'static>(Set<M>);

enum Set<M: 'static> {
    Call(RealSetter<M>),
    Field(fn(&mut M) -> &mut f64),
}

impl<M> Clone for RealSet<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for RealSet<M> {}
impl<M> Clone for Set<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Set<M> {}

impl<M> RealSet<M> {
    /// A function takes the value (and may refuse it or do more).
    pub const fn call(set: RealSetter<M>) -> Self {
        RealSet(Set::Call(set))
    }

    /// Writes `x` into `m`.
    #[inline]
    pub fn apply(&self, m: &mut M, x: f64) -> Result<(), String> {
        match self.0 {
            Set::Call(set) => set(m, x),
            Set::Field(field) => {
                *field(m) = x;
                Ok(())
            }
        }
    }

    /// The function, if a function takes the value.
    pub(crate) fn function(&self) -> Option<RealSetter<M>> {
        match self.0 {
            Set::Call(set) => Some(set),
            Set::Field(_) => None,
        }
    }

    /// The place, if the variable's setter was declared with [`ScalarVariable::setter_field`].
    pub(crate) fn field(&self) -> Option<fn(&mut M) -> &mut f64> {
        match self.0 {
            Set::Call(_) => None,
            Set::Field(field) => Some(field),
        }
    }
}

/// Type-specific part of a Real variable (`<Real>` element).
pub struct RealVar<M: 'static> {
    /// Reads the value.
    pub get: RealGet<M>,
    /// Writes the value; `None` for read-only variables.
    pub set: Option<RealSet<M>>,
    /// `start`.
    pub start: Option<f64>,
    /// `unit`: the name of one of [`Fmi2Model::units`].
    pub unit: Option<&'static str>,
    /// `min`.
    pub min: Option<f64>,
    /// `max`.
    pub max: Option<f64>,
    /// `fmi2SetReal` accepts NaN and ±inf for this variable (inputs only): the model holds
    /// and reports invalid samples itself (e.g. a controller that holds its last command and
    /// sets a health bit). Otherwise a non-finite value is refused with `fmi2Error`.
    pub accepts_non_finite: bool,
}

/// Type-specific part of an Integer variable (`<Integer>` element).
pub struct IntegerVar<M: 'static> {
    /// Reads the value.
    pub get: fn(&M) -> i32,
    /// Writes the value; `None` for read-only variables.
    pub set: Option<IntegerSetter<M>>,
    /// `start`.
    pub start: Option<i32>,
    /// `min`.
    pub min: Option<i32>,
    /// `max`.
    pub max: Option<i32>,
}

/// Type-specific part of a Boolean variable (`<Boolean>` element).
pub struct BooleanVar<M: 'static> {
    /// Reads the value.
    pub get: fn(&M) -> bool,
    /// Writes the value; `None` for read-only variables.
    pub set: Option<BooleanSetter<M>>,
    /// `start`.
    pub start: Option<bool>,
}

/// Type-specific part of a String variable (`<String>` element).
///
/// The getter returns a `&CStr` borrowed from the model, so `fmi2GetString` hands out a
/// pointer without allocating; it stays valid until the model changes the string (the spec
/// only promises validity until the next call into the FMU).
pub struct StringVar<M: 'static> {
    /// Reads the value.
    pub get: fn(&M) -> &CStr,
    /// Writes the value; `None` for read-only variables.
    pub set: Option<StringSetter<M>>,
    /// `start`.
    pub start: Option<&'static str>,
}

/// The type of a variable with its type-specific attributes.
pub enum VarType<M: 'static> {
    /// `fmi2Real`.
    Real(RealVar<M>),
    /// `fmi2Integer`.
    Integer(IntegerVar<M>),
    /// `fmi2Boolean`.
    Boolean(BooleanVar<M>),
    /// `fmi2String`.
    String(StringVar<M>),
}

/// The base type of a variable without its attributes (compared on every get/set, so an
/// integer comparison rather than a string one).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer`.
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

impl BaseType {
    /// The XML element name.
    pub const fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

impl<M> VarType<M> {
    /// The base type.
    #[inline]
    pub const fn base(&self) -> BaseType {
        match self {
            VarType::Real(_) => BaseType::Real,
            VarType::Integer(_) => BaseType::Integer,
            VarType::Boolean(_) => BaseType::Boolean,
            VarType::String(_) => BaseType::String,
        }
    }

    /// `"Real"`, `"Integer"`, `"Boolean"` or `"String"`: the XML element name.
    pub const fn name(&self) -> &'static str {
        match self {
            VarType::Real(_) => "Real",
            VarType::Integer(_) => "Integer",
            VarType::Boolean(_) => "Boolean",
            VarType::String(_) => "String",
        }
    }

    /// Whether a setter is present.
    pub const fn has_setter(&self) -> bool {
        match self {
            VarType::Real(r) => r.set.is_some(),
            VarType::Integer(i) => i.set.is_some(),
            VarType::Boolean(b) => b.set.is_some(),
            VarType::String(s) => s.set.is_some(),
        }
    }

    /// Whether a start value is present.
    pub const fn has_start(&self) -> bool {
        match self {
            VarType::Real(r) => r.start.is_some(),
            VarType::Integer(i) => i.start.is_some(),
            VarType::Boolean(b) => b.start.is_some(),
            VarType::String(s) => s.start.is_some(),
        }
    }
}

/// One `<ScalarVariable>`: the single declaration of a variable.
///
/// Build it with [`ScalarVariable::real`] (or `integer`, `boolean`, `string`) and the `const`
/// builder methods; see the [module documentation](self) for an example.
pub struct ScalarVariable<M: 'static> {
    /// `name`, in the "structured" naming convention (e.g. `body.omega[2]`).
    pub name: &'static str,
    /// `valueReference`; the table is sorted by it.
    pub value_reference: u32,
    /// `description` (omitted from the XML when empty).
    pub description: &'static str,
    /// `causality`.
    pub causality: Causality,
    /// `variability`.
    pub variability: Variability,
    /// `initial`; `None` means the spec's default for the causality and variability.
    pub initial: Option<Initial>,
    /// Type, getter, setter and type-specific attributes.
    pub ty: VarType<M>,
}

macro_rules! wrong_type {
    ($method:literal, $ty:literal) => {
        panic!(concat!("ScalarVariable::", $method, " is only for ", $ty, " variables"))
    };
}

impl<M: 'static> ScalarVariable<M> {
    const fn new(value_reference: u32, name: &'static str, variability: Variability, ty: VarType<M>) -> Self {
        ScalarVariable {
            name,
            value_reference,
            description: "",
            causality: Causality::Local,
            variability,
            initial: None,
            ty,
        }
    }

    /// A Real variable, initially `local` and `continuous`.
    pub const fn real(value_reference: u32, name: &'static str, get: fn(&M) -> f64) -> Self {
        Self::real_with(value_reference, name, RealGet::value(get))
    }

    /// A Real variable stored in an `f64` place of the model, which `field` returns, initially
    /// `local` and `continuous`. `fmi2GetReal` reads it at its offset in the model (found once
    /// per instance from `field`), without calling a function.
    ///
    /// # Safety
    /// `field` must return the same `f64` place in every value of `M`: a path of struct
    /// fields and array elements at constant indices inside `M`, never through an enum or
    /// union payload (whose layout changes with the value). A place outside `M` (behind a
    /// `Box`, say) is allowed: the harness then calls `field`.
    pub const unsafe fn real_field(value_reference: u32, name: &'static str, field: fn(&M) -> &f64) -> Self {
        Self::real_with(value_reference, name, RealGet(Get::Field(field)))
    }

    const fn real_with(value_reference: u32, name: &'static str, get: RealGet<M>) -> Self {
        let ty = VarType::Real(RealVar {
            get,
            set: None,
            start: None,
            unit: None,
            min: None,
            max: None,
            accepts_non_finite: false,
        });
        Self::new(value_reference, name, Variability::Continuous, ty)
    }

    /// An Integer variable, initially `local` and `discrete`.
    pub const fn integer(value_reference: u32, name: &'static str, get: fn(&M) -> i32) -> Self {
        let ty = VarType::Integer(IntegerVar {
            get,
            set: None,
            start: None,
            min: None,
            max: None,
        });
        Self::new(value_reference, name, Variability::Discrete, ty)
    }

    /// A Boolean variable, initially `local` and `discrete`.
    pub const fn boolean(value_reference: u32, name: &'static str, get: fn(&M) -> bool) -> Self {
        let ty = VarType::Boolean(BooleanVar {
            get,
            set: None,
            start: None,
        });
        Self::new(value_reference, name, Variability::Discrete, ty)
    }

    /// A String variable, initially `local` and `discrete`.
    pub const fn string(value_reference: u32, name: &'static str, get: fn(&M) -> &CStr) -> Self {
        let ty = VarType::String(StringVar {
            get,
            set: None,
            start: None,
        });
        Self::new(value_reference, name, Variability::Discrete, ty)
    }

    /// `description`.
    pub const fn description(self, description: &'static str) -> Self {
        Self { description, ..self }
    }

    /// `causality`.
    pub const fn causality(self, causality: Causality) -> Self {
        Self { causality, ..self }
    }

    /// `variability`.
    pub const fn variability(self, variability: Variability) -> Self {
        Self { variability, ..self }
    }

    /// `initial` (only where the spec allows a choice; see [`initial_options`]).
    pub const fn initial(self, initial: Initial) -> Self {
        Self {
            initial: Some(initial),
            ..self
        }
    }

    /// `causality="input"` (keeps the variability: continuous for Real, discrete otherwise).
    pub const fn input(self) -> Self {
        self.causality(Causality::Input)
    }

    /// `causality="output"`.
    pub const fn output(self) -> Self {
        self.causality(Causality::Output)
    }

    /// `causality="parameter" variability="fixed"`; chain [`Self::tunable`] for tunable ones.
    pub const fn parameter(self) -> Self {
        self.causality(Causality::Parameter).variability(Variability::Fixed)
    }

    /// `causality="calculatedParameter" variability="fixed"`.
    pub const fn calculated_parameter(self) -> Self {
        self.causality(Causality::CalculatedParameter)
            .variability(Variability::Fixed)
    }

    /// `variability="tunable"`.
    pub const fn tunable(self) -> Self {
        self.variability(Variability::Tunable)
    }

    /// `variability="discrete"`.
    pub const fn discrete(self) -> Self {
        self.variability(Variability::Discrete)
    }

    /// Setter of a Real variable.
    pub const fn setter(self, set: RealSetter<M>) -> Self {
        self.real_setter(RealSet::call(set))
    }

    /// A Real variable whose setter only stores the value in the `f64` place of the model that
    /// `field` returns: `fmi2SetReal` writes it at its offset in the model (found once per
    /// instance), without calling a function.
    ///
    /// # Safety
    /// As for [`Self::real_field`]: `field` must return the same `f64` place in every value
    /// of `M`, never inside an enum or union payload.
    pub const unsafe fn setter_field(self, field: fn(&mut M) -> &mut f64) -> Self {
        self.real_setter(RealSet(Set::Field(field)))
    }

    const fn real_setter(self, set: RealSet<M>) -> Self {
        match self.ty {
            VarType::Real(r) => Self {
                ty: VarType::Real(RealVar { set: Some(set), ..r }),
                ..self
            },
            _ => wrong_type!("setter", "Real"),
        }
    }

    /// `start` of a Real variable.
    pub const fn start(self, start: f64) -> Self {
        match self.ty {
            VarType::Real(r) => Self {
                ty: VarType::Real(RealVar {
                    start: Some(start),
                    ..r
                }),
                ..self
            },
            _ => wrong_type!("start", "Real"),
        }
    }

    /// `unit` of a Real variable.
    pub const fn unit(self, unit: &'static str) -> Self {
        match self.ty {
            VarType::Real(r) => Self {
                ty: VarType::Real(RealVar { unit: Some(unit), ..r }),
                ..self
            },
            _ => wrong_type!("unit", "Real"),
        }
    }

    /// `min` of a Real variable.
    pub const fn min(self, min: f64) -> Self {
        match self.ty {
            VarType::Real(r) => Self {
                ty: VarType::Real(RealVar { min: Some(min), ..r }),
                ..self
            },
            _ => wrong_type!("min", "Real"),
        }
    }

    /// `max` of a Real variable.
    pub const fn max(self, max: f64) -> Self {
        match self.ty {
            VarType::Real(r) => Self {
                ty: VarType::Real(RealVar { max: Some(max), ..r }),
                ..self
            },
            _ => wrong_type!("max", "Real"),
        }
    }

    /// A Real input whose setter also receives NaN and ±inf (see
    /// [`RealVar::accepts_non_finite`]); `[min, max]` still applies to finite values.
    pub const fn accept_non_finite(self) -> Self {
        match self.ty {
            VarType::Real(r) => Self {
                ty: VarType::Real(RealVar {
                    accepts_non_finite: true,
                    ..r
                }),
                ..self
            },
            _ => wrong_type!("accept_non_finite", "Real"),
        }
    }

    /// Setter of an Integer variable.
    pub const fn setter_int(self, set: IntegerSetter<M>) -> Self {
        match self.ty {
            VarType::Integer(i) => Self {
                ty: VarType::Integer(IntegerVar { set: Some(set), ..i }),
                ..self
            },
            _ => wrong_type!("setter_int", "Integer"),
        }
    }

    /// `start` of an Integer variable.
    pub const fn start_int(self, start: i32) -> Self {
        match self.ty {
            VarType::Integer(i) => Self {
                ty: VarType::Integer(IntegerVar {
                    start: Some(start),
                    ..i
                }),
                ..self
            },
            _ => wrong_type!("start_int", "Integer"),
        }
    }

    /// `min` of an Integer variable.
    pub const fn min_int(self, min: i32) -> Self {
        match self.ty {
            VarType::Integer(i) => Self {
                ty: VarType::Integer(IntegerVar { min: Some(min), ..i }),
                ..self
            },
            _ => wrong_type!("min_int", "Integer"),
        }
    }

    /// `max` of an Integer variable.
    pub const fn max_int(self, max: i32) -> Self {
        match self.ty {
            VarType::Integer(i) => Self {
                ty: VarType::Integer(IntegerVar { max: Some(max), ..i }),
                ..self
            },
            _ => wrong_type!("max_int", "Integer"),
        }
    }

    /// Setter of a Boolean variable.
    pub const fn setter_bool(self, set: BooleanSetter<M>) -> Self {
        match self.ty {
            VarType::Boolean(b) => Self {
                ty: VarType::Boolean(BooleanVar { set: Some(set), ..b }),
                ..self
            },
            _ => wrong_type!("setter_bool", "Boolean"),
        }
    }

    /// `start` of a Boolean variable.
    pub const fn start_bool(self, start: bool) -> Self {
        match self.ty {
            VarType::Boolean(b) => Self {
                ty: VarType::Boolean(BooleanVar {
                    start: Some(start),
                    ..b
                }),
                ..self
            },
            _ => wrong_type!("start_bool", "Boolean"),
        }
    }

    /// Setter of a String variable.
    pub const fn setter_str(self, set: StringSetter<M>) -> Self {
        match self.ty {
            VarType::String(s) => Self {
                ty: VarType::String(StringVar { set: Some(set), ..s }),
                ..self
            },
            _ => wrong_type!("setter_str", "String"),
        }
    }

    /// `start` of a String variable.
    pub const fn start_str(self, start: &'static str) -> Self {
        match self.ty {
            VarType::String(s) => Self {
                ty: VarType::String(StringVar {
                    start: Some(start),
                    ..s
                }),
                ..self
            },
            _ => wrong_type!("start_str", "String"),
        }
    }

    /// The value of `initial` in effect: the declared one, or the spec's default.
    /// `None` for inputs and the independent variable (and illegal combinations).
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| initial_options(self.causality, self.variability).and_then(|opts| opts.first().copied()))
    }

    /// Whether the XML must carry a `start` attribute for this variable: initial is exact or
    /// approx, or it is an input (section 2.2.7, attribute `start`).
    pub fn requires_start(&self) -> bool {
        self.causality == Causality::Input || matches!(self.effective_initial(), Some(Initial::Exact | Initial::Approx))
    }

    /// Whether `fmi2Set*` may change this variable in `state`; `Err` says why not.
    ///
    /// These are the footnotes of the call table in section 4.2.4:
    /// * Instantiated: variability ≠ constant and initial exact or approx (and inputs);
    /// * InitializationMode: variability ≠ constant and initial exact, or causality input;
    /// * StepComplete: causality input, or causality parameter with variability tunable.
    pub fn settable_in(&self, state: State) -> Result<(), &'static str> {
        // The common case first: an input set where inputs may be set.
        if self.causality == Causality::Input && state.accepts_inputs() && self.ty.has_setter() {
            return Ok(());
        }
        if !self.ty.has_setter() {
            return Err("the variable is read-only (it has no setter)");
        }
        if self.variability == Variability::Constant {
            return Err("a constant cannot be set");
        }
        let input = self.causality == Causality::Input;
        let initial = self.effective_initial();
        let allowed = match state {
            State::Instantiated => input || matches!(initial, Some(Initial::Exact | Initial::Approx)),
            State::InitializationMode => input || initial == Some(Initial::Exact),
            State::StepComplete => {
                input || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
            }
            _ => false,
        };
        if allowed {
            Ok(())
        } else if self.causality == Causality::Parameter && state == State::StepComplete {
            Err("a fixed parameter can only be set before fmi2ExitInitializationMode")
        } else if state == State::StepComplete {
            Err("only inputs and tunable parameters can be set after initialization")
        } else {
            Err("this variable cannot be set in this state (see initial/causality)")
        }
    }
}

/// Looks a value reference up in a table sorted by value reference: O(1) when the value
/// reference equals the index, O(log n) otherwise; no allocation.
#[inline]
pub fn find<M>(table: &[ScalarVariable<M>], vr: u32) -> Option<&ScalarVariable<M>> {
    if let Some(v) = table.get(vr as usize) {
        if v.value_reference == vr {
            return Some(v);
        }
    }
    table
        .binary_search_by_key(&vr, |v| v.value_reference)
        .ok()
        .map(|i| &table[i])
}

/// Whether value references strictly increase along the table (what [`find`] relies on).
pub fn is_sorted_by_vr<M>(table: &[ScalarVariable<M>]) -> bool {
    table.windows(2).all(|w| w[0].value_reference < w[1].value_reference)
}

/// `<BaseUnit>` (section 2.2.2): the SI exponents and `factor`/`offset` such that
/// `value_in_base_units = factor * value + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
    pub factor: f64,
    pub offset: f64,
}

impl BaseUnit {
    /// `(attribute name, exponent)` of the eight SI exponents, in the order of the FMI and SSP
    /// schemas (`kg m s A K mol cd rad`).
    pub const fn exponents(&self) -> [(&'static str, i32); 8] {
        [
            ("kg", self.kg),
            ("m", self.m),
            ("s", self.s),
            ("A", self.a),
            ("K", self.k),
            ("mol", self.mol),
            ("cd", self.cd),
            ("rad", self.rad),
        ]
    }

    /// All exponents zero, factor 1, offset 0; start struct updates from here:
    /// `BaseUnit { m: 1, s: -1, ..BaseUnit::DIMENSIONLESS }`.
    pub const DIMENSIONLESS: BaseUnit = BaseUnit {
        kg: 0,
        m: 0,
        s: 0,
        a: 0,
        k: 0,
        mol: 0,
        cd: 0,
        rad: 0,
        factor: 1.0,
        offset: 0.0,
    };
}

/// `<DisplayUnit>` (section 2.2.2): `display_value = factor * value + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisplayUnit {
    /// `name`, e.g. `"deg"`.
    pub name: &'static str,
    /// `factor`.
    pub factor: f64,
    /// `offset`.
    pub offset: f64,
}

/// One `<Unit>` of `<UnitDefinitions>` (section 2.2.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    /// `name`, referenced by [`RealVar::unit`], e.g. `"m/s2"`.
    pub name: &'static str,
    /// `<BaseUnit>`.
    pub base: BaseUnit,
    /// `<DisplayUnit>`s.
    pub display_units: &'static [DisplayUnit],
}

impl UnitDef {
    /// A unit without display units.
    pub const fn new(name: &'static str, base: BaseUnit) -> Self {
        UnitDef {
            name,
            base,
            display_units: &[],
        }
    }
}

/// Whether `name` follows the "structured" naming convention of section 2.2.9 (the subset we
/// use): dot-separated identifiers `[A-Za-z_][A-Za-z0-9_]*`, each optionally followed by
/// array indices `[1,2]`.
pub fn is_structured_name(name: &str) -> bool {
    fn ident_ok(part: &str) -> bool {
        let (ident, indices) = match part.find('[') {
            Some(i) => (&part[..i], Some(&part[i..])),
            None => (part, None),
        };
        let mut chars = ident.chars();
        let first_ok = matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_');
        let rest_ok = chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
        let indices_ok = match indices {
            None => true,
            Some(idx) => idx.split_inclusive(']').all(|group| {
                group
                    .strip_prefix('[')
                    .and_then(|g| g.strip_suffix(']'))
                    .is_some_and(|inner| {
                        inner
                            .split(',')
                            .all(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
                    })
            }),
        };
        first_ok && rest_ok && indices_ok
    }
    !name.is_empty() && name.split('.').all(ident_ok)
}

/// Everything wrong with `M`'s declarations, one message per problem (empty: all good).
///
/// Checks the variable table (see the [module documentation](self)), the units, the log
/// categories and the model constants, and compares the declared start values with the
/// values of a model made by `M::instantiate(None)`.
pub fn table_problems<M: Fmi2Model>() -> Vec<String> {
    let mut problems = Vec::new();
    let table = M::variables();
    let mut p = |s: String| problems.push(s);

    if M::MODEL_IDENTIFIER.is_empty()
        || !M::MODEL_IDENTIFIER
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
        || M::MODEL_IDENTIFIER.starts_with(|c: char| c.is_ascii_digit())
    {
        p(format!(
            "MODEL_IDENTIFIER {:?} must be a C identifier",
            M::MODEL_IDENTIFIER
        ));
    }
    if M::GUID.is_empty() || M::MODEL_NAME.is_empty() {
        p("GUID and MODEL_NAME must not be empty".into());
    }
    for (what, value) in [
        ("DEFAULT_START_TIME", M::DEFAULT_START_TIME),
        ("DEFAULT_STOP_TIME", M::DEFAULT_STOP_TIME),
    ] {
        if value.is_some_and(|v| !v.is_finite()) {
            p(format!("{what} must be finite"));
        }
    }
    for (what, value) in [
        ("DEFAULT_STEP_SIZE", M::DEFAULT_STEP_SIZE),
        ("DEFAULT_TOLERANCE", M::DEFAULT_TOLERANCE),
    ] {
        if value.is_some_and(|v| !(v.is_finite() && v > 0.0)) {
            p(format!("{what} must be finite and > 0"));
        }
    }

    // Units.
    let mut unit_names = HashSet::new();
    for u in M::units() {
        if u.name.is_empty() || !unit_names.insert(u.name) {
            p(format!("unit {:?} is empty or defined twice", u.name));
        }
        if !(u.base.factor.is_finite() && u.base.factor != 0.0 && u.base.offset.is_finite()) {
            p(format!(
                "unit {:?}: factor must be finite and non-zero, offset finite",
                u.name
            ));
        }
        for d in u.display_units {
            if !(d.factor.is_finite() && d.factor != 0.0 && d.offset.is_finite()) {
                p(format!("display unit {:?} of {:?}: bad factor/offset", d.name, u.name));
            }
        }
    }

    // Log categories.
    let mut categories = HashSet::new();
    let all_categories = crate::logging::STANDARD_CATEGORIES
        .iter()
        .chain(M::extra_log_categories());
    for (name, _) in all_categories {
        if name.is_empty() || name.contains('\0') || !categories.insert(*name) {
            p(format!(
                "log category {name:?} is empty, contains NUL or is declared twice"
            ));
        }
    }
    if categories.len() > crate::logging::MAX_CATEGORIES {
        p(format!(
            "at most {} log categories are supported",
            crate::logging::MAX_CATEGORIES
        ));
    }

    // Variables.
    if table.is_empty() {
        p("the variable table is empty".into());
    }
    if !is_sorted_by_vr(table) {
        p("the variable table must be sorted by strictly increasing value reference".into());
    }
    let mut names = HashSet::new();
    let mut independents = 0;
    let reference = M::instantiate(None);
    if let Err(e) = &reference {
        p(format!("M::instantiate(None) failed, start values not compared: {e}"));
    }
    for v in table {
        let n = v.name;
        if !is_structured_name(n) {
            p(format!("{n:?}: not a structured variable name"));
        }
        if !names.insert(n) {
            p(format!("{n:?}: name declared twice"));
        }
        if v.description.contains(['\0', '\r']) {
            p(format!("{n:?}: description contains NUL or CR"));
        }
        let Some(options) = initial_options(v.causality, v.variability) else {
            p(format!(
                "{n:?}: causality={} with variability={} is not allowed (FMI 2.0 section 2.2.7)",
                v.causality.as_str(),
                v.variability.as_str()
            ));
            continue;
        };
        if let Some(i) = v.initial {
            if !options.contains(&i) {
                p(format!(
                    "{n:?}: initial={} not allowed for causality={} variability={}",
                    i.as_str(),
                    v.causality.as_str(),
                    v.variability.as_str()
                ));
            }
        }
        if v.variability == Variability::Continuous && !matches!(v.ty, VarType::Real(_)) {
            p(format!("{n:?}: only Real variables can be continuous"));
        }
        if v.causality == Causality::Independent {
            independents += 1;
            if !matches!(v.ty, VarType::Real(_)) {
                p(format!("{n:?}: the independent variable must be Real"));
            }
        }
        // start: required for exact/approx and inputs, forbidden for calculated/independent.
        let forbids_start = v.causality == Causality::Independent || v.effective_initial() == Some(Initial::Calculated);
        if v.requires_start() && !v.ty.has_start() {
            p(format!("{n:?}: a start value is required"));
        }
        if forbids_start && v.ty.has_start() {
            p(format!(
                "{n:?}: a start value is not allowed (initial=calculated or independent)"
            ));
        }
        // Setters: inputs and parameters need one; what the environment only reads has none.
        match v.causality {
            Causality::Input | Causality::Parameter if !v.ty.has_setter() => {
                p(format!("{n:?}: inputs and parameters need a setter"))
            }
            Causality::Output | Causality::CalculatedParameter | Causality::Independent if v.ty.has_setter() => p(
                format!("{n:?}: {} variables must not have a setter", v.causality.as_str()),
            ),
            _ => {}
        }
        if v.variability == Variability::Constant && v.ty.has_setter() {
            p(format!("{n:?}: constants must not have a setter"));
        } else if v.causality == Causality::Local
            && v.ty.has_setter()
            && !matches!(v.effective_initial(), Some(Initial::Exact | Initial::Approx))
        {
            p(format!(
                "{n:?}: a local with initial=calculated can never be set, remove its setter"
            ));
        }
        match &v.ty {
            VarType::Real(r) => {
                for (what, x) in [("start", r.start), ("min", r.min), ("max", r.max)] {
                    if x.is_some_and(|x| !x.is_finite()) {
                        p(format!("{n:?}: {what} must be finite"));
                    }
                }
                if let (Some(lo), Some(hi)) = (r.min, r.max) {
                    if lo > hi {
                        p(format!("{n:?}: min > max"));
                    }
                }
                if let Some(s) = r.start {
                    if r.min.is_some_and(|lo| s < lo) || r.max.is_some_and(|hi| s > hi) {
                        p(format!("{n:?}: start {s} outside [min, max]"));
                    }
                }
                if r.accepts_non_finite && v.causality != Causality::Input {
                    p(format!("{n:?}: only inputs can accept non-finite values"));
                }
                if let Some(u) = r.unit {
                    if !unit_names.contains(u) {
                        p(format!("{n:?}: unit {u:?} is not in M::units()"));
                    }
                }
                if let (Ok(m), Some(s)) = (&reference, r.start) {
                    let actual = r.get.read(m);
                    if actual.to_bits() != s.to_bits() {
                        p(format!(
                            "{n:?}: declared start {s:?} but the instantiated model has {actual:?}"
                        ));
                    }
                }
            }
            VarType::Integer(i) => {
                if let (Some(lo), Some(hi)) = (i.min, i.max) {
                    if lo > hi {
                        p(format!("{n:?}: min > max"));
                    }
                }
                if let Some(s) = i.start {
                    if i.min.is_some_and(|lo| s < lo) || i.max.is_some_and(|hi| s > hi) {
                        p(format!("{n:?}: start {s} outside [min, max]"));
                    }
                }
                if let (Ok(m), Some(s)) = (&reference, i.start) {
                    let actual = (i.get)(m);
                    if actual != s {
                        p(format!(
                            "{n:?}: declared start {s} but the instantiated model has {actual}"
                        ));
                    }
                }
            }
            VarType::Boolean(b) => {
                if let (Ok(m), Some(s)) = (&reference, b.start) {
                    let actual = (b.get)(m);
                    if actual != s {
                        p(format!(
                            "{n:?}: declared start {s} but the instantiated model has {actual}"
                        ));
                    }
                }
            }
            VarType::String(st) => {
                if st.start.is_some_and(|s| s.contains('\0')) {
                    p(format!("{n:?}: start contains NUL"));
                }
                if let (Ok(m), Some(s)) = (&reference, st.start) {
                    let actual = (st.get)(m);
                    if actual.to_bytes() != s.as_bytes() {
                        p(format!(
                            "{n:?}: declared start {s:?} but the instantiated model has {actual:?}"
                        ));
                    }
                }
            }
        }
    }
    if independents > 1 {
        p("at most one variable can be independent".into());
    }
    problems
}

/// Panics with the list of [`table_problems`] if there are any. Call it from every model's
/// tests: `#[test] fn table() { uam_fmi::validate_table::<MyModel>() }`.
#[track_caller]
pub fn validate_table<M: Fmi2Model>() {
    let problems = table_problems::<M>();
    assert!(
        problems.is_empty(),
        "{} has {} problem(s) in its FMI declarations:\n  - {}",
        M::MODEL_NAME,
        problems.len(),
        problems.join("\n  - ")
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn structured_names() {
        for ok in ["x", "_a1", "body.omega", "u[1]", "a.b[2,3].c", "q[1][2]"] {
            assert!(is_structured_name(ok), "{ok}");
        }
        for bad in ["", "1x", "a..b", "a.", "x y", "u[]", "u[a]", "u[1", "der(x)", "a-b"] {
            assert!(!is_structured_name(bad), "{bad}");
        }
    }

    #[test]
    fn initial_table() {
        use Causality as C;
        use Variability as V;
        assert_eq!(initial_options(C::Parameter, V::Fixed), Some(&[Initial::Exact][..]));
        assert_eq!(initial_options(C::Input, V::Continuous), Some(&[][..]));
        assert_eq!(initial_options(C::Parameter, V::Continuous), None);
        assert_eq!(initial_options(C::Input, V::Constant), None);
        assert_eq!(initial_options(C::Output, V::Fixed), None);
        assert_eq!(
            initial_options(C::Output, V::Continuous).map(|o| o[0]),
            Some(Initial::Calculated)
        );
    }

    struct Dummy {
        a: f64,
    }

    type V = ScalarVariable<Dummy>;

    static TABLE: [V; 3] = [
        V::real(0, "a", |m| m.a).output(),
        V::real(1, "b", |m| m.a).input().setter(|m, v| {
            m.a = v;
            Ok(())
        }),
        V::real(5, "c", |m| m.a).parameter().tunable().setter(|_, _| Ok(())),
    ];

    #[test]
    fn lookup_by_value_reference() {
        assert_eq!(find(&TABLE, 0).map(|v| v.name), Some("a"));
        assert_eq!(find(&TABLE, 1).map(|v| v.name), Some("b"));
        assert_eq!(find(&TABLE, 5).map(|v| v.name), Some("c"));
        assert!(find(&TABLE, 2).is_none());
        assert!(find(&TABLE, u32::MAX).is_none());
        assert!(is_sorted_by_vr(&TABLE));
    }

    #[test]
    fn settable_per_state() {
        let [out, input, tunable] = &TABLE;
        assert!(out.settable_in(State::Instantiated).is_err());
        assert!(input.settable_in(State::Instantiated).is_ok());
        assert!(input.settable_in(State::StepComplete).is_ok());
        assert!(tunable.settable_in(State::StepComplete).is_ok());
        assert!(tunable.settable_in(State::Terminated).is_err());
    }
}
