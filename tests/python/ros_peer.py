"""A guidance peer on Eclipse Cyclone DDS (PyPI `cyclonedds` 11.0.1), independent of mats's
RustDDS stack, speaking the ROS 2 wire conventions (topics `rt/<name>`, types
`mats_msgs::msg::dds_::X_`, plain little-endian CDR). Used by test_ros_interop.py through
ros_scenario.py; run with CYCLONEDDS_URI pointing at cyclonedds_loopback.xml.

It answers `GuidanceQuery` on `rt<ns>/<vehicle>/guidance/query` with `GuidanceCommand` on
`rt<ns>/<vehicle>/guidance/command` according to --mode:
  echo     every query: attitude = the query's attitude, throttle = [seq/1000] * engine_count,
           engine_on = [i even], phase_request none
  slow     as echo, after sleeping --delay-s
  silent   only the handshake (sequence 0) is answered
  die      as echo for --answers real queries, then leaves (--death graceful: deletes its
           participant and exits; kill: SIGKILLs itself, no goodbye on the wire)
  garbage  per query: a stale answer (sequence + 1000), a truncated payload, an answer with
           attitude_mode 9, 20 ms later the real answer with an out-of-range value
           (cycling: throttle 1.5, NaN quaternion, quaternion norm 2, body rate 1000 rad/s,
           jump to phase 99)
With --listen it also logs what it receives on /clock, <ns>/<vehicle>/state, odom, /tf,
/tf_static and <ns>/events. Every line of the log (--log, JSON lines) is what was received or
sent, as decoded or encoded by Cyclone DDS.
"""
import argparse
import json
import math
import os
import signal
import sys
import time

from cyclonedds.core import Policy, Qos, ReadCondition, SampleState, ViewState, InstanceState, WaitSet
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ros_msgs as m  # noqa: E402


def qos(reliable=True, transient_local=False, depth=10):
    return Qos(
        Policy.Reliability.Reliable(duration(seconds=1)) if reliable else Policy.Reliability.BestEffort,
        Policy.Durability.TransientLocal if transient_local else Policy.Durability.Volatile,
        Policy.History.KeepLast(depth),
    )


def finite(x):
    return x if math.isfinite(x) else str(x)


def state_json(s):
    return {
        "stamp": [s.header.stamp.sec, s.header.stamp.nanosec], "frame_id": s.header.frame_id,
        "vehicle": s.vehicle, "phase": s.phase, "time_since_phase_start_s": s.time_since_phase_start_s,
        "epoch": s.epoch, "position_m": list(s.position_m), "velocity_m_s": list(s.velocity_m_s),
        "attitude": [s.attitude.w, s.attitude.x, s.attitude.y, s.attitude.z],
        "body_rates_rad_s": list(s.body_rates_rad_s), "mass_kg": s.mass_kg,
        "latitude_deg": s.latitude_deg, "longitude_deg": s.longitude_deg, "altitude_m": s.altitude_m,
        "velocity_ned_m_s": list(s.velocity_ned_m_s), "mach": s.mach,
        "dynamic_pressure_pa": s.dynamic_pressure_pa,
        "sensed_acceleration_body_m_s2": list(s.sensed_acceleration_body_m_s2),
    }


def command_json(c):
    return {
        "sequence": c.sequence, "attitude_mode": c.attitude_mode,
        "attitude": [finite(c.attitude.w), finite(c.attitude.x), finite(c.attitude.y), finite(c.attitude.z)],
        "body_rates_rad_s": [finite(x) for x in c.body_rates_rad_s], "throttle": [finite(x) for x in c.throttle],
        "engine_on": list(c.engine_on), "phase_request": c.phase_request, "jump_to_phase": c.jump_to_phase,
    }


def tf_json(msg):
    return [{
        "stamp": [x.header.stamp.sec, x.header.stamp.nanosec], "parent": x.header.frame_id,
        "child": x.child_frame_id,
        "translation": [x.transform.translation.x, x.transform.translation.y, x.transform.translation.z],
        "rotation": [x.transform.rotation.w, x.transform.rotation.x, x.transform.rotation.y, x.transform.rotation.z],
    } for x in msg.transforms]


