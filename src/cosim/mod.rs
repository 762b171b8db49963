//! Co-simulation: the engine's side of guidance interrupts.
//!
//! At a guidance interrupt the engine hands a [`GuidanceQuery`] (sequence number, interrupt
//! kind, vehicle state) to a [`GuidanceLink`] and waits for its [`LinkAnswer`]. The command in
//! an answer is validated here ([`Command::validate`]) and then held until the next interrupt.
//! Links: [`NoGuidance`] (no external node), [`ScriptedGuidance`] (commands from a deck table
//! or a recording, for offline tests and `mats rerun`), the ROS 2 link in `ros/`, and
//! [`RealtimeLink`] (real-time mode: latch, never block; with [`Pacer`], see [`realtime`]). This module
//! never mentions ROS, tokio or MCAP.

mod command;
pub mod realtime;
mod scripted;

pub use command::{AttitudeCommand, Command, CommandError, PhaseRequest};
pub use realtime::{Pacer, PacingStats, PolledLink, RealtimeLink, SystemClock};
pub use scripted::ScriptedGuidance;

use crate::vars::Derived;
use nalgebra::{UnitQuaternion, Vector3};

/// Why an interrupt was raised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InterruptKind {
    /// Start-up handshake before the first real query (the answer carries no command).
    Handshake,
    /// The phase's periodic interrupt (every N seconds of simulation time).
    Periodic,
    /// A phase has just started.
    PhaseStart,
    /// A phase has just ended.
    PhaseEnd,
}

impl InterruptKind {
    /// The wire code (`mats_msgs/GuidanceQuery` constants).
    pub fn code(self) -> u8 {
        match self {
            InterruptKind::Handshake => 0,
            InterruptKind::Periodic => 1,
            InterruptKind::PhaseStart => 2,
            InterruptKind::PhaseEnd => 3,
        }
    }
}

/// What the engine sends at an interrupt.
#[derive(Debug, Clone, Copy)]
pub struct GuidanceQuery<'a> {
    /// Interrupt sequence number, increasing from 1 within a run (0 is the handshake).
    pub sequence: u64,
    /// Why.
    pub kind: InterruptKind,
    /// Vehicle name.
    pub vehicle: &'a str,
    /// Current phase id.
    pub phase: u32,
    /// The state and everything derived from it.
    pub state: &'a Derived,
    /// Attitude, body → integration frame.
    pub attitude: UnitQuaternion<f64>,
    /// Body angular rates, rad/s, body axes.
    pub body_rates_rad_s: Vector3<f64>,
    /// Sensed (non-gravitational) acceleration in body axes, m/s².
    pub sensed_accel_body_m_s2: Vector3<f64>,
}

/// What a link returns for one query.
#[derive(Debug, Clone, PartialEq)]
pub enum LinkAnswer {
    /// A command with the query's sequence number.
    Command(Command),
    /// No answer within the phase's timeout.
    Timeout,
    /// The peer is gone (process died, link closed).
    Disconnected,
    /// No new command since the last interrupt (real-time mode): the command in effect stays.
    /// Not a fault: no event, no policy.
    Keep,
}

/// Why a link failed outright (not a timeout: those are answers).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LinkError {
    /// Transport failure.
    #[error("guidance link transport: {0}")]
    Transport(#[from] std::io::Error),
}

/// The engine's view of an external guidance node.
pub trait GuidanceLink {
    /// Send `query` and wait (up to `timeout_s` of wall time, when the link is real-time) for
    /// the command with the same sequence number.
    fn exchange(&mut self, query: &GuidanceQuery, timeout_s: f64) -> Result<LinkAnswer, LinkError>;
    /// Stale or malformed messages discarded so far.
    fn discarded(&self) -> u64 {
        0
    }
    /// Whether an answer may carry the sequence number of an earlier query (real-time mode:
    /// the command latched at this interrupt answers a query sent before). Default false:
    /// every answer must carry the query's own sequence number.
    fn latching(&self) -> bool {
        false
    }
}

/// No external guidance: every query is answered with an empty command at once.
#[derive(Debug, Default)]
pub struct NoGuidance;

impl GuidanceLink for NoGuidance {
    fn exchange(&mut self, query: &GuidanceQuery, _timeout_s: f64) -> Result<LinkAnswer, LinkError> {
        Ok(LinkAnswer::Command(Command::hold(query.sequence)))
    }
}

/// What the engine does when a query times out or its answer is invalid.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeoutPolicy {
    /// Stop the run cleanly (outputs finalized) with an error.
    Abort,
    /// Keep the last accepted command and log an event.
    Hold,
    /// Apply this command (from the deck).
    Default(Command),
}
