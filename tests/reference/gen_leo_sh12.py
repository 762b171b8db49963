#!/usr/bin/env python3
"""Independent reference propagation for the "leo_sh12" case (launch_configs/leo_sh12.toml).

Problem: a point in Earth orbit under the EIGEN-6S static field to degree and order 12 (GM and R
from the field: GM = 3.986004415e14 m^3/s^2, R = 6378136.46 m), the Earth rotating uniformly about
the inertial Z axis at w = 7.292115e-5 rad/s with the Greenwich meridian on the inertial X axis at
t = 0 (r_ecef = R3(w t) r_inertial), no precession/nutation, no other force. Initial state: the
leo_j2 initial state (its elements a = 6778.137 km, e = 0.001, i = 51.6 deg, RAAN = 30 deg,
argp = 40 deg, nu = 0 about mu = 398600.4418 km^3/s^2, as the km values the leo_j2 reference gives).
One day, 86400 s. States are written every 3 h.

Nothing here calls mats. Coefficients are read from the same text table the engine embeds
(src/env/gravity/eigen6s_static_t0_deg12.txt; each value parsed to the same IEEE double).

Gravity (independent of the engine's normalised Cunningham recursion in Cartesian coordinates):
spherical coordinates. Fully normalised associated Legendre functions Pbar_nm(sin(phi)) by the
standard forward column recursion, their latitude derivatives from
dPbar_nm/dphi = k_nm Pbar_n,m+1 - m tan(phi) Pbar_nm, k_nm = sqrt((n-m)(n+m+1)) (m > 0) or
sqrt(n(n+1)/2) (m = 0), and the gradient (dU/dr, dU/dphi / r, dU/dlambda / (r cos phi)) turned into
Cartesian axes. The evaluation is checked when the script runs, and the script stops if a check
fails:
  * against pyshtools 4.14.1 `gravmag.MakeGravGridPoint` (its own Fortran PlmBar) at 40 random
    points of the orbit's shell: max relative difference printed, must be < 1e-12;
  * against a 4th-order central finite difference of our own potential: must be < 1e-8 relative.

Integration, two independent methods (both in IEEE double):
  A. scipy 1.17.1 `solve_ivp(method="DOP853")` (explicit Dormand-Prince 8(5,3)), run segment by
     segment between output times (each output is a step end, no dense-output interpolation), at
     rtol = 1e-12, 1e-13 and 3e-14 (scipy's floor is 2.2e-14) with atol = 1e-6 * rtol * |state
     scale| (m, m/s);
  B. our own fixed-step 6-stage Gauss-Legendre collocation (implicit, order 12, tableau computed
     in mpmath at 40 digits), stages solved by fixed-point iteration to the last bit, Kahan-
     compensated state update, at h = 30 s and h = 20 s.
The committed reference is method B at h = 20 s. Accuracy is established by agreement: the
script prints the position/velocity differences at every output time between B(20 s) and
B(30 s) (truncation of B, order 12: B(20) is then ~ (2/3)^12 = 0.8 % of that), and between B(20)
and A at each tolerance (A's error shrinks with its tolerance until round-off). The numbers it
printed when the committed file was made are in the TSV header. Result: B(20) vs B(30) within
1e-7 m over the day; A converges on B as its tolerance falls (7e-5 m at 1e-12, 5e-6 m at
1e-13 and 3e-14, where DOP853 stops improving). The reference is therefore good to ~1e-5 m in
position (bounded by the explicit method's own floor; B's self-consistency is 100x better)
and ~1e-8 m/s in velocity: it supports the 1 mm test by two orders of magnitude.

Packages: numpy==2.4.6, scipy==1.17.1, mpmath==1.4.1, pyshtools==4.14.1 (check only; skipped
with a warning if not importable). Python 3.11.
Run (from the repository root, ~5 min on one core):
    python3 tests/reference/gen_leo_sh12.py
Writes tests/reference/data/leo_sh12_reference.tsv.
"""
import math
import sys
import time
from pathlib import Path

import mpmath as mp
import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[2]
TABLE = ROOT / "src" / "env" / "gravity" / "eigen6s_static_t0_deg12.txt"
OUT = ROOT / "tests" / "reference" / "data" / "leo_sh12_reference.tsv"

DEG = 12
OMEGA = 7.292115e-5  # rad/s, WGS-84 nominal Earth rate (the deck's rotation_rate_rad_s)
T_END = 86400.0
T_OUT = [3 * 3600.0 * k for k in range(9)]  # 0, 3 h, ..., 24 h
# leo_j2 initial state, km and km/s (the leo_j2 reference's values; x1e3 as the deck loader does)
R0_KM = [3140.426905642162, 4934.944700702647, 3411.061492095139]
V0_KM_S = [-6.099408472269586, 0.6961135689170928, 4.608379105223152]


