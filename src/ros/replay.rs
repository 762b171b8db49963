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
//!
//! Which message goes out when is [`ReplaySchedule`]'s decision alone (topic selection,
//! `--start`, rate), so it is tested without DDS.

use super::message::RawCdr;
use super::node::{not_in_runtime, Named};
use super::{qos, RosError, RosNode};
use crate::interface::CDR_LE_HEADER;
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The topic whose messages before the start time are still published, at once: `/tf_static`
/// (written once, at the first state; a display needs it whatever the start).
const LATCHED_TOPIC: &str = "/tf_static";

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
    /// Log time to start at, s since T = 0: earlier messages are skipped (except
    /// `/tf_static`, published at once), and this time is wall offset 0. Default 0.
    pub start_s: f64,
    /// Topics to publish; empty publishes every topic. Default empty.
    pub topics: Vec<String>,
}

impl Default for ReplayOptions {
    fn default() -> Self {
        ReplayOptions { rate: 1.0, discovery_wait_s: 1.0, stop: None, start_s: 0.0, topics: Vec::new() }
    }
}

/// When each message of a replay pass goes out: the wall-clock offset from the start of the
/// pass, `(log time − origin) / rate`, where the origin is the start time when one is given,
/// else the first published message's log time. Messages on unselected topics, and before the
/// start (other than `/tf_static`, which goes at offset 0), are skipped.
#[derive(Debug, Clone)]
pub struct ReplaySchedule {
    rate: f64,
    start_ns: Option<u64>,
    topics: Vec<String>,
    origin_ns: Option<u64>,
}

impl ReplaySchedule {
    /// The schedule of `opts` (rate, start, topics); fails on a negative or NaN rate or start.
    pub fn new(opts: &ReplayOptions) -> Result<Self, RosError> {
        if opts.rate.is_nan() || opts.rate < 0.0 {
            return Err(RosError::Config { field: "rate", reason: "must be >= 0" });
        }
        if !(opts.start_s.is_finite() && opts.start_s >= 0.0) {
            return Err(RosError::Config { field: "start_s", reason: "must be finite and >= 0" });
        }
        let start_ns = (opts.start_s > 0.0).then(|| (opts.start_s * 1e9).round() as u64);
        Ok(ReplaySchedule { rate: opts.rate, start_ns, topics: opts.topics.clone(), origin_ns: start_ns })
    }

    /// Starts the next pass (for `--loop`): offsets count from 0 again.
    pub fn restart(&mut self) {
        self.origin_ns = self.start_ns;
    }

