//! The variables compared between two recorded states: names, units, values and differences.

use crate::interface::mats_msgs::VehicleState;
use std::fmt;
use Variable as V;

/// A scalar compared between two states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Variable {
    /// Stamp, s since T = 0 (also the unit of event-time tolerances).
    Time,
    /// Phase number.
    Phase,
    /// Time since the phase started, s.
    PhaseTime,
    /// Position x, m, integration frame.
    X,
    /// Position y, m.
    Y,
    /// Position z, m.
    Z,
    /// |r_a − r_b|, m.
    Position,
    /// Velocity x, m/s, integration frame.
    Vx,
    /// Velocity y, m/s.
    Vy,
    /// Velocity z, m/s.
    Vz,
    /// |v_a − v_b|, m/s.
    Velocity,
    /// Attitude quaternion x.
    Qx,
    /// Attitude quaternion y.
    Qy,
    /// Attitude quaternion z.
    Qz,
    /// Attitude quaternion w.
    Qw,
    /// Angle of the rotation between the two attitudes, deg.
    Attitude,
    /// Body rate x, rad/s.
    Wx,
    /// Body rate y, rad/s.
    Wy,
    /// Body rate z, rad/s.
    Wz,
    /// Mass, kg.
    Mass,
    /// Geodetic latitude, deg.
    Lat,
    /// Longitude, deg (differences wrapped to ±180°).
    Lon,
    /// Altitude above the ellipsoid, m.
    Alt,
    /// Earth-relative velocity north, m/s.
    Vn,
    /// Earth-relative velocity east, m/s.
    Ve,
    /// Earth-relative velocity down, m/s.
    Vd,
    /// Mach number.
    Mach,
    /// Dynamic pressure, Pa.
    Q,
    /// Sensed acceleration x, m/s², body axes.
    Ax,
    /// Sensed acceleration y, m/s².
    Ay,
    /// Sensed acceleration z, m/s².
    Az,
    /// Number of states (for a divergence in length: `a`, `b` are the counts).
    Count,
}

/// Every field compared bit for bit by [`super::first_divergence`], in that order.
pub const STATE_FIELDS: [Variable; 28] = [
    V::Time,
    V::Phase,
    V::PhaseTime,
    V::X,
    V::Y,
    V::Z,
    V::Vx,
    V::Vy,
    V::Vz,
    V::Qx,
    V::Qy,
    V::Qz,
    V::Qw,
    V::Wx,
    V::Wy,
    V::Wz,
    V::Mass,
    V::Lat,
    V::Lon,
    V::Alt,
    V::Vn,
    V::Ve,
    V::Vd,
    V::Mach,
    V::Q,
    V::Ax,
    V::Ay,
    V::Az,
];

/// The variables `mats diff` reports, in that order.
pub const DIFF_VARIABLES: [Variable; 18] = [
    V::X,
    V::Y,
    V::Z,
    V::Position,
    V::Vx,
    V::Vy,
    V::Vz,
    V::Velocity,
    V::Mass,
    V::Lat,
    V::Lon,
    V::Alt,
    V::Vn,
    V::Ve,
    V::Vd,
    V::Mach,
    V::Q,
    V::Attitude,
];

impl Variable {
    /// Every variable.
    pub const ALL: [Variable; 32] = [
        V::Time,
        V::Phase,
        V::PhaseTime,
        V::X,
        V::Y,
        V::Z,
        V::Position,
        V::Vx,
        V::Vy,
        V::Vz,
        V::Velocity,
        V::Qx,
        V::Qy,
        V::Qz,
        V::Qw,
        V::Attitude,
        V::Wx,
        V::Wy,
        V::Wz,
        V::Mass,
        V::Lat,
        V::Lon,
        V::Alt,
        V::Vn,
        V::Ve,
        V::Vd,
        V::Mach,
        V::Q,
        V::Ax,
        V::Ay,
        V::Az,
        V::Count,
    ];

