"""Runs one lockstep scenario: the mats side (any command: the lockstep probe now,
`mats run DECK --ros` later) and the Cyclone DDS peer (ros_peer.py), in the order and with the
delays asked, and prints one JSON object: both exit codes, the engine's stdout lines, the tail
of its stderr, and the peer's log lines.

Meant to run inside a private network namespace, where only loopback exists:
    unshare -n -- python ros_scenario.py --netns ...      (as root; `unshare -rn` otherwise)
With --netns it first brings `lo` up (iproute2's `ip`). Both DDS stacks are also configured
loopback-only, so without a namespace nothing leaves the machine either.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--netns", action="store_true", help="bring lo up first (inside unshare -n)")
    ap.add_argument("--engine", required=True, help="JSON list: the mats command")
    ap.add_argument("--peer", required=True, help="JSON list: extra ros_peer.py arguments")
    ap.add_argument("--peer-first-s", type=float, default=None,
                    help="start the peer this long before the engine")
    ap.add_argument("--peer-late-s", type=float, default=None,
                    help="start the peer this long after the engine")
    ap.add_argument("--timeout-s", type=float, default=90.0)
    a = ap.parse_args()

    if a.netns:
        subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
    env = dict(os.environ)
    env["CYCLONEDDS_URI"] = "file://" + os.path.join(HERE, "cyclonedds_loopback.xml")
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "peer.jsonl")
        peer_cmd = [sys.executable, os.path.join(HERE, "ros_peer.py"), "--log", log] + json.loads(a.peer)

        def start_peer():
            p = subprocess.Popen(peer_cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            # Wait for its participant to exist before going on.
            end = time.monotonic() + 20
            while time.monotonic() < end and p.poll() is None:
                if os.path.exists(log) and os.path.getsize(log) > 0:
                    break
                time.sleep(0.02)
            return p

        def start_engine():
            return subprocess.Popen(json.loads(a.engine), env=env, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True)

        if a.peer_late_s is not None:
            engine = start_engine()
            time.sleep(a.peer_late_s)
            peer = start_peer()
        else:
            peer = start_peer()
            time.sleep(a.peer_first_s or 0.0)
            engine = start_engine()
        try:
            out, err = engine.communicate(timeout=a.timeout_s)
            engine_rc = engine.returncode
        except subprocess.TimeoutExpired:
            engine.kill()
            out, err = engine.communicate()
            engine_rc = "hung"
        try:
            _, peer_err = peer.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            peer.terminate()
            _, peer_err = peer.communicate()
        lines = []
        if os.path.exists(log):
            with open(log) as f:
                lines = [json.loads(x) for x in f if x.strip()]
    print(json.dumps({
        "engine_rc": engine_rc,
        "engine": [json.loads(x) for x in out.splitlines() if x.startswith("{")],
        "engine_stderr": err[-4000:],
        "peer_rc": peer.returncode,
        "peer_stderr": peer_err[-4000:],
        "peer": lines,
    }))


if __name__ == "__main__":
    main()
