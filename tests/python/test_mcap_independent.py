"""Independent check of mats MCAP recordings with third-party readers.

Opens each recording named by MATS_MCAP (one path, or several separated by os.pathsep) with
  * the PyPI `mcap` reader + `mcap-ros2-support` decoder (decodes from the embedded schemas),
  * `rosbags` AnyReader on the bare .mcap (builds its types from the embedded schemas),
decodes every message with both, checks that the two agree, that key fields are finite and
sane, that rosbags re-serializes every message to the identical CDR bytes, that the schemas
are the repository's .msg texts concatenated the rosbag2 way, and that the deck attachment and
the `mats` metadata record are present and consistent.

Tested with: mcap 1.6.0, mcap-ros2-support 0.6.0, rosbags 0.11.9, numpy 2.4.6, pytest 9.2.0.

Without MATS_MCAP, the inputs are
  * a recording with a few messages of every type, made by the Rust test
    `record::tests::sample::sample_recording_of_every_type` through cargo in the repository
    (or in MATS_CARGO_DIR; skipped when cargo is not on PATH),
  * every sample recording committed in bags/,
  * a fresh recording of launch_configs/reentry_jettison.toml made by the binary named in
    MATS_BIN (skipped when MATS_BIN is not set).
Recordings of runs (those with /tf_static) are also checked for the run contract: topics,
/clock, one odometry and /tf per state agreeing with it, and the recorded latitude, longitude,
altitude and NED velocity against an independent geodetic conversion (below).
By hand:

    MATS_SAMPLE_MCAP=/tmp/sample.mcap cargo test --lib record::tests::sample::sample_recording_of_every_type
    MATS_MCAP=/tmp/sample.mcap pytest tests/python/test_mcap_independent.py
    MATS_BIN=target/debug/mats pytest tests/python/test_mcap_independent.py
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from mcap.reader import make_reader  # noqa: E402
from mcap_ros2.decoder import DecoderFactory  # noqa: E402
from rosbags.highlevel import AnyReader  # noqa: E402
from rosbags.rosbag2.metadata import parse_qos  # noqa: E402
from mcap_support import REPO, non_finite_paths, repo_msg_files, to_plain  # noqa: E402

DELIMITER = "=" * 80
PRIMITIVES = {
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
    "int32", "uint32", "int64", "uint64", "string",
}


GENERATED = "generated-sample"
FRESH = "fresh-run"
SAMPLE_TEST = "record::tests::sample::sample_recording_of_every_type"
FRESH_DECK = REPO / "launch_configs" / "reentry_jettison.toml"


def _paths() -> list[str]:
    raw = os.environ.get("MATS_MCAP", "")
    given = [p for p in raw.split(os.pathsep) if p]
    if given:
        return given
    return [GENERATED, *[str(p) for p in sorted((REPO / "bags").glob("*.mcap"))], FRESH]


PATHS = _paths()


def _generated_sample(tmp_dir: Path) -> Path:
    """Runs the Rust sample writer into tmp_dir and returns the recording's path."""
    if shutil.which("cargo") is None:
        pytest.skip("MATS_MCAP is not set and cargo is not on PATH to write a sample")
    path = tmp_dir / "sample.mcap"
    env = dict(os.environ, MATS_SAMPLE_MCAP=str(path))
    done = subprocess.run(
        ["cargo", "test", "--quiet", "--lib", SAMPLE_TEST, "--", "--exact"],
        cwd=os.environ.get("MATS_CARGO_DIR", REPO), env=env, capture_output=True, text=True,
        timeout=1800,
    )
    assert done.returncode == 0, f"sample writer failed:\n{done.stdout}\n{done.stderr}"
    assert path.is_file(), f"cargo test ran but wrote no {path}:\n{done.stdout}"
    return path


def _fresh_run(tmp_dir: Path) -> Path:
    """Records FRESH_DECK with the mats binary in MATS_BIN and returns the recording's path."""
    binary = os.environ.get("MATS_BIN", "")
    if not binary or not Path(binary).is_file():
        pytest.skip("MATS_BIN is not set to a mats binary to make a fresh recording")
    done = subprocess.run(
        [binary, "run", str(FRESH_DECK), "--out", str(tmp_dir), "--quiet"],
        capture_output=True, text=True, timeout=600,
    )
    assert done.returncode == 0, f"mats run failed:\n{done.stderr}"
    path = tmp_dir / "run.mcap"
    assert path.is_file(), f"mats run wrote no {path}"
    return path


