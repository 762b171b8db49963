//! The engine's outputs on the bus: a [`Sink`] that publishes `/clock`, each vehicle's state,
//! odometry and `/tf` at every print point (guidance interrupts included), and every phase
//! event; and a [`GuidanceLink`] that routes each vehicle's queries to its own lockstep link
//! (or, as a [`PolledLink`], to the real-time latch).
//!
//! Events go through the recorder's [`EventMapper`], so `<ns>/events` carries the same
//! messages live as in the recording: `RUN_START` per vehicle, phase ends and jumps with their
//! `next_phase` (published when the next phase starts), `ERROR` from [`RosSink::publish_error`].

use super::{RosError, RosGuidanceLink, RosNode};
use crate::cosim::realtime::{PeerState, PolledLink};
use crate::cosim::{Command, GuidanceLink, GuidanceQuery, LinkAnswer, LinkError};
use crate::interface::builtin_interfaces::Time;
use crate::interface::mats_msgs::PhaseEvent;
use crate::mission::run::PrintPoint;
use crate::mission::{Mission, PhaseEventRecord, Sink};
use crate::record::{earth_orientation, EventMapper, StateBuilder};

/// Publishes print points and events on ROS 2.
pub struct RosSink<'a> {
    node: &'a mut RosNode,
    states: StateBuilder,
    rotation: crate::body::UniformRotation,
    events: EventMapper,
    mapped: Vec<PhaseEvent>,
    /// Vehicle, phase and stamp of the last message, for an `ERROR` event.
    last: Option<(String, u32, Time)>,
    /// The first publish error, reported by [`RosSink::finish`].
    error: Option<RosError>,
}

impl<'a> RosSink<'a> {
    /// A publisher for `mission` on `node` (its vehicles are registered here).
    pub fn new(node: &'a mut RosNode, mission: &Mission) -> Result<Self, RosError> {
        for v in &mission.vehicles {
            node.add_vehicle(&v.name)?;
        }
        let events = EventMapper::new(&node.config().frame_id);
        Ok(RosSink {
            node,
            states: StateBuilder::new(mission),
            rotation: mission.body.rotation,
            events,
            mapped: Vec::new(),
            last: None,
            error: None,
        })
    }

    /// Publishes the phase ends still held (their `next_phase` unknown), lets the reliable
    /// samples reach their subscribers ([`RosNode::linger`]) and returns the first publish
    /// error, if any.
    pub fn finish(mut self) -> Result<(), RosError> {
        self.events.flush(&mut self.mapped);
        self.publish_mapped();
        self.node.linger();
        self.error.map_or(Ok(()), Err)
    }

    /// Waits (up to 2 s) until the discovered subscribers of the node's topics have not changed
    /// for 200 ms, so the first states reach subscribers that are already running.
    pub fn settle_discovery(&self) -> usize {
        self.node.settle_discovery(std::time::Duration::from_millis(200), std::time::Duration::from_secs(2))
    }

    /// Publishes that the run stopped on an error: the held phase ends, then an `ERROR` event
    /// with `message` as detail at the vehicle, phase and time of the last message.
    pub fn publish_error(&mut self, message: &str) {
        self.events.flush(&mut self.mapped);
        let (vehicle, phase, stamp) = self.last.clone().unwrap_or_default();
        let m = self.events.message(stamp, &vehicle, phase, PhaseEvent::ERROR, "", message);
        self.mapped.push(m);
        self.publish_mapped();
    }

    fn publish_mapped(&mut self) {
        let mut mapped = std::mem::take(&mut self.mapped);
        for m in mapped.drain(..) {
            let r = self.node.publish_event(&m);
            self.keep(r);
        }
        self.mapped = mapped;
    }

    fn keep(&mut self, r: Result<(), RosError>) {
        if let Err(e) = r {
            self.error.get_or_insert(e);
        }
    }
}

