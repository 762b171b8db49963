//! Recorder throughput for `mats_msgs/VehicleState`: messages/s and MB/s from `write` to a
//! finished file (thread hand-off, chunking, summary, fsync included), per compression, and
//! the CDR encoding alone as the floor.
//!
//! Run: `cargo bench --bench record`.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use mats::interface::builtin_interfaces::Time;
use mats::interface::encode_cdr_into;
use mats::interface::geometry_msgs::Quaternion;
use mats::interface::mats_msgs::VehicleState;
use mats::record::{Compression, Qos, Recorder, RecorderOptions, RecordingInfo};
use std::time::Duration;

const MESSAGES: u64 = 20_000;

fn state(i: u64) -> VehicleState {
    let t = i as f64 * 0.01;
    let mut s = VehicleState {
        vehicle: "stage1".to_string(),
        phase: 20,
        time_since_phase_start_s: t,
        epoch: "1965-03-23T14:24:00 UTC".to_string(),
        position_m: [6.378e6 + t, 1.0e3 * t.sin(), -t],
        velocity_m_s: [7.8e3, t.cos(), 0.5],
        attitude: Quaternion { x: 0.0, y: (t * 1e-3).sin(), z: 0.0, w: (t * 1e-3).cos() },
        body_rates_rad_s: [0.0, 1e-3, 0.0],
        mass_kg: 3.0e4 - t,
        latitude_deg: 28.5,
        longitude_deg: -80.5,
        altitude_m: 1.0e5 + t,
        velocity_ned_m_s: [1.0, 7.0e3, -2.0],
        mach: 20.0,
        dynamic_pressure_pa: 100.0,
        sensed_acceleration_body_m_s2: [25.0, 0.0, 0.0],
        ..Default::default()
    };
    s.header.stamp = Time::from_nanos((i * 10_000_000) as i64).expect("fits");
    s.header.frame_id = "j2000".to_string();
    s
}

fn info() -> RecordingInfo {
    RecordingInfo {
        deck_name: "bench.toml".to_string(),
        deck_text: "title = \"bench\"\n".to_string(),
        overrides: Vec::new(),
        command_line: vec!["mats".to_string(), "bench".to_string()],
        mats_version: "bench".to_string(),
        epoch: hifitime::Epoch::from_gregorian_utc_hms(1965, 3, 23, 14, 24, 0),
        extra_metadata: Default::default(),
    }
}

fn bench_record(c: &mut Criterion) {
    let messages: Vec<VehicleState> = (0..MESSAGES).map(state).collect();
    let mut buf = Vec::new();
    encode_cdr_into(&messages[0], &mut buf).expect("encodes");
    let payload_bytes = buf.len() as u64;
    let dir = tempfile::tempdir().expect("tempdir");

    for (unit, throughput) in
        [("messages", Throughput::Elements(MESSAGES)), ("bytes", Throughput::Bytes(MESSAGES * payload_bytes))]
    {
        let mut group = c.benchmark_group(format!("record_vehicle_state_{unit}"));
        group.sample_size(10);
        group.measurement_time(Duration::from_secs(5));
        group.throughput(throughput);
        group.bench_function("encode_cdr_only", |b| {
            b.iter(|| {
                for m in &messages {
                    encode_cdr_into(m, &mut buf).expect("encodes");
                    black_box(&buf);
                }
            })
        });
        for (name, compression) in [("none", Compression::None), ("lz4", Compression::Lz4), ("zstd", Compression::Zstd)]
        {
            let options = RecorderOptions { compression, ..Default::default() };
            let path = dir.path().join(format!("{name}.mcap"));
            group.bench_with_input(BenchmarkId::new("write_to_file", name), &options, |b, o| {
                b.iter(|| {
                    let mut rec = Recorder::create_with(&path, &info(), o).expect("creates");
                    let ch = rec.channel_for::<VehicleState>("/mats/stage1/state", Qos::default()).expect("channel");
                    for (i, m) in messages.iter().enumerate() {
                        let t = i as u64 * 10_000_000;
                        rec.write(ch, t, t, m).expect("writes");
                    }
                    black_box(rec.finish().expect("finishes"))
                })
            });
        }
        group.finish();
    }
    eprintln!("VehicleState CDR payload: {payload_bytes} bytes; {MESSAGES} messages per iteration");
}

criterion_group!(benches, bench_record);
criterion_main!(benches);
