//! `modelDescription.xml` (FMI 2.0.4 chapter 2.2), generated from the model's constants and
//! its variable table with quick-xml.
//!
//! What is emitted and why:
//! * `<fmiModelDescription>` with `variableNamingConvention="structured"` and
//!   `numberOfEventIndicators="0"` (section 2.2.1); no generation date, so the file is
//!   reproducible.
//! * `<CoSimulation>` (section 4.3.1) with truthful capability flags only. Never
//!   `canHandleMultipleSetPerTimeInstant` (a Model Exchange attribute that the `fmi` crate's
//!   strict parser rejects here).
//! * `<UnitDefinitions>` (section 2.2.2), `<LogCategories>` (2.2.4), `<DefaultExperiment>`
//!   (2.2.5).
//! * `<ModelVariables>` (2.2.7) in table order, so the 1-based index of a variable is its
//!   position in the table plus one. `causality` and `variability` are always written
//!   (the defaults, "local"/"continuous", would be wrong for non-Real types); `initial` only
//!   when declared; `start` only where the spec allows it (never for calculated variables or
//!   the independent variable). No `declaredType`, no `<Annotations>`.
//! * `<ModelStructure>` (2.2.8): `<Outputs>` lists every output, `<InitialUnknowns>` every
//!   output with initial approx/calculated and every calculated parameter, in index order.
//!   `dependencies` is omitted, which the spec defines as "depends on all knowns" — true,
//!   if conservative.

use std::io;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::logging::STANDARD_CATEGORIES;
use crate::variables::{Causality, Initial, VarType};
use crate::Fmi2Model;

/// The `generationTool` attribute.
pub const GENERATION_TOOL: &str = concat!("uam-fmi ", env!("CARGO_PKG_VERSION"));

/// A float in XML (`xs:double`): Rust's shortest round-trip representation, e.g. `1.0`,
/// `0.001`, `1e-7` (non-finite values never reach here: [`crate::validate_table`] rejects
/// them).
pub(crate) fn real(x: f64) -> String {
    format!("{x:?}")
}

