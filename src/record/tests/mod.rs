//! Tests of the recorder and reader: shared fixtures here; round trips and conventions in
//! `round_trip`, crashes and write errors in `failures`, the sample for the Python readers in
//! `sample`, the run sink in `sink`, the comparison of runs in `compare`.

mod compare;
mod failures;
mod guidance;
mod round_trip;
mod sample;
mod sink;

use super::*;
use crate::interface::builtin_interfaces::Time;
use crate::interface::geometry_msgs::{Quaternion, TransformStamped};
use crate::interface::mats_msgs::{GuidanceCommand, PhaseEvent, VehicleState};
use crate::interface::nav_msgs::Odometry;
use crate::interface::rosgraph_msgs::Clock;
use crate::interface::std_msgs::Header;
use crate::interface::tf2_msgs::TFMessage;
use crate::interface::{decode_cdr, mats_msgs, RosMessage};
use std::collections::BTreeMap;
use std::io::{self, Cursor, Seek, SeekFrom, Write};
use std::path::Path;
use std::time::Duration;

const NS: u64 = 1_000_000_000;

fn info(deck_text: &str) -> RecordingInfo {
    RecordingInfo {
        deck_name: "ascent.toml".to_string(),
        deck_text: deck_text.to_string(),
        overrides: vec!["vehicle.stage1.mass_kg=28500".to_string()],
        command_line: vec![
            "mats".to_string(),
            "run".to_string(),
            "ascent.toml".to_string(),
            "--set".to_string(),
            "title=it's a test".to_string(),
        ],
        mats_version: "0.1.0".to_string(),
        epoch: hifitime::Epoch::from_gregorian_utc_hms(1965, 3, 23, 14, 24, 0),
        extra_metadata: BTreeMap::new(),
    }
}

fn header(t_ns: u64) -> Header {
    Header { stamp: Time::from_nanos(t_ns as i64).expect("test times fit"), frame_id: "j2000".to_string() }
}

fn state(i: u64) -> VehicleState {
    let t = i as f64 * 0.1;
    VehicleState {
        header: header(i * NS / 10),
        vehicle: "stage1".to_string(),
        phase: 10 + (i / 100) as u32,
        time_since_phase_start_s: t % 10.0,
        epoch: "1965-03-23T14:24:00 UTC".to_string(),
        position_m: [6.378e6 + t, -2.0 * t, 1.0e3 * t.sin()],
        velocity_m_s: [t.cos(), 7.8e3, -t],
        attitude: Quaternion { x: 0.0, y: (t * 0.01).sin(), z: 0.0, w: (t * 0.01).cos() },
        body_rates_rad_s: [0.0, -0.001 * t, 0.0],
        mass_kg: 30_000.0 - t,
        latitude_deg: 28.5,
        longitude_deg: -80.5,
        altitude_m: 100.0 * t,
        velocity_ned_m_s: [1.0, 2.0, -3.0 * t],
        mach: t / 30.0,
        dynamic_pressure_pa: 35_000.0 / (1.0 + t),
        sensed_acceleration_body_m_s2: [20.0 + t, 0.0, -0.5],
    }
}

fn event(i: u64) -> PhaseEvent {
    PhaseEvent {
        header: header(i * NS),
        vehicle: "stage1".to_string(),
        phase: i as u32,
        next_phase: i as u32 + 1,
        kind: PhaseEvent::CRITERION,
        criterion: "alt_m >= 100000".to_string(),
        detail: format!("event {i}"),
    }
}

/// Every message of a recording, in order, by topic.
#[derive(Debug, Clone, PartialEq)]
enum Sent {
    State(VehicleState),
    Event(PhaseEvent),
    Clock(Clock),
    Tf(TFMessage),
    Odom(Box<Odometry>),
    Command(GuidanceCommand),
}

