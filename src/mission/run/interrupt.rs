//! Guidance interrupts of the run loop: publish the state, query the link, validate the
//! answer, apply it or the phase's timeout policy.

use super::*;
use crate::dynamics::six_dof::autopilot::AttitudeTarget;

/// How a guidance command ends a phase: the reason (as criterion text) and the phase to jump to.
pub(super) type PhaseStop = (Vec<String>, Option<u32>);

/// Service one guidance interrupt: publish the state (a print point), send the query, validate
/// and apply the answer or the phase's policy. Returns `Some((criterion text, jump))` when the
/// command ends the phase.
#[allow(clippy::too_many_arguments)]
pub(super) fn interrupt(
    env: &Env,
    vehicle: &crate::mission::Vehicle,
    phase: &Phase,
    g: &crate::phase::GuidanceConfig,
    kind: InterruptKind,
    d: &Derived,
    sys: &mut Flight,
    sink: &mut dyn Sink,
    summary: &mut RunSummary,
) -> Result<Option<PhaseStop>, RunError> {
    let name = vehicle.name.as_str();
    let t = d.s.t_s;
    sink.print_point(&PrintPoint { vehicle: name, phase: phase.id, d })?;
    let sequence = env.sequence.get() + 1;
    env.sequence.set(sequence);
    let query = GuidanceQuery {
        sequence,
        kind,
        vehicle: name,
        phase: phase.id,
        state: d,
        attitude: d.s.attitude,
        body_rates_rad_s: d.s.omega_body_rad_s,
        sensed_accel_body_m_s2: d.s.sensed_accel_body_m_s2,
    };
    let (answer, latching) = {
        let mut link = env.link.borrow_mut();
        (link.exchange(&query, g.timeout_s)?, link.latching())
    };
    if let LinkAnswer::Command(c) = &answer {
        sink.guidance_answer(&query, c)?;
    }
    let event =
        |sink: &mut dyn Sink, summary: &mut RunSummary, kind: PhaseEventKind, detail: String| -> Result<(), RunError> {
            let ev = PhaseEventRecord {
                t_s: t,
                vehicle: name.into(),
                phase: phase.id,
                kind,
                criterion: None,
                detail: Some(detail),
            };
            sink.event(&ev)?;
            summary.events.push(ev);
            Ok(())
        };
    let engines = vehicle.engines.len();
    let has_autopilot = vehicle.rigid_body.as_ref().is_some_and(|rb| rb.autopilot.is_some());
    let mission = env.mission;
    let outcome: Result<Command, (PhaseEventKind, String)> = match answer {
        // Real-time mode: nothing new arrived; the command in effect stays.
        LinkAnswer::Keep => {
            sink.guidance(&query, None)?;
            return Ok(None);
        }
        LinkAnswer::Command(c) if c.sequence != sequence && !(latching && c.sequence < sequence) => Err((
            PhaseEventKind::CommandRejected,
            format!("answer carries sequence {} for query {sequence}", c.sequence),
        )),
        LinkAnswer::Command(c) if phase.six_dof && !matches!(c.attitude, AttitudeCommand::Hold) && !has_autopilot => {
            Err((
                PhaseEventKind::CommandRejected,
                format!(
                    "command {}: phase {} is 6DOF and vehicle {name} has no autopilot \
                     ([vehicle.{name}.rigid_body.autopilot]), so its attitude follows the moments; send \
                     throttle, engine and phase requests with attitude hold",
                    c.sequence, phase.id
                ),
            ))
        }
        LinkAnswer::Command(c) => c
            .validate(engines, |p| mission.phase(p).is_some_and(|q| q.vehicle == phase.vehicle))
            .map_err(|e| (PhaseEventKind::CommandRejected, e.to_string())),
        LinkAnswer::Timeout => {
            Err((PhaseEventKind::Timeout, format!("no answer to query {sequence} within {} s", g.timeout_s)))
        }
        LinkAnswer::Disconnected => {
            Err((PhaseEventKind::Timeout, format!("guidance peer disconnected at query {sequence}")))
        }
    };
    let command = match outcome {
        Ok(c) => {
            let detail = if c.sequence == sequence {
                format!("query {sequence} answered")
            } else {
                format!("query {sequence}: latched command {} applied", c.sequence)
            };
            event(sink, summary, PhaseEventKind::Interrupt, detail)?;
            c
        }
        Err((kind, reason)) => {
            event(sink, summary, kind, format!("{reason}; policy {}", g.policy_name))?;
            match &g.policy {
                TimeoutPolicy::Abort => {
                    return Err(RunError::GuidanceAbort {
                        vehicle: name.into(),
                        phase: phase.id,
                        t_s: t,
                        sequence,
                        reason,
                    });
                }
                TimeoutPolicy::Hold => {
                    sink.guidance(&query, None)?;
                    return Ok(None);
                }
                TimeoutPolicy::Default(c) => Command { sequence, ..c.clone() },
            }
        }
    };
    sink.guidance(&query, Some(&command))?;
    apply_command(&command, d, sys);
    match command.phase_request {
        PhaseRequest::None => Ok(None),
        PhaseRequest::EndPhase => {
            event(sink, summary, PhaseEventKind::Jump, format!("guidance command {sequence} ends the phase"))?;
            Ok(Some((vec![format!("guidance command {sequence}: end phase")], None)))
        }
        PhaseRequest::Jump(to) => {
            event(sink, summary, PhaseEventKind::Jump, format!("guidance command {sequence} jumps to phase {to}"))?;
            Ok(Some((vec![format!("guidance command {sequence}: jump to phase {to}")], Some(to))))
        }
    }
}

/// Apply a validated command to the phase's propulsion and steering (the autopilot's target
/// in a 6DOF phase); it holds until the next.
fn apply_command(c: &Command, d: &Derived, sys: &mut Flight) {
    if let Some(rb) = sys.rigid.as_mut() {
        match c.attitude {
            AttitudeCommand::Hold => {}
            AttitudeCommand::Quaternion(q) => rb.target = Some(AttitudeTarget::Attitude(q)),
            AttitudeCommand::BodyRates(w) => {
                rb.target = Some(AttitudeTarget::Rates { start: d.s.attitude, t0_s: d.s.t_s, omega_body_rad_s: w })
            }
        }
    }
    let Some(p) = sys.tr.prop.as_mut() else { return };
    match c.attitude {
        AttitudeCommand::Hold => {}
        AttitudeCommand::Quaternion(q) => p.steering = Steering::Fixed(q),
        AttitudeCommand::BodyRates(w) => {
            p.start_attitude = d.s.attitude;
            p.start_t_s = d.s.t_s;
            p.steering = Steering::BodyRates(w);
        }
    }
    for (i, t) in c.throttle.iter().enumerate() {
        p.config.throttle[i] = *t;
    }
    for (i, on) in c.engine_on.iter().enumerate() {
        p.config.engines_on[i] = *on;
    }
}
