//! `uam_params`: the part of [`ControllerParams`] a flight-stack integrator
//! tunes, as a flat `#[repr(C)]` struct without padding. Everything not in
//! it (the vehicle model that gives G_ini, gravity, the gimbal-lock guard,
//! the reference prefilter, the weights' sign classes) is taken from
//! `ControllerParams::default()`.
//!
//! Flags and enumerations are `uint32_t` (never C `bool`/`enum` fields: a
//! stray value in those would be undefined behaviour on the Rust side); a
//! value other than the documented ones is `UAM_RESULT_PARAM_OUT_OF_RANGE`.
//! Field paths (`position.kp`, `adaptation.kalman.q`, …) are the core's, so
//! the name `uam_params_invalid_field` reports is the C member path.

#![allow(non_camel_case_types)]

use crate::result::uam_result;
use core::ffi::{c_char, CStr};
use uam_core::adaptive::{KalmanParams, KfPreset, LawKind};
use uam_core::controller::{AdaptationParams, AttitudeLoopParams, ControllerParams, IndiParams, PositionLoopParams};

/// `adaptation.law`: traditional INDI with the fixed `G_ini⁻¹` (adaptation off).
pub const UAM_LAW_FIXED: u32 = 0;
/// `adaptation.law`: the Kalman-filter adaptive law (eqs. 21–23).
pub const UAM_LAW_KALMAN: u32 = 1;

/// `uam_params_kf_preset`: normalised U, 10 Hz updates, weight floor 0.3 (the default).
pub const UAM_KF_PRESET_NORMALISED: u32 = 0;
/// `uam_params_kf_preset`: the paper's raw values (update every sample, Q = 1e-18, R = 0.81).
pub const UAM_KF_PRESET_PAPER: u32 = 1;

/// Position loop, per axis x, y, z of the yaw-pitch frame C (body without roll).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct uam_position_params {
    /// Proportional gains [1/s²], ≥ 0.
    pub kp: [f64; 3],
    /// Integral gains [1/s³], ≥ 0.
    pub ki: [f64; 3],
    /// Derivative gains (on the velocity error) [1/s], ≥ 0.
    pub kd: [f64; 3],
    /// Clamp of each integral contribution [m/s²], ≥ 0.
    pub i_limit: [f64; 3],
    /// Limit of each PID acceleration demand, before gravity compensation [m/s²], > 0.
    pub accel_limit: [f64; 3],
    /// Integrate only while |position error| ≤ band [m]; 0 = always.
    pub integration_band: f64,
    /// Roll command limit [rad], 0 < max_roll < π/2.
    pub max_roll: f64,
}

/// Attitude loop, per Euler axis φ, θ, ψ.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct uam_attitude_params {
    /// Proportional gains [1/s²], ≥ 0.
    pub kp: [f64; 3],
    /// Integral gains [1/s³], ≥ 0.
    pub ki: [f64; 3],
    /// Derivative gains [1/s], ≥ 0.
    pub kd: [f64; 3],
    /// Clamp of each integral contribution [rad/s²], ≥ 0.
    pub i_limit: [f64; 3],
    /// Limit of each body angular-acceleration command [rad/s²], > 0.
    pub accel_limit: [f64; 3],
    /// Integrate only while |angle error| ≤ band [rad]; 0 = always.
    pub integration_band: f64,
}

/// INDI inner loop.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct uam_indi_params {
    /// Time constant of the (same) first-order low-pass on Acc and U0 [s], > 0.
    pub filter_tau: f64,
}

/// Kalman-filter adaptive law (used when `adaptation.law == UAM_LAW_KALMAN`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct uam_kalman_params {
    /// Time constant of the law's own low-pass filters on U and Acc [s], > 0.
    pub filter_tau: f64,
    /// ΔU and the regressor are divided by this [(rad/s)²], > 0 (1 = raw).
    pub u_scale: f64,
    /// Update period = increment interval [s], ≥ 0 (0 = every sample).
    pub update_period: f64,
    /// Process noise variance per update and weight (eq. 22), ≥ 0.
    pub q: f64,
    /// Measurement noise variance per row (eq. 23), > 0.
    pub r: f64,
    /// Initial covariance P0 = p0·I, > 0.
    pub p0: f64,
    /// Initial value of every weight (1: Ĝ⁻¹ starts at G_ini⁻¹), within the weight bounds.
    pub k0: f64,
    /// Weight bound: every weight stays in [−bound, bound] (sign-definite ones in [min_weight, bound]), > 0.
    pub bound: f64,
    /// Lower bound of the sign-definite weights, 0 ≤ min_weight < bound.
    pub min_weight: f64,
    /// Skip an update when ‖ΔAcc‖₂ is below this (mixed rad/s², m/s²), ≥ 0 (0 = off).
    pub min_excitation: f64,
    /// Cap of the covariance diagonal, ≥ p0.
    pub p_max: f64,
}

