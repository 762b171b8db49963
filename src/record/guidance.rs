//! Guidance traffic in a recording: the engine's [`Command`] to and from the wire
//! `mats_msgs/GuidanceCommand`, and [`RecordedGuidance`], the [`GuidanceLink`] that answers a
//! re-run from a recording (`mats rerun`).
//!
//! # What a recording holds (written by [`super::RecorderSink`])
//! - `<ns>/<vehicle>/guidance/query`: every query the engine sent, once, at its sim time.
//! - `<ns>/<vehicle>/guidance/command`: every answer the link returned, exactly as received
//!   (before validation, so a rejected answer is there too), logged at the sim time of the
//!   query at which it was received. A query with no command after it timed out (or its peer
//!   was gone): the phase's policy applied, as the `TIMEOUT` event says.
//! - When a command was applied at another interrupt than the one it answers (the real-time
//!   mode applies the latest answer at a later interrupt), an `INTERRUPT` event on
//!   `<ns>/events` whose detail is `guidance command M applied at interrupt N`
//!   ([`super::applied_from_event`]); in lockstep, command M is applied at interrupt M.

use super::convert::{applied_from_event, topic_token, wire_quaternion};
use super::{read_messages, RecordError};
use crate::cosim::{AttitudeCommand, Command, GuidanceLink, GuidanceQuery, LinkAnswer, LinkError, PhaseRequest};
use crate::interface::builtin_interfaces::Time;
use crate::interface::geometry_msgs::Quaternion;
use crate::interface::mats_msgs::{self, AttitudeMode, GuidanceCommand, PhaseEvent};
use crate::interface::std_msgs::Header;
use crate::interface::{decode_cdr, InterfaceError, RosMessage};
use nalgebra::Vector3;
use std::collections::HashMap;
use std::path::Path;

/// The wire message of command `c`, stamped `stamp` (the sim time of the query it answers)
/// in `frame_id`. `Hold` is `ATTITUDE_NONE` with the identity quaternion and zero rates.
pub fn command_to_wire(c: &Command, stamp: Time, frame_id: &str) -> GuidanceCommand {
    let (attitude_mode, attitude, body_rates_rad_s) = match c.attitude {
        AttitudeCommand::Hold => (GuidanceCommand::ATTITUDE_NONE, Quaternion::default(), [0.0; 3]),
        AttitudeCommand::Quaternion(q) => (GuidanceCommand::ATTITUDE_QUATERNION, wire_quaternion(&q), [0.0; 3]),
        AttitudeCommand::BodyRates(w) => (GuidanceCommand::ATTITUDE_BODY_RATES, Quaternion::default(), [w.x, w.y, w.z]),
    };
    let (phase_request, jump_to_phase) = match c.phase_request {
        PhaseRequest::None => (GuidanceCommand::PHASE_REQUEST_NONE, 0),
        PhaseRequest::EndPhase => (GuidanceCommand::PHASE_REQUEST_END_PHASE, 0),
        PhaseRequest::Jump(p) => (GuidanceCommand::PHASE_REQUEST_JUMP, p),
    };
    GuidanceCommand {
        header: Header { stamp, frame_id: frame_id.to_string() },
        sequence: c.sequence,
        attitude_mode,
        attitude,
        body_rates_rad_s,
        throttle: c.throttle.clone(),
        engine_on: c.engine_on.clone(),
        phase_request,
        jump_to_phase,
    }
}

/// Decodes a wire command into the engine's [`Command`], the numbers exactly as they are (a
/// NaN or a non-unit quaternion is for [`Command::validate`] to refuse). Fails only on an
/// `attitude_mode` or `phase_request` that is not one of the constants.
pub fn command_from_wire(c: GuidanceCommand) -> Result<Command, InterfaceError> {
    let attitude = match AttitudeMode::try_from(c.attitude_mode)? {
        AttitudeMode::Quaternion => {
            Command::from_raw_quaternion(c.attitude.w, c.attitude.x, c.attitude.y, c.attitude.z)
        }
        AttitudeMode::BodyRates => AttitudeCommand::BodyRates(Vector3::from(c.body_rates_rad_s)),
        AttitudeMode::None => AttitudeCommand::Hold,
    };
    let phase_request = match mats_msgs::PhaseRequest::try_from(c.phase_request)? {
        mats_msgs::PhaseRequest::EndPhase => PhaseRequest::EndPhase,
        mats_msgs::PhaseRequest::Jump => PhaseRequest::Jump(c.jump_to_phase),
        mats_msgs::PhaseRequest::None => PhaseRequest::None,
    };
    Ok(Command { sequence: c.sequence, attitude, throttle: c.throttle, engine_on: c.engine_on, phase_request })
}

