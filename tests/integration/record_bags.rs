//! The sample recordings in `bags/` against a fresh recording of the same deck: fails when the
//! recording format (schemas, topics, QoS metadata, message encoding, attachments, metadata) or
//! the recorded numbers change and the samples were not regenerated with
//! `scripts/regen_bags.sh`.
//!
//! Each sample is re-recorded by the `mats` binary from the deck and overrides attached to it,
//! and every record is compared except the summary section and chunk layout (file offsets
//! and chunk boundaries depend on timing), the header's library string and the metadata keys
//! `command_line` (holds a temporary path) and `mats_version`. Schemas, channels, attachments,
//! metadata, message order, channels and sequence numbers must be identical. A payload that is
//! not byte-identical must decode to the same message with every number within 1e-9 relative
//! and every stamp within 1 µs: the samples may have been written on a machine whose libm
//! rounds a last bit differently; a format change cannot pass that way.

use mats::interface::mats_msgs::{GuidanceCommand, GuidanceQuery, PhaseEvent, VehicleState};
use mats::interface::nav_msgs::Odometry;
use mats::interface::rosgraph_msgs::Clock;
use mats::interface::tf2_msgs::TFMessage;
use mats::interface::{decode_cdr, RosMessage};
use mcap::records::Record;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const MATS: &str = env!("CARGO_BIN_EXE_mats");
/// Metadata keys that legitimately differ between two recordings of the same deck.
const VARYING_METADATA: [&str; 2] = ["command_line", "mats_version"];

fn bags() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("bags");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("bags/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "mcap"))
        .collect();
    v.sort();
    v
}

/// The comparable content of a recording.
#[derive(Debug, Default, Clone, PartialEq)]
struct Content {
    profile: String,
    /// id → (name, encoding, data).
    schemas: BTreeMap<u16, (String, String, Vec<u8>)>,
    /// id → (topic, schema id, message encoding, metadata).
    channels: BTreeMap<u16, (String, u16, String, BTreeMap<String, String>)>,
    /// (channel id, sequence, log time, publish time, payload), in file order.
    messages: Vec<(u16, u32, u64, u64, Vec<u8>)>,
    /// (name, media type, log time, create time, data).
    attachments: Vec<(String, String, u64, u64, Vec<u8>)>,
    /// (name, key → value without the varying keys).
    metadata: Vec<(String, BTreeMap<String, String>)>,
}

fn content(path: &Path) -> Content {
    let bytes = std::fs::read(path).unwrap();
    let mut c = Content::default();
    for r in mcap::read::ChunkFlattener::new(&bytes).unwrap() {
        match r.unwrap_or_else(|e| panic!("{}: {e}", path.display())) {
            Record::Header(h) => c.profile = h.profile,
            Record::Schema { header, data } => {
                c.schemas.entry(header.id).or_insert((header.name, header.encoding, data.into_owned()));
            }
            Record::Channel(ch) => {
                c.channels.entry(ch.id).or_insert((ch.topic, ch.schema_id, ch.message_encoding, ch.metadata));
            }
            Record::Message { header, data } => c.messages.push((
                header.channel_id,
                header.sequence,
                header.log_time,
                header.publish_time,
                data.into_owned(),
            )),
            Record::Attachment { header, data, .. } => c.attachments.push((
                header.name,
                header.media_type,
                header.log_time,
                header.create_time,
                data.into_owned(),
            )),
            Record::Metadata(mut m) => {
                for k in VARYING_METADATA {
                    m.metadata.remove(k);
                }
                c.metadata.push((m.name, m.metadata));
            }
            _ => {}
        }
    }
    c
}

/// Re-records the deck attached to `bag` with its overrides into `dir`.
fn rerecord(bag: &Path, dir: &Path) -> PathBuf {
    let info = mats::record::read_info(bag).unwrap();
    let deck = info.deck().expect("deck attached");
    let deck_path = dir.join(&deck.name);
    std::fs::write(&deck_path, &deck.data).unwrap();
    let overrides = info.mats_metadata().expect("metadata")["overrides"].clone();
    let out = dir.join("fresh.mcap");
    let mut cmd = Command::new(MATS);
    cmd.arg("run").arg(&deck_path).arg("--out").arg(dir.join("out")).arg("--quiet").arg("--record").arg(&out);
    for o in overrides.lines().filter(|l| !l.is_empty()) {
        cmd.arg("--set").arg(o);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

/// A payload as JSON, decoded as the type its channel's schema names.
fn as_json(type_name: &str, data: &[u8]) -> Result<Value, String> {
    fn j<T: RosMessage + serde::Serialize>(data: &[u8]) -> Result<Value, String> {
        let m: T = decode_cdr(data).map_err(|e| e.to_string())?;
        serde_json::to_value(m).map_err(|e| e.to_string())
    }
    match type_name {
        n if n == VehicleState::SCHEMA.name => j::<VehicleState>(data),
        n if n == Odometry::SCHEMA.name => j::<Odometry>(data),
        n if n == TFMessage::SCHEMA.name => j::<TFMessage>(data),
        n if n == Clock::SCHEMA.name => j::<Clock>(data),
        n if n == PhaseEvent::SCHEMA.name => j::<PhaseEvent>(data),
        n if n == GuidanceQuery::SCHEMA.name => j::<GuidanceQuery>(data),
        n if n == GuidanceCommand::SCHEMA.name => j::<GuidanceCommand>(data),
        other => Err(format!("no decoder for {other}")),
    }
}

/// Whether two decoded messages agree: numbers within 1e-9 relative, stamps (`sec`/`nanosec`
/// objects) within 1 µs, the epoch labels skipped (they follow the stamp), the rest equal.
fn close(a: &Value, b: &Value, path: &str) -> Result<(), String> {
    let stamp_ns = |v: &Value| -> Option<i128> {
        let o = v.as_object()?;
        (o.len() == 2).then_some(())?;
        Some(i128::from(o.get("sec")?.as_i64()?) * 1_000_000_000 + i128::from(o.get("nanosec")?.as_i64()?))
    };
    if let (Some(x), Some(y)) = (stamp_ns(a), stamp_ns(b)) {
        return if (x - y).abs() <= 1000 { Ok(()) } else { Err(format!("{path}: stamp {x} vs {y} ns")) };
    }
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            if x.len() != y.len() {
                return Err(format!("{path}: fields differ"));
            }
            for (k, v) in x {
                if k == "epoch" {
                    continue;
                }
                let w = y.get(k).ok_or_else(|| format!("{path}.{k} missing"))?;
                close(v, w, &format!("{path}.{k}"))?;
            }
            Ok(())
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            x.iter().zip(y).enumerate().try_for_each(|(i, (v, w))| close(v, w, &format!("{path}[{i}]")))
        }
        (Value::Number(x), Value::Number(y)) if x.is_f64() || y.is_f64() => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1.0) {
                Ok(())
            } else {
                Err(format!("{path}: {x:e} vs {y:e}"))
            }
        }
        _ if a == b => Ok(()),
        _ => Err(format!("{path}: {a} vs {b}")),
    }
}

