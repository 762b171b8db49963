#!/usr/bin/env python3
"""Reference values for mats' gravity models (src/env/gravity), computed independently.

Method (independent of the Rust recursion): the potential
    U = GM/r * sum_n (R/r)^n sum_m Nbar_nm * d^m P_n/du^m (u) * (C_nm Re(zeta^m) + S_nm Im(zeta^m)),
with u = z/r, zeta = (x + i y)/r (so that (1-u^2)^(m/2) e^(i m lambda) = zeta^m), Nbar_nm the 4-pi
normalisation sqrt((2-delta_m0)(2n+1)(n-m)!/(n+m)!), and d^m P_n/du^m taken from the explicit
Legendre sum P_n(u) = 2^-n sum_k (-1)^k C(n,k) C(2n-2k,n) u^(n-2k) with exact rational
coefficients, is evaluated in mpmath at 60-130 significant digits. The acceleration is its
gradient by a 4th-order central difference in x, y, z with step h = 1e-15 r (truncation ~1e-60,
round-off ~1e-45 relative), checked against a second step h = 1e-13 r. No Legendre recursion is
used, so the Rust recursion (normalised Cunningham, Cartesian) is not being compared with itself.
Coefficients, GM, R and the points are the IEEE doubles the Rust code uses (each text value is
parsed to a double first), so the reference is the exact field of the same inputs.

Third-body references use the plain formula mu[(rb-rs)/|rb-rs|^3 - rb/|rb|^3] at 60 digits.

Optional cross-check: pyshtools (MakeGravGridPoint, double precision), printed if importable.

Packages: mpmath==1.4.1 (required), pyshtools==4.14.1 (optional cross-check only).
Run:      python3 tests/reference/gen_gravity.py      (from /work/main; takes ~2 min)
Writes:   tests/reference/data/gravity_sh.tsv, tests/reference/data/gravity_third_body.tsv
"""
import math
import random
import sys
from fractions import Fraction
from pathlib import Path

import mpmath as mp

ROOT = Path(__file__).resolve().parents[2]
MODEL_DIR = ROOT / "src" / "env" / "gravity"
OUT_DIR = ROOT / "tests" / "reference" / "data"


def read_table(name):
    """GM, R and {(n, m): (C, S)} (doubles) from an embedded coefficient table."""
    gm = r = None
    coef = {}
    for line in (MODEL_DIR / name).read_text().splitlines():
        if line.lstrip().startswith("#"):
            tok = [t for t in line.lstrip()[1:].split() if t != "="]
            if len(tok) >= 2 and tok[0] in ("earth_gravity_constant", "GM"):
                gm = float(tok[1])
            if len(tok) >= 2 and tok[0] in ("radius", "R"):
                r = float(tok[1])
            continue
        f = line.split()
        if f:
            coef[(int(f[0]), int(f[1]))] = (float(f[2]), float(f[3]))
    return gm, r, coef


def synthetic(degree):
    """The synthetic field of the Rust test `synthetic_coefficients` (bit-identical doubles)."""
    coef = {(0, 0): (1.0, 0.0)}
    for n in range(2, degree + 1):
        for m in range(n + 1):
            c = (((7 * n + 13 * m) % 17) - 8) / 8.0 * 1e-6
            s = (((11 * n + 5 * m) % 19) - 9) / 9.0 * 1e-6 if m > 0 else 0.0
            coef[(n, m)] = (c, s)
    return coef


