"""Interop of the real CLI, `mats run DECK --ros --ros-loopback`, with an independent guidance
peer on Eclipse Cyclone DDS (ros_peer.py, PyPI `cyclonedds` 11.0.1, ROS 2 wire conventions),
each scenario in a private network namespace (ros_scenario.py). The deck (decks/ros_guided.toml)
burns one engine in free space with the attitude held, so the effect of each commanded throttle
has a closed form: the rocket equation per one-second segment between interrupts.

Checked: /clock, VehicleState, Odometry, /tf and PhaseEvent as Cyclone decoded them, against
the closed form and against the run's own recording (run.mcap, read by the PyPI `mcap` reader:
live and recorded event streams agree message for message); answers applied; stale, malformed
and invalid commands counted and rejected; each timeout policy; the same answers from a fast and
from a slow peer (and from the deck's offline command script) giving a byte-identical
trajectory.csv; real-time mode (`--realtime 5`): pacing, latching, overrun accounting.

Run: MATS_BIN=target/debug/mats python -m pytest -q tests/python/test_ros_cli.py
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import warnings

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MATS = os.environ.get("MATS_BIN", os.path.join(ROOT, "target", "debug", "mats"))
DECK = os.path.join(HERE, "decks", "ros_guided.toml")
DECK_6DOF = os.path.join(HERE, "decks", "ros_six_dof.toml")
sys.path.insert(0, HERE)
from test_ros_interop import NETNS  # noqa: E402

# The deck's engine and vehicle; g0 = 9.80665 m/s² (standard gravity, exact by definition).
F_N, ISP_S, M0_KG, G0 = 10000.0, 300.0, 1000.0, 9.80665
N_INTERRUPTS = 10  # at the phase start (t = 0) and at t = 1, …, 9 s
# PhaseEvent kinds (msg/msg/PhaseEvent.msg).
PHASE_START, PHASE_END, INTERRUPT, TIMEOUT, COMMAND_REJECTED, RUN_END, ERROR, RUN_START = 0, 1, 4, 5, 6, 8, 9, 10


def closed_form(throttles):
    """Speed (m/s) and mass (kg) after one-second burns at these throttles (rocket equation)."""
    v, m = 0.0, M0_KG
    for tau in throttles:
        m1 = m - tau * F_N / (ISP_S * G0)
        v += ISP_S * G0 * math.log(m / m1)
        m = m1
    return v, m


def cli(domain, peer, *extra, peer_late_s=None, out=None, deck=DECK):
    """Runs `mats run DECK --ros` against ros_peer.py; returns the scenario JSON plus the run's
    outputs (summary.json when written, trajectory.csv text, the recording's messages)."""
    if not os.path.exists(MATS):
        pytest.fail(f"{MATS} missing: run `cargo build --bin mats` (or set MATS_BIN)")
    out = out or tempfile.mkdtemp(prefix="mats_ros_cli_")
    engine = [MATS, "run", deck, "--out", out, "--quiet", "--ros", "--ros-loopback", "--ros-domain", str(domain),
              *extra]
    cmd = [sys.executable, os.path.join(HERE, "ros_scenario.py"), "--engine", json.dumps(engine),
           "--peer", json.dumps(["--domain", str(domain), *peer]), "--timeout-s", "90"]
    cmd += ["--peer-late-s", str(peer_late_s)] if peer_late_s is not None else ["--peer-first-s", "0.5"]
    if NETNS:
        cmd = NETNS + cmd + ["--netns"]
    else:
        warnings.warn("no private network namespace (unshare failed): running on loopback-only DDS configs")
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=150)
    assert p.returncode == 0, f"scenario failed: {p.stderr[-3000:]}"
    r = json.loads(p.stdout)
    r["out"] = out
    path = os.path.join(out, "summary.json")
    r["summary"] = json.load(open(path)) if os.path.exists(path) else None
    r["csv"] = open(os.path.join(out, "trajectory.csv")).read()
    r["bag"] = recorded(os.path.join(out, "run.mcap"))
    return r


def recorded(path):
    """(topic, log_time, decoded message) of every message of a recording."""
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        return [(ch.topic, msg.log_time, m) for _, ch, msg, m in reader.iter_decoded_messages()]


def peer(r, name):
    return [x for x in r["peer"] if x["event"] == name]


def ns(stamp):
    return stamp[0] * 10**9 + stamp[1]


