//! The recorder sink on real runs: what it writes against what the run loop handed it, the
//! frames on `/tf` against the independent geodetic conversion, and the event mapping.

use super::*;
use crate::frame::geodetic::{geodetic_to_body_fixed, Geodetic};
use crate::mission::run::PrintPoint;
use crate::mission::{Mission, PhaseEventKind, PhaseEventRecord, Sink};
use crate::output::FanOut;
use crate::vars::Derived;
use nalgebra::{UnitQuaternion, Vector3};

/// Keeps every print point and event the run loop hands out.
#[derive(Default)]
struct Capture {
    points: Vec<(String, u32, Derived)>,
    events: Vec<PhaseEventRecord>,
}

impl Sink for Capture {
    fn print_point(&mut self, p: &PrintPoint) -> io::Result<()> {
        self.points.push((p.vehicle.to_string(), p.phase, *p.d));
        Ok(())
    }
    fn event(&mut self, e: &PhaseEventRecord) -> io::Result<()> {
        self.events.push(e.clone());
        Ok(())
    }
}

pub(super) fn mission(deck: &str, overrides: &[&str]) -> Mission {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs").join(deck);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    crate::deck::load_file(&path, &overrides).expect("deck loads")
}

pub(super) fn run_info(m: &Mission) -> RecordingInfo {
    RecordingInfo {
        deck_name: "deck.toml".to_string(),
        deck_text: m.deck_text.clone(),
        overrides: m.overrides.clone(),
        command_line: vec!["test".to_string()],
        mats_version: "test".to_string(),
        epoch: m.epoch,
        extra_metadata: BTreeMap::new(),
    }
}

/// Runs `m` into a recording at `path` and returns what the run loop handed out.
fn record(m: &Mission, path: &Path) -> (Capture, RecordingStats) {
    let rec = Recorder::create(path, &run_info(m)).expect("create");
    let mut sink = RecorderSink::new(rec, m, &SinkOptions::default()).expect("sink");
    let mut cap = Capture::default();
    {
        let mut fan = FanOut::new();
        fan.push(&mut cap);
        fan.push(&mut sink);
        crate::mission::run(m, &mut fan).expect("run");
    }
    let stats = sink.finish().expect("finish");
    (cap, stats)
}

pub(super) fn messages(path: &Path) -> Vec<RecordedMessage> {
    read_messages(path).expect("opens").map(|m| m.expect("complete")).collect()
}

pub(super) fn of<T: RosMessage>(msgs: &[RecordedMessage], topic: &str) -> Vec<(u64, T)> {
    msgs.iter().filter(|m| &*m.topic == topic).map(|m| (m.log_time_ns, decode_cdr(&m.data).expect("decodes"))).collect()
}

#[test]
fn sim_time_ns_rounds_to_nearest_and_refuses_negative() {
    assert_eq!(sim_time_ns(0.0).unwrap(), 0);
    assert_eq!(sim_time_ns(0.1).unwrap(), 100_000_000);
    assert_eq!(sim_time_ns(86_400.0).unwrap(), 86_400 * NS);
    assert_eq!(sim_time_ns(1.4e-9).unwrap(), 1);
    assert_eq!(sim_time_ns(1.6e-9).unwrap(), 2);
    // 2386.379175... s of the re-entry deck: the nearest ns of the exact product.
    let t = 2_386.379_175_123_456_7;
    assert_eq!(sim_time_ns(t).unwrap(), 2_386_379_175_123);
    for bad in [-1e-9, -1.0, f64::NAN, f64::INFINITY, 3.0e9] {
        let e = sim_time_ns(bad).unwrap_err();
        assert!(matches!(e, RecordError::SimTime { .. }), "{bad}: {e}");
        assert!(e.to_string().contains("--no-record"), "{e}");
    }
}

#[test]
fn topic_tokens_are_valid_ros_names() {
    assert_eq!(topic_token("stage1"), "stage1");
    assert_eq!(topic_token("upper-stage 2"), "upper_stage_2");
    assert_eq!(topic_token("1st"), "_1st");
    assert_eq!(topic_token(""), "_");
}