def legendre_derivative(n, m):
    """Exact rational coefficients [a_0..a_n] of d^m P_n/du^m."""
    p = [Fraction(0)] * (n + 1)
    for k in range(n // 2 + 1):
        p[n - 2 * k] = Fraction((-1) ** k * math.comb(n, k) * math.comb(2 * n - 2 * k, n), 2**n)
    for _ in range(m):
        p = [p[i + 1] * (i + 1) for i in range(len(p) - 1)] or [Fraction(0)]
    return p


class Field:
    """Truncated SH field in mpmath; `normalised=False` takes unnormalised C, S."""

    def __init__(self, gm, r_ref, coef, degree, order, normalised=True):
        self.gm = mp.mpf(gm)
        self.r_ref = mp.mpf(r_ref)
        self.degree = degree
        self.terms = []  # (n, m, poly coefficients, Nbar*C, Nbar*S)
        for (n, m), (c, s) in sorted(coef.items()):
            if n > degree or m > order or (c == 0.0 and s == 0.0):
                continue
            norm = mp.mpf(1)
            if normalised:
                k = 1 if m == 0 else 2
                norm = mp.sqrt(mp.mpf(k * (2 * n + 1)) * mp.factorial(n - m) / mp.factorial(n + m))
            poly = [mp.mpf(a.numerator) / a.denominator for a in legendre_derivative(n, m)]
            self.terms.append((n, m, poly, norm * mp.mpf(c), norm * mp.mpf(s)))

    def potential(self, x, y, z):
        r = mp.sqrt(x * x + y * y + z * z)
        u = z / r
        zeta = mp.mpc(x, y) / r
        upow = [mp.mpf(1)]
        zpow = [mp.mpc(1)]
        qpow = [mp.mpf(1)]
        for _ in range(self.degree + 1):
            upow.append(upow[-1] * u)
            zpow.append(zpow[-1] * zeta)
            qpow.append(qpow[-1] * self.r_ref / r)
        total = mp.mpf(0)
        for n, m, poly, c, s in self.terms:
            p = mp.fsum(a * upow[i] for i, a in enumerate(poly) if a != 0)
            total += qpow[n] * p * (c * zpow[m].real + s * zpow[m].imag)
        return self.gm / r * total

    def acceleration(self, x, y, z, rel_step):
        r = mp.sqrt(x * x + y * y + z * z)
        h = r * rel_step
        out = []
        for axis in range(3):
            def at(k):
                p = [x, y, z]
                p[axis] = p[axis] + k * h
                return self.potential(*p)
            out.append((-at(2) + 8 * at(1) - 8 * at(-1) + at(-2)) / (12 * h))
        return out


def points_leo_geo(rng, count):
    """Random directions, log-uniform radius 6578-42164 km, plus pole and axis points."""
    pts = []
    for _ in range(count):
        r = math.exp(rng.uniform(math.log(6578.0e3), math.log(42164.0e3)))
        z = rng.uniform(-1.0, 1.0)
        lon = rng.uniform(-math.pi, math.pi)
        rho = math.sqrt(1.0 - z * z)
        pts.append((r * rho * math.cos(lon), r * rho * math.sin(lon), r * z))
    # Near-pole and on-pole points (colatitude theta): the recursion must need no 1/cos(lat).
    for r, theta, lon in [(7000e3, 0.0, 0.0), (7000e3, math.pi, 0.0), (6678e3, 1e-9, 0.3),
                          (6678e3, 1e-6, -2.0), (8000e3, 1e-3, 1.0), (7500e3, math.pi - 1e-7, 2.5),
                          (26560e3, 0.0, 0.0), (42164e3, 1e-5, -1.2)]:
        pts.append((r * math.sin(theta) * math.cos(lon), r * math.sin(theta) * math.sin(lon),
                    r * math.cos(theta)))
    pts += [(6378.1363e3, 0.0, 0.0), (0.0, 7000e3, 0.0), (0.0, -42164e3, 0.0),
            (-6778e3, 0.0, 1.0e3), (4.0e6, -4.0e6, 3.0e6)]
    return pts


def points_near_surface(rng, r_ref, count):
    pts = []
    for _ in range(count):
        r = r_ref * rng.uniform(1.0, 1.3)
        z = rng.uniform(-1.0, 1.0)
        lon = rng.uniform(-math.pi, math.pi)
        rho = math.sqrt(1.0 - z * z)
        pts.append((r * rho * math.cos(lon), r * rho * math.sin(lon), r * z))
    for theta in (0.0, 1e-8, 2e-4, math.pi - 3e-6):
        r = 1.02 * r_ref
        pts.append((r * math.sin(theta) * 0.6, r * math.sin(theta) * 0.8, r * math.cos(theta)))
    return pts


def pyshtools_check(gm, r_ref, coef, degree, pts, refs):
    try:
        import numpy as np
        import pyshtools as pysh
    except ImportError:
        return
    cilm = np.zeros((2, degree + 1, degree + 1))
    for (n, m), (c, s) in coef.items():
        if n <= degree:
            cilm[0, n, m], cilm[1, n, m] = c, s
    worst = {True: 0.0, False: 0.0}  # keyed by "colatitude below 1e-3 rad"
    for (x, y, z), ref in zip(pts, refs):
        r = math.sqrt(x * x + y * y + z * z)
        colat = math.atan2(math.hypot(x, y), z)
        lat = 90.0 - math.degrees(colat)
        lon = math.degrees(math.atan2(y, x))
        if min(colat, math.pi - colat) < 1e-7:
            continue  # pyshtools stops with "derivative can not be calculated at Z = 1 or -1"
        gr, gt, gp = pysh.gravmag.MakeGravGridPoint(cilm, gm, r_ref, r, lat, lon)
        th, ph = colat, math.radians(lon)
        er = (math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph), math.cos(th))
        et = (math.cos(th) * math.cos(ph), math.cos(th) * math.sin(ph), -math.sin(th))
        ep = (-math.sin(ph), math.cos(ph), 0.0)
        a = [gr * er[i] + gt * et[i] + gp * ep[i] for i in range(3)]
        err = math.sqrt(sum((a[i] - float(ref[i])) ** 2 for i in range(3)))
        near_pole = min(colat, math.pi - colat) < 1e-3
        worst[near_pole] = max(worst[near_pole], err / math.sqrt(sum(float(v) ** 2 for v in ref)))
    print(f"    pyshtools {pysh.__version__} cross-check: max |da|/|a| = {worst[False]:.2e} "
          f"(colatitude > 1e-3 rad), {worst[True]:.2e} (1e-7 < colatitude < 1e-3 rad)")