/// Adaptation switch and timing.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct uam_adaptation_params {
    /// `UAM_LAW_FIXED` (adaptation off) or `UAM_LAW_KALMAN`.
    pub law: u32,
    /// 1: skip a Kalman update if the actuators saturated during its window; 0: do not.
    pub skip_on_saturation: u32,
    /// Controller time at which adaptation starts [s], ≥ 0.
    pub start_time: f64,
    /// The Kalman law's parameters.
    pub kalman: uam_kalman_params,
}

/// Controller parameters. Fill with `uam_params_default`, change what you
/// need, pass to `uam_controller_new` (which validates everything).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct uam_params {
    /// Fixed sample period T [s], 0 < T ≤ 0.05 (default 0.002 = 500 Hz).
    /// Every `uam_controller_step` must pass this value as `dt`.
    pub sample_period: f64,
    /// 1: the position D term acts on `v_ref − v` with `v_ref = reference.v_enu`; 0: on −v.
    pub velocity_reference: u32,
    /// 1: add `reference.a_enu` as acceleration feed-forward; 0: ignore it.
    pub feed_forward: u32,
    pub position: uam_position_params,
    pub attitude: uam_attitude_params,
    pub indi: uam_indi_params,
    pub adaptation: uam_adaptation_params,
}

/// Why a `uam_params` was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Invalid {
    /// `UAM_RESULT_PARAM_NOT_FINITE` or `UAM_RESULT_PARAM_OUT_OF_RANGE`.
    pub code: uam_result,
    /// Member path of the first bad field.
    pub field: &'static CStr,
}

const FLAG_FIELDS: [&CStr; 4] = [
    c"velocity_reference",
    c"feed_forward",
    c"adaptation.law",
    c"adaptation.skip_on_saturation",
];

fn flag(x: u32) -> Option<bool> {
    match x {
        0 => Some(false),
        1 => Some(true),
        _ => None,
    }
}