impl Sink for RosSink<'_> {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        let r = self.node.publish_clock(p.d.s.t_s);
        self.keep(r);
        let q = earth_orientation(&self.rotation, p.d.s.t_s);
        match self.states.build(p) {
            Ok(state) => {
                let state = state.clone();
                match self.last.as_mut() {
                    Some((v, ph, t)) if v == p.vehicle && *ph == p.phase => *t = state.header.stamp,
                    _ => self.last = Some((p.vehicle.to_owned(), p.phase, state.header.stamp)),
                }
                self.events.point(p.vehicle, p.phase, state.header.stamp, &mut self.mapped);
                self.publish_mapped();
                let r = self.node.publish_state(&state, Some(&q));
                self.keep(r);
            }
            Err(e) => log_once(&mut self.error, e.to_string()),
        }
        Ok(())
    }

    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        let stamp = match super::time_from_s(e.t_s) {
            Ok(t) => t,
            Err(err) => {
                self.keep(Err(err));
                return Ok(());
            }
        };
        self.last = Some((e.vehicle.clone(), e.phase, stamp));
        self.events.event(e, stamp, &mut self.mapped);
        self.publish_mapped();
        Ok(())
    }
}

fn log_once(slot: &mut Option<RosError>, msg: String) {
    if slot.is_none() {
        eprintln!("ros: {msg}");
    }
}

/// One lockstep link per vehicle, chosen by the query's vehicle name.
pub struct VehicleLinks {
    links: Vec<(String, RosGuidanceLink)>,
}

impl VehicleLinks {
    /// Links for every vehicle of `mission` on `node`.
    pub fn new(node: &mut RosNode, mission: &Mission) -> Result<Self, RosError> {
        let mut links = Vec::with_capacity(mission.vehicles.len());
        for v in &mission.vehicles {
            let mut link = node.guidance_link(&v.name)?;
            link.set_engine_count(v.engines.len() as u32);
            links.push((v.name.clone(), link));
        }
        Ok(VehicleLinks { links })
    }
}

impl GuidanceLink for VehicleLinks {
    fn exchange(&mut self, query: &GuidanceQuery, timeout_s: f64) -> Result<LinkAnswer, LinkError> {
        match self.links.iter_mut().find(|(n, _)| n == query.vehicle) {
            Some((_, link)) => link.exchange(query, timeout_s),
            None => Ok(LinkAnswer::Disconnected),
        }
    }

    fn discarded(&self) -> u64 {
        self.links.iter().map(|(_, l)| GuidanceLink::discarded(l)).sum()
    }
}

impl VehicleLinks {
    /// Runs the start-up handshake of `vehicle`'s link (see [`RosGuidanceLink::handshake`]);
    /// false when it was not answered within `timeout_s` or the vehicle has no link.
    pub fn handshake(&mut self, vehicle: &str, timeout_s: f64) -> Result<bool, LinkError> {
        match self.links.iter_mut().find(|(n, _)| n == vehicle) {
            Some((_, link)) => link.handshake(timeout_s),
            None => Ok(false),
        }
    }

    /// The counters of every vehicle's link.
    pub fn stats(&self) -> Vec<(String, super::LinkStats)> {
        self.links.iter().map(|(n, l)| (n.clone(), l.stats())).collect()
    }
}

impl PolledLink for VehicleLinks {
    fn post(&mut self, query: &GuidanceQuery, timeout_s: f64) -> Result<(), LinkError> {
        match self.links.iter_mut().find(|(n, _)| n == query.vehicle) {
            Some((_, link)) => link.post(query, timeout_s),
            None => Ok(()),
        }
    }

    fn poll(&mut self, vehicle: &str, out: &mut Vec<Command>) -> Result<PeerState, LinkError> {
        match self.links.iter_mut().find(|(n, _)| n == vehicle) {
            Some((_, link)) => link.poll(vehicle, out),
            None => Ok(PeerState::Gone),
        }
    }

    fn discarded(&self) -> u64 {
        self.links.iter().map(|(_, l)| PolledLink::discarded(l)).sum()
    }
}
