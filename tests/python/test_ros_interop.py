"""Interop of mats's ROS 2 lockstep link (ros2-client on RustDDS) with an independent DDS
implementation: a guidance peer on Eclipse Cyclone DDS (PyPI `cyclonedds` 11.0.1, ros_peer.py)
speaking the ROS 2 wire conventions. Each scenario runs in a private network namespace
(`unshare -n`, root; `unshare -rn` otherwise), where only loopback exists.

The mats side is a parameter: `engine_command()` builds it. Until the engine's interrupt loop
speaks ROS it is the lockstep probe (examples/lockstep_probe.rs, path from $MATS_LOCKSTEP_PROBE
or target/debug/examples/lockstep_probe), which prints one JSON line per exchange.

Run: python -m pytest -q tests/python/test_ros_interop.py   (after `cargo build --examples`)
"""
import json
import math
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
PROBE = os.environ.get("MATS_LOCKSTEP_PROBE", os.path.join(ROOT, "target", "debug", "examples", "lockstep_probe"))

# WGS-84 equatorial radius, m, and Earth rotation rate, rad/s (NIMA TR8350.2): the probe's
# synthetic states sit on the equator at longitude 0 at T = 0.
A_M = 6378137.0
OMEGA_RAD_S = 7.292115e-5
ENGINES = 2


def engine_command(domain, count, timeout_s, *extra):
    """The mats command of a scenario (the lockstep probe; later `mats run DECK --ros`)."""
    if not os.path.exists(PROBE):
        pytest.fail(f"{PROBE} missing: run `cargo build --example lockstep_probe` (or set MATS_LOCKSTEP_PROBE)")
    return [PROBE, "--domain", str(domain), "--loopback", "--count", str(count), "--timeout-s", str(timeout_s),
            "--engines", str(ENGINES), *extra]


def _netns_prefix():
    for prefix in (["unshare", "-n", "--"], ["unshare", "-rn", "--"]):
        try:
            if subprocess.run(prefix + ["true"], capture_output=True, timeout=10).returncode == 0:
                return prefix
        except (OSError, subprocess.TimeoutExpired):
            pass
    return None


NETNS = _netns_prefix()


def scenario(engine, peer, *, peer_first_s=0.5, peer_late_s=None, timeout_s=90):
    """Runs ros_scenario.py (in a fresh network namespace when possible) and returns its JSON."""
    cmd = [sys.executable, os.path.join(HERE, "ros_scenario.py"), "--engine", json.dumps(engine),
           "--peer", json.dumps(peer), "--timeout-s", str(timeout_s)]
    cmd += ["--peer-late-s", str(peer_late_s)] if peer_late_s is not None else ["--peer-first-s", str(peer_first_s)]
    if NETNS:
        cmd = NETNS + cmd + ["--netns"]
    else:
        warnings.warn("no private network namespace (unshare failed): running on loopback-only DDS configs")
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s + 30)
    assert p.returncode == 0, f"scenario failed: {p.stderr[-3000:]}"
    r = json.loads(p.stdout)
    assert r["engine_rc"] == 0, f"engine exit {r['engine_rc']}: {r['engine_stderr']}"
    return r


def exchanges(r):
    return [x for x in r["engine"] if x["event"] == "exchange"]


def summary(r):
    (s,) = [x for x in r["engine"] if x["event"] == "summary"]
    return s


def peer_events(r, name):
    return [x for x in r["peer"] if x["event"] == name]


def quat_rotate(q, v):
    """Rotates v by the unit quaternion q = (w, x, y, z): independent of nalgebra."""
    w, x, y, z = q
    r = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
    return r @ np.asarray(v, dtype=float)


