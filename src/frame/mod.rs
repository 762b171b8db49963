//! Reference frames: the inertial frames a mission integrates in (mean equator and equinox of
//! B1950, J2000/ICRF axes, and "Greenwich at T0", the Earth-fixed axes frozen at the mission
//! epoch), the rotations between them, the uniformly rotating Earth the engine uses, the Moon's
//! body-fixed frame, and local North-East-Down axes.
//!
//! Rotations carry their from/to frames ([`Rotation`]) and refuse to be chained wrongly, so a
//! J2000 vector cannot be pushed through a B1950 rotation by accident.
//!
//! Geodetic ↔ Cartesian conversion on an ellipsoid is in [`geodetic`]. Not here: nutation, polar motion and
//! UT1−UTC models (the Earth rotates uniformly about the inertial Z axis; see [`earth`]), and
//! aberration/E-terms of FK4 catalogue positions (they do not apply to dynamical state vectors).

pub mod earth;
pub mod geodetic;
pub mod moon;
pub mod ned;
pub mod precession;

use std::fmt;

use hifitime::Epoch;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

pub use earth::{gmst82_at, gmst82_rad, EarthRotation, OMEGA_EARTH_GMST82_RAD_S, OMEGA_EARTH_WGS84_RAD_S};
pub use moon::MoonOrientation;
pub use ned::{ned_from_earth_fixed, ned_rotation};
pub use precession::{B1950Realisation, FK4_B1950_TO_J2000};

/// An inertial frame a mission can integrate in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InertialFrame {
    /// Earth-fixed (Greenwich) axes frozen at the mission epoch T0: X in the Greenwich meridian,
    /// Z along the mean pole of date at T0. The MATS-era choice for short flights.
    Greenwich,
    /// Mean equator and equinox of B1950.0. Realised by default as FK4 (see
    /// [`B1950Realisation`]), which is what 1950s–1980s state vectors are given in.
    #[serde(rename = "mean_of_1950")]
    MeanOf1950,
    /// Mean equator and equinox of J2000.0 (FK5), taken equal to the ICRF axes of the JPL
    /// ephemerides (they differ by ≈ 0.02″, below anything modelled here).
    J2000,
}

impl InertialFrame {
    /// The deck name ("greenwich", "mean_of_1950", "j2000").
    pub fn name(self) -> &'static str {
        match self {
            InertialFrame::Greenwich => "greenwich",
            InertialFrame::MeanOf1950 => "mean_of_1950",
            InertialFrame::J2000 => "j2000",
        }
    }
}

impl fmt::Display for InertialFrame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Any frame a [`Rotation`] can start or end in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum FrameId {
    /// One of the inertial frames.
    Inertial(InertialFrame),
    /// Mean-of-date equator and equinox (IAU 1976 precession) at some epoch; the epoch is the
    /// caller's to keep track of (used only as an intermediate).
    MeanOfDate,
    /// Earth-fixed, rotating with the Earth (X in the Greenwich meridian, Z the rotation axis).
    EarthFixed,
    /// Moon body-fixed (IAU 2009 mean-Earth/rotation-axis approximation, see [`moon`]).
    MoonFixed,
    /// Local North-East-Down at some geodetic point.
    LocalNed,
}

impl fmt::Display for FrameId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FrameId::Inertial(i) => write!(f, "{i}"),
            FrameId::MeanOfDate => f.write_str("mean_of_date"),
            FrameId::EarthFixed => f.write_str("earth_fixed"),
            FrameId::MoonFixed => f.write_str("moon_fixed"),
            FrameId::LocalNed => f.write_str("local_ned"),
        }
    }
}

/// Errors from frame construction and rotation chaining.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum FrameError {
    /// Two rotations chained where the first does not end in the frame the second starts from.
    #[error("cannot chain rotation {first_from} -> {first_to} with {second_from} -> {second_to}: {first_to} is not {second_from}")]
    ChainMismatch {
        /// Start of the first rotation.
        first_from: FrameId,
        /// End of the first rotation.
        first_to: FrameId,
        /// Start of the second rotation.
        second_from: FrameId,
        /// End of the second rotation.
        second_to: FrameId,
    },
    /// A vector in one frame given to a rotation that starts from another.
    #[error("vector is in {given} but the rotation goes {from} -> {to}")]
    WrongFrame {
        /// Frame of the vector.
        given: FrameId,
        /// Start of the rotation.
        from: FrameId,
        /// End of the rotation.
        to: FrameId,
    },
    /// A matrix that is not a proper rotation.
    #[error("matrix for {from} -> {to} is not a rotation: |M Mᵀ − I| = {orthogonality_error:.3e}, det = {det:.6}")]
    NotARotation {
        /// Start frame.
        from: FrameId,
        /// End frame.
        to: FrameId,
        /// Largest element of |M Mᵀ − I|.
        orthogonality_error: f64,
        /// Determinant.
        det: f64,
    },
    /// The Greenwich-at-T0 frame was used before its orientation at T0 was set.
    #[error("the greenwich frame is fixed at the mission epoch t0; set it (InertialFrames::with_greenwich_at) before converting to or from it")]
    GreenwichUndefined,
    /// A time conversion needed for the frame failed (e.g. GMST from a UTC before 1960).
    #[error("frame needs ut1 at the epoch: {0}")]
    Time(#[from] crate::time::TimeError),
    /// A number that must be finite was not.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
    },
}

/// A rotation of coordinate axes: `v_to = m · v_from`. Carries the frames so chains are checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    from: FrameId,
    to: FrameId,
    m: Matrix3<f64>,
}

