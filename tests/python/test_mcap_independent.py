"""Independent check of mats MCAP recordings with third-party readers.

Opens each recording named by MATS_MCAP (one path, or several separated by os.pathsep) with
  * the PyPI `mcap` reader + `mcap-ros2-support` decoder (decodes from the embedded schemas),
  * `rosbags` AnyReader on the bare .mcap (builds its types from the embedded schemas),
decodes every message with both, checks that the two agree, that key fields are finite and
sane, that rosbags re-serializes every message to the identical CDR bytes, that the schemas
are the repository's .msg texts concatenated the rosbag2 way, and that the deck attachment and
the `mats` metadata record are present and consistent.

Tested with: mcap 1.6.0, mcap-ros2-support 0.6.0, rosbags 0.11.9, numpy 2.4.6, pytest 9.2.0.

Without MATS_MCAP, the test writes its own input first: a recording with a few messages of
every type, made by the Rust test `record::tests::sample::sample_recording_of_every_type`
through cargo in the repository (or in MATS_CARGO_DIR; skipped when cargo is not on PATH).
By hand:

    MATS_SAMPLE_MCAP=/tmp/sample.mcap cargo test --lib record::tests::sample::sample_recording_of_every_type
    MATS_MCAP=/tmp/sample.mcap pytest tests/python/test_mcap_independent.py
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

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
SAMPLE_TEST = "record::tests::sample::sample_recording_of_every_type"


def _paths() -> list[str]:
    raw = os.environ.get("MATS_MCAP", "")
    return [p for p in raw.split(os.pathsep) if p] or [GENERATED]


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


@pytest.fixture(scope="module", params=PATHS, ids=[Path(p).name for p in PATHS])
def bag(request, tmp_path_factory):
    """Everything both readers see in one recording."""
    if request.param == GENERATED:
        path = _generated_sample(tmp_path_factory.mktemp("mcap"))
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
