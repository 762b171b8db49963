//! The analytic impact prediction of the paper's output processor (the range-safety
//! "instantaneous impact point"): where and when the vehicle would reach the surface if every
//! force but the central body's point-mass gravity stopped now. The vacuum conic through the
//! current state is intersected with the body's ellipsoid on its descending branch; the
//! impact radius is refined until the point lies on the ellipsoid (|height| < 1 mm), and the
//! body has rotated by the time of flight (Kepler's equation, elliptic or hyperbolic).

use crate::body::{Ellipsoid, UniformRotation};
use crate::frame::geodetic::body_fixed_to_geodetic;
use nalgebra::Vector3;
use std::f64::consts::TAU;

/// Height above the ellipsoid below which the predicted point counts as on the surface, m.
const SURFACE_TOL_M: f64 = 1e-3;
/// Most refinements of the impact radius (each gains about the flattening's factor).
const MAX_REFINEMENTS: usize = 20;

/// The central body's gravity, surface and rotation as the derived outputs need them (the
/// impact prediction, elements on the body's equator), copied from the central body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyModel {
    /// Gravitational parameter, m³/s².
    pub mu_m3_s2: f64,
    /// Surface ellipsoid, body-fixed axes.
    pub ellipsoid: Ellipsoid,
    /// Rotation of the body-fixed axes relative to the integration frame.
    pub rotation: UniformRotation,
}

/// A predicted impact on the central body's ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactPoint {
    /// Geodetic latitude, rad.
    pub lat_rad: f64,
    /// Longitude, rad in (−π, π].
    pub lon_rad: f64,
    /// Time from now to the impact, s (slightly negative just after crossing the surface).
    pub time_to_impact_s: f64,
}

/// Time since periapsis (s) at true anomaly `nu` (rad) of the conic with eccentricity `e`,
/// semi-major axis `a_m` (negative for a hyperbola) and gravitational parameter `mu`. Elliptic
/// anomalies are taken in [0, 2π), so times order along one revolution.
fn time_since_periapsis(nu: f64, e: f64, a_m: f64, mu: f64) -> f64 {
    if e < 1.0 {
        let ecc_anomaly = ((1.0 - e * e).sqrt() * nu.sin()).atan2(e + nu.cos()).rem_euclid(TAU);
        (ecc_anomaly - e * ecc_anomaly.sin()) / (mu / a_m.powi(3)).sqrt()
    } else {
        let f = 2.0 * (((e - 1.0) / (e + 1.0)).sqrt() * (nu / 2.0).tan()).atanh();
        (e * f.sinh() - f) / (mu / (-a_m).powi(3)).sqrt()
    }
}

impl BodyModel {
    /// The impact of the vacuum conic through position `r_m` and velocity `v_m_s` (integration
    /// frame, relative to the body's centre) at time `t_s`; `None` when the conic never reaches
    /// the surface (periapsis above it, or a parabola).
    pub fn predict(&self, t_s: f64, r_m: &Vector3<f64>, v_m_s: &Vector3<f64>) -> Option<ImpactPoint> {
        let mu = self.mu_m3_s2;
        let h = r_m.cross(v_m_s);
        let h2 = h.norm_squared();
        let r = r_m.norm();
        let e_vec = v_m_s.cross(&h) / mu - r_m / r;
        let e = e_vec.norm();
        if !(h2 > 0.0 && e > 0.0 && (e - 1.0).abs() > 1e-12) {
            return None;
        }
        let p = h2 / mu;
        let a_m = p / (1.0 - e * e);
        let periapsis = e_vec / e;
        let normal = h / h2.sqrt();
        let q_axis = normal.cross(&periapsis);
        let elliptic = e < 1.0;
        let wrap = |x: f64| if elliptic { x.rem_euclid(TAU) } else { (x + TAU / 2.0).rem_euclid(TAU) - TAU / 2.0 };
        let nu0 = wrap(r_m.dot(&q_axis).atan2(r_m.dot(&periapsis)));
        let t0 = time_since_periapsis(nu0, e, a_m, mu);
        let mut radius = self.ellipsoid.a_m;
        for _ in 0..MAX_REFINEMENTS {
            let cos_nu = (p / radius - 1.0) / e;
            if !(-1.0..=1.0).contains(&cos_nu) {
                return None;
            }
            let nu = wrap(-cos_nu.acos());
            let tof = time_since_periapsis(nu, e, a_m, mu) - t0;
            let point = (periapsis * nu.cos() + q_axis * nu.sin()) * radius;
            let geo = body_fixed_to_geodetic(&self.rotation.to_body_fixed(t_s + tof, &point), &self.ellipsoid);
            if geo.alt_m.abs() < SURFACE_TOL_M {
                return Some(ImpactPoint { lat_rad: geo.lat_rad, lon_rad: geo.lon_rad, time_to_impact_s: tof });
            }
            radius -= geo.alt_m;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere_model() -> BodyModel {
        BodyModel {
            mu_m3_s2: 3.986004418e14,
            ellipsoid: Ellipsoid::sphere(6_378_137.0),
            rotation: UniformRotation::about_z(0.0, 0.0),
        }
    }

    /// A vertical shot from the surface of a non-rotating sphere falls back where it started,
    /// after the time of the radial Kepler orbit: up to apoapsis and back, 2 × the time to fall
    /// from apoapsis (closed form for the degenerate ellipse, checked through a near-radial one
    /// with 0.1 m/s sideways, which differs by O(√(p / R)) ≈ 1e-5 of the flight time and
    /// drifts h T / R² ≈ 7e-6 rad).
    #[test]
    fn near_vertical_shot_lands_at_its_launch_point() {
        let m = sphere_model();
        let r0 = m.ellipsoid.a_m;
        let up = 2000.0;
        let p = m.predict(0.0, &Vector3::new(r0, 0.0, 0.0), &Vector3::new(up, 0.1, 0.0)).expect("impact");
        // Radial fall from apoapsis r_a to R: t = sqrt(r_a³ / 2μ) (sqrt(x(1−x)) + acos(sqrt x)), x = R / r_a.
        let mu = m.mu_m3_s2;
        let r_a = 2.0 / (2.0 / r0 - up * up / mu);
        let x = m.ellipsoid.a_m / r_a;
        let fall = (r_a.powi(3) / (2.0 * mu)).sqrt() * ((x * (1.0 - x)).sqrt() + x.sqrt().acos());
        assert!((p.time_to_impact_s - 2.0 * fall).abs() < 1e-5 * fall, "{} vs {}", p.time_to_impact_s, 2.0 * fall);
        assert!(p.lat_rad.abs() < 1e-12 && p.lon_rad.abs() < 1e-5, "{p:?}");
    }

    #[test]
    fn orbit_above_the_surface_never_impacts() {
        let m = sphere_model();
        let r = 7.0e6;
        let v = (m.mu_m3_s2 / r).sqrt() * 1.01;
        assert_eq!(m.predict(0.0, &Vector3::new(r, 0.0, 0.0), &Vector3::new(0.0, v, 0.0)), None);
    }
}
