//! Earth rotation as the engine models it: a uniform rotation about the Z axis of the inertial
//! frame, θ(t) = θ0 + ω⊕·t, with t in seconds since the mission epoch T0, and r_ecef = R3(θ) r_inertial.
//!
//! This ignores precession and nutation after T0 and polar motion (the inertial Z axis is taken
//! as the rotation axis), as MATS-era tools did. With `mean_of_1950` or `j2000` axes the true
//! pole of date is off the frame's Z axis by the precession since the frame epoch (≈ 20″ per
//! year: 0.1° for a 1968 mission in J2000 axes, 6′ in B1950 axes); with `greenwich` axes it is
//! exact at T0 and drifts by 0.14″ per day.

use hifitime::Epoch;
use nalgebra::{Matrix3, Vector3};

use super::{precession, r3, r3_dot, FrameError, FrameId, InertialFrame, InertialFrames, Rotation};

/// WGS-84 Earth rotation rate, rad/s [NIMA TR8350.2, 3rd ed., Table 3.1]. The engine default.
pub const OMEGA_EARTH_WGS84_RAD_S: f64 = 7.292_115e-5;

/// Earth rotation rate implied by the IAU 1982 GMST polynomial, rad/s: (1 + 8640184.812866 /
/// (36525 × 86400)) × 2π / 86400 = 7.2921158553e-5 [Aoki et al. 1982, A&A 105, 359].
pub const OMEGA_EARTH_GMST82_RAD_S: f64 =
    (1.0 + 8_640_184.812_866 / (36_525.0 * 86_400.0)) * std::f64::consts::TAU / 86_400.0;

/// Greenwich mean sidereal time, IAU 1982 model, in rad in [0, 2π), at the two-part UT1 Julian
/// date `jd1 + jd2` [Aoki et al. 1982; ERFA `eraGmst82`].
pub fn gmst82_rad(jd1: f64, jd2: f64) -> f64 {
    // Coefficients of the IAU 1982 GMST-UT1 model, seconds (A includes the 12 h offset).
    const A: f64 = 24_110.548_41 - 86_400.0 / 2.0;
    const B: f64 = 8_640_184.812_866;
    const C: f64 = 0.093_104;
    const D: f64 = -6.2e-6;
    // Seconds of time to radians.
    const DS2R: f64 = std::f64::consts::TAU / 86_400.0;
    let (d1, d2) = if jd1 < jd2 { (jd1, jd2) } else { (jd2, jd1) };
    let t = (d1 + (d2 - crate::time::J2000_JD)) / 36_525.0;
    let f = 86_400.0 * (d1 % 1.0 + d2 % 1.0);
    (DS2R * ((A + (B + (C + D * t) * t) * t) + f)).rem_euclid(std::f64::consts::TAU)
}

/// IAU 1982 GMST at `epoch`, rad, with UT1 = UTC + `dut1_s` (UTC from the SOFA table, so the
/// epoch must be from 1960 on; before that give θ0 directly).
pub fn gmst82_at(epoch: &Epoch, dut1_s: f64) -> Result<f64, FrameError> {
    let (u1, u2) = crate::time::jd_ut1(epoch, dut1_s)?;
    Ok(gmst82_rad(u1, u2))
}

/// The uniformly rotating Earth of the engine, relative to one inertial frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthRotation {
    /// Inertial frame whose Z axis is the rotation axis.
    pub frame: InertialFrame,
    /// Angle from the frame's X axis to the Greenwich meridian at T0, rad.
    pub theta0_rad: f64,
    /// Rotation rate, rad/s (default [`OMEGA_EARTH_WGS84_RAD_S`]).
    pub omega_rad_s: f64,
}

