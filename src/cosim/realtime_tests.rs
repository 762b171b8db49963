//! Real-time pacing and latch semantics with a fake clock and a fake link (no DDS, no sleep).

use super::*;
use crate::cosim::{AttitudeCommand, InterruptKind};
use crate::vars::{Derived, Sample};
use nalgebra::{UnitQuaternion, Vector3};
use std::cell::{Cell, RefCell};
use std::rc::Rc;

/// A clock the test moves by hand; sleeping jumps to the due time.
#[derive(Clone, Default)]
struct FakeClock(Rc<Cell<Duration>>);

impl FakeClock {
    fn advance_s(&self, s: f64) {
        self.0.set(self.0.get() + Duration::from_secs_f64(s));
    }
}

impl WallClock for FakeClock {
    fn now(&self) -> Duration {
        self.0.get()
    }
    fn sleep_until(&mut self, t: Duration) {
        if t > self.0.get() {
            self.0.set(t);
        }
    }
}

#[test]
fn regress_pacer_sleeps_to_due_times_exactly() {
    let clock = FakeClock::default();
    let mut p = Pacer::new(5.0, clock.clone()).unwrap();
    for k in 0..=10 {
        p.pace(k as f64);
        // Due at k / 5 s after the first point.
        assert_eq!(clock.now(), Duration::from_secs_f64(k as f64 / 5.0), "point {k}");
    }
    let s = p.stats();
    assert_eq!((s.paced_points, s.overruns), (11, 0));
    assert_eq!((s.sim_span_s, s.wall_span_s), (10.0, 2.0));
    // Points not later than the latest pass at once (a stage flown after its parent).
    p.pace(3.0);
    p.pace(10.0);
    assert_eq!((clock.now(), p.stats().paced_points), (Duration::from_secs(2), 11));
}

#[test]
fn regress_pacer_counts_overruns_with_their_lateness() {
    let clock = FakeClock::default();
    let mut p = Pacer::new(1.0, clock.clone()).unwrap();
    p.pace(0.0);
    p.pace(1.0); // sleeps to 1.0 s
    clock.advance_s(1.5); // the step to t = 2 took 1.5 s of wall time: 0.5 s late
    p.pace(2.0);
    clock.advance_s(0.1); // on time again: due 3.0 s, now 2.6 s
    p.pace(3.0);
    assert_eq!(clock.now(), Duration::from_secs(3));
    clock.advance_s(1.25); // due 4.0 s, now 4.25 s
    p.pace(4.0);
    let s = p.stats();
    assert_eq!(s.overruns, 2);
    assert!((s.max_lateness_s - 0.5).abs() < 1e-9, "{s:?}");
    assert!((s.mean_lateness_s() - 0.375).abs() < 1e-9, "{s:?}");
}

#[test]
fn pacer_refuses_bad_factors() {
    for f in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(Pacer::new(f, FakeClock::default()).is_err(), "{f}");
    }
}

/// A link that delivers what the test puts in its inbox at the next poll.
#[derive(Clone, Default)]
struct FakeLink {
    inbox: Rc<RefCell<Vec<Command>>>,
    posted: Rc<RefCell<Vec<u64>>>,
    gone: Rc<Cell<bool>>,
}

impl PolledLink for FakeLink {
    fn post(&mut self, query: &GuidanceQuery, _timeout_s: f64) -> Result<(), LinkError> {
        self.posted.borrow_mut().push(query.sequence);
        Ok(())
    }
    fn poll(&mut self, _vehicle: &str, out: &mut Vec<Command>) -> Result<PeerState, LinkError> {
        out.append(&mut self.inbox.borrow_mut());
        Ok(if self.gone.get() { PeerState::Gone } else { PeerState::Present })
    }
}

fn state() -> Derived {
    let s = Sample::kinematic(0.0, 0.0, Vector3::new(7.0e6, 0.0, 0.0), Vector3::new(0.0, 7.5e3, 0.0), 100.0);
    Derived::new(&s, &crate::body::CentralBody::earth_wgs84())
}

fn query(seq: u64, d: &Derived) -> GuidanceQuery<'_> {
    GuidanceQuery {
        sequence: seq,
        kind: InterruptKind::Periodic,
        vehicle: "v",
        phase: 10,
        state: d,
        attitude: UnitQuaternion::identity(),
        body_rates_rad_s: Vector3::zeros(),
        sensed_accel_body_m_s2: Vector3::zeros(),
    }
}

fn throttle(seq: u64, t: f64) -> Command {
    Command { throttle: vec![t], ..Command::hold(seq) }
}

/// Valid: one engine, throttle in [0, 1].
fn rig() -> (RealtimeLink<FakeLink, FakeClock>, FakeLink, FakeClock) {
    let link = FakeLink::default();
    let clock = FakeClock::default();
    let validate: Validator = Box::new(|_, c| c.clone().validate(1, |_| false).is_ok());
    (RealtimeLink::new(link.clone(), clock.clone(), validate), link, clock)
}

