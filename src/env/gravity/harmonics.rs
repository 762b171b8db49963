//! Spherical-harmonic gravity to any degree and order, from fully normalised coefficients.
//!
//! Method: the normalised Cunningham recursion in Cartesian coordinates (Cunningham 1970,
//! Celestial Mechanics 2, 207; Montenbruck & Gill, *Satellite Orbits*, 2000, §3.2.4–3.2.5, eqs.
//! 3.29–3.33, here written for fully normalised V̄nm, W̄nm). With ρ = R/r²,
//!
//! * V̄00 = R/r, W̄00 = 0;
//! * sectorial: V̄mm = s_m (xρ V̄m−1,m−1 − yρ W̄m−1,m−1), W̄mm = s_m (xρ W̄m−1,m−1 + yρ V̄m−1,m−1),
//!   s_1 = √3, s_m = √((2m+1)/(2m)) for m ≥ 2;
//! * column recursion: V̄nm = ānm zρ V̄n−1,m − b̄nm (R/r)² V̄n−2,m, with
//!   ānm = √((2n+1)(2n−1)/((n−m)(n+m))), b̄nm = √((2n+1)(n+m−1)(n−m−1)/((2n−3)(n+m)(n−m))).
//!
//! These are regular everywhere except r = 0: there is no 1/cos φ, so points on or next to the
//! poles need no special handling. The acceleration of term (n, m) needs V̄, W̄ of degree n+1 and
//! orders m−1, m, m+1 (M&G eq. 3.33 with the normalisation ratios folded in). The sum is
//! regrouped by the V̄/W̄ element it multiplies, and each element's factors are precomputed at
//! construction, so one evaluation is a single pass over the (n+1, m) table with no storage but
//! the two previous elements of the current column: no allocation and no scratch, any degree.
//! The central term μC̄00/r is added last in closed form, so the round-off of the total stays
//! near one ulp however many terms are summed.
//!
//! Range: no extended-range arithmetic. The sectorial elements V̄mm ∝ (R/r)^(m+1) cos^m φ
//! underflow (below 1e-308) for large m close to the poles; that is harmless while the true
//! terms are that small, which holds at the degrees orbit work uses. Geodetic degrees (≳ 1000)
//! near the poles would need the scaling of Holmes & Featherstone (2002) and are not validated.
//! Validated to degree 12 (EGM96, JGM-3, EIGEN-6S) and with a synthetic field to degree 80
//! against an independent mpmath evaluation, and on the real EIGEN-6S file to degree 240
//! against pyshtools (opt-in test).

use nalgebra::Vector3;

use super::coefficients::{EmbeddedModel, GravityCoefficients};
use super::error::GravityError;
use super::GravityField;

/// Per-element factors of the regrouped sum (one per V̄kj, W̄kj element, k ≤ N+1, j ≤ M+1).
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    /// Recursion factor: s_j on the sectorial element (k = j), āk,j below it.
    a: f64,
    /// Recursion factor b̄k,j (0 for k < j+2).
    b: f64,
    /// Acceleration x = Σ xv·V̄ + xw·W̄ (μ/R² folded in), likewise y and z.
    xv: f64,
    xw: f64,
    yv: f64,
    yw: f64,
    zv: f64,
    zw: f64,
    /// Potential U = Σ uv·V̄ + uw·W̄ (μ/R folded in).
    uv: f64,
    uw: f64,
}

/// A truncated spherical-harmonic gravity field (degree N, order M ≤ N) in the central body's
/// body-fixed frame. Coefficients are fully normalised (4π, no Condon–Shortley phase).
///
/// Memory is about 80·(N+2)·(M+2) bytes of precomputed factors; one evaluation costs
/// O(N·M) and allocates nothing.
#[derive(Debug, Clone)]
pub struct SphericalHarmonics {
    coefficients: GravityCoefficients,
    degree: usize,
    order: usize,
    nodes: Vec<Node>,
    /// μ·C̄00 (m³/s²): the central term, summed last and in closed form for accuracy.
    mu_central: f64,
}

/// Sectorial recursion factor s_m (m ≥ 1).
fn sectorial_factor(m: usize) -> f64 {
    if m == 1 {
        3.0_f64.sqrt()
    } else {
        let m = m as f64;
        ((2.0 * m + 1.0) / (2.0 * m)).sqrt()
    }
}

/// ā, b̄ of the normalised column recursion for V̄nm, n > m.
fn column_factors(n: usize, m: usize) -> (f64, f64) {
    let (nf, mf) = (n as f64, m as f64);
    let a = ((2.0 * nf + 1.0) * (2.0 * nf - 1.0) / ((nf - mf) * (nf + mf))).sqrt();
    let b = if n >= m + 2 {
        ((2.0 * nf + 1.0) * (nf + mf - 1.0) * (nf - mf - 1.0) / ((2.0 * nf - 3.0) * (nf + mf) * (nf - mf))).sqrt()
    } else {
        0.0
    };
    (a, b)
}

