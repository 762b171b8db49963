//! Real-time mode end to end in the engine, without DDS: a deck with guidance interrupts flown
//! with the wall-clock pacer (factor 5) and the latching link over a fake peer that answers
//! every query at once. Checks the pacing against the wall clock, that each command is applied
//! at the interrupt after the one it answers and reaches the sinks as that (query, command)
//! pair, and that a lockstep re-run with those pairs reproduces the trajectory bit for bit.

use mats::cosim::realtime::{mission_validator, PeerState, PolledLink};
use mats::cosim::{Command, GuidanceQuery, LinkError, Pacer, RealtimeLink, ScriptedGuidance, SystemClock};
use mats::mission::run::{PrintPoint, Sink};
use mats::mission::{PhaseEventKind, PhaseEventRecord};
use std::time::Instant;

const DECK: &str = r#"
[mission]
name = "guided_realtime"
epoch = "2000-01-01T12:00:00 TT"
[vehicle.r]
mass_kg = 1000.0
propellant_kg = 600.0
[[vehicle.r.engines]]
name = "e"
thrust_vac_n = 10000.0
isp_vac_s = 300.0
[vehicle.r.initial.cartesian]
r_m = [7.0e6, 0.0, 0.0]
v_m_s = [0.0, 7.5e3, 0.0]
[phase.10]
integrator = "dopri54"
rel_tol = 1e-12
gravity = { model = "point" }
drag = false
engines_on = true
steering = { law = "inertial_hold" }
print_interval_s = 0.25
guidance = { every_s = 0.5, at_phase_start = true, timeout_s = 5.0, on_timeout = "hold" }
end = [{ var = "t_phase_s", op = "reach", value = 5.0 }]
"#;

/// A peer that answers query k with throttle 0.1 + 0.08 (k mod 10), delivered at the next poll.
#[derive(Default)]
struct InstantPeer {
    inbox: Vec<Command>,
}

fn answer(seq: u64) -> Command {
    Command { throttle: vec![0.1 + 0.08 * (seq % 10) as f64], ..Command::hold(seq) }
}

impl PolledLink for InstantPeer {
    fn post(&mut self, query: &GuidanceQuery, _timeout_s: f64) -> Result<(), LinkError> {
        self.inbox.push(answer(query.sequence));
        Ok(())
    }
    fn poll(&mut self, _vehicle: &str, out: &mut Vec<Command>) -> Result<PeerState, LinkError> {
        out.append(&mut self.inbox);
        Ok(PeerState::Present)
    }
}

/// Print points (time, position and velocity bits, wall time of arrival), events and
/// guidance pairs.
#[derive(Default)]
struct Capture {
    started: Option<Instant>,
    points: Vec<(f64, [u64; 6], f64)>,
    events: Vec<PhaseEventRecord>,
    pairs: Vec<(u64, Option<Command>)>,
}

impl Sink for Capture {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        let wall = self.started.get_or_insert_with(Instant::now).elapsed().as_secs_f64();
        let (r, v) = (p.d.s.r_m, p.d.s.v_m_s);
        let bits = [r.x, r.y, r.z, v.x, v.y, v.z].map(f64::to_bits);
        self.points.push((p.d.s.t_s, bits, wall));
        Ok(())
    }
    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        self.events.push(e.clone());
        Ok(())
    }
    fn guidance(&mut self, query: &GuidanceQuery, applied: Option<&Command>) -> std::io::Result<()> {
        self.pairs.push((query.sequence, applied.cloned()));
        Ok(())
    }
}

/// Stated tolerance of the pacing: the sleep's wake-up latency on a loaded 2-core machine.
const PACING_TOL_S: f64 = 0.05;

#[test]
fn val_realtime_pacing_latch_and_lockstep_rerun() {
    let mission = mats::deck::load_str(DECK, "guided_realtime.toml", &[]).unwrap();
    let factor = 5.0;
    let mut pacer = Pacer::new(factor, SystemClock::default()).unwrap();
    let mut capture = Capture::default();
    let mut link = RealtimeLink::new(InstantPeer::default(), SystemClock::default(), mission_validator(&mission));
    let summary = {
        let mut fan = mats::output::FanOut::new();
        fan.push(&mut pacer);
        fan.push(&mut capture);
        mats::mission::run_with_guidance(&mission, &mut fan, &mut link).unwrap()
    };
    assert_eq!(summary.finals[0].1.t_s, 5.0);

    // Pacing: each print point arrives at (t - t0) / factor of wall time, never early.
    let s = pacer.stats();
    assert_eq!(s.sim_span_s, 5.0);
    let mut worst = 0.0f64;
    for &(t, _, wall) in &capture.points {
        let due = t / factor;
        assert!(wall >= due - 1e-3, "t = {t} s arrived at {wall} s wall, due {due} s");
        worst = worst.max(wall - due);
    }
    assert!(
        worst < PACING_TOL_S && (s.wall_span_s - 1.0).abs() < PACING_TOL_S,
        "pacing: worst lateness {worst} s, wall span {} s for 5 s sim at x5; {s:?}",
        s.wall_span_s
    );

    // Latch: interrupt 1 (phase start) has nothing yet; interrupt k applies the answer to k - 1.
    let n = capture.pairs.len() as u64;
    assert_eq!(n, 10, "interrupts at the phase start and at t = 0.5, 1, …, 4.5 s: {:?}", capture.pairs);
    assert_eq!(capture.pairs[0], (1, None));
    for (k, c) in &capture.pairs[1..] {
        assert_eq!(c.as_ref(), Some(&answer(k - 1)), "interrupt {k}");
    }
    let st = link.stats();
    assert_eq!((st.interrupts, st.latched, st.kept, st.stale), (n, n - 1, 1, 0), "{st:?}");
    let latched: Vec<&PhaseEventRecord> =
        capture.events.iter().filter(|e| e.kind == PhaseEventKind::Interrupt).collect();
    assert_eq!(latched.len() as u64, n - 1);
    assert_eq!(latched[0].detail.as_deref(), Some("query 2: latched command 1 applied"));

    // Re-simulation: the same commands at the same interrupts, in lockstep, as `mats rerun`
    // does from the recording: the trajectory is bit-identical.
    let script: Vec<Command> =
        capture.pairs.iter().filter_map(|(k, c)| c.as_ref().map(|c| Command { sequence: *k, ..c.clone() })).collect();
    let mut rerun = Capture::default();
    let again = mats::mission::run_with_guidance(&mission, &mut rerun, &mut ScriptedGuidance::new(script)).unwrap();
    let strip = |c: &Capture| c.points.iter().map(|(t, b, _)| (t.to_bits(), *b)).collect::<Vec<_>>();
    assert_eq!(strip(&capture), strip(&rerun));
    let (a, b) = (&summary.finals[0].1, &again.finals[0].1);
    assert_eq!(a.v_m_s.map(f64::to_bits), b.v_m_s.map(f64::to_bits));
    assert_eq!(a.mass_kg.to_bits(), b.mass_kg.to_bits());
    // And the commands did act: the throttle history changed the burn from the deck's.
    let mut plain = Capture::default();
    let open_loop = mats::mission::run(&mission, &mut plain).unwrap();
    assert!(open_loop.finals[0].1.mass_kg < a.mass_kg - 1.0, "{} vs {}", open_loop.finals[0].1.mass_kg, a.mass_kg);
}