@pytest.fixture(scope="module", params=PATHS, ids=[Path(p).name for p in PATHS])
def bag(request, tmp_path_factory):
    """Everything both readers see in one recording."""
    if request.param == GENERATED:
        path = _generated_sample(tmp_path_factory.mktemp("mcap"))
    elif request.param == FRESH:
        path = _fresh_run(tmp_path_factory.mktemp("run"))
    else:
        path = Path(request.param)
    assert path.is_file(), f"{path} does not exist"
    out = {"path": path, "mcap": [], "rosbags": []}
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        out["header"] = reader.get_header()
        out["summary"] = reader.get_summary()
        out["attachments"] = list(reader.iter_attachments())
        out["metadata"] = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            out["mcap"].append((schema, channel, message, decoded))
    with AnyReader([path]) as reader:
        out["connections"] = list(reader.connections)
        for conn, timestamp, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            again = bytes(reader.typestore.serialize_cdr(msg, conn.msgtype))
            out["rosbags"].append((conn, timestamp, bytes(raw), msg, again))
    return out


def test_header_profile_and_encodings(bag):
    assert bag["header"].profile == "ros2"
    summary = bag["summary"]
    assert summary is not None, "a finished recording has a summary"
    for channel in summary.channels.values():
        assert channel.message_encoding == "cdr", channel.topic
        schema = summary.schemas[channel.schema_id]
        assert schema.encoding == "ros2msg", channel.topic
        assert "/msg/" in schema.name, schema.name
        assert "offered_qos_profiles" in channel.metadata, channel.topic
        assert channel.metadata.get("topic_type_hash") == "", channel.topic
    assert summary.statistics.message_count == len(bag["mcap"]) == len(bag["rosbags"])
    assert len(bag["mcap"]) > 0


def test_rosbags_reserializes_byte_identical(bag):
    bad = [(c.topic, t) for c, t, raw, _msg, again in bag["rosbags"] if raw != again]
    assert not bad, f"{len(bad)} messages re-serialize differently, first: {bad[:3]}"
    for _c, _t, raw, _msg, _again in bag["rosbags"]:
        assert raw[:4] == b"\x00\x01\x00\x00", "little-endian plain CDR encapsulation"


def test_both_decoders_agree(bag):
    mine = [(m[1].topic, m[2].log_time, to_plain(m[3])) for m in bag["mcap"]]
    theirs = [(c.topic, t, to_plain(msg)) for c, t, _raw, msg, _again in bag["rosbags"]]
    assert len(mine) == len(theirs)
    for i, (a, b) in enumerate(zip(mine, theirs)):
        assert a == b, f"message {i} on {a[0]}: mcap-ros2 {a[2]} != rosbags {b[2]}"


def _stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def _quat_norm(q) -> float:
    return math.sqrt(q.x**2 + q.y**2 + q.z**2 + q.w**2)


def _check_state(s, where):
    assert s.vehicle, where
    assert s.header.frame_id, where
    assert s.mass_kg > 0, where
    assert -90.0 <= s.latitude_deg <= 90.0, where
    assert -180.0 < s.longitude_deg <= 180.0, where
    assert s.mach >= 0 and s.dynamic_pressure_pa >= 0, where
    assert s.time_since_phase_start_s >= 0, where
    assert abs(_quat_norm(s.attitude) - 1.0) < 1e-9, f"{where}: |q| = {_quat_norm(s.attitude)}"
    assert s.epoch.split()[-1] in {"UTC", "TAI", "TT", "ET", "TDB", "GPST", "GST", "BDT", "QZSST"}, where


def test_key_fields_finite_and_sane(bag):
    per_type: dict[str, int] = {}
    for schema, channel, message, decoded in bag["mcap"]:
        where = f"{channel.topic} @ {message.log_time}"
        per_type[schema.name] = per_type.get(schema.name, 0) + 1
        plain = to_plain(decoded)
        assert not non_finite_paths(plain), f"{where}: non-finite {non_finite_paths(plain)}"
        header = getattr(decoded, "header", None)
        if header is not None:
            assert 0 <= header.stamp.nanosec < 1_000_000_000, where
            # Contract: log_time is simulation time since T = 0, as is the header stamp.
            assert message.log_time == _stamp_ns(header.stamp), where
        if schema.name == "rosgraph_msgs/msg/Clock":
            assert message.log_time == _stamp_ns(decoded.clock), where
        if schema.name == "mats_msgs/msg/VehicleState":
            _check_state(decoded, where)
        if schema.name == "mats_msgs/msg/GuidanceQuery":
            _check_state(decoded.state, where)
            assert decoded.interrupt in {0, 1, 2, 3, 4}, where
            assert decoded.timeout_s >= 0, where
        if schema.name == "mats_msgs/msg/GuidanceCommand":
            assert all(0.0 <= x <= 1.0 for x in decoded.throttle), where
            assert decoded.attitude_mode in {0, 1, 2} and decoded.phase_request in {0, 1, 2}, where
            if decoded.attitude_mode == 1:
                assert abs(_quat_norm(decoded.attitude) - 1.0) < 1e-9, where
        if schema.name == "mats_msgs/msg/PhaseEvent":
            assert 0 <= decoded.kind <= 10, where
        if schema.name in {"geometry_msgs/msg/Quaternion"}:
            assert abs(_quat_norm(decoded) - 1.0) < 1e-9, where
    assert per_type, "no messages"


