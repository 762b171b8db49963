//! Three-degree-of-freedom point-mass translational dynamics.

use super::{DynamicsError, Forces, RunContext};
use crate::env::atmosphere::Wind;
use crate::frame::ned_from_earth_fixed;
use crate::body::CentralBody;
use crate::frame::geodetic::body_fixed_to_geodetic;
use crate::integrate::OdeSystem;
use crate::vars::Sample;
use nalgebra::Vector3;

/// Point-mass equations of motion r̈ = g(r) + a_drag, state `[r (m), v (m/s)]` in the
/// integration frame. Mass is constant within a phase (coasting flight).
pub struct PointMass3Dof<'a> {
    /// The central body (rotation, ellipsoid).
    pub body: &'a CentralBody,
    /// Force models of the phase.
    pub forces: &'a Forces,
    /// Run-wide context (ephemeris, frames).
    pub ctx: &'a RunContext,
    /// Vehicle mass, kg.
    pub mass_kg: f64,
    /// Drag coefficient times reference area, m².
    pub cd_area_m2: f64,
    /// First atmosphere error met inside the right-hand side (reported after the step).
    pub fault: Option<DynamicsError>,
}

/// What the right-hand side computes at one instant, shared by `rhs` and `sample`.
struct Eval {
    accel_m_s2: Vector3<f64>,
    grav_m_s2: Vector3<f64>,
    drag_m_s2: Vector3<f64>,
    air: crate::vars::sample::Air,
    airspeed_m_s: f64,
}

impl<'a> PointMass3Dof<'a> {
    /// Dynamics of a vehicle of `mass_kg` with drag area `cd_area_m2` under `forces`.
    pub fn new(body: &'a CentralBody, forces: &'a Forces, ctx: &'a RunContext, mass_kg: f64, cd_area_m2: f64) -> Self {
        PointMass3Dof { body, forces, ctx, mass_kg, cd_area_m2, fault: None }
    }

    fn note(&mut self, e: impl Into<DynamicsError>) {
        if self.fault.is_none() {
            self.fault = Some(e.into());
        }
    }

    #[inline]
    fn evaluate(&mut self, t: f64, r: &Vector3<f64>, v: &Vector3<f64>, need_air: bool) -> Eval {
        let grav = self.forces.gravity.acceleration(t, r, self.body);
        let mut accel = grav;
        if !self.forces.third_bodies.is_empty() {
            match self.forces.third_body_accel(self.ctx, t, r) {
                Ok(a) => accel += a,
                Err(e) => self.note(e),
            }
        }
        if self.forces.srp.is_some() {
            match self.forces.srp_accel(self.ctx, self.body, t, r, v, self.mass_kg) {
                Ok(a) => accel += a,
                Err(e) => self.note(e),
            }
        }
        let mut drag = Vector3::zeros();
        let mut air = crate::vars::sample::Air::default();
        let mut airspeed = 0.0;
        if need_air && self.forces.atmosphere.is_some() {
            let mut v_air = if self.forces.corotating { self.body.relative_velocity(r, v) } else { *v };
            let r_bf = self.body.rotation.to_body_fixed(t, r);
            let geo = body_fixed_to_geodetic(&r_bf, &self.body.ellipsoid);
            if !matches!(self.forces.wind, Wind::None) {
                let w = self.forces.wind.wind_ned_m_s(geo.alt_m);
                if !w.iter().all(|x| x.is_finite()) {
                    self.note(DynamicsError::Wind { alt_m: geo.alt_m });
                }
                let w_bf = ned_from_earth_fixed(geo.lat_rad, geo.lon_rad).matrix().transpose() * Vector3::from(w);
                v_air -= self.body.rotation.to_inertial(t, &w_bf);
            }
            airspeed = v_air.norm();
            match self.forces.air(geo.alt_m) {
                Ok(a) => air = a,
                Err(e) => self.note(e),
            }
            if self.forces.drag && self.cd_area_m2 > 0.0 && air.density_kg_m3 > 0.0 {
                drag = v_air * (-0.5 * air.density_kg_m3 * airspeed * self.cd_area_m2 / self.mass_kg);
            }
        }
        Eval { accel_m_s2: accel + drag, grav_m_s2: grav, drag_m_s2: drag, air, airspeed_m_s: airspeed }
    }

    /// The sample (state plus force-model outputs) at `t_s` for state `y`.
    pub fn sample(&mut self, t_s: f64, t_phase_start_s: f64, y: &[f64]) -> Sample {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        let e = self.evaluate(t_s, &r, &v, true);
        Sample {
            air: e.air,
            airspeed_m_s: e.airspeed_m_s,
            drag_accel_m_s2: e.drag_m_s2.norm(),
            grav_accel_m_s2: e.grav_m_s2.norm(),
            ..Sample::kinematic(t_s, t_phase_start_s, r, v, self.mass_kg)
        }
    }
}

impl OdeSystem for PointMass3Dof<'_> {
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let r = Vector3::new(y[0], y[1], y[2]);
        let v = Vector3::new(y[3], y[4], y[5]);
        let need_air = self.forces.drag && self.cd_area_m2 > 0.0;
        let a = self.evaluate(t, &r, &v, need_air).accel_m_s2;
        dydt[..3].copy_from_slice(&y[3..6]);
        dydt[3] = a.x;
        dydt[4] = a.y;
        dydt[5] = a.z;
    }
}
