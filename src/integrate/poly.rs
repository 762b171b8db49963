//! Polynomial helpers: Hermite dense output, integrated Lagrange bases for the multistep
//! polynomials, and the exact (rational) derivation of the Gauss–Jackson ordinate coefficients.

/// Cubic Hermite interpolant on `[0, h]` through `(0, y0, f0)` and `(h, y1, f1)`, at `s`.
#[inline]
pub(super) fn hermite2(h: f64, y0: f64, y1: f64, f0: f64, f1: f64, s: f64) -> f64 {
    let th = s / h;
    let u = 1.0 - th;
    let h00 = (1.0 + 2.0 * th) * u * u;
    let h10 = th * u * u;
    let h01 = th * th * (3.0 - 2.0 * th);
    let h11 = th * th * (th - 1.0);
    h00 * y0 + h10 * h * f0 + h01 * y1 + h11 * h * f1
}

/// Quintic Hermite interpolant through three distinct nodes `ts` with values `ys` and slopes
/// `fs`, at `s` (Newton form on the doubled nodes, divided differences in place).
#[inline]
pub(super) fn hermite3(ts: &[f64; 3], ys: [f64; 3], fs: [f64; 3], s: f64) -> f64 {
    let z = [ts[0], ts[0], ts[1], ts[1], ts[2], ts[2]];
    let mut q = [ys[0], ys[0], ys[1], ys[1], ys[2], ys[2]];
    // First order: slopes at doubled nodes, ordinary differences between nodes.
    for j in (1..6).rev() {
        q[j] = if j % 2 == 1 { fs[j / 2] } else { (q[j] - q[j - 1]) / (z[j] - z[j - 1]) };
    }
    for k in 2..6 {
        for j in (k..6).rev() {
            q[j] = (q[j] - q[j - 1]) / (z[j] - z[j - k]);
        }
    }
    let mut p = q[5];
    for k in (0..5).rev() {
        p = p * (s - z[k]) + q[k];
    }
    p
}

/// Weights of the integrated Lagrange basis on `nodes` (abscissae in steps, relative to the
/// base point): `w1[m] = ∫₀^θ L_m(u) du` and `w2[m] = ∫₀^θ (θ − u) L_m(u) du`, so that
/// `y(θ) = y(0) + h Σ w1 f` and `q(θ) = q(0) + hθ q̇(0) + h² Σ w2 a` for the interpolated
/// derivative data.
pub(super) fn lagrange_integrals<const N: usize>(nodes: &[f64; N], theta: f64, w1: &mut [f64; N], w2: &mut [f64; N]) {
    for m in 0..N {
        let mut c = [0.0; N];
        c[0] = 1.0;
        let mut deg = 0;
        let mut den = 1.0;
        for (k, &xk) in nodes.iter().enumerate() {
            if k == m {
                continue;
            }
            for i in (0..=deg).rev() {
                c[i + 1] += c[i];
                c[i] *= -xk;
            }
            deg += 1;
            den *= nodes[m] - xk;
        }
        // Horner on the integrated monomials: Σ c_k θ^(k+1)/(k+1) and Σ c_k θ^(k+2)/((k+1)(k+2)).
        let (mut s1, mut s2) = (0.0, 0.0);
        for k in (0..N).rev() {
            let kf = k as f64;
            s1 = s1 * theta + c[k] / (kf + 1.0);
            s2 = s2 * theta + c[k] / ((kf + 1.0) * (kf + 2.0));
        }
        w1[m] = s1 * theta / den;
        w2[m] = s2 * theta * theta / den;
    }
}

/// An exact rational number (for deriving coefficients; never used in the hot path).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Ratio {
    pub num: i128,
    pub den: i128,
}

