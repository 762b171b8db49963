//! Tests of the ROS 2 node: conversions and frames without DDS, then the lockstep link against
//! a Rust peer over loopback DDS (each test on its own domain id so they run in parallel).
//! The interop test against Cyclone DDS is `tests/python/test_ros_interop.py`.

use super::tf::{base_link_transform, earth_transform, site_transform, unit_from_wire};
use super::*;
use crate::body::CentralBody;
use crate::cosim::{AttitudeCommand, Command, GuidanceLink, GuidanceQuery, InterruptKind, LinkAnswer};
use crate::frame::geodetic::{geodetic_to_body_fixed, Geodetic};
use crate::interface::geometry_msgs::{Quaternion, TransformStamped};
use crate::interface::mats_msgs::{GuidanceCommand, VehicleState};
use crate::interface::{encode_cdr, CDR_LE_HEADER};
use crate::vars::{Air, Derived, Sample};
use nalgebra::{UnitQuaternion, Vector3};
use std::time::{Duration, Instant};

fn derived_at(t_s: f64, r: Vector3<f64>, v: Vector3<f64>) -> Derived {
    let mut s = Sample::kinematic(t_s, 2.0, r, v, 1234.5);
    s.air = Air { temperature_k: 288.15, pressure_pa: 101_325.0, density_kg_m3: 1.225, speed_of_sound_m_s: 340.0 };
    s.airspeed_m_s = 100.0;
    Derived::new(&s, &CentralBody::earth_wgs84())
}

#[test]
fn conv_fill_vehicle_state_units_and_stamp() {
    let d = derived_at(12.345_678_901_2, Vector3::new(6.4e6, 1.0e5, 2.0e5), Vector3::new(10.0, 7500.0, 3.0));
    let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    let input = StateInput {
        vehicle: "ascent",
        phase: 20,
        d: &d,
        attitude: q,
        body_rates_rad_s: Vector3::new(0.01, 0.02, 0.03),
        sensed_accel_body_m_s2: Vector3::new(30.0, 0.0, -1.0),
    };
    let mut out = VehicleState::default();
    fill_vehicle_state(&mut out, &input, "j2000", "1965-03-23T14:24:12.345678901 UTC").unwrap();
    assert_eq!((out.header.stamp.sec, out.header.stamp.nanosec), (12, 345_678_901));
    assert_eq!(out.header.frame_id, "j2000");
    assert_eq!((out.vehicle.as_str(), out.phase), ("ascent", 20));
    assert!((out.time_since_phase_start_s - 10.345_678_901_2).abs() < 1e-12);
    assert_eq!(out.position_m, [6.4e6, 1.0e5, 2.0e5]);
    assert_eq!(out.velocity_m_s, [10.0, 7500.0, 3.0]);
    // Quaternion order on the wire is (x, y, z, w); nalgebra's `w` is the scalar part.
    assert_eq!((out.attitude.w, out.attitude.x, out.attitude.y, out.attitude.z), (q.w, q.i, q.j, q.k));
    assert_eq!(out.mass_kg, 1234.5);
    // 0.5 · 1.225 kg/m³ · (100 m/s)² = 6125 Pa; Mach 100/340.
    assert!((out.dynamic_pressure_pa - 6125.0).abs() < 1e-9);
    assert!((out.mach - 100.0 / 340.0).abs() < 1e-15);
    assert_eq!(out.latitude_deg, d.geo.lat_rad.to_degrees());
    assert_eq!(out.altitude_m, d.geo.alt_m);
    assert_eq!(out.sensed_acceleration_body_m_s2, [30.0, 0.0, -1.0]);
    // Refilling reuses the strings' buffers.
    let cap = out.vehicle.capacity();
    fill_vehicle_state(&mut out, &input, "j2000", "").unwrap();
    assert_eq!((out.vehicle.capacity(), out.epoch.as_str()), (cap, ""));
}

