//! Three-degree-of-freedom point-mass translational dynamics, coasting or powered.
//!
//! State layout (integration frame): `[r (m), v (m/s)]` coasting; `+ [m (kg)]` when an engine
//! burns; the full layout `[r, v, m, m_ablated (kg), q_w, q_x, q_y, q_z]` when the phase ablates
//! or steers by integrated rates ([`Steering::RateTables`]), with `q` the attitude body →
//! integration frame (its norm drifts freely; the attitude is read normalised).
//!
//! Aerodynamics: drag q·S·CD along −v_air; normal force q·S·CN along −z body and side force
//! q·S·CY along +y body (from the attitude), all on the reference area after ablation, all off
//! with `drag = false`. The centre of gravity and centres of pressure do not enter 3DOF forces.

use super::{DynamicsError, Forces, RunContext};
use crate::body::CentralBody;
use crate::env::atmosphere::Wind;
use crate::frame::geodetic::body_fixed_to_geodetic;
use crate::frame::ned_from_earth_fixed;
use crate::integrate::OdeSystem;
use crate::phase::PropulsionConfig;
use crate::steering::{quaternion_rate, unit_from_components, LaunchFrame, Steering, SteeringInput};
use crate::vars::sample::Air;
use crate::vars::{Derived, Sample, Var};
use crate::vehicle::{Ablation, Aero, Engine, Quantity};
use nalgebra::{UnitQuaternion, Vector3};

/// Index of the mass in the state (layouts of dimension 7 and [`FULL_DIM`]).
pub const MASS_INDEX: usize = 6;
/// Index of the ablated mass (kg since the phase start) in the full layout.
pub const ABLATED_INDEX: usize = 7;
/// Index of the attitude quaternion `[w, x, y, z]` in the full layout.
pub const QUAT_INDEX: usize = 8;
/// Dimension of the full layout (and the largest state of the 3DOF model).
pub const FULL_DIM: usize = 12;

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

/// Point-mass equations of motion r̈ = g(r) + a_third + a_srp + a_drag + a_aero + F_thrust/m,
/// with ṁ = −(Σ flow + ablation rate). State `[r (m), v (m/s)]` in the integration frame, plus
/// `m (kg)` when any engine burns (so coasting phases stay in second-order form for
/// Gauss–Jackson), or the full layout (see the module docs).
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
    /// Normal- and side-force coefficients (`None`: drag only).
    pub aero: Option<&'a Aero>,
    /// Ablation acting in this phase (`None`: none).
    pub ablation: Option<&'a Ablation>,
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
    pub(crate) lift_m_s2: Vector3<f64>,
    pub(crate) thrust_n: f64,
    pub(crate) mass_flow_kg_s: f64,
    pub(crate) ablation_kg_s: f64,
    pub(crate) attitude: UnitQuaternion<f64>,
    /// Body rates to integrate into the state quaternion (rate steering).
    pub(crate) omega_body_rad_s: Option<Vector3<f64>>,
    /// Total, pitch and yaw angles of attack, rad.
    pub(crate) aoa_rad: [f64; 3],
    pub(crate) area_m2: f64,
    pub(crate) air: Air,
    pub(crate) v_air_m_s: Vector3<f64>,
    /// Geodetic altitude where the air was needed, else NaN, m.
    pub(crate) alt_m: f64,
}

/// Table arguments at one instant: the common ones directly, any other through the symbol
/// table (built from the kinematic state).
pub(crate) struct Args<'b> {
    t: f64,
    t0: f64,
    r: Vector3<f64>,
    v: Vector3<f64>,
    mass: f64,
    propellant: f64,
    alt_m: f64,
    mach: f64,
    airspeed: f64,
    q_pa: f64,
    /// Total, pitch and yaw angles of attack, rad (0 until the attitude is known).
    aoa_rad: [f64; 3],
    area_m2: f64,
    body: &'b CentralBody,
}

impl Args<'_> {
    /// The value of `var` at this instant.
    #[inline]
    pub(crate) fn get(&self, var: Var) -> f64 {
        match var {
            Var::TimeS => self.t,
            Var::TimeMin => self.t / 60.0,
            Var::PhaseTimeS => self.t - self.t0,
            Var::Mass => self.mass,
            Var::Propellant => self.propellant,
            Var::Alt if self.alt_m.is_finite() => self.alt_m,
            Var::AltKm if self.alt_m.is_finite() => self.alt_m / 1e3,
            Var::Mach => self.mach,
            Var::Airspeed => self.airspeed,
            Var::DynPressure => self.q_pa,
            Var::Alpha => self.aoa_rad[0].to_degrees(),
            Var::AlphaPitch => self.aoa_rad[1].to_degrees(),
            Var::AlphaYaw => self.aoa_rad[2].to_degrees(),
            Var::RefArea => self.area_m2,
            other => {
                let s = Sample::kinematic(self.t, self.t0, self.r, self.v, self.mass);
                other.eval(&Derived::new(&s, self.body))
            }
        }
    }
}

