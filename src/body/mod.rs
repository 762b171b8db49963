//! Central bodies: gravitational parameter, reference ellipsoid and uniform rotation.
//!
//! A `CentralBody` is what the equations of motion and the symbol table need to know about the
//! body the integration frame is centred on. It does not hold gravity fields or atmospheres
//! (see `env/`); it holds the constants they and the geodetic conversions share.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// WGS-84 defining constants (NIMA TR8350.2, 3rd ed., Table 3.1).
pub mod wgs84 {
    /// Semi-major axis of the ellipsoid, m.
    pub const A_M: f64 = 6_378_137.0;
    /// Inverse flattening.
    pub const INV_F: f64 = 298.257_223_563;
    /// Geocentric gravitational constant including the atmosphere, m³/s².
    pub const GM_M3_S2: f64 = 3.986_004_418e14;
    /// Nominal mean angular velocity of the Earth, rad/s.
    pub const OMEGA_RAD_S: f64 = 7.292_115e-5;
}

/// A reference ellipsoid of revolution about the body's z axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ellipsoid {
    /// Equatorial radius, m.
    pub a_m: f64,
    /// Flattening f = (a − b)/a; 0 for a sphere.
    pub flattening: f64,
}

impl Ellipsoid {
    /// The WGS-84 ellipsoid.
    pub const WGS84: Ellipsoid = Ellipsoid { a_m: wgs84::A_M, flattening: 1.0 / wgs84::INV_F };

    /// A sphere of radius `r_m`.
    pub fn sphere(r_m: f64) -> Self {
        Ellipsoid { a_m: r_m, flattening: 0.0 }
    }

    /// Polar radius b = a(1 − f), m.
    pub fn b_m(&self) -> f64 {
        self.a_m * (1.0 - self.flattening)
    }

    /// First eccentricity squared e² = f(2 − f).
    pub fn e2(&self) -> f64 {
        self.flattening * (2.0 - self.flattening)
    }
}

/// Uniform rotation of the body-fixed frame about the inertial z axis:
/// θ(t) = θ0 + ω·t, and r_bf = R3(θ)·r_inertial.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UniformRotation {
    /// Angle of the body's prime meridian from the inertial x axis at T = 0, rad.
    pub theta0_rad: f64,
    /// Rotation rate about +z, rad/s.
    pub rate_rad_s: f64,
}

impl UniformRotation {
    /// Prime-meridian angle at `t_s` seconds after T = 0, rad.
    #[inline]
    pub fn angle_rad(&self, t_s: f64) -> f64 {
        self.theta0_rad + self.rate_rad_s * t_s
    }

    /// Rotation matrix taking inertial components to body-fixed components at `t_s`.
    #[inline]
    pub fn inertial_to_body(&self, t_s: f64) -> Matrix3<f64> {
        let (s, c) = self.angle_rad(t_s).sin_cos();
        Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
    }

    /// Angular-velocity vector of the body in inertial (and body) components, rad/s.
    #[inline]
    pub fn omega_rad_s(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.rate_rad_s)
    }

    /// Inertial position → body-fixed position, m.
    #[inline]
    pub fn to_body_fixed(&self, t_s: f64, r_inertial_m: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = self.angle_rad(t_s).sin_cos();
        Vector3::new(c * r_inertial_m.x + s * r_inertial_m.y, -s * r_inertial_m.x + c * r_inertial_m.y, r_inertial_m.z)
    }

    /// Body-fixed vector → inertial vector (pure rotation, no transport term).
    #[inline]
    pub fn to_inertial(&self, t_s: f64, v_body_m: &Vector3<f64>) -> Vector3<f64> {
        let (s, c) = self.angle_rad(t_s).sin_cos();
        Vector3::new(c * v_body_m.x - s * v_body_m.y, s * v_body_m.x + c * v_body_m.y, v_body_m.z)
    }
}

/// The body at the origin of the integration frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CentralBody {
    /// Lower-case body name ("earth", "moon", …).
    pub name: String,
    /// Gravitational parameter μ, m³/s².
    pub mu_m3_s2: f64,
    /// Reference ellipsoid for geodetic coordinates and altitude.
    pub ellipsoid: Ellipsoid,
    /// Rotation of the body-fixed frame relative to the integration frame.
    pub rotation: UniformRotation,
}

impl CentralBody {
    /// The Earth with WGS-84 constants, Greenwich meridian on the inertial x axis at T = 0.
    pub fn earth_wgs84() -> Self {
        CentralBody {
            name: "earth".to_owned(),
            mu_m3_s2: wgs84::GM_M3_S2,
            ellipsoid: Ellipsoid::WGS84,
            rotation: UniformRotation { theta0_rad: 0.0, rate_rad_s: wgs84::OMEGA_RAD_S },
        }
    }

    /// Velocity relative to the rotating body expressed in inertial axes:
    /// v_rel = v − ω × r, m/s.
    #[inline]
    pub fn relative_velocity(&self, r_m: &Vector3<f64>, v_m_s: &Vector3<f64>) -> Vector3<f64> {
        let w = self.rotation.rate_rad_s;
        Vector3::new(v_m_s.x + w * r_m.y, v_m_s.y - w * r_m.x, v_m_s.z)
    }
}