def read_table():
    gm = rr = None
    c = np.zeros((DEG + 1, DEG + 1))
    s = np.zeros((DEG + 1, DEG + 1))
    for line in TABLE.read_text().splitlines():
        if line.startswith("#"):
            if line.startswith("# GM ="):
                gm = float(line.split("=")[1].split()[0])
            elif line.startswith("# R ="):
                rr = float(line.split("=")[1].split()[0])
            continue
        f = line.split()
        if not f:
            continue
        n, m = int(f[0]), int(f[1])
        if n <= DEG:
            c[n, m], s[n, m] = float(f[2]), float(f[3])
    assert gm is not None and rr is not None
    return gm, rr, c, s


GM, RREF, CBAR, SBAR = read_table()

# Recursion factors (n, m), fully normalised (4 pi), no Condon-Shortley phase.
A_NM = np.zeros((DEG + 2, DEG + 2))
B_NM = np.zeros((DEG + 2, DEG + 2))
K_NM = np.zeros((DEG + 2, DEG + 2))
for n in range(DEG + 2):
    for m in range(n):
        A_NM[n, m] = math.sqrt((2 * n + 1) * (2 * n - 1) / ((n - m) * (n + m)))
        if n >= m + 2:
            B_NM[n, m] = math.sqrt((2 * n + 1) * (n + m - 1) * (n - m - 1) / ((2 * n - 3) * (n + m) * (n - m)))
    for m in range(n + 1):
        K_NM[n, m] = math.sqrt(n * (n + 1) / 2.0) if m == 0 else math.sqrt((n - m) * (n + m + 1))


def legendre(sphi, cphi):
    """Pbar[n, m] for n, m <= DEG+1; arrays over points along the last axis."""
    k = sphi.shape[0]
    p = np.zeros((DEG + 2, DEG + 2, k))
    p[0, 0] = 1.0
    for m in range(DEG + 2):
        if m >= 1:
            f = math.sqrt(3.0) if m == 1 else math.sqrt((2 * m + 1) / (2.0 * m))
            p[m, m] = f * cphi * p[m - 1, m - 1]
        if m + 1 <= DEG + 1:
            p[m + 1, m] = A_NM[m + 1, m] * sphi * p[m, m]
        for n in range(m + 2, DEG + 2):
            p[n, m] = A_NM[n, m] * sphi * p[n - 1, m] - B_NM[n, m] * p[n - 2, m]
    return p


def field(r_bf):
    """Acceleration (3, k) and potential (k,) in body-fixed axes; r_bf shape (3, k)."""
    x, y, z = r_bf
    rho2 = x * x + y * y
    r = np.sqrt(rho2 + z * z)
    rho = np.sqrt(rho2)
    sphi, cphi = z / r, rho / r
    lam = np.arctan2(y, x)
    p = legendre(sphi, cphi)
    tphi = sphi / cphi
    q = RREF / r
    du_dr = np.zeros_like(r)
    du_dphi = np.zeros_like(r)
    du_dlam = np.zeros_like(r)
    u = np.zeros_like(r)
    cos_m = [np.cos(m * lam) for m in range(DEG + 1)]
    sin_m = [np.sin(m * lam) for m in range(DEG + 1)]
    qn = np.ones_like(r)
    # Sum degree by degree, highest first within each degree's orders; degree 0 added last.
    terms = []
    for n in range(1, DEG + 1):
        qn = qn * q
        su = np.zeros_like(r)
        sphi_d = np.zeros_like(r)
        slam = np.zeros_like(r)
        for m in range(n, -1, -1):
            cs = CBAR[n, m] * cos_m[m] + SBAR[n, m] * sin_m[m]
            sc = SBAR[n, m] * cos_m[m] - CBAR[n, m] * sin_m[m]
            dp = K_NM[n, m] * p[n, m + 1] - m * tphi * p[n, m]
            su = su + p[n, m] * cs
            sphi_d = sphi_d + dp * cs
            slam = slam + m * p[n, m] * sc
        terms.append((n, qn * su, qn * sphi_d, qn * slam))
    for n, su, sp, sl in reversed(terms):
        u = u + su
        du_dr = du_dr - (n + 1) * su
        du_dphi = du_dphi + sp
        du_dlam = du_dlam + sl
    g = GM / r
    u_tot = g * (CBAR[0, 0] + u)
    ar = g / r * (-CBAR[0, 0] + du_dr)  # dU/dr
    ap = g / r * du_dphi  # (1/r) dU/dphi
    al = g / r * du_dlam / cphi  # (1/(r cos phi)) dU/dlambda
    cl, sl = np.cos(lam), np.sin(lam)
    ax = ar * cphi * cl - ap * sphi * cl - al * sl
    ay = ar * cphi * sl - ap * sphi * sl + al * cl
    az = ar * sphi + ap * cphi
    return np.array([ax, ay, az]), u_tot


