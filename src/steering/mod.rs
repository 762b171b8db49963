//! Open-loop attitude steering for 3DOF flight: the law that orients the body (and so the
//! thrust) at each instant, and the place an external guidance command is applied.
//!
//! Laws (MATS's standard attitude options): along the launch vertical; analytic orientations
//! (pitch, yaw and roll relative to the launch vertical and firing plane, the local vertical,
//! or the instantaneous orbit plane, each angle a constant or a table of any variable);
//! zero-lift turn (body x along the air-relative velocity: pitch and yaw angle of attack held at
//! zero, i.e. a gravity turn); along the inertial velocity; an inertial hold; constant body
//! rates from a start attitude; rate steering with pitch/yaw/roll rates from tables; and a
//! commanded quaternion. Attitude initialisation at a phase start ([`AttitudeInit`]): along the
//! launch vertical, along the inertial or body-relative velocity, or from given direction
//! cosines.
//!
//! Every law but [`Steering::RateTables`] is a closed-form function of time and state. Rate
//! tables are integrated by the dynamics: it carries the attitude quaternion in the state,
//! takes its derivative from [`Steering::body_rates_rad_s`], and hands the integrated attitude
//! back in [`SteeringInput::integrated`].

use crate::vars::Var;
use crate::vehicle::Quantity;
use nalgebra::{Matrix3, Rotation3, Unit, UnitQuaternion, Vector3};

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
    /// the firing plane (positive toward crossrange), then rolled `roll_deg` about body x.
    PitchProgram {
        /// Pitch from vertical, deg.
        pitch_deg: Quantity,
        /// Yaw out of plane, deg.
        yaw_deg: Quantity,
        /// Roll about body x from wings level (body z in the plane of x and −up), deg.
        roll_deg: Quantity,
    },
    /// Body x along the velocity relative to the air (zero angle of attack and sideslip).
    ZeroLift,
    /// Body x along the inertial velocity.
    InertialVelocity,
    /// Body x at `pitch_deg` above the local horizontal on azimuth `az_deg` (horizon hold),
    /// rolled `roll_deg` about body x.
    LocalHorizontal {
        /// Pitch above the local geocentric horizontal, deg.
        pitch_deg: Quantity,
        /// Azimuth clockwise from north, deg.
        az_deg: Quantity,
        /// Roll about body x from wings level, deg.
        roll_deg: Quantity,
    },
    /// Relative to the instantaneous orbit plane (of r and the inertial v): body x at `pitch_deg`
    /// above the in-plane local horizontal (the horizontal direction of motion, ĥ × r̂), rotated
    /// `yaw_deg` out of the plane toward the orbit normal ĥ = r × v / |r × v|, rolled `roll_deg`
    /// about body x. Pitch = yaw = 0 points body x along the horizontal in-plane direction.
    OrbitPlane {
        /// Pitch above the in-plane horizontal, deg.
        pitch_deg: Quantity,
        /// Yaw toward the orbit normal, deg.
        yaw_deg: Quantity,
        /// Roll about body x from wings level relative to r̂, deg.
        roll_deg: Quantity,
    },
    /// Rate steering: body rates `[p, q, r]` (deg/s, each a constant or a table of any
    /// variable) integrated into the attitude from the attitude when the law took effect.
    RateTables {
        /// Roll, pitch and yaw rates about body x, y, z, deg/s.
        rates_deg_s: Box<[Quantity; 3]>,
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
    /// The attitude integrated by the dynamics, for [`Steering::RateTables`] (`None`: not
    /// integrated; that law then holds `start`).
    pub integrated: Option<&'a UnitQuaternion<f64>>,
}

/// How the attitude is set at a phase start, before its law takes effect (MATS's attitude
/// initialisation options). Laws that start from an attitude (inertial hold, body rates, rate
/// tables) start from this one.
#[derive(Debug, Clone, PartialEq)]
pub enum AttitudeInit {
    /// Body x along the launch vertical, pitch plane on the firing azimuth.
    LaunchVertical,
    /// Body x along the inertial velocity, wings level relative to the radial direction.
    InertialVelocity,
    /// Body x along the velocity relative to the rotating body, wings level.
    RelativeVelocity,
    /// Given direction cosines, body → integration frame.
    BodyAxes(UnitQuaternion<f64>),
}