/// The vehicle token of a guidance topic `<ns>/<token>/guidance/{query,command}`.
fn guidance_token(topic: &str) -> Option<&str> {
    let rest = topic.strip_suffix("/guidance/command").or_else(|| topic.strip_suffix("/guidance/query"))?;
    rest.rsplit('/').next()
}

/// A [`GuidanceLink`] that answers from a recording: query N of a vehicle gets the recorded
/// command applied at interrupt N (its own sequence number in lockstep, or the one an
/// "applied at" event names), with the sequence number set to N; a query with no recorded
/// command gets [`LinkAnswer::Timeout`], so the phase's policy applies as it did. No wall
/// clock is involved: the re-run is deterministic.
#[derive(Debug, Clone, Default)]
pub struct RecordedGuidance {
    /// (vehicle topic token, interrupt sequence) → the command applied there.
    answers: HashMap<(String, u64), Command>,
    /// Queries that got no command and no timeout: a real-time interrupt where the command in
    /// effect stayed (answered [`LinkAnswer::Keep`]).
    kept: std::collections::HashSet<(String, u64)>,
    commands: usize,
    served: usize,
}

impl RecordedGuidance {
    /// Reads every `mats_msgs/GuidanceCommand` and the "applied at" events of the recording
    /// at `path`. A recording cut short is an error here: a re-run needs every answer.
    pub fn from_recording(path: impl AsRef<Path>) -> Result<Self, RecordError> {
        let path = path.as_ref();
        let mut commands: Vec<(String, Command)> = Vec::new();
        let mut moved: HashMap<(String, u64), u64> = HashMap::new();
        let mut queries: Vec<(String, u64, u64)> = Vec::new();
        let mut timeouts: std::collections::HashSet<(String, u64)> = std::collections::HashSet::new();
        for m in read_messages(path)? {
            let m = m?;
            let decode_err = |source| RecordError::Decode {
                path: path.to_path_buf(),
                topic: m.topic.to_string(),
                log_time_ns: m.log_time_ns,
                source,
            };
            if &*m.type_name == GuidanceCommand::SCHEMA.name {
                let Some(token) = guidance_token(&m.topic) else { continue };
                let wire: GuidanceCommand = decode_cdr(&m.data).map_err(decode_err)?;
                commands.push((token.to_string(), command_from_wire(wire).map_err(decode_err)?));
            } else if &*m.type_name == mats_msgs::GuidanceQuery::SCHEMA.name {
                let Some(token) = guidance_token(&m.topic) else { continue };
                let q: mats_msgs::GuidanceQuery = decode_cdr(&m.data).map_err(decode_err)?;
                queries.push((token.to_string(), q.sequence, m.log_time_ns));
            } else if &*m.type_name == PhaseEvent::SCHEMA.name {
                let e: PhaseEvent = decode_cdr(&m.data).map_err(decode_err)?;
                if e.kind == PhaseEvent::TIMEOUT {
                    timeouts.insert((topic_token(&e.vehicle), m.log_time_ns));
                }
                if let Some(a) = applied_from_event(&e) {
                    moved.insert((topic_token(&e.vehicle), a.command_sequence), a.interrupt_sequence);
                }
            }
        }
        let mut link = Self::new(commands, &moved);
        link.kept = queries
            .into_iter()
            .filter(|(token, seq, ns)| {
                !link.answers.contains_key(&(token.clone(), *seq)) && !timeouts.contains(&(token.clone(), *ns))
            })
            .map(|(token, seq, _)| (token, seq))
            .collect();
        Ok(link)
    }