def offline_csv(extra_toml="", deck=DECK):
    """trajectory.csv of `mats run` without ROS, optionally with extra deck text."""
    with tempfile.TemporaryDirectory() as tmp:
        offline = os.path.join(tmp, "offline.toml")
        with open(offline, "w") as f:
            f.write(open(deck).read() + extra_toml)
        subprocess.run([MATS, "run", offline, "--out", tmp, "--quiet", "--no-record"], check=True, capture_output=True)
        return open(os.path.join(tmp, "trajectory.csv")).read()


def speed_mass(summary):
    f = summary["vehicles"]["probe"]["final"]
    return math.sqrt(sum(x * x for x in f["v_m_s"])), f["mass_kg"]


@pytest.fixture(scope="module")
def echo_run():
    return cli(21, ["--mode", "echo", "--listen"])


def test_cli_lockstep_telemetry_and_answers(echo_run):
    r = echo_run
    assert r["engine_rc"] == 0, r["engine_stderr"]
    s = r["summary"]
    g = s["guidance"]["probe"]
    assert g["handshake_done"] and (g["answered"], g["timeouts"], g["stale"], g["malformed"]) == (N_INTERRUPTS, 0, 0, 0), g
    # Answers applied: query k (at t = k - 1 s) commanded throttle k/1000 for the next second.
    v, m = speed_mass(s)
    v_ref, m_ref = closed_form([k / 1000.0 for k in range(1, N_INTERRUPTS + 1)])
    assert abs(v - v_ref) < 1e-9 * v_ref and abs(m - m_ref) < 1e-9 * m_ref, (v, v_ref, m, m_ref)

    queries = {q["sequence"]: q for q in peer(r, "recv_query") if q["interrupt"] != 0}
    assert sorted(queries) == list(range(1, N_INTERRUPTS + 1))
    for k, q in queries.items():
        t = k - 1.0
        st = q["state"]
        assert q["stamp"] == [int(t), 0] == st["stamp"] and q["engine_count"] == 1 and q["timeout_s"] == 5.0
        assert (st["vehicle"], st["phase"], st["frame_id"]) == ("probe", 10, "j2000")
        speed = math.sqrt(sum(x * x for x in st["velocity_m_s"]))
        v_ref, m_ref = closed_form([j / 1000.0 for j in range(1, k)])
        assert abs(speed - v_ref) <= 1e-9 * max(v_ref, 1.0) and abs(st["mass_kg"] - m_ref) < 1e-9 * m_ref, (k, st)

    # States over DDS equal the recorded ones field for field (the recording is exact).
    bag_states = {ns([m.header.stamp.sec, m.header.stamp.nanosec]): m for topic, _, m in r["bag"]
                  if topic == "/mats/probe/state"}
    dds_states = {ns(x["msg"]["stamp"]): x["msg"] for x in peer(r, "recv_state")}
    print_times = {round(0.5e9 * i) for i in range(0, 25)}  # every 0.5 s to 12 s
    assert set(dds_states) == set(bag_states) == print_times
    for t_ns, st in dds_states.items():
        b = bag_states[t_ns]
        assert st["position_m"] == list(b.position_m) and st["velocity_m_s"] == list(b.velocity_m_s), t_ns
        assert (st["mass_kg"], st["altitude_m"], st["latitude_deg"]) == (b.mass_kg, b.altitude_m, b.latitude_deg)
        assert st["attitude"] == [b.attitude.w, b.attitude.x, b.attitude.y, b.attitude.z]

    # /clock (best effort, keep last 1: samples may be lost): print times, never backwards.
    clocks = [ns(c["msg"]) for c in peer(r, "recv_clock")]
    assert clocks and set(clocks) <= print_times and clocks == sorted(clocks), clocks
    # Odometry and /tf: the same pose as the state of the same stamp (an interrupt publishes
    # its state again, so stamps repeat).
    odoms = [x["msg"] for x in peer(r, "recv_odom")]
    assert {ns(o["stamp"]) for o in odoms} == print_times
    for o in odoms:
        assert (o["frame_id"], o["child_frame_id"]) == ("mats_j2000", "probe/base_link")
        assert o["position"] == dds_states[ns(o["stamp"])]["position_m"]
    base = [t for x in peer(r, "recv_tf") for t in x["msg"] if t["child"] == "probe/base_link"]
    assert {ns(t["stamp"]) for t in base} == print_times
    for t in base:
        assert t["parent"] == "mats_j2000" and t["translation"] == dds_states[ns(t["stamp"])]["position_m"]

    # Events: live (Cyclone) and recorded streams agree message for message.
    live = [x["msg"] for x in peer(r, "recv_event")]
    bag = [{"vehicle": m.vehicle, "phase": m.phase, "next_phase": m.next_phase, "kind": m.kind,
            "criterion": m.criterion, "detail": m.detail, "stamp": [m.header.stamp.sec, m.header.stamp.nanosec]}
           for topic, _, m in r["bag"] if topic == "/mats/events"]
    assert live == bag, (live, bag)
    kinds = [e["kind"] for e in live]
    assert kinds == [RUN_START, PHASE_START] + [INTERRUPT] * N_INTERRUPTS + [PHASE_END, PHASE_START, PHASE_END, RUN_END]
    ends = [e for e in live if e["kind"] == PHASE_END]
    assert [(e["phase"], e["next_phase"]) for e in ends] == [(10, 20), (20, 20)]