impl uam_params {
    /// Every floating-point member with its path (the finiteness check and field names).
    pub fn float_fields(&self) -> [(&'static CStr, &[f64]); 27] {
        let (p, a, ad) = (&self.position, &self.attitude, &self.adaptation);
        let k = &ad.kalman;
        let one = core::slice::from_ref;
        [
            (c"sample_period", one(&self.sample_period)),
            (c"position.kp", &p.kp),
            (c"position.ki", &p.ki),
            (c"position.kd", &p.kd),
            (c"position.i_limit", &p.i_limit),
            (c"position.accel_limit", &p.accel_limit),
            (c"position.integration_band", one(&p.integration_band)),
            (c"position.max_roll", one(&p.max_roll)),
            (c"attitude.kp", &a.kp),
            (c"attitude.ki", &a.ki),
            (c"attitude.kd", &a.kd),
            (c"attitude.i_limit", &a.i_limit),
            (c"attitude.accel_limit", &a.accel_limit),
            (c"attitude.integration_band", one(&a.integration_band)),
            (c"indi.filter_tau", one(&self.indi.filter_tau)),
            (c"adaptation.start_time", one(&ad.start_time)),
            (c"adaptation.kalman.filter_tau", one(&k.filter_tau)),
            (c"adaptation.kalman.u_scale", one(&k.u_scale)),
            (c"adaptation.kalman.update_period", one(&k.update_period)),
            (c"adaptation.kalman.q", one(&k.q)),
            (c"adaptation.kalman.r", one(&k.r)),
            (c"adaptation.kalman.p0", one(&k.p0)),
            (c"adaptation.kalman.k0", one(&k.k0)),
            (c"adaptation.kalman.bound", one(&k.bound)),
            (c"adaptation.kalman.min_weight", one(&k.min_weight)),
            (c"adaptation.kalman.min_excitation", one(&k.min_excitation)),
            (c"adaptation.kalman.p_max", one(&k.p_max)),
        ]
    }

    /// The C view of core parameters (exposed fields only).
    pub fn from_core(c: &ControllerParams) -> Self {
        let (p, a, ad) = (&c.position, &c.attitude, &c.adaptation);
        uam_params {
            sample_period: c.sample_period,
            velocity_reference: c.velocity_reference as u32,
            feed_forward: c.feed_forward as u32,
            position: uam_position_params {
                kp: p.kp,
                ki: p.ki,
                kd: p.kd,
                i_limit: p.i_limit,
                accel_limit: p.accel_limit,
                integration_band: p.integration_band,
                max_roll: p.max_roll,
            },
            attitude: uam_attitude_params {
                kp: a.kp,
                ki: a.ki,
                kd: a.kd,
                i_limit: a.i_limit,
                accel_limit: a.accel_limit,
                integration_band: a.integration_band,
            },
            indi: uam_indi_params {
                filter_tau: c.indi.filter_tau,
            },
            adaptation: uam_adaptation_params {
                law: match ad.law {
                    LawKind::Fixed => UAM_LAW_FIXED,
                    LawKind::Kalman => UAM_LAW_KALMAN,
                },
                skip_on_saturation: ad.kalman.skip_on_saturation as u32,
                start_time: ad.start_time,
                kalman: uam_kalman_params::from_core(&ad.kalman),
            },
        }
    }

    /// `ControllerParams::default()` with the exposed fields replaced, validated:
    /// non-finite values first, then flags, then the core's own range checks.
    pub fn to_core(&self) -> Result<ControllerParams, Invalid> {
        for (field, xs) in self.float_fields() {
            if !xs.iter().all(|x| x.is_finite()) {
                return Err(Invalid {
                    code: uam_result::UAM_RESULT_PARAM_NOT_FINITE,
                    field,
                });
            }
        }
        let ad = &self.adaptation;
        let raw_flags = [
            self.velocity_reference,
            self.feed_forward,
            ad.law,
            ad.skip_on_saturation,
        ];
        let mut flags = [false; 4];
        for ((out, &raw), field) in flags.iter_mut().zip(&raw_flags).zip(FLAG_FIELDS) {
            *out = flag(raw).ok_or(Invalid {
                code: uam_result::UAM_RESULT_PARAM_OUT_OF_RANGE,
                field,
            })?;
        }
        let [velocity_reference, feed_forward, kalman_law, skip_on_saturation] = flags;

        let d = ControllerParams::default();
        let (p, a) = (&self.position, &self.attitude);
        let c = ControllerParams {
            sample_period: self.sample_period,
            velocity_reference,
            feed_forward,
            position: PositionLoopParams {
                kp: p.kp,
                ki: p.ki,
                kd: p.kd,
                i_limit: p.i_limit,
                accel_limit: p.accel_limit,
                integration_band: p.integration_band,
                max_roll: p.max_roll,
                ..d.position
            },
            attitude: AttitudeLoopParams {
                kp: a.kp,
                ki: a.ki,
                kd: a.kd,
                i_limit: a.i_limit,
                accel_limit: a.accel_limit,
                integration_band: a.integration_band,
                ..d.attitude
            },
            indi: IndiParams {
                filter_tau: self.indi.filter_tau,
            },
            adaptation: AdaptationParams {
                law: if kalman_law { LawKind::Kalman } else { LawKind::Fixed },
                start_time: ad.start_time,
                kalman: ad.kalman.applied_to(&d.adaptation.kalman, skip_on_saturation),
            },
            ..d
        };
        c.validate().map_err(|e| Invalid {
            code: uam_result::UAM_RESULT_PARAM_OUT_OF_RANGE,
            field: self.field_name(e.field),
        })?;
        Ok(c)
    }

    /// The C string for a core field path (all exposed paths are known).
    fn field_name(&self, core_field: &str) -> &'static CStr {
        self.float_fields()
            .iter()
            .map(|(f, _)| *f)
            .chain(FLAG_FIELDS)
            .find(|f| f.to_bytes() == core_field.as_bytes())
            .unwrap_or(c"(a field not in uam_params)")
    }
}

impl uam_kalman_params {
    fn from_core(k: &KalmanParams) -> Self {
        uam_kalman_params {
            filter_tau: k.filter_tau,
            u_scale: k.u_scale,
            update_period: k.update_period,
            q: k.q,
            r: k.r,
            p0: k.p0,
            k0: k.k0,
            bound: k.bound,
            min_weight: k.min_weight,
            min_excitation: k.min_excitation,
            p_max: k.p_max,
        }
    }

