//! Open-loop attitude steering for 3DOF flight: the law that orients the body (and so the
//! thrust) at each instant, and the place an external guidance command is applied.
//!
//! Laws (MATS's standard attitude options): along the launch vertical; a pitch/yaw program
//! relative to the launch vertical and firing plane (pitch-over and rate steering as tables of
//! any variable); zero-lift turn (body x along the air-relative velocity: pitch and yaw angle of
//! attack held at zero, i.e. a gravity turn); along the inertial velocity; a local-vertical
//! hold (horizon scanner: fixed pitch above the local horizontal on an azimuth); an inertial
//! hold; constant body rates from a start attitude; and a commanded quaternion. This module
//! does not integrate anything: every law is a closed-form function of time and state.

use crate::vars::Var;
use crate::vehicle::Quantity;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// The launch frame of a vehicle: the geodetic vertical at the pad at T = 0 and the firing
/// plane, frozen in the integration frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchFrame {
    /// Launch vertical (unit, up), integration frame.
    pub up: Vector3<f64>,
    /// Horizontal unit vector along the firing azimuth, integration frame.
    pub downrange: Vector3<f64>,
}

impl LaunchFrame {
    /// Cross-range unit vector (up × downrange points left of the firing direction).
    pub fn crossrange(&self) -> Vector3<f64> {
        self.up.cross(&self.downrange)
    }

    /// A launch frame from a vertical and an azimuth direction (any vector not along `up`).
    pub fn new(up: Vector3<f64>, toward: Vector3<f64>) -> Self {
        let up = up.normalize();
        let h = toward - up * up.dot(&toward);
        let downrange = if h.norm() > 1e-12 { h.normalize() } else { up.cross(&Vector3::z()).normalize() };
        LaunchFrame { up, downrange }
    }
}

/// An attitude law.
#[derive(Debug, Clone, Default)]
pub enum Steering {
    /// Body x along the launch vertical, pitch plane on the firing azimuth.
    #[default]
    LaunchVertical,
    /// Body x at `pitch_deg` from the launch vertical toward downrange, rotated `yaw_deg` out of
    /// the firing plane (positive toward crossrange).
    PitchProgram {
        /// Pitch from vertical, deg.
        pitch_deg: Quantity,
        /// Yaw out of plane, deg.
        yaw_deg: Quantity,
    },
    /// Body x along the velocity relative to the air (zero angle of attack and sideslip).
    ZeroLift,
    /// Body x along the inertial velocity.
    InertialVelocity,
    /// Body x at `pitch_deg` above the local horizontal on azimuth `az_deg` (horizon hold).
    LocalHorizontal {
        /// Pitch above the local geocentric horizontal, deg.
        pitch_deg: Quantity,
        /// Azimuth clockwise from north, deg.
        az_deg: Quantity,
    },
    /// Keep the attitude the vehicle had at the start of the phase.
    InertialHold,
    /// Rotate at constant body rates (rad/s) from the attitude at the start of the law.
    BodyRates(Vector3<f64>),
    /// A fixed attitude, body → integration frame (an instantaneous reorientation, or a
    /// guidance command).
    Fixed(UnitQuaternion<f64>),
}

/// What a steering law needs at an instant.
pub struct SteeringInput<'a> {
    /// Time since the law took effect, s.
    pub dt_s: f64,
    /// Position, integration frame, m.
    pub r_m: &'a Vector3<f64>,
    /// Inertial velocity, m/s.
    pub v_m_s: &'a Vector3<f64>,
    /// Air-relative velocity, integration frame, m/s.
    pub v_air_m_s: &'a Vector3<f64>,
    /// The vehicle's launch frame.
    pub launch: &'a LaunchFrame,
    /// Attitude when the law took effect.
    pub start: &'a UnitQuaternion<f64>,
    /// The central body's spin axis (unit), integration frame.
    pub pole: &'a Vector3<f64>,
}

