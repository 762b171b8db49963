//! Three-degree-of-freedom point-mass translational dynamics, coasting or powered.

use super::{DynamicsError, Forces, RunContext};
use crate::body::CentralBody;
use crate::env::atmosphere::Wind;
use crate::frame::geodetic::body_fixed_to_geodetic;
use crate::frame::ned_from_earth_fixed;
use crate::integrate::OdeSystem;
use crate::phase::PropulsionConfig;
use crate::steering::{LaunchFrame, Steering, SteeringInput};
use crate::vars::sample::Air;
use crate::vars::{Derived, Sample, Var};
use crate::vehicle::{Engine, Quantity};
use nalgebra::{UnitQuaternion, Vector3};

/// Propulsion and attitude of a phase.
pub struct Propulsion<'a> {
    /// The vehicle's engines.
    pub engines: &'a [Engine],
    /// Which burn, at which throttle (a guidance command may change it).
    pub config: PropulsionConfig,
    /// The attitude law (a guidance command may replace it).
    pub steering: Steering,
    /// The vehicle's launch frame.
    pub launch: LaunchFrame,
    /// Attitude when the law took effect.
    pub start_attitude: UnitQuaternion<f64>,
    /// Time the law took effect, s.
    pub start_t_s: f64,
}

/// Point-mass equations of motion r̈ = g(r) + a_third + a_srp + a_drag + F_thrust/m, with
/// ṁ = −Σ flow when powered. State `[r (m), v (m/s)]` in the integration frame, plus `m (kg)`
/// when any engine burns (so coasting phases stay in second-order form for Gauss–Jackson).
pub struct PointMass3Dof<'a> {
    /// The central body (rotation, ellipsoid).
    pub body: &'a CentralBody,
    /// Force models of the phase.
    pub forces: &'a Forces,
    /// Run-wide context (ephemeris, frames).
    pub ctx: &'a RunContext,
    /// Vehicle mass while coasting (and at phase start), kg.
    pub mass_kg: f64,
    /// Drag coefficient (constant or table).
    pub cd: &'a Quantity,
    /// Aerodynamic reference area, m².
    pub area_m2: f64,
    /// Propulsion and steering (`None`: the attitude only follows the velocity, for outputs).
    pub prop: Option<Propulsion<'a>>,
    /// Propellant on board at phase start, kg.
    pub propellant_start_kg: f64,
    /// Phase start time, s.
    pub t_phase_start_s: f64,
    /// First model error met inside the right-hand side (reported after the step).
    pub fault: Option<DynamicsError>,
    /// Attitude body → integration frame imposed by a 6DOF state; `None`: the steering law.
    pub attitude_state: Option<UnitQuaternion<f64>>,
}

/// What the right-hand side computes at one instant, shared by `rhs` and `sample`.
pub(crate) struct Eval {
    pub(crate) accel_m_s2: Vector3<f64>,
    pub(crate) grav_m_s2: Vector3<f64>,
    pub(crate) drag_m_s2: Vector3<f64>,
    pub(crate) thrust_inertial_n: Vector3<f64>,
    /// Moment of the engines' thrust about the body origin, body axes, N·m.
    pub(crate) thrust_moment_origin_body_nm: Vector3<f64>,
    pub(crate) thrust_n: f64,
    pub(crate) mass_flow_kg_s: f64,
    pub(crate) attitude: UnitQuaternion<f64>,
    pub(crate) air: Air,
    pub(crate) v_air_m_s: Vector3<f64>,
}

impl<'a> PointMass3Dof<'a> {
    /// Coasting dynamics of a vehicle of `mass_kg` with drag area `cd_area_m2` under `forces`.
    pub fn new(
        body: &'a CentralBody,
        forces: &'a Forces,
        ctx: &'a RunContext,
        mass_kg: f64,
        cd: &'a Quantity,
        area_m2: f64,
    ) -> Self {
        PointMass3Dof {
            body,
            forces,
            ctx,
            mass_kg,
            cd,
            area_m2,
            prop: None,
            propellant_start_kg: 0.0,
            t_phase_start_s: 0.0,
            fault: None,
            attitude_state: None,
        }
    }

