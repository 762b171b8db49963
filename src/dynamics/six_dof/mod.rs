//! Six-degree-of-freedom rigid-body flight: the point-mass translational model of
//! [`PointMass3Dof`] with the attitude and body rates as state instead of a steering law.
//!
//! [`Flight`] is what the sequencer integrates: a 3DOF phase uses its translational part
//! alone; a 6DOF phase adds [`RigidBody`]. The 6DOF state is
//! `[r (3, m), v (3, m/s), m (kg), m_ablated (kg), q (4: w, x, y, z, body → integration
//! frame), ω (3, rad/s)]` (the 3DOF full layout of [`super::FULL_DIM`] plus ω) with ω the body rate relative to inertial space in body axes. The integration frame is
//! inertial, so Euler's equations `ω̇ = I⁻¹ (M − ω × I ω − İ ω)` hold as written: the rotating
//! Earth enters only through the air-relative velocity (aerodynamics) and the outputs relative
//! to the Earth (Euler angles from local NED, Earth-relative rates), never as a fictitious
//! moment. Forces act at the c.g.; aerodynamic moments are taken about the moment reference
//! point (the body origin) and transferred to the c.g.; each engine's thrust makes a moment
//! about the c.g. from its location.
//!
//! The quaternion is integrated without a correction term (see [`super::rigid_body`]): every
//! model reads the attitude as `q/|q|`, and the sequencer renormalises the stored state at each
//! phase start and guidance interrupt, so the norm's drift at the integrator's tolerance never
//! accumulates into the attitude.
//!
//! Guidance attitude commands in a 6DOF phase go to the vehicle's [`autopilot`], an ideal
//! control moment added to the aerodynamic and thrust moments; without one configured the
//! attitude follows the moments alone. What this is not: a model of actuators (fins, gimbals,
//! thrusters) nor of flexible or slosh modes.

pub mod autopilot;
pub mod config;

use super::point_mass::Eval;
use super::rigid_body::{angular_acceleration, gravity_gradient_moment, quat_derivative, InertiaError, MassProperties};
use super::variational::{gravity_gradient, stm_derivative, STM_LEN};
use super::PointMass3Dof;
use crate::integrate::OdeSystem;
use crate::vars::{Sample, Var};
use autopilot::{attitude_error_body_rad, AttitudeTarget};
use config::RigidBodyConfig;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use std::borrow::Cow;

/// Length of the 6DOF state vector.
pub const DIM_6DOF: usize = super::FULL_DIM + 3;
/// Index of the mass in the state.
const MASS: usize = super::MASS_INDEX;
/// Index of the ablated mass in the state.
const ABLATED: usize = super::ABLATED_INDEX;
/// Index of the quaternion's scalar part in the state.
const QUAT: usize = super::QUAT_INDEX;
/// Index of the body rate p in the state.
const OMEGA: usize = super::FULL_DIM;
/// Time step of the central difference that gives İ from inertia tables, s.
const INERTIA_RATE_STEP_S: f64 = 1e-3;

/// The rotational part of a 6DOF phase.
pub struct RigidBody<'a> {
    /// Mass properties and aerodynamic moment data of the vehicle.
    pub cfg: &'a RigidBodyConfig,
    /// Constant mass properties (when every inertia component is constant).
    fixed: Option<MassProperties>,
    /// What the autopilot tracks (set by a guidance command; `None`: no control moment).
    pub target: Option<AttitudeTarget>,
    /// Whether the central body's gravity-gradient torque acts.
    pub gravity_gradient: bool,
}

impl<'a> RigidBody<'a> {
    /// The rotational model of `cfg`; constant inertia is inverted here once.
    pub fn new(cfg: &'a RigidBodyConfig, mass_kg: f64) -> Result<Self, InertiaError> {
        let fixed = if cfg.inertia.is_constant() {
            Some(MassProperties::new(mass_kg, cfg.inertia.tensor(&mut |_| 0.0), Vector3::zeros())?)
        } else {
            None
        };
        Ok(RigidBody { cfg, fixed, target: None, gravity_gradient: false })
    }
}

/// Forces and moments of one 6DOF evaluation, body axes.
struct Moments {
    /// Aerodynamic force, N.
    aero_force_body_n: Vector3<f64>,
    /// Aerodynamic moment about the c.g., N·m.
    aero_moment_cg_nm: Vector3<f64>,
    /// Total moment about the c.g. (aerodynamics and thrust), N·m.
    total_cg_nm: Vector3<f64>,
}

