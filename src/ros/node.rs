//! The node: participant, runtime, publishers.

use super::link::RosGuidanceLink;
use super::message::{dds_type_name, type_name_of, RawCdr};
use super::qos;
use super::tf::{base_link, base_link_transform, earth_transform, inertial_tf_frame, site_transform};
use super::{time_from_s, RosConfig, RosError};
use crate::interface::builtin_interfaces::Time;
use crate::interface::mats_msgs::{PhaseEvent, VehicleState};
use crate::interface::nav_msgs::Odometry;
use crate::interface::rosgraph_msgs::Clock;
use crate::interface::tf2_msgs::TFMessage;
use crate::interface::RosMessage;
use nalgebra::UnitQuaternion;
use ros2_client::dds::rustdds::DomainParticipantBuilder;
use ros2_client::{
    Context, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher, QosProfile, Subscription, WriteError,
};
use serde::Serialize;
use std::net::Ipv4Addr;
use std::sync::Arc;
use tokio::runtime::Runtime;

/// How long [`RosNode::linger`] keeps the node up after the last message: a few heartbeat and
/// acknowledgment rounds of the reliable writers on loopback.
pub const LINGER: std::time::Duration = std::time::Duration::from_millis(500);

/// A publisher with the ROS name of its topic (for error messages).
pub(crate) struct Named<M: Serialize> {
    pub(crate) topic: String,
    pub(crate) publisher: Publisher<M>,
}

impl<M: Serialize> Named<M> {
    /// Publishes `m`; a full send window after the QoS's wait drops the sample and counts it.
    pub(crate) fn send(&self, m: M, dropped: &mut u64) -> Result<(), RosError> {
        match self.publisher.publish(m) {
            Ok(()) => Ok(()),
            Err(WriteError::WouldBlock { .. }) => {
                *dropped += 1;
                Ok(())
            }
            Err(e) => Err(RosError::Publish { topic: self.topic.clone(), source: e.forget_data() }),
        }
    }
}

struct VehiclePubs {
    name: String,
    base_link: String,
    state: Named<VehicleState>,
    odom: Named<Odometry>,
}

/// The mats ROS 2 node (see the module doc for topics, QoS and frames).
///
/// Dropping it stops the spinner and the runtime; links made from it keep the runtime and the
/// DDS participant alive until they are dropped too.
pub struct RosNode {
    cfg: RosConfig,
    vehicles: Vec<VehiclePubs>,
    clock: Named<Clock>,
    tf: Named<TFMessage>,
    tf_static: Named<TFMessage>,
    events: Named<PhaseEvent>,
    inertial_frame: String,
    last_earth_stamp: Option<Time>,
    site_published: bool,
    dropped: u64,
    tf_buf: TFMessage,
    node: Node,
    ctx: Context,
    rt: Arc<Runtime>,
}

/// A ros2-client DDS context on `domain_id`, its participant restricted to 127.0.0.1 when
/// `loopback_only` (for peers written in Rust: tests, examples, benchmarks).
pub fn dds_context(domain_id: u16, loopback_only: bool) -> Result<Context, RosError> {
    let mut b = DomainParticipantBuilder::new(domain_id);
    if loopback_only {
        b = b.with_only_networks([Ipv4Addr::LOCALHOST]);
    }
    let create = |source: ros2_client::CreateError| RosError::Create {
        entity: "dds participant",
        name: format!("domain {domain_id}"),
        source,
    };
    let dp = b.build().map_err(|e| create(e.into()))?;
    Context::from_domain_participant(dp).map_err(create)
}

/// `Name` of `<namespace>/<base>` with `base` possibly containing `/`.
pub(crate) fn ros_name(namespace: &str, base: &str) -> Result<Name, RosError> {
    let full = if namespace == "/" { format!("/{base}") } else { format!("{namespace}/{base}") };
    let (ns, leaf) = full.rsplit_once('/').unwrap_or(("", full.as_str()));
    let ns = if ns.is_empty() { "/" } else { ns };
    Name::new(ns, leaf).map_err(|source| RosError::Name { name: full.clone(), source })
}

/// The ROS topic name as a string, e.g. `/mats/ascent/state`.
pub(crate) fn ros_name_str(namespace: &str, base: &str) -> String {
    if namespace == "/" {
        format!("/{base}")
    } else {
        format!("{namespace}/{base}")
    }
}

/// Fails when called from inside an async runtime (a blocking call there would panic).
pub(crate) fn not_in_runtime() -> Result<(), RosError> {
    match tokio::runtime::Handle::try_current() {
        Ok(_) => Err(RosError::InsideRuntime),
        Err(_) => Ok(()),
    }
}