fn gcd(a: i128, b: i128) -> i128 {
    let (mut a, mut b) = (a.abs(), b.abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl Ratio {
    pub(super) fn new(num: i128, den: i128) -> Ratio {
        let g = gcd(num, den).max(1);
        let s = if den < 0 { -1 } else { 1 };
        Ratio { num: s * num / g, den: s * den / g }
    }
    pub(super) fn add(self, o: Ratio) -> Ratio {
        let g = gcd(self.den, o.den).max(1);
        Ratio::new(self.num * (o.den / g) + o.num * (self.den / g), self.den / g * o.den)
    }
    fn mul(self, o: Ratio) -> Ratio {
        Ratio::new(self.num * o.num, self.den * o.den)
    }
    pub(super) fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }
}

/// Integer polynomial (ascending coefficients) `Π_{k ∈ roots} (s − k)`.
fn integer_poly(roots: impl Iterator<Item = i128>) -> Vec<i128> {
    let mut c = vec![1i128];
    for r in roots {
        c.push(0);
        for i in (1..c.len()).rev() {
            c[i] = c[i - 1] - r * c[i];
        }
        c[0] *= -r;
    }
    c
}

/// `d`-th derivative of an integer polynomial at the integer `x` (exact).
fn deriv_at(c: &[i128], d: usize, x: i128) -> i128 {
    let mut acc = 0i128;
    for i in (d..c.len()).rev() {
        let mut fall = 1i128;
        for j in 0..d {
            fall *= (i - j) as i128;
        }
        acc = acc * x + c[i] * fall;
    }
    acc
}

/// `γ_k = B_{2k}/(2k)!` (k = 1..5): the Euler–Maclaurin coefficients of the trapezoidal sum,
/// `½ coth(D/2) − 1/D = Σ γ_k D^(2k−1)`. Bernoulli numbers B2..B10 = 1/6, −1/30, 1/42, −1/30, 5/66.
const GAMMA: [(i128, i128); 5] = [(1, 12), (-1, 720), (1, 30_240), (-1, 1_209_600), (1, 47_900_160)];
/// `α_k = (2k−1) B_{2k}/(2k)!` (k = 1..5): `1/D² − 1/(4 sinh²(D/2)) = Σ α_k D^(2k−2)`.
const ALPHA: [(i128, i128); 5] = [(1, 12), (-1, 240), (1, 6_048), (-1, 172_800), (1, 5_322_240)];

/// Gauss–Jackson 8th-order ordinate coefficients in the summed form of Berry & Healy
/// (J. Astronaut. Sci. 52(3), 2004, eqs. for the "mid-corrector"/ordinate form, Tables 5–6):
/// with the first sum `s_n = s_{n−1} + (a_{n−1} + a_n)/2` and the second sum
/// `S_n = S_{n−1} + s_{n−1} + a_{n−1}/2`,
/// `v_n = h (s_n + Σ_k b[j][k] a_k)` and `r_n = h² (S_n + Σ_k a[j][k] a_k)`,
/// where the nine accelerations `a_k` sit at offsets −4..4 of the window and the point is at
/// offset `j` (rows j = −4..5 at index j + 4; row 5 is the predictor, used with
/// `s_n + a_n/2` in place of `s_{n+1}`, row 4 the corrector).
///
/// Derivation (done here in exact arithmetic rather than transcribed): with `P` the degree-8
/// interpolant of the window and `D = d/ds` in units of the step, the Euler–Maclaurin formula
/// gives `v/h = s − (½ coth(D/2) − 1/D) P` and the second sum gives
/// `r/h² = S + (1/D² − 1/(4 sinh²(D/2))) P`, both evaluated at `j`. The predictor row of `b`
/// also carries `P(5)/2`, the half of the trapezoid that the still unknown `a_{n+1}` adds to
/// `s_{n+1}`. All rows reproduce the paper's tables exactly (see the tests).
pub(super) struct GjCoefficients {
    pub a: [[f64; 9]; 10],
    pub b: [[f64; 9]; 10],
    /// Corrector local error ≈ `milne_r · (r_c − r_p)` for positions …
    pub milne_r: f64,
    /// … and `milne_v · (v_c − v_p)` for velocities.
    pub milne_v: f64,
}

/// Exact `(a, b)` coefficient of row `j` (−4..=5), node `m` (−4..=4).
pub(super) fn gj_ratio(j: i128, m: i128) -> (Ratio, Ratio) {
    let num = integer_poly((-4..=4).filter(|&k| k != m));
    let den: i128 = (-4..=4).filter(|&k| k != m).map(|k| m - k).product();
    let l = |d: usize| Ratio::new(deriv_at(&num, d, j), den);
    let mut a = Ratio::new(0, 1);
    let mut b = Ratio::new(0, 1);
    for k in 0..5 {
        a = a.add(Ratio::new(ALPHA[k].0, ALPHA[k].1).mul(l(2 * k)));
        b = b.add(Ratio::new(-GAMMA[k].0, GAMMA[k].1).mul(l(2 * k + 1)));
    }
    if j == 5 {
        b = b.add(l(0).mul(Ratio::new(1, 2)));
    }
    (a, b)
}

/// Error constants of the corrector (row 4) and predictor (row 5) for `(r, v)`, in units of
/// `h^11 a⁽⁹⁾/9!` and `h^10 a⁽⁹⁾/9!`: the interpolation error of a degree-9 term is the monic
/// `ω(s) = Π_{k=−4..4} (s − k)`, and each formula maps it through its own operator.
pub(super) fn gj_error_constants() -> [(Ratio, Ratio); 2] {
    let w = integer_poly(-4..=4);
    let apply = |j: i128| {
        let l = |d: usize| Ratio::new(deriv_at(&w, d, j), 1);
        let mut a = Ratio::new(0, 1);
        let mut b = Ratio::new(0, 1);
        for k in 0..5 {
            a = a.add(Ratio::new(ALPHA[k].0, ALPHA[k].1).mul(l(2 * k)));
            b = b.add(Ratio::new(-GAMMA[k].0, GAMMA[k].1).mul(l(2 * k + 1)));
        }
        if j == 5 {
            b = b.add(l(0).mul(Ratio::new(1, 2)));
        }
        (a, b)
    };
    [apply(4), apply(5)]
}

impl GjCoefficients {
    /// The coefficients, derived once per process.
    pub(super) fn get() -> &'static GjCoefficients {
        static COEFFICIENTS: std::sync::OnceLock<GjCoefficients> = std::sync::OnceLock::new();
        COEFFICIENTS.get_or_init(GjCoefficients::new)
    }

    fn new() -> GjCoefficients {
        let mut a = [[0.0; 9]; 10];
        let mut b = [[0.0; 9]; 10];
        for j in -4..=5i128 {
            for m in -4..=4i128 {
                let (ra, rb) = gj_ratio(j, m);
                a[(j + 4) as usize][(m + 4) as usize] = ra.to_f64();
                b[(j + 4) as usize][(m + 4) as usize] = rb.to_f64();
            }
        }
        let [(cr, cv), (pr, pv)] = gj_error_constants();
        // Milne's device: corrector error = C_c / (C_p − C_c) · (corrected − predicted).
        let milne = |c: Ratio, p: Ratio| (c.to_f64() / (p.to_f64() - c.to_f64())).abs();
        GjCoefficients { a, b, milne_r: milne(cr, pr), milne_v: milne(cv, pv) }
    }
}
