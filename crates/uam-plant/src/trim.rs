//! Hover trim: actuator setting and roll angle that hold the vehicle still
//! at a given arm pose, pitch and yaw.
//!
//! At rest with the arm still, equilibrium is `F + m g_B = 0` and
//! `M_O + m r_off × g_B = 0` (moments about the UAV CoM). With U of eq. (8)
//! that is linear in U but not in the roll angle φ: the tail's unbalanced
//! reaction torque is trimmed by differential tilt, which leaves a small
//! roll moment from the mains' torques that only a small bank angle (a small
//! side force) balances. Six equations, six unknowns (U, φ): Newton.

use crate::multibody::{self, BodyModel};
use crate::plant::{Plant, PlantError, PlantState};
use nalgebra::{Matrix6, Vector3, Vector6};
use uam_core::math::rotation_from_euler;
use uam_core::mixer::{actuators_from_control, Actuators, Mixer, Vector5};
use uam_core::params::PlantParams;

/// A hover trim point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trim {
    /// Control vector U (eq. 8).
    pub u: Vector5,
    /// Actuator setting from eq. (9).
    pub actuators: Actuators,
    /// Trim roll angle [rad].
    pub phi: f64,
    /// Whether eq. (9) had to clamp (the trim is then not exact).
    pub saturated: bool,
}

/// Trim failures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrimError {
    Param(uam_core::params::ParamError),
    /// Newton did not converge.
    NoConvergence,
}

impl core::fmt::Display for TrimError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TrimError::Param(e) => write!(f, "{e}"),
            TrimError::NoConvergence => f.write_str("hover trim did not converge"),
        }
    }
}

impl std::error::Error for TrimError {}

/// Hover trim for arm pose `q` (arm still), pitch `theta` and yaw `psi`.
pub fn hover_trim(params: &PlantParams, q: &Vector3<f64>, theta: f64, psi: f64) -> Result<Trim, TrimError> {
    params.validate().map_err(TrimError::Param)?;
    let mixer = Mixer::new(&params.vehicle);
    let bodies = BodyModel::new(&params.vehicle, &params.arm, &params.payload);
    let kin = multibody::kinematics(&bodies, q, &Vector3::zeros(), &Vector3::zeros());
    let mp = multibody::composite(&bodies, &kin);
    let g_w = params.environment.gravity_world();
    let residual = |u: &Vector5, phi: f64| -> Vector6<f64> {
        let g_b = rotation_from_euler(phi, theta, psi).inverse() * g_w;
        let w = mixer.b * u;
        let f = Vector3::new(w[0], w[1], w[2]) + g_b * mp.mass;
        let m = Vector3::new(w[3], w[4], w[5]) + mp.r_off.cross(&g_b) * mp.mass;
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    };
    let mut u = Vector5::zeros();
    let mut phi = 0.0;
    let scale = mp.mass * params.environment.gravity.max(1.0);
    for _ in 0..50 {
        let r = residual(&u, phi);
        if r.norm() <= 1e-12 * scale {
            let (actuators, saturated) = actuators_from_control(&u, &params.vehicle);
            return Ok(Trim {
                u,
                actuators,
                phi,
                saturated,
            });
        }
        let mut j = Matrix6::zeros();
        j.fixed_view_mut::<6, 5>(0, 0).copy_from(&mixer.b);
        let h = 1e-7;
        let dphi = (residual(&u, phi + h) - residual(&u, phi - h)) / (2.0 * h);
        j.set_column(5, &dphi);
        let dx = j.lu().solve(&(-r)).ok_or(TrimError::NoConvergence)?;
        u += dx.fixed_rows::<5>(0);
        phi += dx[5];
    }
    Err(TrimError::NoConvergence)
}

impl Plant {
    /// A plant hovering in trim at `position` with arm pose `q`, pitch `theta`
    /// and yaw `psi`: actuators and commands at the trim setting, at rest.
    pub fn new_trimmed(
        params: PlantParams,
        position: Vector3<f64>,
        q: Vector3<f64>,
        theta: f64,
        psi: f64,
    ) -> Result<(Plant, Trim), PlantError> {
        let trim = hover_trim(&params, &q, theta, psi).map_err(|e| match e {
            TrimError::Param(p) => PlantError::Param(p),
            TrimError::NoConvergence => PlantError::Diverged,
        })?;
        let state = PlantState::at_rest(position, (trim.phi, theta, psi), q, trim.actuators);
        Ok((Plant::new(params, state)?, trim))
    }
}