#[test]
fn conv_query_carries_sequence_kind_and_limits() {
    let d = derived_at(1.0, Vector3::new(6.4e6, 0.0, 0.0), Vector3::zeros());
    let q = GuidanceQuery {
        sequence: 42,
        kind: InterruptKind::PhaseStart,
        vehicle: "v",
        phase: 3,
        state: &d,
        attitude: UnitQuaternion::identity(),
        body_rates_rad_s: Vector3::zeros(),
        sensed_accel_body_m_s2: Vector3::zeros(),
    };
    let mut out = crate::interface::mats_msgs::GuidanceQuery::default();
    fill_query(&mut out, &q, "j2000", "", 4, 2.5).unwrap();
    assert_eq!((out.sequence, out.interrupt, out.engine_count, out.timeout_s), (42, 2, 4, 2.5));
    assert_eq!(out.header, out.state.header);
}

#[test]
fn conv_command_from_wire_each_mode() {
    let base = GuidanceCommand { sequence: 9, ..GuidanceCommand::default() };
    let hold = command_from_wire(base.clone()).unwrap();
    assert_eq!(hold, Command::hold(9));
    let quat = GuidanceCommand {
        attitude_mode: GuidanceCommand::ATTITUDE_QUATERNION,
        attitude: Quaternion { x: 0.1, y: 0.2, z: 0.3, w: 0.9 },
        throttle: vec![0.5, 1.0],
        engine_on: vec![true, false],
        phase_request: GuidanceCommand::PHASE_REQUEST_JUMP,
        jump_to_phase: 30,
        ..base.clone()
    };
    let c = command_from_wire(quat).unwrap();
    let AttitudeCommand::Quaternion(q) = c.attitude else { panic!("quaternion mode gives {:?}", c.attitude) };
    // Passed unnormalised, for `Command::validate` to judge.
    assert_eq!((q.w, q.i, q.j, q.k), (0.9, 0.1, 0.2, 0.3));
    assert_eq!(
        (c.throttle, c.engine_on, c.phase_request),
        (vec![0.5, 1.0], vec![true, false], crate::cosim::PhaseRequest::Jump(30))
    );
    let rates = GuidanceCommand {
        attitude_mode: GuidanceCommand::ATTITUDE_BODY_RATES,
        body_rates_rad_s: [0.1, -0.2, f64::NAN],
        phase_request: GuidanceCommand::PHASE_REQUEST_END_PHASE,
        ..base.clone()
    };
    let c = command_from_wire(rates).unwrap();
    let AttitudeCommand::BodyRates(w) = c.attitude else { panic!("rates mode gives {:?}", c.attitude) };
    assert_eq!((w.x, w.y), (0.1, -0.2));
    assert!(w.z.is_nan());
    assert_eq!(c.phase_request, crate::cosim::PhaseRequest::EndPhase);
    assert!(command_from_wire(GuidanceCommand { attitude_mode: 7, ..base.clone() }).is_err());
    assert!(command_from_wire(GuidanceCommand { phase_request: 3, ..base }).is_err());
}

#[test]
fn conv_raw_cdr_reproduces_the_payload() {
    let s =
        VehicleState { vehicle: "odd".into(), epoch: "x".into(), phase: 7, mass_kg: 1.5, ..VehicleState::default() };
    let payload = encode_cdr(&s).unwrap();
    assert_eq!(payload[..4], CDR_LE_HEADER);
    let raw = RawCdr(payload[4..].to_vec());
    let again = cdr_encoding::to_vec::<RawCdr, byteorder::LittleEndian>(&raw).unwrap();
    assert_eq!(again, payload[4..]);
}

#[test]
fn conv_dds_type_names() {
    assert_eq!(
        dds_type_name("mats_msgs/msg/VehicleState").unwrap().dds_msg_type(),
        "mats_msgs::msg::dds_::VehicleState_"
    );
    for bad in ["mats_msgs/VehicleState", "/msg/X", "a/msg/", "a/srv/X", "a/msg/X/y"] {
        assert!(matches!(dds_type_name(bad), Err(RosError::TypeName(_))), "{bad}");
    }
}