/// Every print point becomes a state, odometry and `/tf` message with the run loop's own
/// numbers, bit for bit, at log time = stamp = the sim time rounded to the ns.
#[test]
fn regress_sink_states_match_the_print_points() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let m = mission("reentry_jettison.toml", &[]);
    let (cap, stats) = record(&m, &path);
    let msgs = messages(&path);
    let states: Vec<(u64, VehicleState)> = of(&msgs, "/mats/capsule/state");
    let odoms: Vec<(u64, Odometry)> = of(&msgs, "/mats/capsule/odom");
    let tfs: Vec<(u64, TFMessage)> = of(&msgs, "/tf");
    assert_eq!(states.len(), cap.points.len());
    assert_eq!(odoms.len(), cap.points.len());
    assert_eq!(tfs.len(), cap.points.len());
    assert_eq!(stats.topic_message_counts["/mats/capsule/state"], cap.points.len() as u64);
    for (k, ((name, phase, d), (log_ns, s))) in cap.points.iter().zip(&states).enumerate() {
        let ns = (d.s.t_s * 1e9).round() as u64;
        assert_eq!(*log_ns, ns, "point {k}");
        assert_eq!(s.header.stamp.to_nanos() as u64, ns, "point {k}");
        assert_eq!(s.header.frame_id, "j2000");
        assert_eq!((&s.vehicle, s.phase), (name, *phase));
        assert_eq!(s.position_m, [d.s.r_m.x, d.s.r_m.y, d.s.r_m.z], "point {k}");
        assert_eq!(s.velocity_m_s, [d.s.v_m_s.x, d.s.v_m_s.y, d.s.v_m_s.z], "point {k}");
        assert_eq!(s.mass_kg, d.s.mass_kg);
        assert_eq!(s.latitude_deg, d.geo.lat_rad.to_degrees());
        assert_eq!(s.longitude_deg, d.geo.lon_rad.to_degrees());
        assert_eq!(s.altitude_m, d.geo.alt_m);
        assert_eq!(s.velocity_ned_m_s, [d.v_ned_m_s.x, d.v_ned_m_s.y, d.v_ned_m_s.z]);
        assert_eq!(s.mach, d.s.mach());
        let q = 0.5 * d.s.air.density_kg_m3 * d.s.airspeed_m_s * d.s.airspeed_m_s;
        assert_eq!(s.dynamic_pressure_pa, q);
        assert_eq!(s.time_since_phase_start_s, d.s.t_s - d.s.t_phase_start_s);
        let epoch = m.epoch + hifitime::Duration::from_total_nanoseconds(i128::from(ns));
        assert_eq!(s.epoch, epoch.to_string());
        // The odometry twist is the inertial velocity in body axes: rotate it back.
        let (_, o) = &odoms[k];
        assert_eq!(o.header, s.header.clone().with_frame("mats_j2000"));
        assert_eq!(o.child_frame_id, "capsule/base_link");
        let p = o.pose.pose.position;
        assert_eq!([p.x, p.y, p.z], s.position_m);
        let v = o.twist.twist.linear;
        let a = s.attitude;
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(a.w, a.x, a.y, a.z));
        let back = q * nalgebra::Vector3::new(v.x, v.y, v.z);
        let err = (back - nalgebra::Vector3::from(s.velocity_m_s)).norm();
        assert!(err < 1e-9 * nalgebra::Vector3::from(s.velocity_m_s).norm().max(1.0), "twist error {err} m/s");
        let (_, tf) = &tfs[k];
        let base = &tf.transforms[0];
        assert_eq!((base.header.frame_id.as_str(), base.child_frame_id.as_str()), ("mats_j2000", "capsule/base_link"));
        let tr = base.transform.translation;
        assert_eq!([tr.x, tr.y, tr.z], s.position_m);
    }
    assert!(dynamic_pressure_seen(&states), "the re-entry deck flies through air");
}

fn dynamic_pressure_seen(states: &[(u64, VehicleState)]) -> bool {
    states.iter().any(|(_, s)| s.dynamic_pressure_pa > 1.0 && s.mach > 1.0)
}

trait WithFrame {
    fn with_frame(self, f: &str) -> Self;
}
impl WithFrame for Header {
    fn with_frame(mut self, f: &str) -> Self {
        self.frame_id = f.to_string();
        self
    }
}