def odom_json(o):
    p, q, v, w = o.pose.pose.position, o.pose.pose.orientation, o.twist.twist.linear, o.twist.twist.angular
    return {
        "stamp": [o.header.stamp.sec, o.header.stamp.nanosec], "frame_id": o.header.frame_id,
        "child_frame_id": o.child_frame_id, "position": [p.x, p.y, p.z], "orientation": [q.w, q.x, q.y, q.z],
        "linear": [v.x, v.y, v.z], "angular": [w.x, w.y, w.z],
    }


def echo(q):
    n = q.engine_count
    return m.GuidanceCommand(
        header=q.header, sequence=q.sequence,
        attitude_mode=m.ATTITUDE_NONE if q.interrupt == m.HANDSHAKE else m.ATTITUDE_QUATERNION,
        attitude=q.state.attitude, body_rates_rad_s=[0.0, 0.0, 0.0],
        throttle=[q.sequence / 1000.0] * n, engine_on=[i % 2 == 0 for i in range(n)],
        phase_request=m.PHASE_REQUEST_NONE, jump_to_phase=0,
    )


def slew(q):
    """The answer of slew mode (a 6DOF vehicle with an autopilot): the attitude turned 30° and
    60° about the integration frame's z axis at interrupts 1 and 2, body rates of 6 deg/s
    about body z at interrupt 3, attitude hold otherwise."""
    c = m.GuidanceCommand(
        header=q.header, sequence=q.sequence, attitude_mode=m.ATTITUDE_NONE,
        attitude=m.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0), body_rates_rad_s=[0.0, 0.0, 0.0],
        throttle=[], engine_on=[], phase_request=m.PHASE_REQUEST_NONE, jump_to_phase=0,
    )
    if q.sequence in (1, 2):
        half = math.radians(30.0 * q.sequence) / 2.0
        c.attitude_mode = m.ATTITUDE_QUATERNION
        c.attitude = m.Quaternion(x=0.0, y=0.0, z=math.sin(half), w=math.cos(half))
    elif q.sequence == 3:
        c.attitude_mode = m.ATTITUDE_BODY_RATES
        c.body_rates_rad_s = [0.0, 0.0, math.radians(6.0)]
    return c


def out_of_range(c):
    """The real answer of garbage mode: one value the engine's validation must refuse."""
    k = c.sequence % 5
    if k == 1:
        c.throttle = [1.5] + [0.5] * (len(c.throttle) - 1)
    elif k == 2:
        c.attitude = m.Quaternion(x=0.0, y=0.0, z=0.0, w=float("nan"))
    elif k == 3:
        c.attitude = m.Quaternion(x=0.0, y=0.0, z=0.0, w=2.0)
    elif k == 4:
        c.attitude_mode = m.ATTITUDE_BODY_RATES
        c.body_rates_rad_s = [0.0, 1000.0, 0.0]
    else:
        c.phase_request = m.PHASE_REQUEST_JUMP
        c.jump_to_phase = 99
    return c