/// Compares `a` (committed) with `b` (fresh) as the module doc says; returns how many
/// payloads agree only within tolerance, or where they first differ.
fn compare(a: &Content, b: &Content) -> Result<usize, String> {
    let strict = |c: &Content| {
        let mut c = c.clone();
        c.messages.clear();
        c
    };
    if strict(a) != strict(b) {
        return Err(first_difference(a, b));
    }
    if a.messages.len() != b.messages.len() {
        return Err(first_difference(a, b));
    }
    let mut near = 0;
    for (i, (x, y)) in a.messages.iter().zip(&b.messages).enumerate() {
        if x == y {
            continue;
        }
        let (topic, schema) = &a.channels.get(&x.0).map(|c| (c.0.clone(), c.1)).unwrap_or_default();
        let type_name = a.schemas.get(schema).map_or("", |s| s.0.as_str());
        let why = if (x.0, x.1) != (y.0, y.1) {
            Err("channel or sequence differs".to_string())
        } else if x.2.abs_diff(y.2) > 1000 || x.3.abs_diff(y.3) > 1000 {
            Err(format!("log time {} vs {} ns", x.2, y.2))
        } else {
            as_json(type_name, &x.4).and_then(|va| as_json(type_name, &y.4).and_then(|vb| close(&va, &vb, "")))
        };
        if let Err(e) = why {
            return Err(format!("message {i} on {topic} (log time {} ns): {e}", x.2));
        }
        near += 1;
    }
    Ok(near)
}

/// Where two recordings first differ, for the failure message.
fn first_difference(a: &Content, b: &Content) -> String {
    let topic = |c: &Content, id: u16| c.channels.get(&id).map_or("?".to_string(), |ch| ch.0.clone());
    if a.schemas != b.schemas {
        return format!("schemas differ:\n  committed {:?}\n  fresh     {:?}", names(&a.schemas), names(&b.schemas));
    }
    if a.channels != b.channels {
        return format!("channels differ:\n  committed {:?}\n  fresh     {:?}", a.channels, b.channels);
    }
    if a.messages.len() != b.messages.len() {
        return format!("{} messages committed, {} fresh", a.messages.len(), b.messages.len());
    }
    if let Some((i, (x, y))) = a.messages.iter().zip(&b.messages).enumerate().find(|(_, (x, y))| x != y) {
        return format!(
            "message {i} on {} (log time {} ns) differs: committed {:?}, fresh {:?}",
            topic(a, x.0),
            x.2,
            &x.4[..x.4.len().min(64)],
            &y.4[..y.4.len().min(64)]
        );
    }
    format!(
        "header, attachments or metadata differ:\n  committed {:?} {:?}\n  fresh     {:?} {:?}",
        a.profile, a.metadata, b.profile, b.metadata
    )
}

fn names(s: &BTreeMap<u16, (String, String, Vec<u8>)>) -> Vec<(&u16, &str, usize)> {
    s.iter().map(|(id, (n, _, d))| (id, n.as_str(), d.len())).collect()
}

#[test]
fn regress_bags_match_a_fresh_recording() {
    let bags = bags();
    let names: Vec<String> = bags.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    for expected in ["leo_j2.mcap", "reentry_jettison.mcap", "orbit_apsides.mcap"] {
        assert!(names.iter().any(|n| n == expected), "bags/{expected} missing; run scripts/regen_bags.sh");
    }
    let mut stale = Vec::new();
    for bag in &bags {
        let size = std::fs::metadata(bag).unwrap().len();
        assert!(size < 200_000, "{} is {size} bytes; keep samples below 200 kB", bag.display());
        let dir = tempfile::tempdir().unwrap();
        let fresh = rerecord(bag, dir.path());
        let (a, b) = (content(bag), content(&fresh));
        assert!(!a.messages.is_empty(), "{} holds no messages", bag.display());
        match compare(&a, &b) {
            Ok(0) => {}
            Ok(n) => eprintln!("{}: {n} payloads agree only within tolerance (another libm?)", bag.display()),
            Err(e) => stale.push(format!("{}: {e}", bag.display())),
        }
    }
    assert!(
        stale.is_empty(),
        "the committed samples no longer match what mats records; if the change is intended, run scripts/regen_bags.sh and commit bags/:\n{}",
        stale.join("\n")
    );
}
