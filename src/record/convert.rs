//! Conversions from the engine's print points and events to the wire messages, shared by the
//! recorder and the ROS 2 publisher: time stamps, the state, odometry and `/tf` frames, the
//! event kinds, and the topic QoS.

use super::{Durability, History, Qos, RecordError, Reliability};
use crate::body::UniformRotation;
use crate::interface::builtin_interfaces::Time;
use crate::interface::geometry_msgs::{Quaternion, TransformStamped, Vector3 as WireVector3};
use crate::interface::mats_msgs::{PhaseEvent, VehicleState};
use crate::interface::nav_msgs::Odometry;
use crate::mission::run::PrintPoint;
use crate::mission::{Mission, PhaseEventKind};
use crate::vars::Derived;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use std::fmt::Write as _;

/// Namespace of the mats topics unless configured otherwise.
pub const DEFAULT_NAMESPACE: &str = "/mats";
/// `/tf` name of the central body's body-fixed frame (REP-105 `earth`).
pub const EARTH_FRAME: &str = "earth";
/// `/tf_static` name of the east-north-up frame at the first recorded state.
pub const LAUNCH_SITE_FRAME: &str = "launch_site";

/// QoS of `/clock`: best effort, volatile, keep last 1 (rclcpp `ClockQoS`).
pub const CLOCK_QOS: Qos =
    Qos { reliability: Reliability::BestEffort, durability: Durability::Volatile, history: History::KeepLast(1) };
/// QoS of state, odometry, guidance query and command: ROS 2's default profile.
pub const TELEMETRY_QOS: Qos =
    Qos { reliability: Reliability::Reliable, durability: Durability::Volatile, history: History::KeepLast(10) };
/// QoS of `/tf` (tf2_ros `DynamicBroadcasterQoS`).
pub const TF_QOS: Qos =
    Qos { reliability: Reliability::Reliable, durability: Durability::Volatile, history: History::KeepLast(100) };
/// QoS of `/tf_static` (tf2_ros `StaticBroadcasterQoS`).
pub const TF_STATIC_QOS: Qos =
    Qos { reliability: Reliability::Reliable, durability: Durability::TransientLocal, history: History::KeepLast(1) };
/// QoS of `<ns>/events`: late joiners get the recent events.
pub const EVENTS_QOS: Qos =
    Qos { reliability: Reliability::Reliable, durability: Durability::TransientLocal, history: History::KeepLast(100) };

/// Largest time a `builtin_interfaces/Time` stamp holds, s (i32 seconds).
const MAX_STAMP_S: f64 = i32::MAX as f64;

/// Simulation time `t_s` (s since T = 0) as a log time: ns since T = 0, rounded to the nearest
/// ns. Fails for negative, non-finite or too large times (beyond the i32 seconds of a stamp,
/// about 68 years).
pub fn sim_time_ns(t_s: f64) -> Result<u64, RecordError> {
    if !(0.0..=MAX_STAMP_S).contains(&t_s) {
        return Err(RecordError::SimTime { t_s });
    }
    Ok((t_s * 1e9).round() as u64)
}

/// The stamp of a log time (always fits: [`sim_time_ns`] bounds it).
pub(super) fn stamp(ns: u64) -> Time {
    let ns = i64::try_from(ns).expect("sim_time_ns bounds log times to i32 seconds");
    Time::from_nanos(ns).expect("sim_time_ns bounds log times to i32 seconds")
}

/// Attitude and rotational state of a vehicle at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Rotation body → integration frame.
    pub attitude: UnitQuaternion<f64>,
    /// Angular velocity of the body relative to the integration frame, rad/s, body axes.
    pub body_rates_rad_s: Vector3<f64>,
    /// Sensed (non-gravitational) specific force, m/s², body axes.
    pub sensed_accel_body_m_s2: Vector3<f64>,
}