/// The equations a phase integrates: translational always, rotational in 6DOF phases.
pub struct Flight<'a> {
    /// Translational model (forces, propulsion, steering in 3DOF).
    pub tr: PointMass3Dof<'a>,
    /// Rotational model; `Some` in a 6DOF phase.
    pub rigid: Option<RigidBody<'a>>,
    /// Length of the base state when the variational equations follow it (`None`: off).
    pub variational_base: Option<usize>,
}

/// The attitude of a 6DOF state vector (normalised), body → integration frame.
#[inline]
pub fn state_attitude(y: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(y[QUAT], y[QUAT + 1], y[QUAT + 2], y[QUAT + 3]))
}

/// Write the rotational part (attitude body → integration frame, body rates rad/s relative to
/// inertial space) into a 6DOF state vector.
pub fn set_rotation(y: &mut [f64], q: &UnitQuaternion<f64>, omega_body_rad_s: &Vector3<f64>) {
    y[QUAT] = q.w;
    y[QUAT + 1] = q.i;
    y[QUAT + 2] = q.j;
    y[QUAT + 3] = q.k;
    y[OMEGA..OMEGA + 3].copy_from_slice(omega_body_rad_s.as_slice());
}

/// Body rates of a 6DOF state vector, rad/s.
#[inline]
pub fn state_rates(y: &[f64]) -> Vector3<f64> {
    Vector3::new(y[OMEGA], y[OMEGA + 1], y[OMEGA + 2])
}

impl<'a> Flight<'a> {
    /// Dimension of the state vector: [`DIM_6DOF`] in 6DOF, else that of the translational model
    /// (plus the STM with the variational equations).
    pub fn dim(&self) -> usize {
        if let Some(nb) = self.variational_base {
            nb + STM_LEN
        } else if self.rigid.is_some() {
            DIM_6DOF
        } else {
            self.tr.dim()
        }
    }

    /// The sample (state plus model outputs) at `t_s` for state `y`.
    pub fn sample(&mut self, t_s: f64, t_phase_start_s: f64, y: &[f64]) -> Sample {
        if let Some(nb) = self.variational_base {
            let mut s = self.tr.sample(t_s, t_phase_start_s, &y[..nb]);
            let mut phi = [0.0; STM_LEN];
            phi.copy_from_slice(&y[nb..nb + STM_LEN]);
            s.stm = Some(phi);
            return s;
        }
        if self.rigid.is_none() {
            return self.tr.sample(t_s, t_phase_start_s, y);
        }
        self.tr.attitude_state = Some(state_attitude(y));
        let (mut s, e) = self.tr.sample_and_eval(t_s, t_phase_start_s, &y[..ABLATED + 1]);
        let omega = state_rates(y);
        if let Some(m) = self.moments(t_s, y, &e) {
            s.aero_force_body_n = m.aero_force_body_n;
            s.aero_moment_body_nm = m.aero_moment_cg_nm;
        }
        let rb = self.rigid.as_ref().expect("6DOF phase");
        let needs_mass_properties = rb.gravity_gradient || rb.target.is_some();
        if let Some(Ok(mp)) =
            needs_mass_properties.then(|| self.current_mass_properties(rb, t_s, y[MASS], e.mass_flow_kg_s))
        {
            let q = state_attitude(y);
            s.gravity_gradient_moment_body_nm = self.gravity_gradient(rb, y, &q, &mp);
            if let Some(target) = &rb.target {
                s.control_moment_body_nm = self.control_moment(rb, t_s, &q, &omega, &mp);
                s.attitude_error_rad = attitude_error_body_rad(&q, &target.reference(t_s).0).norm();
            }
        }
        s.omega_body_rad_s = omega;
        s
    }

    /// The autopilot's control moment about the c.g., body axes (N·m; zero without a target).
    #[inline]
    fn control_moment(
        &self,
        rb: &RigidBody,
        t_s: f64,
        q: &UnitQuaternion<f64>,
        omega: &Vector3<f64>,
        mp: &MassProperties,
    ) -> Vector3<f64> {
        match (&rb.cfg.autopilot, &rb.target) {
            (Some(ap), Some(target)) => ap.control_moment_body_nm(target, t_s, q, omega, mp),
            _ => Vector3::zeros(),
        }
    }

