//! The lockstep guidance link over two topics.
//!
//! Protocol: mats publishes a `GuidanceQuery` on `<ns>/<vehicle>/guidance/query` and blocks
//! until the `GuidanceCommand` with the same `sequence` arrives on
//! `<ns>/<vehicle>/guidance/command`. The command reader is created with the link, before any
//! query is sent, so an answer that arrives before the wait begins is kept (the CARLA tick
//! deadlock). Before the first real query the link runs the handshake: it resends a sequence-0
//! `HANDSHAKE` query every 100 ms until a sequence-0 answer arrives (the first samples after
//! discovery are lost on a volatile topic), bounded by the same timeout.
//!
//! While waiting, the link discards and counts answers with another sequence number (stale:
//! late answers to a query that timed out) and samples it cannot decode (malformed CDR, or an
//! `attitude_mode` / `phase_request` that is not a constant); extra sequence-0 answers to the
//! resent handshakes are ignored without counting. Every 50 ms it counts the discovered
//! writers of the command topic: when a peer had been seen and none is left, the answer is
//! [`LinkAnswer::Disconnected`]. A peer that exits cleanly is noticed at once; one that is
//! killed only when its DDS lease expires (Cyclone DDS: 10 s by default), so a shorter
//! timeout returns [`LinkAnswer::Timeout`] first.

use super::convert::{command_from_wire, fill_query};
use super::node::{not_in_runtime, Named};
use super::RosError;
use crate::cosim::realtime::{PeerState, PolledLink};
use crate::cosim::{Command, GuidanceLink, GuidanceQuery, InterruptKind, LinkAnswer, LinkError};
use crate::interface::mats_msgs::{self, GuidanceCommand};
use futures::{pin_mut, StreamExt};
use ros2_client::{Context, Subscription, WriteError};
use std::io;
use std::sync::Arc;
use std::time::{Duration, Instant};
use tokio::runtime::Runtime;

/// Period of the handshake resend.
const HANDSHAKE_PERIOD: Duration = Duration::from_millis(100);
/// Period of the peer-liveness check while waiting.
const LIVENESS_PERIOD: Duration = Duration::from_millis(50);
/// Bound on samples drained before a query (more would mean a peer flooding the topic).
const MAX_DRAIN: usize = 10_000;

/// Writes the absolute epoch label of sim time `t_s` (s since T = 0) into the buffer, e.g.
/// `1965-03-23T14:24:00.000000000 UTC` (for `VehicleState.epoch`).
pub type EpochLabel = Box<dyn Fn(f64, &mut String) + Send>;

/// Counters of a link.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct LinkStats {
    /// Calls to `exchange`.
    pub exchanges: u64,
    /// Exchanges answered with a command.
    pub answered: u64,
    /// Exchanges that timed out.
    pub timeouts: u64,
    /// Exchanges that found the peer gone.
    pub disconnects: u64,
    /// Answers discarded because their sequence number was not the awaited one.
    pub stale: u64,
    /// Samples discarded because they could not be decoded.
    pub malformed: u64,
    /// Handshake queries sent.
    pub handshake_queries: u64,
    /// Real-time queries not sent because the reliable send window was full.
    pub dropped_queries: u64,
    /// Whether a handshake has been answered.
    pub handshake_done: bool,
    /// Whether a peer (a writer on the command topic) has been seen.
    pub peer_seen: bool,
}

/// The ROS 2 guidance link of one vehicle (see the module doc of this file for the protocol).
/// Made by [`super::RosNode::guidance_link`].
pub struct RosGuidanceLink {
    query_pub: Named<mats_msgs::GuidanceQuery>,
    command_sub: Subscription<GuidanceCommand>,
    command_topic_dds: String,
    frame_id: String,
    engine_count: u32,
    epoch_label: Option<EpochLabel>,
    epoch_buf: String,
    msg: mats_msgs::GuidanceQuery,
    stats: LinkStats,
    ctx: Context,
    rt: Arc<Runtime>,
}

impl std::fmt::Debug for RosGuidanceLink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RosGuidanceLink")
            .field("topic", &self.query_pub.topic)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

/// What one wait ended with.
enum Waited {
    Answer(Command),
    Disconnected,
}

/// Discovered writers of other participants on a DDS topic.
fn writer_count(ctx: &Context, dds_topic: &str) -> usize {
    ctx.domain_participant()
        .discovered_writers()
        .iter()
        .filter(|w| w.publication_topic_data.topic_name == dds_topic)
        .count()
}

fn link_error(e: RosError) -> LinkError {
    LinkError::Transport(io::Error::other(e))
}

fn publish(p: &Named<mats_msgs::GuidanceQuery>, msg: &mats_msgs::GuidanceQuery) -> Result<(), LinkError> {
    match p.publisher.publish(msg.clone()) {
        Ok(()) => Ok(()),
        Err(WriteError::WouldBlock { .. }) => Err(LinkError::Transport(io::Error::new(
            io::ErrorKind::WouldBlock,
            format!("guidance query {} on `{}`: reliable send window still full", msg.sequence, p.topic),
        ))),
        Err(e) => Err(link_error(RosError::Publish { topic: p.topic.clone(), source: e.forget_data() })),
    }
}

