#!/usr/bin/env python3
"""Independent reference for the "ballistic_sphere" case (launch_configs/ballistic_sphere.toml).

Problem: a sphere of m = 14.5939 kg, reference area A = 0.01824 m^2, constant Cd = 0.1, released
at rest 9144 m above a non-rotating spherical Earth (R = 6378137 m, mu = 3.986004418e14 m^3/s^2,
point-mass gravity), drag 0.5 rho v^2 Cd A with the U.S. Standard Atmosphere 1976 density, until
the altitude reaches 0. Starting at rest, the motion is purely radial, so it is integrated as the
1-D problem  h'' = -mu/(R+h)^2 + (rho(h) Cd A / 2m) v^2  (v = h' < 0),  state (h, v).

Nothing here calls mats. Density: the U.S. Standard Atmosphere 1976 troposphere in closed form
from the Standard's defining constants (NASA-TM-X-74335 Table 2 and Table 4: g0 = 9.80665,
R* = 8314.32 J/(kmol K), M0 = 28.9644 kg/kmol, r0 = 6356766 m, T0 = 288.15 K, p0 = 101325 Pa,
L = -6.5 K/km'; T = T0 + L H, p = p0 (T/T0)^(-g0 M0/(R* L)), rho = p M0/(R* T), H = r0 h/(r0 + h),
eqs. 18, 33a, 42); the whole flight is below 11 km. Cross-checks (the script stops if they fail):
  * ambiance 1.3.1 (ICAO 1993 = USSA-1976 below 80 km') along the path: agrees to < 1e-6
    relative, the whole difference being ICAO's rounded M0 = 28.96442 / R = 287.05287 (7e-7);
  * ussa1976 0.3.4 on a grid 0..9144 m: agrees to < 1e-6 (it derives M0 = 28.964425 from the
    composition table).
The trajectory is also flown with ambiance's density to show what that 7e-7 changes (printed and
written into the header).

Integration: scipy 1.17.1 solve_ivp DOP853, segment by segment between the output times (each
output is a step end), at rtol = 1e-13 (the reference) and rtol = 1e-11 (the check), atol =
1e-3 * rtol in m and m/s. Impact (h = 0) is found by a scipy event on the last segment and then
confirmed by integrating exactly to the event time (|h| printed, must be < 1e-7 m).
Accuracy is established by the agreement of the two tolerances (printed, and written into the
TSV header), and of the two density sources.

Packages: numpy==2.4.6, scipy==1.17.1, ambiance==1.3.1, ussa1976==0.3.4 (checks only). Python 3.11.
Run (from the repository root, ~1 min):
    python3 tests/reference/gen_ballistic_sphere.py
Writes tests/reference/data/ballistic_sphere_reference.tsv: t_s, alt_m, speed_m_s (|v|, downward)
and accel_m_s2 (h'') every 5 s, and a last row at impact.
"""
import math
import sys
from pathlib import Path

import ambiance
import numpy as np
from scipy.integrate import solve_ivp

OUT = Path(__file__).resolve().parents[2] / "tests" / "reference" / "data" / "ballistic_sphere_reference.tsv"

MU = 3.986004418e14  # m^3/s^2 (WGS-84 GM)
RE = 6378137.0  # m
MASS = 14.5939  # kg
AREA = 0.01824  # m^2
CD = 0.1
H0 = 9144.0  # m (30 000 ft)
DT_OUT = 5.0

# USSA-1976 constants (NASA-TM-X-74335 Table 2 / Table 4)
G0, RSTAR, M0, R0, T0, P0, LAPSE = 9.80665, 8314.32, 28.9644, 6356766.0, 288.15, 101325.0, -6.5e-3


def rho_closed_form(h):
    hp = R0 * h / (R0 + h)
    t = T0 + LAPSE * hp
    p = P0 * (t / T0) ** (-G0 * M0 / (RSTAR * LAPSE))
    return p * M0 / (RSTAR * t)


def rho_ambiance(h):
    return float(ambiance.Atmosphere(h).density[0])


DENSITY_CHECK = [0.0]
DENSITY = [rho_closed_form]