#[test]
fn conv_names_and_config_are_checked() {
    assert_eq!(node::ros_name_str("/mats/ascent", "guidance/query"), "/mats/ascent/guidance/query");
    assert!(node::ros_name("/mats/ascent", "guidance/query").is_ok());
    assert!(matches!(node::ros_name("/mats/my-rocket", "state"), Err(RosError::Name { .. })));
    let bad = |f: fn(&mut RosConfig)| {
        let mut c = RosConfig::default();
        f(&mut c);
        c.validate().is_err()
    };
    assert!(RosConfig::default().validate().is_ok());
    assert!(bad(|c| c.domain_id = 233));
    assert!(bad(|c| c.namespace = "mats".into()));
    assert!(bad(|c| c.namespace = "/mats/".into()));
    assert!(bad(|c| c.timeout_s = f64::NAN));
    assert!(bad(|c| c.publish_block_s = -1.0));
}

/// Applies a wire transform (parent ← child) to a point given in the child frame.
fn apply(t: &TransformStamped, p_child: &Vector3<f64>) -> Vector3<f64> {
    let tr = &t.transform.translation;
    unit_from_wire(&t.transform.rotation) * p_child + Vector3::new(tr.x, tr.y, tr.z)
}

/// Applies the inverse of a wire transform: a point in the parent frame into the child frame.
fn apply_inv(t: &TransformStamped, p_parent: &Vector3<f64>) -> Vector3<f64> {
    let tr = &t.transform.translation;
    unit_from_wire(&t.transform.rotation).inverse() * (p_parent - Vector3::new(tr.x, tr.y, tr.z))
}

#[test]
fn val_enu_axes_are_the_geodetic_derivatives() {
    // Independent reference: finite differences of `frame::geodetic::geodetic_to_body_fixed`.
    let ell = CentralBody::earth_wgs84().ellipsoid;
    let mut worst: f64 = 0.0;
    for (lat_deg, lon_deg) in [(28.5, -80.6), (-45.0, 170.0), (0.0, 0.0), (89.0, 45.0), (5.2, -52.8)] {
        let g = Geodetic { lat_rad: f64::to_radians(lat_deg), lon_rad: f64::to_radians(lon_deg), alt_m: 10.0 };
        let p = |dlat: f64, dlon: f64, dh: f64| {
            geodetic_to_body_fixed(
                &Geodetic { lat_rad: g.lat_rad + dlat, lon_rad: g.lon_rad + dlon, alt_m: g.alt_m + dh },
                &ell,
            )
        };
        let h = 1e-7;
        let east = (p(0.0, h, 0.0) - p(0.0, -h, 0.0)).normalize();
        let north = (p(h, 0.0, 0.0) - p(-h, 0.0, 0.0)).normalize();
        let up = (p(0.0, 0.0, 1.0) - p(0.0, 0.0, -1.0)).normalize();
        let q = enu_rotation(g.lat_rad, g.lon_rad);
        for (axis, reference) in [(Vector3::x(), east), (Vector3::y(), north), (Vector3::z(), up)] {
            worst = worst.max((q * axis - reference).norm());
        }
    }
    assert!(worst < 1e-7, "largest ENU axis error {worst:e}");
}

#[test]
fn val_launch_site_frame_puts_the_pad_at_its_origin() {
    // A pad at 28.5° N 80.6° W, 3 m; 250 s after T = 0 the Earth has turned.
    let body = CentralBody::earth_wgs84();
    let pad = Geodetic { lat_rad: 28.5f64.to_radians(), lon_rad: (-80.6f64).to_radians(), alt_m: 3.0 };
    let t_s = 250.0;
    let inertial_to_ecef = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -body.rotation.angle_rad(t_s));
    let state_at = |alt_m: f64| {
        let r_ecef = geodetic_to_body_fixed(&Geodetic { alt_m, ..pad }, &body.ellipsoid);
        let r = inertial_to_ecef.inverse() * r_ecef;
        assert!((body.rotation.to_body_fixed(t_s, &r) - r_ecef).norm() < 1e-6, "rotation convention");
        VehicleState {
            position_m: [r.x, r.y, r.z],
            latitude_deg: pad.lat_rad.to_degrees(),
            longitude_deg: pad.lon_rad.to_degrees(),
            altitude_m: alt_m,
            ..VehicleState::default()
        }
    };
    let s0 = state_at(pad.alt_m);
    let site = site_transform(&s0, &inertial_to_ecef);
    let to_site = |s: &VehicleState| {
        let base = base_link_transform(s, "mats_j2000", "v/base_link");
        let earth = earth_transform(s, "mats_j2000", &inertial_to_ecef);
        let p_inertial = apply(&base, &Vector3::zeros());
        apply_inv(&site, &apply_inv(&earth, &p_inertial))
    };
    let p0 = to_site(&s0);
    assert!(p0.norm() < 1e-6, "pad in launch_site frame: {p0:?}");
    let p1 = to_site(&state_at(pad.alt_m + 1000.0));
    assert!((p1 - Vector3::new(0.0, 0.0, 1000.0)).norm() < 1e-6, "1 km above the pad: {p1:?}");
}