impl RosNode {
    /// Starts the runtime, the participant (loopback-only if configured), the node
    /// `<namespace>/<node_name>` without rosout and parameter services, its spinner, and the
    /// run-wide publishers (`/clock`, `/tf`, `/tf_static`, `<ns>/events`).
    pub fn start(cfg: RosConfig) -> Result<RosNode, RosError> {
        cfg.validate()?;
        not_in_runtime()?;
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .thread_name("mats-ros")
            .enable_all()
            .build()
            .map_err(RosError::Runtime)?;
        let ctx = dds_context(cfg.domain_id, cfg.loopback_only)?;
        let node_name = NodeName::new(&cfg.namespace, &cfg.node_name)
            .map_err(|source| RosError::Name { name: cfg.node_name.clone(), source })?;
        let options = NodeOptions::new().enable_rosout(false).start_parameter_services(false);
        let mut node = ctx
            .new_node(node_name, options)
            .map_err(|source| RosError::Node { name: cfg.node_name.clone(), source })?;
        // The spinner runs discovery bookkeeping; it must run before anything waits on it.
        let spinner = node.spinner().map_err(|source| RosError::Create {
            entity: "spinner",
            name: cfg.node_name.clone(),
            source,
        })?;
        rt.spawn(spinner.spin());
        let block = cfg.publish_block();
        let clock = make_publisher(&mut node, "/", "clock", &qos::clock_qos())?;
        let tf = make_publisher(&mut node, "/", "tf", &qos::tf_qos(block))?;
        let tf_static = make_publisher(&mut node, "/", "tf_static", &qos::tf_static_qos(block))?;
        let events = make_publisher(&mut node, &cfg.namespace, "events", &qos::events_qos(block))?;
        Ok(RosNode {
            inertial_frame: inertial_tf_frame(&cfg.frame_id),
            cfg,
            vehicles: Vec::new(),
            clock,
            tf,
            tf_static,
            events,
            last_earth_stamp: None,
            site_published: false,
            dropped: 0,
            tf_buf: TFMessage { transforms: Vec::with_capacity(4) },
            node,
            ctx,
            rt: Arc::new(rt),
        })
    }

    /// The configuration the node was started with.
    pub fn config(&self) -> &RosConfig {
        &self.cfg
    }

    /// Samples dropped so far because a reliable reader did not keep up.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Creates the `state` and `odom` publishers of `vehicle` now (so subscribers can match
    /// before the first state); [`RosNode::publish_state`] does it on first use otherwise.
    pub fn add_vehicle(&mut self, vehicle: &str) -> Result<(), RosError> {
        self.vehicle_index(vehicle).map(|_| ())
    }

    fn vehicle_index(&mut self, vehicle: &str) -> Result<usize, RosError> {
        if let Some(i) = self.vehicles.iter().position(|v| v.name == vehicle) {
            return Ok(i);
        }
        let ns = ros_name_str(&self.cfg.namespace, vehicle);
        let q = qos::telemetry_qos(self.cfg.publish_block());
        let state = make_publisher(&mut self.node, &ns, "state", &q)?;
        let odom = make_publisher(&mut self.node, &ns, "odom", &q)?;
        self.vehicles.push(VehiclePubs { name: vehicle.to_owned(), base_link: base_link(vehicle), state, odom });
        Ok(self.vehicles.len() - 1)
    }

    /// Publishes `/clock` = `t_s` (s since T = 0, rounded to the nanosecond).
    pub fn publish_clock(&mut self, t_s: f64) -> Result<(), RosError> {
        let clock = Clock { clock: time_from_s(t_s)? };
        self.clock.send(clock, &mut self.dropped)
    }

    /// Publishes a state on `<ns>/<vehicle>/state`, its odometry on `<ns>/<vehicle>/odom` and
    /// its `/tf` transform. With `inertial_to_ecef` (the rotation from the integration frame to
    /// the central body's body-fixed frame at the stamp) also `mats_<frame>` → `earth` (once per
    /// stamp) and, the first time, `earth` → `launch_site` on `/tf_static`.
    pub fn publish_state(
        &mut self,
        state: &VehicleState,
        inertial_to_ecef: Option<&UnitQuaternion<f64>>,
    ) -> Result<(), RosError> {
        let i = self.vehicle_index(&state.vehicle)?;
        let v = &self.vehicles[i];
        let odom = super::tf::odometry_from_state(state, &self.inertial_frame, &v.base_link);
        v.state.send(state.clone(), &mut self.dropped)?;
        v.odom.send(odom, &mut self.dropped)?;
        self.tf_buf.transforms.clear();
        self.tf_buf.transforms.push(base_link_transform(state, &self.inertial_frame, &v.base_link));
        if let Some(rot) = inertial_to_ecef {
            if self.last_earth_stamp != Some(state.header.stamp) {
                self.tf_buf.transforms.push(earth_transform(state, &self.inertial_frame, rot));
                self.last_earth_stamp = Some(state.header.stamp);
            }
            if !self.site_published {
                let site = TFMessage { transforms: vec![site_transform(state, rot)] };
                self.tf_static.send(site, &mut self.dropped)?;
                self.site_published = true;
            }
        }
        self.tf.send(self.tf_buf.clone(), &mut self.dropped)
    }

    /// Publishes a run event on `<ns>/events`.
    pub fn publish_event(&mut self, event: &PhaseEvent) -> Result<(), RosError> {
        self.events.send(event.clone(), &mut self.dropped)
    }