def rhs(_t, y):
    h, v = y
    rho = DENSITY[0](h)
    if 0.0 <= h <= H0:
        rel = abs(rho_ambiance(h) / rho_closed_form(h) - 1.0)
        DENSITY_CHECK[0] = max(DENSITY_CHECK[0], rel)
    return [v, -MU / (RE + h) ** 2 + 0.5 * rho * CD * AREA / MASS * v * v]


def check_ussa1976():
    import ussa1976

    z = np.linspace(0.0, H0, 25)
    rho = ussa1976.compute(z=z, variables=["rho"]).rho.values
    return max(abs(r / rho_closed_form(h) - 1.0) for h, r in zip(z, rho))


def ground(_t, y):
    return y[0]


ground.terminal = True
ground.direction = -1


def run(rtol):
    atol = 1e-3 * rtol
    y = np.array([H0, 0.0])
    t = 0.0
    rows = [(t, y[0], abs(y[1]), rhs(t, y)[1])]
    while True:
        sol = solve_ivp(rhs, (t, t + DT_OUT), y, method="DOP853", rtol=rtol, atol=atol, events=ground)
        assert sol.status >= 0, sol.message
        if sol.status == 1:  # impact inside this segment
            t_hit = float(sol.t_events[0][0])
            fin = solve_ivp(rhs, (t, t_hit), y, method="DOP853", rtol=rtol, atol=atol)
            yh = fin.y[:, -1]
            if abs(yh[0]) > 1e-7:
                sys.exit(f"impact not confirmed: h = {yh[0]} m at t = {t_hit} s")
            rows.append((t_hit, yh[0], abs(yh[1]), rhs(t_hit, yh)[1]))
            return rows
        t, y = t + DT_OUT, sol.y[:, -1]
        rows.append((t, y[0], abs(y[1]), rhs(t, y)[1]))


def main():
    ref = run(1e-13)
    chk = run(1e-11)
    DENSITY[0] = rho_ambiance
    amb = run(1e-13)
    d_ussa = check_ussa1976()

    def compare(a, b):
        assert len(a) == len(b)
        dh = max(abs(p[1] - q[1]) for p, q in zip(a[:-1], b[:-1]))
        dv = max(abs(p[2] - q[2]) for p, q in zip(a, b))
        return dh, dv, abs(a[-1][0] - b[-1][0])

    notes = [
        "rtol 1e-13 vs 1e-11: max |d alt| = %.2e m, max |d speed| = %.2e m/s, |d t_impact| = %.2e s" % compare(ref, chk),
        f"density: ambiance vs closed form max rel diff {DENSITY_CHECK[0]:.2e}, ussa1976 vs closed form {d_ussa:.2e}",
        "flown with ambiance density instead: max |d alt| = %.2e m, max |d speed| = %.2e m/s, |d t_impact| = %.2e s"
        % compare(ref, amb),
    ]
    if DENSITY_CHECK[0] > 1e-6 or d_ussa > 1e-6:
        sys.exit("density sources disagree: " + notes[1])
    for n in notes:
        print(n)
    print(f"impact at t = {ref[-1][0]:.9f} s, speed {ref[-1][2]:.9f} m/s")
    with OUT.open("w") as f:
        f.write("# ballistic_sphere reference: 14.5939 kg sphere, A = 0.01824 m^2, Cd = 0.1, released at rest at 9144 m\n")
        f.write("# over a non-rotating sphere R = 6378137 m, mu = 3.986004418e14, USSA-1976 density (closed form).\n")
        f.write("# Generated by tests/reference/gen_ballistic_sphere.py (numpy 2.4.6, scipy 1.17.1 DOP853 rtol 1e-13).\n")
        for n in notes:
            f.write(f"# {n}\n")
        f.write("# speed_m_s is the downward speed |v|; accel_m_s2 is h'' (up positive); last row: impact (alt 0).\n")
        f.write("t_s\talt_m\tspeed_m_s\taccel_m_s2\n")
        for t, h, v, a in ref:
            f.write(f"{t:.12f}\t{h:.12e}\t{v:.15e}\t{a:.15e}\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