fn decode(type_name: &str, data: &[u8]) -> Sent {
    match type_name {
        "mats_msgs/msg/VehicleState" => Sent::State(decode_cdr(data).expect("state")),
        "mats_msgs/msg/PhaseEvent" => Sent::Event(decode_cdr(data).expect("event")),
        "rosgraph_msgs/msg/Clock" => Sent::Clock(decode_cdr(data).expect("clock")),
        "tf2_msgs/msg/TFMessage" => Sent::Tf(decode_cdr(data).expect("tf")),
        "nav_msgs/msg/Odometry" => Sent::Odom(Box::new(decode_cdr(data).expect("odom"))),
        "mats_msgs/msg/GuidanceCommand" => Sent::Command(decode_cdr(data).expect("command")),
        other => panic!("unexpected type {other}"),
    }
}

/// Writes `n` steps of a mixed run; returns (topic, log time, message) in write order.
fn write_run(rec: &mut Recorder, n: u64) -> Vec<(String, u64, Sent)> {
    let qos = Qos::default();
    let st = rec.channel_for::<VehicleState>("/mats/stage1/state", qos).expect("channel");
    let ev = rec.channel_for::<PhaseEvent>("/mats/events", qos).expect("channel");
    let clk = rec
        .channel_for::<Clock>(
            "/clock",
            Qos {
                reliability: Reliability::BestEffort,
                durability: Durability::Volatile,
                history: History::KeepLast(1),
            },
        )
        .expect("channel");
    let tf = rec.channel_for::<TFMessage>("/tf", qos).expect("channel");
    let od = rec.channel_for::<Odometry>("/mats/stage1/odom", qos).expect("channel");
    let cmd = rec
        .channel(
            "/mats/stage1/guidance/command",
            &mats_msgs::GUIDANCE_COMMAND,
            Qos { history: History::KeepAll, ..qos },
        )
        .expect("channel");
    let mut sent = Vec::new();
    for i in 0..n {
        let t = i * NS / 10;
        let s = state(i);
        rec.write(st, t, t, &s).expect("write");
        sent.push(("/mats/stage1/state".to_string(), t, Sent::State(s)));
        let c = Clock { clock: header(t).stamp };
        rec.write(clk, t, t, &c).expect("write");
        sent.push(("/clock".to_string(), t, Sent::Clock(c)));
        if i % 10 == 0 {
            let tfm = TFMessage {
                transforms: vec![TransformStamped {
                    header: header(t),
                    child_frame_id: "stage1".to_string(),
                    ..Default::default()
                }],
            };
            rec.write(tf, t, t, &tfm).expect("write");
            sent.push(("/tf".to_string(), t, Sent::Tf(tfm)));
            let o = Odometry { header: header(t), child_frame_id: "stage1".to_string(), ..Default::default() };
            rec.write(od, t, t, &o).expect("write");
            sent.push(("/mats/stage1/odom".to_string(), t, Sent::Odom(Box::new(o))));
            let g = GuidanceCommand {
                header: header(t),
                sequence: i,
                attitude_mode: GuidanceCommand::ATTITUDE_BODY_RATES,
                throttle: vec![1.0, 0.5],
                engine_on: vec![true, false],
                ..Default::default()
            };
            rec.write(cmd, t, t, &g).expect("write");
            sent.push(("/mats/stage1/guidance/command".to_string(), t, Sent::Command(g)));
        }
        if i % 100 == 0 {
            let e = event(i);
            rec.write(ev, t, t, &e).expect("write");
            sent.push(("/mats/events".to_string(), t, Sent::Event(e)));
        }
    }
    sent
}

fn read_back(path: &Path) -> (Vec<(String, u64, Sent)>, Option<RecordError>) {
    let mut got = Vec::new();
    let mut stop = None;
    for item in read_messages(path).expect("opens") {
        match item {
            Ok(m) => got.push((m.topic.to_string(), m.log_time_ns, decode(&m.type_name, &m.data))),
            Err(e) => {
                stop = Some(e);
                break;
            }
        }
    }
    (got, stop)
}

fn small_chunks() -> RecorderOptions {
    RecorderOptions { chunk_size_bytes: 16 * 1024, queue_capacity: 2, ..Default::default() }
}