def test_cli_same_answers_give_identical_trajectories(echo_run):
    """A slow peer (0.2 s per answer: the engine waits) and the deck's offline command script
    with the answers the fast peer sent give byte-identical trajectories."""
    slow = cli(22, ["--mode", "slow", "--delay-s", "0.2"])
    assert slow["engine_rc"] == 0, slow["engine_stderr"]
    assert slow["summary"]["guidance"]["probe"]["timeouts"] == 0
    assert slow["csv"] == echo_run["csv"]
    script = ""
    for c in (x["msg"] for x in peer(echo_run, "sent_command")):
        if c["sequence"] == 0:
            continue
        script += (f"\n[[command]]\nsequence = {c['sequence']}\nattitude_quat = {json.dumps(c['attitude'])}\n"
                   f"throttle = {json.dumps(c['throttle'])}\nengines_on = {json.dumps(c['engine_on']).lower()}\n")
    assert offline_csv(script) == echo_run["csv"]


def test_cli_six_dof_autopilot_executes_commands():
    """A 6DOF rigid body steered over ROS 2: the peer's quaternion and body-rate commands are
    accepted and executed by the vehicle's autopilot (the recorded body rates converge to the
    commanded 6 deg/s about body z), and the deck's offline command script with the same
    answers gives a byte-identical trajectory."""
    r = cli(28, ["--mode", "slew", "--vehicle", "body"], deck=DECK_6DOF)
    assert r["engine_rc"] == 0, r["engine_stderr"]
    assert not [e for e in r["summary"]["events"] if e["kind"] == "command_rejected"]
    states = [msg for topic, _, msg in r["bag"] if topic == "/mats/body/state"]
    assert states, "no recorded state"
    w = states[-1].body_rates_rad_s
    # 12 s after the rate command, the transient is down to e^(-ζ ωn 12) ≈ 5e-8 of the rate.
    rate = math.radians(6.0)
    assert abs(w[0]) < 1e-8 and abs(w[1]) < 1e-8 and abs(w[2] - rate) < 1e-8, w
    script = ""
    for c in (x["msg"] for x in peer(r, "sent_command")):
        if c["sequence"] == 0:
            continue
        if c["attitude_mode"] == 1:
            script += f"\n[[command]]\nsequence = {c['sequence']}\nattitude_quat = {json.dumps(c['attitude'])}\n"
        elif c["attitude_mode"] == 2:
            # The deck takes deg/s: the peer sent radians(6.0), which the engine's 6.0.to_radians()
            # reproduces bit for bit.
            assert c["body_rates_rad_s"] == [0.0, 0.0, math.radians(6.0)], c
            script += f"\n[[command]]\nsequence = {c['sequence']}\nbody_rates_deg_s = [0.0, 0.0, 6.0]\n"
    assert script.count("[[command]]") == 3, script
    assert offline_csv(script, deck=DECK_6DOF) == r["csv"]


EXPECTED_ERROR = {1: "throttle 1.5", 2: "attitude is not finite", 3: "norm 2", 4: "body rate 1000", 0: "unknown phase 99"}


