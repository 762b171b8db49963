//! The ROS 2 side of mats: a DDS node (ros2-client on RustDDS) that publishes the run and
//! answers the engine's guidance interrupts through an external guidance node.
//!
//! [`RosNode::start`] creates the DDS participant (loopback-only when asked), a tokio runtime it
//! owns, the node `<ns>/engine` and its publishers. The engine is synchronous: every call here
//! blocks the caller and returns; none may be made from inside an async runtime (they return
//! [`RosError::InsideRuntime`] there instead of panicking). [`RosGuidanceLink`] implements
//! [`crate::cosim::GuidanceLink`] over two topics (query and command matched by sequence number).
//! [`replay`] re-publishes a recording.
//!
//! # Topics and QoS (contract)
//! Every QoS is set explicitly; ros2-client's own defaults are not ROS 2's.
//!
//! | topic | type | reliability | durability | history | why |
//! |---|---|---|---|---|---|
//! | `/clock` | `rosgraph_msgs/Clock` | best effort | volatile | keep last 1 | rclcpp `ClockQoS` |
//! | `<ns>/<vehicle>/state` | `mats_msgs/VehicleState` | reliable | volatile | keep last 10 | ROS 2 default; best-effort readers match too |
//! | `<ns>/<vehicle>/odom` | `nav_msgs/Odometry` | reliable | volatile | keep last 10 | as state |
//! | `/tf` | `tf2_msgs/TFMessage` | reliable | volatile | keep last 100 | tf2_ros `DynamicBroadcasterQoS` |
//! | `/tf_static` | `tf2_msgs/TFMessage` | reliable | transient local | keep last 1 | tf2_ros `StaticBroadcasterQoS` |
//! | `<ns>/events` | `mats_msgs/PhaseEvent` | reliable | transient local | keep last 100 | late joiners see the run's recent events |
//! | `<ns>/<vehicle>/guidance/query` | `mats_msgs/GuidanceQuery` | reliable | volatile | keep last 10 | lockstep, see [`RosGuidanceLink`] |
//! | `<ns>/<vehicle>/guidance/command` | `mats_msgs/GuidanceCommand` | reliable | volatile | keep last 10 | (read by mats) |
//!
//! A reliable writer whose send window is full (a slow reliable reader) waits up to
//! [`RosConfig::publish_block_s`] for telemetry and then drops the sample and counts it
//! ([`RosNode::dropped`]): telemetry never stalls the simulation for longer than that.
//!
//! # Frames on `/tf` (REP-105 style)
//! `mats_<frame>` (the integration frame, inertial, e.g. `mats_j2000`) is the root. Its children:
//! `<vehicle>/base_link` (the vehicle's pose: position and body → inertial attitude, the same
//! pose as `odom`), and `earth` (the central body's body-fixed frame, ECEF for Earth) when the
//! caller gives the inertial → body-fixed rotation. `launch_site` is a child of `earth` on
//! `/tf_static`: an east-north-up frame at the first published state of the first vehicle (the
//! pad, for launch decks). Pick `launch_site` or `<vehicle>/base_link` as the display frame in
//! Foxglove or RViz: the Earth-centred coordinates (~6.4e6 m) jitter in single-precision 3D
//! views; the chain is composed in double precision first.
//!
//! # Real-time mode
//! `mats run --ros --realtime FACTOR` wraps the per-vehicle links ([`VehicleLinks`], a
//! [`crate::cosim::realtime::PolledLink`]) in [`crate::cosim::RealtimeLink`] and paces print
//! points with [`crate::cosim::Pacer`]: queries are published without waiting, commands are
//! taken from the reader at the next interrupt. The handshake runs before the run in both
//! modes, followed by [`RosSink::settle_discovery`], so the first states reach peers that were
//! already running.
//!
//! # Threads
//! The node owns a tokio runtime with one worker (the ros2-client spinner) plus RustDDS's own
//! event-loop thread; a guidance exchange runs on the caller's thread (`block_on`).
//!
//! This module is not the engine: it does not decide what to do on a timeout or an invalid
//! command (the phase's `TimeoutPolicy` and `Command::validate` do); it builds wire messages
//! from the engine's state ([`fill_vehicle_state`]) but not the state itself. Tested against
//! RustDDS and Eclipse Cyclone DDS 11 peers (Jazzy conventions: the `jazzy` feature of
//! ros2-client); not tested here against a real rclcpp/rclpy node or a Humble peer.

mod convert;
mod link;
mod message;
mod node;
mod qos;
mod replay;
mod sink;
mod tf;

#[cfg(test)]
mod tests;

pub use convert::{command_from_wire, fill_query, fill_vehicle_state, StateInput};
pub use link::{EpochLabel, LinkStats, RosGuidanceLink};
pub use message::{dds_type_name, RawCdr};
pub use node::{dds_context, RosNode};
pub use qos::{clock_qos, command_qos, events_qos, query_qos, telemetry_qos, tf_qos, tf_static_qos};
pub use replay::{replay, replay_passes, ReplayMessage, ReplayOptions, ReplaySchedule, ReplayStats};
pub use sink::{RosSink, VehicleLinks};
pub use tf::{enu_rotation, odometry_from_state, EARTH_FRAME, LOCAL_FRAME};

