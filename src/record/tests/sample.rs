//! A recording of every type, for the independent Python readers.

use super::*;

/// One message of every mirrored type, varying with `i`, on topics named like mats names
/// them (standard types that mats does not publish on their own go under `/sample/`).
fn write_every_type(rec: &mut Recorder, i: u64) {
    use crate::interface::geometry_msgs::*;
    let t = i * NS / 4 + 123_456_789;
    let f = i as f64;
    let q = Qos::default();
    let hdr = header(t);
    let quat = Quaternion { x: 0.0, y: (0.1 * f).sin(), z: 0.0, w: (0.1 * f).cos() };
    let v3 = Vector3 { x: 0.1 * f, y: -1.0 / 3.0, z: 7.25e3 };
    let pt = Point { x: 6.378_137e6 + f, y: 0.3 * f, z: -1.0e-3 };
    let mut cov = [0.0; 36];
    for (k, c) in cov.iter_mut().enumerate() {
        *c = if k % 7 == 0 { 0.01 * (k as f64 + f) } else { 0.0 };
    }
    let pose = Pose { position: pt, orientation: quat };
    let twist = Twist { linear: v3, angular: Vector3 { x: 0.0, y: 1.0e-3, z: 0.0 } };
    let tr = Transform { translation: v3, rotation: quat };
    let ts = TransformStamped { header: hdr.clone(), child_frame_id: "stage1".to_string(), transform: tr };
    let st = VehicleState { header: hdr.clone(), ..state(i) };
    macro_rules! put {
        ($topic:expr, $ty:ty, $msg:expr) => {{
            let ch = rec.channel_for::<$ty>($topic, q).expect("channel");
            rec.write(ch, t, t, &$msg).expect("write");
        }};
    }
    put!("/sample/builtin_interfaces/time", Time, hdr.stamp);
    put!("/sample/std_msgs/header", Header, hdr);
    put!("/sample/geometry_msgs/point", Point, pt);
    put!("/sample/geometry_msgs/quaternion", Quaternion, quat);
    put!("/sample/geometry_msgs/vector3", Vector3, v3);
    put!("/sample/geometry_msgs/pose", Pose, pose);
    put!(
        "/sample/geometry_msgs/pose_with_covariance",
        PoseWithCovariance,
        PoseWithCovariance { pose, covariance: cov }
    );
    put!("/sample/geometry_msgs/twist", Twist, twist);
    put!(
        "/sample/geometry_msgs/twist_with_covariance",
        TwistWithCovariance,
        TwistWithCovariance { twist, covariance: cov }
    );
    put!("/sample/geometry_msgs/transform", Transform, tr);
    put!("/sample/geometry_msgs/transform_stamped", TransformStamped, ts);
    put!(
        "/mats/stage1/odom",
        Odometry,
        Odometry {
            header: hdr.clone(),
            child_frame_id: "stage1".to_string(),
            pose: PoseWithCovariance { pose, covariance: cov },
            twist: TwistWithCovariance { twist, covariance: cov },
        }
    );
    put!("/tf", TFMessage, TFMessage { transforms: vec![ts.clone(), ts] });
    put!("/clock", Clock, Clock { clock: hdr.stamp });
    put!("/mats/stage1/state", VehicleState, st);
    put!("/mats/events", PhaseEvent, PhaseEvent { header: hdr.clone(), ..event(i) });
    put!(
        "/mats/stage1/guidance/query",
        crate::interface::mats_msgs::GuidanceQuery,
        crate::interface::mats_msgs::GuidanceQuery {
            header: hdr.clone(),
            sequence: i,
            interrupt: crate::interface::mats_msgs::GuidanceQuery::PERIODIC,
            engine_count: 2,
            timeout_s: 1.5,
            state: st,
        }
    );
    put!(
        "/mats/stage1/guidance/command",
        GuidanceCommand,
        GuidanceCommand {
            header: hdr,
            sequence: i,
            attitude_mode: GuidanceCommand::ATTITUDE_QUATERNION,
            attitude: quat,
            body_rates_rad_s: [0.0, 0.01 * f, 0.0],
            throttle: vec![1.0, 0.1 * (i % 10) as f64],
            engine_on: vec![true, i.is_multiple_of(2)],
            phase_request: GuidanceCommand::PHASE_REQUEST_NONE,
            jump_to_phase: 0,
        }
    );
}

/// Writes a recording with a few messages of every mirrored type: to `MATS_SAMPLE_MCAP` when
/// set (the input of `tests/python/test_mcap_independent.py`), else to a temporary file.
#[test]
fn sample_recording_of_every_type() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = std::env::var_os("MATS_SAMPLE_MCAP")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| dir.path().join("sample.mcap"));
    let mut rec = Recorder::create(&path, &info("[mission]\ntitle = \"sample\"\n")).expect("creates");
    for i in 0..5 {
        write_every_type(&mut rec, i);
    }
    let stats = rec.finish().expect("finishes");
    assert_eq!(stats.topic_message_counts.len(), crate::interface::ALL_SCHEMAS.len());
    assert!(stats.topic_message_counts.values().all(|&n| n == 5));
    let bag = read_info(&path).expect("reads");
    let mut types: Vec<&str> = bag.topics.iter().map(|t| t.type_name.as_str()).collect();
    let mut all: Vec<&str> = crate::interface::ALL_SCHEMAS.iter().map(|s| s.name).collect();
    types.sort_unstable();
    all.sort_unstable();
    assert_eq!(types, all);
}