/// `mats_<frame>` → `earth` turns the inertial position into the body-fixed one the engine
/// uses, and `earth` → `launch_site` sits at the first state's geodetic point with its up axis
/// along the ellipsoid normal — checked against `geodetic_to_body_fixed`, the inverse of the
/// conversion the engine uses for lat/lon/alt.
#[test]
fn val_tf_frames_against_geodetic_conversion() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let m = mission("leo_j2.toml", &["phase.10.print_interval_s=3600"]);
    let (cap, _) = record(&m, &path);
    let msgs = messages(&path);
    let tfs: Vec<(u64, TFMessage)> = of(&msgs, "/tf");
    let quat = |q: &Quaternion| UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
    let mut worst = 0.0f64;
    for ((_, _, d), (_, tf)) in cap.points.iter().zip(&tfs) {
        let earth = &tf.transforms[1];
        assert_eq!(earth.child_frame_id, EARTH_FRAME);
        let q_earth = quat(&earth.transform.rotation);
        let geo = Geodetic { lat_rad: d.geo.lat_rad, lon_rad: d.geo.lon_rad, alt_m: d.geo.alt_m };
        let r_bf = geodetic_to_body_fixed(&geo, &m.body.ellipsoid);
        // p_inertial = q_earth · p_earth.
        let err = (q_earth.transform_vector(&r_bf) - d.s.r_m).norm();
        worst = worst.max(err);
    }
    assert!(worst < 1e-6, "inertial position from the earth transform and lat/lon/alt: max error {worst:.3e} m");
    let stat: Vec<(u64, TFMessage)> = of(&msgs, "/tf_static");
    assert_eq!(stat.len(), 1);
    let site = &stat[0].1.transforms[0];
    assert_eq!((site.header.frame_id.as_str(), site.child_frame_id.as_str()), (EARTH_FRAME, LAUNCH_SITE_FRAME));
    let d0 = &cap.points[0].2;
    let geo = Geodetic { lat_rad: d0.geo.lat_rad, lon_rad: d0.geo.lon_rad, alt_m: d0.geo.alt_m };
    let r_site = geodetic_to_body_fixed(&geo, &m.body.ellipsoid);
    let t = site.transform.translation;
    let pos_err = (Vector3::new(t.x, t.y, t.z) - r_site).norm();
    assert!(pos_err < 1e-6, "launch site position error {pos_err:.3e} m");
    let up = quat(&site.transform.rotation).transform_vector(&Vector3::z());
    let geo_up = Geodetic { alt_m: geo.alt_m + 1000.0, ..geo };
    let normal = (geodetic_to_body_fixed(&geo_up, &m.body.ellipsoid) - r_site) / 1000.0;
    assert!((up - normal).norm() < 1e-9, "up {up:?} vs ellipsoid normal {normal:?}");
    let east = quat(&site.transform.rotation).transform_vector(&Vector3::x());
    assert!(east.z.abs() < 1e-12 && east.dot(&normal).abs() < 1e-12, "east is horizontal");
}

/// Events map one to one (plus a RUN_START), and `next_phase` agrees with the run loop's own
/// "next phase N" detail of each phase end.
#[test]
fn regress_events_and_next_phase() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let m = mission("reentry_jettison.toml", &[]);
    let (cap, _) = record(&m, &path);
    let events: Vec<(u64, PhaseEvent)> =
        of(&read_messages(&path).unwrap().map(|m| m.unwrap()).collect::<Vec<_>>(), "/mats/events");
    assert_eq!(events.len(), cap.events.len() + 1, "one RUN_START more");
    assert_eq!(events[0].1.kind, PhaseEvent::RUN_START);
    assert_eq!(events[0].0, 0);
    for (rec, (ns, e)) in cap.events.iter().zip(&events[1..]) {
        assert_eq!(*ns, (rec.t_s * 1e9).round() as u64);
        assert_eq!(e.kind, event_kind(rec.kind));
        assert_eq!((e.vehicle.as_str(), e.phase), (rec.vehicle.as_str(), rec.phase));
        assert_eq!(e.criterion, rec.criterion.clone().unwrap_or_default());
        let expected_next = match (rec.kind, rec.detail.as_deref().and_then(|d| d.strip_prefix("next phase "))) {
            (PhaseEventKind::PhaseEnd, Some(n)) => n.parse::<u32>().unwrap(),
            _ => rec.phase,
        };
        assert_eq!(e.next_phase, expected_next, "{rec:?}");
    }
    let ends: Vec<_> =
        events.iter().filter(|(_, e)| e.kind == PhaseEvent::PHASE_END).map(|(_, e)| (e.phase, e.next_phase)).collect();
    assert_eq!(ends, [(10, 20), (20, 30), (30, 30)]);
}

