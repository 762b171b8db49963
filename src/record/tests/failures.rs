//! Crashes, full disks and forgotten finishes.

use super::*;

const CRASH_ENV: &str = "MATS_RECORD_CRASH_CHILD_PATH";

#[test]
fn unfinished_recording_yields_its_flushed_chunks() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("crash.mcap");
    let options = RecorderOptions { flush_interval: Duration::from_secs(3600), ..Default::default() };
    let mut rec = Recorder::create_with(&path, &info("x = 1\n"), &options).expect("creates");
    let ch = rec.channel_for::<VehicleState>("/mats/stage1/state", Qos::default()).expect("ch");
    for i in 0..100 {
        rec.write(ch, i, i, &state(i)).expect("write");
    }
    rec.flush().expect("flush");
    for i in 100..130 {
        rec.write(ch, i, i, &state(i)).expect("write");
    }
    // A crash: the summary is never written (the writer thread lives on, blocked).
    std::mem::forget(rec);

    let mut got = Vec::new();
    for item in read_messages(&path).expect("opens") {
        match item {
            Ok(m) => got.push(decode_cdr::<VehicleState>(&m.data).expect("decodes")),
            Err(e) => {
                assert!(matches!(e, RecordError::Truncated { .. }), "{e}");
                break;
            }
        }
    }
    assert!((100..=130).contains(&got.len()), "{} messages", got.len());
    for (i, m) in got.iter().enumerate() {
        assert_eq!(*m, state(i as u64), "message {i}");
    }
    let bag = read_info(&path).expect("reads");
    assert!(!bag.finalized);
    assert_eq!(bag.deck().expect("deck").data, b"x = 1\n");
    assert!(bag.message_count >= 100);
}

/// Child half of `killed_process_leaves_readable_chunks`: records until killed.
#[test]
#[ignore = "run as a child process by killed_process_leaves_readable_chunks"]
fn crash_child() {
    let Ok(path) = std::env::var(CRASH_ENV) else {
        eprintln!("{CRASH_ENV} not set: nothing to do outside the parent test");
        return;
    };
    let options = RecorderOptions { flush_interval: Duration::from_secs(3600), ..Default::default() };
    let mut rec = Recorder::create_with(&path, &info("x = 1\n"), &options).expect("creates");
    let ch = rec.channel_for::<VehicleState>("/mats/stage1/state", Qos::default()).expect("ch");
    for i in 0..500 {
        rec.write(ch, i, i, &state(i)).expect("write");
    }
    rec.flush().expect("flush");
    println!("FLUSHED 500");
    io::stdout().flush().expect("stdout");
    for i in 500.. {
        rec.write(ch, i, i, &state(i)).expect("write");
        std::thread::sleep(Duration::from_micros(200));
    }
}

#[test]
fn killed_process_leaves_readable_chunks() {
    use std::io::BufRead;
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("killed.mcap");
    let mut child = Command::new(std::env::current_exe().expect("test binary"))
        .args(["--ignored", "--exact", "record::tests::failures::crash_child", "--nocapture"])
        .env(CRASH_ENV, &path)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawns child");
    let stdout = child.stdout.take().expect("piped");
    let flushed = io::BufReader::new(stdout).lines().map_while(Result::ok).any(|l| l.contains("FLUSHED 500"));
    std::thread::sleep(Duration::from_millis(50));
    child.kill().expect("kill -9");
    child.wait().expect("reaped");
    assert!(flushed, "child never reported its flush");

    let mut n = 0u64;
    let mut stopped = false;
    for item in read_messages(&path).expect("opens") {
        match item {
            Ok(m) => {
                assert_eq!(decode_cdr::<VehicleState>(&m.data).expect("decodes"), state(n));
                n += 1;
            }
            Err(e) => {
                assert!(matches!(e, RecordError::Truncated { .. }), "{e}");
                stopped = true;
            }
        }
    }
    assert!(n >= 500, "only {n} messages recovered");
    assert!(stopped, "a killed recording must end in a truncation report");
    assert!(!read_info(&path).expect("reads").finalized);
}

/// A sink that fails with "no space left on device" once `limit` bytes are written.
struct FullDisk {
    inner: Cursor<Vec<u8>>,
    limit: u64,
}

