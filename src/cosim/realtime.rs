//! Real-time mode: the simulation paced to the wall clock, guidance that never blocks it.
//!
//! Two pieces, both outside the engine core, so a real-time run follows exactly the code of a
//! lockstep run and differs only in which command is applied at which interrupt:
//! - [`Pacer`], a [`Sink`]: at every print point (guidance interrupts publish one first) it
//!   sleeps until the wall clock reaches `(t − t_first) / factor` after the first point, and
//!   measures how late the simulation arrived when it could not keep up (an overrun).
//! - [`RealtimeLink`], a [`GuidanceLink`] over a [`PolledLink`]: at each interrupt it takes
//!   the commands that arrived since the last one, latches the newest valid one (the answer to
//!   an earlier query), sends the new query and returns at once. The engine then applies the
//!   latched command at this interrupt and hands the pair (this query, that command) to its
//!   sinks, so the recording says which command was applied at which interrupt and the run
//!   can be re-simulated with `mats rerun`.
//!
//! Pacing is at print points only: between two of them the integrator runs at full speed.
//! Only forward time is paced: a point whose time is not later than the latest paced one (a
//! separated stage flown after its parent, a repeated print at the same instant) passes at
//! once. Not real-time in the hard sense: the operating system's sleep resolution (about
//! 0.1 ms here) bounds the pacing accuracy.

use super::{Command, GuidanceLink, GuidanceQuery, LinkAnswer, LinkError};
use crate::mission::run::{PrintPoint, Sink};
use crate::mission::{Mission, PhaseEventRecord};
use std::time::{Duration, Instant};

/// A wall clock that can be waited on; the system's in runs, a fake one in tests.
pub trait WallClock {
    /// Time since a fixed origin.
    fn now(&self) -> Duration;
    /// Returns once `now() >= t`.
    fn sleep_until(&mut self, t: Duration);
}

/// The system's monotonic clock (`std::time::Instant`), origin at creation.
#[derive(Debug, Clone, Copy)]
pub struct SystemClock {
    origin: Instant,
}

impl Default for SystemClock {
    fn default() -> Self {
        SystemClock { origin: Instant::now() }
    }
}

impl WallClock for SystemClock {
    fn now(&self) -> Duration {
        self.origin.elapsed()
    }

    fn sleep_until(&mut self, t: Duration) {
        loop {
            let now = self.now();
            if now >= t {
                return;
            }
            std::thread::sleep(t - now);
        }
    }
}

/// Why a real-time configuration is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RealtimeError {
    /// The pacing factor is not a finite positive number.
    #[error("real-time factor {0} must be finite and > 0 (0 means lockstep, handled by the caller)")]
    Factor(f64),
}

/// What the pacing measured (units: s of wall time unless named otherwise).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct PacingStats {
    /// Sim seconds per wall second asked for.
    pub factor: f64,
    /// Print points that advanced the paced time.
    pub paced_points: u64,
    /// Paced points the simulation reached after their wall-clock due time.
    pub overruns: u64,
    /// Largest lateness of an overrun, s.
    pub max_lateness_s: f64,
    /// Sum of the lateness of all overruns, s.
    pub total_lateness_s: f64,
    /// Sim time from the first to the last paced point, s.
    pub sim_span_s: f64,
    /// Wall time from the first to the last paced point, s.
    pub wall_span_s: f64,
}

impl PacingStats {
    /// Mean lateness of the overruns, s (0 without overruns).
    pub fn mean_lateness_s(&self) -> f64 {
        if self.overruns == 0 {
            0.0
        } else {
            self.total_lateness_s / self.overruns as f64
        }
    }
}

/// Paces print points to the wall clock (see the module doc).
#[derive(Debug)]
pub struct Pacer<C: WallClock> {
    clock: C,
    /// Sim time and wall time of the first paced point.
    anchor: Option<(f64, Duration)>,
    latest_s: f64,
    stats: PacingStats,
}

