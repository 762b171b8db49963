//! USSA-1976 upper atmosphere, 86 to 1000 km (NASA-TM-X-74335 / NOAA-S/T 76-1562, §1.2.5–1.2.6):
//! kinetic-temperature segments, species number densities by molecular and eddy diffusion, the
//! atomic-hydrogen flux solution. The diffusion equations are integrated once at construction
//! (RK4 on a fixed grid that contains every breakpoint); evaluation is a cubic Hermite
//! interpolation of the logarithms with the exact derivatives at the nodes.
//!
//! Formulation (the Standard's p. 14 as read by halici21/rocketforge, confirmed here against
//! Table VIII): N2 follows the mixed-gas weight M0 to 100 km and its own weight above; O and O2
//! diffuse through N2, Ar and He through N2 + O + O2; in the eddy term the mean weight is M0
//! below 100 km and that of the background mixture above; the Table 7 transport terms apply at
//! all heights (they are below 1e-9 above 150 km); atomic hydrogen exists from 150 km,
//! referenced to 500 km, with its flux integral neglected above 500 km. With this reading every Table VIII number density is
//! reproduced to within one unit of its fourth figure (see the tests); PyPI `ussa1976` 0.3.4
//! differs in the O eddy weight below 100 km (n(O) 7 % high) and the Ar/He eddy weight above.
//!
//! Constants are the Standard's, as transcribed in poliastro's COESA76 constants module
//! (Category III constants, Tables 6, 7, 9) and PyPI `ussa1976` 0.3.4 `constants.py`; the two
//! transcriptions agree.

use super::{G0_M_S2, M0_KG_KMOL, R0_GEOPOTENTIAL_M, R_STAR_J_KMOL_K};

/// Boltzmann constant used by the Standard, J/K (Table 2).
pub(crate) const BOLTZMANN_J_K: f64 = 1.380622e-23;
/// Avogadro constant used by the Standard, 1/kmol (Table 2).
pub(crate) const AVOGADRO_KMOL: f64 = 6.022169e26;

/// Species order used throughout: N2, O, O2, Ar, He, H.
pub(crate) const N_SPECIES: usize = 6;
/// Molecular weights, kg/kmol (Table 3; O and H as half of O2 and H2).
pub(crate) const MOLAR_MASS: [f64; N_SPECIES] = [28.0134, 15.9994, 31.9988, 39.948, 4.0026, 1.00797];
/// Number densities at Z7 = 86 km, m⁻³ (Table 9), N2, O, O2, Ar, He.
const N7_M3: [f64; 5] = [1.129794e20, 8.6e16, 3.030898e19, 1.3514e18, 7.5817e14];
/// Thermal-diffusion factors α (Table 6), N2, O, O2, Ar, He, H.
const ALPHA: [f64; N_SPECIES] = [0.0, 0.0, 0.0, 0.0, -0.40, -0.25];
/// Molecular-diffusion coefficients a_i, m⁻¹·s⁻¹ (Table 6), N2 unused.
const A_DIFF: [f64; N_SPECIES] = [0.0, 6.986e20, 4.863e20, 4.487e20, 1.700e21, 3.305e21];
/// Molecular-diffusion exponents b_i (Table 6), N2 unused.
const B_DIFF: [f64; N_SPECIES] = [0.0, 0.750, 0.750, 0.870, 0.691, 0.500];
/// Vertical-transport terms (Table 7) in km units: Q (km⁻³), U (km), W (km⁻³) for O, O2, Ar, He.
const FLUX_QUW: [[f64; 3]; 4] = [
    [-5.809644e-4, 56.90311, 2.706240e-5],
    [1.366212e-4, 86.0, 8.333333e-5],
    [9.434079e-5, 86.0, 8.333333e-5],
    [-2.457369e-4, 86.0, 6.666667e-4],
];
/// Second transport term of atomic oxygen, applied from 86 to 97 km only (Table 7):
/// q (km⁻³), u (km), w (km⁻³).
const FLUX_O_QUW: [f64; 3] = [-3.416248e-3, 97.0, 5.008765e-4];

