//! A small FMI 2.0 master on the `fmi` crate: loads `UamController.fmu` and `UamPlant.fmu`,
//! connects them **by matching names** (from the two modelDescriptions, no list of names) and
//! runs them in the native runner's loop order, so that results compare with
//! `uam::runner::run` row by row.
//!
//! Loop at every communication point `t_k = k·T` (Gauss–Seidel, controller first):
//! plant outputs → controller inputs; scenario reference → controller; controller `doStep`;
//! controller outputs → plant inputs; scenario arm/payload → plant; record a row; plant
//! `doStep` (not after the last row).

#![allow(dead_code)]

use std::collections::HashMap;
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::{FmiImport, FmiInstance};
use uam::runner::{Record, RunSpec};
use uam_core::scenario::Scenario;
use uam_fmi::variables::VarType;
use uam_fmi::Fmi2Model;
use uam_fmus::{ControllerFmu, PlantFmu};

// ---------------------------------------------------------------------------------------------
// The FMUs and a log capture
// ---------------------------------------------------------------------------------------------

/// Both FMUs, packaged once per test binary from the cdylibs cargo built.
pub struct Fmus {
    pub dir: PathBuf,
    pub controller: Arc<Fmi2Import>,
    pub plant: Arc<Fmi2Import>,
}

pub fn fmus() -> &'static Fmus {
    static FMUS: OnceLock<Fmus> = OnceLock::new();
    FMUS.get_or_init(|| {
        install_log_capture();
        // One directory per test binary (its name without cargo's hash).
        let binary = std::env::current_exe().unwrap();
        let stem = binary.file_stem().unwrap().to_string_lossy().into_owned();
        let stem = stem.rsplit_once('-').map_or(stem.as_str(), |(s, _)| s).to_owned();
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("fmus-{stem}"));
        let (c, p) = uam_fmus::write_fmus(&dir).expect("packaging the FMUs (are the cdylibs built?)");
        Fmus {
            controller: Arc::new(fmi::import::from_path(&c).expect("importing UamController.fmu")),
            plant: Arc::new(fmi::import::from_path(&p).expect("importing UamPlant.fmu")),
            dir,
        }
    })
}

/// `(instance name, level, message)` of every message the FMUs logged (the `fmi` crate turns
/// the FMU's logger callback into `log` records whose target is the instance name).
static LOG: Mutex<Vec<(String, log::Level, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        if record.module_path() == Some("logger") {
            let entry = (record.target().to_owned(), record.level(), record.args().to_string());
            LOG.lock().unwrap().push(entry);
        }
    }
    fn flush(&self) {}
}

fn install_log_capture() {
    static CAPTURE: Capture = Capture;
    if log::set_logger(&CAPTURE).is_ok() {
        log::set_max_level(log::LevelFilter::Trace);
    }
}

/// Messages logged by the instance called `instance`.
pub fn messages(instance: &str) -> Vec<(log::Level, String)> {
    LOG.lock()
        .unwrap()
        .iter()
        .filter(|(name, _, _)| name == instance)
        .map(|(_, level, msg)| (*level, msg.clone()))
        .collect()
}

// ---------------------------------------------------------------------------------------------
// One slave with name lookup
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
}

/// The causalities a master cares about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Input,
    Output,
    Parameter,
    Other,
}

#[derive(Clone, Copy, Debug)]
pub struct Var {
    pub vr: u32,
    pub kind: Kind,
    pub causality: Role,
}

/// The variables of an FMU by name, from its modelDescription.xml.
pub fn variables(import: &Fmi2Import) -> HashMap<String, Var> {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .map(|v| {
            let kind = match v.elem {
                ScalarVariableElement::Real(_) => Kind::Real,
                ScalarVariableElement::Integer(_) => Kind::Integer,
                ScalarVariableElement::Boolean(_) => Kind::Boolean,
                _ => Kind::String,
            };
            let var = Var {
                vr: v.value_reference,
                kind,
                causality: match v.causality {
                    Causality::Input => Role::Input,
                    Causality::Output => Role::Output,
                    Causality::Parameter => Role::Parameter,
                    _ => Role::Other,
                },
            };
            (v.name.clone(), var)
        })
        .collect()
}

