//! Guidance traffic in a recording: every interrupt's query once, every answer as received,
//! and where a late command was applied; read back by [`RecordedGuidance`].

use super::sink::{messages, mission, of, run_info};
use super::*;
use crate::cosim::{AttitudeCommand, Command, GuidanceLink, GuidanceQuery as Query, InterruptKind, LinkAnswer};
use crate::mission::{PhaseEventKind, Sink};
use crate::vars::{Derived, Sample};
use nalgebra::{UnitQuaternion, Vector3};

/// The guided ascent: one query per interrupt (the phase start and every 5 s until burn-out),
/// each answered by the deck's command for it or a hold, recorded exactly as the deck gives
/// it (the quaternion-free commands here round-trip exactly), with the engine count and the
/// phase's timeout; the run's interrupt events match one for one.
#[test]
fn regress_guided_run_records_every_query_and_answer() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.mcap");
    let m = mission("guided_ascent.toml", &[]);
    let rec = Recorder::create(&path, &run_info(&m)).unwrap();
    let mut sink = RecorderSink::new(rec, &m, &SinkOptions::default()).unwrap();
    let summary = crate::mission::run(&m, &mut sink).unwrap();
    sink.finish().unwrap();
    let interrupts: Vec<f64> =
        summary.events.iter().filter(|e| e.kind == PhaseEventKind::Interrupt).map(|e| e.t_s).collect();
    let msgs = messages(&path);
    let queries: Vec<(u64, mats_msgs::GuidanceQuery)> = of(&msgs, "/mats/rocket/guidance/query");
    let commands: Vec<(u64, GuidanceCommand)> = of(&msgs, "/mats/rocket/guidance/command");
    assert_eq!(queries.len(), interrupts.len());
    assert_eq!(commands.len(), interrupts.len());
    assert!(queries.len() > 10, "{} interrupts", queries.len());
    for (k, ((tq, q), (tc, c))) in queries.iter().zip(&commands).enumerate() {
        let seq = k as u64 + 1;
        assert_eq!((q.sequence, c.sequence), (seq, seq));
        assert_eq!(tq, tc);
        assert_eq!(c.header.stamp, q.header.stamp);
        assert_eq!(*tq, sim_time_ns(interrupts[k]).unwrap());
        assert_eq!(q.state.header.stamp, q.header.stamp);
        let kind = if k == 0 { mats_msgs::GuidanceQuery::PHASE_START } else { mats_msgs::GuidanceQuery::PERIODIC };
        assert_eq!((q.interrupt, q.engine_count, q.timeout_s), (kind, 1, 5.0));
        assert_eq!(*tq, (5 * k as u64) * NS, "interrupt {seq} every 5 s from the phase start");
        let want = m.commands.iter().find(|c| c.sequence == seq).cloned().unwrap_or_else(|| Command::hold(seq));
        assert_eq!(command_from_wire(c.clone()).unwrap(), want, "command {seq}");
    }
    // The recorded state at an interrupt is the printed state at the same instant.
    let states: Vec<(u64, mats_msgs::VehicleState)> = of(&msgs, "/mats/rocket/state");
    for (t, q) in &queries {
        assert!(states.iter().any(|(ts, s)| ts == t && *s == q.state), "state of query {}", q.sequence);
    }
}

fn derived(t_s: f64) -> Derived {
    let s = Sample::kinematic(t_s, 0.0, Vector3::new(7.0e6, 0.0, 0.0), Vector3::new(0.0, 7.5e3, 0.0), 500.0);
    Derived::new(&s, &crate::body::CentralBody::earth_wgs84())
}

fn query<'a>(sequence: u64, d: &'a Derived) -> Query<'a> {
    Query {
        sequence,
        kind: InterruptKind::Periodic,
        vehicle: "sat",
        phase: 10,
        state: d,
        attitude: UnitQuaternion::identity(),
        body_rates_rad_s: Vector3::zeros(),
        sensed_accel_body_m_s2: Vector3::zeros(),
    }
}