/// Temperature segment bases (Table 5), m: isothermal, elliptical, linear, exponential.
pub(crate) const Z7_M: f64 = 86.0e3;
const Z8_M: f64 = 91.0e3;
const Z9_M: f64 = 110.0e3;
const Z10_M: f64 = 120.0e3;
const Z11_M: f64 = 500.0e3;
pub(crate) const Z12_M: f64 = 1000.0e3;
/// Kinetic temperature at 86–91 km, K (Table 5).
pub(crate) const T7_K: f64 = 186.8673;
/// Kinetic temperature at 110 km, K, and gradient 110–120 km, K/m (Table 5).
const T9_K: f64 = 240.0;
const LK9_K_M: f64 = 12.0e-3;
/// Kinetic temperature at 120 km and exospheric temperature, K (Table 5).
const T10_K: f64 = 360.0;
const TINF_K: f64 = 1000.0;
/// λ = LK9/(T∞ − T10) = 0.01875 km⁻¹ (eq. 31), per m.
const LAMBDA_M: f64 = LK9_K_M / (TINF_K - T10_K);
/// Eddy-diffusion coefficient K7 below 95 km, m²/s (eq. 7a).
const K7_M2_S: f64 = 120.0;
/// Atomic-hydrogen number density at 500 km, m⁻³, and its escape flux, m⁻²·s⁻¹ (Table 2).
const N_H11_M3: f64 = 8.0e10;
const PHI_H_M2_S: f64 = 7.2e11;

/// Kinetic temperature 86–1000 km (eqs. 25–32).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Temperature {
    tc_k: f64,
    a_k: f64,
    a_m: f64,
}

impl Temperature {
    /// The ellipse of the 91–110 km segment (eq. 27) is derived from its defining conditions
    /// (Appendix B: T = T7 with zero slope at 91 km, T = T9 with slope LK9 at 110 km). The
    /// printed constants Tc = 263.1905 K, A = −76.3232 K, a = −19.9429 km are these rounded;
    /// rounded, the ellipse would miss T9 by 2.7e-4 K.
    pub(crate) fn new() -> Self {
        // With s = sqrt(1 − x²) at 110 km: T9 − T7 = A(s − 1) and −A·x²/(ΔZ·s) = LK9, so
        // s = (T9 − T7)/(LK9·ΔZ − (T9 − T7)), A = (T9 − T7)/(s − 1), a = ΔZ/x with x < 0.
        let dz = Z9_M - Z8_M;
        let dt = T9_K - T7_K;
        let s = dt / (LK9_K_M * dz - dt);
        let a_k = dt / (s - 1.0);
        let x = -(1.0 - s * s).sqrt();
        Self { tc_k: T7_K - a_k, a_k, a_m: dz / x }
    }

    /// Ellipse constants (Tc K, A K, a m).
    #[cfg(test)]
    pub(crate) fn ellipse_constants(&self) -> (f64, f64, f64) {
        (self.tc_k, self.a_k, self.a_m)
    }

    /// (T in K, dT/dZ in K/m) at geometric altitude `z` (m), 86 km ≤ z ≤ 1000 km.
    #[inline]
    pub(crate) fn eval(&self, z: f64) -> (f64, f64) {
        if z < Z8_M {
            (T7_K, 0.0)
        } else if z < Z9_M {
            let x = (z - Z8_M) / self.a_m;
            let root = (1.0 - x * x).sqrt();
            (self.tc_k + self.a_k * root, -self.a_k / self.a_m * x / root)
        } else if z < Z10_M {
            (T9_K + LK9_K_M * (z - Z9_M), LK9_K_M)
        } else {
            let r = (R0_GEOPOTENTIAL_M + Z10_M) / (R0_GEOPOTENTIAL_M + z);
            let xi = (z - Z10_M) * r;
            let e = (-LAMBDA_M * xi).exp();
            (TINF_K - (TINF_K - T10_K) * e, LAMBDA_M * (TINF_K - T10_K) * r * r * e)
        }
    }
}

/// Eddy-diffusion coefficient K(Z), m²/s (eq. 7): K7 below 95 km,
/// K7·exp(1 − 400/(400 − (Z − 95)²)) (Z in km) to 115 km, 0 above.
fn eddy_m2_s(z: f64) -> f64 {
    if z < 95.0e3 {
        K7_M2_S
    } else if z < 115.0e3 {
        let d = (z - 95.0e3) * 1e-3;
        K7_M2_S * (1.0 - 400.0 / (400.0 - d * d)).exp()
    } else {
        0.0
    }
}