    /// Name (the `trajectory.csv` column where there is one), used by `--tol NAME=X`.
    pub fn name(self) -> &'static str {
        match self {
            V::Time => "t_s",
            V::Phase => "phase",
            V::PhaseTime => "t_phase_s",
            V::X => "x_m",
            V::Y => "y_m",
            V::Z => "z_m",
            V::Position => "position_m",
            V::Vx => "vx_m_s",
            V::Vy => "vy_m_s",
            V::Vz => "vz_m_s",
            V::Velocity => "velocity_m_s",
            V::Qx => "qx",
            V::Qy => "qy",
            V::Qz => "qz",
            V::Qw => "qw",
            V::Attitude => "attitude_deg",
            V::Wx => "wx_rad_s",
            V::Wy => "wy_rad_s",
            V::Wz => "wz_rad_s",
            V::Mass => "mass_kg",
            V::Lat => "lat_deg",
            V::Lon => "lon_deg",
            V::Alt => "alt_m",
            V::Vn => "vn_m_s",
            V::Ve => "ve_m_s",
            V::Vd => "vd_m_s",
            V::Mach => "mach",
            V::Q => "q_pa",
            V::Ax => "ax_body_m_s2",
            V::Ay => "ay_body_m_s2",
            V::Az => "az_body_m_s2",
            V::Count => "state_count",
        }
    }

    /// Unit of the variable ("1" for none).
    pub fn unit(self) -> &'static str {
        match self {
            V::Time | V::PhaseTime => "s",
            V::X | V::Y | V::Z | V::Position | V::Alt => "m",
            V::Vx | V::Vy | V::Vz | V::Velocity | V::Vn | V::Ve | V::Vd => "m/s",
            V::Attitude | V::Lat | V::Lon => "deg",
            V::Wx | V::Wy | V::Wz => "rad/s",
            V::Mass => "kg",
            V::Q => "Pa",
            V::Ax | V::Ay | V::Az => "m/s2",
            V::Phase | V::Qx | V::Qy | V::Qz | V::Qw | V::Mach | V::Count => "1",
        }
    }

    /// The variable named `name` (see [`name`](Self::name)).
    pub fn from_name(name: &str) -> Option<Variable> {
        Variable::ALL.iter().copied().find(|v| v.name() == name)
    }

    /// The value in `s`; for the difference norms (position, velocity, attitude) the norm of
    /// the vector (|r|, |v|) or the rotation angle from the identity, deg. NaN for `Count`.
    pub fn value(self, s: &VehicleState) -> f64 {
        let q = &s.attitude;
        match self {
            V::Time => s.header.stamp.to_nanos() as f64 * 1e-9,
            V::Phase => f64::from(s.phase),
            V::PhaseTime => s.time_since_phase_start_s,
            V::X => s.position_m[0],
            V::Y => s.position_m[1],
            V::Z => s.position_m[2],
            V::Position => norm(&s.position_m),
            V::Vx => s.velocity_m_s[0],
            V::Vy => s.velocity_m_s[1],
            V::Vz => s.velocity_m_s[2],
            V::Velocity => norm(&s.velocity_m_s),
            V::Qx => q.x,
            V::Qy => q.y,
            V::Qz => q.z,
            V::Qw => q.w,
            V::Attitude => 2.0 * norm(&[q.x, q.y, q.z]).atan2(q.w.abs()).to_degrees(),
            V::Wx => s.body_rates_rad_s[0],
            V::Wy => s.body_rates_rad_s[1],
            V::Wz => s.body_rates_rad_s[2],
            V::Mass => s.mass_kg,
            V::Lat => s.latitude_deg,
            V::Lon => s.longitude_deg,
            V::Alt => s.altitude_m,
            V::Vn => s.velocity_ned_m_s[0],
            V::Ve => s.velocity_ned_m_s[1],
            V::Vd => s.velocity_ned_m_s[2],
            V::Mach => s.mach,
            V::Q => s.dynamic_pressure_pa,
            V::Ax => s.sensed_acceleration_body_m_s2[0],
            V::Ay => s.sensed_acceleration_body_m_s2[1],
            V::Az => s.sensed_acceleration_body_m_s2[2],
            V::Count => f64::NAN,
        }
    }

    /// |a − b|: the norm of the vector difference for position and velocity, the angle of
    /// the relative rotation for the attitude (deg), the wrapped difference for longitude.
    pub fn difference(self, a: &VehicleState, b: &VehicleState) -> f64 {
        match self {
            V::Position => norm(&sub(&a.position_m, &b.position_m)),
            V::Velocity => norm(&sub(&a.velocity_m_s, &b.velocity_m_s)),
            V::Attitude => {
                let (p, q) = (&a.attitude, &b.attitude);
                if p == q {
                    return 0.0;
                }
                // Relative rotation p⁻¹ q, without normalising either (both are unit).
                let w = p.w * q.w + p.x * q.x + p.y * q.y + p.z * q.z;
                let x = p.w * q.x - p.x * q.w - p.y * q.z + p.z * q.y;
                let y = p.w * q.y + p.x * q.z - p.y * q.w - p.z * q.x;
                let z = p.w * q.z - p.x * q.y + p.y * q.x - p.z * q.w;
                2.0 * norm(&[x, y, z]).atan2(w.abs()).to_degrees()
            }
            V::Lon => {
                let d = (a.longitude_deg - b.longitude_deg).rem_euclid(360.0);
                if d > 180.0 {
                    360.0 - d
                } else {
                    d
                }
            }
            _ => (self.value(a) - self.value(b)).abs(),
        }
    }

    /// The bits compared by [`super::first_divergence`] (the f64 bits; the stamp as ns).
    pub(super) fn bits(self, s: &VehicleState) -> u64 {
        match self {
            V::Time => s.header.stamp.to_nanos() as u64,
            V::Phase => u64::from(s.phase),
            _ => self.value(s).to_bits(),
        }
    }
}

impl fmt::Display for Variable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