/// The attitude whose body x axis is `x` (unit), with body z in the plane of `x` and `-up`
/// (body z "down"), as an aircraft flying along `x` with wings level relative to `up`.
pub fn attitude_from_x(x: &Vector3<f64>, up: &Vector3<f64>, fallback_y: &Vector3<f64>) -> UnitQuaternion<f64> {
    let mut y = x.cross(up);
    if y.norm() < 1e-9 {
        y = *fallback_y;
    }
    let y = y.normalize();
    let z = x.cross(&y);
    let m = Matrix3::from_columns(&[*x, y, z]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

impl Steering {
    /// Attitude (body → integration frame) at an instant; `lookup` gives table arguments.
    pub fn attitude(&self, s: &SteeringInput, lookup: &mut impl FnMut(Var) -> f64) -> UnitQuaternion<f64> {
        let lf = s.launch;
        let along = |x: Vector3<f64>, up: &Vector3<f64>| {
            let n = x.norm();
            if n < 1e-9 {
                attitude_from_x(&lf.up, &lf.downrange, &lf.crossrange())
            } else {
                attitude_from_x(&(x / n), up, &lf.crossrange())
            }
        };
        match self {
            Steering::LaunchVertical => attitude_from_x(&lf.up, &-lf.downrange, &lf.crossrange()),
            Steering::PitchProgram { pitch_deg, yaw_deg } => {
                let th = pitch_deg.value(lookup).to_radians();
                let ps = yaw_deg.value(lookup).to_radians();
                let in_plane = lf.up * th.cos() + lf.downrange * th.sin();
                let x = in_plane * ps.cos() + lf.crossrange() * ps.sin();
                along(x, &lf.up)
            }
            Steering::ZeroLift => along(*s.v_air_m_s, &s.r_m.normalize()),
            Steering::InertialVelocity => along(*s.v_m_s, &s.r_m.normalize()),
            Steering::LocalHorizontal { pitch_deg, az_deg } => {
                let up = s.r_m.normalize();
                let east = s.pole.cross(&up);
                let east = if east.norm() > 1e-12 { east.normalize() } else { lf.crossrange() };
                let north = up.cross(&east);
                let th = pitch_deg.value(lookup).to_radians();
                let az = az_deg.value(lookup).to_radians();
                let horiz = north * az.cos() + east * az.sin();
                along(horiz * th.cos() + up * th.sin(), &up)
            }
            Steering::InertialHold => *s.start,
            Steering::BodyRates(w) => *s.start * UnitQuaternion::from_scaled_axis(w * s.dt_s),
            Steering::Fixed(q) => *q,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> LaunchFrame {
        LaunchFrame::new(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0))
    }

    fn input<'a>(
        lf: &'a LaunchFrame,
        r: &'a Vector3<f64>,
        v: &'a Vector3<f64>,
        q0: &'a UnitQuaternion<f64>,
    ) -> SteeringInput<'a> {
        static POLE: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);
        SteeringInput { dt_s: 2.0, r_m: r, v_m_s: v, v_air_m_s: v, launch: lf, start: q0, pole: &POLE }
    }

    /// Every law puts body x where its definition says, on cases with known answers.
    #[test]
    fn laws_point_body_x_as_defined() {
        let lf = frame();
        let r = Vector3::new(7.0e6, 0.0, 0.0);
        let v = Vector3::new(0.0, 3.0, 4.0);
        let q0 = UnitQuaternion::identity();
        let s = input(&lf, &r, &v, &q0);
        let x = |st: &Steering| st.attitude(&s, &mut |_| 0.0) * Vector3::x();
        assert!((x(&Steering::LaunchVertical) - lf.up).norm() < 1e-15);
        let p45 = Steering::PitchProgram { pitch_deg: Quantity::Constant(45.0), yaw_deg: Quantity::Constant(0.0) };
        let want = (lf.up + lf.downrange) / 2f64.sqrt();
        assert!((x(&p45) - want).norm() < 1e-15);
        let p90y90 = Steering::PitchProgram { pitch_deg: Quantity::Constant(90.0), yaw_deg: Quantity::Constant(90.0) };
        assert!((x(&p90y90) - lf.crossrange()).norm() < 1e-15);
        assert!((x(&Steering::ZeroLift) - v / 5.0).norm() < 1e-15);
        let lh = Steering::LocalHorizontal { pitch_deg: Quantity::Constant(0.0), az_deg: Quantity::Constant(90.0) };
        assert!((x(&lh) - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15, "east at the equator");
        let lh_up = Steering::LocalHorizontal { pitch_deg: Quantity::Constant(90.0), az_deg: Quantity::Constant(0.0) };
        assert!((x(&lh_up) - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
        // Constant rate about body z: after 2 s at 0.1 rad/s body x has turned 0.2 rad.
        let rates = Steering::BodyRates(Vector3::new(0.0, 0.0, 0.1));
        let got = x(&rates);
        assert!((got - Vector3::new(0.2f64.cos(), 0.2f64.sin(), 0.0)).norm() < 1e-15);
        assert_eq!(Steering::InertialHold.attitude(&s, &mut |_| 0.0), q0);
    }

    /// The attitude built from an x axis is a proper rotation with body z toward −up.
    #[test]
    fn attitude_from_x_is_proper() {
        let up = Vector3::new(0.0, 0.0, 1.0);
        let q = attitude_from_x(&Vector3::new(1.0, 0.0, 0.0), &up, &Vector3::y());
        let m = q.to_rotation_matrix();
        assert!((m.matrix().determinant() - 1.0).abs() < 1e-15);
        assert!((m * Vector3::z() + up).norm() < 1e-15);
    }
}
