//! Round trips and the on-disk conventions of recordings.

use super::*;

#[test]
fn round_trip_every_message_back_equal() {
    for compression in [Compression::None, Compression::Lz4, Compression::Zstd] {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("run.mcap");
        let options = RecorderOptions { compression, ..small_chunks() };
        let mut rec = Recorder::create_with(&path, &info("title = \"ascent\"\n"), &options).expect("creates");
        let sent = write_run(&mut rec, 1500);
        let stats = rec.finish().expect("finishes");

        assert_eq!(stats.message_count, sent.len() as u64, "{compression:?}");
        assert_eq!(stats.topic_message_counts["/mats/stage1/state"], 1500);
        assert_eq!(stats.topic_message_counts["/mats/events"], 15);
        assert!(stats.chunk_count > 5, "{} chunks", stats.chunk_count);
        assert_eq!((stats.start_ns, stats.end_ns), (Some(0), Some(1499 * NS / 10)));
        assert_eq!(stats.attachment_count, 2);
        assert_eq!(stats.metadata_count, 1);
        assert_eq!(stats.bytes, std::fs::metadata(&path).expect("exists").len());

        let (got, stop) = read_back(&path);
        assert!(stop.is_none(), "{compression:?}: {stop:?}");
        assert_eq!(got.len(), sent.len());
        for (i, (g, s)) in got.iter().zip(&sent).enumerate() {
            assert_eq!(g, s, "{compression:?}: message {i} differs");
        }

        let bag = read_info(&path).expect("reads");
        assert!(bag.finalized && bag.stopped_early.is_none(), "{compression:?}");
        assert_eq!(bag.profile, "ros2");
        assert_eq!(bag.message_count, sent.len() as u64);
        assert_eq!(bag.duration_ns(), 1499 * NS / 10);
        let topics: Vec<(&str, &str, u64)> =
            bag.topics.iter().map(|t| (t.topic.as_str(), t.type_name.as_str(), t.message_count)).collect();
        assert_eq!(
            topics,
            [
                ("/mats/stage1/state", "mats_msgs/msg/VehicleState", 1500),
                ("/mats/events", "mats_msgs/msg/PhaseEvent", 15),
                ("/clock", "rosgraph_msgs/msg/Clock", 1500),
                ("/tf", "tf2_msgs/msg/TFMessage", 150),
                ("/mats/stage1/odom", "nav_msgs/msg/Odometry", 150),
                ("/mats/stage1/guidance/command", "mats_msgs/msg/GuidanceCommand", 150),
            ]
        );
        assert!(bag.topics.iter().all(|t| t.message_encoding == "cdr" && t.schema_encoding == "ros2msg"));
    }
}

#[test]
fn summary_holds_rosbag2_schemas_and_channel_metadata() {
    let mut rec =
        Recorder::with_sink(Cursor::new(Vec::new()), "memory".into(), &info("x = 1\n"), &RecorderOptions::default())
            .expect("creates");
    write_run(&mut rec, 20);
    drop(rec.finish().expect("finishes"));

    // Read the file written to a path through the summary (the indexed route other tools take).
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("s.mcap");
    let mut rec = Recorder::create(&path, &info("x = 1\n")).expect("creates");
    write_run(&mut rec, 20);
    rec.finish().expect("finishes");
    let bytes = std::fs::read(&path).expect("reads");
    let summary = mcap::Summary::read(&bytes).expect("summary parses").expect("file has a summary");
    let by_topic: BTreeMap<&str, _> = summary.channels.values().map(|c| (c.topic.as_str(), c)).collect();
    let state = by_topic["/mats/stage1/state"];
    assert_eq!(state.message_encoding, "cdr");
    let schema = state.schema.as_ref().expect("has schema");
    assert_eq!(schema.name, "mats_msgs/msg/VehicleState");
    assert_eq!(schema.encoding, "ros2msg");
    assert_eq!(*schema.data, *mats_msgs::VEHICLE_STATE.ros2msg_data().as_bytes());
    assert_eq!(state.metadata["offered_qos_profiles"], Qos::default().offered_qos_profiles_yaml());
    assert_eq!(state.metadata["topic_type_hash"], "");
    let clock = by_topic["/clock"];
    assert!(clock.metadata["offered_qos_profiles"].starts_with("- history: 1\n  depth: 1\n  reliability: 2\n"));
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.message_count, 20 + 20 + 2 * 3 + 1);
}

#[test]
fn regress_offered_qos_profiles_yaml() {
    let expected = "- history: 1\n  depth: 10\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n  avoid_ros_namespace_conventions: false";
    assert_eq!(Qos::default().offered_qos_profiles_yaml(), expected);
    let all =
        Qos { reliability: Reliability::Reliable, durability: Durability::TransientLocal, history: History::KeepAll };
    assert!(all
        .offered_qos_profiles_yaml()
        .starts_with("- history: 2\n  depth: 0\n  reliability: 1\n  durability: 1\n"));
}

/// Reference: FIPS 180-2, appendix B.1 (SHA-256 of "abc").
#[test]
fn val_fips180_deck_sha256_of_abc() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("abc.mcap");
    Recorder::create(&path, &info("abc")).expect("creates").finish().expect("finishes");
    let bag = read_info(&path).expect("reads");
    assert_eq!(
        bag.mats_metadata().expect("has mats metadata")["deck_sha256"],
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
}

