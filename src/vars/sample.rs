//! What the symbol table evaluates from: the state at one instant, and the quantities derived
//! from it once (geodetic position, Earth-relative velocity, osculating elements).

use super::elements::{self, Elements};
use super::impact::{BodyModel, ImpactPoint};
use crate::body::CentralBody;
use crate::dynamics::rigid_body::{euler_321_from_dcm, Euler321};
use crate::frame::geodetic::{body_fixed_to_geodetic, Geodetic};
use crate::frame::ned_from_earth_fixed;
use nalgebra::Vector3;

/// Ambient air at the vehicle (all zero when there is no atmosphere).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Air {
    /// Temperature, K.
    pub temperature_k: f64,
    /// Static pressure, Pa.
    pub pressure_pa: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound, m/s.
    pub speed_of_sound_m_s: f64,
}

/// The state of one vehicle at one instant, plus what the force models computed there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time since the mission epoch, s.
    pub t_s: f64,
    /// Time at which the current phase started, s since the epoch.
    pub t_phase_start_s: f64,
    /// Position in the integration frame, m.
    pub r_m: Vector3<f64>,
    /// Velocity in the integration frame, m/s.
    pub v_m_s: Vector3<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Ambient air.
    pub air: Air,
    /// True airspeed (relative to the co-rotating air plus wind), m/s.
    pub airspeed_m_s: f64,
    /// Magnitude of the drag acceleration, m/s².
    pub drag_accel_m_s2: f64,
    /// Magnitude of the gravitational acceleration, m/s².
    pub grav_accel_m_s2: f64,
    /// Total delivered thrust, N.
    pub thrust_n: f64,
    /// Total propellant mass flow, kg/s.
    pub mass_flow_kg_s: f64,
    /// Propellant remaining, kg.
    pub propellant_kg: f64,
    /// Attitude, body → integration frame.
    pub attitude: nalgebra::UnitQuaternion<f64>,
    /// Total angle of attack between body x and the air-relative velocity, rad.
    pub alpha_rad: f64,
    /// Pitch angle of attack atan2(w, u) of the air-relative velocity (u, v, w) in body axes, rad.
    pub alpha_pitch_rad: f64,
    /// Yaw angle of attack atan2(v, u) of the air-relative velocity in body axes, rad.
    pub alpha_yaw_rad: f64,
    /// Aerodynamic reference area after ablation, m².
    pub ref_area_m2: f64,
    /// Magnitude of the normal- plus side-force acceleration, m/s².
    pub lift_accel_m_s2: f64,
    /// Sensed (non-gravitational) acceleration in body axes, as an IMU measures it, m/s².
    pub sensed_accel_body_m_s2: Vector3<f64>,
    /// Body angular velocity relative to inertial space, body axes, rad/s (6DOF; 0 in 3DOF).
    pub omega_body_rad_s: Vector3<f64>,
    /// Air-relative velocity (co-rotating air plus wind) in body axes, m/s.
    pub v_air_body_m_s: Vector3<f64>,
    /// Aerodynamic force in body axes, N.
    pub aero_force_body_n: Vector3<f64>,
    /// Aerodynamic moment about the c.g. in body axes, N·m (6DOF; 0 in 3DOF).
    pub aero_moment_body_nm: Vector3<f64>,
    /// Autopilot control moment about the c.g. in body axes, N·m (6DOF under an attitude
    /// command; 0 otherwise).
    pub control_moment_body_nm: Vector3<f64>,
    /// Angle between the body axes and the autopilot's reference attitude, rad (0 without an
    /// attitude command).
    pub attitude_error_rad: f64,
    /// Gravity-gradient moment of the central body about the c.g. in body axes, N·m (6DOF
    /// phases with `gravity_gradient_torque`; 0 otherwise).
    pub gravity_gradient_moment_body_nm: Vector3<f64>,
    /// State transition matrix ∂(r, v)/∂(r₀, v₀), row-major, in phases with variational
    /// equations.
    pub stm: Option<[f64; 36]>,
}