/// Real-time mode: the command answering query 1 is applied at interrupt 3; the recording says
/// so, and a re-run's link answers query 3 with it. A query reported twice (when it goes out
/// and when its answer is applied) is written once; an answer reported as received is not
/// written again when applied.
#[test]
fn late_command_records_where_it_was_applied() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rt.mcap");
    let m = mission("leo_j2.toml", &[]);
    let rec = Recorder::create(&path, &run_info(&m)).unwrap();
    let mut sink = RecorderSink::new(rec, &m, &SinkOptions::default()).unwrap();
    let (d1, d2, d3) = (derived(1.0), derived(2.0), derived(3.0));
    let quat = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3);
    let c1 = Command { attitude: AttitudeCommand::Quaternion(quat), throttle: vec![0.25], ..Command::hold(1) };
    sink.guidance(&query(1, &d1), None).unwrap();
    sink.guidance(&query(2, &d2), None).unwrap();
    sink.guidance_answer(&query(2, &d2), &c1).unwrap();
    sink.guidance(&query(3, &d3), None).unwrap();
    sink.guidance(&query(3, &d3), Some(&c1)).unwrap();
    sink.finish().unwrap();
    let msgs = messages(&path);
    let queries: Vec<(u64, mats_msgs::GuidanceQuery)> = of(&msgs, "/mats/sat/guidance/query");
    assert_eq!(queries.iter().map(|(t, q)| (*t, q.sequence)).collect::<Vec<_>>(), [(NS, 1), (2 * NS, 2), (3 * NS, 3)]);
    let commands: Vec<(u64, GuidanceCommand)> = of(&msgs, "/mats/sat/guidance/command");
    assert_eq!(commands.len(), 1);
    let (t, c) = &commands[0];
    assert_eq!((*t, c.sequence, c.header.stamp.to_nanos()), (2 * NS, 1, NS as i64), "received at 2 s, answers 1 s");
    assert_eq!(command_from_wire(c.clone()).unwrap(), c1);
    let events: Vec<(u64, PhaseEvent)> = of(&msgs, "/mats/events");
    let applied: Vec<(u64, Applied)> =
        events.iter().filter_map(|(t, e)| applied_from_event(e).map(|a| (*t, a))).collect();
    assert_eq!(applied, [(3 * NS, Applied { command_sequence: 1, interrupt_sequence: 3 })]);
    let mut link = RecordedGuidance::from_recording(&path).unwrap();
    // Queries 1 and 2 got no command and the run logged no timeout: the real-time run kept the
    // command in effect, and so does the re-run.
    assert_eq!(link.exchange(&query(1, &d1), 1.0).unwrap(), LinkAnswer::Keep);
    assert_eq!(link.exchange(&query(2, &d2), 1.0).unwrap(), LinkAnswer::Keep);
    assert_eq!(link.exchange(&query(3, &d3), 1.0).unwrap(), LinkAnswer::Command(Command { sequence: 3, ..c1 }));
}

/// Lockstep with a timeout: the query that timed out (a TIMEOUT event at its time) is answered
/// `Timeout` by the re-run's link, so the phase's policy applies again.
#[test]
fn timed_out_query_reruns_as_timeout() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("lockstep.mcap");
    let m = mission("leo_j2.toml", &[]);
    let rec = Recorder::create(&path, &run_info(&m)).unwrap();
    let mut sink = RecorderSink::new(rec, &m, &SinkOptions::default()).unwrap();
    let d1 = derived(1.0);
    sink.guidance(&query(1, &d1), None).unwrap();
    let ev = crate::mission::PhaseEventRecord {
        t_s: 1.0,
        vehicle: "sat".into(),
        phase: 10,
        kind: PhaseEventKind::Timeout,
        criterion: None,
        detail: Some("no answer to query 1 within 1 s; policy hold".into()),
    };
    sink.event(&ev).unwrap();
    sink.finish().unwrap();
    let mut link = RecordedGuidance::from_recording(&path).unwrap();
    assert_eq!(link.exchange(&query(1, &d1), 1.0).unwrap(), LinkAnswer::Timeout);
}
