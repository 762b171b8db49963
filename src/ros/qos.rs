//! The QoS of every topic mats publishes or reads (the table in the module doc).

use ros2_client::qos::{Durability, History, QosProfile, Reliability, WhenFull};
use std::time::Duration;

/// `/clock`: best effort, volatile, keep last 1 (rclcpp `ClockQoS`).
pub fn clock_qos() -> QosProfile {
    QosProfile::subscription_default()
        .reliability(Reliability::BestEffort)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 1 })
}

/// State and odometry: reliable, volatile, keep last 10 (the ROS 2 default profile); a full
/// send window waits `block` before the sample is dropped.
pub fn telemetry_qos(block: Duration) -> QosProfile {
    QosProfile::subscription_default()
        .reliability(Reliability::Reliable { when_full: WhenFull::Wait(block) })
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
}

/// `/tf`: reliable, volatile, keep last 100 (tf2_ros `DynamicBroadcasterQoS`).
pub fn tf_qos(block: Duration) -> QosProfile {
    telemetry_qos(block).history(History::KeepLast { depth: 100 })
}

/// `/tf_static`: reliable, transient local, keep last 1 (tf2_ros `StaticBroadcasterQoS`).
pub fn tf_static_qos(block: Duration) -> QosProfile {
    telemetry_qos(block).durability(Durability::TransientLocal).history(History::KeepLast { depth: 1 })
}

/// `<ns>/events`: reliable, transient local, keep last 100, so a late joiner gets the recent
/// events of the run.
pub fn events_qos(block: Duration) -> QosProfile {
    telemetry_qos(block).durability(Durability::TransientLocal).history(History::KeepLast { depth: 100 })
}

/// Guidance queries (written by mats): reliable, volatile, keep last 10. Only one query is
/// outstanding at a time, so the window never fills in lockstep; `block` bounds the wait if it
/// does.
pub fn query_qos(block: Duration) -> QosProfile {
    telemetry_qos(block)
}

/// Guidance commands (read by mats): reliable, volatile, keep last 10. A reader must not ask for
/// more than a ROS 2 default publisher offers (reliable, volatile), or they would not match.
pub fn command_qos() -> QosProfile {
    telemetry_qos(Duration::from_millis(100))
}