impl RosGuidanceLink {
    pub(crate) fn new(
        rt: Arc<Runtime>,
        ctx: Context,
        query_pub: Named<mats_msgs::GuidanceQuery>,
        command_sub: Subscription<GuidanceCommand>,
        command_topic_dds: String,
        frame_id: String,
    ) -> Self {
        RosGuidanceLink {
            query_pub,
            command_sub,
            command_topic_dds,
            frame_id,
            engine_count: 0,
            epoch_label: None,
            epoch_buf: String::with_capacity(40),
            msg: mats_msgs::GuidanceQuery::default(),
            stats: LinkStats::default(),
            ctx,
            rt,
        }
    }

    /// Sets the number of engines of the vehicle's active configuration, sent as
    /// `GuidanceQuery.engine_count` (default 0).
    pub fn set_engine_count(&mut self, engines: u32) {
        self.engine_count = engines;
    }

    /// Sets how `VehicleState.epoch` is written (default: empty).
    pub fn set_epoch_label(&mut self, label: EpochLabel) {
        self.epoch_label = Some(label);
    }

    /// The counters so far.
    pub fn stats(&self) -> LinkStats {
        self.stats
    }

    /// The ROS name of the query topic.
    pub fn query_topic(&self) -> &str {
        &self.query_pub.topic
    }

    /// Takes every command already waiting and counts it (ignoring extra handshake answers).
    fn drain(&mut self) {
        for _ in 0..MAX_DRAIN {
            match self.command_sub.take() {
                Ok(Some((c, _))) if c.sequence == 0 && self.stats.handshake_done => {}
                Ok(Some(_)) => self.stats.stale += 1,
                Ok(None) => return,
                Err(_) => self.stats.malformed += 1,
            }
        }
    }

    /// Waits for the answer to `self.msg` (sent already, unless `handshake`, which sends and
    /// resends it) until `deadline`.
    fn wait(&mut self, deadline: Option<Instant>, handshake: bool) -> Result<Option<Waited>, LinkError> {
        let Self { query_pub, command_sub, command_topic_dds, msg, stats, ctx, rt, .. } = self;
        let want = msg.sequence;
        let fut = async {
            let stream = command_sub.async_stream();
            pin_mut!(stream);
            let mut live = tokio::time::interval(LIVENESS_PERIOD);
            live.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
            let mut resend = tokio::time::interval(HANDSHAKE_PERIOD);
            loop {
                tokio::select! {
                    biased;
                    item = stream.next() => match item {
                        Some(Ok((c, _info))) => {
                            stats.peer_seen = true;
                            if c.sequence == want {
                                match command_from_wire(c) {
                                    Ok(cmd) => return Ok(Waited::Answer(cmd)),
                                    // Any sequence-0 answer completes a handshake: its command is ignored.
                                    Err(_) if handshake => return Ok(Waited::Answer(Command::hold(0))),
                                    Err(_) => stats.malformed += 1,
                                }
                            } else if !(c.sequence == 0 && stats.handshake_done) {
                                stats.stale += 1;
                            }
                        }
                        Some(Err(_)) => stats.malformed += 1,
                        None => return Ok(Waited::Disconnected),
                    },
                    _ = resend.tick(), if handshake => {
                        publish(query_pub, msg)?;
                        stats.handshake_queries += 1;
                    }
                    _ = live.tick() => {
                        if writer_count(ctx, command_topic_dds) > 0 {
                            stats.peer_seen = true;
                        } else if stats.peer_seen {
                            return Ok(Waited::Disconnected);
                        }
                    }
                }
            }
        };
        rt.block_on(async {
            match deadline {
                Some(d) => tokio::time::timeout_at(d.into(), fut).await.ok().transpose(),
                None => fut.await.map(Some),
            }
        })
    }

    /// Runs the start-up handshake now (resending a sequence-0 query every 100 ms) and returns
    /// whether it was answered within `timeout_s` (0: no limit). Real-time mode calls it before
    /// the run, so the first queries are not lost to discovery.
    pub fn handshake(&mut self, timeout_s: f64) -> Result<bool, LinkError> {
        not_in_runtime().map_err(link_error)?;
        let deadline =
            (timeout_s > 0.0 && timeout_s.is_finite()).then(|| Instant::now() + Duration::from_secs_f64(timeout_s));
        set_str(&mut self.msg.header.frame_id, &self.frame_id);
        self.msg.sequence = 0;
        self.msg.interrupt = mats_msgs::GuidanceQuery::HANDSHAKE;
        self.msg.engine_count = self.engine_count;
        self.msg.timeout_s = if deadline.is_some() { timeout_s } else { 0.0 };
        let done = matches!(self.wait(deadline, true)?, Some(Waited::Answer(_)));
        self.stats.handshake_done |= done;
        Ok(done)
    }

