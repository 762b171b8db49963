#!/usr/bin/env python3
"""Reference values of the U.S. Standard Atmosphere 1976 from two independent PyPI packages.

Writes tests/reference/data/atmosphere_us1976.tsv, read by the Rust tests in
src/env/atmosphere/ (no Python needed at `cargo test` time).

Packages (pin these): ussa1976==0.3.4, ambiance==1.3.1 (run here with numpy 2.4.6, scipy 1.17.1,
xarray 2026.9.0, Python 3.11; the output is reproducible byte for byte).
Run from the repository root:
    pip install ussa1976==0.3.4 ambiance==1.3.1
    python tests/reference/gen_atmosphere_us1976.py

Columns (SI; "nan" where a package does not cover the altitude):
  z_m                    geometric altitude
  t_k_ussa1976 ... a_m_s_ussa1976
                         ussa1976 0.3.4 as released (0 to 1000 km; speed of sound to 86 km)
  p_pa_ussa1976_fixed, rho_kg_m3_ussa1976_fixed
                         ussa1976 0.3.4 with two corrections applied by monkeypatching, so that
                         it follows NASA-TM-X-74335 where the released code does not:
                         (1) M0 = 28.9644 kg/kmol, the Standard's adopted value (Table 2);
                             the package computes 28.964425 from the Table 3 composition,
                             which lowers p(86 km) by 1.1e-5;
                         (2) in the eddy-diffusion term of atomic oxygen below 100 km the
                             mean molecular weight is M0, as for the other species (p. 14);
                             the package uses M(N2) there, which makes n(O) 7 % high from
                             ~100 km up (checked against the Standard's Table VIII).
  t_k_ambiance ... a_m_s_ambiance
                         ambiance 1.3.1 (ICAO 1993 = USSA-1976 below 80 km'), -5 km to 81.02 km

Altitude grid: -5..0 km every 0.5 km (ambiance only), 0..86 km every 0.5 km plus the
geometric altitudes of the 1976 layer bases (11, 20, 32, 47, 51, 71 km') and 1 m either side,
then above 86 km nodes of ussa1976's own integration grid (86 + 0.1 k km up to 150 km and its
geometric grid 150..1000 km), so that its log-linear interpolation between grid nodes adds
no error (the remaining ussa1976 error above 86 km is its trapezoid quadrature, ~5e-4).
"""

import math
import pathlib

import ambiance
import numpy as np
import ussa1976
import ussa1976.core as core

R0 = 6356766.0
OUT = pathlib.Path(__file__).resolve().parent / "data" / "atmosphere_us1976.tsv"


def grid():
    z = list(np.arange(-5000.0, 0.0, 500.0))
    z += list(np.arange(0.0, 86000.0 + 1.0, 500.0))
    for h in (11e3, 20e3, 32e3, 47e3, 51e3, 71e3):
        zb = R0 * h / (R0 - h)
        z += [zb - 1.0, zb, zb + 1.0]
    # ussa1976 high-altitude grid: linspace(86 km, 150 km, 640, endpoint=False) and
    # geomspace(150 km, 1000 km, 100); take every 10th node below 150 km, all above.
    low = np.linspace(86e3, 150e3, num=640, endpoint=False)
    high = np.geomspace(150e3, 1000e3, num=100, endpoint=True)
    z += [v for v in low[5::10]]
    z += list(high)
    z = sorted(set(float(v) for v in z))
    return np.array(z)


def ussa(z):
    ds = ussa1976.compute(z=z, variables=["t", "p", "rho", "cs"])
    return ds.t.values, ds.p.values, ds.rho.values, ds.cs.values


def ussa_fixed(z):
    saved_m0 = core.M0
    saved_o = core.thermal_diffusion_term_atomic_oxygen

    def oxygen_term(z_grid, g, t, dt_dz, d, k):
        # as the package's own function, but with M = M0 below 100 km (fix 2)
        m = np.where(z_grid <= 100e3, core.M0, core.M["N2"])
        below, above = z_grid < 115e3, z_grid >= 115e3
        x1 = core.f_below_115_km(g[below], t[below], dt_dz[below], m[below],
                                 core.M["O"], core.ALPHA["O"], d, k)
        x2 = core.f_above_115_km(g[above], t[above], dt_dz[above], core.M["O"], core.ALPHA["O"])
        return np.concatenate((x1, x2))

    core.M0 = 28.9644e-3  # fix 1
    core.thermal_diffusion_term_atomic_oxygen = oxygen_term
    try:
        ds = ussa1976.compute(z=z, variables=["p", "rho"])
        return ds.p.values, ds.rho.values
    finally:
        core.M0 = saved_m0
        core.thermal_diffusion_term_atomic_oxygen = saved_o


def amb(z):
    nan = np.full(z.shape, np.nan)
    t, p, rho, a = nan.copy(), nan.copy(), nan.copy(), nan.copy()
    ok = (z >= ambiance.CONST.h_min) & (z <= ambiance.CONST.h_max)
    atm = ambiance.Atmosphere(z[ok])
    t[ok], p[ok], rho[ok], a[ok] = atm.temperature, atm.pressure, atm.density, atm.speed_of_sound
    return t, p, rho, a


def main():
    z = grid()
    pos = z >= 0.0
    nan = np.full(z.shape, np.nan)
    cols_u = [nan.copy() for _ in range(4)]
    cols_f = [nan.copy() for _ in range(2)]
    for col, val in zip(cols_u, ussa(z[pos])):
        col[pos] = val
    for col, val in zip(cols_f, ussa_fixed(z[pos])):
        col[pos] = val
    cols_a = amb(z)
    header = ("z_m\tt_k_ussa1976\tp_pa_ussa1976\trho_kg_m3_ussa1976\ta_m_s_ussa1976\t"
              "p_pa_ussa1976_fixed\trho_kg_m3_ussa1976_fixed\t"
              "t_k_ambiance\tp_pa_ambiance\trho_kg_m3_ambiance\ta_m_s_ambiance")
    with OUT.open("w") as f:
        f.write("# U.S. Standard Atmosphere 1976 reference values; generated by "
                "tests/reference/gen_atmosphere_us1976.py\n")
        f.write("# ussa1976==0.3.4 (as released, and with the two documented fixes), "
                "ambiance==1.3.1; SI units; nan = not covered\n")
        f.write(header + "\n")
        for i, zi in enumerate(z):
            vals = [c[i] for c in cols_u + cols_f + list(cols_a)]
            f.write(repr(float(zi)) + "\t" + "\t".join(
                "nan" if not math.isfinite(v) else "%.10e" % v for v in vals) + "\n")
    print(f"wrote {len(z)} rows to {OUT}")


if __name__ == "__main__":
    main()