def _rosbag2_schema_text(root: str, texts: dict[str, str]) -> str:
    """The ros2msg schema data as rosbag2's LocalMessageDefinitionSource builds it: the root
    text, then each dependency once, depth first, dependencies of each type sorted by name."""
    seen: set[str] = set()

    def deps(name: str) -> list[str]:
        pkg = name.split("/")[0]
        out = set()
        for line in texts[name].splitlines():
            words = line.strip().split()
            if not words or words[0].startswith("#"):
                continue
            base = words[0].split("[")[0].split("<=")[0]
            if base in PRIMITIVES or "=" in words[0]:
                continue
            parts = base.split("/")
            out.add(f"{pkg}/{parts[0]}" if len(parts) == 1 else f"{parts[0]}/{parts[-1]}")
        return sorted(out)

    def full(short: str) -> str:
        pkg, typ = short.split("/")
        return f"{pkg}/msg/{typ}"

    def rec(name: str) -> str:
        result = texts[name]
        for dep in deps(name):
            if dep not in seen:
                seen.add(dep)
                result += f"\n{DELIMITER}\nMSG: {dep}\n" + rec(full(dep))
        return result

    return rec(root)


def test_schemas_are_repo_msg_texts_the_rosbag2_way(bag):
    texts = {name: path.read_text() for name, path in repo_msg_files().items()}
    summary = bag["summary"]
    for schema in summary.schemas.values():
        assert schema.name in texts, f"{schema.name} is not a type of this repository"
        expected = _rosbag2_schema_text(schema.name, texts)
        assert schema.data.decode() == expected, schema.name


def test_deck_attachment_and_mats_metadata(bag):
    meta = bag["metadata"].get("mats")
    assert meta is not None, "metadata record 'mats' missing"
    for key in ("mats_version", "deck_name", "deck_sha256", "command_line", "time_base",
                "epoch", "time_scale"):
        assert key in meta, key
    assert meta["time_base"] == "log_time = simulation time in ns since mission T=0"
    assert meta["epoch"].endswith(" " + meta["time_scale"])
    decks = [a for a in bag["attachments"] if a.media_type == "application/toml"]
    assert len(decks) == 1, "exactly one deck attachment"
    deck = decks[0]
    assert deck.name == meta["deck_name"]
    assert hashlib.sha256(deck.data).hexdigest() == meta["deck_sha256"]


def test_qos_metadata_parses(bag):
    for conn in bag["connections"]:
        profiles = conn.ext.offered_qos_profiles
        assert len(profiles) == 1, conn.topic
        qos = profiles[0]
        assert qos.reliability.name in {"RELIABLE", "BEST_EFFORT"}, conn.topic
        assert qos.durability.name in {"VOLATILE", "TRANSIENT_LOCAL"}, conn.topic
        assert qos.history.name in {"KEEP_LAST", "KEEP_ALL"}, conn.topic
    summary = bag["summary"]
    for channel in summary.channels.values():
        parsed = parse_qos(channel.metadata["offered_qos_profiles"])
        assert parsed and isinstance(parsed[0].depth, int), channel.topic


# ---- recordings of runs: the topic contract and an independent geodetic check ----------------

# WGS-84 (NIMA TR8350.2, Table 3.1): every deck recorded here flies about the WGS-84 Earth (its
# header print says so); the rotation rate is not assumed but measured from /tf.
WGS84_A_M = 6378137.0
WGS84_F = 1.0 / 298.257223563


def _run_only(bag):
    topics = {c.topic for c in bag["summary"].channels.values()}
    if "/tf_static" not in topics:
        pytest.skip("not the recording of a run")
    return topics