use std::time::Duration;

/// Configuration of the ROS 2 node.
#[derive(Debug, Clone, PartialEq)]
pub struct RosConfig {
    /// Namespace of every mats topic except `/clock`, `/tf` and `/tf_static`; absolute, no
    /// trailing slash. Default `/mats`.
    pub namespace: String,
    /// DDS domain (`ROS_DOMAIN_ID`), 0–232. Default 0.
    pub domain_id: u16,
    /// Restrict the participant to 127.0.0.1 (no traffic leaves the machine). Default false.
    pub loopback_only: bool,
    /// Default guidance timeout, s of wall-clock time, when the deck gives none; 0 waits
    /// without limit. Default 5 s (tail latencies of tens of ms were seen on 2 shared cores).
    pub timeout_s: f64,
    /// Name of the integration frame, used in `header.frame_id` and as `mats_<frame>` on
    /// `/tf`. Default `j2000`.
    pub frame_id: String,
    /// How long a telemetry publish may wait for a full reliable send window before the sample
    /// is dropped, s. Default 0.05 s; raising it trades simulation speed for completeness.
    pub publish_block_s: f64,
    /// Node name inside `namespace`. Default `engine`.
    pub node_name: String,
}

impl Default for RosConfig {
    fn default() -> Self {
        RosConfig {
            namespace: "/mats".to_owned(),
            domain_id: 0,
            loopback_only: false,
            timeout_s: 5.0,
            frame_id: "j2000".to_owned(),
            publish_block_s: 0.05,
            node_name: "engine".to_owned(),
        }
    }
}

impl RosConfig {
    /// The wait of a telemetry publish on a full send window.
    pub(crate) fn publish_block(&self) -> Duration {
        Duration::from_secs_f64(self.publish_block_s.clamp(0.0, 3600.0))
    }

    /// Checks the fields that DDS would otherwise reject later with a vaguer message.
    pub(crate) fn validate(&self) -> Result<(), RosError> {
        if self.domain_id > 232 {
            return Err(RosError::Config {
                field: "domain_id",
                reason: "must be 0..=232 (the RTPS port mapping overflows above)",
            });
        }
        if !self.namespace.starts_with('/') || (self.namespace.len() > 1 && self.namespace.ends_with('/')) {
            return Err(RosError::Config { field: "namespace", reason: "must be absolute and must not end with '/'" });
        }
        if !(self.timeout_s.is_finite() && self.timeout_s >= 0.0) {
            return Err(RosError::Config { field: "timeout_s", reason: "must be finite and >= 0" });
        }
        if !(self.publish_block_s.is_finite() && self.publish_block_s >= 0.0) {
            return Err(RosError::Config { field: "publish_block_s", reason: "must be finite and >= 0" });
        }
        Ok(())
    }
}

/// Errors of the ROS 2 node.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RosError {
    /// A configuration field is out of range.
    #[error("ros config: {field} {reason}")]
    Config {
        /// Field name.
        field: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
    /// The tokio runtime could not be built.
    #[error("cannot start the ros runtime: {0}")]
    Runtime(#[source] std::io::Error),
    /// A blocking call was made from inside an async runtime.
    #[error("blocking ros call made from inside an async runtime; call it from a plain thread")]
    InsideRuntime,
    /// The DDS participant, node, topic, reader or writer could not be created.
    #[error("cannot create {entity} `{name}`: {source}")]
    Create {
        /// What was being created.
        entity: &'static str,
        /// Its name.
        name: String,
        /// What ros2-client reported.
        #[source]
        source: ros2_client::CreateError,
    },
    /// The node could not be created.
    #[error("cannot create node `{name}`: {source}")]
    Node {
        /// Node name.
        name: String,
        /// What ros2-client reported.
        #[source]
        source: ros2_client::NodeCreateError,
    },
    /// A name is not a valid ROS 2 name (vehicle names must be letters, digits, `_`).
    #[error("`{name}` is not a valid ros 2 name: {source}")]
    Name {
        /// The name as given.
        name: String,
        /// What the name parser reported.
        #[source]
        source: ros2_client::names::NameError,
    },
    /// A type name is not `package/msg/Type`.
    #[error("`{0}` is not a ros 2 message type name of the form package/msg/Type")]
    TypeName(String),
    /// A message could not be published.
    #[error("publishing on `{topic}` failed: {source}")]
    Publish {
        /// Topic.
        topic: String,
        /// What the writer reported.
        #[source]
        source: ros2_client::WriteError<()>,
    },
    /// A message could not be built (time out of range).
    #[error(transparent)]
    Interface(#[from] crate::interface::InterfaceError),
}

/// The sim time `t_s` (s since T = 0) as whole nanoseconds, rounded to nearest.
pub(crate) fn time_from_s(t_s: f64) -> Result<crate::interface::builtin_interfaces::Time, RosError> {
    let ns = (t_s * 1e9).round();
    if !ns.is_finite() || ns.abs() > i64::MAX as f64 {
        return Err(RosError::Interface(crate::interface::InterfaceError::TimeOutOfRange {
            ns: if ns.is_sign_negative() { i64::MIN } else { i64::MAX },
        }));
    }
    Ok(crate::interface::builtin_interfaces::Time::from_nanos(ns as i64)?)
}