    /// `base` with the exposed members replaced.
    fn applied_to(&self, base: &KalmanParams, skip_on_saturation: bool) -> KalmanParams {
        KalmanParams {
            filter_tau: self.filter_tau,
            u_scale: self.u_scale,
            update_period: self.update_period,
            q: self.q,
            r: self.r,
            p0: self.p0,
            k0: self.k0,
            bound: self.bound,
            min_weight: self.min_weight,
            min_excitation: self.min_excitation,
            p_max: self.p_max,
            skip_on_saturation,
            ..*base
        }
    }
}

/// Fill `*out_params` with the controller's defaults (exactly
/// `ControllerParams::default()` of the core: 500 Hz, the tuned gains,
/// Kalman law from 2 s with the normalised preset).
///
/// # Safety
/// `out_params` is NULL or points to writable memory for one `uam_params`.
#[no_mangle]
pub unsafe extern "C" fn uam_params_default(out_params: *mut uam_params) -> uam_result {
    ffi_panic_boundary! {
        let out = try_out!(out_params);
        // SAFETY: checked non-NULL; the caller guarantees it is writable.
        unsafe { out.write(uam_params::from_core(&ControllerParams::default())) };
        uam_result::UAM_RESULT_OK
    }
}

/// Overwrite the Kalman-law members of `*params` (`adaptation.kalman` and
/// `adaptation.skip_on_saturation`) with a preset: `UAM_KF_PRESET_NORMALISED`
/// or `UAM_KF_PRESET_PAPER`. Nothing else changes. An unknown preset is
/// `UAM_RESULT_PARAM_OUT_OF_RANGE` and leaves `*params` untouched.
///
/// # Safety
/// `params` is NULL or points to a valid, writable `uam_params`.
#[no_mangle]
pub unsafe extern "C" fn uam_params_kf_preset(params: *mut uam_params, preset: u32) -> uam_result {
    ffi_panic_boundary! {
        let params = try_mut!(params);
        let k = match preset {
            UAM_KF_PRESET_NORMALISED => KalmanParams::preset(KfPreset::Normalised),
            UAM_KF_PRESET_PAPER => KalmanParams::preset(KfPreset::Paper),
            _ => return uam_result::UAM_RESULT_PARAM_OUT_OF_RANGE,
        };
        params.adaptation.kalman = uam_kalman_params::from_core(&k);
        params.adaptation.skip_on_saturation = k.skip_on_saturation as u32;
        uam_result::UAM_RESULT_OK
    }
}

/// Check `*params` as `uam_controller_new` would: `UAM_RESULT_OK`,
/// `UAM_RESULT_PARAM_NOT_FINITE` (checked first, over all fields) or
/// `UAM_RESULT_PARAM_OUT_OF_RANGE`.
///
/// # Safety
/// `params` is NULL or points to a valid `uam_params`.
#[no_mangle]
pub unsafe extern "C" fn uam_params_validate(params: *const uam_params) -> uam_result {
    ffi_panic_boundary! {
        let params = try_ref!(params);
        match params.to_core() {
            Ok(_) => uam_result::UAM_RESULT_OK,
            Err(e) => e.code,
        }
    }
}