    /// The wall offset from the start of the pass at which the message on `topic` logged at
    /// `log_time_ns` is published, or None when it is skipped. Call in log-time order.
    pub fn offset(&mut self, topic: &str, log_time_ns: u64) -> Option<Duration> {
        if !self.topics.is_empty() && !self.topics.iter().any(|t| t == topic) {
            return None;
        }
        if self.start_ns.is_some_and(|s| log_time_ns < s) {
            return (topic == LATCHED_TOPIC).then_some(Duration::ZERO);
        }
        let origin = *self.origin_ns.get_or_insert(log_time_ns);
        if self.rate == 0.0 || self.rate.is_infinite() {
            return Some(Duration::ZERO);
        }
        Some(Duration::from_secs_f64(log_time_ns.saturating_sub(origin) as f64 * 1e-9 / self.rate))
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
    /// Passes over the recording started (more than 1 with `--loop`).
    pub passes: u64,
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

/// Republishes `messages` (in log-time order) through `node` once, scheduled by
/// [`ReplaySchedule`] from `opts`. `topics` lists `(topic, type)` pairs whose writers are
/// created before the discovery wait (the recording's channel list).
pub fn replay(
    node: &mut RosNode,
    topics: &[(String, String)],
    messages: impl IntoIterator<Item = ReplayMessage>,
    opts: &ReplayOptions,
) -> Result<ReplayStats, RosError> {
    let mut once = Some(messages);
    replay_passes(node, topics, || once.take(), opts)
}

/// [`replay`] over several passes: `next_pass` gives the messages of each pass (re-reading
/// the recording, for `--loop`) until it returns None or the replay is stopped.
pub fn replay_passes<I: IntoIterator<Item = ReplayMessage>>(
    node: &mut RosNode,
    topics: &[(String, String)],
    mut next_pass: impl FnMut() -> Option<I>,
    opts: &ReplayOptions,
) -> Result<ReplayStats, RosError> {
    not_in_runtime()?;
    let mut schedule = ReplaySchedule::new(opts)?;
    if !(opts.discovery_wait_s.is_finite() && opts.discovery_wait_s >= 0.0) {
        return Err(RosError::Config { field: "discovery_wait_s", reason: "must be finite and >= 0" });
    }
    let block = node.config().publish_block();
    let mut writers: HashMap<String, Named<RawCdr>> = HashMap::new();
    for (topic, type_name) in topics {
        if !writers.contains_key(topic) && (opts.topics.is_empty() || opts.topics.contains(topic)) {
            let w = node.raw_publisher(topic, type_name, &qos_for(topic, block))?;
            writers.insert(topic.clone(), w);
        }
    }
    std::thread::sleep(Duration::from_secs_f64(opts.discovery_wait_s));
    let mut stats = ReplayStats::default();
    let stopped = || opts.stop.as_ref().is_some_and(|s| s.load(Ordering::Relaxed));
    'passes: while let Some(messages) = next_pass() {
        stats.passes += 1;
        schedule.restart();
        let wall0 = Instant::now();
        for m in messages {
            if stopped() {
                stats.stopped = true;
                break 'passes;
            }
            let Some(offset) = schedule.offset(&m.topic, m.log_time_ns) else { continue };
            if m.cdr.len() < 4 || m.cdr[..2] != CDR_LE_HEADER[..2] {
                stats.skipped += 1;
                continue;
            }
            let target = wall0 + offset;
            let now = Instant::now();
            if target > now {
                std::thread::sleep(target - now);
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
        if stopped() {
            stats.stopped = true;
            break;
        }
    }
    stats.topics = writers.len();
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: u64 = 1_000_000_000;

    /// (topic, log time) pairs of a small recording: two vehicles' states, `/clock`,
    /// `/tf_static` at the first state, events.
    fn recording() -> Vec<(&'static str, u64)> {
        vec![
            ("/tf_static", 0),
            ("/clock", 0),
            ("/mats/a/state", 0),
            ("/mats/events", 0),
            ("/clock", 5 * S),
            ("/mats/a/state", 5 * S),
            ("/clock", 10 * S),
            ("/mats/a/state", 10 * S),
            ("/mats/b/state", 10 * S),
            ("/clock", 20 * S),
            ("/mats/a/state", 20 * S),
            ("/mats/events", 20 * S),
        ]
    }

    fn plan(opts: &ReplayOptions) -> Vec<(&'static str, f64)> {
        let mut s = ReplaySchedule::new(opts).unwrap();
        recording().into_iter().filter_map(|(t, ns)| s.offset(t, ns).map(|o| (t, o.as_secs_f64()))).collect()
    }

    #[test]
    fn schedule_scales_log_times_by_the_rate() {
        let p = plan(&ReplayOptions { rate: 2.0, ..Default::default() });
        assert_eq!(p.len(), 12);
        let want = [0.0, 0.0, 0.0, 0.0, 2.5, 2.5, 5.0, 5.0, 5.0, 10.0, 10.0, 10.0];
        assert_eq!(p.iter().map(|x| x.1).collect::<Vec<_>>(), want);
        let fast = plan(&ReplayOptions { rate: 0.0, ..Default::default() });
        assert!(fast.iter().all(|x| x.1 == 0.0) && fast.len() == 12);
    }

    #[test]
    fn schedule_starts_at_start_and_keeps_tf_static() {
        let p = plan(&ReplayOptions { rate: 0.5, start_s: 5.0, ..Default::default() });
        let want = vec![
            ("/tf_static", 0.0),
            ("/clock", 0.0),
            ("/mats/a/state", 0.0),
            ("/clock", 10.0),
            ("/mats/a/state", 10.0),
            ("/mats/b/state", 10.0),
            ("/clock", 30.0),
            ("/mats/a/state", 30.0),
            ("/mats/events", 30.0),
        ];
        assert_eq!(p, want);
    }

    #[test]
    fn schedule_selects_topics_and_restarts_for_a_loop() {
        let topics = vec!["/clock".to_string(), "/mats/b/state".to_string()];
        let opts = ReplayOptions { start_s: 5.0, topics, ..Default::default() };
        let p = plan(&opts);
        assert_eq!(p, vec![("/clock", 0.0), ("/clock", 5.0), ("/mats/b/state", 5.0), ("/clock", 15.0)]);
        // Without a start the origin is the first selected message; a second pass starts at 0 again.
        let mut s =
            ReplaySchedule::new(&ReplayOptions { topics: vec!["/mats/b/state".into()], ..Default::default() }).unwrap();
        assert_eq!(s.offset("/mats/b/state", 10 * S), Some(Duration::ZERO));
        assert_eq!(s.offset("/mats/b/state", 12 * S), Some(Duration::from_secs(2)));
        s.restart();
        assert_eq!(s.offset("/mats/b/state", 10 * S), Some(Duration::ZERO));
        assert!(ReplaySchedule::new(&ReplayOptions { rate: -1.0, ..Default::default() }).is_err());
        assert!(ReplaySchedule::new(&ReplayOptions { start_s: f64::NAN, ..Default::default() }).is_err());
    }
}