impl Sample {
    /// A sample with only the kinematic state set (no air, no force magnitudes).
    pub fn kinematic(t_s: f64, t_phase_start_s: f64, r_m: Vector3<f64>, v_m_s: Vector3<f64>, mass_kg: f64) -> Self {
        Sample {
            t_s,
            t_phase_start_s,
            r_m,
            v_m_s,
            mass_kg,
            air: Air::default(),
            airspeed_m_s: 0.0,
            drag_accel_m_s2: 0.0,
            grav_accel_m_s2: 0.0,
            thrust_n: 0.0,
            mass_flow_kg_s: 0.0,
            propellant_kg: 0.0,
            attitude: nalgebra::UnitQuaternion::identity(),
            alpha_rad: 0.0,
            alpha_pitch_rad: 0.0,
            alpha_yaw_rad: 0.0,
            ref_area_m2: 0.0,
            lift_accel_m_s2: 0.0,
            sensed_accel_body_m_s2: Vector3::zeros(),
            omega_body_rad_s: Vector3::zeros(),
            v_air_body_m_s: Vector3::zeros(),
            aero_force_body_n: Vector3::zeros(),
            aero_moment_body_nm: Vector3::zeros(),
            control_moment_body_nm: Vector3::zeros(),
            attitude_error_rad: 0.0,
            gravity_gradient_moment_body_nm: Vector3::zeros(),
            stm: None,
        }
    }

    /// Mach number, or 0 where the speed of sound is 0 (no air).
    pub fn mach(&self) -> f64 {
        if self.air.speed_of_sound_m_s > 0.0 {
            self.airspeed_m_s / self.air.speed_of_sound_m_s
        } else {
            0.0
        }
    }
}

/// Quantities shared by many variables, computed once per sample.
#[derive(Debug, Clone, Copy)]
pub struct Derived {
    /// The sample these were derived from.
    pub s: Sample,
    /// |r|, m.
    pub r_m: f64,
    /// |v|, m/s.
    pub v_m_s: f64,
    /// Speed relative to the rotating body, m/s.
    pub v_rel_m_s: f64,
    /// Geodetic coordinates.
    pub geo: Geodetic,
    /// Geocentric latitude, rad.
    pub lat_gc_rad: f64,
    /// Earth-relative velocity in local geodetic North-East-Down, m/s.
    pub v_ned_m_s: Vector3<f64>,
    /// Inertial flight-path angle (geocentric horizontal), rad.
    pub fpa_rad: f64,
    /// Earth-relative flight-path angle (geodetic horizontal), rad.
    pub fpa_rel_rad: f64,
    /// Inertial azimuth, rad in [0, 2π).
    pub az_rad: f64,
    /// Earth-relative azimuth, rad in [0, 2π).
    pub az_rel_rad: f64,
    /// ṙ, m/s.
    pub rdot_m_s: f64,
    /// Osculating elements about the central body.
    pub el: Elements,
    /// Apoapsis altitude above the equatorial radius, m (inf when unbound).
    pub apo_alt_m: f64,
    /// Periapsis altitude above the equatorial radius, m.
    pub peri_alt_m: f64,
    /// Keplerian period, s (inf when unbound).
    pub period_s: f64,
    /// Specific energy, J/kg.
    pub energy_j_kg: f64,
    /// Specific angular momentum magnitude, m²/s.
    pub h_m2_s: f64,
    /// 3-2-1 Euler angles of the body relative to local geodetic North-East-Down, rad.
    pub euler_ned: Euler321,
    /// Body angular velocity relative to the rotating central body, body axes, rad/s.
    pub omega_body_wrt_body_rad_s: Vector3<f64>,
    /// The central body's gravity, surface and rotation, for the impact prediction and the
    /// elements on its equator.
    pub body_model: BodyModel,
}