#[test]
fn regress_odometry_twist_is_in_body_axes() {
    // Body x along inertial +y (90° about z), flying along inertial +y at 7 km/s.
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
    let s = VehicleState {
        position_m: [7.0e6, 0.0, 0.0],
        velocity_m_s: [0.0, 7000.0, 0.0],
        attitude: convert::wire_quaternion(&q),
        body_rates_rad_s: [0.0, 0.001, 0.0],
        ..VehicleState::default()
    };
    let o = odometry_from_state(&s, "mats_j2000", "v/base_link");
    let lin = &o.twist.twist.linear;
    assert!((lin.x - 7000.0).abs() < 1e-9 && lin.y.abs() < 1e-9 && lin.z.abs() < 1e-9, "{lin:?}");
    assert_eq!((o.header.frame_id.as_str(), o.child_frame_id.as_str()), ("mats_j2000", "v/base_link"));
    assert_eq!(o.pose.pose.position.x, 7.0e6);
    assert_eq!(o.twist.twist.angular.y, 0.001);
}

// ---------------------------------------------------------------------------------------------
// Lockstep over loopback DDS against a Rust peer.

mod peer {
    use super::super::{command_qos, dds_context, query_qos};
    use crate::interface::mats_msgs::{GuidanceCommand, GuidanceQuery};
    use futures::StreamExt;
    use ros2_client::{MessageTypeName, Name, NodeName, NodeOptions};
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    use std::time::Duration;

    /// What the peer sends for one query.
    pub type Behaviour = fn(&GuidanceQuery) -> Vec<GuidanceCommand>;

    /// A guidance peer on its own thread and runtime; stops when dropped (its participant is
    /// deleted, which other participants see at once).
    pub struct Peer {
        stop: Arc<AtomicBool>,
        thread: Option<std::thread::JoinHandle<()>>,
    }

    impl Drop for Peer {
        fn drop(&mut self) {
            self.stop.store(true, Ordering::Relaxed);
            if let Some(t) = self.thread.take() {
                let _ = t.join();
            }
        }
    }

    pub fn spawn(domain: u16, ns: &str, vehicle: &str, behaviour: Behaviour) -> Peer {
        let stop = Arc::new(AtomicBool::new(false));
        let stop2 = Arc::clone(&stop);
        let topic_ns = format!("{ns}/{vehicle}/guidance");
        let ns = ns.to_owned();
        let thread = std::thread::spawn(move || {
            let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
            rt.block_on(async move {
                let ctx = dds_context(domain, true).unwrap();
                let opts = NodeOptions::new().enable_rosout(false).start_parameter_services(false);
                let mut node = ctx.new_node(NodeName::new(&ns, "test_peer").unwrap(), opts).unwrap();
                tokio::spawn(node.spinner().unwrap().spin());
                let qq = query_qos(Duration::from_millis(100));
                let qt = node
                    .create_topic(
                        &Name::new(&topic_ns, "query").unwrap(),
                        MessageTypeName::new("mats_msgs", "GuidanceQuery"),
                        &qq,
                    )
                    .unwrap();
                let sub = node.create_subscription::<GuidanceQuery>(&qt, Some(qq)).unwrap();
                let ct = node
                    .create_topic(
                        &Name::new(&topic_ns, "command").unwrap(),
                        MessageTypeName::new("mats_msgs", "GuidanceCommand"),
                        &command_qos(),
                    )
                    .unwrap();
                let publ = node.create_publisher::<GuidanceCommand>(&ct, Some(command_qos())).unwrap();
                let stream = sub.async_stream();
                futures::pin_mut!(stream);
                let mut tick = tokio::time::interval(Duration::from_millis(20));
                while !stop2.load(Ordering::Relaxed) {
                    tokio::select! {
                        Some(Ok((q, _))) = stream.next() => {
                            for c in behaviour(&q) {
                                publ.publish(c).unwrap();
                            }
                        }
                        _ = tick.tick() => {}
                    }
                }
            });
        });
        Peer { stop, thread: Some(thread) }
    }
}