fn flag(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

/// The complete `modelDescription.xml` of `M`.
pub fn model_description<M: Fmi2Model>() -> String {
    let mut out = Vec::new();
    // Writing into a Vec<u8> cannot fail; the io::Result only exists because quick-xml's
    // writer is generic over io::Write.
    write_model_description::<M>(&mut out).expect("writing XML into memory cannot fail");
    String::from_utf8(out).expect("quick-xml writes UTF-8 from &str input")
}

/// Writes `modelDescription.xml` of `M` to `out`.
pub fn write_model_description<M: Fmi2Model>(out: impl io::Write) -> io::Result<()> {
    let mut w = Writer::new_with_indent(out, b' ', 2);
    let start = |w: &mut Writer<_>, e: BytesStart<'_>| w.write_event(Event::Start(e));
    let empty = |w: &mut Writer<_>, e: BytesStart<'_>| w.write_event(Event::Empty(e));
    let end = |w: &mut Writer<_>, name: &str| w.write_event(Event::End(BytesEnd::new(name)));

    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;

    let mut root = BytesStart::new("fmiModelDescription");
    root.push_attribute(("fmiVersion", "2.0"));
    root.push_attribute(("modelName", M::MODEL_NAME));
    root.push_attribute(("guid", M::GUID));
    if !M::DESCRIPTION.is_empty() {
        root.push_attribute(("description", M::DESCRIPTION));
    }
    if let Some(version) = M::VERSION {
        root.push_attribute(("version", version));
    }
    root.push_attribute(("generationTool", GENERATION_TOOL));
    root.push_attribute(("variableNamingConvention", "structured"));
    root.push_attribute(("numberOfEventIndicators", "0"));
    start(&mut w, root)?;

    let mut cs = BytesStart::new("CoSimulation");
    cs.push_attribute(("modelIdentifier", M::MODEL_IDENTIFIER));
    cs.push_attribute(("needsExecutionTool", "false"));
    cs.push_attribute((
        "canHandleVariableCommunicationStepSize",
        flag(M::CAN_HANDLE_VARIABLE_STEP),
    ));
    cs.push_attribute(("canInterpolateInputs", "false"));
    cs.push_attribute(("maxOutputDerivativeOrder", "0"));
    cs.push_attribute(("canRunAsynchronuously", "false"));
    cs.push_attribute(("canBeInstantiatedOnlyOncePerProcess", "false"));
    cs.push_attribute(("canNotUseMemoryManagementFunctions", "true"));
    cs.push_attribute(("canGetAndSetFMUstate", "true"));
    cs.push_attribute(("canSerializeFMUstate", "true"));
    cs.push_attribute(("providesDirectionalDerivative", "false"));
    empty(&mut w, cs)?;

    if !M::units().is_empty() {
        start(&mut w, BytesStart::new("UnitDefinitions"))?;
        for u in M::units() {
            let mut unit = BytesStart::new("Unit");
            unit.push_attribute(("name", u.name));
            start(&mut w, unit)?;
            let mut base = BytesStart::new("BaseUnit");
            let b = &u.base;
            for (name, exponent) in b.exponents() {
                if exponent != 0 {
                    base.push_attribute((name, exponent.to_string().as_str()));
                }
            }
            if b.factor != 1.0 {
                base.push_attribute(("factor", real(b.factor).as_str()));
            }
            if b.offset != 0.0 {
                base.push_attribute(("offset", real(b.offset).as_str()));
            }
            empty(&mut w, base)?;
            for d in u.display_units {
                let mut display = BytesStart::new("DisplayUnit");
                display.push_attribute(("name", d.name));
                if d.factor != 1.0 {
                    display.push_attribute(("factor", real(d.factor).as_str()));
                }
                if d.offset != 0.0 {
                    display.push_attribute(("offset", real(d.offset).as_str()));
                }
                empty(&mut w, display)?;
            }
            end(&mut w, "Unit")?;
        }
        end(&mut w, "UnitDefinitions")?;
    }

    start(&mut w, BytesStart::new("LogCategories"))?;
    for (name, description) in STANDARD_CATEGORIES.iter().chain(M::extra_log_categories()) {
        let mut category = BytesStart::new("Category");
        category.push_attribute(("name", *name));
        if !description.is_empty() {
            category.push_attribute(("description", *description));
        }
        empty(&mut w, category)?;
    }
    end(&mut w, "LogCategories")?;

    let experiment = [
        ("startTime", M::DEFAULT_START_TIME),
        ("stopTime", M::DEFAULT_STOP_TIME),
        ("tolerance", M::DEFAULT_TOLERANCE),
        ("stepSize", M::DEFAULT_STEP_SIZE),
    ];
    if experiment.iter().any(|(_, v)| v.is_some()) {
        let mut e = BytesStart::new("DefaultExperiment");
        for (name, value) in experiment {
            if let Some(v) = value {
                e.push_attribute((name, real(v).as_str()));
            }
        }
        empty(&mut w, e)?;
    }

    start(&mut w, BytesStart::new("ModelVariables"))?;
    for (index, v) in M::variables().iter().enumerate() {
        w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {} ",
            index + 1
        ))))?;
        let mut sv = BytesStart::new("ScalarVariable");
        sv.push_attribute(("name", v.name));
        sv.push_attribute(("valueReference", v.value_reference.to_string().as_str()));
        if !v.description.is_empty() {
            sv.push_attribute(("description", v.description));
        }
        sv.push_attribute(("causality", v.causality.as_str()));
        sv.push_attribute(("variability", v.variability.as_str()));
        if let Some(initial) = v.initial {
            sv.push_attribute(("initial", initial.as_str()));
        }
        start(&mut w, sv)?;
        let start_allowed = v.causality != Causality::Independent && v.effective_initial() != Some(Initial::Calculated);
        let mut ty = BytesStart::new(v.ty.name());
        match &v.ty {
            VarType::Real(r) => {
                if let Some(unit) = r.unit {
                    ty.push_attribute(("unit", unit));
                }
                if let Some(min) = r.min {
                    ty.push_attribute(("min", real(min).as_str()));
                }
                if let Some(max) = r.max {
                    ty.push_attribute(("max", real(max).as_str()));
                }
                if let (Some(s), true) = (r.start, start_allowed) {
                    ty.push_attribute(("start", real(s).as_str()));
                }
            }
            VarType::Integer(i) => {
                if let Some(min) = i.min {
                    ty.push_attribute(("min", min.to_string().as_str()));
                }
                if let Some(max) = i.max {
                    ty.push_attribute(("max", max.to_string().as_str()));
                }
                if let (Some(s), true) = (i.start, start_allowed) {
                    ty.push_attribute(("start", s.to_string().as_str()));
                }
            }
            VarType::Boolean(b) => {
                if let (Some(s), true) = (b.start, start_allowed) {
                    ty.push_attribute(("start", flag(s)));
                }
            }
            VarType::String(s) => {
                if let (Some(s), true) = (s.start, start_allowed) {
                    ty.push_attribute(("start", s));
                }
            }
        }
        empty(&mut w, ty)?;
        end(&mut w, "ScalarVariable")?;
    }
    end(&mut w, "ModelVariables")?;

    start(&mut w, BytesStart::new("ModelStructure"))?;
    let (outputs, initial_unknowns) = model_structure::<M>();
    for (element, indices) in [("Outputs", outputs), ("InitialUnknowns", initial_unknowns)] {
        if indices.is_empty() {
            continue;
        }
        start(&mut w, BytesStart::new(element))?;
        for index in indices {
            let mut unknown = BytesStart::new("Unknown");
            unknown.push_attribute(("index", index.to_string().as_str()));
            empty(&mut w, unknown)?;
        }
        end(&mut w, element)?;
    }
    end(&mut w, "ModelStructure")?;

    end(&mut w, "fmiModelDescription")?;
    w.into_inner().write_all(b"\n")
}

/// The 1-based indices of `<Outputs>` and `<InitialUnknowns>` (section 2.2.8), ascending.
pub fn model_structure<M: Fmi2Model>() -> (Vec<usize>, Vec<usize>) {
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for (i, v) in M::variables().iter().enumerate() {
        let index = i + 1;
        let initial = v.effective_initial();
        if v.causality == Causality::Output {
            outputs.push(index);
            if matches!(initial, Some(Initial::Approx | Initial::Calculated)) {
                initial_unknowns.push(index);
            }
        }
        if v.causality == Causality::CalculatedParameter {
            initial_unknowns.push(index);
        }
    }
    (outputs, initial_unknowns)
}