    /// Whether the state carries the mass (any engine burning).
    pub fn powered(&self) -> bool {
        self.prop.as_ref().is_some_and(|p| p.config.any_on())
    }

    /// Dimension of the state vector.
    pub fn dim(&self) -> usize {
        if self.powered() {
            7
        } else {
            6
        }
    }

    fn note(&mut self, e: impl Into<DynamicsError>) {
        if self.fault.is_none() {
            self.fault = Some(e.into());
        }
    }

    fn mass_of(&self, y: &[f64]) -> f64 {
        if y.len() > 6 {
            y[6]
        } else {
            self.mass_kg
        }
    }

    #[inline]
    pub(crate) fn evaluate(&mut self, t: f64, y: &[f64], need_air: bool) -> Eval {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        let mass = self.mass_of(y);
        let grav = self.forces.gravity.acceleration(t, &r, self.body);
        let mut accel = grav;
        if !self.forces.third_bodies.is_empty() {
            match self.forces.third_body_accel(self.ctx, t, &r) {
                Ok(a) => accel += a,
                Err(e) => self.note(e),
            }
        }
        if self.forces.srp.is_some() {
            match self.forces.srp_accel(self.ctx, self.body, t, &r, &v, mass) {
                Ok(a) => accel += a,
                Err(e) => self.note(e),
            }
        }
        let powered = self.powered();
        let aero = self.forces.drag && self.area_m2 > 0.0;
        let need_air = need_air || powered || aero;
        let mut air = Air::default();
        let mut v_air = if self.forces.corotating { self.body.relative_velocity(&r, &v) } else { v };
        let mut alt_m = f64::NAN;
        if need_air && self.forces.atmosphere.is_some() {
            let r_bf = self.body.rotation.to_body_fixed(t, &r);
            let geo = body_fixed_to_geodetic(&r_bf, &self.body.ellipsoid);
            alt_m = geo.alt_m;
            if !matches!(self.forces.wind, Wind::None) {
                let w = self.forces.wind.wind_ned_m_s(geo.alt_m);
                if !w.iter().all(|x| x.is_finite()) {
                    self.note(DynamicsError::Wind { alt_m: geo.alt_m });
                }
                let w_bf = ned_from_earth_fixed(geo.lat_rad, geo.lon_rad).matrix().transpose() * Vector3::from(w);
                v_air -= self.body.rotation.to_inertial(t, &w_bf);
            }
            match self.forces.air(geo.alt_m) {
                Ok(a) => air = a,
                Err(e) => self.note(e),
            }
        }
        let airspeed = v_air.norm();
        let mach = if air.speed_of_sound_m_s > 0.0 { airspeed / air.speed_of_sound_m_s } else { 0.0 };
        let t0 = self.t_phase_start_s;
        let propellant = self.propellant_start_kg - (self.mass_kg - mass);
        let body = self.body;
        // Table arguments: the common ones directly, any other through the symbol table.
        let mut lookup = |var: Var| -> f64 {
            match var {
                Var::TimeS => t,
                Var::TimeMin => t / 60.0,
                Var::PhaseTimeS => t - t0,
                Var::Mass => mass,
                Var::Propellant => propellant,
                Var::Alt if alt_m.is_finite() => alt_m,
                Var::AltKm if alt_m.is_finite() => alt_m / 1e3,
                Var::Mach => mach,
                Var::Airspeed => airspeed,
                Var::DynPressure => 0.5 * air.density_kg_m3 * airspeed * airspeed,
                other => {
                    let s = Sample::kinematic(t, t0, r, v, mass);
                    other.eval(&Derived::new(&s, body))
                }
            }
        };
        let mut drag = Vector3::zeros();
        if aero && air.density_kg_m3 > 0.0 {
            let cd_area = self.cd.value(&mut lookup) * self.area_m2;
            drag = v_air * (-0.5 * air.density_kg_m3 * airspeed * cd_area / mass);
        }
        let mut attitude = UnitQuaternion::identity();
        let mut thrust_inertial = Vector3::zeros();
        let mut thrust_n = 0.0;
        let mut mass_flow = 0.0;
        let mut thrust_moment = Vector3::zeros();
        if let Some(p) = &self.prop {
            let input = SteeringInput {
                dt_s: t - p.start_t_s,
                r_m: &r,
                v_m_s: &v,
                v_air_m_s: &v_air,
                launch: &p.launch,
                start: &p.start_attitude,
                pole: &Vector3::z(),
            };
            attitude = match self.attitude_state {
                Some(q) => q,
                None => p.steering.attitude(&input, &mut lookup),
            };
            if p.config.any_on() {
                let mut f_body = Vector3::zeros();
                for (i, e) in p.engines.iter().enumerate() {
                    if !p.config.engines_on[i] {
                        continue;
                    }
                    let out = e.output(p.config.throttle[i], air.pressure_pa, &mut lookup);
                    f_body += out.force_body_n;
                    thrust_moment += e.location_body_m.cross(&out.force_body_n);
                    thrust_n += out.thrust_n;
                    mass_flow += out.mass_flow_kg_s;
                }
                thrust_inertial = attitude * f_body;
            }
        } else if let Some(q) = self.attitude_state {
            attitude = q;
        } else if v_air.norm() > 0.0 {
            attitude = crate::steering::attitude_from_x(&v_air.normalize(), &r.normalize(), &Vector3::z());
        }
        Eval {
            accel_m_s2: accel + drag + thrust_inertial / mass,
            grav_m_s2: grav,
            drag_m_s2: drag,
            thrust_inertial_n: thrust_inertial,
            thrust_moment_origin_body_nm: thrust_moment,
            thrust_n,
            mass_flow_kg_s: mass_flow,
            attitude,
            air,
            v_air_m_s: v_air,
        }
    }