/// The echo answer: the query's attitude back, throttle = sequence / 1000 per engine.
fn echo(q: &crate::interface::mats_msgs::GuidanceQuery) -> Vec<GuidanceCommand> {
    vec![GuidanceCommand {
        header: q.header.clone(),
        sequence: q.sequence,
        attitude_mode: GuidanceCommand::ATTITUDE_QUATERNION,
        attitude: q.state.attitude,
        throttle: vec![q.sequence as f64 / 1000.0; q.engine_count as usize],
        ..GuidanceCommand::default()
    }]
}

fn node_on(domain: u16) -> RosNode {
    RosNode::start(RosConfig { domain_id: domain, loopback_only: true, ..RosConfig::default() }).unwrap()
}

fn query(seq: u64, kind: InterruptKind, d: &Derived) -> GuidanceQuery<'_> {
    GuidanceQuery {
        sequence: seq,
        kind,
        vehicle: "probe",
        phase: 10,
        state: d,
        attitude: UnitQuaternion::from_euler_angles(0.0, 0.01 * seq as f64, 0.0),
        body_rates_rad_s: Vector3::zeros(),
        sensed_accel_body_m_s2: Vector3::zeros(),
    }
}

#[test]
#[ignore = "DDS discovery timing on a loaded machine; scripts/test.sh runs these with retries"]
fn dds_lockstep_answers_every_query_in_order() {
    let domain = 61;
    let _peer = peer::spawn(domain, "/mats", "probe", echo);
    let mut node = node_on(domain);
    let mut link = node.guidance_link("probe").unwrap();
    link.set_engine_count(2);
    let d = derived_at(0.0, Vector3::new(6.4e6, 0.0, 0.0), Vector3::zeros());
    let hs = link.exchange(&query(0, InterruptKind::Handshake, &d), 20.0).unwrap();
    // The handshake answer's command is ignored; only its sequence number matters.
    assert!(matches!(hs, LinkAnswer::Command(Command { sequence: 0, .. })), "{hs:?}");
    for seq in 1..=50 {
        let q = query(seq, InterruptKind::Periodic, &d);
        let LinkAnswer::Command(c) = link.exchange(&q, 5.0).unwrap() else {
            panic!("query {seq} not answered: {:?}", link.stats())
        };
        assert_eq!(c.sequence, seq);
        assert_eq!(c.attitude, AttitudeCommand::Quaternion(q.attitude), "query {seq}");
        assert_eq!(c.throttle, vec![seq as f64 / 1000.0; 2]);
        assert!(c.validate(2, |_| false).is_ok());
    }
    let st = link.stats();
    assert_eq!((st.answered, st.timeouts, st.disconnects, st.malformed, st.stale), (51, 0, 0, 0, 0), "{st:?}");
    assert!(st.handshake_done && st.handshake_queries >= 1);
}

#[test]
#[ignore = "DDS discovery timing on a loaded machine; scripts/test.sh runs these with retries"]
fn dds_timeout_without_peer_is_bounded() {
    let mut node = node_on(62);
    let mut link = node.guidance_link("probe").unwrap();
    let d = derived_at(0.0, Vector3::new(6.4e6, 0.0, 0.0), Vector3::zeros());
    let t0 = Instant::now();
    let a = link.exchange(&query(1, InterruptKind::Periodic, &d), 0.4).unwrap();
    let dt = t0.elapsed();
    assert_eq!(a, LinkAnswer::Timeout);
    assert!(dt >= Duration::from_millis(400) && dt < Duration::from_millis(1500), "waited {dt:?}");
    let st = link.stats();
    assert!((4..=6).contains(&st.handshake_queries), "{st:?}");
    assert!(!st.handshake_done && st.timeouts == 1);
    assert!(link.exchange(&query(2, InterruptKind::Periodic, &d), -1.0).is_err());
}