    /// Converts one wait into an answer and counts it.
    fn answer(&mut self, w: Option<Waited>) -> LinkAnswer {
        match w {
            Some(Waited::Answer(c)) => {
                self.stats.answered += 1;
                LinkAnswer::Command(c)
            }
            Some(Waited::Disconnected) => {
                self.stats.disconnects += 1;
                LinkAnswer::Disconnected
            }
            None => {
                self.stats.timeouts += 1;
                LinkAnswer::Timeout
            }
        }
    }
}

impl GuidanceLink for RosGuidanceLink {
    /// Sends `query` and blocks until its answer, up to `timeout_s` of wall time (0 or +inf: no
    /// limit). Runs the handshake first if none has been answered (or if `query` is the
    /// handshake). Must not be called from inside an async runtime.
    fn exchange(&mut self, query: &GuidanceQuery, timeout_s: f64) -> Result<LinkAnswer, LinkError> {
        not_in_runtime().map_err(link_error)?;
        if timeout_s.is_nan() || timeout_s < 0.0 {
            return Err(LinkError::Transport(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("guidance timeout {timeout_s} s is not >= 0"),
            )));
        }
        let deadline = if timeout_s > 0.0 && timeout_s.is_finite() {
            Some(Instant::now() + Duration::from_secs_f64(timeout_s))
        } else {
            None
        };
        self.epoch_buf.clear();
        if let Some(label) = &self.epoch_label {
            label(query.state.s.t_s, &mut self.epoch_buf);
        }
        let wire_timeout_s = if deadline.is_some() { timeout_s } else { 0.0 };
        fill_query(&mut self.msg, query, &self.frame_id, &self.epoch_buf, self.engine_count, wire_timeout_s)
            .map_err(link_error)?;
        self.stats.exchanges += 1;
        let is_handshake = query.kind == InterruptKind::Handshake;
        if is_handshake || !self.stats.handshake_done {
            let (sequence, interrupt) = (self.msg.sequence, self.msg.interrupt);
            self.msg.sequence = 0;
            self.msg.interrupt = mats_msgs::GuidanceQuery::HANDSHAKE;
            let waited = self.wait(deadline, true);
            self.msg.sequence = sequence;
            self.msg.interrupt = interrupt;
            match waited? {
                Some(Waited::Answer(c)) => {
                    self.stats.handshake_done = true;
                    if is_handshake {
                        return Ok(self.answer(Some(Waited::Answer(c))));
                    }
                }
                other => return Ok(self.answer(other)),
            }
        }
        self.drain();
        publish(&self.query_pub, &self.msg)?;
        let waited = self.wait(deadline, false)?;
        Ok(self.answer(waited))
    }

    fn discarded(&self) -> u64 {
        self.stats.stale + self.stats.malformed
    }
}

fn set_str(out: &mut String, s: &str) {
    out.clear();
    out.push_str(s);
}

impl PolledLink for RosGuidanceLink {
    /// Publishes `query` without waiting; a full reliable send window drops it (counted in
    /// `dropped_queries`) rather than stall a real-time run.
    fn post(&mut self, query: &GuidanceQuery, timeout_s: f64) -> Result<(), LinkError> {
        self.epoch_buf.clear();
        if let Some(label) = &self.epoch_label {
            label(query.state.s.t_s, &mut self.epoch_buf);
        }
        let wire_timeout_s = if timeout_s > 0.0 && timeout_s.is_finite() { timeout_s } else { 0.0 };
        fill_query(&mut self.msg, query, &self.frame_id, &self.epoch_buf, self.engine_count, wire_timeout_s)
            .map_err(link_error)?;
        self.stats.exchanges += 1;
        match publish(&self.query_pub, &self.msg) {
            Err(LinkError::Transport(e)) if e.kind() == io::ErrorKind::WouldBlock => {
                self.stats.dropped_queries += 1;
                Ok(())
            }
            other => other,
        }
    }

    /// Takes every command waiting (handshake answers ignored, undecodable ones counted).
    fn poll(&mut self, _vehicle: &str, out: &mut Vec<Command>) -> Result<PeerState, LinkError> {
        for _ in 0..MAX_DRAIN {
            match self.command_sub.take() {
                Ok(Some((c, _))) => {
                    self.stats.peer_seen = true;
                    if c.sequence == 0 {
                        continue;
                    }
                    match command_from_wire(c) {
                        Ok(cmd) => {
                            self.stats.answered += 1;
                            out.push(cmd);
                        }
                        Err(_) => self.stats.malformed += 1,
                    }
                }
                Ok(None) => break,
                Err(_) => self.stats.malformed += 1,
            }
        }
        if writer_count(&self.ctx, &self.command_topic_dds) > 0 {
            self.stats.peer_seen = true;
            Ok(PeerState::Present)
        } else if self.stats.peer_seen {
            Ok(PeerState::Gone)
        } else {
            Ok(PeerState::Present)
        }
    }

    fn discarded(&self) -> u64 {
        self.stats.malformed
    }
}
