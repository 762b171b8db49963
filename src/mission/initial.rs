//! A vehicle's initial inertial state from the way the deck gives it.

use super::InitialState;
use crate::body::CentralBody;
use crate::dynamics::rigid_body::{dcm_from_quat, quat_from_euler_321};
use crate::dynamics::six_dof::config::{InitialRotation, RatesRelativeTo};
use crate::frame::geodetic::{body_fixed_to_geodetic, geodetic_to_body_fixed, Geodetic};
use crate::frame::ned_from_earth_fixed;
use crate::steering::LaunchFrame;
use crate::vars::elements;
use nalgebra::{UnitQuaternion, Vector3};

/// Inertial position (m) and velocity (m/s) at T = 0 in the integration frame, or `None` for a
/// vehicle whose state comes from another vehicle during the run.
pub fn initial_state(init: &InitialState, body: &CentralBody) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let omega = body.rotation.omega_rad_s();
    let on_surface = |lat_rad: f64, lon_rad: f64, alt_m: f64| {
        let r_bf = geodetic_to_body_fixed(&Geodetic { lat_rad, lon_rad, alt_m }, &body.ellipsoid);
        body.rotation.to_inertial(0.0, &r_bf)
    };
    match *init {
        InitialState::Cartesian { r_m, v_m_s } => Some((r_m, v_m_s)),
        InitialState::Keplerian(el) => Some(elements::to_state(&el, body.mu_m3_s2)),
        InitialState::Geodetic { lat_rad, lon_rad, alt_m, speed_m_s, fpa_rad, az_rad, inertial } => {
            let r = on_surface(lat_rad, lon_rad, alt_m);
            let (sf, cf) = fpa_rad.sin_cos();
            let (sa, ca) = az_rad.sin_cos();
            let v_ned = Vector3::new(speed_m_s * cf * ca, speed_m_s * cf * sa, -speed_m_s * sf);
            let v_bf = ned_from_earth_fixed(lat_rad, lon_rad).matrix().transpose() * v_ned;
            let v_axes = body.rotation.to_inertial(0.0, &v_bf);
            let v = if inertial { v_axes } else { v_axes + omega.cross(&r) };
            Some((r, v))
        }
        InitialState::Pad { lat_rad, lon_rad, alt_m, .. } => {
            let r = on_surface(lat_rad, lon_rad, alt_m);
            Some((r, omega.cross(&r)))
        }
        InitialState::Restore(ref s) => Some((Vector3::from(s.r_m), Vector3::from(s.v_m_s))),
        InitialState::FromVehicle { .. } => None,
    }
}

/// The launch frame of a vehicle: for a pad, the geodetic vertical at the pad and the firing
/// azimuth; otherwise the geocentric vertical and the Earth-relative velocity's direction.
pub fn launch_frame(init: &InitialState, body: &CentralBody, r0: &Vector3<f64>, v0: &Vector3<f64>) -> LaunchFrame {
    match *init {
        InitialState::Pad { lat_rad, lon_rad, azimuth_rad, .. } => {
            let ned = ned_from_earth_fixed(lat_rad, lon_rad);
            let m = ned.matrix().transpose();
            let up_bf = m * Vector3::new(0.0, 0.0, -1.0);
            let dr_bf = m * Vector3::new(azimuth_rad.cos(), azimuth_rad.sin(), 0.0);
            LaunchFrame::new(body.rotation.to_inertial(0.0, &up_bf), body.rotation.to_inertial(0.0, &dr_bf))
        }
        _ => {
            let v_rel = body.relative_velocity(r0, v0);
            let toward = if v_rel.norm() > 1e-6 { v_rel } else { Vector3::z().cross(r0) };
            LaunchFrame::new(*r0, toward)
        }
    }
}

/// Initial attitude (body → integration frame) and body rates relative to inertial space
/// (body axes, rad/s) of a rigid body at inertial position `r_m` at time `t_s`: the Euler
/// angles are taken relative to the local geodetic NED frame there; without them the
/// `default_attitude` (from the launch frame) is kept. Earth-relative rates get the body's
/// rotation added: `ω_b/i = ω_b/e + C_b←i ω_e`.
pub fn initial_rotation(
    init: &InitialRotation,
    body: &CentralBody,
    t_s: f64,
    r_m: &Vector3<f64>,
    default_attitude: UnitQuaternion<f64>,
) -> (UnitQuaternion<f64>, Vector3<f64>) {
    let attitude = match init.euler_ned_rad {
        None => default_attitude,
        Some([yaw, pitch, roll]) => {
            let r_bf = body.rotation.to_body_fixed(t_s, r_m);
            let geo = body_fixed_to_geodetic(&r_bf, &body.ellipsoid);
            let ned_from_bf = *ned_from_earth_fixed(geo.lat_rad, geo.lon_rad).matrix();
            let inertial_from_ned = body.rotation.inertial_to_body(t_s).transpose() * ned_from_bf.transpose();
            let ned_from_body = dcm_from_quat(&quat_from_euler_321(yaw, pitch, roll));
            UnitQuaternion::from_matrix(&(inertial_from_ned * ned_from_body))
        }
    };
    let rates = Vector3::from(init.rates_rad_s);
    let omega = match init.rates_relative_to {
        RatesRelativeTo::Inertial => rates,
        RatesRelativeTo::Earth => rates + attitude.inverse() * body.rotation.omega_rad_s(),
    };
    (attitude, omega)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vars::{Derived, Sample, Var};

    /// Geodetic initial conditions come back out of the symbol table unchanged.
    #[test]
    fn geodetic_inputs_round_trip_through_vars() {
        let mut body = CentralBody::earth_wgs84();
        body.rotation.theta0_rad = 1.0;
        let init = InitialState::Geodetic {
            lat_rad: 28.5f64.to_radians(),
            lon_rad: (-80.6f64).to_radians(),
            alt_m: 120_000.0,
            speed_m_s: 7_500.0,
            fpa_rad: (-1.5f64).to_radians(),
            az_rad: 100f64.to_radians(),
            inertial: false,
        };
        let (r, v) = initial_state(&init, &body).unwrap();
        let d = Derived::new(&Sample::kinematic(0.0, 0.0, r, v, 1.0), &body);
        let close = |var: Var, want: f64, tol: f64| {
            let got = var.eval(&d);
            assert!((got - want).abs() < tol, "{}: {got} vs {want}", var.name());
        };
        close(Var::Lat, 28.5, 1e-12);
        close(Var::Lon, -80.6, 1e-12);
        close(Var::Alt, 120_000.0, 1e-7);
        close(Var::SpeedRel, 7_500.0, 1e-9);
        close(Var::FpaRel, -1.5, 1e-12);
        close(Var::AzimuthRel, 100.0, 1e-10);
    }

    /// A vehicle on the pad moves with the surface: zero Earth-relative speed, inertial speed ωρ.
    #[test]
    fn pad_rotates_with_the_earth() {
        let body = CentralBody::earth_wgs84();
        let init = InitialState::Pad { lat_rad: 0.0, lon_rad: 0.0, alt_m: 0.0, azimuth_rad: 1.0 };
        let (r, v) = initial_state(&init, &body).unwrap();
        let d = Derived::new(&Sample::kinematic(0.0, 0.0, r, v, 1.0), &body);
        assert!(Var::SpeedRel.eval(&d) < 1e-9);
        assert!((Var::Speed.eval(&d) - body.rotation.rate_rad_s * body.ellipsoid.a_m).abs() < 1e-9);
    }
}