/// The attitude state of a print point: the one place the recorder (and the ROS publisher) get
/// it from: the attitude (the steering law's in 3DOF, the integrated one in 6DOF), the body
/// rates (integrated in 6DOF; zero in 3DOF, whose attitude laws carry no rate state) and the
/// sensed acceleration of the sample.
pub fn body_state(d: &Derived) -> BodyState {
    BodyState {
        attitude: d.s.attitude,
        body_rates_rad_s: d.s.omega_body_rad_s,
        sensed_accel_body_m_s2: d.s.sensed_accel_body_m_s2,
    }
}

/// What a recorded state is made of: the numbers of one print point that the messages carry,
/// taken from [`Derived`] (and [`body_state`]) in the run loop's thread, so that building and
/// encoding the messages can happen on the recorder's own thread. Units and frames as in
/// [`crate::vars::Sample`] and [`Derived`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointSample {
    /// Time since T = 0, s.
    pub t_s: f64,
    /// Start of the active phase, s since T = 0.
    pub t_phase_start_s: f64,
    /// Position, m, integration frame.
    pub r_m: [f64; 3],
    /// Velocity, m/s, integration frame.
    pub v_m_s: [f64; 3],
    /// Mass, kg.
    pub mass_kg: f64,
    /// Geodetic latitude, rad.
    pub lat_rad: f64,
    /// Longitude, rad.
    pub lon_rad: f64,
    /// Height above the ellipsoid, m.
    pub alt_m: f64,
    /// Earth-relative velocity, m/s, local north-east-down.
    pub v_ned_m_s: [f64; 3],
    /// Mach number.
    pub mach: f64,
    /// Dynamic pressure ½ ρ V² with the true airspeed, Pa.
    pub dynamic_pressure_pa: f64,
    /// Attitude, body rates and sensed acceleration.
    pub body: BodyState,
}

impl PointSample {
    /// The sample of `d`.
    pub fn of(d: &Derived) -> Self {
        let s = &d.s;
        PointSample {
            t_s: s.t_s,
            t_phase_start_s: s.t_phase_start_s,
            r_m: xyz(&s.r_m),
            v_m_s: xyz(&s.v_m_s),
            mass_kg: s.mass_kg,
            lat_rad: d.geo.lat_rad,
            lon_rad: d.geo.lon_rad,
            alt_m: d.geo.alt_m,
            v_ned_m_s: xyz(&d.v_ned_m_s),
            mach: s.mach(),
            dynamic_pressure_pa: 0.5 * s.air.density_kg_m3 * s.airspeed_m_s * s.airspeed_m_s,
            body: body_state(d),
        }
    }
}

/// Wire quaternion (x, y, z, w) of a rotation.
pub fn wire_quaternion(q: &UnitQuaternion<f64>) -> Quaternion {
    let c = q.quaternion().coords; // nalgebra stores (i, j, k, w)
    Quaternion { x: c[0], y: c[1], z: c[2], w: c[3] }
}

