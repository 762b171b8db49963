//! The message side of the recorder sink: channels, the per-print-point messages, the event
//! mapping with its `next_phase` bookkeeping, and the first error.

use super::convert::{
    applied_detail, earth_orientation, enu_orientation, fill_odometry, fill_transform, set_str, sim_time_ns, stamp,
    topic_token, wire_quaternion, xyz, PointSample, StateBuilder, CLOCK_QOS, EARTH_FRAME, EVENTS_QOS,
    LAUNCH_SITE_FRAME, TELEMETRY_QOS, TF_QOS, TF_STATIC_QOS,
};
use super::events::EventMapper;
use super::guidance::command_to_wire;
use super::sink::SinkOptions;
use super::{ChannelId, Qos, RecordError, Recorder, RecordingStats};
use crate::body::UniformRotation;
use crate::cosim::Command;
use crate::interface::builtin_interfaces::Time;
use crate::interface::geometry_msgs::TransformStamped;
use crate::interface::mats_msgs::{GuidanceCommand, GuidanceQuery, PhaseEvent, VehicleState};
use crate::interface::nav_msgs::Odometry;
use crate::interface::rosgraph_msgs::Clock;
use crate::interface::tf2_msgs::TFMessage;
use crate::interface::RosMessage;
use crate::mission::{Mission, PhaseEventRecord};
use nalgebra::Vector3;

/// Channels and per-vehicle bookkeeping of one vehicle.
struct VehicleTopics {
    name: String,
    token: String,
    base_link: String,
    state: ChannelId,
    odom: ChannelId,
    query: Option<ChannelId>,
    command: Option<ChannelId>,
    /// Engines of the vehicle (the `engine_count` of its queries).
    engine_count: u32,
    /// (sequence, log time ns) of the vehicle's recent queries, newest last.
    queries: Vec<(u64, u64)>,
}

/// Recent queries per vehicle whose times an answer can still look up.
const RECENT_QUERIES: usize = 64;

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

/// The message side of a [`super::RecorderSink`]: turns print points and events into the
/// messages of the contract and writes them. Runs on the sink's encoding thread.
pub(super) struct Encoder {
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
    mapper: EventMapper,
    mapped: Vec<PhaseEvent>,
    last: Option<(usize, u32, u64)>,
    /// (vehicle name, engine count) of the mission's vehicles.
    engines: Vec<(String, u32)>,
    /// (phase id, wire timeout s) of the phases with guidance.
    timeouts: Vec<(u32, f64)>,
}