pub struct Slave {
    pub inst: InstanceCS,
    pub vars: HashMap<String, Var>,
    pub name: String,
}

impl Slave {
    /// A slave with `loggingOn = false`: errors are still logged (the harness always delivers
    /// them), the call trace is not.
    pub fn new(import: &Fmi2Import, name: &str) -> Slave {
        Slave {
            inst: import.instantiate_cs(name, false, false).expect("fmi2Instantiate"),
            vars: variables(import),
            name: name.to_owned(),
        }
    }

    pub fn var(&self, name: &str) -> Var {
        *self
            .vars
            .get(name)
            .unwrap_or_else(|| panic!("{}: no variable {name}", self.name))
    }

    /// Sets a Real, Integer (rounded) or Boolean (`!= 0`) variable.
    pub fn set(&mut self, name: &str, value: f64) -> Result<Fmi2Res, Fmi2Error> {
        let v = self.var(name);
        match v.kind {
            Kind::Real => self.inst.set_real(&[v.vr], &[value]),
            Kind::Integer => self.inst.set_integer(&[v.vr], &[value as i32]),
            Kind::Boolean => self.inst.set_boolean(&[v.vr], &[i32::from(value != 0.0)]),
            Kind::String => panic!("{name} is a String"),
        }
    }

    pub fn set_str(&mut self, name: &str, value: &str) -> Result<(), Fmi2Error> {
        let v = self.var(name);
        self.inst.set_string(&[v.vr], &[CString::new(value).unwrap()])
    }

    /// Reads a Real, Integer or Boolean (1/0) variable as f64.
    pub fn get(&mut self, name: &str) -> f64 {
        let v = self.var(name);
        read(&mut self.inst, v).unwrap_or_else(|e| panic!("{}: reading {name}: {e}", self.name))
    }

    pub fn enter_init(&mut self, stop: Option<f64>) {
        FmiInstance::enter_initialization_mode(&mut self.inst, None, 0.0, stop).expect("enter initialization mode");
    }

    pub fn exit_init(&mut self) {
        FmiInstance::exit_initialization_mode(&mut self.inst).expect("exit initialization mode");
    }
}

fn read(inst: &mut InstanceCS, v: Var) -> Result<f64, Fmi2Error> {
    Ok(match v.kind {
        Kind::Real => {
            let mut x = [0.0];
            inst.get_real(&[v.vr], &mut x)?;
            x[0]
        }
        Kind::Integer => {
            let mut x = [0];
            inst.get_integer(&[v.vr], &mut x)?;
            f64::from(x[0])
        }
        Kind::Boolean => {
            let mut x = [0];
            inst.get_boolean(&[v.vr], &mut x)?;
            if x[0] != 0 {
                1.0
            } else {
                0.0
            }
        }
        Kind::String => panic!("String variables are not columns"),
    })
}

// ---------------------------------------------------------------------------------------------
// Parameters of a run
// ---------------------------------------------------------------------------------------------

/// A parameter value for an FMU.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Num(f64),
    Str(String),
}