impl AttitudeInit {
    /// The attitude (body → integration frame) at position `r_m` with inertial velocity
    /// `v_m_s` and body-relative velocity `v_rel_m_s` (integration frame).
    pub fn attitude(
        &self,
        launch: &LaunchFrame,
        r_m: &Vector3<f64>,
        v_m_s: &Vector3<f64>,
        v_rel_m_s: &Vector3<f64>,
    ) -> UnitQuaternion<f64> {
        let along = |x: &Vector3<f64>| {
            if x.norm() < 1e-9 {
                launch_vertical(launch)
            } else {
                attitude_from_x(&x.normalize(), &r_m.normalize(), &launch.crossrange())
            }
        };
        match self {
            AttitudeInit::LaunchVertical => launch_vertical(launch),
            AttitudeInit::InertialVelocity => along(v_m_s),
            AttitudeInit::RelativeVelocity => along(v_rel_m_s),
            AttitudeInit::BodyAxes(q) => *q,
        }
    }
}

/// Why given direction cosines are not an attitude.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DcmError {
    /// An entry is NaN or infinite.
    #[error("direction cosine row {row}, column {col} is {value}, not finite")]
    NotFinite {
        /// Row (body axis 0–2).
        row: usize,
        /// Column (frame axis 0–2).
        col: usize,
        /// The value.
        value: f64,
    },
    /// The rows are not orthonormal.
    #[error(
        "direction cosines are not orthonormal: largest |C·Cᵀ − I| entry is {deviation:.3e} (tolerance {tol:.0e})"
    )]
    NotOrthonormal {
        /// max |C·Cᵀ − I|.
        deviation: f64,
        /// The tolerance.
        tol: f64,
    },
    /// A reflection, not a rotation.
    #[error("direction cosines have determinant {det:.9}, not +1: the body axes are left-handed (a reflection)")]
    Reflection {
        /// The determinant.
        det: f64,
    },
}

/// Largest accepted |C·Cᵀ − I| entry for given direction cosines (about 8 significant digits).
pub const DCM_ORTHONORMAL_TOL: f64 = 1e-8;

/// The attitude (body → integration frame) from direction cosines whose rows are the body x,
/// y and z axes as unit vectors in the integration frame. The matrix must be orthonormal to
/// [`DCM_ORTHONORMAL_TOL`] with determinant +1; the result is the nearest rotation.
pub fn attitude_from_body_axes(rows: &[[f64; 3]; 3]) -> Result<UnitQuaternion<f64>, DcmError> {
    for (row, r) in rows.iter().enumerate() {
        for (col, &value) in r.iter().enumerate() {
            if !value.is_finite() {
                return Err(DcmError::NotFinite { row, col, value });
            }
        }
    }
    let c = Matrix3::from_fn(|i, j| rows[i][j]);
    let deviation = (c * c.transpose() - Matrix3::identity()).abs().max();
    let det = c.determinant();
    if det < 0.0 {
        return Err(DcmError::Reflection { det });
    }
    if deviation > DCM_ORTHONORMAL_TOL {
        return Err(DcmError::NotOrthonormal { deviation, tol: DCM_ORTHONORMAL_TOL });
    }
    // Body → frame is Cᵀ (its columns are the body axes in frame coordinates).
    Ok(UnitQuaternion::from_matrix(&c.transpose()))
}

/// Body x up the launch vertical, body z toward downrange (the pitch plane on the azimuth).
fn launch_vertical(lf: &LaunchFrame) -> UnitQuaternion<f64> {
    attitude_from_x(&lf.up, &-lf.downrange, &lf.crossrange())
}