def test_full_exchange_every_answer_checked():
    """Peer already running (the first samples after discovery are lost): handshake, then 30
    queries; every answer checked against what Cyclone sent, every query as Cyclone decoded it
    against the probe's documented synthetic state; telemetry decoded and the /tf chain composed."""
    n = 30
    r = scenario(engine_command(11, n, 5.0, "--telemetry"), ["--domain", "11", "--mode", "echo", "--listen"])
    s = summary(r)
    assert (s["answered"], s["timeouts"], s["disconnects"], s["stale"], s["malformed"]) == (n + 1, 0, 0, 0, 0), s
    sent = {c["msg"]["sequence"]: c["msg"] for c in peer_events(r, "sent_command")}
    ex = exchanges(r)
    assert [x["seq"] for x in ex] == list(range(1, n + 1))
    for x in ex:
        seq, c = x["seq"], x["command"]
        assert x["outcome"] == "command" and x["valid"], x
        assert c["sequence"] == seq
        qa = x["query_attitude"]
        assert c["attitude"] == {"mode": "quaternion", "w": qa["w"], "x": qa["x"], "y": qa["y"], "z": qa["z"]}
        assert c["throttle"] == [seq / 1000.0] * ENGINES and c["engine_on"] == [True, False]
        w = sent[seq]
        assert (w["attitude"], w["throttle"], w["engine_on"]) == ([qa["w"], qa["x"], qa["y"], qa["z"]], c["throttle"], c["engine_on"])

    queries = {q["sequence"]: q for q in peer_events(r, "recv_query") if q["interrupt"] == 1}
    assert sorted(queries) == list(range(1, n + 1))
    for seq, q in queries.items():
        st, t = q["state"], 0.5 * seq
        assert (q["engine_count"], q["timeout_s"], q["frame_id"]) == (ENGINES, 5.0, "j2000")
        assert q["stamp"] == [int(t), round((t - int(t)) * 1e9)] == st["stamp"]
        assert (st["vehicle"], st["phase"], st["epoch"], st["mass_kg"]) == ("probe", 10, f"T+{t:.3f} s", 1000.0)
        assert st["position_m"] == [A_M + 1000.0 * seq, 0.0, 0.0]
        assert st["velocity_m_s"] == [0.0, 7000.0 + seq, 0.0]
        assert st["body_rates_rad_s"] == [0.0, 0.001 * seq, 0.0]
        assert st["sensed_acceleration_body_m_s2"] == [20.0, 0.0, 0.0]
        assert st["time_since_phase_start_s"] == t
        # Earth turned by ωt since T = 0: the point is west of longitude 0 by that angle.
        assert abs(st["altitude_m"] - 1000.0 * seq) < 1e-6 and abs(st["latitude_deg"]) < 1e-12
        assert abs(st["longitude_deg"] + math.degrees(OMEGA_RAD_S * t)) < 1e-9, st["longitude_deg"]

    # Telemetry: /clock, state, odom, /tf, /tf_static, events (the handshake's may be lost).
    clocks = [c["msg"] for c in peer_events(r, "recv_clock")]
    states = {x["msg"]["stamp"][0] * 10**9 + x["msg"]["stamp"][1]: x["msg"] for x in peer_events(r, "recv_state")}
    assert len(clocks) >= n and len(states) >= n
    for seq in range(1, n + 1):
        t = 0.5 * seq
        ns = round(t * 1e9)
        assert [ns // 10**9, ns % 10**9] in clocks
        assert states[ns]["position_m"] == queries[seq]["state"]["position_m"]
    odoms = [x["msg"] for x in peer_events(r, "recv_odom")]
    for o in odoms:
        assert (o["frame_id"], o["child_frame_id"]) == ("mats_j2000", "probe/base_link")
        # REP-105: twist in the body frame = attitude⁻¹ · inertial velocity.
        seq = round((o["stamp"][0] + o["stamp"][1] * 1e-9) / 0.5)
        q = np.array(o["orientation"])
        qinv = np.array([q[0], -q[1], -q[2], -q[3]])
        assert np.allclose(o["linear"], quat_rotate(qinv, [0.0, 7000.0 + seq, 0.0]), rtol=0, atol=1e-9)
    (static,) = [t for m in peer_events(r, "recv_tf_static") for t in m["msg"]]
    assert (static["parent"], static["child"]) == ("earth", "launch_site")
    tf = [t for m in peer_events(r, "recv_tf") for t in m["msg"]]
    base = {tuple(t["stamp"]): t for t in tf if t["child"] == "probe/base_link"}
    earth = {tuple(t["stamp"]): t for t in tf if t["child"] == "earth"}
    assert len(base) >= n and set(base) == set(earth)
    worst = 0.0
    for stamp, b in base.items():
        assert b["parent"] == "mats_j2000" == earth[stamp]["parent"]
        t = stamp[0] + stamp[1] * 1e-9
        p_inertial = np.array(b["translation"])
        # earth: p_inertial = R p_earth, so p_earth = R⁻¹ p_inertial; launch_site likewise.
        qe = np.array(earth[stamp]["rotation"])
        p_earth = quat_rotate([qe[0], -qe[1], -qe[2], -qe[3]], p_inertial)
        qs = np.array(static["rotation"])
        p_site = quat_rotate([qs[0], -qs[1], -qs[2], -qs[3]], p_earth - np.array(static["translation"]))
        # Reference: the point (A + 1000 seq, 0, 0) inertial, Earth turned by ωt; the pad is at
        # (A, 0, 0) with ENU axes (east, north, up) = (y, z, x) of the Earth-fixed frame.
        rad, th = A_M + 1000.0 * round(t / 0.5), OMEGA_RAD_S * t
        expected = np.array([-rad * math.sin(th), 0.0, rad * math.cos(th) - A_M])
        worst = max(worst, float(np.abs(p_site - expected).max()))
    assert worst < 1e-6, f"launch_site position error {worst} m"
    kinds = [e["msg"]["kind"] for e in peer_events(r, "recv_event")]
    assert kinds == [10, 8], kinds  # RUN_START, RUN_END


def test_slow_peer_engine_waits():
    r = scenario(engine_command(12, 5, 5.0), ["--domain", "12", "--mode", "slow", "--delay-s", "0.3"])
    ex = exchanges(r)
    assert [x["outcome"] for x in ex] == ["command"] * 5
    for x in ex:
        assert x["command"]["sequence"] == x["seq"] and x["valid"]
        assert x["elapsed_s"] >= 0.3, x
    assert summary(r)["timeouts"] == 0


def test_silent_peer_times_out():
    timeout = 0.5
    r = scenario(engine_command(13, 3, timeout), ["--domain", "13", "--mode", "silent"])
    (hs,) = [x for x in r["engine"] if x["event"] == "handshake"]
    assert hs["outcome"] == "command"
    ex = exchanges(r)
    assert [x["outcome"] for x in ex] == ["timeout"] * 3
    for x in ex:
        assert timeout <= x["elapsed_s"] < timeout + 1.0, x
    assert summary(r)["timeouts"] == 3


@pytest.mark.parametrize("death", ["graceful", "kill"])
def test_peer_dies_mid_run(death):
    timeout = 3.0
    r = scenario(engine_command(14 if death == "graceful" else 15, 6, timeout),
                 ["--domain", "14" if death == "graceful" else "15", "--mode", "die", "--answers", "3", "--death", death])
    ex = exchanges(r)
    assert [x["outcome"] for x in ex[:3]] == ["command"] * 3
    rest = ex[3:]
    assert len(rest) == 3
    for x in rest:
        assert x["outcome"] in ("disconnected", "timeout"), x
        assert x["elapsed_s"] < timeout + 1.0, x
    if death == "graceful":
        # A deleted participant is announced: noticed at once, not after the timeout.
        assert [x["outcome"] for x in rest] == ["disconnected"] * 3, rest
        assert rest[0]["elapsed_s"] < 1.0, rest[0]


EXPECTED_ERROR = {1: "throttle 1.5", 2: "attitude is not finite", 3: "norm 2", 4: "body rate 1000", 0: "unknown phase 99"}


def test_garbage_commands_discarded_or_refused():
    n = 10
    r = scenario(engine_command(16, n, 5.0), ["--domain", "16", "--mode", "garbage"])
    ex = exchanges(r)
    assert [x["outcome"] for x in ex] == ["command"] * n
    for x in ex:
        assert x["command"]["sequence"] == x["seq"]
        assert x["valid"] is False, x
        assert EXPECTED_ERROR[x["seq"] % 5] in x["error"], x["error"]
    s = summary(r)
    # Per query: one stale answer (sequence + 1000); a truncated payload and an unknown
    # attitude mode, both undecodable.
    assert (s["stale"], s["malformed"]) == (n, 2 * n), s


def test_peer_starts_after_mats_handshake():
    late = 1.5
    r = scenario(engine_command(17, 5, 5.0), ["--domain", "17", "--mode", "echo"], peer_late_s=late)
    (hs,) = [x for x in r["engine"] if x["event"] == "handshake"]
    assert hs["outcome"] == "command" and hs["elapsed_s"] > late - 0.5, hs
    s = summary(r)
    # Resent every 100 ms while the peer was not there.
    assert s["handshake_queries"] >= 10 and s["answered"] == 6, s
    assert all(x["outcome"] == "command" and x["valid"] for x in exchanges(r))
