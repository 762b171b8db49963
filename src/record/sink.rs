//! [`RecorderSink`]: the run loop's [`Sink`] that records a run to MCAP, topic by topic as the
//! ROS 2 node publishes it, and the conversions from the engine's print points and events to
//! the wire messages.
//!
//! # Topics (the ROS 2 contract; QoS as the `ros` module offers them)
//! | topic | type | QoS | written |
//! |---|---|---|---|
//! | `/clock` | `rosgraph_msgs/Clock` | best effort, volatile, keep last 1 | at every print point or event whose time is later than the last clock written (so `/clock` never runs backwards when a separated vehicle is flown after its parent) |
//! | `<ns>/<vehicle>/state` | `mats_msgs/VehicleState` | reliable, volatile, keep last 10 | every print point |
//! | `<ns>/<vehicle>/odom` | `nav_msgs/Odometry` | reliable, volatile, keep last 10 | every print point |
//! | `/tf` | `tf2_msgs/TFMessage` | reliable, volatile, keep last 100 | every print point: `mats_<frame>` → `<vehicle>/base_link` and `mats_<frame>` → `earth` |
//! | `/tf_static` | `tf2_msgs/TFMessage` | reliable, transient local, keep last 1 | once, at the first print point: `earth` → `launch_site` |
//! | `<ns>/events` | `mats_msgs/PhaseEvent` | reliable, transient local, keep last 100 | every phase event, plus `RUN_START`/`ERROR` (below) |
//! | `<ns>/<vehicle>/guidance/query` | `mats_msgs/GuidanceQuery` | reliable, volatile, keep last 10 | [`RecorderSink::record_query`] |
//! | `<ns>/<vehicle>/guidance/command` | `mats_msgs/GuidanceCommand` | reliable, volatile, keep last 10 | [`RecorderSink::record_command`] |
//!
//! `<vehicle>` in a topic is the deck name with every character other than a letter, digit or
//! `_` replaced by `_` (and `_` put before a leading digit), as ROS 2 names require; the
//! `vehicle` fields keep the deck name.
//!
//! # Time
//! `log_time`, `publish_time` and every `header.stamp` are the simulation time of the print
//! point or event, in ns since the mission's T = 0: `t_s · 1e9` rounded to the nearest ns (half
//! away from zero). That is exact for times below 2^53 ns (104 days); beyond, the spacing of
//! `f64` seconds itself exceeds 1 ns. Times before T = 0 cannot be recorded (MCAP log times are
//! unsigned): such a run fails with [`RecordError::SimTime`] (run it with `--no-record`).
//! Nothing in a recording depends on the wall clock, so the same deck gives the same messages.
//!
//! # Events
//! `PhaseStart` → `PHASE_START`; `PhaseEnd` → `PHASE_END` with the criterion text; `Jump` →
//! `JUMP`; for these two `next_phase` is the phase that starts next, known when the vehicle's
//! next phase start (or mass change) arrives, so they are written then, at their own log time
//! (the vehicle's flight end or another vehicle's event leaves `next_phase` = `phase`).
//! `Jettison` → `JETTISON`; `RunEnd` → `RUN_END`; `Interrupt`, `Timeout`, `CommandRejected`
//! → `INTERRUPT`, `TIMEOUT`, `COMMAND_REJECTED`. Each vehicle's first event is preceded by a
//! `RUN_START` (a separating vehicle's `Separation` event becomes its `RUN_START`, detail
//! kept). [`RecorderSink::record_error`] writes `ERROR`.
//!
//! Attitude, body rates and sensed acceleration come from [`body_state`], the one place to fill
//! them when the engine has attitude (3DOF today: identity, zero).