/// `q` rolled by `roll_rad` about its body x axis (right-handed: positive takes body y toward
/// body z, right wing down).
fn rolled(q: UnitQuaternion<f64>, roll_rad: f64) -> UnitQuaternion<f64> {
    if roll_rad == 0.0 {
        q
    } else {
        q * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll_rad)
    }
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
        // Where x is along `up` the wings fall back to the right of the firing direction
        // (−crossrange), as they are for x slightly downrange of vertical: no roll flip.
        let along = |x: Vector3<f64>, up: &Vector3<f64>| {
            let n = x.norm();
            if n < 1e-9 {
                launch_vertical(lf)
            } else {
                attitude_from_x(&(x / n), up, &-lf.crossrange())
            }
        };
        match self {
            Steering::LaunchVertical => launch_vertical(lf),
            Steering::PitchProgram { pitch_deg, yaw_deg, roll_deg } => {
                let th = pitch_deg.value(lookup).to_radians();
                let ps = yaw_deg.value(lookup).to_radians();
                let in_plane = lf.up * th.cos() + lf.downrange * th.sin();
                let x = in_plane * ps.cos() + lf.crossrange() * ps.sin();
                rolled(along(x, &lf.up), roll_deg.value(lookup).to_radians())
            }
            Steering::ZeroLift => along(*s.v_air_m_s, &s.r_m.normalize()),
            Steering::InertialVelocity => along(*s.v_m_s, &s.r_m.normalize()),
            Steering::LocalHorizontal { pitch_deg, az_deg, roll_deg } => {
                let up = s.r_m.normalize();
                let east = s.pole.cross(&up);
                let east = if east.norm() > 1e-12 { east.normalize() } else { lf.crossrange() };
                let north = up.cross(&east);
                let th = pitch_deg.value(lookup).to_radians();
                let az = az_deg.value(lookup).to_radians();
                let horiz = north * az.cos() + east * az.sin();
                rolled(along(horiz * th.cos() + up * th.sin(), &up), roll_deg.value(lookup).to_radians())
            }
            Steering::OrbitPlane { pitch_deg, yaw_deg, roll_deg } => {
                let up = s.r_m.normalize();
                let h = s.r_m.cross(s.v_m_s);
                // Radial motion has no orbit plane: take the launch frame's crossrange as normal.
                let h = if h.norm() > 1e-9 * s.r_m.norm() * s.v_m_s.norm().max(1.0) { h } else { lf.crossrange() };
                let normal = (h - up * up.dot(&h)).normalize();
                let horiz = normal.cross(&up);
                let th = pitch_deg.value(lookup).to_radians();
                let ps = yaw_deg.value(lookup).to_radians();
                let x = (horiz * th.cos() + up * th.sin()) * ps.cos() + normal * ps.sin();
                rolled(along(x, &up), roll_deg.value(lookup).to_radians())
            }
            Steering::RateTables { .. } => *s.integrated.unwrap_or(s.start),
            Steering::InertialHold => *s.start,
            Steering::BodyRates(w) => *s.start * UnitQuaternion::from_scaled_axis(w * s.dt_s),
            Steering::Fixed(q) => *q,
        }
    }

    /// Body rates (rad/s, body axes) the dynamics integrates into the attitude, for laws whose
    /// attitude is integrated ([`Steering::RateTables`]); `None` for closed-form laws.
    #[inline]
    pub fn body_rates_rad_s(&self, lookup: &mut impl FnMut(Var) -> f64) -> Option<Vector3<f64>> {
        match self {
            Steering::RateTables { rates_deg_s } => {
                let [p, q, r] = &**rates_deg_s;
                Some(Vector3::new(p.value(lookup), q.value(lookup), r.value(lookup)).map(f64::to_radians))
            }
            _ => None,
        }
    }

    /// Whether the dynamics must carry the attitude in the state for this law.
    pub fn integrates_attitude(&self) -> bool {
        matches!(self, Steering::RateTables { .. })
    }
}

/// Attitude quaternion rate q̇ = ½ q ⊗ (0, ω) for body rates `omega_body_rad_s`, with
/// `q = [w, x, y, z]` (body → integration frame, need not be unit).
#[inline]
pub fn quaternion_rate(q: &[f64; 4], omega_body_rad_s: &Vector3<f64>) -> [f64; 4] {
    let [w, x, y, z] = *q;
    let (p, qq, r) = (omega_body_rad_s.x, omega_body_rad_s.y, omega_body_rad_s.z);
    [
        0.5 * (-x * p - y * qq - z * r),
        0.5 * (w * p + y * r - z * qq),
        0.5 * (w * qq + z * p - x * r),
        0.5 * (w * r + x * qq - y * p),
    ]
}

