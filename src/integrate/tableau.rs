//! Butcher tableaux of the embedded pairs and the constants of the classical one-step methods.
//! Every set is checked against the Butcher order conditions in `tests::order_conditions`
//! (all rooted trees up to the stated order, in double precision) and by convergence tests.

/// An explicit embedded Runge–Kutta pair.
pub(super) struct Tableau {
    /// Number of stages when the error is estimated.
    pub stages: usize,
    /// Stages needed for the propagated solution alone (fixed step).
    pub stages_fixed: usize,
    /// Nodes `c_i`.
    pub c: &'static [f64],
    /// Lower-triangular `a_ij`; row `i` has `i` entries.
    pub a: &'static [&'static [f64]],
    /// Weights of the propagated solution.
    pub b: &'static [f64],
    /// Error weights `b − b̂` (propagated minus embedded), over `stages`.
    pub e: &'static [f64],
    /// The last stage is evaluated at `(t + h, y_new)` (first-same-as-last).
    pub fsal: bool,
    /// The estimate behaves as `h^(k+1)`: `k` sets the controller exponent.
    pub err_k: u32,
}

/// Runge–Kutta–Fehlberg 7(8): E. Fehlberg, "Classical fifth-, sixth-, seventh-, and
/// eighth-order Runge–Kutta formulas with stepsize control", NASA TR R-287, 1968, Table X
/// (RK7(8), 13 stages). The 7th-order solution (stages 0–10) is propagated, as in the report;
/// the 8th-order one (stages 0, 5–9, 11, 12) only estimates the error, which is then
/// `41/840 · (k0 + k10 − k11 − k12) · h` (the report's truncation-error term).
pub(super) static RKF78: Tableau = Tableau {
    stages: 13,
    stages_fixed: 11,
    c: &[
        0.0,
        2.0 / 27.0,
        1.0 / 9.0,
        1.0 / 6.0,
        5.0 / 12.0,
        0.5,
        5.0 / 6.0,
        1.0 / 6.0,
        2.0 / 3.0,
        1.0 / 3.0,
        1.0,
        0.0,
        1.0,
    ],
    a: &[
        &[],
        &[2.0 / 27.0],
        &[1.0 / 36.0, 1.0 / 12.0],
        &[1.0 / 24.0, 0.0, 1.0 / 8.0],
        &[5.0 / 12.0, 0.0, -25.0 / 16.0, 25.0 / 16.0],
        &[1.0 / 20.0, 0.0, 0.0, 1.0 / 4.0, 1.0 / 5.0],
        &[-25.0 / 108.0, 0.0, 0.0, 125.0 / 108.0, -65.0 / 27.0, 125.0 / 54.0],
        &[31.0 / 300.0, 0.0, 0.0, 0.0, 61.0 / 225.0, -2.0 / 9.0, 13.0 / 900.0],
        &[2.0, 0.0, 0.0, -53.0 / 6.0, 704.0 / 45.0, -107.0 / 9.0, 67.0 / 90.0, 3.0],
        &[-91.0 / 108.0, 0.0, 0.0, 23.0 / 108.0, -976.0 / 135.0, 311.0 / 54.0, -19.0 / 60.0, 17.0 / 6.0, -1.0 / 12.0],
        &[
            2383.0 / 4100.0,
            0.0,
            0.0,
            -341.0 / 164.0,
            4496.0 / 1025.0,
            -301.0 / 82.0,
            2133.0 / 4100.0,
            45.0 / 82.0,
            45.0 / 164.0,
            18.0 / 41.0,
        ],
        &[3.0 / 205.0, 0.0, 0.0, 0.0, 0.0, -6.0 / 41.0, -3.0 / 205.0, -3.0 / 41.0, 3.0 / 41.0, 6.0 / 41.0, 0.0],
        &[
            -1777.0 / 4100.0,
            0.0,
            0.0,
            -341.0 / 164.0,
            4496.0 / 1025.0,
            -289.0 / 82.0,
            2193.0 / 4100.0,
            51.0 / 82.0,
            33.0 / 164.0,
            12.0 / 41.0,
            0.0,
            1.0,
        ],
    ],
    b: &[
        41.0 / 840.0,
        0.0,
        0.0,
        0.0,
        0.0,
        34.0 / 105.0,
        9.0 / 35.0,
        9.0 / 35.0,
        9.0 / 280.0,
        9.0 / 280.0,
        41.0 / 840.0,
    ],
    e: &[41.0 / 840.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 41.0 / 840.0, -41.0 / 840.0, -41.0 / 840.0],
    fsal: false,
    err_k: 7,
};