impl Derived {
    /// Derive the shared quantities of `s` about `body`.
    pub fn new(s: &Sample, body: &CentralBody) -> Self {
        let r = s.r_m;
        let v = s.v_m_s;
        let r_m = r.norm();
        let v_m_s = v.norm();
        let mu = body.mu_m3_s2;
        let r_bf = body.rotation.to_body_fixed(s.t_s, &r);
        let geo = body_fixed_to_geodetic(&r_bf, &body.ellipsoid);
        let v_rel_inertial = body.relative_velocity(&r, &v);
        let v_rel_bf = body.rotation.to_body_fixed(s.t_s, &v_rel_inertial);
        let ned = *ned_from_earth_fixed(geo.lat_rad, geo.lon_rad).matrix();
        let v_ned = ned * v_rel_bf;
        // Inertial velocity in the same local frame, for the inertial azimuth.
        let v_inertial_ned = ned * body.rotation.to_body_fixed(s.t_s, &v);
        let rdot = r.dot(&v) / r_m;
        let fpa_rad = (rdot / v_m_s.max(f64::MIN_POSITIVE)).clamp(-1.0, 1.0).asin();
        let v_rel_m_s = v_rel_inertial.norm();
        let fpa_rel_rad = (-v_ned.z).atan2(v_ned.x.hypot(v_ned.y));
        let az = |n: f64, e: f64| e.atan2(n).rem_euclid(std::f64::consts::TAU);
        let el = elements::from_state(&r, &v, mu);
        let energy = 0.5 * v_m_s * v_m_s - mu / r_m;
        let bound = el.ecc < 1.0 && el.sma_m > 0.0;
        let apo_alt_m = if bound { el.sma_m * (1.0 + el.ecc) - body.ellipsoid.a_m } else { f64::INFINITY };
        let h2 = r.cross(&v).norm_squared();
        let peri_radius = h2 / (mu * (1.0 + el.ecc));
        let inertial_to_bf = body.rotation.inertial_to_body(s.t_s);
        let euler_ned = euler_321_from_dcm(&(ned * inertial_to_bf * s.attitude.to_rotation_matrix().matrix()));
        let omega_body_wrt_body_rad_s = s.omega_body_rad_s - s.attitude.inverse() * body.rotation.omega_rad_s();
        let period_s = if bound { std::f64::consts::TAU * (el.sma_m.powi(3) / mu).sqrt() } else { f64::INFINITY };
        Derived {
            s: *s,
            r_m,
            v_m_s,
            v_rel_m_s,
            geo,
            lat_gc_rad: (r_bf.z / r_m).clamp(-1.0, 1.0).asin(),
            v_ned_m_s: v_ned,
            fpa_rad,
            fpa_rel_rad,
            az_rad: az(v_inertial_ned.x, v_inertial_ned.y),
            az_rel_rad: az(v_ned.x, v_ned.y),
            rdot_m_s: rdot,
            el,
            apo_alt_m,
            peri_alt_m: peri_radius - body.ellipsoid.a_m,
            period_s,
            energy_j_kg: energy,
            h_m2_s: r.cross(&v).norm(),
            euler_ned,
            omega_body_wrt_body_rad_s,
            body_model: BodyModel { mu_m3_s2: mu, ellipsoid: body.ellipsoid, rotation: body.rotation },
        }
    }

    /// Osculating inclination and right ascension of the ascending node (rad) on the central
    /// body's equator at the instant (see [`elements::equatorial_inc_raan`]).
    pub fn equatorial_inc_raan(&self) -> (f64, f64) {
        let m = self.body_model.rotation.inertial_to_body(self.s.t_s);
        let pole = Vector3::new(m[(2, 0)], m[(2, 1)], m[(2, 2)]);
        elements::equatorial_inc_raan(&self.s.r_m, &self.s.v_m_s, &pole)
    }

