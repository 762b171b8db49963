//! The engine's outputs on the bus: a [`Sink`] that publishes `/clock`, each vehicle's state,
//! odometry and `/tf` at every print point (guidance interrupts included), and every phase
//! event; and a [`GuidanceLink`] that routes each vehicle's queries to its own lockstep link.

use super::{RosError, RosGuidanceLink, RosNode};
use crate::cosim::{GuidanceLink, GuidanceQuery, LinkAnswer, LinkError};
use crate::interface::mats_msgs::PhaseEvent;
use crate::interface::std_msgs::Header;
use crate::mission::run::PrintPoint;
use crate::mission::{Mission, PhaseEventRecord, Sink};
use crate::record::{earth_orientation, event_kind, StateBuilder};

/// Publishes print points and events on ROS 2.
pub struct RosSink<'a> {
    node: &'a mut RosNode,
    states: StateBuilder,
    rotation: crate::body::UniformRotation,
    /// The first publish error, reported by [`RosSink::finish`].
    error: Option<RosError>,
}

impl<'a> RosSink<'a> {
    /// A publisher for `mission` on `node` (its vehicles are registered here).
    pub fn new(node: &'a mut RosNode, mission: &Mission) -> Result<Self, RosError> {
        for v in &mission.vehicles {
            node.add_vehicle(&v.name)?;
        }
        Ok(RosSink { node, states: StateBuilder::new(mission), rotation: mission.body.rotation, error: None })
    }

    /// The first publish error, if any.
    pub fn finish(self) -> Result<(), RosError> {
        self.error.map_or(Ok(()), Err)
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
                let r = self.node.publish_state(&state, Some(&q));
                self.keep(r);
            }
            Err(e) => log_once(&mut self.error, e.to_string()),
        }
        Ok(())
    }

    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        let stamp =
            crate::interface::builtin_interfaces::Time::from_nanos((e.t_s * 1e9).round() as i64).unwrap_or_default();
        let ev = PhaseEvent {
            header: Header { stamp, frame_id: self.node.config().frame_id.clone() },
            vehicle: e.vehicle.clone(),
            phase: e.phase,
            next_phase: 0,
            kind: event_kind(e.kind),
            criterion: e.criterion.clone().unwrap_or_default(),
            detail: e.detail.clone().unwrap_or_default(),
        };
        let r = self.node.publish_event(&ev);
        self.keep(r);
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
        self.links.iter().map(|(_, l)| l.discarded()).sum()
    }
}