/// The member path of the first field `uam_params_validate` rejects (e.g.
/// `"position.kp"`, `"adaptation.kalman.q"`) as a static string, or NULL if
/// `*params` is valid. `"params"` if `params` itself is NULL.
///
/// # Safety
/// `params` is NULL or points to a valid `uam_params`.
#[no_mangle]
pub unsafe extern "C" fn uam_params_invalid_field(params: *const uam_params) -> *const c_char {
    ffi_panic_boundary! {
        // SAFETY: NULL or valid, by contract.
        match unsafe { params.as_ref() } {
            None => c"params".as_ptr(),
            Some(p) => match p.to_core() {
                Ok(_) => core::ptr::null(),
                Err(e) => e.field.as_ptr(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_round_trips_to_the_core_default() {
        let d = ControllerParams::default();
        let c = uam_params::from_core(&d);
        assert_eq!(c.to_core(), Ok(d));
        let mut out = core::mem::MaybeUninit::<uam_params>::uninit();
        assert_eq!(
            unsafe { uam_params_default(out.as_mut_ptr()) },
            uam_result::UAM_RESULT_OK
        );
        assert_eq!(unsafe { out.assume_init() }, c);
    }

    #[test]
    fn no_padding() {
        let floats: usize = uam_params::from_core(&ControllerParams::default())
            .float_fields()
            .iter()
            .map(|(_, xs)| xs.len())
            .sum();
        assert_eq!(core::mem::size_of::<uam_params>(), floats * 8 + FLAG_FIELDS.len() * 4);
    }

    /// Every exposed member reaches the core: change all of them, go to the
    /// core and back, get the changed values.
    #[test]
    fn every_member_reaches_the_core() {
        let mut p = uam_params::from_core(&ControllerParams::default());
        let scale = |xs: &mut [f64]| xs.iter_mut().for_each(|x| *x = *x * 1.01 + 0.001);
        scale(core::slice::from_mut(&mut p.sample_period));
        for s in [&mut p.position.kp, &mut p.position.ki, &mut p.position.kd] {
            scale(s);
        }
        scale(&mut p.position.i_limit);
        scale(&mut p.position.accel_limit);
        scale(core::slice::from_mut(&mut p.position.integration_band));
        scale(core::slice::from_mut(&mut p.position.max_roll));
        for s in [&mut p.attitude.kp, &mut p.attitude.ki, &mut p.attitude.kd] {
            scale(s);
        }
        scale(&mut p.attitude.i_limit);
        scale(&mut p.attitude.accel_limit);
        scale(core::slice::from_mut(&mut p.attitude.integration_band));
        scale(core::slice::from_mut(&mut p.indi.filter_tau));
        scale(core::slice::from_mut(&mut p.adaptation.start_time));
        let k = &mut p.adaptation.kalman;
        for x in [
            &mut k.filter_tau,
            &mut k.u_scale,
            &mut k.update_period,
            &mut k.q,
            &mut k.r,
            &mut k.p0,
            &mut k.k0,
            &mut k.bound,
            &mut k.min_weight,
            &mut k.min_excitation,
            &mut k.p_max,
        ] {
            scale(core::slice::from_mut(x));
        }
        p.velocity_reference ^= 1;
        p.feed_forward ^= 1;
        p.adaptation.law ^= 1;
        p.adaptation.skip_on_saturation ^= 1;
        let d = uam_params::from_core(&ControllerParams::default());
        let changed = d
            .float_fields()
            .iter()
            .zip(p.float_fields())
            .all(|((_, a), (_, b))| a.iter().zip(b).all(|(x, y)| x != y));
        assert!(changed, "test must change every float member");
        let core = p.to_core().expect("scaled params stay valid");
        assert_eq!(uam_params::from_core(&core), p);
    }

    #[test]
    fn bad_values_name_their_field() {
        let d = uam_params::from_core(&ControllerParams::default());
        type Case = (fn(&mut uam_params), uam_result, &'static CStr);
        use uam_result::{UAM_RESULT_PARAM_NOT_FINITE as NF, UAM_RESULT_PARAM_OUT_OF_RANGE as OR};
        let cases: [Case; 10] = [
            (|p| p.sample_period = f64::NAN, NF, c"sample_period"),
            (|p| p.sample_period = 0.1, OR, c"sample_period"),
            (|p| p.position.kd[2] = f64::INFINITY, NF, c"position.kd"),
            (|p| p.position.max_roll = 1.6, OR, c"position.max_roll"),
            (|p| p.attitude.kp[0] = -1.0, OR, c"attitude.kp"),
            (
                |p| p.adaptation.kalman.p_max = f64::NEG_INFINITY,
                NF,
                c"adaptation.kalman.p_max",
            ),
            (
                |p| p.adaptation.kalman.min_weight = 20.0,
                OR,
                c"adaptation.kalman.min_weight",
            ),
            (|p| p.adaptation.law = 2, OR, c"adaptation.law"),
            (|p| p.feed_forward = 7, OR, c"feed_forward"),
            // Non-finite is reported before an earlier out-of-range field.
            (
                |p| {
                    p.sample_period = -1.0;
                    p.adaptation.kalman.q = f64::NAN
                },
                NF,
                c"adaptation.kalman.q",
            ),
        ];
        for (f, code, field) in cases {
            let mut p = d;
            f(&mut p);
            assert_eq!(p.to_core(), Err(Invalid { code, field }), "{field:?}");
        }
    }
}