def rhs_many(t, y):
    """State derivative; y shape (6, k), t shape (k,) or scalar."""
    th = OMEGA * np.asarray(t, dtype=float)
    c, s = np.cos(th), np.sin(th)
    x, yy, z = y[0], y[1], y[2]
    r_bf = np.array([c * x + s * yy, -s * x + c * yy, z])
    a_bf, _ = field(r_bf)
    ax = c * a_bf[0] - s * a_bf[1]
    ay = s * a_bf[0] + c * a_bf[1]
    return np.array([y[3], y[4], y[5], ax, ay, a_bf[2]])


def rhs(t, y):
    return rhs_many(t, y.reshape(6, 1)).ravel()


def check_field():
    rng = np.random.default_rng(12)
    pts = []
    for _ in range(40):
        r = 6.7e6 + 2e5 * rng.random()
        lat = math.asin(2 * rng.random() - 1) * 0.98
        lon = 2 * math.pi * rng.random() - math.pi
        pts.append([r * math.cos(lat) * math.cos(lon), r * math.cos(lat) * math.sin(lon), r * math.sin(lat)])
    pts = np.array(pts).T
    a, u = field(pts)
    # finite-difference check of our own gradient
    worst_fd = 0.0
    for i in range(pts.shape[1]):
        rr = np.linalg.norm(pts[:, i])
        h = 20.0
        for ax in range(3):
            def pot(dx):
                q = pts[:, i:i + 1].copy()
                q[ax, 0] += dx
                return field(q)[1][0] - GM / np.linalg.norm(q)

            g = (-pot(2 * h) + 8 * pot(h) - 8 * pot(-h) + pot(-2 * h)) / (12 * h)
            g += -GM * pts[ax, i] / rr**3
            worst_fd = max(worst_fd, abs(g - a[ax, i]) / np.linalg.norm(a[:, i]))
    print(f"field check: finite difference max rel diff {worst_fd:.2e}")
    if worst_fd > 1e-8:
        sys.exit("finite-difference check failed")
    try:
        import pyshtools as pysh
    except ImportError:
        print("warning: pyshtools not importable; skipping the pyshtools cross-check")
        return
    cilm = np.zeros((2, DEG + 1, DEG + 1))
    cilm[0], cilm[1] = CBAR, SBAR
    worst = 0.0
    for i in range(pts.shape[1]):
        x, y, z = pts[:, i]
        r = math.sqrt(x * x + y * y + z * z)
        lat, lon = math.degrees(math.asin(z / r)), math.degrees(math.atan2(y, x))
        g = pysh.gravmag.MakeGravGridPoint(cilm, GM, RREF, r, lat, lon, lmax=DEG)
        gr, gth, gph = g  # radial, colatitude (theta), longitude components
        th, ph = math.radians(90.0 - lat), math.radians(lon)
        e_r = np.array([math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th)])
        e_t = np.array([math.cos(th) * math.cos(ph), math.cos(th) * math.sin(ph), -math.sin(th)])
        e_p = np.array([-math.sin(ph), math.cos(ph), 0.0])
        gv = gr * e_r + gth * e_t + gph * e_p
        worst = max(worst, np.linalg.norm(gv - a[:, i]) / np.linalg.norm(a[:, i]))
    print(f"field check: pyshtools {pysh.__version__} MakeGravGridPoint max rel diff {worst:.2e}")
    if worst > 1e-12:
        sys.exit("pyshtools cross-check failed")


def run_dop853(rtol):
    y = np.array(R0_KM + V0_KM_S) * 1e3
    scale = np.array([7e6] * 3 + [7.5e3] * 3)
    out = [y.copy()]
    nfev = 0
    for t0, t1 in zip(T_OUT[:-1], T_OUT[1:]):
        sol = solve_ivp(rhs, (t0, t1), y, method="DOP853", rtol=rtol, atol=1e-6 * rtol * scale)
        assert sol.success, sol.message
        y = sol.y[:, -1]
        nfev += sol.nfev
        out.append(y.copy())
    return np.array(out), nfev