impl Encoder {
    /// Records `mission` into `recorder`: creates `/clock`, `/tf`, `/tf_static`, `<ns>/events`
    /// and each vehicle's state and odometry channels, in that order.
    pub(super) fn new(recorder: Recorder, mission: &Mission, options: &SinkOptions) -> Result<Self, RecordError> {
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
            mapper: EventMapper::new(mission.frame.name()),
            mapped: Vec::new(),
            last: None,
            engines: mission.vehicles.iter().map(|v| (v.name.clone(), v.engines.len() as u32)).collect(),
            timeouts: mission
                .phases
                .iter()
                .filter_map(|p| p.guidance.as_ref().map(|g| (p.id, g.timeout_s)))
                .map(|(id, t)| (id, if t > 0.0 && t.is_finite() { t } else { 0.0 }))
                .collect(),
        };
        for v in &mission.vehicles {
            sink.add_vehicle(&v.name);
            if let Some(e) = sink.out.error.take() {
                return Err(e);
            }
        }
        Ok(sink)
    }

    /// The vehicles with channels, in channel order.
    pub(super) fn vehicle_names(&self) -> Vec<String> {
        self.vehicles.iter().map(|v| v.name.clone()).collect()
    }

    /// The first error met so far, if any.
    pub(super) fn error(&self) -> Option<&RecordError> {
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
            engine_count: self.engines.iter().find(|(n, _)| n == name).map_or(0, |(_, e)| *e),
            queries: Vec::new(),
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

    /// Writes the events the mapper released, each after `/clock` has reached its stamp.
    fn write_mapped(&mut self) {
        let mut mapped = std::mem::take(&mut self.mapped);
        for m in mapped.drain(..) {
            let ns = u64::try_from(m.header.stamp.to_nanos()).expect("stamps come from sim_time_ns");
            self.tick_clock(ns);
            self.out.put(self.events, ns, &m);
        }
        self.mapped = mapped;
    }

    #[allow(clippy::too_many_arguments)]
    fn write_event(&mut self, ns: u64, vehicle: &str, phase: u32, next: u32, kind: u8, criterion: &str, detail: &str) {
        self.tick_clock(ns);
        let e = &mut self.event;
        e.header.stamp = stamp(ns);
        set_str(&mut e.header.frame_id, self.builder.frame_id());
        set_str(&mut e.vehicle, vehicle);
        e.phase = phase;
        e.next_phase = next;
        e.kind = kind;
        set_str(&mut e.criterion, criterion);
        set_str(&mut e.detail, detail);
        self.out.put(self.events, ns, &self.event);
    }

    /// Writes the waiting phase ends and jumps with `next_phase` = their own phase.
    fn flush_pending(&mut self) {
        self.mapper.flush(&mut self.mapped);
        self.write_mapped();
    }

    /// Records a guidance query (lockstep and real-time modes alike) on
    /// `<ns>/<vehicle>/guidance/query`, vehicle = `q.state.vehicle`, at its `header.stamp`.
    pub(super) fn record_query(&mut self, q: &GuidanceQuery) {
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
    pub(super) fn record_command(&mut self, vehicle: &str, c: &GuidanceCommand) {
        let Some(vi) = self.vehicle_index(vehicle) else {
            return;
        };
        let Some(ns) = self.stamp_ns(c.header.stamp) else {
            return;
        };
        self.put_command(vi, ns, c);
    }

    /// Writes `c` on the command topic of vehicle `vi` at log time `ns`.
    fn put_command(&mut self, vi: usize, ns: u64, c: &GuidanceCommand) {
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

    /// Writes the query of a guidance interrupt: sequence, interrupt kind, the vehicle's engine
    /// count, the phase's timeout and the state of `sample`, at the sample's sim time.
    pub(super) fn interrupt(&mut self, vehicle: &str, phase: u32, sequence: u64, kind: u8, sample: &PointSample) {
        if self.out.error.is_some() {
            return;
        }
        let Some(vi) = self.vehicle_index(vehicle) else {
            return;
        };
        let state = match self.builder.fill(vehicle, phase, sample) {
            Ok(s) => s.clone(),
            Err(e) => {
                self.out.fail(e);
                return;
            }
        };
        let ns = u64::try_from(state.header.stamp.to_nanos()).expect("sim_time_ns gives non-negative times");
        let v = &mut self.vehicles[vi];
        if v.queries.len() == RECENT_QUERIES {
            v.queries.remove(0);
        }
        v.queries.push((sequence, ns));
        let q = GuidanceQuery {
            header: state.header.clone(),
            sequence,
            interrupt: kind,
            engine_count: v.engine_count,
            timeout_s: self.timeouts.iter().find(|(id, _)| *id == phase).map_or(0.0, |(_, t)| *t),
            state,
        };
        self.record_query(&q);
    }

    /// Writes the answer `c` received at the interrupt of query `at_sequence`: at that query's
    /// log time, stamped with the time of the query it answers (`c.sequence`; the receiving
    /// query's when that one is no longer known).
    pub(super) fn answer(&mut self, vehicle: &str, at_sequence: u64, c: &Command) {
        if self.out.error.is_some() {
            return;
        }
        let Some(vi) = self.vehicle_index(vehicle) else {
            return;
        };
        let time_of = |seq: u64| self.vehicles[vi].queries.iter().rev().find(|(s, _)| *s == seq).map(|(_, ns)| *ns);
        let Some(ns) = time_of(at_sequence).or_else(|| self.last.map(|(_, _, ns)| ns)) else {
            return;
        };
        let stamp_ns = time_of(c.sequence).unwrap_or(ns);
        let msg = command_to_wire(c, stamp(stamp_ns), self.builder.frame_id());
        self.put_command(vi, ns, &msg);
    }

    /// Records, in real-time mode, that the command answering query `command_sequence` was
    /// applied at the interrupt of query `interrupt_sequence` (sim time `t_s`, `phase`), as an
    /// `INTERRUPT` event on `<ns>/events` whose detail [`applied_from_event`] parses back.
    pub(super) fn record_applied(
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
    pub(super) fn record_error(&mut self, message: &str) {
        let (vehicle, phase, ns) = match self.last {
            Some((vi, phase, ns)) => (self.vehicles[vi].name.clone(), phase, ns),
            None => (String::new(), 0, 0),
        };
        self.flush_pending();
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
    pub(super) fn finish(mut self) -> Result<RecordingStats, RecordError> {
        self.flush_pending();
        let rec = self.out.rec.take();
        let finished = rec.map(Recorder::finish);
        match (self.out.error.take(), finished) {
            (Some(e), _) => Err(e),
            (None, Some(result)) => result,
            (None, None) => unreachable!("the recorder is only taken here"),
        }
    }
}

impl Encoder {
    /// Writes the state, odometry, `/tf` (and the first time `/tf_static`) of a print point.
    pub(super) fn point(&mut self, vehicle: &str, phase: u32, s: &PointSample) {
        if self.out.error.is_some() {
            return;
        }
        let Some(vi) = self.vehicle_index(vehicle) else {
            return;
        };
        let state = match self.builder.fill(vehicle, phase, s) {
            Ok(s) => s,
            Err(e) => {
                self.out.fail(e);
                return;
            }
        };
        let t_stamp = state.header.stamp;
        let ns = u64::try_from(t_stamp.to_nanos()).expect("sim_time_ns gives non-negative times");
        self.last = Some((vi, phase, ns));
        self.mapper.point(vehicle, phase, stamp(ns), &mut self.mapped);
        self.write_mapped();
        self.tick_clock(ns);
        let v = &self.vehicles[vi];
        let state = self.builder.message();
        self.out.put(v.state, ns, state);
        fill_odometry(&mut self.odom, state, &self.tf_root, &v.base_link);
        self.out.put(v.odom, ns, &self.odom);
        let earth = wire_quaternion(&earth_orientation(&self.rotation, s.t_s));
        let [base, body] = &mut self.tf_msg.transforms[..] else { unreachable!("tf_msg holds two transforms") };
        fill_transform(base, t_stamp, &self.tf_root, &v.base_link, &state.position_m, state.attitude);
        fill_transform(body, t_stamp, &self.tf_root, EARTH_FRAME, &[0.0; 3], earth);
        self.out.put(self.tf, ns, &self.tf_msg);
        if !self.site_written {
            self.site_written = true;
            let r_bf = self.rotation.to_body_fixed(s.t_s, &Vector3::from(s.r_m));
            let enu = enu_orientation(s.lat_rad, s.lon_rad);
            let mut site = TransformStamped::default();
            fill_transform(&mut site, t_stamp, EARTH_FRAME, LAUNCH_SITE_FRAME, &xyz(&r_bf), wire_quaternion(&enu));
            let msg = TFMessage { transforms: vec![site] };
            self.out.put(self.tf_static, ns, &msg);
        }
    }

    /// Writes a phase event (see the module doc of `sink` for the mapping).
    pub(super) fn event(&mut self, e: &PhaseEventRecord) {
        if self.out.error.is_some() {
            return;
        }
        let Some(ns) = self.time_ns(e.t_s) else {
            return;
        };
        let Some(vi) = self.vehicle_index(&e.vehicle) else {
            return;
        };
        self.last = Some((vi, e.phase, ns));
        self.mapper.event(e, stamp(ns), &mut self.mapped);
        self.write_mapped();
        // A held phase end ticks the clock now, as it would have been written now.
        self.tick_clock(ns);
    }
}