/// Before every real answer: a stale answer (previous sequence) and one with an unknown
/// attitude mode; then the answer itself with an out-of-range throttle.
fn garbage(q: &crate::interface::mats_msgs::GuidanceQuery) -> Vec<GuidanceCommand> {
    let mut good = echo(q).remove(0);
    if q.sequence == 0 {
        return vec![good];
    }
    good.throttle = vec![1.5];
    let stale = GuidanceCommand { sequence: q.sequence - 1, ..good.clone() };
    let bad_mode = GuidanceCommand { attitude_mode: 9, ..good.clone() };
    vec![stale, bad_mode, good]
}

#[test]
#[ignore = "DDS discovery timing on a loaded machine; scripts/test.sh runs these with retries"]
fn dds_stale_and_undecodable_answers_are_discarded() {
    let domain = 63;
    let _peer = peer::spawn(domain, "/mats", "probe", garbage);
    let mut node = node_on(domain);
    let mut link = node.guidance_link("probe").unwrap();
    let d = derived_at(0.0, Vector3::new(6.4e6, 0.0, 0.0), Vector3::zeros());
    assert!(matches!(link.exchange(&query(0, InterruptKind::Handshake, &d), 20.0).unwrap(), LinkAnswer::Command(_)));
    for seq in 1..=5 {
        let LinkAnswer::Command(c) = link.exchange(&query(seq, InterruptKind::Periodic, &d), 5.0).unwrap() else {
            panic!("query {seq} not answered: {:?}", link.stats())
        };
        assert_eq!(c.sequence, seq);
        assert!(matches!(c.validate(1, |_| false), Err(crate::cosim::CommandError::Throttle { value: 1.5, .. })));
    }
    let st = link.stats();
    // The "stale" answer to query 1 has sequence 0: an extra handshake answer, ignored uncounted.
    assert_eq!((st.stale, st.malformed), (4, 5), "{st:?}");
    assert_eq!(link.discarded(), 9);
}

#[test]
#[ignore = "DDS discovery timing on a loaded machine; scripts/test.sh runs these with retries"]
fn dds_peer_leaving_is_disconnected_not_a_hang() {
    let domain = 64;
    let peer = peer::spawn(domain, "/mats", "probe", echo);
    let mut node = node_on(domain);
    let mut link = node.guidance_link("probe").unwrap();
    let d = derived_at(0.0, Vector3::new(6.4e6, 0.0, 0.0), Vector3::zeros());
    for seq in 0..3 {
        let kind = if seq == 0 { InterruptKind::Handshake } else { InterruptKind::Periodic };
        assert!(matches!(link.exchange(&query(seq, kind, &d), 20.0).unwrap(), LinkAnswer::Command(_)));
    }
    drop(peer);
    let t0 = Instant::now();
    let a = link.exchange(&query(3, InterruptKind::Periodic, &d), 8.0).unwrap();
    let dt = t0.elapsed();
    assert!(matches!(a, LinkAnswer::Disconnected | LinkAnswer::Timeout), "{a:?}");
    assert_eq!(a, LinkAnswer::Disconnected, "peer exit not noticed within {dt:?}");
    assert!(dt < Duration::from_secs(3), "took {dt:?}");
}