/// The 8th-order weights of Fehlberg's Table X (for the order-condition test only).
#[cfg(test)]
pub(super) const RKF78_B8: [f64; 13] = [
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    34.0 / 105.0,
    9.0 / 35.0,
    9.0 / 35.0,
    9.0 / 280.0,
    9.0 / 280.0,
    0.0,
    41.0 / 840.0,
    41.0 / 840.0,
];

/// Dormand–Prince 5(4): J. R. Dormand and P. J. Prince, "A family of embedded Runge–Kutta
/// formulae", J. Comput. Appl. Math. 6(1), 19–26, 1980, Table 2 (RK5(4)7M); as printed in
/// Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., Table II.5.2. The 5th-order solution is
/// propagated (local extrapolation) and the last stage is FSAL.
pub(super) static DOPRI54: Tableau = Tableau {
    stages: 7,
    stages_fixed: 7,
    c: &[0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    a: &[
        &[],
        &[1.0 / 5.0],
        &[3.0 / 40.0, 9.0 / 40.0],
        &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
        &[19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0],
        &[9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0],
        &[35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
    ],
    b: &[35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
    // b − b̂ with b̂ = (5179/57600, 0, 7571/16695, 393/640, −92097/339200, 187/2100, 1/40).
    e: &[
        35.0 / 384.0 - 5179.0 / 57600.0,
        0.0,
        500.0 / 1113.0 - 7571.0 / 16695.0,
        125.0 / 192.0 - 393.0 / 640.0,
        -2187.0 / 6784.0 + 92097.0 / 339200.0,
        11.0 / 84.0 - 187.0 / 2100.0,
        -1.0 / 40.0,
    ],
    fsal: true,
    err_k: 4,
};

/// The 4th-order weights `b̂` of DOPRI5(4) (for the order-condition test only).
#[cfg(test)]
pub(super) const DOPRI54_B4: [f64; 7] =
    [5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0];

/// Runge–Kutta–Gill in the round-off-reducing form: S. Gill, "A process for the step-by-step
/// integration of differential equations in an automatic digital computing machine",
/// Proc. Cambridge Philos. Soc. 47(1), 96–108, 1951; in the register form of A. Ralston and
/// H. S. Wilf (eds.), *Mathematical Methods for Digital Computers*, Wiley 1960, ch. 9
/// (M. J. Romanelli). Stage j (nodes 0, ½, ½, 1):
/// `k = h f(t_j, y)`, `r = A_j (k − B_j q)`, `y ← y + r`, `q ← q + 3 r − C_j k`,
/// where `r` is taken as the increment actually stored in `y`, so `q` carries three times the
/// rounding error of `y` into the next stage and the next step (`q` is zero in exact arithmetic
/// at the end of every step).
pub(super) const GILL_A: [f64; 4] =
    [0.5, 1.0 - std::f64::consts::FRAC_1_SQRT_2, 1.0 + std::f64::consts::FRAC_1_SQRT_2, 1.0 / 6.0];
/// Gill's `B_j`.
pub(super) const GILL_B: [f64; 4] = [2.0, 1.0, 1.0, 2.0];
/// Gill's `C_j`.
pub(super) const GILL_C: [f64; 4] =
    [0.5, 1.0 - std::f64::consts::FRAC_1_SQRT_2, 1.0 + std::f64::consts::FRAC_1_SQRT_2, 0.5];
/// Nodes of Gill's stages.
pub(super) const GILL_NODES: [f64; 4] = [0.0, 0.5, 0.5, 1.0];

/// Butcher form of Gill's method (for the tests: it must agree with the register form):
/// `b = (1/6, (2 − √2)/6, (2 + √2)/6, 1/6)`, `a21 = ½`, `a31 = (√2 − 1)/2`, `a32 = (2 − √2)/2`,
/// `a42 = −√2/2`, `a43 = (2 + √2)/2` (Gill 1951).
#[cfg(test)]
pub(super) fn gill_butcher() -> ([[f64; 4]; 4], [f64; 4]) {
    let s = std::f64::consts::SQRT_2;
    let mut a = [[0.0; 4]; 4];
    a[1][0] = 0.5;
    a[2][0] = (s - 1.0) / 2.0;
    a[2][1] = (2.0 - s) / 2.0;
    a[3][1] = -s / 2.0;
    a[3][2] = (2.0 + s) / 2.0;
    (a, [1.0 / 6.0, (2.0 - s) / 6.0, (2.0 + s) / 6.0, 1.0 / 6.0])
}
