//! The mapping of the engine's phase events to `mats_msgs/PhaseEvent` messages, shared by the
//! recorder and the ROS 2 publisher so that the live and the recorded event streams agree
//! message for message (the mapping is described in the module doc of `record::sink`).

use super::convert::{event_kind, set_str};
use crate::interface::builtin_interfaces::Time;
use crate::interface::mats_msgs::PhaseEvent;
use crate::interface::std_msgs::Header;
use crate::mission::{PhaseEventKind, PhaseEventRecord};

/// Turns phase events (and the first print point of each vehicle) into `PhaseEvent` messages:
/// a `RUN_START` before each vehicle's first message, phase ends and jumps held until the
/// vehicle's next phase start or mass change tells their `next_phase`.
#[derive(Debug, Clone)]
pub struct EventMapper {
    frame_id: String,
    started: Vec<String>,
    pending: Vec<PhaseEvent>,
}

impl EventMapper {
    /// A mapper stamping `header.frame_id` with `frame_id` (the integration frame name).
    pub fn new(frame_id: &str) -> Self {
        EventMapper { frame_id: frame_id.to_owned(), started: Vec::new(), pending: Vec::new() }
    }

    /// Maps `e`, stamped `stamp` (its sim time); appends the messages due now to `out`, in
    /// publishing order (held phase ends first).
    pub fn event(&mut self, e: &PhaseEventRecord, stamp: Time, out: &mut Vec<PhaseEvent>) {
        let waits = matches!(e.kind, PhaseEventKind::PhaseEnd | PhaseEventKind::Jump);
        let same = self.pending.first().is_some_and(|p| p.vehicle == e.vehicle);
        match e.kind {
            PhaseEventKind::PhaseStart | PhaseEventKind::Jettison if same => self.release(Some(e.phase), out),
            _ if waits && same => {}
            _ => self.release(None, out),
        }
        let criterion = e.criterion.as_deref().unwrap_or("");
        let detail = e.detail.as_deref().unwrap_or("");
        if e.kind == PhaseEventKind::Separation && !self.is_started(&e.vehicle) {
            self.started.push(e.vehicle.clone());
            out.push(self.message(stamp, &e.vehicle, e.phase, PhaseEvent::RUN_START, criterion, detail));
            return;
        }
        self.point(&e.vehicle, e.phase, stamp, out);
        let msg = self.message(stamp, &e.vehicle, e.phase, event_kind(e.kind), criterion, detail);
        if waits {
            self.pending.push(msg);
        } else {
            out.push(msg);
        }
    }

    /// A print point of `vehicle` in `phase` at `stamp`: appends its `RUN_START` when it is
    /// the vehicle's first message.
    pub fn point(&mut self, vehicle: &str, phase: u32, stamp: Time, out: &mut Vec<PhaseEvent>) {
        if self.is_started(vehicle) {
            return;
        }
        self.started.push(vehicle.to_owned());
        out.push(self.message(stamp, vehicle, phase, PhaseEvent::RUN_START, "", ""));
    }

    /// Appends the held phase ends and jumps with `next_phase` = their own phase (the run ended
    /// or stopped).
    pub fn flush(&mut self, out: &mut Vec<PhaseEvent>) {
        self.release(None, out);
    }

    /// The message of an event of `kind` (a `PhaseEvent` constant) with `next_phase` = `phase`.
    pub fn message(
        &self,
        stamp: Time,
        vehicle: &str,
        phase: u32,
        kind: u8,
        criterion: &str,
        detail: &str,
    ) -> PhaseEvent {
        let mut m = PhaseEvent {
            header: Header { stamp, frame_id: String::new() },
            vehicle: vehicle.to_owned(),
            phase,
            next_phase: phase,
            kind,
            criterion: criterion.to_owned(),
            detail: detail.to_owned(),
        };
        set_str(&mut m.header.frame_id, &self.frame_id);
        m
    }

    fn is_started(&self, vehicle: &str) -> bool {
        self.started.iter().any(|v| v == vehicle)
    }

    fn release(&mut self, next: Option<u32>, out: &mut Vec<PhaseEvent>) {
        for mut p in self.pending.drain(..) {
            if let Some(n) = next {
                p.next_phase = n;
            }
            out.push(p);
        }
    }
}