/// Vertical-transport term v_i/(D_i + K), m⁻¹ (eq. 37, Table 7), for species 1..=4.
fn transport_per_m(species: usize, z: f64) -> f64 {
    let zk = z * 1e-3;
    let [q, u, w] = FLUX_QUW[species - 1];
    let d = zk - u;
    let mut v = q * d * d * (-w * d * d * d).exp();
    if species == 1 && zk <= FLUX_O_QUW[1] {
        let [q2, u2, w2] = FLUX_O_QUW;
        let d2 = u2 - zk;
        v += q2 * d2 * d2 * (-w2 * d2 * d2 * d2).exp();
    }
    v * 1e-3
}

/// Gravity g0·(r0/(r0 + Z))², m/s² (eq. 17).
#[inline]
fn gravity(z: f64) -> f64 {
    let r = R0_GEOPOTENTIAL_M / (R0_GEOPOTENTIAL_M + z);
    G0_M_S2 * r * r
}

/// Integration state: ln n for N2, O, O2, Ar, He; then, from 150 km, τ = ∫ M_H·g/(R*·T) dZ and
/// G = ∫ (φ/D_H)(T/T11)^(1+α_H)·e^τ dZ, both from 150 km.
type State = [f64; 7];

/// d/dZ of the integration state (eqs. 34–38, 40), per m. `above_100` selects the branch
/// at the 100 km switch of the mean molecular weight; `with_h` adds the hydrogen integrals.
fn rhs(temp: &Temperature, t11_k: f64, z: f64, y: &State, above_100: bool, with_h: bool) -> State {
    let (t, dt) = temp.eval(z);
    let dlnt = dt / t;
    let gr = gravity(z) / (R_STAR_J_KMOL_K * t);
    let n = [y[0].exp(), y[1].exp(), y[2].exp(), y[3].exp(), y[4].exp()];
    let mut out = [0.0; 7];
    // N2 (eq. 38): mixed below 100 km (M0), its own weight above.
    out[0] = -dlnt - gr * if above_100 { MOLAR_MASS[0] } else { M0_KG_KMOL };
    let k = eddy_m2_s(z);
    let heavy_bg = n[0] + n[1] + n[2];
    for i in 1..5 {
        // O and O2 diffuse through N2; Ar and He through N2 + O + O2 (p. 14).
        let (background, m_mix) = if i <= 2 {
            (n[0], MOLAR_MASS[0])
        } else {
            let m = (n[0] * MOLAR_MASS[0] + n[1] * MOLAR_MASS[1] + n[2] * MOLAR_MASS[2]) / heavy_bg;
            (heavy_bg, m)
        };
        // Below 100 km the mixture weight is M0, for consistency with N2 (p. 14).
        let m_mix = if above_100 { m_mix } else { M0_KG_KMOL };
        let d = A_DIFF[i] / background * (t / 273.15).powf(B_DIFF[i]);
        // eq. 36
        let f = gr * (d * MOLAR_MASS[i] + k * m_mix) / (d + k) + ALPHA[i] * dlnt * d / (d + k);
        out[i] = -dlnt - f - transport_per_m(i, z);
    }
    if with_h {
        let n5 = n.iter().sum::<f64>();
        let d_h = A_DIFF[5] / n5 * (t / 273.15).powf(B_DIFF[5]);
        out[5] = gr * MOLAR_MASS[5];
        out[6] = PHI_H_M2_S / d_h * (t / t11_k).powf(1.0 + ALPHA[5]) * y[5].exp();
    }
    out
}

/// Quantities interpolated: ln n_total, ln ρ, ln n_i for the six species.
const NQ: usize = 2 + N_SPECIES;

#[derive(Debug, Clone, Copy)]
struct Node {
    y: [f64; NQ],
    dy: [f64; NQ],
}

#[derive(Debug, Clone, Copy)]
struct Segment {
    z0_m: f64,
    step_m: f64,
    intervals: usize,
    first_node: usize,
    /// Atomic hydrogen is present (Z ≥ 150 km).
    with_h: bool,
}

/// Segment breakpoints (m) and node spacing (m). Every breakpoint of the formulation is a
/// segment boundary: 91 (ellipse), 95 (K), 97 (O second term), 100 (M switch), 110, 120 (T),
/// 115 (K = 0), 150 (H appears), 500 (H flux neglected above).
const SEGMENTS_KM: [(f64, f64); 10] = [
    (86.0, 0.25),
    (91.0, 0.25),
    (95.0, 0.25),
    (97.0, 0.25),
    (100.0, 0.25),
    (110.0, 0.25),
    (115.0, 0.25),
    (120.0, 0.25),
    (150.0, 1.0),
    (500.0, 1.0),
];

