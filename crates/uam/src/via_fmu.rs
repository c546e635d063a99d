//! `uam run … --via fmu` / `uam paper --via fmu` (cargo feature `fmu-import`): the same
//! scenarios through `UamController.fmu` and `UamPlant.fmu`, imported with the `fmi` crate
//! (which runs bindgen at build time and so needs libclang — hence off by default).
//!
//! The FMUs are packaged from the shared libraries cargo built next to the binary, connected
//! **by matching names** (every controller input that is a plant output and vice versa, read
//! from the two modelDescriptions) and stepped in the native runner's order at every
//! communication point `t_k`: plant outputs → controller inputs, scenario reference →
//! controller, controller `doStep`, controller outputs → plant inputs, scenario arm/payload →
//! plant, record a row, plant `doStep`. Every [`Record`] is read back from the FMUs' outputs,
//! so the CSV, the summary and the plots are the FMUs' own (bit-identical with the native
//! run, as `crates/uam-cosim` tests).

use crate::metrics::{LossMonitor, LossReason};
use crate::runner::{check_loss, summarise, Record, RunResult, RunSpec, TruthRow};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::traits::{FmiImport, FmiInstance};
use std::collections::HashMap;
use std::ffi::CString;
use std::path::Path;
use uam_core::controller::{ControllerOutput, Health};
use uam_core::mixer::{Actuators, Matrix5, Vector5};
use uam_core::ports as p;
use uam_plant::SensorReadings;

/// Causality as far as connecting matters.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Role {
    Input,
    Output,
    Other,
}

type Vars = HashMap<String, (u32, bool, Role)>;

fn variables(import: &Fmi2Import) -> Vars {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .map(|v| {
            let role = match v.causality {
                Causality::Input => Role::Input,
                Causality::Output => Role::Output,
                _ => Role::Other,
            };
            (
                v.name.clone(),
                (
                    v.value_reference,
                    matches!(v.elem, ScalarVariableElement::Real(_)),
                    role,
                ),
            )
        })
        .collect()
}

struct Slave {
    inst: InstanceCS,
    vars: Vars,
    name: &'static str,
}

impl Slave {
    fn vr(&self, name: &str) -> Result<u32, String> {
        self.vars
            .get(name)
            .map(|v| v.0)
            .ok_or_else(|| format!("{}: no variable `{name}`", self.name))
    }

    fn vrs<const N: usize>(&self, names: [&str; N]) -> Result<[u32; N], String> {
        let mut out = [0; N];
        for (o, n) in out.iter_mut().zip(names) {
            *o = self.vr(n)?;
        }
        Ok(out)
    }

    fn err(&self, what: &str, e: impl std::fmt::Display) -> String {
        format!("{}: {what}: {e}", self.name)
    }

    fn set_real(&mut self, name: &str, x: f64) -> Result<(), String> {
        let vr = self.vr(name)?;
        self.inst
            .set_real(&[vr], &[x])
            .map(|_| ())
            .map_err(|e| self.err(name, e))
    }

    fn set_bool(&mut self, name: &str, b: bool) -> Result<(), String> {
        let vr = self.vr(name)?;
        self.inst
            .set_boolean(&[vr], &[i32::from(b)])
            .map(|_| ())
            .map_err(|e| self.err(name, e))
    }

    fn set_int(&mut self, name: &str, i: i32) -> Result<(), String> {
        let vr = self.vr(name)?;
        self.inst
            .set_integer(&[vr], &[i])
            .map(|_| ())
            .map_err(|e| self.err(name, e))
    }

    fn set_str(&mut self, name: &str, s: &str) -> Result<(), String> {
        let vr = self.vr(name)?;
        let c = CString::new(s).map_err(|e| self.err(name, e))?;
        self.inst.set_string(&[vr], &[c]).map_err(|e| self.err(name, e))
    }

    fn get<const N: usize>(&mut self, vrs: &[u32; N]) -> Result<[f64; N], String> {
        let mut x = [0.0; N];
        self.inst
            .get_real(vrs, &mut x)
            .map_err(|e| self.err("fmi2GetReal", e))?;
        Ok(x)
    }
}

