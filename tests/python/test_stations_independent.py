"""Independent check of mats' radar observations (stations.csv) with PyPI `pymap3d` 3.2.0.

Runs launch_configs/two_stage_to_orbit.toml (two tracking stations) with the binary named in
MATS_BIN and, for every print point of every vehicle, compares each station's range, azimuth
and elevation with `pymap3d.geodetic2aer` on the WGS-84 ellipsoid, fed the vehicle's geodetic
latitude, longitude and altitude from trajectory.csv. The range rate is checked against the
central difference of the range on a run printed every 0.01 s.

Run: MATS_BIN=target/debug/mats python -m pytest -q tests/python/test_stations_independent.py
"""
import csv
import os
import subprocess
import tempfile

import pymap3d
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MATS = os.environ.get("MATS_BIN", os.path.join(ROOT, "target", "debug", "mats"))
DECK = os.path.join(ROOT, "launch_configs", "two_stage_to_orbit.toml")
# The deck's stations: (lat deg, lon deg, height m).
STATIONS = {"cape_radar": (28.4816, -80.5766, 5.0), "bermuda": (32.3479, -64.6538, 20.0)}


def run(*sets):
    if not os.path.exists(MATS):
        pytest.fail(f"{MATS} missing: run `cargo build --bin mats` (or set MATS_BIN)")
    out = tempfile.mkdtemp(prefix="mats_stations_")
    cmd = [MATS, "run", DECK, "--out", out, "--quiet", "--no-record"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True)
    rows = lambda name: list(csv.DictReader(open(os.path.join(out, name))))
    return rows("trajectory.csv"), rows("stations.csv")


def test_range_azimuth_elevation_match_pymap3d():
    trajectory, stations = run()
    by_point = {(r["vehicle"], r["phase"], r["t_s"]): r for r in trajectory}
    assert len(stations) == len(STATIONS) * len(trajectory)
    ell = pymap3d.Ellipsoid.from_name("wgs84")
    worst_range = worst_angle = 0.0
    for s in stations:
        p = by_point[(s["vehicle"], s["phase"], s["t_s"])]
        lat0, lon0, h0 = STATIONS[s["station"]]
        az, el, rng = pymap3d.geodetic2aer(float(p["lat_deg"]), float(p["lon_deg"]), float(p["alt_m"]),
                                           lat0, lon0, h0, ell=ell, deg=True)
        worst_range = max(worst_range, abs(float(s["range_m"]) - rng) / rng)
        d_az = (float(s["az_deg"]) - az + 180.0) % 360.0 - 180.0
        worst_angle = max(worst_angle, abs(float(s["el_deg"]) - el), abs(d_az))
        assert (float(s["el_deg"]) >= (5.0 if s["station"] == "bermuda" else 0.0)) == (s["visible"] == "1"), s
    print(f"pymap3d: range {worst_range:.1e} relative, angles {worst_angle:.1e} deg")
    # The trajectory's geodetic coordinates are printed to full precision: agreement to the
    # conversion's rounding.
    assert worst_range < 1e-12, worst_range
    assert worst_angle < 1e-9, worst_angle
    assert any(s["visible"] == "1" and s["station"] == "bermuda" for s in stations), "Bermuda sees the ascent"


def test_range_rate_is_the_derivative_of_range():
    # The first-stage ascent printed every 0.01 s: central differences of the range (error
    # ~ h² r''' / 6 < 1e-4 m/s here) against the printed range rate.
    _, stations = run("phase.10.print_interval_s=0.01", "phase.20.print_interval_s=0.01")
    for name in STATIONS:
        rows = [s for s in stations if s["station"] == name and s["vehicle"] == "launcher" and s["phase"] in ("10", "20")]
        assert len(rows) > 1000, len(rows)
        worst = 0.0
        for a, b, c in zip(rows, rows[1:], rows[2:]):
            ta, tb, tc = float(a["t_s"]), float(b["t_s"]), float(c["t_s"])
            if not (abs((tc - tb) - 0.01) < 1e-9 and abs((tb - ta) - 0.01) < 1e-9) or a["phase"] != c["phase"]:
                continue
            fd = (float(c["range_m"]) - float(a["range_m"])) / (tc - ta)
            worst = max(worst, abs(fd - float(b["range_rate_m_s"])))
        print(f"{name}: range rate vs central difference {worst:.1e} m/s")
        assert worst < 1e-4, (name, worst)