impl Write for FullDisk {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.inner.position() + buf.len() as u64 > self.limit {
            return Err(io::Error::new(io::ErrorKind::StorageFull, "no space left on device"));
        }
        self.inner.write(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

impl Seek for FullDisk {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.inner.seek(pos)
    }
}

impl RecordSink for FullDisk {}

/// The error and its causes, as an error-chain printer shows them.
fn chain(e: &dyn std::error::Error) -> String {
    let mut out = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        out.push_str(": ");
        out.push_str(&c.to_string());
        cur = c.source();
    }
    out
}

fn is_storage_full(e: &RecordError) -> bool {
    match e {
        RecordError::Write { source, .. } => {
            matches!(&**source, mcap::McapError::Io(io) if io.kind() == io::ErrorKind::StorageFull)
        }
        _ => false,
    }
}

#[test]
fn write_error_surfaces_on_next_write_and_at_finish() {
    let sink = FullDisk { inner: Cursor::new(Vec::new()), limit: 64 * 1024 };
    let options = RecorderOptions { chunk_size_bytes: 4096, queue_capacity: 4, ..Default::default() };
    let mut rec = Recorder::with_sink(sink, "full.mcap".into(), &info("x = 1\n"), &options).expect("creates");
    let ch = rec.channel_for::<VehicleState>("/mats/stage1/state", Qos::default()).expect("ch");
    let mut first_error = None;
    for i in 0..100_000 {
        if let Err(e) = rec.write(ch, i, i, &state(i)) {
            first_error = Some((i, e));
            break;
        }
    }
    let (at, e) = first_error.expect("a full disk must stop the recording");
    assert!(is_storage_full(&e), "{e}");
    assert!(at > 100, "failed too early, at message {at}");
    assert!(chain(&e).contains("no space left on device"), "{}", chain(&e));
    let again = rec.write(ch, 0, 0, &state(0)).expect_err("still failing");
    assert!(is_storage_full(&again), "{again}");
    let end = rec.finish().expect_err("finish reports it");
    assert!(is_storage_full(&end), "{end}");
}

#[test]
fn write_error_at_finish_is_reported() {
    // Measure the size of a complete recording, then give the disk a little less.
    let options =
        RecorderOptions { chunk_size_bytes: 1 << 30, flush_interval: Duration::from_secs(3600), ..Default::default() };
    let run = |sink: FullDisk| {
        let mut rec = Recorder::with_sink(sink, "f.mcap".into(), &info("x = 1\n"), &options).expect("creates");
        let ch = rec.channel_for::<VehicleState>("/s", Qos::default()).expect("ch");
        for i in 0..50 {
            rec.write(ch, i, i, &state(i)).expect("writes are queued, not yet on disk");
        }
        rec.finish()
    };
    let full = run(FullDisk { inner: Cursor::new(Vec::new()), limit: u64::MAX }).expect("fits");
    let err = run(FullDisk { inner: Cursor::new(Vec::new()), limit: full.bytes - 10 }).expect_err("does not fit");
    assert!(is_storage_full(&err), "{err}");
}

#[test]
fn drop_without_finish_still_finalizes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("dropped.mcap");
    {
        let mut rec = Recorder::create(&path, &info("x = 1\n")).expect("creates");
        let ch = rec.channel_for::<Clock>("/clock", Qos::default()).expect("ch");
        rec.write(ch, 5, 5, &Clock::default()).expect("write");
    }
    let bag = read_info(&path).expect("reads");
    assert!(bag.finalized);
    assert_eq!(bag.message_count, 1);
}

#[test]
fn flush_interval_closes_the_chunk_of_a_slow_stream() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("slow.mcap");
    let options = RecorderOptions { flush_interval: Duration::from_millis(20), ..Default::default() };
    let mut rec = Recorder::create_with(&path, &info("x = 1\n"), &options).expect("creates");
    let ch = rec.channel_for::<PhaseEvent>("/mats/events", Qos::default()).expect("ch");
    rec.write(ch, 1, 1, &event(1)).expect("write");
    let mut seen = 0;
    for _ in 0..100 {
        std::thread::sleep(Duration::from_millis(20));
        seen = read_messages(&path).expect("opens").filter_map(Result::ok).count();
        if seen == 1 {
            break;
        }
    }
    assert_eq!(seen, 1, "the message did not reach the file within 2 s");
    rec.finish().expect("finishes");
}
