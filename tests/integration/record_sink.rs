//! The recorder sink when the disk fills mid-run: an injected writer that refuses bytes past a
//! budget (ENOSPC, as a full disk does) makes the run stop at its next step, and the error
//! surfaces from `finish` naming the file and the cause.

use mats::mission::RunError;
use mats::record::{RecordError, RecordSink, Recorder, RecorderOptions, RecorderSink, RecordingInfo, SinkOptions};
use std::collections::BTreeMap;
use std::io::{self, Cursor, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// An in-memory file that takes `budget` bytes, then fails every write with ENOSPC.
struct FullDisk {
    inner: Cursor<Vec<u8>>,
    budget: u64,
}

impl Write for FullDisk {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.inner.position() + buf.len() as u64 > self.budget {
            return Err(io::Error::from_raw_os_error(28)); // ENOSPC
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

fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(c) = src {
        s.push_str(": ");
        s.push_str(&c.to_string());
        src = c.source();
    }
    s
}

#[test]
fn full_disk_stops_the_run_with_a_clear_error() {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/leo_j2.toml");
    // 86 400 print points (one a second) would need about 140 MB; the disk takes 300 kB.
    let mission = mats::deck::load_file(&deck, &["phase.10.print_interval_s=1".to_string()]).unwrap();
    let info = RecordingInfo {
        deck_name: "leo_j2.toml".into(),
        deck_text: mission.deck_text.clone(),
        overrides: mission.overrides.clone(),
        command_line: vec!["test".into()],
        mats_version: "test".into(),
        epoch: mission.epoch,
        extra_metadata: BTreeMap::new(),
    };
    let options = RecorderOptions { chunk_size_bytes: 32 * 1024, ..Default::default() };
    let disk = FullDisk { inner: Cursor::new(Vec::new()), budget: 300_000 };
    let rec = Recorder::with_sink(disk, PathBuf::from("full.mcap"), &info, &options).unwrap();
    let mut sink = RecorderSink::new(rec, &mission, &SinkOptions::default()).unwrap();
    let result = mats::mission::run(&mission, &mut sink);
    let t_stop = match result {
        Err(RunError::Cancelled { t_s, .. }) => t_s,
        other => panic!("the run must stop, got {other:?}"),
    };
    assert!(t_stop < 86_400.0 / 10.0, "stopped soon after the disk filled, at t = {t_stop} s");
    let err = sink.finish().unwrap_err();
    assert!(matches!(err, RecordError::Write { .. }), "{err:?}");
    let text = chain(&err);
    assert!(text.contains("full.mcap") && text.contains("No space left on device"), "{text}");
}