def wait_matched(writer, what, timeout_s=15.0):
    end = time.monotonic() + timeout_s
    while not writer.get_matched_subscriptions():
        if time.monotonic() > end:
            raise SystemExit(f"ros_peer: no reader matched {what} within {timeout_s} s")
        time.sleep(0.01)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--namespace", default="/mats")
    ap.add_argument("--vehicle", default="probe")
    ap.add_argument("--mode", choices=["echo", "slow", "silent", "die", "garbage", "slew"], default="echo")
    ap.add_argument("--delay-s", type=float, default=0.3)
    ap.add_argument("--answers", type=int, default=3)
    ap.add_argument("--death", choices=["graceful", "kill"], default="graceful")
    ap.add_argument("--listen", action="store_true")
    ap.add_argument("--log", required=True)
    ap.add_argument("--run-s", type=float, default=60.0, help="give up after this long")
    a = ap.parse_args()

    log = open(a.log, "w", buffering=1)

    def emit(**kw):
        log.write(json.dumps(kw) + "\n")

    dp = DomainParticipant(a.domain)
    base = f"rt{a.namespace}/{a.vehicle}"
    q_topic = Topic(dp, f"{base}/guidance/query", m.GuidanceQuery)
    c_topic = Topic(dp, f"{base}/guidance/command", m.GuidanceCommand)
    reader = DataReader(dp, q_topic, qos=qos())
    writer = DataWriter(dp, c_topic, qos=qos())
    bad_dp = bad_writer = None
    if a.mode == "garbage":
        # Another type under the same DDS type name needs its own participant.
        bad_dp = DomainParticipant(a.domain)
        bad_writer = DataWriter(bad_dp, Topic(bad_dp, f"{base}/guidance/command", m.TruncatedGuidanceCommand), qos=qos())

    ws = WaitSet(dp)
    ws.attach(ReadCondition(reader, SampleState.Any | ViewState.Any | InstanceState.Any))
    listeners = []
    if a.listen:
        ns = a.namespace
        for name, topic, typ, q, fmt in [
            ("clock", "rt/clock", m.Clock, qos(reliable=False, depth=1), lambda x: [x.clock.sec, x.clock.nanosec]),
            ("state", f"{base}/state", m.VehicleState, qos(), state_json),
            ("odom", f"{base}/odom", m.Odometry, qos(), odom_json),
            ("tf", "rt/tf", m.TFMessage, qos(depth=100), tf_json),
            ("tf_static", "rt/tf_static", m.TFMessage, qos(transient_local=True, depth=1), tf_json),
            ("event", f"rt{ns}/events", m.PhaseEvent, qos(transient_local=True, depth=100),
             lambda e: {"vehicle": e.vehicle, "phase": e.phase, "next_phase": e.next_phase, "kind": e.kind,
                        "criterion": e.criterion, "detail": e.detail, "stamp": [e.header.stamp.sec, e.header.stamp.nanosec]}),
        ]:
            r = DataReader(dp, Topic(dp, topic, typ), qos=q)
            ws.attach(ReadCondition(r, SampleState.Any | ViewState.Any | InstanceState.Any))
            listeners.append((name, r, fmt, typ))
    emit(event="ready", mode=a.mode, pid=os.getpid())

    answered = 0
    seen_engine = False
    end = time.monotonic() + a.run_s
    while time.monotonic() < end:
        ws.wait(duration(milliseconds=50))
        for name, r, fmt, typ in listeners:
            for x in r.take(N=100):
                if isinstance(x, typ):  # not an InvalidSample (a writer leaving)
                    emit(event="recv_" + name, msg=fmt(x))
        if seen_engine and not reader.get_matched_publications():
            emit(event="engine_gone")
            return
        for q in reader.take(N=100):
            if not isinstance(q, m.GuidanceQuery):
                continue
            seen_engine = True
            emit(event="recv_query", sequence=q.sequence, interrupt=q.interrupt, engine_count=q.engine_count,
                 timeout_s=q.timeout_s, stamp=[q.header.stamp.sec, q.header.stamp.nanosec],
                 frame_id=q.header.frame_id, state=state_json(q.state))
            handshake = q.interrupt == m.HANDSHAKE
            if a.mode == "silent" and not handshake:
                continue
            c = slew(q) if a.mode == "slew" else echo(q)
            if a.mode == "slow" and not handshake:
                time.sleep(a.delay_s)
            if a.mode == "garbage" and not handshake:
                wait_matched(bad_writer, "the truncated-command writer")
                stale = echo(q)
                stale.sequence = q.sequence + 1000
                writer.write(stale)
                bad_writer.write(m.TruncatedGuidanceCommand(header=q.header))
                bad_mode = echo(q)
                bad_mode.attitude_mode = 9
                writer.write(bad_mode)
                emit(event="sent_garbage", sequence=q.sequence)
                time.sleep(0.02)
                c = out_of_range(c)
            writer.write(c)
            emit(event="sent_command", msg=command_json(c))
            if not handshake:
                answered += 1
            if a.mode == "die" and answered >= a.answers:
                emit(event="dying", how=a.death)
                if a.death == "kill":
                    log.flush()
                    os.kill(os.getpid(), signal.SIGKILL)
                writer.wait_for_acks(duration(seconds=1))
                log.close()
                # Deleting the participant (and all it contains) tells the other side at once.
                dp.__del__()
                os._exit(0)
    emit(event="timeout")


if __name__ == "__main__":
    main()