impl EarthRotation {
    /// A rotation with given Greenwich angle at T0 (rad) and rate (rad/s), as MATS-style decks
    /// give them. Errors on non-finite input.
    pub fn new(frame: InertialFrame, theta0_rad: f64, omega_rad_s: f64) -> Result<Self, FrameError> {
        for (what, value) in [("theta0_rad", theta0_rad), ("omega_rad_s", omega_rad_s)] {
            if !value.is_finite() {
                return Err(FrameError::NonFinite { what, value });
            }
        }
        Ok(Self { frame, theta0_rad, omega_rad_s })
    }

    /// θ0 from the IAU 1982 GMST at `t0` (UT1 = UTC + `dut1_s`), expressed in `frame`: the
    /// Greenwich meridian of date at T0 is carried into `frame` (IAU 1976 precession, and the
    /// frames' B1950 realisation) and θ0 is its angle in the frame's equator. For
    /// `InertialFrame::Greenwich`, θ0 = 0 by definition.
    pub fn from_gmst(
        frames: &InertialFrames,
        frame: InertialFrame,
        t0: &Epoch,
        dut1_s: f64,
        omega_rad_s: f64,
    ) -> Result<Self, FrameError> {
        if frame == InertialFrame::Greenwich {
            return Self::new(frame, 0.0, omega_rad_s);
        }
        let gmst = gmst82_at(t0, dut1_s)?;
        let (t1, t2) = crate::time::jd_tt(t0);
        // Mean of date → J2000 → frame.
        let j2000_to_frame = frames.rotation(InertialFrame::J2000, frame)?;
        let mod_to_frame = j2000_to_frame.matrix() * precession::pmat76(t1, t2).transpose();
        let g = mod_to_frame * Vector3::new(gmst.cos(), gmst.sin(), 0.0);
        Self::new(frame, g.y.atan2(g.x), omega_rad_s)
    }

    /// Greenwich angle θ(t) = θ0 + ω t, rad, `t_s` seconds since T0.
    pub fn theta_rad(&self, t_s: f64) -> f64 {
        self.theta0_rad + self.omega_rad_s * t_s
    }

    /// Inertial → Earth-fixed rotation R3(θ(t)).
    pub fn inertial_to_fixed(&self, t_s: f64) -> Rotation {
        Rotation::from_trusted(FrameId::Inertial(self.frame), FrameId::EarthFixed, r3(self.theta_rad(t_s)))
    }

    /// Earth-fixed → inertial rotation.
    pub fn fixed_to_inertial(&self, t_s: f64) -> Rotation {
        self.inertial_to_fixed(t_s).inverse()
    }

    /// Time derivative of the inertial → Earth-fixed matrix, 1/s.
    pub fn inertial_to_fixed_rate(&self, t_s: f64) -> Matrix3<f64> {
        r3_dot(self.theta_rad(t_s)) * self.omega_rad_s
    }

    /// Earth's angular velocity in the inertial (and the Earth-fixed) frame, rad/s: (0, 0, ω).
    pub fn omega_vector_rad_s(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.omega_rad_s)
    }

    /// Position and velocity from the inertial frame to Earth-fixed:
    /// r_f = R r, v_f = R (v − ω × r).
    pub fn state_to_fixed(
        &self,
        t_s: f64,
        r_inertial_m: &Vector3<f64>,
        v_inertial_m_s: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let rot = r3(self.theta_rad(t_s));
        let w = self.omega_vector_rad_s();
        (rot * r_inertial_m, rot * (v_inertial_m_s - w.cross(r_inertial_m)))
    }

    /// Position and velocity from Earth-fixed to the inertial frame:
    /// r = Rᵀ r_f, v = Rᵀ v_f + ω × r.
    pub fn state_to_inertial(
        &self,
        t_s: f64,
        r_fixed_m: &Vector3<f64>,
        v_fixed_m_s: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let rot_t = r3(self.theta_rad(t_s)).transpose();
        let r = rot_t * r_fixed_m;
        (r, rot_t * v_fixed_m_s + self.omega_vector_rad_s().cross(&r))
    }
}