pub(super) fn xyz(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

pub(super) fn wire_vec(v: &[f64; 3]) -> WireVector3 {
    WireVector3 { x: v[0], y: v[1], z: v[2] }
}

/// Replaces `out` with `s`, keeping its capacity (no allocation once warm).
pub(super) fn set_str(out: &mut String, s: &str) {
    if out != s {
        out.clear();
        out.push_str(s);
    }
}

/// A ROS 2 name token for `name`: letters, digits and `_` kept, anything else `_`, and `_`
/// before a leading digit (or for an empty name).
pub fn topic_token(name: &str) -> String {
    let mut t: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if t.is_empty() || t.starts_with(|c: char| c.is_ascii_digit()) {
        t.insert(0, '_');
    }
    t
}

/// Builds `mats_msgs/VehicleState` messages from print points, reusing one message.
#[derive(Debug, Clone)]
pub struct StateBuilder {
    frame_id: String,
    epoch: hifitime::Epoch,
    msg: VehicleState,
}

impl StateBuilder {
    /// A builder for `mission`: `header.frame_id` is the integration frame name, `epoch` is
    /// T = 0 + stamp in the mission epoch's time scale.
    pub fn new(mission: &Mission) -> Self {
        Self { frame_id: mission.frame.name().to_string(), epoch: mission.epoch, msg: VehicleState::default() }
    }

    /// The state of print point `p`, stamped with its sim time; see the `VehicleState.msg`
    /// fields for units and frames. Dynamic pressure is ½ ρ V² with the true airspeed.
    pub fn build(&mut self, p: &PrintPoint) -> Result<&VehicleState, RecordError> {
        self.fill(p.vehicle, p.phase, &PointSample::of(p.d))
    }

    /// [`build`](Self::build) from the parts of a print point.
    pub fn fill(&mut self, vehicle: &str, phase: u32, s: &PointSample) -> Result<&VehicleState, RecordError> {
        let ns = sim_time_ns(s.t_s)?;
        let m = &mut self.msg;
        m.header.stamp = stamp(ns);
        set_str(&mut m.header.frame_id, &self.frame_id);
        set_str(&mut m.vehicle, vehicle);
        m.phase = phase;
        m.time_since_phase_start_s = s.t_s - s.t_phase_start_s;
        m.epoch.clear();
        let at = self.epoch + hifitime::Duration::from_total_nanoseconds(i128::from(ns));
        write!(m.epoch, "{at}").expect("writing to a String cannot fail");
        m.position_m = s.r_m;
        m.velocity_m_s = s.v_m_s;
        m.attitude = wire_quaternion(&s.body.attitude);
        m.body_rates_rad_s = xyz(&s.body.body_rates_rad_s);
        m.mass_kg = s.mass_kg;
        m.latitude_deg = s.lat_rad.to_degrees();
        m.longitude_deg = s.lon_rad.to_degrees();
        m.altitude_m = s.alt_m;
        m.velocity_ned_m_s = s.v_ned_m_s;
        m.mach = s.mach;
        m.dynamic_pressure_pa = s.dynamic_pressure_pa;
        m.sensed_acceleration_body_m_s2 = xyz(&s.body.sensed_accel_body_m_s2);
        Ok(&self.msg)
    }

    /// The integration frame name used as `header.frame_id`.
    pub fn frame_id(&self) -> &str {
        &self.frame_id
    }

    /// The last message built.
    pub fn message(&self) -> &VehicleState {
        &self.msg
    }
}

/// The rotation body-fixed → integration frame at `t_s` (the pose of the central body's frame
/// in `mats_<frame>`): a turn of θ(t) about +z for the Earth, the body's own orientation (a
/// tilted pole, the Moon's librations) otherwise.
pub fn earth_orientation(rotation: &UniformRotation, t_s: f64) -> UnitQuaternion<f64> {
    match rotation.axes {
        crate::body::SpinAxes::FrameZ => UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rotation.angle_rad(t_s)),
        _ => {
            let body_to_frame = rotation.inertial_to_body(t_s).transpose();
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(body_to_frame))
        }
    }
}

/// Rotation east-north-up at (`lat_rad`, `lon_rad`) → body-fixed (columns: the east, north and
/// up unit vectors in body-fixed axes; up is the ellipsoid normal).
pub fn enu_orientation(lat_rad: f64, lon_rad: f64) -> UnitQuaternion<f64> {
    let (sp, cp) = lat_rad.sin_cos();
    let (sl, cl) = lon_rad.sin_cos();
    let east = Vector3::new(-sl, cl, 0.0);
    let north = Vector3::new(-sp * cl, -sp * sl, cp);
    let up = Vector3::new(cp * cl, cp * sl, sp);
    let m = Matrix3::from_columns(&[east, north, up]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

/// Writes the `nav_msgs/Odometry` of `s` into `out`: pose (position, body → inertial attitude)
/// in `inertial_frame`, twist in `child_frame` (the body frame, REP-105): the inertial velocity
/// and the body rates in body axes. Covariances are zero (the simulated state is exact).
pub fn fill_odometry(out: &mut Odometry, s: &VehicleState, inertial_frame: &str, child_frame: &str) {
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        s.attitude.w,
        s.attitude.x,
        s.attitude.y,
        s.attitude.z,
    ));
    let v_body = q.inverse_transform_vector(&Vector3::from(s.velocity_m_s));
    out.header.stamp = s.header.stamp;
    set_str(&mut out.header.frame_id, inertial_frame);
    set_str(&mut out.child_frame_id, child_frame);
    let [x, y, z] = s.position_m;
    out.pose.pose.position.x = x;
    out.pose.pose.position.y = y;
    out.pose.pose.position.z = z;
    out.pose.pose.orientation = s.attitude;
    out.twist.twist.linear = wire_vec(&xyz(&v_body));
    out.twist.twist.angular = wire_vec(&s.body_rates_rad_s);
}

