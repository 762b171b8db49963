//! The command an external guidance node gives at an interrupt, and its validation.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// How the attitude is commanded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AttitudeCommand {
    /// Keep the attitude law of the phase (or the previous command).
    Hold,
    /// Hold this attitude, body → integration frame.
    Quaternion(UnitQuaternion<f64>),
    /// Rotate at these body rates (rad/s, body axes) until the next interrupt.
    BodyRates(Vector3<f64>),
}

/// A request to the phase sequencer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhaseRequest {
    /// None.
    None,
    /// End the current phase now (go to its next phase).
    EndPhase,
    /// End the current phase and go to this phase.
    Jump(u32),
}

/// A guidance command, applied at the interrupt and held until the next one.
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// Sequence number of the query this answers.
    pub sequence: u64,
    /// Attitude command.
    pub attitude: AttitudeCommand,
    /// Throttle per engine in [0, 1]; empty keeps the phase's throttles.
    pub throttle: Vec<f64>,
    /// Engine on/off per engine; empty keeps the phase's settings.
    pub engine_on: Vec<bool>,
    /// Phase request.
    pub phase_request: PhaseRequest,
}

/// Why a command was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CommandError {
    /// A number is NaN or infinite.
    #[error("command {sequence}: {field} is not finite")]
    NotFinite {
        /// Sequence number.
        sequence: u64,
        /// Field name.
        field: &'static str,
    },
    /// The attitude quaternion's norm is off by more than the tolerance.
    #[error("command {sequence}: attitude quaternion norm {norm} is not 1 within {tol}")]
    NotUnit {
        /// Sequence number.
        sequence: u64,
        /// Its norm.
        norm: f64,
        /// Tolerance.
        tol: f64,
    },
    /// A throttle outside [0, 1].
    #[error("command {sequence}: throttle {value} of engine {engine} is outside [0, 1]")]
    Throttle {
        /// Sequence number.
        sequence: u64,
        /// Engine index.
        engine: usize,
        /// Value given.
        value: f64,
    },
    /// More engine entries than the vehicle has engines.
    #[error("command {sequence}: {given} engine entries for a vehicle with {engines} engines")]
    EngineCount {
        /// Sequence number.
        sequence: u64,
        /// Entries given.
        given: usize,
        /// Engines the vehicle has.
        engines: usize,
    },
    /// A jump to a phase that does not exist for this vehicle.
    #[error("command {sequence}: jump to unknown phase {phase}")]
    UnknownPhase {
        /// Sequence number.
        sequence: u64,
        /// Phase requested.
        phase: u32,
    },
    /// Body rates beyond a plausible bound.
    #[error("command {sequence}: body rate {rate_rad_s} rad/s exceeds {limit_rad_s} rad/s")]
    RateTooHigh {
        /// Sequence number.
        sequence: u64,
        /// Largest component given.
        rate_rad_s: f64,
        /// Limit.
        limit_rad_s: f64,
    },
}

/// Tolerance on a commanded quaternion's norm.
pub const QUATERNION_NORM_TOL: f64 = 1e-6;
/// Largest accepted commanded body rate, rad/s.
pub const MAX_BODY_RATE_RAD_S: f64 = 100.0;

impl Command {
    /// A command that changes nothing.
    pub fn hold(sequence: u64) -> Self {
        Command {
            sequence,
            attitude: AttitudeCommand::Hold,
            throttle: Vec::new(),
            engine_on: Vec::new(),
            phase_request: PhaseRequest::None,
        }
    }