#[test]
#[ignore = "DDS discovery timing on a loaded machine; scripts/test.sh runs these with retries"]
fn dds_publishers_start_and_reject_bad_vehicle_names() {
    let mut node = node_on(65);
    let d = derived_at(0.0, Vector3::new(6.4e6, 0.0, 0.0), Vector3::zeros());
    let mut s = VehicleState::default();
    let input = StateInput {
        vehicle: "ascent",
        phase: 1,
        d: &d,
        attitude: UnitQuaternion::identity(),
        body_rates_rad_s: Vector3::zeros(),
        sensed_accel_body_m_s2: Vector3::zeros(),
    };
    fill_vehicle_state(&mut s, &input, "j2000", "").unwrap();
    node.publish_clock(0.0).unwrap();
    node.publish_state(&s, Some(&UnitQuaternion::identity())).unwrap();
    node.publish_event(&crate::interface::mats_msgs::PhaseEvent::default()).unwrap();
    s.vehicle = "my-rocket".into();
    assert!(matches!(node.publish_state(&s, None), Err(RosError::Name { .. })));
    assert!(matches!(node.publish_clock(f64::NAN), Err(RosError::Interface(_))));
}

#[test]
#[ignore = "DDS discovery timing on a loaded machine; scripts/test.sh runs these with retries"]
fn dds_replay_republishes_the_recorded_bytes_with_their_timing() {
    use futures::StreamExt;
    use ros2_client::{MessageTypeName, Name, NodeName, NodeOptions};
    let domain = 66;
    let states: Vec<VehicleState> = (0..3)
        .map(|i| VehicleState {
            vehicle: "replayed".into(),
            phase: i,
            mass_kg: 100.0 + f64::from(i),
            ..VehicleState::default()
        })
        .collect();
    // A subscriber on its own participant, as `ros2 topic echo` would be.
    let ctx = dds_context(domain, true).unwrap();
    let opts = NodeOptions::new().enable_rosout(false).start_parameter_services(false);
    let mut sub_node = ctx.new_node(NodeName::new("/", "replay_listener").unwrap(), opts).unwrap();
    let q = telemetry_qos(Duration::from_millis(50));
    let topic = sub_node
        .create_topic(
            &Name::new("/mats/replayed", "state").unwrap(),
            MessageTypeName::new("mats_msgs", "VehicleState"),
            &q,
        )
        .unwrap();
    let sub = sub_node.create_subscription::<VehicleState>(&topic, Some(q)).unwrap();
    let mut node = node_on(domain);
    let messages: Vec<ReplayMessage> = states
        .iter()
        .enumerate()
        .map(|(i, s)| ReplayMessage {
            topic: "/mats/replayed/state".into(),
            type_name: "mats_msgs/msg/VehicleState".into(),
            log_time_ns: 100_000_000 * i as u64,
            cdr: encode_cdr(s).unwrap(),
        })
        .chain(std::iter::once(ReplayMessage {
            topic: "/mats/replayed/state".into(),
            type_name: "mats_msgs/msg/VehicleState".into(),
            log_time_ns: 300_000_000,
            cdr: vec![0x00, 0x00, 0x00, 0x00, 0x01], // big-endian: skipped
        }))
        .collect();
    let topics = [("/mats/replayed/state".to_owned(), "mats_msgs/msg/VehicleState".to_owned())];
    let opts = ReplayOptions { rate: 2.0, discovery_wait_s: 1.0, ..ReplayOptions::default() };
    let t0 = Instant::now();
    let stats = replay(&mut node, &topics, messages, &opts).unwrap();
    let played_s = t0.elapsed().as_secs_f64() - opts.discovery_wait_s;
    assert_eq!((stats.published, stats.skipped, stats.topics), (3, 1, 1), "{stats:?}");
    // Log times 0, 0.1, 0.2 s (and the skipped one at 0.3 s) at rate 2: at least 0.1 s of wall time.
    assert!(played_s >= 0.1, "played in {played_s} s");
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    let got: Vec<VehicleState> = rt.block_on(async {
        let stream = sub.async_stream();
        futures::pin_mut!(stream);
        let mut got = Vec::new();
        while got.len() < 3 {
            match tokio::time::timeout(Duration::from_secs(5), stream.next()).await {
                Ok(Some(Ok((s, _)))) => got.push(s),
                Ok(_) => panic!("after {} states the subscription failed", got.len()),
                Err(_) => panic!("after {} states nothing more within 5 s", got.len()),
            }
        }
        got
    });
    assert_eq!(got, states);
}