/// Factor of V̄n+1,m+1 in the x/y acceleration of term (n, m) (M&G 3.33 first bracket).
fn alpha(n: usize, m: usize) -> f64 {
    let (nf, mf) = (n as f64, m as f64);
    let q = (2.0 * nf + 1.0) * (nf + mf + 1.0) * (nf + mf + 2.0) / (2.0 * nf + 3.0);
    if m == 0 {
        (0.5 * q).sqrt()
    } else {
        0.5 * q.sqrt()
    }
}

/// Factor of V̄n+1,m−1 in the x/y acceleration of term (n, m ≥ 1) (M&G 3.33 second bracket).
fn beta(n: usize, m: usize) -> f64 {
    let (nf, mf) = (n as f64, m as f64);
    let delta = if m == 1 { 2.0 } else { 1.0 };
    0.5 * (delta * (2.0 * nf + 1.0) * (nf - mf + 1.0) * (nf - mf + 2.0) / (2.0 * nf + 3.0)).sqrt()
}

/// Factor of V̄n+1,m in the z acceleration of term (n, m).
fn gamma(n: usize, m: usize) -> f64 {
    let (nf, mf) = (n as f64, m as f64);
    ((2.0 * nf + 1.0) * (nf + mf + 1.0) * (nf - mf + 1.0) / (2.0 * nf + 3.0)).sqrt()
}

impl SphericalHarmonics {
    /// The field of `coefficients` truncated to `degree` and `order` (order ≤ degree ≤ the set's
    /// max degree). Degree 0 is the point mass.
    pub fn new(coefficients: &GravityCoefficients, degree: usize, order: usize) -> Result<Self, GravityError> {
        if degree > coefficients.max_degree() {
            return Err(GravityError::DegreeTooHigh {
                model: coefficients.name().to_owned(),
                requested: degree,
                available: coefficients.max_degree(),
            });
        }
        if order > degree {
            return Err(GravityError::OrderAboveDegree { model: coefficients.name().to_owned(), order, degree });
        }
        let coefficients = coefficients.truncated(degree, order);
        let nodes = build_nodes(&coefficients, degree, order);
        let mu_central = coefficients.mu_m3_s2() * coefficients.c_bar(0, 0).unwrap_or(1.0);
        Ok(Self { coefficients, degree, order, nodes, mu_central })
    }

    /// An embedded model (EGM96, JGM-3, EIGEN-6S; degree ≤ 12) truncated to `degree`, `order`.
    pub fn embedded(model: EmbeddedModel, degree: usize, order: usize) -> Result<Self, GravityError> {
        Self::new(&GravityCoefficients::embedded(model)?, degree, order)
    }

    /// EGM96 (embedded, degree ≤ 12), tide-free, GM = 3.986004415e14 m³/s², R = 6378136.3 m.
    pub fn egm96(degree: usize, order: usize) -> Result<Self, GravityError> {
        Self::embedded(EmbeddedModel::Egm96, degree, order)
    }

    /// JGM-3 (embedded, degree ≤ 12), GM = 3.986004415e14 m³/s², R = 6378136.3 m.
    pub fn jgm3(degree: usize, order: usize) -> Result<Self, GravityError> {
        Self::embedded(EmbeddedModel::Jgm3, degree, order)
    }

    /// EIGEN-6S static field at 2005-01-01 (embedded, degree ≤ 12), tide-free,
    /// GM = 3.986004415e14 m³/s², R = 6378136.46 m.
    pub fn eigen6s(degree: usize, order: usize) -> Result<Self, GravityError> {
        Self::embedded(EmbeddedModel::Eigen6s, degree, order)
    }

    /// An ICGEM `.gfc` file truncated to `degree`, `order` (only degrees ≤ `degree` are kept).
    pub fn from_gfc_file(path: &std::path::Path, degree: usize, order: usize) -> Result<Self, GravityError> {
        Self::new(&GravityCoefficients::from_gfc_file(path, Some(degree))?, degree, order)
    }

    /// Truncation degree N.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Truncation order M.
    pub fn order(&self) -> usize {
        self.order
    }

    /// The truncated coefficients in use (orders above M are zero).
    pub fn coefficients(&self) -> &GravityCoefficients {
        &self.coefficients
    }

    /// Acceleration (m/s²) and potential (m²/s²) at `r_bf_m` (m), body-fixed, in one pass.
    pub fn acceleration_and_potential(&self, r_bf_m: &Vector3<f64>) -> (Vector3<f64>, f64) {
        self.evaluate::<true, true>(r_bf_m)
    }