def gl_tableau(s):
    mp.mp.dps = 40
    # nodes: roots of the shifted Legendre polynomial P_s(2c - 1), numpy's estimates polished
    est = (1 + np.polynomial.legendre.leggauss(s)[0]) / 2
    nodes = [mp.findroot(lambda c: mp.legendre(s, 2 * c - 1), mp.mpf(float(c0))) for c0 in est]
    # a_ij = integral_0^c_i l_j, b_j = integral_0^1 l_j (Lagrange basis on the nodes)
    a = [[mp.mpf(0)] * s for _ in range(s)]
    b = [mp.mpf(0)] * s
    for j in range(s):
        # polynomial coefficients of l_j
        coeffs = [mp.mpf(1)]
        denom = mp.mpf(1)
        for k in range(s):
            if k == j:
                continue
            coeffs = [mp.mpf(0)] + coeffs  # multiply by c
            for q in range(len(coeffs) - 1):
                coeffs[q] -= nodes[k] * coeffs[q + 1]
            denom *= nodes[j] - nodes[k]
        coeffs = [cq / denom for cq in coeffs]

        def integ(x):
            return sum(cq * x ** (q + 1) / (q + 1) for q, cq in enumerate(coeffs))

        b[j] = integ(mp.mpf(1))
        for i in range(s):
            a[i][j] = integ(nodes[i])
    return (np.array([float(v) for v in nodes]), np.array([[float(v) for v in row] for row in a]),
            np.array([float(v) for v in b]))


def run_gauss_legendre(h, s=6):
    c, a, b = gl_tableau(s)
    y = np.array(R0_KM + V0_KM_S) * 1e3
    comp = np.zeros(6)  # Kahan compensation of y
    out = [y.copy()]
    nfev = 0
    t = 0.0
    n_steps = int(round(T_END / h))
    k = np.tile(rhs(0.0, y).reshape(6, 1), (1, s))
    per_out = int(round(T_OUT[1] / h))
    max_iter = 0
    for i in range(n_steps):
        t = i * h
        ts = t + c * h
        for it in range(100):
            ystage = y.reshape(6, 1) + h * (k @ a.T)
            knew = rhs_many(ts, ystage)
            nfev += s
            dk = np.max(np.abs(knew - k) / (np.abs(k) + 1e-300))
            k = knew
            if dk < 4e-16:
                break
        else:
            sys.exit(f"gauss-legendre stage iteration did not converge at t = {t}")
        max_iter = max(max_iter, it + 1)
        incr = h * (k @ b) - comp
        ynew = y + incr
        comp = (ynew - y) - incr
        y = ynew
        if (i + 1) % per_out == 0:
            out.append(y.copy())
    print(f"  gauss-legendre h = {h} s: {n_steps} steps, {nfev} rhs evaluations, max {max_iter} iterations")
    return np.array(out), nfev


def diff(a, b):
    dr = np.linalg.norm(a[:, :3] - b[:, :3], axis=1)
    dv = np.linalg.norm(a[:, 3:] - b[:, 3:], axis=1)
    return dr, dv


def main():
    t_start = time.time()
    check_field()
    print("method B: 6-stage gauss-legendre (order 12)")
    b30, _ = run_gauss_legendre(30.0)
    b20, _ = run_gauss_legendre(20.0)
    notes = []
    dr, dv = diff(b20, b30)
    line = f"B(h=20 s) vs B(h=30 s): max |dr| = {dr.max():.3e} m, final |dr| = {dr[-1]:.3e} m, |dv| = {dv[-1]:.3e} m/s"
    print(line)
    notes.append(line)
    for rtol in (1e-12, 1e-13, 3e-14):  # scipy refuses rtol below 100 eps = 2.2e-14
        a_res, nfev = run_dop853(rtol)
        dr, dv = diff(b20, a_res)
        line = (f"B(h=20 s) vs A(DOP853 rtol={rtol:.0e}, {nfev} rhs): max |dr| = {dr.max():.3e} m, "
                f"final |dr| = {dr[-1]:.3e} m, |dv| = {dv[-1]:.3e} m/s")
        print(line)
        notes.append(line)
    with OUT.open("w") as f:
        f.write("# leo_sh12 reference: EIGEN-6S 12x12 (GM 3.986004415e14, R 6378136.46), uniform Earth rotation\n")
        f.write("# w = 7.292115e-5 rad/s about inertial Z, Greenwich angle 0 at t = 0; inertial (j2000) axes; m, m/s.\n")
        f.write("# Generated by tests/reference/gen_leo_sh12.py (numpy 2.4.6, scipy 1.17.1, mpmath 1.4.1,\n")
        f.write("# pyshtools 4.14.1 check); states of method B (6-stage Gauss-Legendre, h = 20 s). Agreement:\n")
        for line in notes:
            f.write(f"#   {line}\n")
        f.write("t_s\tx_m\ty_m\tz_m\tvx_m_s\tvy_m_s\tvz_m_s\n")
        for t, row in zip(T_OUT, b20):
            f.write(f"{t:.1f}\t" + "\t".join(f"{v:.17e}" for v in row) + "\n")
    print(f"wrote {OUT} in {time.time() - t_start:.0f} s")


if __name__ == "__main__":
    main()