#[test]
fn latch_applies_the_newest_valid_answer_at_the_next_interrupt() {
    let (mut rt, link, _clock) = rig();
    let d = state();
    // Nothing sent yet: nothing to latch; the query goes out without waiting.
    assert_eq!(rt.exchange(&query(1, &d), 5.0).unwrap(), LinkAnswer::Keep);
    assert_eq!(*link.posted.borrow(), [1]);
    // The answer to 1 arrives: applied at interrupt 2, with its own sequence number.
    link.inbox.borrow_mut().push(throttle(1, 0.3));
    assert_eq!(rt.exchange(&query(2, &d), 5.0).unwrap(), LinkAnswer::Command(throttle(1, 0.3)));
    // An "answer" to 3 before query 3 was sent is stale; the answer to 2 is latched.
    link.inbox.borrow_mut().push(throttle(3, 0.9));
    link.inbox.borrow_mut().push(throttle(2, 0.4));
    assert_eq!(rt.exchange(&query(3, &d), 5.0).unwrap(), LinkAnswer::Command(throttle(2, 0.4)));
    assert_eq!(rt.stats().stale, 1);
    // Two valid answers (4 then 5) and a newer invalid one (6): the newest valid, 5, is latched.
    for q in 4..=6 {
        assert_eq!(rt.exchange(&query(q, &d), 5.0).unwrap(), LinkAnswer::Keep);
    }
    link.inbox.borrow_mut().extend([throttle(4, 0.1), throttle(5, 0.2), throttle(6, 1.5)]);
    assert_eq!(rt.exchange(&query(7, &d), 5.0).unwrap(), LinkAnswer::Command(throttle(5, 0.2)));
    // Answers at or below the latched one are stale: 4 again, and 3 (late).
    link.inbox.borrow_mut().extend([throttle(4, 0.1), throttle(3, 0.9)]);
    assert_eq!(rt.exchange(&query(8, &d), 5.0).unwrap(), LinkAnswer::Keep);
    let s = rt.stats();
    assert_eq!((s.interrupts, s.latched, s.superseded, s.rejected, s.stale), (8, 3, 1, 1, 3), "{s:?}");
    assert_eq!(rt.discarded(), 3);
    assert!(rt.latching());
}

#[test]
fn latch_hands_an_invalid_newest_answer_to_the_engine() {
    let (mut rt, link, _clock) = rig();
    let d = state();
    rt.exchange(&query(1, &d), 5.0).unwrap();
    link.inbox.borrow_mut().push(throttle(1, 2.0));
    // No valid answer: the invalid one goes to the engine, which rejects it with an event.
    assert_eq!(rt.exchange(&query(2, &d), 5.0).unwrap(), LinkAnswer::Command(throttle(1, 2.0)));
    let bad =
        Command { attitude: AttitudeCommand::BodyRates(Vector3::new(f64::INFINITY, 0.0, 0.0)), ..Command::hold(2) };
    link.inbox.borrow_mut().extend([throttle(2, 3.0), bad.clone()]);
    assert_eq!(rt.exchange(&query(3, &d), 5.0).unwrap(), LinkAnswer::Command(bad));
    assert_eq!(rt.stats().rejected, 1);
}

#[test]
fn latch_times_out_once_per_timeout_and_notices_a_lost_peer() {
    let (mut rt, link, clock) = rig();
    let d = state();
    assert_eq!(rt.exchange(&query(1, &d), 1.0).unwrap(), LinkAnswer::Keep);
    clock.advance_s(0.6);
    assert_eq!(rt.exchange(&query(2, &d), 1.0).unwrap(), LinkAnswer::Keep);
    clock.advance_s(0.6); // 1.2 s since query 1 with no answer
    assert_eq!(rt.exchange(&query(3, &d), 1.0).unwrap(), LinkAnswer::Timeout);
    clock.advance_s(0.6); // the wait restarts at the timeout
    assert_eq!(rt.exchange(&query(4, &d), 1.0).unwrap(), LinkAnswer::Keep);
    // An answer restarts it too.
    link.inbox.borrow_mut().push(throttle(4, 0.5));
    clock.advance_s(0.6);
    assert_eq!(rt.exchange(&query(5, &d), 1.0).unwrap(), LinkAnswer::Command(throttle(4, 0.5)));
    clock.advance_s(0.9);
    assert_eq!(rt.exchange(&query(6, &d), 1.0).unwrap(), LinkAnswer::Keep);
    // Timeout 0 waits without limit.
    clock.advance_s(100.0);
    assert_eq!(rt.exchange(&query(7, &d), 0.0).unwrap(), LinkAnswer::Keep);
    link.gone.set(true);
    assert_eq!(rt.exchange(&query(8, &d), 1.0).unwrap(), LinkAnswer::Disconnected);
    let s = rt.stats();
    assert_eq!((s.timeouts, s.disconnects, s.kept), (1, 1, 5), "{s:?}");
}
