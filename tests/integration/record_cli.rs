//! `mats run` records: the recording of a real run holds its first and last state (checked
//! against summary.json), survives Ctrl-C and SIGTERM finalized, and keeps its completed chunks
//! after `kill -9`; `mats info` and `mats diff` read it back.

use mats::interface::mats_msgs::PhaseEvent;
use mats::record::compare::read_run;
use mats::record::read_info;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const MATS: &str = env!("CARGO_BIN_EXE_mats");

fn deck(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs").join(name)
}

fn mats(args: &[&str]) -> Output {
    Command::new(MATS).args(args).output().expect("mats runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn t_s(stamp_ns: i64) -> f64 {
    stamp_ns as f64 * 1e-9
}

#[test]
fn regress_run_records_first_and_last_state() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = mats(&["run", deck("leo_j2.toml").to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let bag = out.join("run.mcap");
    let info = read_info(&bag).unwrap();
    assert!(info.finalized && info.stopped_early.is_none());
    assert_eq!(info.profile, "ros2");
    let deck_text = std::fs::read(deck("leo_j2.toml")).unwrap();
    assert_eq!(info.deck().expect("deck attached").data, deck_text);
    let meta = info.mats_metadata().expect("metadata");
    assert_eq!(meta["deck_epoch"], "2000-01-01T12:00:00 TT");
    assert_eq!(meta["epoch"], "2000-01-01T12:00:00 TT");
    assert_eq!(meta["time_scale"], "TT");
    assert_eq!(meta["mats_version"], env!("CARGO_PKG_VERSION"));
    let run = read_run(&bag).unwrap();
    assert!(run.truncated.is_none());
    let first = run.states.first().expect("a first state");
    let last = run.states.last().expect("a last state");
    assert_eq!(first.header.stamp.to_nanos(), 0);
    assert_eq!(t_s(last.header.stamp.to_nanos()), 86_400.0);
    // Independent of the recording: the final state in summary.json.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let fin = &summary["vehicles"]["sat"]["final"];
    let r: Vec<f64> = fin["r_m"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let v: Vec<f64> = fin["v_m_s"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(last.position_m.to_vec(), r);
    assert_eq!(last.velocity_m_s.to_vec(), v);
    assert_eq!(last.mass_kg, fin["mass_kg"].as_f64().unwrap());
    // One state per trajectory.csv row.
    let rows = std::fs::read_to_string(out.join("trajectory.csv")).unwrap().lines().count() - 1;
    assert_eq!(run.states.len(), rows);
    let kinds: Vec<u8> = run.events.iter().map(|e| e.kind).collect();
    assert_eq!(kinds, [PhaseEvent::RUN_START, PhaseEvent::PHASE_START, PhaseEvent::PHASE_END, PhaseEvent::RUN_END]);
}

#[test]
fn no_record_and_record_path() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let d = deck("leo_j2.toml");
    let set = "phase.10.print_interval_s=7200";
    let o = mats(&["run", d.to_str().unwrap(), "--out", a.to_str().unwrap(), "--quiet", "--set", set, "--no-record"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(a.join("trajectory.csv").is_file() && !a.join("run.mcap").exists());
    let elsewhere = dir.path().join("elsewhere.mcap");
    let o = mats(&[
        "run",
        d.to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
        "--quiet",
        "--set",
        set,
        "--record",
        elsewhere.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(!b.join("run.mcap").exists());
    let info = read_info(&elsewhere).unwrap();
    assert!(info.finalized);
    assert_eq!(
        info.attachments.iter().find(|a| a.name == "overrides.txt").unwrap().data,
        format!("{set}\n").as_bytes()
    );
    // --no-record and --record exclude each other.
    let o = mats(&["run", d.to_str().unwrap(), "--no-record", "--record", "x.mcap"]);
    assert!(!o.status.success());
}

#[test]
fn recording_to_a_full_disk_fails_clearly() {
    if !Path::new("/dev/full").exists() {
        eprintln!("skipped: no /dev/full");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let o = mats(&[
        "run",
        deck("leo_j2.toml").to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
        "--quiet",
        "--record",
        "/dev/full",
    ]);
    assert!(!o.status.success());
    let err = text(&o.stderr);
    assert!(err.contains("/dev/full") && err.contains("No space left on device"), "{err}");
}

#[test]
fn info_and_diff_read_recordings() {
    let dir = tempfile::tempdir().unwrap();
    let d = deck("leo_j2.toml");
    let run = |name: &str, extra: &[&str]| -> PathBuf {
        let out = dir.path().join(name);
        let mut args = vec!["run", d.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"];
        args.extend_from_slice(&["--set", "phase.10.print_interval_s=3600"]);
        args.extend_from_slice(extra);
        let o = mats(&args);
        assert!(o.status.success(), "{}", text(&o.stderr));
        out.join("run.mcap")
    };
    let a = run("a", &[]);
    let b = run("b", &["--set", "phase.10.integrator=\"dopri54\""]);
    let o = mats(&["info", a.to_str().unwrap()]);
    assert!(o.status.success());
    let s = text(&o.stdout);
    for needle in ["/mats/sat/state", "mats_msgs/msg/VehicleState", "25", "deck_sha256", "leo_j2.toml", "finalized"] {
        assert!(s.contains(needle), "`{needle}` missing from:\n{s}");
    }
    let o = mats(&["info", "--deck", a.to_str().unwrap()]);
    assert_eq!(o.stdout, std::fs::read(&d).unwrap());
    // Same deck, same messages: a bit-for-bit pass at tolerance 0.
    let o = mats(&["diff", a.to_str().unwrap(), a.to_str().unwrap(), "--tol", "0"]);
    assert!(o.status.success(), "{}", text(&o.stdout));
    // Another integrator: ~0.4 mm apart after a day (printed), beyond 1 µm, within 1 cm.
    let o = mats(&["diff", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert!(o.status.success());
    let s = text(&o.stdout);
    assert!(s.contains("position_m") && s.contains("25 states compared"), "{s}");
    let o = mats(&["diff", a.to_str().unwrap(), b.to_str().unwrap(), "--tol", "position_m=1e-6"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stdout));
    assert!(text(&o.stdout).contains("FAIL"));
    let o = mats(&["diff", a.to_str().unwrap(), b.to_str().unwrap(), "--tol", "position_m=0.01", "--tol", "t_s=0"]);
    assert!(o.status.success(), "{}", text(&o.stdout));
    let o = mats(&["diff", a.to_str().unwrap(), b.to_str().unwrap(), "--tol", "speed=1"]);
    assert!(!o.status.success() && text(&o.stderr).contains("unknown variable `speed`"));
}

/// Starts a run that would take hours (a day of sim time printed every 10 ms) and waits until
/// its recording has at least `bytes` on disk.
fn start_long_run(dir: &Path, bytes: u64) -> Child {
    let mut child = Command::new(MATS)
        .args(["run", deck("leo_j2.toml").to_str().unwrap(), "--out", dir.to_str().unwrap(), "--quiet"])
        .args(["--set", "phase.10.print_interval_s=0.01"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("mats starts");
    let bag = dir.join("run.mcap");
    let t0 = Instant::now();
    while std::fs::metadata(&bag).map_or(0, |m| m.len()) < bytes {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("mats ended early: {status}");
        }
        assert!(t0.elapsed() < Duration::from_secs(120), "recording did not reach {bytes} bytes");
        std::thread::sleep(Duration::from_millis(20));
    }
    child
}

fn wait_with_timeout(child: Child, limit: Duration) -> Output {
    let t0 = Instant::now();
    let mut child = child;
    while child.try_wait().unwrap().is_none() {
        if t0.elapsed() > limit {
            let _ = child.kill();
            panic!("mats did not stop within {limit:?} of the signal");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn stop_with_signal(signal: &str) {
    let dir = tempfile::tempdir().unwrap();
    let child = start_long_run(dir.path(), 64 * 1024);
    let pid = child.id().to_string();
    let sent = Command::new("kill").args([signal, &pid]).status().expect("kill runs");
    assert!(sent.success());
    let o = wait_with_timeout(child, Duration::from_secs(60));
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("stopped on request"), "{err}");
    let bag = dir.path().join("run.mcap");
    let info = read_info(&bag).unwrap();
    assert!(info.finalized, "{signal}: the recording is finalized");
    let run = read_run(&bag).unwrap();
    assert!(run.truncated.is_none());
    assert_eq!(run.states.first().expect("states").header.stamp.to_nanos(), 0);
    let last = run.events.last().expect("events");
    assert_eq!(last.kind, PhaseEvent::ERROR);
    assert!(last.detail.contains("stopped on request"), "{}", last.detail);
    // Everything the run loop handed out reached both outputs.
    let csv = std::fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
    assert!(csv.ends_with('\n'));
    assert_eq!(run.states.len(), csv.lines().count() - 1, "{signal}: states vs csv rows");
    let t_last = t_s(run.states.last().unwrap().header.stamp.to_nanos());
    assert!(t_last > 0.0 && t_last < 86_400.0, "stopped mid-run at {t_last} s");
}

#[test]
fn ctrl_c_finalizes_the_recording() {
    stop_with_signal("-INT");
}

#[test]
fn sigterm_finalizes_the_recording() {
    stop_with_signal("-TERM");
}

#[test]
fn kill_9_leaves_completed_chunks_readable() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = start_long_run(dir.path(), 3 * 1024 * 1024);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let bag = dir.path().join("run.mcap");
    let info = read_info(&bag).unwrap();
    assert!(!info.finalized);
    assert!(info.message_count > 1000, "{} messages", info.message_count);
    let run = read_run(&bag).unwrap();
    assert!(run.states.len() > 250);
    assert_eq!(run.states[0].header.stamp.to_nanos(), 0);
    let stamps: Vec<i64> = run.states.iter().map(|s| s.header.stamp.to_nanos()).collect();
    assert!(stamps.windows(2).all(|w| w[1] - w[0] == 10_000_000), "every 10 ms, no gap");
    assert!(run.events.iter().any(|e| e.kind == PhaseEvent::PHASE_START));
}

/// A run that stops on an engine error mid-run (a jettison larger than the mass, at the start
/// of phase 20) still leaves a finalized recording: every state the run loop printed (the
/// rows of trajectory.csv) is in it, then an ERROR event with the error's text.
#[test]
fn error_mid_run_finalizes_the_recording() {
    let dir = tempfile::tempdir().unwrap();
    let o = mats(&[
        "run",
        deck("reentry_jettison.toml").to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
        "--quiet",
        "--set",
        "phase.20.jettison_kg=9500",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(err.contains("jettison of 9500 kg exceeds the mass 9000 kg"), "{err}");
    let bag = dir.path().join("run.mcap");
    let info = read_info(&bag).unwrap();
    assert!(info.finalized && info.stopped_early.is_none());
    let run = read_run(&bag).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
    assert!(run.states.len() > 1);
    assert_eq!(run.states.len(), csv.lines().count() - 1, "states vs csv rows");
    let last = run.events.last().expect("events");
    assert_eq!(last.kind, PhaseEvent::ERROR);
    assert!(last.detail.contains("exceeds the mass"), "{}", last.detail);
    assert!(run.events.iter().any(|e| e.kind == PhaseEvent::PHASE_END && e.phase == 10));
}
