//! `mats rerun`: the sample guided recording and a fresh one re-fly bit for bit from their
//! recorded guidance commands (not the deck's); a changed deck, a tampered state or a missing
//! deck fail with the divergence or a clear error.

use mats::interface::mats_msgs::VehicleState;
use mats::interface::{decode_cdr, encode_cdr, RosMessage, ALL_SCHEMAS};
use mats::record::compare::read_run;
use mats::record::{read_info, read_messages, Recorder, RecorderSink, RecordingInfo, SinkOptions, TELEMETRY_QOS};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const MATS: &str = env!("CARGO_BIN_EXE_mats");

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn mats(args: &[&str]) -> Output {
    Command::new(MATS).args(args).output().expect("mats runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn rerun(bag: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["rerun", bag.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    mats(&args)
}

fn states(bag: &Path) -> usize {
    read_run(bag).unwrap().states.len()
}

fn commands(bag: &Path) -> usize {
    let info = read_info(bag).unwrap();
    info.topics.iter().filter(|t| t.topic.ends_with("/guidance/command")).map(|t| t.message_count).sum::<u64>() as usize
}

#[test]
fn regress_rerun_of_the_sample_bag_is_identical() {
    let dir = tempfile::tempdir().unwrap();
    let bag = repo("bags/guided_ascent.mcap");
    let o = rerun(&bag, dir.path(), &[]);
    assert!(o.status.success(), "{}{}", text(&o.stdout), text(&o.stderr));
    let (n, m) = (states(&bag), commands(&bag));
    assert!(m > 10, "the sample holds its guidance commands ({m})");
    assert!(text(&o.stdout).contains(&format!("identical: {n} states, {m} commands")), "{}", text(&o.stdout));
}

#[test]
fn regress_rerun_of_fresh_recordings_is_identical() {
    let dir = tempfile::tempdir().unwrap();
    for (deck, guided) in [("guided_ascent.toml", true), ("leo_j2.toml", false)] {
        let out = dir.path().join(deck);
        let d = repo("launch_configs").join(deck);
        let o = mats(&["run", d.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        let bag = out.join("run.mcap");
        let o = rerun(&bag, &out.join("rerun"), &["--quiet"]);
        assert!(o.status.success(), "{deck}: {}{}", text(&o.stdout), text(&o.stderr));
        let want = format!("identical: {} states, {} commands", states(&bag), commands(&bag));
        assert_eq!(text(&o.stdout).trim(), want);
        assert_eq!(commands(&bag) > 0, guided);
    }
}

/// The deck `text` with its `[[command]]` tables removed.
fn without_commands(text: &str) -> String {
    let i = text.find("\n[[command]]").expect("the deck has commands");
    text[..i].to_string() + "\n"
}

/// A recording of the guided ascent whose attached deck has no `[[command]]` entries: the run
/// was answered by the full deck's script, so only the recorded commands can reproduce it.
#[test]
fn rerun_answers_from_the_recording_not_the_deck() {
    let dir = tempfile::tempdir().unwrap();
    let deck = repo("launch_configs/guided_ascent.toml");
    let full = mats::deck::load_file(&deck, &[]).unwrap();
    let stripped_text = without_commands(&std::fs::read_to_string(&deck).unwrap());
    let stripped = mats::deck::load_str(&stripped_text, "guided_ascent.toml", &[]).unwrap();
    assert!(stripped.commands.is_empty() && !full.commands.is_empty());
    let info = RecordingInfo {
        deck_name: "guided_ascent.toml".into(),
        deck_text: stripped_text,
        overrides: Vec::new(),
        command_line: vec!["test".into()],
        mats_version: env!("CARGO_PKG_VERSION").into(),
        epoch: full.epoch,
        extra_metadata: BTreeMap::new(),
    };
    let bag = dir.path().join("scripted.mcap");
    let mut sink = RecorderSink::new(Recorder::create(&bag, &info).unwrap(), &full, &SinkOptions::default()).unwrap();
    let with = mats::mission::run(&full, &mut sink).unwrap();
    sink.finish().unwrap();
    let o = rerun(&bag, &dir.path().join("rr"), &[]);
    assert!(o.status.success(), "{}{}", text(&o.stdout), text(&o.stderr));
    // The stripped deck alone flies another trajectory.
    let alone = mats::mission::run(&stripped, &mut mats::output::FanOut::new()).unwrap();
    assert_ne!(with.finals[0].1.r_m, alone.finals[0].1.r_m);
}

#[test]
fn rerun_of_a_changed_deck_reports_the_first_divergence() {
    let dir = tempfile::tempdir().unwrap();
    let bag = repo("bags/guided_ascent.mcap");
    let o = rerun(&bag, dir.path(), &["--set", "vehicle.rocket.mass_kg=2000.5"]);
    assert_eq!(o.status.code(), Some(1));
    let out = text(&o.stdout);
    assert!(out.contains("first divergence: vehicle `rocket`, t = 0 s: mass_kg = 2e3 vs 2.0005e3"), "{out}");
    assert!(text(&o.stderr).contains("diverges from the recording at t = 0 s"), "{}", text(&o.stderr));
    // A finer print grid: the second state comes 2.5 s after the first instead of 5 s.
    let o = rerun(&bag, &dir.path().join("b"), &["--set", "phase.10.print_interval_s=2.5"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stdout).contains("t_s = 5e0 vs 2.5e0"), "{}", text(&o.stdout));
}

/// Copies `src` to `dst` record by record (deck, overrides, channels, messages), passing every
/// `VehicleState` through `edit` with its index.
fn copy_with(src: &Path, dst: &Path, mut edit: impl FnMut(usize, &mut VehicleState)) {
    let info = read_info(src).unwrap();
    let deck = info.deck().unwrap();
    let overrides = info.attachments.iter().find(|a| a.name == mats::record::OVERRIDES_ATTACHMENT);
    let ri = RecordingInfo {
        deck_name: deck.name.clone(),
        deck_text: text(&deck.data),
        overrides: overrides.map_or(Vec::new(), |a| text(&a.data).lines().map(str::to_string).collect()),
        command_line: vec!["copy".into()],
        mats_version: env!("CARGO_PKG_VERSION").into(),
        epoch: hifitime::Epoch::from_tai_seconds(0.0),
        extra_metadata: BTreeMap::new(),
    };
    let mut rec = Recorder::create(dst, &ri).unwrap();
    let mut k = 0;
    for m in read_messages(src).unwrap() {
        let m = m.unwrap();
        let schema = ALL_SCHEMAS.iter().find(|s| s.name == &*m.type_name).unwrap();
        let ch = rec.channel(&m.topic, schema, TELEMETRY_QOS).unwrap();
        if &*m.type_name == VehicleState::SCHEMA.name {
            let mut s: VehicleState = decode_cdr(&m.data).unwrap();
            edit(k, &mut s);
            k += 1;
            rec.write_raw(ch, m.log_time_ns, m.publish_time_ns, &encode_cdr(&s).unwrap()).unwrap();
        } else {
            rec.write_raw(ch, m.log_time_ns, m.publish_time_ns, &m.data).unwrap();
        }
    }
    rec.finish().unwrap();
}

#[test]
fn rerun_detects_a_tampered_state() {
    let dir = tempfile::tempdir().unwrap();
    let bag = repo("bags/guided_ascent.mcap");
    // An untouched copy re-runs identically (the copy itself changes nothing that is compared).
    let same = dir.path().join("same.mcap");
    copy_with(&bag, &same, |_, _| {});
    let o = rerun(&same, &dir.path().join("a"), &["--quiet"]);
    assert!(o.status.success(), "{}{}", text(&o.stdout), text(&o.stderr));
    // One bit of one coordinate of the 20th state.
    let tampered = dir.path().join("tampered.mcap");
    let mut at = (String::new(), 0.0);
    copy_with(&bag, &tampered, |k, s| {
        if k == 20 {
            s.position_m[1] = f64::from_bits(s.position_m[1].to_bits() ^ 1);
            at = (format!("{:e}", s.position_m[1]), s.header.stamp.to_nanos() as f64 * 1e-9);
        }
    });
    let o = rerun(&tampered, &dir.path().join("b"), &[]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stdout));
    let out = text(&o.stdout);
    let want = format!("first divergence: vehicle `rocket`, t = {} s: y_m = {} vs", at.1, at.0);
    assert!(out.contains(&want), "`{want}` missing from:\n{out}");
}

#[test]
fn rerun_of_a_bag_without_deck_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("nodeck.mcap");
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .create(std::io::BufWriter::new(std::fs::File::create(&bag).unwrap()))
        .unwrap();
    let schema = w.add_schema(VehicleState::SCHEMA.name, "ros2msg", VehicleState::SCHEMA.text.as_bytes()).unwrap();
    let ch = w.add_channel(schema, "/mats/x/state", "cdr", &BTreeMap::new()).unwrap();
    let header = mcap::records::MessageHeader { channel_id: ch, sequence: 0, log_time: 0, publish_time: 0 };
    w.write_to_known_channel(&header, &encode_cdr(&VehicleState::default()).unwrap()).unwrap();
    w.finish().unwrap();
    drop(w);
    let o = rerun(&bag, &dir.path().join("out"), &[]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(err.contains("nodeck.mcap has no deck attachment") && err.contains("cannot be re-run"), "{err}");
}
