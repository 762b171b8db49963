//! The attitude autopilot of a 6DOF phase: it turns a guidance attitude command (a quaternion
//! to hold, or body rates to follow) into a control moment about the c.g., so an external
//! flight computer can steer a rigid body the way it steers a 3DOF vehicle.
//!
//! The law is computed torque with the vehicle's own mass properties,
//! `M = I α + ω × (I ω) + İ ω` with `α = ωn² θ + 2 ζ ωn (ω_ref − ω)`, body axes, where `θ` is the
//! rotation vector (axis × angle, shortest way) from the current body axes to the reference
//! attitude. Without saturation and without other moments the error then obeys
//! `θ̈ + 2 ζ ωn θ̇ + ωn² θ = 0` exactly for a rotation about a fixed axis, whatever the
//! products of inertia; aerodynamic and thrust moments act on top as disturbances the loop
//! rejects. Each body component of `M` may be clamped to a limit (a reaction-control or
//! gimbal authority). The actuator is ideal: no delay, no propellant, no quantisation.

use crate::dynamics::rigid_body::MassProperties;
use nalgebra::{UnitQuaternion, Vector3};

/// Gains and authority of the autopilot, from `[vehicle.NAME.rigid_body.autopilot]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotConfig {
    /// Natural frequency ωn of the attitude loop, rad/s.
    pub bandwidth_rad_s: f64,
    /// Damping ratio ζ of the attitude loop.
    pub damping: f64,
    /// Largest control moment magnitude per body axis, N·m (`None`: unlimited).
    pub max_moment_body_nm: Option<Vector3<f64>>,
}

/// What the autopilot tracks, set by a guidance command and held until the next command or
/// the end of the phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AttitudeTarget {
    /// Hold this attitude, body → integration frame, at zero body rate.
    Attitude(UnitQuaternion<f64>),
    /// Follow body rates `omega_body_rad_s` from attitude `start` (body → integration frame) at
    /// time `t0_s`: the reference attitude is `start ⊗ exp(ω (t − t0) / 2)`.
    Rates {
        /// Attitude at the command, body → integration frame.
        start: UnitQuaternion<f64>,
        /// Simulation time of the command, s.
        t0_s: f64,
        /// Commanded body rates relative to inertial space, body axes, rad/s.
        omega_body_rad_s: Vector3<f64>,
    },
}

impl AttitudeTarget {
    /// Reference attitude (body → integration frame) and body rates (rad/s) at time `t_s`.
    #[inline]
    pub fn reference(&self, t_s: f64) -> (UnitQuaternion<f64>, Vector3<f64>) {
        match *self {
            AttitudeTarget::Attitude(q) => (q, Vector3::zeros()),
            AttitudeTarget::Rates { start, t0_s, omega_body_rad_s } => {
                (start * UnitQuaternion::from_scaled_axis(omega_body_rad_s * (t_s - t0_s)), omega_body_rad_s)
            }
        }
    }
}

/// The rotation vector (rad, body axes) that turns `attitude` into `reference`, the shorter way.
#[inline]
pub fn attitude_error_body_rad(attitude: &UnitQuaternion<f64>, reference: &UnitQuaternion<f64>) -> Vector3<f64> {
    let e = attitude.inverse() * reference;
    let e = if e.w < 0.0 { UnitQuaternion::new_unchecked(-e.into_inner()) } else { e };
    e.scaled_axis()
}

impl AutopilotConfig {
    /// The control moment about the c.g., body axes (N·m), at time `t_s` for attitude `q`
    /// (body → integration frame), body rates `omega` (rad/s, relative to inertial space) and
    /// mass properties `mp`, after the per-axis limits.
    #[inline]
    pub fn control_moment_body_nm(
        &self,
        target: &AttitudeTarget,
        t_s: f64,
        q: &UnitQuaternion<f64>,
        omega: &Vector3<f64>,
        mp: &MassProperties,
    ) -> Vector3<f64> {
        let (q_ref, omega_ref) = target.reference(t_s);
        let theta = attitude_error_body_rad(q, &q_ref);
        let wn = self.bandwidth_rad_s;
        let alpha = theta * (wn * wn) + (omega_ref - omega) * (2.0 * self.damping * wn);
        let inertia = mp.inertia_body_kg_m2();
        let m = inertia * alpha + omega.cross(&(inertia * omega)) + mp.inertia_rate_body_kg_m2_s() * omega;
        match self.max_moment_body_nm {
            None => m,
            Some(limit) => m.zip_map(&limit, |c, l| c.clamp(-l, l)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    #[test]
    fn error_is_the_rotation_from_body_to_reference_the_short_way() {
        let q = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        let axis = Vector3::new(1.0, 2.0, -2.0).normalize();
        for angle in [0.3, 2.5, -2.5] {
            let r = q * UnitQuaternion::from_scaled_axis(axis * angle);
            let e = attitude_error_body_rad(&q, &r);
            assert!((e - axis * angle).norm() < 1e-14, "angle {angle}: {e}");
            // The same attitude given by the negated quaternion gives the same error.
            let r_neg = UnitQuaternion::new_unchecked(-r.into_inner());
            assert!((attitude_error_body_rad(&q, &r_neg) - axis * angle).norm() < 1e-14);
        }
    }

    #[test]
    fn limits_clamp_each_body_axis() {
        let mp = MassProperties::new(100.0, Matrix3::from_diagonal(&Vector3::new(10.0, 20.0, 30.0)), Vector3::zeros())
            .expect("valid inertia");
        let ap = AutopilotConfig {
            bandwidth_rad_s: 2.0,
            damping: 0.7,
            max_moment_body_nm: Some(Vector3::new(1.0, 2.0, 3.0)),
        };
        let target = AttitudeTarget::Attitude(UnitQuaternion::from_scaled_axis(Vector3::new(1.0, -1.0, 1.0)));
        let m = ap.control_moment_body_nm(&target, 0.0, &UnitQuaternion::identity(), &Vector3::zeros(), &mp);
        assert_eq!(m, Vector3::new(1.0, -2.0, 3.0));
    }

    #[test]
    fn rate_reference_turns_at_the_commanded_rate() {
        let start = UnitQuaternion::from_euler_angles(0.4, 0.1, -0.7);
        let w = Vector3::new(0.02, -0.05, 0.1);
        let target = AttitudeTarget::Rates { start, t0_s: 10.0, omega_body_rad_s: w };
        let (q, rate) = target.reference(15.0);
        assert_eq!(rate, w);
        assert!((attitude_error_body_rad(&start, &q) - w * 5.0).norm() < 1e-15);
    }
}
