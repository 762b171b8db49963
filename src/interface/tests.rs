//! Checks that the Rust mirrors, the `.msg` texts, the interface package files and the CDR
//! bytes agree.

use super::introspect::struct_fields;
use super::mats_msgs::{
    AttitudeMode, EventKind, GuidanceCommand, GuidanceQuery, InterruptKind, PhaseEvent, PhaseRequest, VehicleState,
};
use super::*;
use builtin_interfaces::Time;
use geometry_msgs::*;
use nav_msgs::Odometry;
use rosgraph_msgs::Clock;
use std::collections::BTreeMap;
use std_msgs::Header;
use tf2_msgs::TFMessage;

/// Calls `$m!(Type)` for every mirrored type.
macro_rules! for_all_types {
    ($m:ident) => {
        $m!(Time);
        $m!(Header);
        $m!(Point);
        $m!(Quaternion);
        $m!(Vector3);
        $m!(Pose);
        $m!(PoseWithCovariance);
        $m!(Twist);
        $m!(TwistWithCovariance);
        $m!(Transform);
        $m!(TransformStamped);
        $m!(Odometry);
        $m!(TFMessage);
        $m!(Clock);
        $m!(VehicleState);
        $m!(PhaseEvent);
        $m!(GuidanceQuery);
        $m!(GuidanceCommand);
    };
}

fn samples() -> BTreeMap<String, serde_json::Value> {
    serde_json::from_str(include_str!("testdata/samples.json")).expect("samples.json is valid")
}

/// The sample value of `T` from `testdata/samples.json` (shared with the Python generator).
fn sample<T: RosMessage>() -> T {
    let all = samples();
    let value = all.get(T::SCHEMA.name).unwrap_or_else(|| panic!("samples.json has no {}", T::SCHEMA.name));
    serde_json::from_value(value.clone()).unwrap_or_else(|e| panic!("{}: {e}", T::SCHEMA.name))
}

fn schema_by_type_name(type_name: &str) -> Option<&'static MessageSchema> {
    ALL_SCHEMAS.iter().copied().find(|s| s.type_name() == type_name)
}

/// Rewrites an introspected type (`Quaternion`, `TransformStamped[]`) to the `.msg` form
/// (`geometry_msgs/Quaternion`); primitives are unchanged.
fn rust_type_to_msg(ty: &str) -> String {
    let base = ty.split('[').next().unwrap_or(ty);
    let suffix = &ty[base.len()..];
    match schema_by_type_name(base) {
        Some(s) => format!("{}{suffix}", s.short_name()),
        None => ty.to_string(),
    }
}

fn check_fields<T: RosMessage>(failures: &mut Vec<String>) {
    let schema = T::SCHEMA;
    let def = match parse_msg(schema.text, schema.package()) {
        Ok(d) => d,
        Err(e) => return failures.push(format!("{}: {e}", schema.name)),
    };
    let (rust_name, rust_fields) = match struct_fields(&sample::<T>()) {
        Ok(x) => x,
        Err(e) => return failures.push(format!("{}: {e}", schema.name)),
    };
    if rust_name != schema.type_name() {
        failures.push(format!("{}: rust struct is named {rust_name}", schema.name));
    }
    let msg: Vec<(String, String)> = def.fields.iter().map(|f| (f.name.clone(), f.ty.clone())).collect();
    let rust: Vec<(String, String)> = rust_fields.iter().map(|(n, t)| (n.clone(), rust_type_to_msg(t))).collect();
    if msg != rust {
        failures.push(format!("{}:\n  .msg fields: {msg:?}\n  rust fields: {rust:?}", schema.name));
    }
}