def _by_topic(bag, topic):
    return [(m.log_time, d) for _s, c, m, d in bag["mcap"] if c.topic == topic]


def _qmat(q) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w): v_parent = M v_child."""
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _geodetic(r_ecef: np.ndarray) -> tuple[float, float, float]:
    """Geodetic latitude, longitude (rad) and height (m) on WGS-84 by fixed-point iteration on
    the latitude (Bowring's starting value; converges to 1e-15 rad in a few steps above the
    surface), written independently of mats' conversion."""
    a, f = WGS84_A_M, WGS84_F
    e2 = f * (2 - f)
    x, y, z = r_ecef
    p = math.hypot(x, y)
    lon = math.atan2(y, x)
    lat = math.atan2(z, p * (1 - e2))
    for _ in range(50):
        n = a / math.sqrt(1 - e2 * math.sin(lat) ** 2)
        h = p / math.cos(lat) - n
        new = math.atan2(z, p * (1 - e2 * n / (n + h)))
        if abs(new - lat) < 1e-16:
            lat = new
            break
        lat = new
    n = a / math.sqrt(1 - e2 * math.sin(lat) ** 2)
    h = p / math.cos(lat) - n
    return lat, lon, h


def _ned(lat: float, lon: float) -> np.ndarray:
    """Rows: north, east, down unit vectors in Earth-fixed axes."""
    sp, cp, sl, cl = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    return np.array([[-sp * cl, -sp * sl, cp], [-sl, cl, 0.0], [-cp * cl, -cp * sl, -sp]])


def test_run_topics_clock_and_one_of_each_per_state(bag):
    topics = _run_only(bag)
    meta = bag["metadata"]["mats"]
    ns = meta.get("namespace", "/mats")
    assert {"/clock", "/tf", f"{ns}/events"} <= topics
    vehicles = sorted({t.split("/")[-2] for t in topics if t.endswith("/state")})
    assert vehicles, "a vehicle state topic"
    clock = [t for t, _ in _by_topic(bag, "/clock")]
    assert clock == sorted(set(clock)), "/clock strictly increasing"
    assert clock[0] == 0, "/clock starts at T = 0"
    n_tf = len(_by_topic(bag, "/tf"))
    n_states = 0
    for v in vehicles:
        states = _by_topic(bag, f"{ns}/{v}/state")
        odoms = _by_topic(bag, f"{ns}/{v}/odom")
        assert len(states) == len(odoms) > 0, v
        stamps = [t for t, _ in states]
        assert stamps == sorted(stamps), f"{v}: states in time order"
        assert set(stamps) <= set(clock), f"{v}: every state time is on /clock"
        n_states += len(states)
    assert n_tf == n_states
    events = _by_topic(bag, f"{ns}/events")
    kinds = [e.kind for _, e in events]
    assert kinds[0] == 10 and 8 in kinds, "RUN_START first, RUN_END present"
    assert len(_by_topic(bag, "/tf_static")) == 1


def test_run_odom_and_tf_agree_with_state(bag):
    topics = _run_only(bag)
    ns = bag["metadata"]["mats"].get("namespace", "/mats")
    frame = bag["metadata"]["mats"]["frame"]
    tfs = [d for _, d in _by_topic(bag, "/tf")]
    states_all = []
    for t in sorted(t for t in topics if t.endswith("/state")):
        v = t.split("/")[-2]
        for (_, s), (_, o) in zip(_by_topic(bag, t), _by_topic(bag, f"{ns}/{v}/odom")):
            assert o.header.frame_id == f"mats_{frame}" and o.child_frame_id == f"{v}/base_link"
            assert (o.pose.pose.position.x, o.pose.pose.position.y, o.pose.pose.position.z) == tuple(s.position_m)
            r = _qmat(s.attitude)
            v_body = r.T @ np.array(s.velocity_m_s)
            twist = np.array([o.twist.twist.linear.x, o.twist.twist.linear.y, o.twist.twist.linear.z])
            assert np.allclose(twist, v_body, rtol=0, atol=1e-9), (v, s.header.stamp)
            states_all.append(s)
    for s, tf in zip(states_all, tfs):
        base = tf.transforms[0]
        assert base.child_frame_id.endswith("/base_link")
        tr = base.transform.translation
        assert (tr.x, tr.y, tr.z) == tuple(s.position_m)
        assert _stamp_ns(base.header.stamp) == _stamp_ns(s.header.stamp)