#[test]
fn deck_overrides_and_metadata_are_recorded() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("m.mcap");
    let deck = "[mission]\ntitle = \"ascent\"\n";
    let mut i = info(deck);
    i.extra_metadata.insert("host".to_string(), "ci".to_string());
    Recorder::create(&path, &i).expect("creates").finish().expect("finishes");
    let bag = read_info(&path).expect("reads");
    let d = bag.deck().expect("deck attached");
    assert_eq!((d.name.as_str(), d.data.as_slice()), ("ascent.toml", deck.as_bytes()));
    let o = bag.attachments.iter().find(|a| a.name == OVERRIDES_ATTACHMENT).expect("overrides attached");
    assert_eq!(o.data, b"vehicle.stage1.mass_kg=28500\n");
    let m = bag.mats_metadata().expect("has mats metadata");
    assert_eq!(m["time_base"], TIME_BASE);
    assert_eq!(m["epoch"], "1965-03-23T14:24:00 UTC");
    assert_eq!(m["time_scale"], "UTC");
    assert_eq!(m["mats_version"], "0.1.0");
    assert_eq!(m["deck_name"], "ascent.toml");
    assert_eq!(m["command_line"], "mats run ascent.toml --set 'title=it'\\''s a test'");
    assert_eq!(m["overrides"], "vehicle.stage1.mass_kg=28500");
    assert_eq!(m["host"], "ci");
    assert_eq!(bag.message_count, 0);
    assert_eq!((bag.start_ns, bag.duration_ns()), (None, 0));

    let mut bad = info(deck);
    bad.extra_metadata.insert("epoch".to_string(), "now".to_string());
    assert!(matches!(
        Recorder::create(dir.path().join("bad.mcap"), &bad),
        Err(RecordError::ReservedMetadataKey { .. })
    ));
}

#[test]
fn channel_and_write_misuse_are_errors() {
    let mut rec =
        Recorder::with_sink(Cursor::new(Vec::new()), "mem".into(), &info("x = 1\n"), &RecorderOptions::default())
            .expect("creates");
    for bad in ["", "state", "/", "/a//b", "/a/", "/1a", "/a b", "/a-b"] {
        assert!(
            matches!(rec.channel_for::<Clock>(bad, Qos::default()), Err(RecordError::InvalidTopic { .. })),
            "{bad:?} accepted"
        );
    }
    let a = rec.channel_for::<Clock>("/clock", Qos::default()).expect("ch");
    assert_eq!(rec.channel_for::<Clock>("/clock", Qos::default()).expect("same"), a);
    assert!(matches!(
        rec.channel_for::<VehicleState>("/clock", Qos::default()),
        Err(RecordError::TopicConflict { .. })
    ));
    let e = rec.write(a, 0, 0, &state(0)).expect_err("wrong type");
    assert_eq!(e.to_string(), "topic /clock carries rosgraph_msgs/msg/Clock, not mats_msgs/msg/VehicleState");
    let mut other =
        Recorder::with_sink(Cursor::new(Vec::new()), "mem2".into(), &info("x = 1\n"), &RecorderOptions::default())
            .expect("creates");
    let foreign = other.channel_for::<Clock>("/a", Qos::default()).expect("ch");
    let foreign2 = other.channel_for::<Clock>("/b", Qos::default()).expect("ch");
    assert_eq!(foreign, a, "ids restart per recording");
    assert!(matches!(
        rec.write(foreign2, 0, 0, &Clock::default()),
        Err(RecordError::UnknownChannel { id: 2, count: 1 })
    ));
    rec.finish().expect("finishes");
    other.finish().expect("finishes");
    assert_eq!(<Clock as RosMessage>::SCHEMA.name, "rosgraph_msgs/msg/Clock");
}

#[test]
fn bad_paths_and_non_mcap_files_are_errors() {
    let dir = tempfile::tempdir().expect("tempdir");
    let missing = dir.path().join("no/such/dir/run.mcap");
    assert!(matches!(Recorder::create(&missing, &info("")), Err(RecordError::Create { .. })));
    let text = dir.path().join("deck.toml");
    std::fs::write(&text, "this is not an mcap file").expect("writes");
    assert!(matches!(read_info(&text), Err(RecordError::NotMcap { .. })));
    assert!(matches!(read_messages(&text), Err(RecordError::NotMcap { .. })));
    std::fs::write(&text, "").expect("writes");
    assert!(matches!(read_info(&text), Err(RecordError::NotMcap { .. })));
    assert!(matches!(read_info(&missing), Err(RecordError::Open { .. })));
}

#[test]
fn write_raw_copies_payloads() {
    let dir = tempfile::tempdir().expect("tempdir");
    let src = dir.path().join("src.mcap");
    let dst = dir.path().join("dst.mcap");
    let mut rec = Recorder::create(&src, &info("x = 1\n")).expect("creates");
    let sent = write_run(&mut rec, 30);
    rec.finish().expect("finishes");

    let mut copy = Recorder::create(&dst, &info("x = 1\n")).expect("creates");
    let mut ids = BTreeMap::new();
    for m in read_messages(&src).expect("opens") {
        let m = m.expect("complete file");
        let schema =
            crate::interface::ALL_SCHEMAS.iter().copied().find(|s| s.name == &*m.type_name).expect("known type");
        let id = *ids
            .entry(m.topic.to_string())
            .or_insert_with(|| copy.channel(&m.topic, schema, Qos::default()).expect("ch"));
        copy.write_raw(id, m.log_time_ns, m.publish_time_ns, &m.data).expect("write");
    }
    copy.finish().expect("finishes");
    let (got, stop) = read_back(&dst);
    assert!(stop.is_none());
    assert_eq!(got, sent);
}