    /// The central body's gravity-gradient moment about the c.g., body axes (N·m; zero unless
    /// the phase turns it on) for state `y` with attitude `q`.
    #[inline]
    fn gravity_gradient(
        &self,
        rb: &RigidBody,
        y: &[f64],
        q: &UnitQuaternion<f64>,
        mp: &MassProperties,
    ) -> Vector3<f64> {
        if !rb.gravity_gradient {
            return Vector3::zeros();
        }
        let r_body = q.inverse() * Vector3::new(y[0], y[1], y[2]);
        gravity_gradient_moment(self.tr.body.mu_m3_s2, &r_body, mp.inertia_body_kg_m2())
    }

    /// The mass properties at time `t` and mass `mass` (kg) with mass flow `mdot` (kg/s): the
    /// constant ones (borrowed), or those of the inertia tables.
    #[inline]
    fn current_mass_properties<'r>(
        &self,
        rb: &'r RigidBody,
        t: f64,
        mass: f64,
        mdot: f64,
    ) -> Result<Cow<'r, MassProperties>, InertiaError> {
        match &rb.fixed {
            Some(mp) => Ok(Cow::Borrowed(mp)),
            None => self.mass_properties(rb, t, mass, mdot).map(Cow::Owned),
        }
    }

    /// Aerodynamic and thrust moments about the c.g. (`None` outside 6DOF) for state `y`.
    /// The c.g. and the centres of pressure are the vehicle's (`cg_x_m`, `cg_offset_*`,
    /// `cp_*_x_m`); the coefficient moments act about the body origin.
    #[inline]
    fn moments(&self, t: f64, y: &[f64], e: &Eval) -> Option<Moments> {
        let rb = self.rigid.as_ref()?;
        let mass = y[MASS];
        let omega = state_rates(y);
        let inv = e.attitude.inverse();
        let v_air_body = inv * e.v_air_m_s;
        let aero_force_body_n = inv * ((e.drag_m_s2 + e.lift_m_s2) * mass);
        let airspeed = v_air_body.norm();
        let qbar = 0.5 * e.air.density_kg_m3 * airspeed * airspeed;
        let args = self.tr.args_of(t, &y[..ABLATED + 1], e);
        let mut lookup = |var: Var| -> f64 {
            match var {
                Var::Beta if airspeed > 0.0 => (v_air_body.y / airspeed).clamp(-1.0, 1.0).asin().to_degrees(),
                Var::RollRate => omega.x.to_degrees(),
                Var::PitchRate => omega.y.to_degrees(),
                Var::YawRate => omega.z.to_degrees(),
                other => args.get(other),
            }
        };
        let mut m_ref = Vector3::zeros();
        let a = &rb.cfg.aero;
        if qbar > 0.0 && a.any() {
            let (b, c) = (a.span_m, a.chord_m);
            let (hb, hc) = (b / (2.0 * airspeed), c / (2.0 * airspeed));
            let (p, q, r) = (omega.x, omega.y, omega.z);
            let cl = a.cl.value(&mut lookup) + a.clp_per_rad * p * hb + a.clr_per_rad * r * hb;
            let alpha_dot = if a.cm_alpha_dot_per_rad == 0.0 { 0.0 } else { self.alpha_pitch_rate(y, e, &v_air_body) };
            let cm = a.cm.value(&mut lookup) + a.cmq_per_rad * q * hc + a.cm_alpha_dot_per_rad * alpha_dot * hc;
            let cn = a.cn.value(&mut lookup) + a.cnp_per_rad * p * hb + a.cnr_per_rad * r * hb;
            m_ref = Vector3::new(b * cl, c * cm, b * cn) * (qbar * e.area_m2);
        }
        let (cg, force_moment) = match self.tr.aero {
            Some(v) => (v.cg_body_m(&mut lookup), v.moment_about_cg_body_n_m(&aero_force_body_n, &mut lookup)),
            None => (Vector3::zeros(), Vector3::zeros()),
        };
        let aero_moment_cg_nm = m_ref + force_moment;
        let thrust_body = inv * e.thrust_inertial_n;
        let thrust_cg = e.thrust_moment_origin_body_nm - cg.cross(&thrust_body);
        Some(Moments { aero_force_body_n, aero_moment_cg_nm, total_cg_nm: aero_moment_cg_nm + thrust_cg })
    }

    /// Rate of the pitch angle of attack `atan2(w, u)` of the air-relative velocity in body axes
    /// `v_air_body` (rad/s): the inertial acceleration less the air's own (ω_E × v when the air
    /// co-rotates; the wind's change along the path is neglected), seen from body axes turning
    /// at the state's body rates.
    #[inline]
    fn alpha_pitch_rate(&self, y: &[f64], e: &Eval, v_air_body: &Vector3<f64>) -> f64 {
        let v = Vector3::new(y[3], y[4], y[5]);
        let air_accel = if self.tr.forces.corotating {
            e.accel_m_s2 - self.tr.body.rotation.omega_rad_s().cross(&v)
        } else {
            e.accel_m_s2
        };
        let v_dot = e.attitude.inverse() * air_accel - state_rates(y).cross(v_air_body);
        let (u, w) = (v_air_body.x, v_air_body.z);
        let d = u * u + w * w;
        if d > 0.0 {
            (u * v_dot.z - w * v_dot.x) / d
        } else {
            0.0
        }
    }

    /// Mass properties from the inertia tables at time `t`, mass `mass` and mass flow `mdot`
    /// (kg/s), with İ by the chain rule through a central difference.
    fn mass_properties(&self, rb: &RigidBody, t: f64, mass: f64, mdot: f64) -> Result<MassProperties, InertiaError> {
        let t0 = self.tr.t_phase_start_s;
        let p0 = self.tr.propellant_start_kg - (self.tr.mass_kg - mass);
        let at = |dt: f64| {
            rb.cfg.inertia.tensor(&mut |var: Var| match var {
                Var::TimeS => t + dt,
                Var::PhaseTimeS => t + dt - t0,
                Var::Mass => mass - mdot * dt,
                Var::Propellant => p0 - mdot * dt,
                _ => f64::NAN,
            })
        };
        let h = INERTIA_RATE_STEP_S;
        let rate: Matrix3<f64> = (at(h) - at(-h)) / (2.0 * h);
        MassProperties::new(mass, at(0.0), Vector3::zeros())?.with_inertia_rate(rate)
    }
}