def test_val_run_geodetic_and_ned_velocity_independent(bag):
    """lat/lon/alt and v_NED of every state from its inertial position and velocity, through
    the Earth's orientation on /tf and an independent WGS-84 conversion. Tolerances: 1e-11 deg
    (1 µm), 1 µm in height, 1e-8 m/s; measured on the samples: 3e-14 deg, 4e-9 m, 7e-11 m/s.
    The rotation rate is measured from /tf (7.292115e-5 rad/s to 1e-17)."""
    _run_only(bag)
    tfs = [d for _, d in _by_topic(bag, "/tf")]
    earth = [(_stamp_ns(tf.transforms[1].header.stamp) * 1e-9, _qmat(tf.transforms[1].transform.rotation)) for tf in tfs]
    assert all(tf.transforms[1].child_frame_id == "earth" for tf in tfs)
    # Rotation rate from the first and last orientation of the Earth (about +z).
    (t0, m0), (t1, m1) = earth[0], max(earth, key=lambda e: e[0])
    rel = m0.T @ m1
    turned = math.atan2(rel[1, 0], rel[0, 0])
    span = t1 - t0
    # The angle wraps once per sidereal day; count the turns from a coarse rate (any Earth
    # rate within 1 % resolves the turns for spans up to ~50 days).
    coarse = 7.29e-5
    turns = round((coarse * span - turned) / (2 * math.pi))
    omega = (turned + 2 * math.pi * turns) / span
    assert abs(omega - 7.292115e-5) < 1e-12, f"rotation rate from /tf {omega}"
    states = [s for _s, c, _m, s in bag["mcap"] if c.topic.endswith("/state")]
    worst = {"lat": 0.0, "lon": 0.0, "alt": 0.0, "vned": 0.0}
    for s, (_t, m) in zip(states, earth):
        r_i = np.array(s.position_m)
        v_i = np.array(s.velocity_m_s)
        r_e = m.T @ r_i  # p_inertial = M p_earth
        v_rel_i = v_i - np.cross([0.0, 0.0, omega], r_i)
        v_e = m.T @ v_rel_i
        lat, lon, h = _geodetic(r_e)
        dlon = (math.degrees(lon) - s.longitude_deg + 180.0) % 360.0 - 180.0
        worst["lat"] = max(worst["lat"], abs(math.degrees(lat) - s.latitude_deg))
        worst["lon"] = max(worst["lon"], abs(dlon))
        worst["alt"] = max(worst["alt"], abs(h - s.altitude_m))
        v_ned = _ned(lat, lon) @ v_e
        worst["vned"] = max(worst["vned"], float(np.max(np.abs(v_ned - np.array(s.velocity_ned_m_s)))))
    print(f"{bag['path'].name}: worst {worst}, omega {omega!r}")
    assert worst["lat"] < 1e-11 and worst["lon"] < 1e-11, worst
    assert worst["alt"] < 1e-6, worst
    assert worst["vned"] < 1e-8, worst
    site = _by_topic(bag, "/tf_static")[0][1].transforms[0]
    lat, lon, _h = _geodetic(np.array([site.transform.translation.x, site.transform.translation.y, site.transform.translation.z]))
    up = _qmat(site.transform.rotation)[:, 2]
    normal = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    assert np.allclose(up, normal, atol=1e-12), (up, normal)


def test_guidance_queries_answered_once_with_the_printed_state(bag):
    """Every recorded guidance query has exactly one command with its sequence number, logged
    at the query's time; sequences increase; the query's state is a recorded state of the same
    instant (the print point at the interrupt)."""
    topics = _run_only(bag)
    queries = sorted(t for t in topics if t.endswith("/guidance/query"))
    if not queries:
        pytest.skip("no guidance in this run")
    for qt in queries:
        prefix = qt[: -len("/guidance/query")]
        qs = _by_topic(bag, qt)
        cs = {c.sequence: (t, c) for t, c in _by_topic(bag, prefix + "/guidance/command")}
        seqs = [q.sequence for _, q in qs]
        assert seqs == sorted(set(seqs)) and seqs[0] >= 1, f"{qt}: sequences strictly increasing"
        states = {}
        for t, s in _by_topic(bag, prefix + "/state"):
            states.setdefault(t, []).append(to_plain(s))
        for t, q in qs:
            assert q.sequence in cs, f"{qt}: query {q.sequence} unanswered"
            tc, c = cs[q.sequence]
            assert tc == t and _stamp_ns(c.header.stamp) == _stamp_ns(q.header.stamp), f"query {q.sequence}"
            assert to_plain(q.state) in states.get(t, []), f"{qt}: state of query {q.sequence}"