/// `(name, value)` of FMU parameters (and initial inputs).
pub type Parameters = Vec<(&'static str, Value)>;

/// The FMU parameters that reproduce `spec`: `(controller, plant)` lists of `(name, value)`.
///
/// The named parameters carry what the runner varies (law, adaptation start, KF preset, noise,
/// seed, arm, start pose); if the spec's parameters differ from what they give (custom base
/// parameters), `params_json` carries the spec's full parameter set. Checked in-process
/// against `RunSpec::{controller_params, plant_params}`.
pub fn fmu_parameters(spec: &RunSpec) -> (Parameters, Parameters) {
    use Value::Num;
    let cp = spec.controller_params();
    let kf = if cp.adaptation.kalman == uam_core::adaptive::KalmanParams::default() {
        0.0
    } else if cp.adaptation.kalman == uam_core::adaptive::KalmanParams::preset(uam_core::adaptive::KfPreset::Paper) {
        1.0
    } else {
        2.0
    };
    let b = |x: bool| Num(if x { 1.0 } else { 0.0 });
    let mut ctrl = vec![
        ("adaptive", b(cp.adaptation.law == uam_core::adaptive::LawKind::Kalman)),
        ("adaptation_start", Num(cp.adaptation.start_time)),
        ("kf_preset", Num(kf)),
        ("feed_forward", b(cp.feed_forward)),
        ("velocity_reference", b(cp.velocity_reference)),
        ("gravity", Num(cp.position.gravity)),
    ];
    if apply_in_process::<ControllerFmu>(&ctrl).controller_params().unwrap() != cp {
        ctrl.push(("params_json", Value::Str(serde_json::to_string(&cp).unwrap())));
    }
    let got = apply_in_process::<ControllerFmu>(&ctrl).controller_params().unwrap();
    assert_eq!(
        got, cp,
        "the FMU parameters do not reproduce the spec's controller parameters"
    );

    let pp = spec.plant_params();
    let sc = spec.scenario();
    let s0 = sc.sample(0.0);
    let mut plant = vec![
        ("arm_attached", b(pp.arm.attached)),
        ("payload_mass", Num(pp.payload.mass)),
        ("noise_enabled", b(pp.sensors.noise_enabled)),
        ("noise_seed", Num(pp.sensors.seed as f64)),
        ("gravity", Num(pp.environment.gravity)),
        ("integration_step", Num(pp.environment.integration_step)),
        ("start.pE", Num(sc.start[0])),
        ("start.pN", Num(sc.start[1])),
        ("start.pU", Num(sc.start[2])),
        ("start.theta", Num(s0.theta)),
        ("start.psi", Num(s0.psi)),
        // Initial values of the scenario's plant inputs (the arm pose of the trim).
        ("arm.q1_cmd", Num(s0.q_cmd[0])),
        ("arm.q2_cmd", Num(s0.q_cmd[1])),
        ("arm.q3_cmd", Num(s0.q_cmd[2])),
        ("payload.attached", b(s0.payload_attached)),
        ("payload.mass", Num(s0.payload_mass)),
    ];
    // The payload only matters with the arm: compare without it otherwise.
    let comparable = |mut p: uam_core::params::PlantParams| {
        if !pp.arm.attached {
            p.payload = pp.payload;
        }
        p
    };
    if comparable(apply_in_process::<PlantFmu>(&plant).plant_params().unwrap()) != pp {
        plant.insert(0, ("params_json", Value::Str(serde_json::to_string(&pp).unwrap())));
    }
    let got = comparable(apply_in_process::<PlantFmu>(&plant).plant_params().unwrap());
    assert_eq!(
        got, pp,
        "the FMU parameters do not reproduce the spec's plant parameters"
    );
    (ctrl, plant)
}

/// A model instance with `values` applied through its variable table's setters.
fn apply_in_process<M: Fmi2Model>(values: &[(&str, Value)]) -> M {
    let mut m = M::instantiate(None).unwrap();
    for (name, value) in values {
        let v = M::variables()
            .iter()
            .find(|v| v.name == *name)
            .unwrap_or_else(|| panic!("no variable {name}"));
        let r = match (&v.ty, value) {
            (VarType::Real(r), Value::Num(x)) => (r.set.unwrap())(&mut m, *x),
            (VarType::Integer(i), Value::Num(x)) => (i.set.unwrap())(&mut m, *x as i32),
            (VarType::Boolean(b), Value::Num(x)) => (b.set.unwrap())(&mut m, *x != 0.0),
            (VarType::String(s), Value::Str(x)) => (s.set.unwrap())(&mut m, &CString::new(x.as_str()).unwrap()),
            _ => panic!("{name}: wrong value type"),
        };
        r.unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    m
}

fn set_value(s: &mut Slave, name: &str, value: &Value) {
    match value {
        Value::Num(x) => s.set(name, *x).map(|_| ()),
        Value::Str(x) => s.set_str(name, x),
    }
    .unwrap_or_else(|e| panic!("{}: setting {name}: {e}", s.name));
}

// ---------------------------------------------------------------------------------------------
// The co-simulation
// ---------------------------------------------------------------------------------------------

/// Two slaves connected by name, playing a scenario.
pub struct CoSim {
    pub ctrl: Slave,
    pub plant: Slave,
    scenario: Scenario,
    pub dt: f64,
    /// Next communication point index.
    pub k: usize,
    p2c: (Vec<u32>, Vec<u32>),
    c2p: (Vec<u32>, Vec<u32>),
    buf: Vec<f64>,
    reference: [u32; 11],
    arm: [u32; 3],
    payload_attached: u32,
    payload_mass: u32,
}

/// The value references of `names` in `s`.
fn vrs<const N: usize>(s: &Slave, names: [&str; N]) -> [u32; N] {
    names.map(|n| s.var(n).vr)
}

impl CoSim {
    /// Instantiates, parameterises and initialises both FMUs for `spec` (instance names
    /// `<name>.controller`, `<name>.plant`).
    pub fn new(spec: &RunSpec, name: &str) -> CoSim {
        let f = fmus();
        Self::with_imports(spec, name, &f.controller, &f.plant)
    }

    /// [`CoSim::new`] with given imports (e.g. one `Arc` clone per thread).
    pub fn with_imports(spec: &RunSpec, name: &str, controller: &Fmi2Import, plant: &Fmi2Import) -> CoSim {
        let mut sim = Self::instantiate(spec, name, controller, plant);
        let (cpar, ppar) = fmu_parameters(spec);
        // Parameters and the scenario's initial plant inputs (they set the trim pose).
        for (n, v) in &cpar {
            set_value(&mut sim.ctrl, n, v);
        }
        for (n, v) in &ppar {
            set_value(&mut sim.plant, n, v);
        }
        let t_end = sim.scenario.t_end;
        // The controller also samples at t_end (the native runner's last row): a step to t_end + T.
        sim.ctrl.enter_init(Some(t_end + sim.dt));
        sim.plant.enter_init(Some(t_end));
        sim.ctrl.exit_init();
        sim.plant.exit_init();
        sim
    }

    /// Both FMUs instantiated and connected by name, not initialised (for restoring a
    /// serialized state into fresh instances).
    pub fn instantiate(spec: &RunSpec, name: &str, controller: &Fmi2Import, plant: &Fmi2Import) -> CoSim {
        let scenario = spec.scenario();
        let ctrl = Slave::new(controller, &format!("{name}.controller"));
        let plant = Slave::new(plant, &format!("{name}.plant"));
        // Connections: every controller input that is a plant output, and vice versa.
        let (mut p2c, mut c2p) = ((Vec::new(), Vec::new()), (Vec::new(), Vec::new()));
        let mut names: Vec<_> = ctrl.vars.iter().collect();
        names.sort_by_key(|(_, v)| v.vr);
        for (n, cv) in names {
            let Some(pv) = plant.vars.get(n) else { continue };
            match (cv.causality, pv.causality) {
                (Role::Input, Role::Output) => {
                    p2c.0.push(pv.vr);
                    p2c.1.push(cv.vr);
                }
                (Role::Output, Role::Input) => {
                    c2p.0.push(cv.vr);
                    c2p.1.push(pv.vr);
                }
                _ => continue,
            }
            assert!(cv.kind == Kind::Real && pv.kind == Kind::Real, "{n}");
        }
        use uam_core::ports as p;
        let reference = vrs(
            &ctrl,
            [
                p::REF_P[0],
                p::REF_P[1],
                p::REF_P[2],
                p::REF_THETA,
                p::REF_PSI,
                p::REF_V[0],
                p::REF_V[1],
                p::REF_V[2],
                p::REF_A[0],
                p::REF_A[1],
                p::REF_A[2],
            ],
        );
        let arm = vrs(&plant, p::ARM_Q_CMD);
        let [payload_attached, payload_mass] = vrs(&plant, [p::PAYLOAD_ATTACHED, p::PAYLOAD_MASS]);
        let buf = vec![0.0; p2c.0.len().max(c2p.0.len())];
        CoSim {
            ctrl,
            plant,
            scenario,
            dt: spec.controller_params().sample_period,
            k: 0,
            p2c,
            c2p,
            buf,
            reference,
            arm,
            payload_attached,
            payload_mass,
        }
    }

    /// Number of connections (plant → controller, controller → plant).
    pub fn connections(&self) -> (usize, usize) {
        (self.p2c.0.len(), self.c2p.0.len())
    }

    pub fn time(&self) -> f64 {
        self.k as f64 * self.dt
    }

    /// Everything at the current communication point up to (not including) the plant's step:
    /// afterwards the outputs of both slaves describe `t_k` as a native [`Record`] does.
    pub fn exchange_and_step_controller(&mut self) {
        let t = self.time();
        let s = self.scenario.sample(t);
        let n = self.p2c.0.len();
        self.plant.inst.get_real(&self.p2c.0, &mut self.buf[..n]).unwrap();
        self.ctrl.inst.set_real(&self.p2c.1, &self.buf[..n]).unwrap();
        let r = [
            s.p_enu[0], s.p_enu[1], s.p_enu[2], s.theta, s.psi, s.v_enu[0], s.v_enu[1], s.v_enu[2], s.a_enu[0],
            s.a_enu[1], s.a_enu[2],
        ];
        self.ctrl.inst.set_real(&self.reference, &r).unwrap();
        if let Err(e) = self.ctrl.inst.do_step(t, self.dt, true) {
            panic!("controller doStep at t = {t}: {e}: {:?}", messages(&self.ctrl.name));
        }
        let n = self.c2p.0.len();
        self.ctrl.inst.get_real(&self.c2p.0, &mut self.buf[..n]).unwrap();
        self.plant.inst.set_real(&self.c2p.1, &self.buf[..n]).unwrap();
        self.plant.inst.set_real(&self.arm, &s.q_cmd).unwrap();
        self.plant
            .inst
            .set_boolean(&[self.payload_attached], &[i32::from(s.payload_attached)])
            .unwrap();
        self.plant
            .inst
            .set_real(&[self.payload_mass], &[s.payload_mass])
            .unwrap();
    }

    pub fn step_plant(&mut self) {
        let t = self.time();
        if let Err(e) = self.plant.inst.do_step(t, self.dt, true) {
            panic!("plant doStep at t = {t}: {e}: {:?}", messages(&self.plant.name));
        }
        self.k += 1;
    }

    /// `n` whole communication steps (both FMUs step).
    pub fn advance(&mut self, n: usize) {
        for _ in 0..n {
            self.exchange_and_step_controller();
            self.step_plant();
        }
    }

    /// Like [`CoSim::advance`], recording `columns` at each communication point.
    pub fn trace(&mut self, n: usize, columns: &Columns) -> Vec<Vec<f64>> {
        let mut rows = Vec::with_capacity(n);
        for _ in 0..n {
            self.exchange_and_step_controller();
            rows.push(columns.read(self));
            self.step_plant();
        }
        rows
    }

    /// Runs `rows` communication points; `record(k, self)` sees each one before the plant
    /// steps. The plant does not step after the last row (as in the native runner).
    pub fn run(&mut self, rows: usize, mut record: impl FnMut(&mut CoSim)) {
        for i in 0..rows {
            self.exchange_and_step_controller();
            record(self);
            if i + 1 < rows {
                self.step_plant();
            }
        }
    }
}

/// Where each column comes from, batched per slave and type so that a row costs a few
/// `fmi2Get*` calls.
pub struct Columns {
    pub names: Vec<String>,
    time: Vec<usize>,
    /// `(controller?, kind)` → (value references, column indices).
    groups: Vec<(bool, Kind, Vec<u32>, Vec<usize>)>,
}

impl Columns {
    /// The CSV columns of `uam run` (headers of `sample`): a column is read from the FMU that
    /// outputs it, or else from the FMU it is an input of (reference, arm, payload).
    pub fn csv(sample: &Record, sim: &CoSim) -> Columns {
        let names = uam::output::headers(sample).into_iter().map(str::to_owned).collect();
        Self::new(names, sim)
    }

    /// Every output of both FMUs (controller first), in value-reference order.
    pub fn all_outputs(sim: &CoSim) -> Columns {
        let mut names = Vec::new();
        for s in [&sim.ctrl, &sim.plant] {
            let mut outs: Vec<_> = s.vars.iter().filter(|(_, v)| v.causality == Role::Output).collect();
            outs.sort_by_key(|(_, v)| v.vr);
            names.extend(outs.into_iter().map(|(n, _)| n.clone()));
        }
        Self::new(names, sim)
    }

    pub fn new(names: Vec<String>, sim: &CoSim) -> Columns {
        let mut time = Vec::new();
        let mut groups: Vec<(bool, Kind, Vec<u32>, Vec<usize>)> = Vec::new();
        for (j, n) in names.iter().enumerate() {
            let c = sim.ctrl.vars.get(n).copied();
            let p = sim.plant.vars.get(n).copied();
            let out = |v: Option<Var>| v.filter(|v| v.causality == Role::Output);
            let inp = |v: Option<Var>| v.filter(|v| v.causality == Role::Input);
            let (is_ctrl, v) = if n == "time" {
                time.push(j);
                continue;
            } else if let Some(v) = out(c) {
                (true, v)
            } else if let Some(v) = out(p) {
                (false, v)
            } else if let Some(v) = inp(c) {
                (true, v)
            } else if let Some(v) = inp(p) {
                (false, v)
            } else {
                panic!("column {n} is neither an output nor an input of the FMUs")
            };
            match groups.iter_mut().find(|g| g.0 == is_ctrl && g.1 == v.kind) {
                Some(g) => {
                    g.2.push(v.vr);
                    g.3.push(j);
                }
                None => groups.push((is_ctrl, v.kind, vec![v.vr], vec![j])),
            }
        }
        Columns { names, time, groups }
    }

    /// One row at the current communication point.
    pub fn read(&self, sim: &mut CoSim) -> Vec<f64> {
        let mut row = vec![0.0; self.names.len()];
        for &j in &self.time {
            row[j] = sim.time();
        }
        for (is_ctrl, kind, vrs, cols) in &self.groups {
            let inst = if *is_ctrl {
                &mut sim.ctrl.inst
            } else {
                &mut sim.plant.inst
            };
            match kind {
                Kind::Real => {
                    let mut x = vec![0.0; vrs.len()];
                    inst.get_real(vrs, &mut x).unwrap();
                    for (c, v) in cols.iter().zip(x) {
                        row[*c] = v;
                    }
                }
                Kind::Integer | Kind::Boolean => {
                    let mut x = vec![0; vrs.len()];
                    if *kind == Kind::Integer {
                        inst.get_integer(vrs, &mut x).unwrap();
                    } else {
                        inst.get_boolean(vrs, &mut x).unwrap();
                    }
                    for (c, v) in cols.iter().zip(x) {
                        row[*c] = if *kind == Kind::Boolean {
                            f64::from(i32::from(v != 0))
                        } else {
                            f64::from(v)
                        };
                    }
                }
                Kind::String => panic!("String variables are not columns"),
            }
        }
        row
    }
}

/// The native run's rows, column by column as in the CSV.
pub fn native_rows(records: &[Record]) -> Vec<Vec<f64>> {
    records
        .iter()
        .map(|r| {
            let mut row = Vec::new();
            uam::output::visit(r, &mut |_, v| row.push(v));
            row
        })
        .collect()
}

/// Co-simulates `spec` for as many rows as `native` has and returns the rows.
pub fn cosim_rows(spec: &RunSpec, name: &str, native: &[Record]) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut sim = CoSim::new(spec, name);
    let columns = Columns::csv(&native[0], &sim);
    let mut rows = Vec::with_capacity(native.len());
    sim.run(native.len(), |s| rows.push(columns.read(s)));
    (columns.names, rows)
}

/// Bitwise comparison (NaN equals NaN): `None` if identical, else a description of the
/// first difference and the largest absolute difference.
pub fn compare(names: &[String], a: &[Vec<f64>], b: &[Vec<f64>]) -> Option<String> {
    assert_eq!(a.len(), b.len(), "row counts differ");
    let same = |x: f64, y: f64| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
    let mut first = None;
    let mut max = (0.0f64, "");
    let mut count = 0usize;
    for (k, (ra, rb)) in a.iter().zip(b).enumerate() {
        for (j, (&x, &y)) in ra.iter().zip(rb).enumerate() {
            if !same(x, y) {
                count += 1;
                first.get_or_insert((k, names[j].as_str(), x, y));
                if (x - y).abs() > max.0 || (x - y).is_nan() {
                    max = ((x - y).abs(), names[j].as_str());
                }
            }
        }
    }
    first.map(|(k, n, x, y)| {
        format!(
            "{count} values differ; first at row {k} column {n}: {x:?} vs {y:?}; max |diff| {} in {}",
            max.0, max.1
        )
    })
}