impl OdeSystem for Flight<'_> {
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        if let Some(nb) = self.variational_base {
            self.tr.rhs(t, &y[..nb], &mut dydt[..nb]);
            let g = gravity_gradient(&self.tr, t, &Vector3::new(y[0], y[1], y[2]));
            stm_derivative(&g, &y[nb..nb + STM_LEN], &mut dydt[nb..nb + STM_LEN]);
            return;
        }
        let Some(rb) = &self.rigid else {
            self.tr.rhs(t, y, dydt);
            return;
        };
        let q = state_attitude(y);
        self.tr.attitude_state = Some(q);
        let need_air = rb.cfg.aero.any();
        let e = self.tr.evaluate(t, &y[..ABLATED + 1], need_air);
        dydt[..3].copy_from_slice(&y[3..6]);
        dydt[3] = e.accel_m_s2.x;
        dydt[4] = e.accel_m_s2.y;
        dydt[5] = e.accel_m_s2.z;
        dydt[MASS] = -(e.mass_flow_kg_s + e.ablation_kg_s);
        dydt[ABLATED] = e.ablation_kg_s;
        let omega = state_rates(y);
        let moments = self.moments(t, y, &e).expect("6DOF phase");
        let rb = self.rigid.as_ref().expect("6DOF phase");
        let w_dot = match self.current_mass_properties(rb, t, y[MASS], e.mass_flow_kg_s) {
            Ok(mp) => {
                let control = self.control_moment(rb, t, &q, &omega, &mp);
                let gravity = self.gravity_gradient(rb, y, &q, &mp);
                angular_acceleration(&omega, &(moments.total_cg_nm + control + gravity), &mp)
            }
            Err(err) => {
                if self.tr.fault.is_none() {
                    self.tr.fault = Some(err.into());
                }
                Vector3::zeros()
            }
        };
        let q_raw = [y[QUAT], y[QUAT + 1], y[QUAT + 2], y[QUAT + 3]];
        let mut q_dot = [0.0; 4];
        quat_derivative(&q_raw, &[omega.x, omega.y, omega.z], &mut q_dot);
        dydt[QUAT..QUAT + 4].copy_from_slice(&q_dot);
        dydt[OMEGA..OMEGA + 3].copy_from_slice(w_dot.as_slice());
    }
}
