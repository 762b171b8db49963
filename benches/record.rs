//! Recorder throughput for `mats_msgs/VehicleState`: messages/s and MB/s from `write` to a
//! finished file (thread hand-off, chunking, summary, fsync included), per compression, and
//! the CDR encoding alone as the floor.
//!
//! Then the cost of recording a real run: leo_j2 printed at 1 kHz for 60 s of simulation time
//! (60 001 print points), flown with the sinks of `mats run` (trajectory.csv and print.txt to
//! files) with and without the [`RecorderSink`], as the median of 7 alternating runs each:
//! wall time, CPU time of the run-loop thread (what the recorder adds to the simulation itself;
//! its encoding and writing threads run beside it) and CPU time of the whole process, the
//! overhead of recording in % of the `--no-record` run, and the recording's MB/s. On a machine
//! whose other cores are busy, the wall-time overhead approaches the process-CPU overhead.
//!
//! With `MATS_BENCH_RSS=1`, also the memory of the `mats` binary over one hour of simulation
//! time at 1 kHz (3.6 M print points; writes about 6 GB of recording and 1.5 GB of text into a
//! temporary directory, then deletes them): VmRSS sampled every 0.5 s from /proc and the peak
//! (VmHWM), with and without `--no-record`.
//!
//! Run: `cargo bench --bench record` (add `MATS_BENCH_RSS=1` for the memory probe).

use criterion::{black_box, criterion_group, BenchmarkId, Criterion, Throughput};
use mats::interface::builtin_interfaces::Time;
use mats::interface::encode_cdr_into;
use mats::interface::geometry_msgs::Quaternion;
use mats::interface::mats_msgs::VehicleState;
use mats::mission::run::PrintPoint;
use mats::mission::{Mission, PhaseEventRecord, Sink};
use mats::output::{CsvSink, FanOut, TextPrint};
use mats::record::{Compression, Qos, Recorder, RecorderOptions, RecorderSink, RecordingInfo, SinkOptions};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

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

fn leo_j2(overrides: &[&str]) -> Mission {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/leo_j2.toml");
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    mats::deck::load_file(&deck, &o).expect("leo_j2 loads")
}

/// leo_j2 printed every 1 ms for `end_s` seconds of simulation time.
fn leo_j2_1khz(end_s: f64) -> Vec<String> {
    vec![
        "phase.10.print_interval_s=0.001".to_string(),
        format!("phase.10.end=[{{ var = \"t_s\", op = \"reach\", value = {end_s} }}]"),
    ]
}

