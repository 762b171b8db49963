//! Tests of the integrators against closed-form solutions: y' = λy, the harmonic oscillator,
//! and a Kepler orbit from Kepler's equation solved here independently.

use super::*;

mod accuracy;
mod alloc;
mod api;
mod coefficients;
mod dense;

/// `y' = λ y`.
pub(super) struct Decay {
    pub lambda: f64,
}

impl OdeSystem for Decay {
    fn rhs(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = self.lambda * y[0];
    }
}

/// `x'' = −ω² x`, state `[x, v]`.
pub(super) struct Oscillator {
    pub omega: f64,
}

impl OdeSystem for Oscillator {
    fn rhs(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = -self.omega * self.omega * y[0];
    }
}

/// Exact oscillator state at `t` from `[1, 0]` at 0.
pub(super) fn oscillator_exact(omega: f64, t: f64) -> [f64; 2] {
    [(omega * t).cos(), -omega * (omega * t).sin()]
}

/// Two-body `r̈ = −μ r/|r|³`, state `[r, v]`.
pub(super) struct TwoBody {
    pub mu: f64,
}

impl OdeSystem for TwoBody {
    fn rhs(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        let r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
        let k = -self.mu / (r2 * r2.sqrt());
        dydt[..3].copy_from_slice(&y[3..6]);
        for i in 0..3 {
            dydt[3 + i] = k * y[i];
        }
    }
}

/// A Kepler ellipse by its elements; `state(t)` solves Kepler's equation by Newton's method
/// (independent of every integrator here).
#[derive(Clone, Copy)]
pub(super) struct Orbit {
    pub mu: f64,
    pub a: f64,
    pub e: f64,
    pub inc: f64,
    pub raan: f64,
    pub argp: f64,
    pub m0: f64,
}

impl Orbit {
    /// Normalised test orbit: μ = 1, a = 1, e = 0.3, period 2π.
    pub fn unit(e: f64) -> Orbit {
        Orbit { mu: 1.0, a: 1.0, e, inc: 0.5, raan: 0.3, argp: 1.1, m0: 0.2 }
    }

    /// A LEO: a = 7000 km, e = 0.01, i = 51.6°, Earth μ (EGM96 3.986004418e14 m³/s²).
    pub fn leo() -> Orbit {
        Orbit { mu: 3.986004418e14, a: 7.0e6, e: 0.01, inc: 51.6f64.to_radians(), raan: 0.4, argp: 0.7, m0: 0.1 }
    }

    /// The orbit through `(r, v)` at time `t0` (elliptic, not equatorial).
    pub fn through(mu: f64, y: &[f64], t0: f64) -> Orbit {
        let (r, v) = ([y[0], y[1], y[2]], [y[3], y[4], y[5]]);
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
        };
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let rn = dot(r, r).sqrt();
        let h = cross(r, v);
        let hn = dot(h, h).sqrt();
        let vxh = cross(v, h);
        let ev = [vxh[0] / mu - r[0] / rn, vxh[1] / mu - r[1] / rn, vxh[2] / mu - r[2] / rn];
        let e = dot(ev, ev).sqrt();
        let a = 1.0 / (2.0 / rn - dot(v, v) / mu);
        let inc = (h[2] / hn).acos();
        let node = [-h[1], h[0], 0.0];
        let raan = node[1].atan2(node[0]);
        let hu = [h[0] / hn, h[1] / hn, h[2] / hn];
        let argp = dot(cross(node, ev), hu).atan2(dot(node, ev));
        let ecc_anom = (dot(r, v) / (mu * a).sqrt()).atan2(1.0 - rn / a);
        let n = (mu / a.powi(3)).sqrt();
        let m = ecc_anom - e * ecc_anom.sin();
        Orbit { mu, a, e, inc, raan, argp, m0: m - n * t0 }
    }

    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI * (self.a.powi(3) / self.mu).sqrt()
    }

    pub fn state(&self, t: f64) -> [f64; 6] {
        let n = (self.mu / self.a.powi(3)).sqrt();
        let m = self.m0 + n * t;
        let mut ea = m + self.e * m.sin();
        for _ in 0..50 {
            let d = (ea - self.e * ea.sin() - m) / (1.0 - self.e * ea.cos());
            ea -= d;
            if d.abs() < 1e-16 {
                break;
            }
        }
        let (s, c) = ea.sin_cos();
        let b = (1.0 - self.e * self.e).sqrt();
        let den = 1.0 - self.e * c;
        let p = [self.a * (c - self.e), self.a * b * s];
        let v = [-self.a * n * s / den, self.a * n * b * c / den];
        let (so, co) = self.raan.sin_cos();
        let (si, ci) = self.inc.sin_cos();
        let (sw, cw) = self.argp.sin_cos();
        let px = [co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si];
        let qx = [-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si];
        let mut out = [0.0; 6];
        for i in 0..3 {
            out[i] = p[0] * px[i] + p[1] * qx[i];
            out[3 + i] = v[0] * px[i] + v[1] * qx[i];
        }
        out
    }
}

pub(super) fn fixed(step_s: f64) -> StepControl {
    StepControl::Fixed { step_s }
}

pub(super) fn variable(rel_tol: f64, abs_tol: f64, initial_step_s: f64, max_step_s: f64) -> StepControl {
    StepControl::Variable { initial_step_s, min_step_s: 1e-9 * initial_step_s, max_step_s, rel_tol, abs_tol }
}

/// Integrate from `(t0, y0)` to `t1`.
pub(super) fn run<S: OdeSystem>(
    method: Method,
    control: StepControl,
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t1: f64,
) -> Result<(Vec<f64>, Stats), IntegrateError> {
    let mut it = Integrator::new(method, control, y0.len())?;
    it.start(sys, t0, y0)?;
    let mut guard = 0u64;
    while it.t() != t1 {
        it.step(sys, t1)?;
        guard += 1;
        assert!(guard < 50_000_000, "runaway integration");
    }
    Ok((it.y().to_vec(), it.stats()))
}

/// Numbers in scientific notation, for failure messages.
pub(super) fn sci(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:.3e}")).collect::<Vec<_>>().join(", ")
}

/// Max-norm difference.
pub(super) fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}