impl<C: WallClock> Pacer<C> {
    /// A pacer running `factor` sim seconds per wall second (5: five times faster than real
    /// time; 0.5: half speed).
    pub fn new(factor: f64, clock: C) -> Result<Self, RealtimeError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(RealtimeError::Factor(factor));
        }
        Ok(Pacer {
            clock,
            anchor: None,
            latest_s: f64::NEG_INFINITY,
            stats: PacingStats { factor, ..Default::default() },
        })
    }

    /// Waits until sim time `t_s` is due on the wall clock, or counts how late it is.
    pub fn pace(&mut self, t_s: f64) {
        if t_s <= self.latest_s || !t_s.is_finite() {
            return;
        }
        self.latest_s = t_s;
        let now = self.clock.now();
        let (t0, w0) = *self.anchor.get_or_insert((t_s, now));
        let due = w0 + Duration::from_secs_f64((t_s - t0) / self.stats.factor);
        let s = &mut self.stats;
        s.paced_points += 1;
        if now < due {
            self.clock.sleep_until(due);
        } else if now > due {
            let late = (now - due).as_secs_f64();
            s.overruns += 1;
            s.total_lateness_s += late;
            s.max_lateness_s = s.max_lateness_s.max(late);
        }
        s.sim_span_s = t_s - t0;
        s.wall_span_s = (self.clock.now() - w0).as_secs_f64();
    }

    /// What was measured so far.
    pub fn stats(&self) -> PacingStats {
        self.stats
    }
}

impl<C: WallClock> Sink for Pacer<C> {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        self.pace(p.d.s.t_s);
        Ok(())
    }

    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

/// Whether the guidance peer is still there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeerState {
    /// A peer is (or may yet be) there.
    Present,
    /// A peer was seen and has left.
    Gone,
}

/// A guidance link that sends without waiting and is polled for what arrived (real-time mode).
pub trait PolledLink {
    /// Sends `query` and returns at once; `timeout_s` is only told to the peer.
    fn post(&mut self, query: &GuidanceQuery, timeout_s: f64) -> Result<(), LinkError>;
    /// Appends the decodable commands received for `vehicle` since the last call, in arrival
    /// order, and says whether the peer is still there. Never blocks.
    fn poll(&mut self, vehicle: &str, out: &mut Vec<Command>) -> Result<PeerState, LinkError>;
    /// Samples the transport discarded so far (undecodable).
    fn discarded(&self) -> u64 {
        0
    }
}

impl<L: PolledLink + ?Sized> PolledLink for &mut L {
    fn post(&mut self, query: &GuidanceQuery, timeout_s: f64) -> Result<(), LinkError> {
        (**self).post(query, timeout_s)
    }
    fn poll(&mut self, vehicle: &str, out: &mut Vec<Command>) -> Result<PeerState, LinkError> {
        (**self).poll(vehicle, out)
    }
    fn discarded(&self) -> u64 {
        (**self).discarded()
    }
}

/// Checks a command for a vehicle as the engine will (engines, known phase): used to pick the
/// newest *valid* command.
pub type Validator = Box<dyn Fn(&str, &Command) -> bool>;

/// The validator of `mission`: [`Command::validate`] with the vehicle's engine count and the
/// phases of that vehicle.
pub fn mission_validator(mission: &Mission) -> Validator {
    let engines: Vec<(String, usize, usize)> =
        mission.vehicles.iter().enumerate().map(|(i, v)| (v.name.clone(), i, v.engines.len())).collect();
    let phases: Vec<(u32, usize)> = mission.phases.iter().map(|p| (p.id, p.vehicle)).collect();
    Box::new(move |vehicle, c| {
        let Some(&(_, vi, n)) = engines.iter().find(|(name, _, _)| name == vehicle) else {
            return false;
        };
        c.clone().validate(n, |id| phases.iter().any(|&(p, v)| p == id && v == vi)).is_ok()
    })
}

/// Counters of a [`RealtimeLink`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct LatchStats {
    /// Interrupts serviced.
    pub interrupts: u64,
    /// Interrupts at which a new command was latched (valid, or the newest invalid one handed
    /// to the engine to reject).
    pub latched: u64,
    /// Interrupts with no new command (the one in effect stays).
    pub kept: u64,
    /// Valid commands never applied because a newer valid one arrived before the interrupt.
    pub superseded: u64,
    /// Invalid commands dropped because a newer valid one was latched instead.
    pub rejected: u64,
    /// Commands whose sequence number answers no outstanding query (already applied, or never
    /// sent for this vehicle).
    pub stale: u64,
    /// Interrupts answered with a timeout.
    pub timeouts: u64,
    /// Interrupts answered with a lost peer.
    pub disconnects: u64,
}

/// Per-vehicle latch state.
#[derive(Debug, Default)]
struct Latch {
    vehicle: String,
    /// Sequence of the newest command latched (0: none).
    applied: u64,
    /// Sequence of the newest query sent.
    posted: u64,
    /// Wall time since which no command has arrived while a query was outstanding.
    waiting_since: Option<Duration>,
}