struct Null;
impl Sink for Null {
    fn print_point(&mut self, _p: &PrintPoint) -> std::io::Result<()> {
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

/// CPU time of the calling thread, from /proc/thread-self/schedstat (ns on CPU).
fn thread_cpu() -> Duration {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
    Duration::from_nanos(s.split_whitespace().next().and_then(|n| n.parse().ok()).unwrap_or(0))
}

/// CPU time of the whole process (user + system, every thread, ended ones included), from
/// /proc/self/stat, in clock ticks of 10 ms.
fn process_cpu() -> Duration {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after: Vec<&str> = s.rsplit_once(')').map_or("", |(_, r)| r).split_whitespace().collect();
    // Fields 14 and 15 of stat (utime, stime) are the 12th and 13th after the name.
    let field = |i: usize| after.get(i).and_then(|x| x.parse::<u64>().ok()).unwrap_or(0);
    let ticks = field(11) + field(12);
    Duration::from_millis(ticks * 10)
}

/// Wall time, run-thread CPU and process CPU of one run, and the recording's size.
struct Timing {
    wall: Duration,
    thread: Duration,
    process: Duration,
    bytes: u64,
}

/// One run with the `mats run` text sinks (`text`) or none, and the recorder (`record`) or
/// not, everything flushed and finished inside the timing.
fn timed_run(m: &Mission, dir: &Path, text: bool, record: bool) -> Timing {
    let file = |n: &str| BufWriter::new(File::create(dir.join(n)).expect("creates"));
    // Freeing the pages of the previous run's files (truncation) is not part of this run.
    for n in ["trajectory.csv", "print.txt", "run.mcap"] {
        let _ = std::fs::remove_file(dir.join(n));
    }
    let (t0, c0, p0) = (Instant::now(), thread_cpu(), process_cpu());
    let mut csv = text.then(|| CsvSink::new(file("trajectory.csv"), &m.output.csv_extra).expect("csv"));
    let mut print = text.then(|| TextPrint::new(file("print.txt"), &m.output.print));
    let mut rec = record.then(|| {
        let info = RecordingInfo { epoch: m.epoch, ..info() };
        let r = Recorder::create(dir.join("run.mcap"), &info).expect("creates");
        RecorderSink::new(r, m, &SinkOptions::default()).expect("sink")
    });
    let mut null = Null;
    {
        let mut fan = FanOut::new();
        fan.push(&mut null);
        if let Some(c) = csv.as_mut() {
            fan.push(c);
        }
        if let Some(p) = print.as_mut() {
            fan.push(p);
        }
        if let Some(r) = rec.as_mut() {
            fan.push(r);
        }
        mats::mission::run(m, &mut fan).expect("runs");
    }
    if let Some(c) = csv {
        c.finish().expect("csv");
    }
    if let Some(p) = print {
        p.finish().expect("print");
    }
    let bytes = rec.map_or(0, |r| r.finish().expect("finishes").bytes);
    Timing { wall: t0.elapsed(), thread: thread_cpu() - c0, process: process_cpu() - p0, bytes }
}

/// Median of each measure over runs.
fn median(v: &[Timing]) -> Timing {
    let med = |f: &dyn Fn(&Timing) -> Duration| {
        let mut x: Vec<Duration> = v.iter().map(f).collect();
        x.sort();
        x[x.len() / 2]
    };
    Timing { wall: med(&|t| t.wall), thread: med(&|t| t.thread), process: med(&|t| t.process), bytes: v[0].bytes }
}

/// Recording overhead on a real run (see the module doc).
fn report_run_overhead() {
    const END_S: f64 = 60.0;
    let points = (END_S * 1000.0) as u64 + 1;
    let o = leo_j2_1khz(END_S);
    let refs: Vec<&str> = o.iter().map(String::as_str).collect();
    let m = leo_j2(&refs);
    let dir = tempfile::tempdir().expect("tempdir");
    timed_run(&m, dir.path(), true, true); // warm-up
    let (mut plain, mut recorded, mut bare, mut rec_only) = (vec![], vec![], vec![], vec![]);
    for _ in 0..7 {
        plain.push(timed_run(&m, dir.path(), true, false));
        recorded.push(timed_run(&m, dir.path(), true, true));
        bare.push(timed_run(&m, dir.path(), false, false));
        rec_only.push(timed_run(&m, dir.path(), false, true));
    }
    let (plain, recorded, bare, rec_only) = (median(&plain), median(&recorded), median(&bare), median(&rec_only));
    let pct = |a: Duration, b: Duration| 100.0 * (b.as_secs_f64() / a.as_secs_f64() - 1.0);
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let mb = recorded.bytes as f64 / 1e6;
    println!("\nleo_j2 printed at 1 kHz for {END_S} s of sim time ({points} print points), median of 7 runs:");
    println!("                                     wall ms   run-thread CPU ms   process CPU ms");
    for (name, t) in [
        ("mats run sinks, --no-record", &plain),
        ("mats run sinks + recorder", &recorded),
        ("run loop alone", &bare),
        ("run loop + recorder", &rec_only),
    ] {
        println!("  {name:<30} {:>9.1} {:>15.1} {:>18.0}", ms(t.wall), ms(t.thread), ms(t.process));
    }
    println!(
        "  recording overhead vs --no-record: wall {:+.1} %, run thread {:+.1} %, process CPU {:+.1} %",
        pct(plain.wall, recorded.wall),
        pct(plain.thread, recorded.thread),
        pct(plain.process, recorded.process)
    );
    println!(
        "  recording: {mb:.1} MB, {:.0} B per print point; {:.0} MB/s over the recorded run, {:.2} µs CPU per print point in all threads",
        recorded.bytes as f64 / points as f64,
        mb / recorded.wall.as_secs_f64(),
        (rec_only.process.as_secs_f64() - bare.process.as_secs_f64()) * 1e6 / points as f64
    );
}

/// VmRSS and VmHWM of `pid` in kB, from /proc.
fn vm(pid: u32) -> Option<(u64, u64)> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let kb = |key: &str| {
        s.lines().find(|l| l.starts_with(key)).and_then(|l| l.split_whitespace().nth(1)).and_then(|n| n.parse().ok())
    };
    Some((kb("VmRSS:")?, kb("VmHWM:")?))
}

/// Memory of the binary over one hour of simulation time at 1 kHz (see the module doc).
fn report_rss() {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/leo_j2.toml");
    for record in [true, false] {
        let dir = tempfile::tempdir().expect("tempdir");
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_mats"));
        cmd.arg("run").arg(&deck).arg("--out").arg(dir.path()).arg("--quiet");
        for o in leo_j2_1khz(3600.0) {
            cmd.arg("--set").arg(o);
        }
        if !record {
            cmd.arg("--no-record");
        }
        let t0 = Instant::now();
        let mut child = cmd.stdout(Stdio::null()).stderr(Stdio::null()).spawn().expect("mats starts");
        let mut samples: Vec<(f64, u64)> = Vec::new();
        let mut hwm = 0;
        while child.try_wait().expect("wait").is_none() {
            if let Some((rss, peak)) = vm(child.id()) {
                samples.push((t0.elapsed().as_secs_f64(), rss));
                hwm = hwm.max(peak);
            }
            std::thread::sleep(Duration::from_millis(500));
        }
        let wall = t0.elapsed().as_secs_f64();
        let size = std::fs::metadata(dir.path().join("run.mcap")).map_or(0, |m| m.len());
        let late: Vec<u64> = samples.iter().filter(|(t, _)| *t > wall * 0.2).map(|(_, r)| *r).collect();
        println!(
            "\none hour at 1 kHz, {}: {wall:.1} s wall, peak RSS (VmHWM) {:.1} MB; VmRSS after the first 20 %: {:.1} … {:.1} MB over {} samples; recording {:.2} GB ({:.0} MB/s)",
            if record { "recorded" } else { "--no-record" },
            hwm as f64 / 1024.0,
            late.iter().min().copied().unwrap_or(0) as f64 / 1024.0,
            late.iter().max().copied().unwrap_or(0) as f64 / 1024.0,
            late.len(),
            size as f64 / 1e9,
            size as f64 / 1e6 / wall
        );
    }
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    report_run_overhead();
    if std::env::var_os("MATS_BENCH_RSS").is_some() {
        report_rss();
    }
}