/// The same deck twice gives the same messages, byte for byte (no wall-clock time inside).
#[test]
fn regress_recording_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let m = mission("reentry_jettison.toml", &[]);
    let (a, b) = (dir.path().join("a.mcap"), dir.path().join("b.mcap"));
    record(&m, &a);
    record(&m, &b);
    let (ma, mb) = (messages(&a), messages(&b));
    assert_eq!(ma.len(), mb.len());
    for (x, y) in ma.iter().zip(&mb) {
        assert_eq!(x, y);
    }
    let (ia, ib) = (read_info(&a).unwrap(), read_info(&b).unwrap());
    assert_eq!(ia.metadata, ib.metadata);
    assert_eq!(ia.attachments, ib.attachments);
}

/// Guidance traffic goes to per-vehicle topics made on first use; a real-time application is
/// an INTERRUPT event whose detail parses back.
#[test]
fn guidance_traffic_and_applied_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.mcap");
    let m = mission("leo_j2.toml", &[]);
    let rec = Recorder::create(&path, &run_info(&m)).unwrap();
    let mut sink = RecorderSink::new(rec, &m, &SinkOptions { namespace: "/test/".to_string() }).unwrap();
    let q = mats_msgs::GuidanceQuery {
        header: header(5 * NS),
        sequence: 3,
        interrupt: mats_msgs::GuidanceQuery::PERIODIC,
        engine_count: 1,
        timeout_s: 1.0,
        state: VehicleState { vehicle: "sat".to_string(), ..state(50) },
    };
    sink.record_query(&q);
    let c = GuidanceCommand { header: header(5 * NS), sequence: 3, throttle: vec![0.5], ..Default::default() };
    sink.record_command("sat", &c);
    sink.record_applied("sat", 10, 5.25, 3, 4);
    sink.record_error("it broke");
    let stats = sink.finish().unwrap();
    assert_eq!(stats.topic_message_counts["/test/sat/guidance/query"], 1);
    assert_eq!(stats.topic_message_counts["/test/sat/guidance/command"], 1);
    let msgs = messages(&path);
    let got_q: Vec<(u64, mats_msgs::GuidanceQuery)> = of(&msgs, "/test/sat/guidance/query");
    assert_eq!(got_q, [(5 * NS, q)]);
    let got_c: Vec<(u64, GuidanceCommand)> = of(&msgs, "/test/sat/guidance/command");
    assert_eq!(got_c, [(5 * NS, c)]);
    let ev: Vec<(u64, PhaseEvent)> = of(&msgs, "/test/events");
    assert_eq!(ev.len(), 2);
    assert_eq!(ev[0].0, 5_250_000_000);
    assert_eq!(applied_from_event(&ev[0].1), Some(Applied { command_sequence: 3, interrupt_sequence: 4 }));
    assert_eq!(ev[1].1.kind, PhaseEvent::ERROR);
    assert_eq!(ev[1].1.detail, "it broke");
    assert_eq!(applied_from_event(&ev[1].1), None);
}

/// A deck that flies before T = 0 cannot be recorded: the run stops (the encoding thread sees
/// the first negative time within milliseconds; the flight would take far longer) and finish
/// names the time.
#[test]
fn negative_time_stops_the_run_with_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let m = mission(
        "leo_j2.toml",
        &["phase.10.end=[{ var = \"t_s\", op = \"reach\", value = -86400.0 }]", "phase.10.print_interval_s=0.1"],
    );
    let rec = Recorder::create(dir.path().join("n.mcap"), &run_info(&m)).unwrap();
    let mut sink = RecorderSink::new(rec, &m, &SinkOptions::default()).unwrap();
    let r = crate::mission::run(&m, &mut sink);
    assert!(
        matches!(r, Err(crate::mission::RunError::Cancelled { t_s, .. }) if t_s > -86_400.0),
        "the run stops: {r:?}"
    );
    assert!(sink.cancelled());
    let e = sink.finish().unwrap_err();
    assert!(matches!(e, RecordError::SimTime { t_s } if t_s < 0.0), "{e}");
}