def test_cli_garbage_commands_counted_and_rejected():
    r = cli(23, ["--mode", "garbage"])
    assert r["engine_rc"] == 0, r["engine_stderr"]
    g = r["summary"]["guidance"]["probe"]
    # Per query: a stale answer (sequence + 1000), a truncated payload and an unknown attitude
    # mode (undecodable), then an out-of-range answer the engine rejects.
    assert (g["stale"], g["malformed"], g["timeouts"]) == (N_INTERRUPTS, 2 * N_INTERRUPTS, 0), g
    rejected = [e for e in r["summary"]["events"] if e["kind"] == "command_rejected"]
    assert len(rejected) == N_INTERRUPTS
    for k, e in enumerate(rejected, start=1):
        assert EXPECTED_ERROR[k % 5] in e["detail"] and e["detail"].endswith("policy hold"), e
    # Policy hold with nothing ever accepted: the deck's own throttle flew the whole phase.
    assert r["csv"] == offline_csv()


def test_cli_silent_peer_each_timeout_policy():
    hold = cli(24, ["--mode", "silent"], "--ros-timeout-s", "0.3")
    assert hold["engine_rc"] == 0, hold["engine_stderr"]
    timeouts = [e for e in hold["summary"]["events"] if e["kind"] == "timeout"]
    assert len(timeouts) == N_INTERRUPTS and "within 0.3 s" in timeouts[0]["detail"], timeouts[0]
    assert hold["csv"] == offline_csv()

    default = cli(25, ["--mode", "silent"], "--ros-timeout-s", "0.3", "--set", "phase.10.guidance.on_timeout=default",
                  "--set", "phase.10.guidance.default_throttle=[0.5]")
    assert default["engine_rc"] == 0, default["engine_stderr"]
    v, m = speed_mass(default["summary"])
    v_ref, m_ref = closed_form([0.5] * N_INTERRUPTS)
    assert abs(v - v_ref) < 1e-9 * v_ref and abs(m - m_ref) < 1e-9 * m_ref, (v, v_ref)

    abort = cli(26, ["--mode", "silent", "--listen"], "--ros-timeout-s", "0.3", "--set",
                "phase.10.guidance.on_timeout=abort")
    assert abort["engine_rc"] not in (0, "hung") and "policy abort" in abort["engine_stderr"], abort["engine_stderr"]
    assert abort["summary"] is None
    # Outputs finalized: the trajectory up to the stop, the recording closed with TIMEOUT, ERROR.
    assert abort["csv"].splitlines()[1].startswith("probe,10,0.0,")
    kinds = [m.kind for topic, _, m in abort["bag"] if topic == "/mats/events"]
    assert kinds[-2:] == [TIMEOUT, ERROR], kinds
    live = [x["msg"]["kind"] for x in peer(abort, "recv_event")]
    assert live == kinds, (live, kinds)


def test_cli_realtime_paces_and_latches():
    factor = 5.0
    r = cli(27, ["--mode", "echo"], "--realtime", str(factor))
    assert r["engine_rc"] == 0, r["engine_stderr"]
    rt = r["summary"]["realtime"]
    # Stated tolerance: 0.1 s of wall time over the 2.4 s run (sleep wake-up on 2 loaded cores).
    assert rt["factor"] == factor and rt["sim_span_s"] == 12.0
    assert abs(rt["wall_span_s"] - 12.0 / factor) < 0.1, rt
    assert rt["overruns"] <= rt["paced_points"] and rt["max_lateness_s"] >= rt["mean_lateness_s"] >= 0.0
    assert "overruns" in r["engine_stderr"] and "realtime x5" in r["engine_stderr"], r["engine_stderr"]
    latch = r["summary"]["latch"]
    assert latch["interrupts"] == N_INTERRUPTS and latch["stale"] == 0 and latch["timeouts"] == 0, latch
    # Which command was applied where, from the interrupt events; each one answers an earlier
    # query. The closed form over that schedule must match the trajectory.
    applied = {}
    for e in r["summary"]["events"]:
        if e["kind"] == "interrupt":
            q, c = e["detail"].removeprefix("query ").split(": latched command ")
            applied[int(q)] = int(c.removesuffix(" applied"))
    assert applied and all(c < q for q, c in applied.items()), applied
    assert latch["latched"] == len(applied) >= N_INTERRUPTS - 2, latch
    throttle, schedule = 1.0, []
    for k in range(1, N_INTERRUPTS + 1):
        if k in applied:
            throttle = applied[k] / 1000.0
        schedule.append(throttle)
    v, m = speed_mass(r["summary"])
    v_ref, m_ref = closed_form(schedule)
    assert abs(v - v_ref) < 1e-9 * v_ref and abs(m - m_ref) < 1e-9 * m_ref, (v, v_ref, schedule)