    /// The lockstep guidance link of `vehicle`: creates its query writer and its command reader
    /// now, so the reader exists before the first query is sent.
    pub fn guidance_link(&mut self, vehicle: &str) -> Result<RosGuidanceLink, RosError> {
        let ns = ros_name_str(&self.cfg.namespace, vehicle);
        let block = self.cfg.publish_block().max(std::time::Duration::from_millis(100));
        let command_sub = make_subscription(&mut self.node, &ns, "guidance/command", &qos::command_qos())?;
        let query_pub = make_publisher(&mut self.node, &ns, "guidance/query", &qos::query_qos(block))?;
        Ok(RosGuidanceLink::new(
            Arc::clone(&self.rt),
            self.ctx.clone(),
            query_pub,
            command_sub,
            format!("rt{}", ros_name_str(&ns, "guidance/command")),
            self.cfg.frame_id.clone(),
        ))
    }

    /// A writer of pre-serialized CDR on `topic` (a full ROS name) of ROS type `type_name`
    /// (`package/msg/Type`).
    pub(crate) fn raw_publisher(
        &mut self,
        topic: &str,
        type_name: &str,
        qos: &QosProfile,
    ) -> Result<Named<RawCdr>, RosError> {
        let (ns, leaf) = topic.rsplit_once('/').unwrap_or(("", topic));
        let ns = if ns.is_empty() { "/" } else { ns };
        let name = Name::new(ns, leaf).map_err(|source| RosError::Name { name: topic.to_owned(), source })?;
        let type_name = dds_type_name(type_name)?;
        create_named(&mut self.node, name, topic.to_owned(), type_name, qos)
    }

    /// Keeps the node up for [`LINGER`] after its last message, so that reliable samples still
    /// in flight, or waiting for a repair after the subscriber's next acknowledgment, reach
    /// their subscribers before the writers are destroyed (ros2-client 0.12 does not expose the
    /// DataWriter's wait for acknowledgments).
    pub fn linger(&self) {
        std::thread::sleep(LINGER);
    }

    /// Waits until the readers discovered on this node's topics have not changed for `quiet`
    /// (at most `max`), and returns how many there are: after a guidance handshake the peer's
    /// other endpoints may still be announcing, and a volatile topic loses what is published
    /// before its reader is matched.
    pub fn settle_discovery(&self, quiet: std::time::Duration, max: std::time::Duration) -> usize {
        let start = std::time::Instant::now();
        let count = || {
            let ns = format!("rt{}/", self.cfg.namespace.trim_end_matches('/'));
            self.ctx
                .domain_participant()
                .discovered_readers()
                .iter()
                .filter(|r| {
                    let t = &r.subscription_topic_data.topic_name;
                    t.starts_with(&ns) || t == "rt/clock" || t == "rt/tf" || t == "rt/tf_static"
                })
                .count()
        };
        let (mut last, mut since) = (count(), std::time::Instant::now());
        while start.elapsed() < max && since.elapsed() < quiet {
            std::thread::sleep(std::time::Duration::from_millis(10));
            let n = count();
            if n != last {
                (last, since) = (n, std::time::Instant::now());
            }
        }
        last
    }

    /// How many readers of other participants are discovered on `topic` (a full ROS name).
    pub fn subscriber_count(&self, topic: &str) -> usize {
        let dds = format!("rt{topic}");
        self.ctx
            .domain_participant()
            .discovered_readers()
            .iter()
            .filter(|r| r.subscription_topic_data.topic_name == dds)
            .count()
    }
}

fn create_named<M: Serialize>(
    node: &mut Node,
    name: Name,
    topic: String,
    type_name: MessageTypeName,
    qos: &QosProfile,
) -> Result<Named<M>, RosError> {
    let t = node.create_topic(&name, type_name, qos).map_err(|source| RosError::Create {
        entity: "topic",
        name: topic.clone(),
        source,
    })?;
    let publisher = node.create_publisher::<M>(&t, Some(qos.clone())).map_err(|source| RosError::Create {
        entity: "publisher",
        name: topic.clone(),
        source,
    })?;
    Ok(Named { topic, publisher })
}

/// A publisher of an `interface` message on `<namespace>/<base>`.
pub(crate) fn make_publisher<M: RosMessage>(
    node: &mut Node,
    namespace: &str,
    base: &str,
    qos: &QosProfile,
) -> Result<Named<M>, RosError> {
    let name = ros_name(namespace, base)?;
    create_named(node, name, ros_name_str(namespace, base), type_name_of::<M>(), qos)
}

/// A subscription to an `interface` message on `<namespace>/<base>`.
pub(crate) fn make_subscription<M: RosMessage + 'static>(
    node: &mut Node,
    namespace: &str,
    base: &str,
    qos: &QosProfile,
) -> Result<Subscription<M>, RosError> {
    let name = ros_name(namespace, base)?;
    let topic = ros_name_str(namespace, base);
    let t = node.create_topic(&name, type_name_of::<M>(), qos).map_err(|source| RosError::Create {
        entity: "topic",
        name: topic.clone(),
        source,
    })?;
    node.create_subscription::<M>(&t, Some(qos.clone())).map_err(|source| RosError::Create {
        entity: "subscription",
        name: topic,
        source,
    })
}