use super::{ChannelId, Durability, History, Qos, RecordError, Recorder, RecordingStats, Reliability};
use crate::body::UniformRotation;
use crate::interface::builtin_interfaces::Time;
use crate::interface::geometry_msgs::{Quaternion, TransformStamped, Vector3 as WireVector3};
use crate::interface::mats_msgs::{GuidanceCommand, GuidanceQuery, PhaseEvent, VehicleState};
use crate::interface::nav_msgs::Odometry;
use crate::interface::rosgraph_msgs::Clock;
use crate::interface::std_msgs::Header;
use crate::interface::tf2_msgs::TFMessage;
use crate::interface::RosMessage;
use crate::mission::run::PrintPoint;
use crate::mission::{Mission, PhaseEventKind, PhaseEventRecord, Sink};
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
fn stamp(ns: u64) -> Time {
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
/// it from. The engine is 3DOF today, so this is the identity attitude, zero rates and zero
/// sensed acceleration; fill it from `d` when attitude lands.
pub fn body_state(_d: &Derived) -> BodyState {
    BodyState {
        attitude: UnitQuaternion::identity(),
        body_rates_rad_s: Vector3::zeros(),
        sensed_accel_body_m_s2: Vector3::zeros(),
    }
}

/// Wire quaternion (x, y, z, w) of a rotation.
pub fn wire_quaternion(q: &UnitQuaternion<f64>) -> Quaternion {
    let c = q.quaternion().coords; // nalgebra stores (i, j, k, w)
    Quaternion { x: c[0], y: c[1], z: c[2], w: c[3] }
}

fn xyz(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn wire_vec(v: &[f64; 3]) -> WireVector3 {
    WireVector3 { x: v[0], y: v[1], z: v[2] }
}

/// Replaces `out` with `s`, keeping its capacity (no allocation once warm).
fn set_str(out: &mut String, s: &str) {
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
        self.fill(p.vehicle, p.phase, p.d)?;
        Ok(&self.msg)
    }

    /// [`build`](Self::build) from the parts of a print point.
    pub fn fill(&mut self, vehicle: &str, phase: u32, d: &Derived) -> Result<&VehicleState, RecordError> {
        let s = &d.s;
        let ns = sim_time_ns(s.t_s)?;
        let b = body_state(d);
        let m = &mut self.msg;
        m.header.stamp = stamp(ns);
        set_str(&mut m.header.frame_id, &self.frame_id);
        set_str(&mut m.vehicle, vehicle);
        m.phase = phase;
        m.time_since_phase_start_s = s.t_s - s.t_phase_start_s;
        m.epoch.clear();
        let at = self.epoch + hifitime::Duration::from_total_nanoseconds(i128::from(ns));
        write!(m.epoch, "{at}").expect("writing to a String cannot fail");
        m.position_m = xyz(&s.r_m);
        m.velocity_m_s = xyz(&s.v_m_s);
        m.attitude = wire_quaternion(&b.attitude);
        m.body_rates_rad_s = xyz(&b.body_rates_rad_s);
        m.mass_kg = s.mass_kg;
        m.latitude_deg = d.geo.lat_rad.to_degrees();
        m.longitude_deg = d.geo.lon_rad.to_degrees();
        m.altitude_m = d.geo.alt_m;
        m.velocity_ned_m_s = xyz(&d.v_ned_m_s);
        m.mach = s.mach();
        m.dynamic_pressure_pa = 0.5 * s.air.density_kg_m3 * s.airspeed_m_s * s.airspeed_m_s;
        m.sensed_acceleration_body_m_s2 = xyz(&b.sensed_accel_body_m_s2);
        Ok(&self.msg)
    }

    /// The last message built.
    pub fn message(&self) -> &VehicleState {
        &self.msg
    }
}

/// The rotation body-fixed → integration frame at `t_s` (the pose of `earth` in `mats_<frame>`):
/// a turn of θ(t) about +z.
pub fn earth_orientation(rotation: &UniformRotation, t_s: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rotation.angle_rad(t_s))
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

fn fill_transform(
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

/// Options of a [`RecorderSink`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SinkOptions {
    /// Namespace of every mats topic except `/clock`, `/tf`, `/tf_static`; absolute, no
    /// trailing slash (default `/mats`).
    pub namespace: String,
}

impl Default for SinkOptions {
    fn default() -> Self {
        Self { namespace: DEFAULT_NAMESPACE.to_string() }
    }
}

/// Channels and per-vehicle bookkeeping of one vehicle.
struct VehicleTopics {
    name: String,
    token: String,
    base_link: String,
    state: ChannelId,
    odom: ChannelId,
    query: Option<ChannelId>,
    command: Option<ChannelId>,
    started: bool,
}

/// A phase end waiting for the vehicle's next event, which tells its `next_phase`.
struct PendingEnd {
    vehicle: usize,
    ns: u64,
    msg: PhaseEvent,
}

/// The recorder and the first error it met.
struct Out {
    rec: Option<Recorder>,
    error: Option<RecordError>,
}

impl Out {
    fn put<T: RosMessage>(&mut self, ch: ChannelId, ns: u64, msg: &T) {
        if self.error.is_some() {
            return;
        }
        if let Some(rec) = self.rec.as_mut() {
            if let Err(e) = rec.write(ch, ns, ns, msg) {
                self.error = Some(e);
            }
        }
    }

    fn channel<T: RosMessage>(&mut self, topic: &str, qos: Qos) -> Option<ChannelId> {
        let rec = self.rec.as_mut()?;
        match rec.channel_for::<T>(topic, qos) {
            Ok(ch) => Some(ch),
            Err(e) => {
                self.error.get_or_insert(e);
                None
            }
        }
    }

    fn fail(&mut self, e: RecordError) {
        self.error.get_or_insert(e);
    }
}

/// Records a run: a [`Sink`] for [`crate::mission::run`] that writes print points and events as
/// the ROS 2 messages of the module doc. A write error (disk full) makes
/// [`cancelled`](Sink::cancelled) true, so the run stops at its next step; the error is
/// returned by [`finish`](Self::finish), which must be called on every path (it writes the
/// pending phase end and the file's summary).
pub struct RecorderSink {
    out: Out,
    namespace: String,
    tf_root: String,
    rotation: UniformRotation,
    builder: StateBuilder,
    clock: ChannelId,
    tf: ChannelId,
    tf_static: ChannelId,
    events: ChannelId,
    vehicles: Vec<VehicleTopics>,
    current: usize,
    odom: Odometry,
    tf_msg: TFMessage,
    event: PhaseEvent,
    last_clock_ns: Option<u64>,
    site_written: bool,
    pending: Vec<PendingEnd>,
    last: Option<(usize, u32, u64)>,
}

impl RecorderSink {
    /// Records `mission` into `recorder`: creates `/clock`, `/tf`, `/tf_static`, `<ns>/events`
    /// and each vehicle's state and odometry channels, in that order.
    pub fn new(recorder: Recorder, mission: &Mission, options: &SinkOptions) -> Result<Self, RecordError> {
        let mut rec = recorder;
        let ns = options.namespace.trim_end_matches('/').to_string();
        let clock = rec.channel_for::<Clock>("/clock", CLOCK_QOS)?;
        let tf = rec.channel_for::<TFMessage>("/tf", TF_QOS)?;
        let tf_static = rec.channel_for::<TFMessage>("/tf_static", TF_STATIC_QOS)?;
        let events = rec.channel_for::<PhaseEvent>(&format!("{ns}/events"), EVENTS_QOS)?;
        let mut sink = Self {
            out: Out { rec: Some(rec), error: None },
            namespace: ns,
            tf_root: format!("mats_{}", mission.frame.name()),
            rotation: mission.body.rotation,
            builder: StateBuilder::new(mission),
            clock,
            tf,
            tf_static,
            events,
            vehicles: Vec::with_capacity(mission.vehicles.len()),
            current: 0,
            odom: Odometry::default(),
            tf_msg: TFMessage { transforms: vec![TransformStamped::default(), TransformStamped::default()] },
            event: PhaseEvent::default(),
            last_clock_ns: None,
            site_written: false,
            pending: Vec::new(),
            last: None,
        };
        for v in &mission.vehicles {
            sink.add_vehicle(&v.name);
            if let Some(e) = sink.out.error.take() {
                return Err(e);
            }
        }
        Ok(sink)
    }

    /// The first error met so far, if any (the run is cancelled from then on).
    pub fn error(&self) -> Option<&RecordError> {
        self.out.error.as_ref()
    }

    /// Adds the channels of vehicle `name`; None (the error kept) if they cannot be made.
    fn add_vehicle(&mut self, name: &str) -> Option<usize> {
        let token = topic_token(name);
        let prefix = format!("{}/{token}", self.namespace);
        let state = self.out.channel::<VehicleState>(&format!("{prefix}/state"), TELEMETRY_QOS)?;
        let odom = self.out.channel::<Odometry>(&format!("{prefix}/odom"), TELEMETRY_QOS)?;
        self.vehicles.push(VehicleTopics {
            name: name.to_string(),
            base_link: format!("{token}/base_link"),
            token,
            state,
            odom,
            query: None,
            command: None,
            started: false,
        });
        Some(self.vehicles.len() - 1)
    }

    /// Index of vehicle `name`, adding its channels if it is not one of the mission's.
    fn vehicle_index(&mut self, name: &str) -> Option<usize> {
        if self.vehicles.get(self.current).is_some_and(|v| v.name == name) {
            return Some(self.current);
        }
        let i = match self.vehicles.iter().position(|v| v.name == name) {
            Some(i) => i,
            None => self.add_vehicle(name)?,
        };
        self.current = i;
        Some(i)
    }

    fn time_ns(&mut self, t_s: f64) -> Option<u64> {
        match sim_time_ns(t_s) {
            Ok(ns) => Some(ns),
            Err(e) => {
                self.out.fail(e);
                None
            }
        }
    }

    fn tick_clock(&mut self, ns: u64) {
        if self.last_clock_ns.is_some_and(|last| ns <= last) {
            return;
        }
        self.last_clock_ns = Some(ns);
        let msg = Clock { clock: stamp(ns) };
        self.out.put(self.clock, ns, &msg);
    }

    /// Writes `RUN_START` for vehicle `vi` unless it has started.
    fn ensure_started(&mut self, vi: usize, phase: u32, ns: u64) {
        if self.vehicles[vi].started {
            return;
        }
        self.vehicles[vi].started = true;
        let name = self.vehicles[vi].name.clone();
        self.write_event(ns, &name, phase, phase, PhaseEvent::RUN_START, "", "");
    }

    #[allow(clippy::too_many_arguments)]
    fn write_event(&mut self, ns: u64, vehicle: &str, phase: u32, next: u32, kind: u8, criterion: &str, detail: &str) {
        self.tick_clock(ns);
        let e = &mut self.event;
        e.header.stamp = stamp(ns);
        set_str(&mut e.header.frame_id, &self.builder.frame_id);
        set_str(&mut e.vehicle, vehicle);
        e.phase = phase;
        e.next_phase = next;
        e.kind = kind;
        set_str(&mut e.criterion, criterion);
        set_str(&mut e.detail, detail);
        self.out.put(self.events, ns, &self.event);
    }

    /// Writes the waiting phase ends and jumps with `next_phase` = `next` (or their own phase).
    fn flush_pending(&mut self, next: Option<u32>) {
        for mut p in std::mem::take(&mut self.pending) {
            if let Some(n) = next {
                p.msg.next_phase = n;
            }
            self.out.put(self.events, p.ns, &p.msg);
        }
    }

    /// Records a guidance query (lockstep and real-time modes alike) on
    /// `<ns>/<vehicle>/guidance/query`, vehicle = `q.state.vehicle`, at its `header.stamp`.
    pub fn record_query(&mut self, q: &GuidanceQuery) {
        let Some(vi) = self.vehicle_index(&q.state.vehicle) else {
            return;
        };
        let Some(ns) = self.stamp_ns(q.header.stamp) else {
            return;
        };
        let ch = match self.vehicles[vi].query {
            Some(ch) => ch,
            None => {
                let topic = format!("{}/{}/guidance/query", self.namespace, self.vehicles[vi].token);
                let Some(ch) = self.out.channel::<GuidanceQuery>(&topic, TELEMETRY_QOS) else {
                    return;
                };
                self.vehicles[vi].query = Some(ch);
                ch
            }
        };
        self.tick_clock(ns);
        self.out.put(ch, ns, q);
    }

    /// Records the guidance command `c` received for `vehicle` on
    /// `<ns>/<vehicle>/guidance/command`, at its `header.stamp` (the sim time of the query it
    /// answers).
    pub fn record_command(&mut self, vehicle: &str, c: &GuidanceCommand) {
        let Some(vi) = self.vehicle_index(vehicle) else {
            return;
        };
        let Some(ns) = self.stamp_ns(c.header.stamp) else {
            return;
        };
        let ch = match self.vehicles[vi].command {
            Some(ch) => ch,
            None => {
                let topic = format!("{}/{}/guidance/command", self.namespace, self.vehicles[vi].token);
                let Some(ch) = self.out.channel::<GuidanceCommand>(&topic, TELEMETRY_QOS) else {
                    return;
                };
                self.vehicles[vi].command = Some(ch);
                ch
            }
        };
        self.out.put(ch, ns, c);
    }

    /// Records, in real-time mode, that the command answering query `command_sequence` was
    /// applied at the interrupt of query `interrupt_sequence` (sim time `t_s`, `phase`), as an
    /// `INTERRUPT` event on `<ns>/events` whose detail [`applied_from_event`] parses back.
    pub fn record_applied(
        &mut self,
        vehicle: &str,
        phase: u32,
        t_s: f64,
        command_sequence: u64,
        interrupt_sequence: u64,
    ) {
        let Some(ns) = self.time_ns(t_s) else {
            return;
        };
        let detail = applied_detail(command_sequence, interrupt_sequence);
        self.write_event(ns, vehicle, phase, phase, PhaseEvent::INTERRUPT, "", &detail);
    }

    /// Records that the run stopped on an error: an `ERROR` event with `message` as detail, at
    /// the time, vehicle and phase of the last recorded print point or event.
    pub fn record_error(&mut self, message: &str) {
        let (vehicle, phase, ns) = match self.last {
            Some((vi, phase, ns)) => (self.vehicles[vi].name.clone(), phase, ns),
            None => (String::new(), 0, 0),
        };
        self.flush_pending(None);
        self.write_event(ns, &vehicle, phase, phase, PhaseEvent::ERROR, "", message);
    }

    fn stamp_ns(&mut self, t: Time) -> Option<u64> {
        match u64::try_from(t.to_nanos()) {
            Ok(ns) => Some(ns),
            Err(_) => {
                self.out.fail(RecordError::SimTime { t_s: t.to_nanos() as f64 * 1e-9 });
                None
            }
        }
    }

    /// Writes the waiting phase end and the file's summary, and returns what the file holds;
    /// or the first error met (a failed write, a time before T = 0), after finishing the file
    /// as far as it can be.
    pub fn finish(mut self) -> Result<RecordingStats, RecordError> {
        self.flush_pending(None);
        let rec = self.out.rec.take();
        let finished = rec.map(Recorder::finish);
        match (self.out.error.take(), finished) {
            (Some(e), _) => Err(e),
            (None, Some(result)) => result,
            (None, None) => unreachable!("the recorder is only taken here"),
        }
    }
}

impl Sink for RecorderSink {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        if self.out.error.is_some() {
            return Ok(());
        }
        let Some(vi) = self.vehicle_index(p.vehicle) else {
            return Ok(());
        };
        let state = match self.builder.build(p) {
            Ok(s) => s,
            Err(e) => {
                self.out.fail(e);
                return Ok(());
            }
        };
        let t_stamp = state.header.stamp;
        let ns = u64::try_from(t_stamp.to_nanos()).expect("sim_time_ns gives non-negative times");
        self.last = Some((vi, p.phase, ns));
        self.ensure_started(vi, p.phase, ns);
        self.tick_clock(ns);
        let v = &self.vehicles[vi];
        let state = self.builder.message();
        self.out.put(v.state, ns, state);
        fill_odometry(&mut self.odom, state, &self.tf_root, &v.base_link);
        self.out.put(v.odom, ns, &self.odom);
        let earth = wire_quaternion(&earth_orientation(&self.rotation, p.d.s.t_s));
        let [base, body] = &mut self.tf_msg.transforms[..] else { unreachable!("tf_msg holds two transforms") };
        fill_transform(base, t_stamp, &self.tf_root, &v.base_link, &state.position_m, state.attitude);
        fill_transform(body, t_stamp, &self.tf_root, EARTH_FRAME, &[0.0; 3], earth);
        self.out.put(self.tf, ns, &self.tf_msg);
        if !self.site_written {
            self.site_written = true;
            let r_bf = self.rotation.to_body_fixed(p.d.s.t_s, &p.d.s.r_m);
            let enu = enu_orientation(p.d.geo.lat_rad, p.d.geo.lon_rad);
            let mut site = TransformStamped::default();
            fill_transform(&mut site, t_stamp, EARTH_FRAME, LAUNCH_SITE_FRAME, &xyz(&r_bf), wire_quaternion(&enu));
            let msg = TFMessage { transforms: vec![site] };
            self.out.put(self.tf_static, ns, &msg);
        }
        Ok(())
    }

    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        if self.out.error.is_some() {
            return Ok(());
        }
        let Some(ns) = self.time_ns(e.t_s) else {
            return Ok(());
        };
        let Some(vi) = self.vehicle_index(&e.vehicle) else {
            return Ok(());
        };
        // The vehicle's next phase start (or mass change) tells the waiting phase ends and
        // jumps which phase follows; another vehicle's event or the end of the flight says none.
        let waits = matches!(e.kind, PhaseEventKind::PhaseEnd | PhaseEventKind::Jump);
        let same = self.pending.first().is_some_and(|p| p.vehicle == vi);
        match e.kind {
            PhaseEventKind::PhaseStart | PhaseEventKind::Jettison if same => self.flush_pending(Some(e.phase)),
            _ if waits && same => {}
            _ => self.flush_pending(None),
        }
        self.last = Some((vi, e.phase, ns));
        let criterion = e.criterion.as_deref().unwrap_or("");
        let detail = e.detail.as_deref().unwrap_or("");
        if e.kind == PhaseEventKind::Separation && !self.vehicles[vi].started {
            self.vehicles[vi].started = true;
            self.write_event(ns, &e.vehicle, e.phase, e.phase, PhaseEvent::RUN_START, criterion, detail);
            return Ok(());
        }
        self.ensure_started(vi, e.phase, ns);
        if waits {
            self.tick_clock(ns);
            let msg = PhaseEvent {
                header: Header { stamp: stamp(ns), frame_id: self.builder.frame_id.clone() },
                vehicle: e.vehicle.clone(),
                phase: e.phase,
                next_phase: e.phase,
                kind: event_kind(e.kind),
                criterion: criterion.to_string(),
                detail: detail.to_string(),
            };
            self.pending.push(PendingEnd { vehicle: vi, ns, msg });
            return Ok(());
        }
        self.write_event(ns, &e.vehicle, e.phase, e.phase, event_kind(e.kind), criterion, detail);
        Ok(())
    }

    fn cancelled(&self) -> bool {
        self.out.error.is_some()
    }
}

/// A real-time guidance application, as recorded by [`RecorderSink::record_applied`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Applied {
    /// Sequence number of the command applied (the query it answered).
    pub command_sequence: u64,
    /// Sequence number of the interrupt at which it was applied.
    pub interrupt_sequence: u64,
}

const APPLIED_PREFIX: &str = "guidance command ";
const APPLIED_MIDDLE: &str = " applied at interrupt ";

fn applied_detail(command_sequence: u64, interrupt_sequence: u64) -> String {
    format!("{APPLIED_PREFIX}{command_sequence}{APPLIED_MIDDLE}{interrupt_sequence}")
}

/// The application recorded by [`RecorderSink::record_applied`] in `e`, if `e` is one.
pub fn applied_from_event(e: &PhaseEvent) -> Option<Applied> {
    if e.kind != PhaseEvent::INTERRUPT {
        return None;
    }
    let rest = e.detail.strip_prefix(APPLIED_PREFIX)?;
    let (c, i) = rest.split_once(APPLIED_MIDDLE)?;
    Some(Applied { command_sequence: c.parse().ok()?, interrupt_sequence: i.parse().ok()? })
}