    /// The vacuum impact point of the current state on the central body's ellipsoid (`None`
    /// when the conic does not reach the surface).
    pub fn impact(&self) -> Option<ImpactPoint> {
        self.body_model.predict(self.s.t_s, &self.s.r_m, &self.s.v_m_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vars::Var;
    use std::f64::consts::FRAC_PI_2;

    /// A circular equatorial orbit has known closed-form values for every orbital variable.
    #[test]
    fn circular_equatorial_closed_form() {
        let body = CentralBody::earth_wgs84();
        let r = 7_000_000.0;
        let v = (body.mu_m3_s2 / r).sqrt();
        let s = Sample::kinematic(0.0, 0.0, Vector3::new(r, 0.0, 0.0), Vector3::new(0.0, v, 0.0), 100.0);
        let d = Derived::new(&s, &body);
        let get = |var: Var| var.eval(&d);
        assert!((get(Var::Fpa)).abs() < 1e-12);
        assert!((get(Var::Azimuth) - 90.0).abs() < 1e-9);
        assert!((get(Var::Sma) - r).abs() < 1e-6);
        assert!(get(Var::Ecc) < 1e-12);
        assert!((get(Var::Alt) - (r - body.ellipsoid.a_m)).abs() < 1e-6);
        assert!((get(Var::SpeedRel) - (v - body.rotation.rate_rad_s * r)).abs() < 1e-9);
        assert!((get(Var::Energy) + body.mu_m3_s2 / (2.0 * r)).abs() < 1e-6);
        let period = std::f64::consts::TAU * (r.powi(3) / body.mu_m3_s2).sqrt();
        assert!((get(Var::Period) - period).abs() < 1e-9);
    }

    /// For the Earth (pole along the frame z axis) the equatorial elements are the ordinary ones;
    /// about the Moon an orbit built at 30° to the IAU lunar equator, node 200° from that
    /// equator's node on the J2000 equator (right ascension α₀ + 90°), reads back as such.
    #[test]
    fn elements_on_the_central_body_equator() {
        let earth = CentralBody::earth_wgs84();
        let s =
            Sample::kinematic(0.0, 0.0, Vector3::new(4.1e6, -3.3e6, 4.4e6), Vector3::new(3900.0, 5200.0, 1100.0), 1.0);
        let d = Derived::new(&s, &earth);
        assert!((Var::IncEq.eval(&d) - Var::Inc.eval(&d)).abs() < 1e-12);
        assert!((Var::RaanEq.eval(&d) - Var::Raan.eval(&d)).abs() < 1e-12);

        let mission = crate::deck::moon_test_mission();
        let moon = &mission.body;
        let t = 3600.0;
        let m = moon.rotation.inertial_to_body(t);
        let pole = Vector3::new(m[(2, 0)], m[(2, 1)], m[(2, 2)]);
        let alpha0 = pole.y.atan2(pole.x);
        let x_eq = Vector3::new((alpha0 + FRAC_PI_2).cos(), (alpha0 + FRAC_PI_2).sin(), 0.0);
        let y_eq = pole.cross(&x_eq);
        let (inc, node) = (30f64.to_radians(), 200f64.to_radians());
        let a = x_eq * node.cos() + y_eq * node.sin();
        let h_hat = pole * inc.cos() + a.cross(&pole) * inc.sin();
        let r = a * 1.84e6;
        let v = h_hat.cross(&a) * 1600.0;
        let d = Derived::new(&Sample::kinematic(t, 0.0, r, v, 1.0), moon);
        assert!((Var::IncEq.eval(&d) - 30.0).abs() < 1e-9, "{}", Var::IncEq.eval(&d));
        assert!((Var::RaanEq.eval(&d) - 200.0).abs() < 1e-9, "{}", Var::RaanEq.eval(&d));
        assert!((Var::Inc.eval(&d) - 30.0).abs() > 1.0, "the J2000 inclination differs");
    }

    /// Every name parses back to its variable, and names are unique.
    #[test]
    fn names_unique_and_parse() {
        let mut seen = std::collections::HashSet::new();
        for v in Var::ALL {
            assert!(seen.insert(v.name()), "duplicate {}", v.name());
            assert_eq!(v.name().parse::<Var>().unwrap(), *v);
            assert!(!v.doc().is_empty() && !v.unit().is_empty());
        }
        let err = "alt_kmm".parse::<Var>().unwrap_err();
        assert!(err.to_string().contains("did you mean") && err.to_string().contains("`alt_km`"), "{err}");
    }
}