pub(super) fn fill_transform(
    out: &mut TransformStamped,
    t: Time,
    parent: &str,
    child: &str,
    translation: &[f64; 3],
    rotation: Quaternion,
) {
    out.header.stamp = t;
    set_str(&mut out.header.frame_id, parent);
    set_str(&mut out.child_frame_id, child);
    out.transform.translation = wire_vec(translation);
    out.transform.rotation = rotation;
}

/// Wire kind of a phase event (see the module doc for the mapping).
pub fn event_kind(kind: PhaseEventKind) -> u8 {
    match kind {
        PhaseEventKind::PhaseStart => PhaseEvent::PHASE_START,
        PhaseEventKind::PhaseEnd => PhaseEvent::PHASE_END,
        PhaseEventKind::Jettison => PhaseEvent::JETTISON,
        PhaseEventKind::Separation => PhaseEvent::RUN_START,
        PhaseEventKind::RunEnd => PhaseEvent::RUN_END,
        PhaseEventKind::Interrupt => PhaseEvent::INTERRUPT,
        PhaseEventKind::Timeout => PhaseEvent::TIMEOUT,
        PhaseEventKind::CommandRejected => PhaseEvent::COMMAND_REJECTED,
        PhaseEventKind::Jump => PhaseEvent::JUMP,
    }
}

/// A real-time guidance application, as recorded by [`super::RecorderSink::record_applied`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Applied {
    /// Sequence number of the command applied (the query it answered).
    pub command_sequence: u64,
    /// Sequence number of the interrupt at which it was applied.
    pub interrupt_sequence: u64,
}

const APPLIED_PREFIX: &str = "guidance command ";
const APPLIED_MIDDLE: &str = " applied at interrupt ";

pub(super) fn applied_detail(command_sequence: u64, interrupt_sequence: u64) -> String {
    format!("{APPLIED_PREFIX}{command_sequence}{APPLIED_MIDDLE}{interrupt_sequence}")
}

/// The application recorded by [`super::RecorderSink::record_applied`] in `e`, if `e` is one.
pub fn applied_from_event(e: &PhaseEvent) -> Option<Applied> {
    if e.kind != PhaseEvent::INTERRUPT {
        return None;
    }
    let rest = e.detail.strip_prefix(APPLIED_PREFIX)?;
    let (c, i) = rest.split_once(APPLIED_MIDDLE)?;
    Some(Applied { command_sequence: c.parse().ok()?, interrupt_sequence: i.parse().ok()? })
}

#[cfg(test)]
mod orientation_tests {
    use super::*;
    use crate::body::CentralBody;

    /// The recorded pose of the body frame rotates body-fixed vectors exactly as the engine's
    /// own rotation does, for the Earth (about z) and for the Moon (librating IAU frame).
    #[test]
    fn body_frame_pose_matches_the_engine_rotation() {
        let earth = CentralBody::earth_wgs84();
        let mission = crate::deck::moon_test_mission();
        let r_bf = Vector3::new(1.2e6, -0.7e6, 0.9e6);
        for (rot, t) in [(earth.rotation, 3_600.0), (mission.body.rotation, 86_400.0 * 3.0)] {
            let via_pose = earth_orientation(&rot, t) * r_bf;
            let via_engine = rot.to_inertial(t, &r_bf);
            assert!((via_pose - via_engine).norm() < 1e-6, "{via_pose:?} vs {via_engine:?}");
        }
    }
}
