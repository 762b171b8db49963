//! `mats replay BAG`: re-publish recorded messages on ROS 2 with their recorded timing.
//!
//! Messages are republished as the recorded CDR bytes, unchanged ([`RawCdr`]): no type
//! knowledge is needed, so any recorded topic replays. RustDDS always labels a payload
//! little-endian, so a big-endian payload (mats never writes one) is skipped and counted.
//! Writers are created up front for the topics given, then the replay waits
//! [`ReplayOptions::discovery_wait_s`] so subscribers can match before the first message (a
//! volatile reader misses what was sent before it matched); a topic met only later gets its
//! writer then, and may lose its first messages. QoS per topic is the one mats publishes with
//! (module doc); other topics get reliable, volatile, keep last 10. Best effort: timing is
//! kept with `std::thread::sleep`, a few hundred µs late at worst on a loaded machine.

use super::message::RawCdr;
use super::node::{not_in_runtime, Named};
use super::{qos, RosError, RosNode};
use crate::interface::CDR_LE_HEADER;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// One recorded message.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayMessage {
    /// ROS topic name, e.g. `/mats/ascent/state`.
    pub topic: String,
    /// ROS type, `package/msg/Type`.
    pub type_name: String,
    /// Log time, ns since the mission's T = 0.
    pub log_time_ns: u64,
    /// The CDR payload: the 4-byte encapsulation header and the body.
    pub cdr: Vec<u8>,
}

/// How to replay.
#[derive(Debug, Clone)]
pub struct ReplayOptions {
    /// Playback rate: 1 is real time, 2 twice as fast; 0 (or +inf) publishes as fast as the
    /// writers accept. Default 1.
    pub rate: f64,
    /// Wall time to wait after creating the writers, before the first message, s. Default 1 s.
    pub discovery_wait_s: f64,
    /// Set to stop the replay early (e.g. from a Ctrl-C handler).
    pub stop: Option<Arc<AtomicBool>>,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        ReplayOptions { rate: 1.0, discovery_wait_s: 1.0, stop: None }
    }
}

/// What a replay did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReplayStats {
    /// Messages published.
    pub published: u64,
    /// Messages skipped: big-endian or shorter than the encapsulation header.
    pub skipped: u64,
    /// Messages dropped by a full reliable send window.
    pub dropped: u64,
    /// Topics replayed.
    pub topics: usize,
    /// Whether the replay was stopped before the end.
    pub stopped: bool,
}

/// The QoS mats publishes `topic` with.
fn qos_for(topic: &str, block: Duration) -> ros2_client::QosProfile {
    match topic {
        "/clock" => qos::clock_qos(),
        "/tf" => qos::tf_qos(block),
        "/tf_static" => qos::tf_static_qos(block),
        t if t.ends_with("/events") => qos::events_qos(block),
        _ => qos::telemetry_qos(block),
    }
}

/// Republishes `messages` (in log-time order) through `node`, pacing them by their log times
/// divided by `opts.rate`. `topics` lists `(topic, type)` pairs whose writers are created before
/// the discovery wait (the recording's channel list).
pub fn replay(
    node: &mut RosNode,
    topics: &[(String, String)],
    messages: impl IntoIterator<Item = ReplayMessage>,
    opts: &ReplayOptions,
) -> Result<ReplayStats, RosError> {
    not_in_runtime()?;
    if opts.rate.is_nan() || opts.rate < 0.0 {
        return Err(RosError::Config { field: "rate", reason: "must be >= 0" });
    }
    if !(opts.discovery_wait_s.is_finite() && opts.discovery_wait_s >= 0.0) {
        return Err(RosError::Config { field: "discovery_wait_s", reason: "must be finite and >= 0" });
    }
    let block = node.config().publish_block();
    let mut writers: HashMap<String, Named<RawCdr>> = HashMap::new();
    for (topic, type_name) in topics {
        if !writers.contains_key(topic) {
            let w = node.raw_publisher(topic, type_name, &qos_for(topic, block))?;
            writers.insert(topic.clone(), w);
        }
    }
    std::thread::sleep(Duration::from_secs_f64(opts.discovery_wait_s));
    let mut stats = ReplayStats::default();
    let paced = opts.rate > 0.0 && opts.rate.is_finite();
    let mut origin: Option<(u64, Instant)> = None;
    for m in messages {
        if opts.stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed)) {
            stats.stopped = true;
            break;
        }
        if m.cdr.len() < 4 || m.cdr[..2] != CDR_LE_HEADER[..2] {
            stats.skipped += 1;
            continue;
        }
        if paced {
            let (t0, wall0) = *origin.get_or_insert((m.log_time_ns, Instant::now()));
            let dt_s = m.log_time_ns.saturating_sub(t0) as f64 * 1e-9 / opts.rate;
            let target = wall0 + Duration::from_secs_f64(dt_s);
            let now = Instant::now();
            if target > now {
                std::thread::sleep(target - now);
            }
        }
        if !writers.contains_key(&m.topic) {
            let w = node.raw_publisher(&m.topic, &m.type_name, &qos_for(&m.topic, block))?;
            writers.insert(m.topic.clone(), w);
        }
        let w = &writers[&m.topic];
        let mut body = m.cdr;
        body.drain(..4);
        w.send(RawCdr(body), &mut stats.dropped)?;
        stats.published += 1;
    }
    stats.topics = writers.len();
    Ok(stats)
}