    /// A command from raw wire values; the quaternion is checked, not normalised, by `validate`.
    pub fn from_raw_quaternion(w: f64, x: f64, y: f64, z: f64) -> AttitudeCommand {
        AttitudeCommand::Quaternion(UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)))
    }

    /// Check the command against the vehicle (`engines` engines) and the deck's phases
    /// (`phase_exists`); on success the quaternion is renormalised exactly.
    pub fn validate(mut self, engines: usize, phase_exists: impl Fn(u32) -> bool) -> Result<Command, CommandError> {
        let sequence = self.sequence;
        match &mut self.attitude {
            AttitudeCommand::Hold => {}
            AttitudeCommand::Quaternion(q) => {
                let c = q.quaternion().coords;
                if !c.iter().all(|x| x.is_finite()) {
                    return Err(CommandError::NotFinite { sequence, field: "attitude" });
                }
                let norm = c.norm();
                if (norm - 1.0).abs() > QUATERNION_NORM_TOL {
                    return Err(CommandError::NotUnit { sequence, norm, tol: QUATERNION_NORM_TOL });
                }
                *q = UnitQuaternion::from_quaternion(*q.quaternion());
            }
            AttitudeCommand::BodyRates(w) => {
                if !w.iter().all(|x| x.is_finite()) {
                    return Err(CommandError::NotFinite { sequence, field: "body_rates_rad_s" });
                }
                let m = w.amax();
                if m > MAX_BODY_RATE_RAD_S {
                    return Err(CommandError::RateTooHigh {
                        sequence,
                        rate_rad_s: m,
                        limit_rad_s: MAX_BODY_RATE_RAD_S,
                    });
                }
            }
        }
        if self.throttle.len() > engines {
            return Err(CommandError::EngineCount { sequence, given: self.throttle.len(), engines });
        }
        if self.engine_on.len() > engines {
            return Err(CommandError::EngineCount { sequence, given: self.engine_on.len(), engines });
        }
        for (engine, &value) in self.throttle.iter().enumerate() {
            if !value.is_finite() {
                return Err(CommandError::NotFinite { sequence, field: "throttle" });
            }
            if !(0.0..=1.0).contains(&value) {
                return Err(CommandError::Throttle { sequence, engine, value });
            }
        }
        if let PhaseRequest::Jump(phase) = self.phase_request {
            if !phase_exists(phase) {
                return Err(CommandError::UnknownPhase { sequence, phase });
            }
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_rejects_each_fault() {
        let ok = |c: Command| c.validate(2, |p| p == 10);
        let base = Command::hold(7);
        assert!(ok(base.clone()).is_ok());
        let nan = Command { attitude: Command::from_raw_quaternion(f64::NAN, 0.0, 0.0, 0.0), ..base.clone() };
        assert!(matches!(ok(nan), Err(CommandError::NotFinite { .. })));
        let long = Command { attitude: Command::from_raw_quaternion(1.1, 0.0, 0.0, 0.0), ..base.clone() };
        assert!(matches!(ok(long), Err(CommandError::NotUnit { .. })));
        let thr = Command { throttle: vec![0.5, 1.5], ..base.clone() };
        assert!(matches!(ok(thr), Err(CommandError::Throttle { engine: 1, .. })));
        let many = Command { throttle: vec![0.5; 3], ..base.clone() };
        assert!(matches!(ok(many), Err(CommandError::EngineCount { .. })));
        let jump = Command { phase_request: PhaseRequest::Jump(11), ..base.clone() };
        assert!(matches!(ok(jump), Err(CommandError::UnknownPhase { phase: 11, .. })));
        let fast = Command { attitude: AttitudeCommand::BodyRates(Vector3::new(0.0, 1e3, 0.0)), ..base };
        assert!(matches!(ok(fast), Err(CommandError::RateTooHigh { .. })));
    }

    #[test]
    fn near_unit_quaternion_is_renormalised() {
        let c = Command { attitude: Command::from_raw_quaternion(1.0 + 5e-7, 0.0, 0.0, 0.0), ..Command::hold(1) };
        let v = c.validate(0, |_| false).unwrap();
        let AttitudeCommand::Quaternion(q) = v.attitude else { panic!("quaternion kept") };
        assert_eq!(q.quaternion().norm(), 1.0);
    }
}