/// Thermodynamic state of the upper atmosphere at one altitude.
#[derive(Debug, Clone, Copy)]
pub(crate) struct UpperState {
    pub(crate) temperature_k: f64,
    pub(crate) number_density_m3: f64,
    pub(crate) density_kg_m3: f64,
}

/// Precomputed USSA-1976 upper atmosphere.
#[derive(Debug, Clone)]
pub(crate) struct Upper1976 {
    temp: Temperature,
    segments: [Segment; 10],
    nodes: Vec<Node>,
}

impl Upper1976 {
    /// Integrates the diffusion equations with the default grid (RK4, 4 substeps per node
    /// interval: 62.5 m below 150 km, 250 m above).
    pub(crate) fn new() -> Self {
        Self::with_substeps(4, 1)
    }

    /// As `new`, with `substeps` RK4 steps per node interval and node spacing divided by
    /// `refine` (convergence tests).
    pub(crate) fn with_substeps(substeps: usize, refine: usize) -> Self {
        let temp = Temperature::new();
        let t11 = temp.eval(Z11_M).0;
        let mut segments = [Segment { z0_m: 0.0, step_m: 0.0, intervals: 0, first_node: 0, with_h: false }; 10];
        let mut total_nodes = 0;
        for (i, (z0_km, step_km)) in SEGMENTS_KM.iter().enumerate() {
            let z1_km = SEGMENTS_KM.get(i + 1).map_or(Z12_M * 1e-3, |s| s.0);
            let step_m = step_km * 1e3 / refine as f64;
            let intervals = ((z1_km - z0_km) * 1e3 / step_m).round() as usize;
            segments[i] =
                Segment { z0_m: z0_km * 1e3, step_m, intervals, first_node: total_nodes, with_h: *z0_km >= 150.0 };
            total_nodes += intervals + 1;
        }

        // Integrate node by node; keep the raw state and its derivative per node.
        let mut raw: Vec<(f64, State, State, bool, bool)> = Vec::with_capacity(total_nodes);
        let mut y: State = [0.0; 7];
        for (i, n7) in N7_M3.iter().enumerate() {
            y[i] = n7.ln();
        }
        for seg in &segments {
            let above_100 = seg.z0_m >= 100.0e3;
            if seg.with_h && seg.z0_m == 150.0e3 {
                y[5] = 0.0;
                y[6] = 0.0;
            }
            let h = seg.step_m / substeps as f64;
            for k in 0..=seg.intervals {
                let z = seg.z0_m + k as f64 * seg.step_m;
                if k > 0 {
                    let z_prev = z - seg.step_m;
                    for j in 0..substeps {
                        let zs = z_prev + j as f64 * h;
                        y = rk4(&temp, t11, zs, &y, h, above_100, seg.with_h);
                    }
                }
                let dy = rhs(&temp, t11, z, &y, above_100, seg.with_h);
                raw.push((z, y, dy, seg.with_h, seg.z0_m >= Z11_M));
            }
        }

        // Hydrogen constants from the 500 km node (last node of the 150–500 km segment).
        let s500 = &segments[8];
        let i500 = s500.first_node + s500.intervals;
        let (tau500, g500) = (raw[i500].1[5], raw[i500].1[6]);

        let nodes = raw
            .iter()
            .map(|(z, y, dy, with_h, above_500)| node(&temp, t11, *z, y, dy, *with_h, *above_500, tau500, g500))
            .collect();
        Self { temp, segments, nodes }
    }

    /// Temperature model (for tests).
    #[cfg(test)]
    pub(crate) fn temperature_model(&self) -> &Temperature {
        &self.temp
    }

    /// Locates `z` (86 km < z ≤ 1000 km): (segment, interval index, fraction in [0, 1]).
    #[inline]
    fn locate(&self, z: f64) -> (&Segment, usize, f64) {
        let mut s = self.segments.len() - 1;
        while s > 0 && z < self.segments[s].z0_m {
            s -= 1;
        }
        let seg = &self.segments[s];
        let u = ((z - seg.z0_m) / seg.step_m).max(0.0);
        let k = (u as usize).min(seg.intervals - 1);
        (seg, k, u - k as f64)
    }

    #[inline]
    fn hermite(&self, seg: &Segment, k: usize, t: f64, q: usize) -> f64 {
        let a = &self.nodes[seg.first_node + k];
        let b = &self.nodes[seg.first_node + k + 1];
        let h = seg.step_m;
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        h00 * a.y[q] + h10 * h * a.dy[q] + h01 * b.y[q] + h11 * h * b.dy[q]
    }