    /// The single pass over the V̄/W̄ table; `ACC`, `POT` select what is summed.
    #[inline]
    fn evaluate<const ACC: bool, const POT: bool>(&self, r: &Vector3<f64>) -> (Vector3<f64>, f64) {
        let (x, y, z) = (r.x, r.y, r.z);
        let re = self.coefficients.reference_radius_m();
        let r2 = x * x + y * y + z * z;
        let rho = re / r2;
        let (xr, yr, zr) = (x * rho, y * rho, z * rho);
        let rr = re * rho;
        let kmax = self.degree + 1;
        let jmax = (self.order + 1).min(kmax);
        let (mut ax, mut ay, mut az, mut u) = (0.0, 0.0, 0.0, 0.0);
        let mut add = |node: &Node, v: f64, w: f64| {
            if ACC {
                ax += node.xv * v + node.xw * w;
                ay += node.yv * v + node.yw * w;
                az += node.zv * v + node.zw * w;
            }
            if POT {
                u += node.uv * v + node.uw * w;
            }
        };
        let inv_r = 1.0 / r2.sqrt();
        let (mut vmm, mut wmm) = (re * inv_r, 0.0);
        let mut rest = &self.nodes[..];
        for j in 0..=jmax {
            let (column, tail) = rest.split_at(kmax - j + 1);
            rest = tail;
            let Some((sectorial, below)) = column.split_first() else {
                break;
            };
            if j > 0 {
                let s = sectorial.a;
                (vmm, wmm) = (s * (xr * vmm - yr * wmm), s * (xr * wmm + yr * vmm));
            }
            add(sectorial, vmm, wmm);
            let (mut v1, mut w1, mut v2, mut w2) = (vmm, wmm, 0.0, 0.0);
            for node in below {
                let (a_zr, b_rr) = (node.a * zr, node.b * rr);
                let v = a_zr * v1 - b_rr * v2;
                let w = a_zr * w1 - b_rr * w2;
                add(node, v, w);
                (v2, w2, v1, w1) = (v1, w1, v, w);
            }
        }
        // The central term last: adding the small terms to each other first keeps the
        // round-off near one ulp of the total instead of growing with the number of terms.
        let k = -self.mu_central * inv_r * inv_r * inv_r;
        (Vector3::new(ax + k * x, ay + k * y, az + k * z), u + self.mu_central * inv_r)
    }
}

/// Precomputes the factors of every V̄kj element, column by column (j = 0..=M+1, k = j..=N+1).
fn build_nodes(set: &GravityCoefficients, degree: usize, order: usize) -> Vec<Node> {
    let acc_scale = set.mu_m3_s2() / (set.reference_radius_m() * set.reference_radius_m());
    let pot_scale = set.mu_m3_s2() / set.reference_radius_m();
    // C̄00 is left out of the table: `evaluate` adds the central term in closed form.
    let coef = |n: usize, m: usize| -> (f64, f64) {
        if m <= n && n <= degree && m <= order && n > 0 {
            (set.c_bar(n, m).unwrap_or(0.0), set.s_bar(n, m).unwrap_or(0.0))
        } else {
            (0.0, 0.0)
        }
    };
    let kmax = degree + 1;
    let jmax = (order + 1).min(kmax);
    let mut nodes = Vec::with_capacity((jmax + 1) * (kmax + 1));
    for j in 0..=jmax {
        for k in j..=kmax {
            let mut node = Node::default();
            if k == j {
                node.a = if j == 0 { 1.0 } else { sectorial_factor(j) };
            } else {
                (node.a, node.b) = column_factors(k, j);
            }
            if k >= 1 {
                let n = k - 1;
                let (ca, sa) = if j >= 1 {
                    let (c, s) = coef(n, j - 1);
                    let f = alpha(n, j - 1) * acc_scale;
                    (f * c, f * s)
                } else {
                    (0.0, 0.0)
                };
                let (cb, sb) = {
                    let (c, s) = coef(n, j + 1);
                    let f = beta(n, j + 1) * acc_scale;
                    (f * c, f * s)
                };
                let (cc, sc) = {
                    let (c, s) = coef(n, j);
                    let f = if j <= n { gamma(n, j) * acc_scale } else { 0.0 };
                    (f * c, f * s)
                };
                node.xv = -ca + cb;
                node.xw = -sa + sb;
                node.yv = sa + sb;
                node.yw = -ca - cb;
                node.zv = -cc;
                node.zw = -sc;
            }
            let (c, s) = coef(k, j);
            node.uv = c * pot_scale;
            node.uw = s * pot_scale;
            nodes.push(node);
        }
    }
    nodes
}

impl GravityField for SphericalHarmonics {
    fn acceleration(&self, r_bf_m: &Vector3<f64>) -> Vector3<f64> {
        self.evaluate::<true, false>(r_bf_m).0
    }

    fn potential(&self, r_bf_m: &Vector3<f64>) -> f64 {
        self.evaluate::<false, true>(r_bf_m).1
    }

    fn mu_m3_s2(&self) -> f64 {
        self.coefficients.mu_m3_s2()
    }

    fn reference_radius_m(&self) -> f64 {
        self.coefficients.reference_radius_m()
    }
}