    /// From `(vehicle token, command)` pairs and the moves (vehicle token, command sequence) →
    /// interrupt sequence of the "applied at" events.
    fn new(commands: Vec<(String, Command)>, moved: &HashMap<(String, u64), u64>) -> Self {
        let n = commands.len();
        let mut answers = HashMap::with_capacity(n);
        for (token, c) in commands {
            let at = moved.get(&(token.clone(), c.sequence)).copied().unwrap_or(c.sequence);
            // The first answer applied at an interrupt is the one the engine used.
            answers.entry((token, at)).or_insert(c);
        }
        RecordedGuidance { answers, kept: Default::default(), commands: n, served: 0 }
    }

    /// Commands read from the recording.
    pub fn command_count(&self) -> usize {
        self.commands
    }

    /// Queries answered with a recorded command so far.
    pub fn served(&self) -> usize {
        self.served
    }
}

impl GuidanceLink for RecordedGuidance {
    fn exchange(&mut self, query: &GuidanceQuery, _timeout_s: f64) -> Result<LinkAnswer, LinkError> {
        let key = (topic_token(query.vehicle), query.sequence);
        match self.answers.get(&key) {
            Some(c) => {
                self.served += 1;
                Ok(LinkAnswer::Command(Command { sequence: query.sequence, ..c.clone() }))
            }
            None if self.kept.contains(&key) => Ok(LinkAnswer::Keep),
            None => Ok(LinkAnswer::Timeout),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Quaternion as Q, UnitQuaternion};

    #[test]
    fn command_wire_round_trip_is_exact() {
        let raw = Command::from_raw_quaternion(0.6, 0.0, 0.0, 0.8);
        let cmds = [
            Command::hold(3),
            Command { attitude: raw, throttle: vec![0.5, 1.0], engine_on: vec![true, false], ..Command::hold(4) },
            Command {
                attitude: AttitudeCommand::BodyRates(Vector3::new(0.1, -0.2, 1e-300)),
                phase_request: PhaseRequest::Jump(30),
                ..Command::hold(5)
            },
            Command {
                attitude: AttitudeCommand::Quaternion(UnitQuaternion::new_unchecked(Q::new(0.1, 0.2, 0.3, 0.4))),
                phase_request: PhaseRequest::EndPhase,
                ..Command::hold(6)
            },
        ];
        for c in cmds {
            let wire = command_to_wire(&c, Time::from_nanos(5).unwrap(), "j2000");
            let bytes = crate::interface::encode_cdr(&wire).unwrap();
            let back: GuidanceCommand = decode_cdr(&bytes).unwrap();
            assert_eq!(command_from_wire(back).unwrap(), c);
        }
    }

    #[test]
    fn recorded_guidance_answers_by_applied_sequence() {
        let c = |s: u64, t: f64| Command { throttle: vec![t], ..Command::hold(s) };
        let moved: HashMap<(String, u64), u64> = [(("a".to_string(), 2), 4)].into_iter().collect();
        let mut link = RecordedGuidance::new(vec![("a".into(), c(1, 0.1)), ("a".into(), c(2, 0.2))], &moved);
        let s = crate::vars::Sample::kinematic(0.0, 0.0, Vector3::new(7e6, 0.0, 0.0), Vector3::zeros(), 100.0);
        let d = crate::vars::Derived::new(&s, &crate::body::CentralBody::earth_wgs84());
        let answer = |link: &mut RecordedGuidance, sequence: u64, vehicle: &str| {
            let q = GuidanceQuery {
                sequence,
                kind: crate::cosim::InterruptKind::Periodic,
                vehicle,
                phase: 10,
                state: &d,
                attitude: UnitQuaternion::identity(),
                body_rates_rad_s: Vector3::zeros(),
                sensed_accel_body_m_s2: Vector3::zeros(),
            };
            link.exchange(&q, 1.0).unwrap()
        };
        assert_eq!(answer(&mut link, 1, "a"), LinkAnswer::Command(c(1, 0.1)));
        assert_eq!(answer(&mut link, 2, "a"), LinkAnswer::Timeout);
        assert_eq!(answer(&mut link, 4, "a"), LinkAnswer::Command(c(4, 0.2)));
        assert_eq!(answer(&mut link, 1, "b"), LinkAnswer::Timeout);
        assert_eq!((link.command_count(), link.served()), (2, 2));
    }
}