/// Total, pitch and yaw angles of attack (rad) of the air-relative velocity `v_air` for
/// `attitude`; atan2 of |x × v| and x · v keeps full precision near zero (acos does not).
fn angles_of_attack(attitude: &UnitQuaternion<f64>, v_air: &Vector3<f64>) -> [f64; 3] {
    if v_air.norm() == 0.0 {
        return [0.0; 3];
    }
    let x_body = attitude * Vector3::x();
    let total = x_body.cross(v_air).norm().atan2(x_body.dot(v_air));
    let vb = attitude.inverse_transform_vector(v_air);
    [total, vb.z.atan2(vb.x), vb.y.atan2(vb.x)]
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
            aero: None,
            ablation: None,
            attitude_state: None,
        }
    }

    /// Whether the state carries the mass (any engine burning).
    pub fn powered(&self) -> bool {
        self.prop.as_ref().is_some_and(|p| p.config.any_on())
    }

    /// Whether the state needs the full layout (ablation or integrated rate steering).
    pub fn full_layout(&self) -> bool {
        self.ablation.is_some() || self.prop.as_ref().is_some_and(|p| p.steering.integrates_attitude())
    }

    /// Dimension of the state vector: 6 coasting, 7 powered, [`FULL_DIM`] in the full layout.
    pub fn dim(&self) -> usize {
        if self.full_layout() {
            FULL_DIM
        } else if self.powered() {
            7
        } else {
            6
        }
    }

    /// Fill the state `y` (any layout, by its length) from position and velocity `rv`, mass
    /// and attitude; the ablated mass starts at 0.
    pub fn pack_state(rv: &[f64; 6], mass_kg: f64, attitude: &UnitQuaternion<f64>, y: &mut [f64]) {
        y[..6].copy_from_slice(rv);
        if y.len() > MASS_INDEX {
            y[MASS_INDEX] = mass_kg;
        }
        if y.len() >= FULL_DIM {
            y[ABLATED_INDEX] = 0.0;
            y[QUAT_INDEX..FULL_DIM].copy_from_slice(&[attitude.w, attitude.i, attitude.j, attitude.k]);
        }
    }

    fn note(&mut self, e: impl Into<DynamicsError>) {
        if self.fault.is_none() {
            self.fault = Some(e.into());
        }
    }

    fn mass_of(&self, y: &[f64]) -> f64 {
        if y.len() > MASS_INDEX {
            y[MASS_INDEX]
        } else {
            self.mass_kg
        }
    }

    /// Propellant on board for state `y`: the start load less the mass lost other than by
    /// ablation.
    fn propellant_of(&self, y: &[f64]) -> f64 {
        let ablated = if y.len() > ABLATED_INDEX { y[ABLATED_INDEX] } else { 0.0 };
        self.propellant_start_kg - (self.mass_kg - self.mass_of(y) - ablated)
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
        let mut args = Args {
            t,
            t0: self.t_phase_start_s,
            r,
            v,
            mass,
            propellant: self.propellant_of(y),
            alt_m,
            mach,
            airspeed,
            q_pa: 0.5 * air.density_kg_m3 * airspeed * airspeed,
            aoa_rad: [0.0; 3],
            area_m2: self.area_m2,
            body: self.body,
        };
        // Attitude first: the angles of attack (table arguments of the aerodynamics) follow it.
        let mut attitude = UnitQuaternion::identity();
        let mut omega = None;
        let q_state = (y.len() >= FULL_DIM).then(|| unit_from_components(&[y[8], y[9], y[10], y[11]]));
        if let Some(q) = self.attitude_state {
            attitude = q;
        } else if let Some(p) = &self.prop {
            let input = SteeringInput {
                dt_s: t - p.start_t_s,
                r_m: &r,
                v_m_s: &v,
                v_air_m_s: &v_air,
                launch: &p.launch,
                start: &p.start_attitude,
                pole: &Vector3::z(),
                integrated: q_state.as_ref(),
            };
            attitude = p.steering.attitude(&input, &mut |var| args.get(var));
            if q_state.is_some() {
                omega = p.steering.body_rates_rad_s(&mut |var| args.get(var));
            }
        } else if v_air.norm() > 0.0 {
            attitude = crate::steering::attitude_from_x(&v_air.normalize(), &r.normalize(), &Vector3::z());
        }
        args.aoa_rad = angles_of_attack(&attitude, &v_air);
        let mut ablation_kg_s = 0.0;
        if let Some(ab) = self.ablation {
            if let Some(loss) = &ab.area_loss_m2 {
                args.area_m2 = (self.area_m2 - loss.value(&mut |var| args.get(var))).max(0.0);
            }
            ablation_kg_s = ab.mass_rate_kg_s.value(&mut |var| args.get(var));
        }
        let mut lookup = |var: Var| args.get(var);
        let aero = aero && args.area_m2 > 0.0;
        let mut drag = Vector3::zeros();
        let mut lift = Vector3::zeros();
        if aero && air.density_kg_m3 > 0.0 {
            let cd_area = self.cd.value(&mut lookup) * args.area_m2;
            drag = v_air * (-0.5 * air.density_kg_m3 * airspeed * cd_area / mass);
            if let Some(a) = self.aero.filter(|a| a.has_forces()) {
                lift = attitude * a.force_body_n(args.q_pa, args.area_m2, &mut lookup) / mass;
            }
        }
        let mut thrust_inertial = Vector3::zeros();
        let mut thrust_n = 0.0;
        let mut mass_flow = 0.0;
        let mut thrust_moment = Vector3::zeros();
        if let Some(p) = self.prop.as_ref().filter(|p| p.config.any_on()) {
            let mut f_body = Vector3::zeros();
            for (i, e) in p.engines.iter().enumerate() {
                if !p.config.engines_on[i] {
                    continue;
                }
                let out = e.output(p.config.throttle[i], air.pressure_pa, &mut lookup);
                f_body += out.force_body_n;
                thrust_moment += out.point_body_m.cross(&out.force_body_n);
                thrust_n += out.thrust_n;
                mass_flow += out.mass_flow_kg_s;
            }
            thrust_inertial = attitude * f_body;
        }
        Eval {
            accel_m_s2: accel + drag + lift + thrust_inertial / mass,
            grav_m_s2: grav,
            drag_m_s2: drag,
            thrust_inertial_n: thrust_inertial,
            thrust_moment_origin_body_nm: thrust_moment,
            lift_m_s2: lift,
            thrust_n,
            mass_flow_kg_s: mass_flow,
            ablation_kg_s,
            attitude,
            omega_body_rad_s: omega,
            aoa_rad: args.aoa_rad,
            area_m2: args.area_m2,
            air,
            v_air_m_s: v_air,
            alt_m,
        }
    }

    /// The table arguments of the evaluation `e` of state `y` at `t` (what the force tables
    /// saw there).
    pub(crate) fn args_of(&self, t: f64, y: &[f64], e: &Eval) -> Args<'a> {
        let airspeed = e.v_air_m_s.norm();
        let sound = e.air.speed_of_sound_m_s;
        Args {
            t,
            t0: self.t_phase_start_s,
            r: Vector3::new(y[0], y[1], y[2]),
            v: Vector3::new(y[3], y[4], y[5]),
            mass: self.mass_of(y),
            propellant: self.propellant_of(y),
            alt_m: e.alt_m,
            mach: if sound > 0.0 { airspeed / sound } else { 0.0 },
            airspeed,
            q_pa: 0.5 * e.air.density_kg_m3 * airspeed * airspeed,
            aoa_rad: e.aoa_rad,
            area_m2: e.area_m2,
            body: self.body,
        }
    }

    /// The sample (state plus force-model outputs) at `t_s` for state `y`. Air data outside the
    /// atmosphere model's range reads as zero here; only a force evaluation needing it fails.
    pub fn sample(&mut self, t_s: f64, t_phase_start_s: f64, y: &[f64]) -> Sample {
        self.sample_and_eval(t_s, t_phase_start_s, y).0
    }

    /// [`Self::sample`] with the evaluation it was made from (for the 6DOF moments).
    pub(crate) fn sample_and_eval(&mut self, t_s: f64, t_phase_start_s: f64, y: &[f64]) -> (Sample, Eval) {
        let fault = self.fault.take();
        let e = self.evaluate(t_s, y, true);
        self.fault = fault;
        (self.sample_from(t_s, t_phase_start_s, y, &e), e)
    }

    fn sample_from(&self, t_s: f64, t_phase_start_s: f64, y: &[f64], e: &Eval) -> Sample {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        let mass = self.mass_of(y);
        let airspeed = e.v_air_m_s.norm();
        let sensed_inertial = (e.drag_m_s2 * mass + e.thrust_inertial_n) / mass + e.lift_m_s2;
        Sample {
            air: e.air,
            airspeed_m_s: airspeed,
            drag_accel_m_s2: e.drag_m_s2.norm(),
            grav_accel_m_s2: e.grav_m_s2.norm(),
            thrust_n: e.thrust_n,
            mass_flow_kg_s: e.mass_flow_kg_s,
            propellant_kg: self.propellant_of(y),
            attitude: e.attitude,
            alpha_rad: e.aoa_rad[0],
            alpha_pitch_rad: e.aoa_rad[1],
            alpha_yaw_rad: e.aoa_rad[2],
            ref_area_m2: e.area_m2,
            lift_accel_m_s2: e.lift_m_s2.norm(),
            sensed_accel_body_m_s2: e.attitude.inverse() * sensed_inertial,
            v_air_body_m_s: e.attitude.inverse() * e.v_air_m_s,
            aero_force_body_n: e.attitude.inverse() * ((e.drag_m_s2 + e.lift_m_s2) * mass),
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
        if dydt.len() > MASS_INDEX {
            dydt[MASS_INDEX] = -(e.mass_flow_kg_s + e.ablation_kg_s);
        }
        if dydt.len() >= FULL_DIM {
            dydt[ABLATED_INDEX] = e.ablation_kg_s;
            let q = [y[8], y[9], y[10], y[11]];
            let dq = e.omega_body_rad_s.map_or([0.0; 4], |w| quaternion_rate(&q, &w));
            dydt[QUAT_INDEX..FULL_DIM].copy_from_slice(&dq);
        }
    }
}