/// The unit quaternion of the (possibly unnormalised) components `[w, x, y, z]`; the
/// identity if they are all zero.
#[inline]
pub fn unit_from_components(q: &[f64; 4]) -> UnitQuaternion<f64> {
    let raw = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
    if raw.norm() > 0.0 {
        Unit::new_normalize(raw)
    } else {
        UnitQuaternion::identity()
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
        SteeringInput {
            dt_s: 2.0,
            r_m: r,
            v_m_s: v,
            v_air_m_s: v,
            launch: lf,
            start: q0,
            pole: &POLE,
            integrated: None,
        }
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
        let c = Quantity::Constant;
        let p45 = Steering::PitchProgram { pitch_deg: c(45.0), yaw_deg: c(0.0), roll_deg: c(0.0) };
        let want = (lf.up + lf.downrange) / 2f64.sqrt();
        assert!((x(&p45) - want).norm() < 1e-15);
        let p90y90 = Steering::PitchProgram { pitch_deg: c(90.0), yaw_deg: c(90.0), roll_deg: c(0.0) };
        assert!((x(&p90y90) - lf.crossrange()).norm() < 1e-15);
        assert!((x(&Steering::ZeroLift) - v / 5.0).norm() < 1e-15);
        let lh = Steering::LocalHorizontal { pitch_deg: c(0.0), az_deg: c(90.0), roll_deg: c(0.0) };
        assert!((x(&lh) - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15, "east at the equator");
        let lh_up = Steering::LocalHorizontal { pitch_deg: c(90.0), az_deg: c(0.0), roll_deg: c(0.0) };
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

    /// Orbit-plane orientation on a case with a known answer: r along x, v = (0, 3, 4) m/s
    /// (perpendicular to r) so the orbit normal is (0, −0.8, 0.6) and the in-plane horizontal
    /// is v/|v|; then a velocity with a radial part, whose horizontal is its tangential part.
    #[test]
    fn orbit_plane_angles_against_hand_geometry() {
        let lf = frame();
        let c = Quantity::Constant;
        let q0 = UnitQuaternion::identity();
        let r = Vector3::new(7.0e6, 0.0, 0.0);
        let op = |p: f64, y: f64, roll: f64| Steering::OrbitPlane { pitch_deg: c(p), yaw_deg: c(y), roll_deg: c(roll) };
        let v = Vector3::new(0.0, 3.0, 4.0);
        let s = input(&lf, &r, &v, &q0);
        let att = |st: &Steering| st.attitude(&s, &mut |_| 0.0);
        let normal = Vector3::new(0.0, -0.8, 0.6);
        assert!((att(&op(0.0, 0.0, 0.0)) * Vector3::x() - v / 5.0).norm() < 1e-15);
        assert!((att(&op(90.0, 0.0, 0.0)) * Vector3::x() - Vector3::x()).norm() < 1e-15);
        assert!((att(&op(0.0, 90.0, 0.0)) * Vector3::x() - normal).norm() < 1e-15);
        let x30 = att(&op(30.0, 0.0, 0.0)) * Vector3::x();
        assert!((x30 - (v / 5.0 * 30f64.to_radians().cos() + Vector3::x() * 0.5)).norm() < 1e-15);
        // Pitch 0 wings level: body y along −normal (right of the motion), body z down (−r̂).
        let q = att(&op(0.0, 0.0, 0.0));
        assert!((q * Vector3::y() + normal).norm() < 1e-15);
        assert!((q * Vector3::z() + Vector3::x()).norm() < 1e-15);
        // Roll 90: the right wing goes down, body y along −r̂; body x unchanged.
        let q = att(&op(0.0, 0.0, 90.0));
        assert!((q * Vector3::x() - v / 5.0).norm() < 1e-15);
        assert!((q * Vector3::y() + Vector3::x()).norm() < 1e-15);
        let v_climb = Vector3::new(2.0, 3.0, 4.0);
        let s = input(&lf, &r, &v_climb, &q0);
        let x = op(0.0, 0.0, 0.0).attitude(&s, &mut |_| 0.0) * Vector3::x();
        assert!((x - v / 5.0).norm() < 1e-15, "horizontal part of the climbing velocity");
    }

    /// A pitch program at exactly 0 deg has the wings of a pitch just above 0 (no roll flip),
    /// and of the launch-vertical attitude.
    #[test]
    fn pitch_program_continuous_through_vertical() {
        let lf = frame();
        let c = Quantity::Constant;
        let (r, v, q0) = (Vector3::new(7.0e6, 0.0, 0.0), Vector3::zeros(), UnitQuaternion::identity());
        let s = input(&lf, &r, &v, &q0);
        let pp = |p: f64| Steering::PitchProgram { pitch_deg: c(p), yaw_deg: c(0.0), roll_deg: c(0.0) };
        let a0 = pp(0.0).attitude(&s, &mut |_| 0.0);
        let a1 = pp(1e-6).attitude(&s, &mut |_| 0.0);
        assert!(a0.angle_to(&a1) < 1e-7, "{}", a0.angle_to(&a1));
        assert!(a0.angle_to(&Steering::LaunchVertical.attitude(&s, &mut |_| 0.0)) < 1e-15);
    }

    /// Direction cosines: a proper rotation comes back exactly; a non-orthonormal matrix and a
    /// reflection are rejected with the number that fails.
    #[test]
    fn body_axes_validated_as_rotation() {
        let (s, c) = 0.3f64.sin_cos();
        let rows = [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]];
        let q = attitude_from_body_axes(&rows).unwrap();
        for (i, row) in rows.iter().enumerate() {
            let axis = q * Vector3::ith(i, 1.0);
            assert!((axis - Vector3::from(*row)).norm() < 1e-15, "body axis {i}: {axis:?}");
        }
        let skew = [[1.0, 0.01, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let e = attitude_from_body_axes(&skew).unwrap_err();
        assert!(matches!(e, DcmError::NotOrthonormal { deviation, .. } if (deviation - 0.01).abs() < 1e-12), "{e}");
        let mirror = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
        let e = attitude_from_body_axes(&mirror).unwrap_err();
        assert_eq!(e, DcmError::Reflection { det: -1.0 });
        assert!(e.to_string().contains("determinant -1.000000000"), "{e}");
        let nan = [[f64::NAN, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(matches!(attitude_from_body_axes(&nan), Err(DcmError::NotFinite { row: 0, col: 0, .. })));
    }

    /// Attitude initialisation: velocity alignments put body x along the velocity they name.
    #[test]
    fn attitude_init_alignments() {
        let lf = frame();
        let r = Vector3::new(7.0e6, 0.0, 0.0);
        let v = Vector3::new(0.0, 3.0, 4.0);
        let v_rel = Vector3::new(1.0, 0.0, 0.0);
        let x = |a: AttitudeInit| a.attitude(&lf, &r, &v, &v_rel) * Vector3::x();
        assert!((x(AttitudeInit::InertialVelocity) - v / 5.0).norm() < 1e-15);
        assert!((x(AttitudeInit::RelativeVelocity) - v_rel).norm() < 1e-15);
        assert!((x(AttitudeInit::LaunchVertical) - lf.up).norm() < 1e-15);
    }

    /// The quaternion rate is ½ q ⊗ (0, ω): for q = identity it is (0, ω/2), and it is
    /// orthogonal to q (|q| is preserved by the exact flow).
    #[test]
    fn quaternion_rate_identities() {
        let w = Vector3::new(0.1, -0.2, 0.3);
        assert_eq!(quaternion_rate(&[1.0, 0.0, 0.0, 0.0], &w), [0.0, 0.05, -0.1, 0.15]);
        let q = UnitQuaternion::from_euler_angles(0.3, -0.5, 1.1);
        let c = [q.w, q.i, q.j, q.k];
        let d = quaternion_rate(&c, &w);
        let dot: f64 = c.iter().zip(&d).map(|(a, b)| a * b).sum();
        assert!(dot.abs() < 1e-16, "{dot}");
        // Finite-difference check against the closed-form rotation q·exp(ω t).
        let h = 1e-6;
        let q1 = q * UnitQuaternion::from_scaled_axis(w * h);
        let fd = [(q1.w - q.w) / h, (q1.i - q.i) / h, (q1.j - q.j) / h, (q1.k - q.k) / h];
        for k in 0..4 {
            assert!((fd[k] - d[k]).abs() < 1e-6, "component {k}: {} vs {}", fd[k], d[k]);
        }
    }
}
