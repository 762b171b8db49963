//! Central bodies: gravitational parameter, reference ellipsoid and rotation.
//!
//! A `CentralBody` is what the equations of motion and the symbol table need to know about the
//! body the integration frame is centred on. It does not hold gravity fields or atmospheres
//! (see `env/`); it holds the constants they and the geodetic conversions share. The Earth
//! (default) spins uniformly about the integration frame's z axis; any other solar-system body
//! ([`catalog`]) spins uniformly about its IAU pole, and the Moon follows the full IAU 2009
//! libration model ([`crate::frame::MoonOrientation`]).

pub mod catalog;

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use crate::env::ephemeris::Body;
use crate::frame::MoonOrientation;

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

/// Where the spin axis of a [`UniformRotation`] lies in the integration frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[non_exhaustive]
pub enum SpinAxes {
    /// About the integration frame's z axis: r_bf = R3(θ)·r (the Earth model).
    #[default]
    FrameZ,
    /// About a pole fixed in the integration frame: r_bf = R3(θ)·P·r, with P the rotation from
    /// the integration frame to the body's equator-and-node axes (IAU: R1(90° − δ0)·R3(90° + α0)
    /// composed with integration frame → J2000).
    FixedPole {
        /// P: integration frame → body equatorial axes (x at the ascending node of the body's
        /// equator on the ICRF equator, z the pole).
        frame_to_equator: Matrix3<f64>,
    },
    /// The Moon's IAU 2009 rotation with its libration terms, evaluated at every call
    /// ([`MoonOrientation`]); `theta0_rad` and `rate_rad_s` then only describe the mean spin.
    Moon {
        /// TDB seconds past J2000 at T = 0.
        tdb0_s: f64,
        /// Integration frame → J2000.
        frame_to_j2000: Matrix3<f64>,
        /// The Moon's angular velocity at T = 0 in integration-frame axes, rad/s (used for
        /// body-relative velocities; it varies by < 2e-3 relative over a month).
        omega_frame_rad_s: Vector3<f64>,
    },
}

/// Rotation of the body-fixed frame relative to the integration frame: θ(t) = θ0 + ω·t about
/// the spin axis given by `axes` (by default the integration frame's z axis, r_bf = R3(θ)·r).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UniformRotation {
    /// Angle of the body's prime meridian from the node (for the Earth: the inertial x axis)
    /// at T = 0, rad.
    pub theta0_rad: f64,
    /// Rotation rate about the spin axis, rad/s.
    pub rate_rad_s: f64,
    /// Where the spin axis lies; [`SpinAxes::FrameZ`] for the Earth.
    pub axes: SpinAxes,
}

impl UniformRotation {
    /// Rotation about the integration frame's z axis (the Earth model).
    pub fn about_z(theta0_rad: f64, rate_rad_s: f64) -> Self {
        UniformRotation { theta0_rad, rate_rad_s, axes: SpinAxes::FrameZ }
    }

    /// Prime-meridian angle at `t_s` seconds after T = 0, rad (about the spin axis; for
    /// [`SpinAxes::Moon`] the mean angle without librations).
    #[inline]
    pub fn angle_rad(&self, t_s: f64) -> f64 {
        self.theta0_rad + self.rate_rad_s * t_s
    }

    /// Rotation matrix taking inertial components to body-fixed components at `t_s`.
    #[inline]
    pub fn inertial_to_body(&self, t_s: f64) -> Matrix3<f64> {
        let spin = || {
            let (s, c) = self.angle_rad(t_s).sin_cos();
            Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
        };
        match &self.axes {
            SpinAxes::FrameZ => spin(),
            SpinAxes::FixedPole { frame_to_equator } => spin() * frame_to_equator,
            SpinAxes::Moon { tdb0_s, frame_to_j2000, .. } => {
                MoonOrientation::at(tdb0_s + t_s).j2000_to_moon_fixed().matrix() * frame_to_j2000
            }
        }
    }

    /// Angular-velocity vector of the body in inertial (integration-frame) components, rad/s
    /// (for the Moon: at T = 0).
    #[inline]
    pub fn omega_rad_s(&self) -> Vector3<f64> {
        match &self.axes {
            SpinAxes::FrameZ => Vector3::new(0.0, 0.0, self.rate_rad_s),
            SpinAxes::FixedPole { frame_to_equator } => frame_to_equator.transpose() * Vector3::z() * self.rate_rad_s,
            SpinAxes::Moon { omega_frame_rad_s, .. } => *omega_frame_rad_s,
        }
    }

    /// Inertial position → body-fixed position, m.
    #[inline]
    pub fn to_body_fixed(&self, t_s: f64, r_inertial_m: &Vector3<f64>) -> Vector3<f64> {
        if let SpinAxes::FrameZ = self.axes {
            let (s, c) = self.angle_rad(t_s).sin_cos();
            return Vector3::new(
                c * r_inertial_m.x + s * r_inertial_m.y,
                -s * r_inertial_m.x + c * r_inertial_m.y,
                r_inertial_m.z,
            );
        }
        self.inertial_to_body(t_s) * r_inertial_m
    }

    /// Body-fixed vector → inertial vector (pure rotation, no transport term).
    #[inline]
    pub fn to_inertial(&self, t_s: f64, v_body_m: &Vector3<f64>) -> Vector3<f64> {
        if let SpinAxes::FrameZ = self.axes {
            let (s, c) = self.angle_rad(t_s).sin_cos();
            return Vector3::new(c * v_body_m.x - s * v_body_m.y, s * v_body_m.x + c * v_body_m.y, v_body_m.z);
        }
        self.inertial_to_body(t_s).transpose() * v_body_m
    }
}

/// The body at the origin of the integration frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CentralBody {
    /// Lower-case body name ("earth", "moon", …).
    pub name: String,
    /// Which solar-system body it is (for ephemeris look-ups relative to it).
    pub id: Body,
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
            id: Body::Earth,
            mu_m3_s2: wgs84::GM_M3_S2,
            ellipsoid: Ellipsoid::WGS84,
            rotation: UniformRotation::about_z(0.0, wgs84::OMEGA_RAD_S),
        }
    }

    /// Velocity relative to the rotating body expressed in inertial axes:
    /// v_rel = v − ω × r, m/s.
    #[inline]
    pub fn relative_velocity(&self, r_m: &Vector3<f64>, v_m_s: &Vector3<f64>) -> Vector3<f64> {
        if let SpinAxes::FrameZ = self.rotation.axes {
            let w = self.rotation.rate_rad_s;
            return Vector3::new(v_m_s.x + w * r_m.y, v_m_s.y - w * r_m.x, v_m_s.z);
        }
        v_m_s - self.rotation.omega_rad_s().cross(r_m)
    }
}