    /// State at `z` (m), 86 km < z ≤ 1000 km (the caller checks the range).
    #[inline]
    pub(crate) fn eval(&self, z: f64) -> UpperState {
        let (seg, k, t) = self.locate(z);
        UpperState {
            temperature_k: self.temp.eval(z).0,
            number_density_m3: self.hermite(seg, k, t, 0).exp(),
            density_kg_m3: self.hermite(seg, k, t, 1).exp(),
        }
    }

    /// Number densities (m⁻³) of N2, O, O2, Ar, He, H at `z` (m), 86 km < z ≤ 1000 km;
    /// H is zero below 150 km, where the Standard neglects it.
    pub(crate) fn species(&self, z: f64) -> [f64; N_SPECIES] {
        let (seg, k, t) = self.locate(z);
        let mut n = [0.0; N_SPECIES];
        for (i, v) in n.iter_mut().enumerate() {
            if i < 5 || seg.with_h {
                *v = self.hermite(seg, k, t, 2 + i).exp();
            }
        }
        n
    }
}

/// One classical Runge–Kutta step of length `h` from `z`.
fn rk4(temp: &Temperature, t11: f64, z: f64, y: &State, h: f64, above_100: bool, with_h: bool) -> State {
    let add = |a: &State, b: &State, s: f64| -> State {
        let mut r = *a;
        for (ri, bi) in r.iter_mut().zip(b) {
            *ri += s * bi;
        }
        r
    };
    let k1 = rhs(temp, t11, z, y, above_100, with_h);
    let k2 = rhs(temp, t11, z + 0.5 * h, &add(y, &k1, 0.5 * h), above_100, with_h);
    let k3 = rhs(temp, t11, z + 0.5 * h, &add(y, &k2, 0.5 * h), above_100, with_h);
    let k4 = rhs(temp, t11, z + h, &add(y, &k3, h), above_100, with_h);
    let mut out = *y;
    for i in 0..7 {
        out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// Builds an interpolation node from the integration state: species logarithms and their
/// derivatives, hydrogen from eq. 39, totals ln N and ln ρ (eqs. 20, 42).
#[allow(clippy::too_many_arguments)]
fn node(
    temp: &Temperature,
    t11: f64,
    z: f64,
    y: &State,
    dy: &State,
    with_h: bool,
    above_500: bool,
    tau500: f64,
    g500: f64,
) -> Node {
    let mut ln_n = [0.0; N_SPECIES];
    let mut d_ln_n = [0.0; N_SPECIES];
    ln_n[..5].copy_from_slice(&y[..5]);
    d_ln_n[..5].copy_from_slice(&dy[..5]);
    if with_h {
        // eq. 39: n_H = [n_H11 + ∫_Z^500 (φ/D)(T/T11)^(1+α) e^τ dZ]·(T11/T)^(1+α)·e^(−τ),
        // τ measured from 500 km; above 500 km the flux integral is neglected (p. 14).
        let (t, dt) = temp.eval(z);
        let flux = if above_500 { 0.0 } else { (-tau500).exp() * (g500 - y[6]) };
        let b = N_H11_M3 + flux;
        let one_alpha = 1.0 + ALPHA[5];
        ln_n[5] = b.ln() + one_alpha * (t11 / t).ln() - (y[5] - tau500);
        let d_flux = if above_500 { 0.0 } else { -(-tau500).exp() * dy[6] / b };
        d_ln_n[5] = d_flux - one_alpha * dt / t - dy[5];
    }
    let count = if with_h { N_SPECIES } else { 5 };
    let (mut n_tot, mut dn_tot, mut mass, mut dmass) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..count {
        let n = ln_n[i].exp();
        n_tot += n;
        dn_tot += n * d_ln_n[i];
        mass += n * MOLAR_MASS[i];
        dmass += n * MOLAR_MASS[i] * d_ln_n[i];
    }
    let mut q = [0.0; NQ];
    let mut dq = [0.0; NQ];
    q[0] = n_tot.ln();
    dq[0] = dn_tot / n_tot;
    q[1] = (mass / AVOGADRO_KMOL).ln();
    dq[1] = dmass / mass;
    q[2..].copy_from_slice(&ln_n);
    dq[2..].copy_from_slice(&d_ln_n);
    Node { y: q, dy: dq }
}