impl Rotation {
    /// A rotation from `from` to `to` with matrix `m` (v_to = m v_from); refuses a matrix that is
    /// not orthonormal with determinant +1 to 1e-9.
    pub fn new(from: FrameId, to: FrameId, m: Matrix3<f64>) -> Result<Self, FrameError> {
        let err = (m * m.transpose() - Matrix3::identity()).abs().max();
        let det = m.determinant();
        if !(err <= 1e-9 && (det - 1.0).abs() <= 1e-9) {
            return Err(FrameError::NotARotation { from, to, orthogonality_error: err, det });
        }
        Ok(Self { from, to, m })
    }

    /// Builds from a matrix known to be a rotation (computed here from angles).
    pub(crate) fn from_trusted(from: FrameId, to: FrameId, m: Matrix3<f64>) -> Self {
        Self { from, to, m }
    }

    /// The identity rotation of `frame`.
    pub fn identity(frame: FrameId) -> Self {
        Self::from_trusted(frame, frame, Matrix3::identity())
    }

    /// Frame the rotation takes vectors from.
    pub fn from(&self) -> FrameId {
        self.from
    }

    /// Frame the rotation takes vectors to.
    pub fn to(&self) -> FrameId {
        self.to
    }

    /// The matrix M with v_to = M v_from.
    pub fn matrix(&self) -> &Matrix3<f64> {
        &self.m
    }

    /// The reverse rotation (to → from).
    pub fn inverse(&self) -> Self {
        Self::from_trusted(self.to, self.from, self.m.transpose())
    }

    /// `self` (A → B) followed by `next` (B → C), giving A → C; errors if `next` does not start
    /// where `self` ends.
    pub fn then(&self, next: &Rotation) -> Result<Self, FrameError> {
        if self.to != next.from {
            return Err(FrameError::ChainMismatch {
                first_from: self.from,
                first_to: self.to,
                second_from: next.from,
                second_to: next.to,
            });
        }
        Ok(Self::from_trusted(self.from, next.to, next.m * self.m))
    }

    /// Rotates `v` given in `frame` into `self.to()`; errors if `frame` is not `self.from()`.
    pub fn apply_in(&self, frame: FrameId, v: &Vector3<f64>) -> Result<Vector3<f64>, FrameError> {
        if frame != self.from {
            return Err(FrameError::WrongFrame { given: frame, from: self.from, to: self.to });
        }
        Ok(self.m * v)
    }

    /// Rotates `v`, which the caller asserts is in `self.from()`.
    pub fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.m * v
    }
}

/// Passive rotation about X by `a` rad (axes turn by +a; ERFA `eraRx`).
pub fn r1(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Passive rotation about Y by `a` rad (ERFA `eraRy`).
pub fn r2(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Passive rotation about Z by `a` rad (ERFA `eraRz`).
pub fn r3(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Derivative of [`r3`] with respect to its angle.
pub fn r3_dot(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(-s, c, 0.0, -c, -s, 0.0, 0.0, 0.0, 0.0)
}

/// Conversions between the inertial frames of one mission: the B1950 realisation and, once set,
/// the orientation of the Greenwich-at-T0 frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertialFrames {
    b1950: B1950Realisation,
    /// J2000 → Greenwich at T0, if set.
    greenwich_from_j2000: Option<Matrix3<f64>>,
}

impl InertialFrames {
    /// Conversions with the given B1950 realisation (default FK4) and no Greenwich frame yet.
    pub fn new(b1950: B1950Realisation) -> Self {
        Self { b1950, greenwich_from_j2000: None }
    }

    /// Fixes the Greenwich frame at epoch `t0`: J2000 → Greenwich = R3(GMST82) · P_IAU1976(t0),
    /// with UT1 = UTC + `dut1_s`. Nutation is neglected (≤ 20″ in the equinox and the pole).
    pub fn with_greenwich_at(mut self, t0: &Epoch, dut1_s: f64) -> Result<Self, FrameError> {
        let gmst = gmst82_at(t0, dut1_s)?;
        let (t1, t2) = crate::time::jd_tt(t0);
        let p = precession::pmat76(t1, t2);
        self.greenwich_from_j2000 = Some(r3(gmst) * p);
        Ok(self)
    }

    /// Sets the Greenwich frame from a given J2000 → Greenwich rotation.
    pub fn with_greenwich_from_j2000(mut self, rot: &Rotation) -> Result<Self, FrameError> {
        let want = (FrameId::Inertial(InertialFrame::J2000), FrameId::Inertial(InertialFrame::Greenwich));
        if (rot.from, rot.to) != want {
            return Err(FrameError::ChainMismatch {
                first_from: want.0,
                first_to: want.1,
                second_from: rot.from,
                second_to: rot.to,
            });
        }
        self.greenwich_from_j2000 = Some(rot.m);
        Ok(self)
    }

    /// The B1950 realisation in use.
    pub fn b1950(&self) -> B1950Realisation {
        self.b1950
    }

    fn j2000_to(&self, to: InertialFrame) -> Result<Matrix3<f64>, FrameError> {
        match to {
            InertialFrame::J2000 => Ok(Matrix3::identity()),
            InertialFrame::MeanOf1950 => Ok(self.b1950.j2000_to_b1950()),
            InertialFrame::Greenwich => self.greenwich_from_j2000.ok_or(FrameError::GreenwichUndefined),
        }
    }

    /// The rotation `from` → `to` between two inertial frames.
    pub fn rotation(&self, from: InertialFrame, to: InertialFrame) -> Result<Rotation, FrameError> {
        let m = if from == to { Matrix3::identity() } else { self.j2000_to(to)? * self.j2000_to(from)?.transpose() };
        Ok(Rotation::from_trusted(FrameId::Inertial(from), FrameId::Inertial(to), m))
    }
}

impl Default for InertialFrames {
    fn default() -> Self {
        Self::new(B1950Realisation::default())
    }
}

#[cfg(test)]
mod tests;