/// Run one spec through the two FMUs written to `fmu_dir`.
pub fn run_via_fmu(spec: &RunSpec, fmu_dir: &Path) -> Result<RunResult, String> {
    let (cpath, ppath) = uam_fmus::write_fmus(fmu_dir).map_err(|e| format!("packaging the FMUs: {e}"))?;
    let cimp: Fmi2Import = fmi::import::from_path(&cpath).map_err(|e| format!("importing {}: {e}", cpath.display()))?;
    let pimp: Fmi2Import = fmi::import::from_path(&ppath).map_err(|e| format!("importing {}: {e}", ppath.display()))?;
    let mut ctrl = Slave {
        inst: cimp
            .instantiate_cs("controller", false, false)
            .map_err(|e| format!("controller: {e}"))?,
        vars: variables(&cimp),
        name: "UamController",
    };
    let mut plant = Slave {
        inst: pimp
            .instantiate_cs("plant", false, false)
            .map_err(|e| format!("plant: {e}"))?,
        vars: variables(&pimp),
        name: "UamPlant",
    };

    // Parameters: the full parameter sets as JSON, and the named parameters (which override
    // the fields they name) set to the same values.
    let cp = spec.controller_params();
    ctrl.set_str("params_json", &serde_json::to_string(&cp).map_err(|e| e.to_string())?)?;
    ctrl.set_bool("adaptive", cp.adaptation.law == uam_core::adaptive::LawKind::Kalman)?;
    ctrl.set_real("adaptation_start", cp.adaptation.start_time)?;
    ctrl.set_int("kf_preset", uam_fmus::controller::kf_preset::FROM_JSON)?;
    ctrl.set_bool("feed_forward", cp.feed_forward)?;
    ctrl.set_bool("velocity_reference", cp.velocity_reference)?;
    ctrl.set_real("gravity", cp.position.gravity)?;
    let pp = spec.plant_params();
    let sc = spec.scenario();
    let s0 = sc.sample(0.0);
    plant.set_str("params_json", &serde_json::to_string(&pp).map_err(|e| e.to_string())?)?;
    plant.set_bool("arm_attached", pp.arm.attached)?;
    plant.set_real("payload_mass", pp.payload.mass)?;
    plant.set_bool("noise_enabled", pp.sensors.noise_enabled)?;
    plant.set_int(
        "noise_seed",
        i32::try_from(pp.sensors.seed).map_err(|_| "seed must fit in an FMI Integer")?,
    )?;
    plant.set_real("gravity", pp.environment.gravity)?;
    plant.set_real("integration_step", pp.environment.integration_step)?;
    for (i, n) in ["start.pE", "start.pN", "start.pU"].into_iter().enumerate() {
        plant.set_real(n, sc.start[i])?;
    }
    plant.set_real("start.theta", s0.theta)?;
    plant.set_real("start.psi", s0.psi)?;
    for i in 0..3 {
        plant.set_real(p::ARM_Q_CMD[i], s0.q_cmd[i])?;
    }
    plant.set_bool(p::PAYLOAD_ATTACHED, s0.payload_attached)?;
    plant.set_real(p::PAYLOAD_MASS, s0.payload_mass)?;

    let dt = cp.sample_period;
    let n = (sc.t_end / dt).round() as usize;
    FmiInstance::enter_initialization_mode(&mut ctrl.inst, None, 0.0, Some(sc.t_end + dt))
        .map_err(|e| ctrl.err("init", e))?;
    FmiInstance::enter_initialization_mode(&mut plant.inst, None, 0.0, Some(sc.t_end))
        .map_err(|e| plant.err("init", e))?;
    FmiInstance::exit_initialization_mode(&mut ctrl.inst).map_err(|e| ctrl.err("init", e))?;
    FmiInstance::exit_initialization_mode(&mut plant.inst).map_err(|e| plant.err("init", e))?;

    // Connections by name.
    let (mut p2c, mut c2p) = ((Vec::new(), Vec::new()), (Vec::new(), Vec::new()));
    let mut names: Vec<_> = ctrl.vars.iter().map(|(k, v)| (k.clone(), *v)).collect();
    names.sort_by_key(|(_, v)| v.0);
    for (name, (cvr, creal, ccaus)) in names {
        let Some(&(pvr, preal, pcaus)) = plant.vars.get(&name) else {
            continue;
        };
        if !(creal && preal) {
            continue;
        }
        match (ccaus, pcaus) {
            (Role::Input, Role::Output) => {
                p2c.0.push(pvr);
                p2c.1.push(cvr);
            }
            (Role::Output, Role::Input) => {
                c2p.0.push(cvr);
                c2p.1.push(pvr);
            }
            _ => {}
        }
    }
    let r_vr = ctrl.vrs([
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
    ])?;
    let arm_vr = plant.vrs(p::ARM_Q_CMD)?;
    let [att_vr, mass_vr] = plant.vrs([p::PAYLOAD_ATTACHED, p::PAYLOAD_MASS])?;
    // What a Record needs, read back from the outputs.
    let sens = (
        plant.vrs(p::SENS_GYRO)?,
        plant.vrs(p::SENS_ACCEL)?,
        plant.vrs(p::SENS_ACT)?,
        plant.vrs(p::SENS_P)?,
        plant.vrs(p::SENS_V)?,
        plant.vrs(p::SENS_EULER)?,
    );
    let truth = (
        plant.vrs(p::TRUTH_P)?,
        plant.vrs(p::TRUTH_EULER)?,
        plant.vrs(p::TRUTH_OMEGA)?,
        plant.vrs(p::TRUTH_ACC)?,
        plant.vrs(p::TRUTH_Q)?,
        plant.vrs(p::TRUTH_R_OFF)?,
        plant.vrs([p::TRUTH_MASS])?,
        plant.vrs(p::G_TRUE_INV.concat().try_into().map_err(|_| "G_TRUE_INV")?)?,
    );
    let outs = (
        ctrl.vrs(p::CMD_ACT)?,
        ctrl.vrs(p::CTRL_ACC_CMD)?,
        ctrl.vrs(p::CTRL_ACC)?,
        ctrl.vrs([p::CTRL_PHI_CMD])?,
        ctrl.vrs(p::K_HAT)?,
        ctrl.vrs(p::G_HAT_INV.concat().try_into().map_err(|_| "G_HAT_INV")?)?,
        ctrl.vr(p::CTRL_HEALTH)?,
    );
    let mut buf = vec![0.0; p2c.0.len().max(c2p.0.len())];
    let mut records = Vec::with_capacity(n + 1);
    let mut monitor = LossMonitor::default();
    let mut lost = None;
    for k in 0..=n {
        let t = k as f64 * dt;
        let s = sc.sample(t);
        let m = p2c.0.len();
        plant
            .inst
            .get_real(&p2c.0, &mut buf[..m])
            .map_err(|e| plant.err("fmi2GetReal", e))?;
        ctrl.inst
            .set_real(&p2c.1, &buf[..m])
            .map_err(|e| ctrl.err("fmi2SetReal", e))?;
        let r = [
            s.p_enu[0], s.p_enu[1], s.p_enu[2], s.theta, s.psi, s.v_enu[0], s.v_enu[1], s.v_enu[2], s.a_enu[0],
            s.a_enu[1], s.a_enu[2],
        ];
        ctrl.inst.set_real(&r_vr, &r).map_err(|e| ctrl.err("fmi2SetReal", e))?;
        ctrl.inst
            .do_step(t, dt, true)
            .map_err(|e| ctrl.err(&format!("fmi2DoStep at t = {t}"), e))?;
        let m = c2p.0.len();
        ctrl.inst
            .get_real(&c2p.0, &mut buf[..m])
            .map_err(|e| ctrl.err("fmi2GetReal", e))?;
        plant
            .inst
            .set_real(&c2p.1, &buf[..m])
            .map_err(|e| plant.err("fmi2SetReal", e))?;
        plant
            .inst
            .set_real(&arm_vr, &s.q_cmd)
            .map_err(|e| plant.err("fmi2SetReal", e))?;
        plant
            .inst
            .set_boolean(&[att_vr], &[i32::from(s.payload_attached)])
            .map_err(|e| plant.err("fmi2SetBoolean", e))?;
        plant
            .inst
            .set_real(&[mass_vr], &[s.payload_mass])
            .map_err(|e| plant.err("fmi2SetReal", e))?;

        let act = |a: [f64; 5]| Actuators::from_array(a);
        let sensors = SensorReadings {
            gyro: plant.get(&sens.0)?,
            accel: plant.get(&sens.1)?,
            actuators: act(plant.get(&sens.2)?),
            position: plant.get(&sens.3)?,
            velocity: plant.get(&sens.4)?,
            euler: plant.get(&sens.5)?,
            q: plant.get(&truth.4)?,
        };
        let g_inv: [f64; 25] = plant.get(&truth.7)?;
        let truth_row = TruthRow {
            position: plant.get(&truth.0)?,
            euler: plant.get(&truth.1)?,
            omega: plant.get(&truth.2)?,
            acc: plant.get(&truth.3)?,
            q: plant.get(&truth.4)?,
            r_off: plant.get(&truth.5)?,
            mass: plant.get(&truth.6)?[0],
            g_inv: Matrix5::from_row_slice(&g_inv),
        };
        let mut health = [0i32];
        ctrl.inst
            .get_integer(&[outs.6], &mut health)
            .map_err(|e| ctrl.err("fmi2GetInteger", e))?;
        let g_hat: [f64; 25] = ctrl.get(&outs.5)?;
        let out = ControllerOutput {
            actuator_cmd: act(ctrl.get(&outs.0)?),
            acc_cmd: Vector5::from(ctrl.get(&outs.1)?),
            acc_filtered: Vector5::from(ctrl.get(&outs.2)?),
            u0: Vector5::zeros(),
            u_cmd: Vector5::zeros(),
            phi_cmd: ctrl.get(&outs.3)?[0],
            theta_cmd: s.theta,
            psi_cmd: s.psi,
            k_hat: ctrl.get(&outs.4)?,
            g_inv_hat: Matrix5::from_row_slice(&g_hat),
            health: Health::from_bits(health[0] as u32),
            time: t,
        };
        let rec = Record {
            time: t,
            reference: s,
            sensors,
            truth: truth_row,
            ctrl: out,
        };
        records.push(rec);
        if let Some(reason) = check_loss(&mut monitor, &rec) {
            lost = Some((t, reason));
            break;
        }
        if k == n {
            break;
        }
        if plant.inst.do_step(t, dt, true).is_err() {
            // The plant discards a step whose state would become non-finite.
            lost = Some((t, LossReason::NotFinite));
            break;
        }
    }
    let summary = summarise(spec, &records, lost);
    Ok(RunResult {
        spec: *spec,
        records,
        summary,
    })
}