#[test]
fn mirror_fields_match_msg_text() {
    let mut failures = Vec::new();
    macro_rules! check {
        ($t:ty) => {
            check_fields::<$t>(&mut failures)
        };
    }
    for_all_types!(check);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn declared_deps_match_msg_text() {
    let mut failures = Vec::new();
    for schema in ALL_SCHEMAS {
        let def = parse_msg(schema.text, schema.package()).expect("parses");
        let mut declared: Vec<String> = schema.deps.iter().map(|d| d.short_name()).collect();
        declared.sort();
        if declared != def.dependencies() {
            failures.push(format!("{}: declared {declared:?}, text uses {:?}", schema.name, def.dependencies()));
        }
        for dep in schema.deps {
            if !ALL_SCHEMAS.iter().any(|s| std::ptr::eq(*s, *dep) || s.name == dep.name) {
                failures.push(format!("{}: dep {} not in ALL_SCHEMAS", schema.name, dep.name));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn all_schemas_are_unique_and_named_pkg_msg_type() {
    for (i, a) in ALL_SCHEMAS.iter().enumerate() {
        assert_eq!(a.name.split('/').nth(1), Some("msg"), "{}", a.name);
        for b in &ALL_SCHEMAS[i + 1..] {
            assert_ne!(a.name, b.name);
            assert_ne!(a.type_name(), b.type_name(), "type names must be unique");
        }
    }
}

fn constants_of(schema: &MessageSchema) -> Vec<(String, String, String)> {
    parse_msg(schema.text, schema.package())
        .expect("parses")
        .constants
        .into_iter()
        .map(|c| (c.ty, c.name, c.value))
        .collect()
}

fn enum_constants<E: Copy + Into<u8>>(all: &[(&str, E)]) -> Vec<(String, String, String)> {
    all.iter().map(|(n, v)| ("uint8".to_string(), n.to_string(), (*v).into().to_string())).collect()
}

#[test]
fn mirror_constants_match_msg_text() {
    let mut cmd = enum_constants(AttitudeMode::ALL);
    cmd.extend(enum_constants(PhaseRequest::ALL));
    let cases = [
        (&mats_msgs::PHASE_EVENT, enum_constants(EventKind::ALL)),
        (&mats_msgs::GUIDANCE_QUERY, enum_constants(InterruptKind::ALL)),
        (&mats_msgs::GUIDANCE_COMMAND, cmd),
        (&mats_msgs::VEHICLE_STATE, vec![]),
    ];
    for (schema, rust) in cases {
        assert_eq!(constants_of(schema), rust, "{}", schema.name);
    }
    for schema in ALL_SCHEMAS.iter().filter(|s| s.package() != "mats_msgs") {
        assert!(constants_of(schema).is_empty(), "{}", schema.name);
    }
    // The associated consts are the same numbers.
    assert_eq!(PhaseEvent::RUN_END, EventKind::RunEnd as u8);
    assert_eq!(GuidanceCommand::PHASE_REQUEST_JUMP, PhaseRequest::Jump as u8);
}

#[test]
fn enum_conversion_rejects_unknown_values() {
    for (_, kind) in EventKind::ALL {
        assert_eq!(EventKind::try_from(u8::from(*kind)).expect("known"), *kind);
    }
    let err = AttitudeMode::try_from(7).expect_err("7 is not a mode");
    assert_eq!(err.to_string(), "GuidanceCommand.attitude_mode = 7 is not one of the defined constants");
}

/// The list in `rosidl_generate_interfaces(...)` of `msg/CMakeLists.txt`.
fn cmake_interface_files() -> Vec<String> {
    let cmake = include_str!("../../msg/CMakeLists.txt");
    let start = cmake.find("rosidl_generate_interfaces(").expect("CMakeLists.txt calls rosidl_generate_interfaces");
    let body = &cmake[start..];
    let body = &body[..body.find(')').expect("call is closed")];
    body.split_whitespace().filter(|w| w.starts_with('"')).map(|w| w.trim_matches('"').to_string()).collect()
}

#[test]
fn interface_package_lists_every_mats_message() {
    let listed = cmake_interface_files();
    let expected: Vec<String> = mats_msgs::ALL.iter().map(|s| format!("msg/{}.msg", s.type_name())).collect();
    assert_eq!(listed, expected);

    let package_xml = include_str!("../../msg/package.xml");
    for needle in [
        "<name>mats_msgs</name>",
        "<member_of_group>rosidl_interface_packages</member_of_group>",
        "<buildtool_depend>rosidl_default_generators</buildtool_depend>",
        "<depend>std_msgs</depend>",
        "<depend>geometry_msgs</depend>",
        "<depend>builtin_interfaces</depend>",
        "<exec_depend>rosidl_default_runtime</exec_depend>",
        "<build_type>ament_cmake</build_type>",
        &format!("<version>{}</version>", env!("CARGO_PKG_VERSION")),
    ] {
        assert!(package_xml.contains(needle), "package.xml lacks {needle}");
    }
}

#[test]
fn mats_msg_fields_are_commented_snake_case() {
    for schema in mats_msgs::ALL {
        let lines: Vec<&str> = schema.text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            assert!(
                i > 0 && lines[i - 1].trim_start().starts_with('#'),
                "{} line {}: no comment above {t:?}",
                schema.name,
                i + 1
            );
        }
        for f in parse_msg(schema.text, "mats_msgs").expect("parses").fields {
            let ok = f.name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
                && !f.name.ends_with('_')
                && !f.name.contains("__");
            assert!(ok, "{}: field {} is not snake_case", schema.name, f.name);
        }
    }
}

#[test]
fn regress_ros2msg_data_for_header() {
    let expected = format!(
        "{}\n{}\nMSG: builtin_interfaces/Time\n{}",
        std_msgs::HEADER.text,
        "=".repeat(80),
        builtin_interfaces::TIME.text
    );
    assert_eq!(std_msgs::HEADER.ros2msg_data(), expected);
}

#[test]
fn ros2msg_data_is_depth_first_sorted_once_each() {
    // rosbag2 (LocalMessageDefinitionSource) sorts each type's dependencies by name and
    // appends each type once, depth first.
    let msg_lines = |data: String| -> Vec<String> {
        data.lines().filter_map(|l| l.strip_prefix("MSG: ").map(str::to_string)).collect()
    };
    assert_eq!(
        msg_lines(nav_msgs::ODOMETRY.ros2msg_data()),
        [
            "geometry_msgs/PoseWithCovariance",
            "geometry_msgs/Pose",
            "geometry_msgs/Point",
            "geometry_msgs/Quaternion",
            "geometry_msgs/TwistWithCovariance",
            "geometry_msgs/Twist",
            "geometry_msgs/Vector3",
            "std_msgs/Header",
            "builtin_interfaces/Time",
        ]
    );
    assert_eq!(
        msg_lines(mats_msgs::GUIDANCE_QUERY.ros2msg_data()),
        ["mats_msgs/VehicleState", "geometry_msgs/Quaternion", "std_msgs/Header", "builtin_interfaces/Time",]
    );
    let names: Vec<&str> = mats_msgs::GUIDANCE_QUERY.all_deps().iter().map(|s| s.name).collect();
    assert_eq!(names.len(), 4);
}

fn check_round_trip<T: RosMessage + PartialEq + std::fmt::Debug>(failures: &mut Vec<String>) {
    let msg: T = sample();
    let bytes = encode_cdr(&msg).expect("encodes");
    if bytes[..4] != CDR_LE_HEADER {
        failures.push(format!("{}: header {:02x?}", T::SCHEMA.name, &bytes[..4]));
    }
    match decode_cdr::<T>(&bytes) {
        Ok(back) if back == msg => {}
        Ok(back) => failures.push(format!("{}: {back:?} != {msg:?}", T::SCHEMA.name)),
        Err(e) => failures.push(format!("{}: {e}", T::SCHEMA.name)),
    }
}

#[test]
fn cdr_round_trip_every_type() {
    let mut failures = Vec::new();
    macro_rules! check {
        ($t:ty) => {
            check_round_trip::<$t>(&mut failures)
        };
    }
    for_all_types!(check);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn rosbags_reference() -> BTreeMap<String, String> {
    include_str!("testdata/rosbags_cdr.tsv")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("type\t"))
        .filter_map(|l| l.split_once('\t'))
        .map(|(t, h)| (t.to_string(), h.to_string()))
        .collect()
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn check_rosbags_bytes<T: RosMessage>(reference: &BTreeMap<String, String>, failures: &mut Vec<String>) {
    let ours = hex(&encode_cdr(&sample::<T>()).expect("encodes"));
    match reference.get(T::SCHEMA.name) {
        None => failures.push(format!("{}: no reference payload", T::SCHEMA.name)),
        Some(theirs) if *theirs != ours => {
            let at = ours.bytes().zip(theirs.bytes()).position(|(a, b)| a != b);
            failures.push(format!(
                "{}: differs from rosbags at byte {:?} (ours {} bytes, rosbags {} bytes)",
                T::SCHEMA.name,
                at.map(|i| i / 2),
                ours.len() / 2,
                theirs.len() / 2
            ));
        }
        Some(_) => {}
    }
}

/// Reference: `tests/python/mcap_gen_cdr_reference.py` (rosbags 0.11.9 serializer, built
/// from the same `.msg` texts and the same samples). Tolerance: byte-identical.
#[test]
fn val_rosbags_cdr_bytes() {
    let reference = rosbags_reference();
    assert_eq!(reference.len(), ALL_SCHEMAS.len());
    let mut failures = Vec::new();
    macro_rules! check {
        ($t:ty) => {
            check_rosbags_bytes::<$t>(&reference, &mut failures)
        };
    }
    for_all_types!(check);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn decode_rejects_bad_payloads_without_panicking() {
    let good = encode_cdr(&sample::<VehicleState>()).expect("encodes");
    assert!(matches!(decode_cdr::<VehicleState>(&good[..3]), Err(InterfaceError::TooShort { len: 3 })));
    let mut xcdr2 = good.clone();
    xcdr2[1] = 0x07;
    assert!(matches!(decode_cdr::<VehicleState>(&xcdr2), Err(InterfaceError::UnsupportedEncapsulation(0x00, 0x07))));
    for cut in [5, 20, good.len() / 2, good.len() - 1] {
        let err = decode_cdr::<VehicleState>(&good[..cut]).expect_err("truncated");
        assert!(matches!(err, InterfaceError::Decode { .. }), "{err}");
    }
}

#[test]
fn big_endian_payload_decodes() {
    let msg: Clock = sample();
    // Hand-built big-endian payload: sec = -3, nanosec = 999_999_999.
    let mut be = vec![0x00, 0x00, 0x00, 0x00];
    be.extend_from_slice(&(-3i32).to_be_bytes());
    be.extend_from_slice(&999_999_999u32.to_be_bytes());
    assert_eq!(decode_cdr::<Clock>(&be).expect("decodes"), msg);
}

#[test]
fn time_from_nanos_floors_seconds() {
    let t = Time::from_nanos(-1).expect("in range");
    assert_eq!((t.sec, t.nanosec), (-1, 999_999_999));
    let t = Time::from_nanos(412_500_000_000).expect("in range");
    assert_eq!((t.sec, t.nanosec), (412, 500_000_000));
    assert_eq!(t.to_nanos(), 412_500_000_000);
    let max = i64::from(i32::MAX) * 1_000_000_000 + 999_999_999;
    assert_eq!(Time::from_nanos(max).expect("in range").to_nanos(), max);
    assert!(matches!(Time::from_nanos(max + 1), Err(InterfaceError::TimeOutOfRange { .. })));
    assert_eq!(Quaternion::default().w, 1.0, "identity, as the .msg default");
}

#[test]
fn parse_msg_handles_defaults_constants_and_comments() {
    let def = parse_msg(
        "# c\nfloat64 w 1  # trailing\nuint8 A=3 # x\nstring S=a # not a comment\nPoint[] p\nstd_msgs/msg/Header h\nstring<=8 s\n",
        "geometry_msgs",
    )
    .expect("parses");
    let fields: Vec<(&str, &str, Option<&str>)> =
        def.fields.iter().map(|f| (f.ty.as_str(), f.name.as_str(), f.default.as_deref())).collect();
    assert_eq!(
        fields,
        [
            ("float64", "w", Some("1")),
            ("geometry_msgs/Point[]", "p", None),
            ("std_msgs/Header", "h", None),
            ("string<=8", "s", None),
        ]
    );
    assert_eq!(def.constants[0].value, "3");
    assert_eq!(def.constants[1].value, "a # not a comment");
    assert_eq!(def.dependencies(), ["geometry_msgs/Point", "std_msgs/Header"]);
    assert!(parse_msg("float64\n", "p").is_err());
}