/// Real-time guidance (see the module doc): latches the newest valid command at each interrupt.
///
/// A command answers an outstanding query when its sequence is above the last latched one and
/// at most the last one sent for the vehicle; others are stale. When no command has arrived for
/// `timeout_s` of wall time while a query was outstanding, the answer is a timeout (the phase's
/// policy applies; at most once per `timeout_s`); a peer that left gives `Disconnected`.
pub struct RealtimeLink<L: PolledLink, C: WallClock> {
    inner: L,
    clock: C,
    validate: Validator,
    latches: Vec<Latch>,
    buf: Vec<Command>,
    stats: LatchStats,
}

impl<L: PolledLink, C: WallClock> RealtimeLink<L, C> {
    /// Wraps `inner`; `validate` tells valid commands (see [`mission_validator`]).
    pub fn new(inner: L, clock: C, validate: Validator) -> Self {
        RealtimeLink {
            inner,
            clock,
            validate,
            latches: Vec::new(),
            buf: Vec::with_capacity(16),
            stats: LatchStats::default(),
        }
    }

    /// The counters so far.
    pub fn stats(&self) -> LatchStats {
        self.stats
    }

    /// The wrapped link.
    pub fn inner(&self) -> &L {
        &self.inner
    }

    fn latch_index(&mut self, vehicle: &str) -> usize {
        match self.latches.iter().position(|l| l.vehicle == vehicle) {
            Some(i) => i,
            None => {
                self.latches.push(Latch { vehicle: vehicle.to_owned(), ..Latch::default() });
                self.latches.len() - 1
            }
        }
    }
}

impl<L: PolledLink, C: WallClock> GuidanceLink for RealtimeLink<L, C> {
    fn exchange(&mut self, query: &GuidanceQuery, timeout_s: f64) -> Result<LinkAnswer, LinkError> {
        let li = self.latch_index(query.vehicle);
        self.buf.clear();
        let peer = self.inner.poll(query.vehicle, &mut self.buf)?;
        let now = self.clock.now();
        let Self { validate, latches, buf, stats, .. } = self;
        let latch = &mut latches[li];
        stats.interrupts += 1;
        // The newest valid answer wins; ties on the sequence go to the later arrival.
        let mut valid: Option<usize> = None;
        let mut newest_invalid: Option<usize> = None;
        let (mut fresh, mut valid_count) = (0u64, 0u64);
        for (i, c) in buf.iter().enumerate() {
            if c.sequence <= latch.applied || c.sequence > latch.posted {
                stats.stale += 1;
                continue;
            }
            fresh += 1;
            let ok = validate(query.vehicle, c);
            valid_count += u64::from(ok);
            let slot = if ok { &mut valid } else { &mut newest_invalid };
            if slot.is_none_or(|j| buf[j].sequence <= c.sequence) {
                *slot = Some(i);
            }
        }
        if fresh > 0 {
            latch.waiting_since = None;
        }
        let answer = match valid.or(newest_invalid) {
            Some(i) => {
                // Valid commands other than the latched one were superseded; with none valid,
                // the newest invalid one goes to the engine (which rejects it: event + policy).
                stats.superseded += valid_count.saturating_sub(1);
                stats.rejected += fresh - valid_count - u64::from(valid.is_none());
                stats.latched += 1;
                latch.applied = buf[i].sequence;
                LinkAnswer::Command(buf[i].clone())
            }
            None if peer == PeerState::Gone => {
                stats.disconnects += 1;
                LinkAnswer::Disconnected
            }
            None => {
                let limit = (timeout_s > 0.0 && timeout_s.is_finite()).then(|| Duration::from_secs_f64(timeout_s));
                match (latch.waiting_since, limit) {
                    (Some(since), Some(limit)) if now.saturating_sub(since) > limit => {
                        stats.timeouts += 1;
                        latch.waiting_since = None;
                        LinkAnswer::Timeout
                    }
                    _ => {
                        stats.kept += 1;
                        LinkAnswer::Keep
                    }
                }
            }
        };
        self.inner.post(query, timeout_s)?;
        let latch = &mut self.latches[li];
        latch.posted = latch.posted.max(query.sequence);
        latch.waiting_since.get_or_insert(now);
        Ok(answer)
    }

    fn discarded(&self) -> u64 {
        self.inner.discarded() + self.stats.stale
    }

    fn latching(&self) -> bool {
        true
    }
}

#[cfg(test)]
#[path = "realtime_tests.rs"]
mod tests;