    /// The sample (state plus force-model outputs) at `t_s` for state `y`. Air data outside the
    /// atmosphere model's range reads as zero here; only a force evaluation needing it fails.
    pub fn sample(&mut self, t_s: f64, t_phase_start_s: f64, y: &[f64]) -> Sample {
        let fault = self.fault.take();
        let s = self.sample_inner(t_s, t_phase_start_s, y);
        self.fault = fault;
        s
    }

    fn sample_inner(&mut self, t_s: f64, t_phase_start_s: f64, y: &[f64]) -> Sample {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        let mass = self.mass_of(y);
        let e = self.evaluate(t_s, y, true);
        let airspeed = e.v_air_m_s.norm();
        let x_body = e.attitude * Vector3::x();
        // atan2 of |x × v| and x · v keeps full precision near zero (acos does not).
        let alpha_rad =
            if airspeed > 0.0 { x_body.cross(&e.v_air_m_s).norm().atan2(x_body.dot(&e.v_air_m_s)) } else { 0.0 };
        let sensed_inertial = (e.drag_m_s2 * mass + e.thrust_inertial_n) / mass;
        Sample {
            air: e.air,
            airspeed_m_s: airspeed,
            drag_accel_m_s2: e.drag_m_s2.norm(),
            grav_accel_m_s2: e.grav_m_s2.norm(),
            thrust_n: e.thrust_n,
            mass_flow_kg_s: e.mass_flow_kg_s,
            propellant_kg: self.propellant_start_kg - (self.mass_kg - mass),
            attitude: e.attitude,
            alpha_rad,
            sensed_accel_body_m_s2: e.attitude.inverse() * sensed_inertial,
            v_air_body_m_s: e.attitude.inverse() * e.v_air_m_s,
            aero_force_body_n: e.attitude.inverse() * (e.drag_m_s2 * mass),
            ..Sample::kinematic(t_s, t_phase_start_s, r, v, mass)
        }
    }
}

impl OdeSystem for PointMass3Dof<'_> {
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let e = self.evaluate(t, y, false);
        dydt[..3].copy_from_slice(&y[3..6]);
        dydt[3] = e.accel_m_s2.x;
        dydt[4] = e.accel_m_s2.y;
        dydt[5] = e.accel_m_s2.z;
        if dydt.len() > 6 {
            dydt[6] = -e.mass_flow_kg_s;
        }
    }
}
