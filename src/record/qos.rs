//! The QoS a recorded topic was offered with, and its `offered_qos_profiles` YAML.

/// Reliability policy (rmw numbering in the YAML: reliable 1, best effort 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Reliability {
    /// Every sample is delivered (ROS 2 default).
    Reliable,
    /// Samples may be lost.
    BestEffort,
}

/// Durability policy (rmw numbering: transient local 1, volatile 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Durability {
    /// Late subscribers receive the last `depth` samples.
    TransientLocal,
    /// Late subscribers receive only new samples (ROS 2 default).
    Volatile,
}

/// History policy (rmw numbering: keep last 1, keep all 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum History {
    /// Keep the last `n` samples (ROS 2 default: 10).
    KeepLast(u32),
    /// Keep every sample.
    KeepAll,
}

/// The QoS profile a topic is published with, recorded per channel so that `ros2 bag play`
/// republishes with the same profile. Deadline, lifespan and liveliness lease are recorded as
/// infinite and liveliness as automatic, which is what a ROS 2 publisher with default QoS
/// reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Qos {
    /// Reliability.
    pub reliability: Reliability,
    /// Durability.
    pub durability: Durability,
    /// History and depth.
    pub history: History,
}

impl Default for Qos {
    /// ROS 2's default profile: reliable, volatile, keep last 10.
    fn default() -> Self {
        Self { reliability: Reliability::Reliable, durability: Durability::Volatile, history: History::KeepLast(10) }
    }
}

/// `RMW_DURATION_INFINITE` as rosbag2 writes it: seconds and nanoseconds of `i64::MAX` ns.
const INFINITE_SEC: u64 = 9_223_372_036;
const INFINITE_NSEC: u64 = 854_775_807;

impl Qos {
    /// The channel metadata value `offered_qos_profiles`: a one-element YAML sequence in the
    /// integer style of rosbag2 metadata version ≤ 8 (which Humble reads, and Jazzy too), laid
    /// out as yaml-cpp emits it, without a final newline.
    pub fn offered_qos_profiles_yaml(&self) -> String {
        let (history, depth) = match self.history {
            History::KeepLast(n) => (1, n),
            History::KeepAll => (2, 0),
        };
        let reliability = match self.reliability {
            Reliability::Reliable => 1,
            Reliability::BestEffort => 2,
        };
        let durability = match self.durability {
            Durability::TransientLocal => 1,
            Durability::Volatile => 2,
        };
        let inf = format!("\n    sec: {INFINITE_SEC}\n    nsec: {INFINITE_NSEC}");
        format!(
            "- history: {history}\n  depth: {depth}\n  reliability: {reliability}\n  durability: {durability}\n  deadline:{inf}\n  lifespan:{inf}\n  liveliness: 1\n  liveliness_lease_duration:{inf}\n  avoid_ros_namespace_conventions: false"
        )
    }
}