def fmt(v):
    return repr(float(v))


def main():
    rng = random.Random(20240611)
    rows = []
    cases = []
    leo_geo = points_leo_geo(rng, 37)
    for name, file in [("egm96", "egm96_deg12_normalized.txt"), ("jgm3", "jgm3_deg12_normalized.txt"),
                       ("eigen6s", "eigen6s_static_t0_deg12.txt")]:
        gm, r_ref, coef = read_table(file)
        cases.append((name, gm, r_ref, coef, 12, 12, leo_geo, True, 60))
    gm, r_ref, coef = read_table("egm96_deg12_normalized.txt")
    cases.append(("egm96", gm, r_ref, coef, 8, 4, leo_geo[::4], True, 60))
    cases.append(("egm96", gm, r_ref, coef, 4, 0, leo_geo[1::4], True, 60))
    # DE421 Moon: GM = GMB/(1+EMRAT) AU^3/day^2, R = AM, C20 = -J2M, C22 = C22M (unnormalised).
    au_m = 149597870.6996262e3
    moon_gm = 8.997011408268049e-10 / (1.0 + 81.3005690699153) * au_m**3 / 86400.0**2
    moon_coef = {(0, 0): (1.0, 0.0), (2, 0): (-2.032732576370724e-4, 0.0), (2, 2): (2.238976709652413e-5, 0.0)}
    moon_pts = [(x / 3.0, y / 3.0, z / 3.0) for (x, y, z) in leo_geo[::3]]
    cases.append(("moon_de421", moon_gm, 1738.0e3, moon_coef, 2, 2, moon_pts, False, 60))
    synth_pts = points_near_surface(rng, 6378136.3, 8)
    cases.append(("synthetic", 3.986004415e14, 6378136.3, synthetic(80), 80, 80, synth_pts, True, 130))

    for name, gm, r_ref, coef, degree, order, pts, normalised, dps in cases:
        mp.mp.dps = dps
        print(f"{name} {degree}x{order}: {len(pts)} points at {dps} digits", flush=True)
        field = Field(gm, r_ref, coef, degree, order, normalised)
        refs = []
        worst_step = 0.0
        for x, y, z in pts:
            X, Y, Z = mp.mpf(x), mp.mpf(y), mp.mpf(z)
            a = field.acceleration(X, Y, Z, mp.mpf("1e-15"))
            a2 = field.acceleration(X, Y, Z, mp.mpf("1e-13"))
            size = mp.sqrt(sum(v * v for v in a))
            worst_step = max(worst_step, float(mp.sqrt(sum((a[i] - a2[i]) ** 2 for i in range(3))) / size))
            u = field.potential(X, Y, Z)
            refs.append(a)
            rows.append([name, str(degree), str(order), fmt(x), fmt(y), fmt(z)] + [fmt(v) for v in a] + [fmt(u)])
        print(f"    finite-difference step check (h=1e-15 r vs 1e-13 r): max rel diff {worst_step:.1e}")
        if normalised and order == degree:
            pyshtools_check(gm, r_ref, coef, degree, pts, refs)

    with open(OUT_DIR / "gravity_sh.tsv", "w") as f:
        f.write("# Spherical-harmonic gravity reference: mpmath finite-difference gradient of the exact-polynomial\n")
        f.write("# potential; generated by tests/reference/gen_gravity.py (mpmath 1.4.1). Units m, m/s^2, m^2/s^2.\n")
        f.write("# model: egm96|jgm3|eigen6s (embedded tables), moon_de421 (DE421 C20, C22), synthetic (see script)\n")
        f.write("model\tdegree\torder\tx_m\ty_m\tz_m\tax_m_s2\tay_m_s2\taz_m_s2\tu_m2_s2\n")
        for row in rows:
            f.write("\t".join(row) + "\n")

    mp.mp.dps = 60
    mu_moon = 4.902800066e12
    mu_sun = 1.32712440041e20
    tb = []
    moon = (-2.5e8, 2.9e8, 1.1e8)
    sun = (-2.6e10, 1.33e11, 5.8e10)
    sats = [(7.0e6, 0.0, 0.0), (0.0, -6.9e6, 1.2e6), (-3.0e7, 2.8e7, 1.0e6), (4.2164e7, 0.0, 0.0),
            (1.0e5, 2.0e5, -3.0e5), (-2.4e8, 2.85e8, 1.08e8), (3.8e8, 0.0, 0.0)]
    for mu, body in [(mu_moon, moon), (mu_sun, sun)]:
        for s in sats:
            S = [mp.mpf(v) for v in s]
            B = [mp.mpf(v) for v in body]
            d = [B[i] - S[i] for i in range(3)]
            dn = mp.sqrt(sum(v * v for v in d))
            bn = mp.sqrt(sum(v * v for v in B))
            a = [mp.mpf(mu) * (d[i] / dn**3 - B[i] / bn**3) for i in range(3)]
            tb.append([fmt(mu)] + [fmt(v) for v in s] + [fmt(v) for v in body] + [fmt(v) for v in a])
    with open(OUT_DIR / "gravity_third_body.tsv", "w") as f:
        f.write("# Third-body acceleration reference mu[(rb-rs)/|rb-rs|^3 - rb/|rb|^3] at 60 digits (mpmath 1.4.1);\n")
        f.write("# generated by tests/reference/gen_gravity.py. Units m^3/s^2, m, m/s^2.\n")
        f.write("mu_m3_s2\tsx_m\tsy_m\tsz_m\tbx_m\tby_m\tbz_m\tax_m_s2\tay_m_s2\taz_m_s2\n")
        for row in tb:
            f.write("\t".join(row) + "\n")
    print(f"wrote {len(rows)} SH rows and {len(tb)} third-body rows", file=sys.stderr)


if __name__ == "__main__":
    main()
