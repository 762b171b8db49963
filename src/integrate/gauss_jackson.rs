//! Gauss–Jackson 8th-order second-sum (Cowell) method for `q'' = a(t, q, q̇)`, after
//! M. M. Berry and L. M. Healy, "Implementation of Gauss–Jackson integration for orbit
//! propagation", J. Astronaut. Sci. 52(3), 331–357, 2004: start-up by iteration, summed
//! (ordinate) forms, predictor–corrector iterated to convergence.
//!
//! State `[q (n/2), q̇ (n/2)]`; only the accelerations (second half of the rhs) are used.
//!
//! Start-up: unlike the paper, which centres the first window on the epoch (nodes −4..4), the
//! window here is nodes 0..8 forward of the start point, so the rhs is never evaluated before
//! the start of a phase. Runge–Kutta–Gill steps give first guesses at nodes 1..8; the
//! summed-form equations of rows −4..4 are then iterated (a Jacobi sweep over the eight nodes,
//! re-evaluating their accelerations) until the states stop changing. One regular
//! predictor–corrector step to node 9 follows at once, so a variable step can reject the
//! start-up before any of its nodes is reported.
//!
//! Step: predictor (row 5), evaluate, corrector (row 4), evaluate, repeated while the next
//! correction would move the state by more than 1e-14 of its size. Variable step: the local
//! error is Milne's estimate from the corrector − predictor difference (constants derived in
//! `poly::gj_error_constants`); above tolerance the step is halved and the method restarts;
//! well below it (by 2^10, the growth of a 10th-power error) the step is doubled by keeping every
//! other node of the last 17, with no restart.

use super::onestep::{RkKind, RkWork};
use super::poly::{lagrange_integrals, GjCoefficients};
use super::{
    all_finite, eval, initial_step, variable_params, Aux, Core, Dense, IntegrateError, Method, OdeSystem, StepControl,
    Tol,
};

/// Ring slots: 17 nodes allow doubling (every other one of them makes a 9-node window).
const SLOTS: usize = 17;
const MAX_STARTUP_ITERATIONS: u32 = 40;
const MAX_CORRECTOR_ITERATIONS: u32 = 10;
/// Corrector and start-up iterations stop when the change is below this fraction of the
/// largest position (velocity) component over the window …
const CONVERGED: f64 = 1e-14;
/// … or when they stall (round-off) below this fraction.
const PLATEAU: f64 = 1e-11;
/// Grid points closer than this fraction of a step to `t_limit` are moved onto it.
const SNAP: f64 = 1e-9;

/// Neumaier's compensated addition `sum + x` (the running error is kept in `comp`).
#[inline]
fn comp_add(sum: f64, comp: f64, x: f64) -> (f64, f64) {
    let t = sum + x;
    let c = if sum.abs() >= x.abs() { (sum - t) + x } else { (x - t) + sum };
    (t, comp + c)
}

pub(super) struct GjWork {
    n: usize,
    half: usize,
    coef: &'static GjCoefficients,
    rk: RkWork,
    h: f64,
    h_mag: f64,
    node_t: [f64; SLOTS],
    node_y: Vec<f64>,
    node_a: Vec<f64>,
    /// Absolute node indices since the last (re)start: the oldest equally spaced node, the
    /// newest computed, the newest reported.
    first: usize,
    head: usize,
    reported: usize,
    /// Base node of the dense output of the last step.
    dense_base: usize,
    /// First and second sums at `head`, with their compensation terms.
    s1: Vec<f64>,
    s1c: Vec<f64>,
    s2: Vec<f64>,
    s2c: Vec<f64>,
    // Scratch.
    s2n: Vec<f64>,
    s2cn: Vec<f64>,
    yp: Vec<f64>,
    yc: Vec<f64>,
    dydt: Vec<f64>,
    a_new: Vec<f64>,
    ytmp: Vec<f64>,
    regrid_y: Vec<f64>,
    regrid_a: Vec<f64>,
    restart_pending: bool,
    double_pending: bool,
}

impl GjWork {
    pub(super) fn new(n: usize) -> GjWork {
        let half = n / 2;
        let v = |k: usize| vec![0.0; k];
        GjWork {
            n,
            half,
            coef: GjCoefficients::get(),
            rk: RkWork::new(RkKind::Gill, n),
            h: 0.0,
            h_mag: 0.0,
            node_t: [0.0; SLOTS],
            node_y: v(SLOTS * n),
            node_a: v(SLOTS * half),
            first: 0,
            head: 0,
            reported: 0,
            dense_base: 0,
            s1: v(half),
            s1c: v(half),
            s2: v(half),
            s2c: v(half),
            s2n: v(half),
            s2cn: v(half),
            yp: v(n),
            yc: v(n),
            dydt: v(n),
            a_new: v(half),
            ytmp: v(n),
            regrid_y: v(9 * n),
            regrid_a: v(9 * half),
            restart_pending: true,
            double_pending: false,
        }
    }

    pub(super) fn reset(&mut self, control: &StepControl) {
        self.rk.reset(control);
        self.h_mag = initial_step(control);
        self.h = 0.0;
        self.restart_pending = true;
        self.double_pending = false;
    }

    fn y_of(&self, idx: usize) -> &[f64] {
        let s = (idx % SLOTS) * self.n;
        &self.node_y[s..s + self.n]
    }

    fn store(&mut self, idx: usize, t: f64, y: &[f64], a: &[f64]) {
        let (sy, sa) = ((idx % SLOTS) * self.n, (idx % SLOTS) * self.half);
        self.node_t[idx % SLOTS] = t;
        self.node_y[sy..sy + self.n].copy_from_slice(y);
        self.node_a[sa..sa + self.half].copy_from_slice(a);
    }

    /// Offsets into `node_a` of the nine window nodes starting at absolute node `w0`.
    #[inline]
    fn offsets(&self, w0: usize) -> [usize; 9] {
        let mut off = [0; 9];
        for (m, o) in off.iter_mut().enumerate() {
            *o = ((w0 + m) % SLOTS) * self.half;
        }
        off
    }

    /// Row `row` (0..10 for j = −4..5) of the ordinate sums over the window at `off`,
    /// component `i`.
    #[inline]
    fn sums(&self, row: usize, off: &[usize; 9], i: usize) -> (f64, f64) {
        let (mut sa, mut sb) = (0.0, 0.0);
        for (m, &o) in off.iter().enumerate() {
            let a = self.node_a[o + i];
            sa += self.coef.a[row][m] * a;
            sb += self.coef.b[row][m] * a;
        }
        (sa, sb)
    }

    /// Largest magnitude in the position and in the velocity half of `y`.
    fn scales(&self, y: &[f64]) -> (f64, f64) {
        let m = |v: &[f64]| v.iter().fold(f64::MIN_POSITIVE, |acc, x| acc.max(x.abs()));
        (m(&y[..self.half]), m(&y[self.half..]))
    }

    pub(super) fn step<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t_limit: f64,
    ) -> Result<(), IntegrateError> {
        let dir = (t_limit - core.t).signum();
        if self.restart_pending || self.h * dir <= 0.0 {
            self.double_pending = false;
            self.startup(core, sys, dir)?;
        }
        if self.double_pending {
            self.double_pending = false;
            self.double();
        }
        let var = variable_params(&core.control);
        loop {
            let k = self.reported + 1;
            let (base, t_next) = if k <= self.head {
                (k, self.node_t[k % SLOTS])
            } else {
                (self.head, self.node_t[self.head % SLOTS] + self.h)
            };
            let gap = (t_limit - t_next) / self.h;
            if gap < -SNAP {
                // t_limit comes before the next node: land on it with the node polynomial
                // (interpolation inside the start-up block, extrapolation past the head).
                let mut y = std::mem::take(&mut self.ytmp);
                self.dense_base = base;
                self.poly(t_limit, &mut y);
                core.push_step(t_limit, &y, None, Aux::Drop, Dense::Multistep);
                self.ytmp = y;
                return Ok(());
            }
            let t_new = if gap <= SNAP { t_limit } else { t_next };
            if k > self.head {
                let (err, converged) = self.pc_step(core, sys, t_new, var.map(|v| v.0))?;
                if let Some((_, h_min, h_max)) = var {
                    if !converged || err > 1.0 {
                        core.stats.rejected_steps += 1;
                        self.halve(core, h_min)?;
                        self.startup(core, sys, dir)?;
                        continue;
                    }
                    self.double_pending =
                        err < 0.5 / 1024.0 && self.head - self.first >= 16 && 2.0 * self.h_mag <= h_max;
                } else if !converged {
                    return Err(self.not_converged(core.t, MAX_CORRECTOR_ITERATIONS));
                }
            }
            self.reported = k;
            self.dense_base = k;
            self.node_t[k % SLOTS] = t_new;
            let y = std::mem::take(&mut self.ytmp);
            let mut y = y;
            y.copy_from_slice(self.y_of(k));
            core.push_step(t_new, &y, None, Aux::Drop, Dense::Multistep);
            self.ytmp = y;
            return Ok(());
        }
    }

    fn not_converged(&self, t_s: f64, iterations: u32) -> IntegrateError {
        IntegrateError::NotConverged { method: Method::GaussJackson8, t_s, step_s: self.h_mag, iterations }
    }

    fn halve(&mut self, core: &Core, h_min: f64) -> Result<(), IntegrateError> {
        let next = 0.5 * self.h_mag;
        if next < h_min {
            return Err(IntegrateError::StepBelowMinimum { step_s: next, min_step_s: h_min, t_s: core.t });
        }
        self.h_mag = next;
        Ok(())
    }

    /// Rebuild the window at the current point: nodes 0..9, reported up to 0.
    fn startup<S: OdeSystem>(&mut self, core: &mut Core, sys: &mut S, dir: f64) -> Result<(), IntegrateError> {
        let var = variable_params(&core.control);
        if !core.f_valid {
            eval(sys, &mut core.stats, core.t, &core.y, &mut core.f);
            if !all_finite(&core.f) {
                return Err(IntegrateError::NonFinite { t_s: core.t });
            }
            core.f_valid = true;
        }
        // Until it succeeds, the ring holds no usable history (nor the last step's polynomial).
        self.restart_pending = true;
        core.dense = Dense::Point;
        loop {
            self.h = self.h_mag.copysign(dir);
            let (t0, h) = (core.t, self.h);
            let half = self.half;
            self.first = 0;
            self.head = 0;
            self.reported = 0;
            self.dense_base = 0;
            self.store(0, t0, &core.y, &core.f[half..]);
            // First guesses: eight Runge–Kutta–Gill steps.
            self.dydt.copy_from_slice(&core.f);
            self.rk.q.fill(0.0);
            for k in 1..=8 {
                let t = t0 + (k - 1) as f64 * h;
                let y = std::mem::take(&mut self.ytmp);
                let mut y = y;
                y.copy_from_slice(self.y_of(k - 1));
                let q = std::mem::take(&mut self.rk.q);
                self.rk.trial(sys, &mut core.stats, t, &y, &self.dydt, &q, h, None, false, true);
                self.rk.q = q;
                self.ytmp = y;
                self.rk.commit_carry();
                let (y1, f1) = (std::mem::take(&mut self.rk.y1), std::mem::take(&mut self.rk.f1));
                if !all_finite(&y1) || !all_finite(&f1) {
                    return Err(IntegrateError::NonFinite { t_s: t + h });
                }
                self.store(k, t0 + k as f64 * h, &y1, &f1[half..]);
                self.dydt.copy_from_slice(&f1);
                (self.rk.y1, self.rk.f1) = (y1, f1);
            }
            self.head = 8;
            let iterations = self.iterate(core, sys)?;
            let converged = iterations.is_some();
            let (err, pc_ok) =
                if converged { self.pc_step(core, sys, t0 + 9.0 * h, var.map(|v| v.0))? } else { (0.0, false) };
            match var {
                Some((_, h_min, _)) if !converged || !pc_ok || err > 1.0 => {
                    core.stats.rejected_steps += 1;
                    self.halve(core, h_min)?;
                }
                None if !converged || !pc_ok => {
                    let it = if converged { MAX_CORRECTOR_ITERATIONS } else { MAX_STARTUP_ITERATIONS };
                    return Err(self.not_converged(t0, it));
                }
                _ => {
                    self.restart_pending = false;
                    core.stats.restarts += 1;
                    return Ok(());
                }
            }
        }
    }

    /// The start-up iteration over nodes 1..8 of the window 0..8; returns the iteration count,
    /// or `None` when it does not converge. Leaves the sums at node 8.
    fn iterate<S: OdeSystem>(&mut self, core: &mut Core, sys: &mut S) -> Result<Option<u32>, IntegrateError> {
        let (half, h) = (self.half, self.h);
        let h2 = h * h;
        let mut prev_change = f64::INFINITY;
        for it in 1..=MAX_STARTUP_ITERATIONS {
            let (mut pos_scale, mut vel_scale) = (f64::MIN_POSITIVE, f64::MIN_POSITIVE);
            for k in 0..=8 {
                let (p, v) = self.scales(self.y_of(k));
                pos_scale = pos_scale.max(p);
                vel_scale = vel_scale.max(v);
            }
            let mut change: f64 = 0.0;
            let off = self.offsets(0);
            for i in 0..half {
                let y0 = self.y_of(0);
                let (sa, sb) = self.sums(0, &off, i);
                let mut s1 = y0[half + i] / h - sb;
                let mut s2 = y0[i] / h2 - sa;
                for k in 1..=8 {
                    let (a_km1, a_k) = (self.node_a[off[k - 1] + i], self.node_a[off[k] + i]);
                    s2 += s1 + 0.5 * a_km1;
                    s1 += 0.5 * (a_km1 + a_k);
                    let (sa, sb) = self.sums(k, &off, i);
                    let (r, v) = (h2 * (s2 + sa), h * (s1 + sb));
                    let s = (k % SLOTS) * self.n;
                    change = change
                        .max((r - self.node_y[s + i]).abs() / pos_scale)
                        .max((v - self.node_y[s + half + i]).abs() / vel_scale);
                    self.node_y[s + i] = r;
                    self.node_y[s + half + i] = v;
                }
            }
            for k in 1..=8 {
                let t = self.node_t[k % SLOTS];
                let s = (k % SLOTS) * self.n;
                eval(sys, &mut core.stats, t, &self.node_y[s..s + self.n], &mut self.dydt);
                if !all_finite(&self.dydt) {
                    return Err(IntegrateError::NonFinite { t_s: t });
                }
                let sa = (k % SLOTS) * half;
                self.node_a[sa..sa + half].copy_from_slice(&self.dydt[half..]);
            }
            let plateau = it >= 3 && change <= PLATEAU && change > 0.5 * prev_change;
            if change <= CONVERGED || plateau {
                self.init_sums(8, 0);
                return Ok(Some(it));
            }
            if it > 5 && change > prev_change {
                return Ok(None);
            }
            prev_change = change;
        }
        Ok(None)
    }

    /// Set the sums at node `idx` from its state and the window starting at `w0`
    /// (row `idx − w0`).
    fn init_sums(&mut self, idx: usize, w0: usize) {
        let (half, h) = (self.half, self.h);
        let row = idx - w0;
        let off = self.offsets(w0);
        for i in 0..half {
            let (sa, sb) = self.sums(row, &off, i);
            let y = (idx % SLOTS) * self.n;
            self.s1[i] = self.node_y[y + half + i] / h - sb;
            self.s2[i] = self.node_y[y + i] / (h * h) - sa;
        }
        self.s1c.fill(0.0);
        self.s2c.fill(0.0);
    }

    /// Predict, evaluate and correct node `head + 1` at `t_new`; on convergence it becomes the
    /// new head. Returns the normalised error (0 without `tol`) and whether the corrector
    /// converged.
    fn pc_step<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t_new: f64,
        tol: Option<Tol>,
    ) -> Result<(f64, bool), IntegrateError> {
        let (half, h, nn) = (self.half, self.h, self.head);
        let h2 = h * h;
        let wp = nn - 8;
        let off = self.offsets(wp);
        for i in 0..half {
            let a_n = self.node_a[off[8] + i];
            let (s2, c2) = comp_add(self.s2[i], self.s2c[i], self.s1[i] + self.s1c[i] + 0.5 * a_n);
            self.s2n[i] = s2;
            self.s2cn[i] = c2;
            let (sa, sb) = self.sums(9, &off, i);
            self.yp[i] = h2 * (s2 + c2 + sa);
            self.yp[half + i] = h * (self.s1[i] + self.s1c[i] + 0.5 * a_n + sb);
        }
        eval(sys, &mut core.stats, t_new, &self.yp, &mut self.dydt);
        self.a_new.copy_from_slice(&self.dydt[half..]);
        let (a88, b88) = (self.coef.a[8][8], self.coef.b[8][8]);
        let (mut ps, mut vs) = self.scales(&self.yp);
        for m in 0..9 {
            let (p, v) = self.scales(self.y_of(wp + m));
            ps = ps.max(p);
            vs = vs.max(v);
        }
        let mut converged = false;
        let mut prev = f64::INFINITY;
        for _ in 0..MAX_CORRECTOR_ITERATIONS {
            for i in 0..half {
                let a_n = self.node_a[off[8] + i];
                let (s1, c1) = comp_add(self.s1[i], self.s1c[i], 0.5 * (a_n + self.a_new[i]));
                let (mut sa, mut sb) = (a88 * self.a_new[i], b88 * self.a_new[i]);
                for m in 0..8 {
                    let a = self.node_a[off[m + 1] + i];
                    sa += self.coef.a[8][m] * a;
                    sb += self.coef.b[8][m] * a;
                }
                self.yc[i] = h2 * (self.s2n[i] + self.s2cn[i] + sa);
                self.yc[half + i] = h * (s1 + c1 + sb);
            }
            eval(sys, &mut core.stats, t_new, &self.yc, &mut self.dydt);
            if !all_finite(&self.yc) || !all_finite(&self.dydt) {
                return Err(IntegrateError::NonFinite { t_s: t_new });
            }
            // The next correction moves the state by the newest weights times the change of
            // the newest acceleration; compare it with the size of the state over the window.
            let mut next: f64 = 0.0;
            for i in 0..half {
                let da = self.dydt[half + i] - self.a_new[i];
                next = next.max((h2 * a88 * da).abs() / ps).max((h * b88 * da).abs() / vs);
                self.a_new[i] = self.dydt[half + i];
            }
            // Converged, or stalled on round-off well below any truncation error.
            if next <= CONVERGED || (next <= PLATEAU && next >= 0.5 * prev) {
                converged = true;
                break;
            }
            prev = next;
        }
        if !converged {
            return Ok((0.0, false));
        }
        let err = match tol {
            Some(tol) => {
                let yn = self.y_of(nn);
                let (mr, mv) = (self.coef.milne_r, self.coef.milne_v);
                (0..half)
                    .map(|i| {
                        let er = tol.ratio(mr * (self.yc[i] - self.yp[i]), yn[i], self.yc[i]);
                        let ev =
                            tol.ratio(mv * (self.yc[half + i] - self.yp[half + i]), yn[half + i], self.yc[half + i]);
                        er.max(ev)
                    })
                    .fold(0.0, f64::max)
            }
            None => 0.0,
        };
        // Commit: the first sum with the final acceleration.
        for i in 0..half {
            let a_n = self.node_a[off[8] + i];
            let (s1, c1) = comp_add(self.s1[i], self.s1c[i], 0.5 * (a_n + self.a_new[i]));
            self.s1[i] = s1;
            self.s1c[i] = c1;
        }
        std::mem::swap(&mut self.s2, &mut self.s2n);
        std::mem::swap(&mut self.s2c, &mut self.s2cn);
        let (yc, an) = (std::mem::take(&mut self.yc), std::mem::take(&mut self.a_new));
        self.store(nn + 1, t_new, &yc, &an);
        (self.yc, self.a_new) = (yc, an);
        self.head = nn + 1;
        Ok((err, true))
    }

    /// Twice the step: the window becomes every other one of the last 17 nodes.
    fn double(&mut self) {
        let (n, half, nn) = (self.n, self.half, self.head);
        let mut times = [0.0; 9];
        for (m, t) in times.iter_mut().enumerate() {
            let idx = nn - 16 + 2 * m;
            *t = self.node_t[idx % SLOTS];
            let (sy, sa) = ((idx % SLOTS) * n, (idx % SLOTS) * half);
            self.regrid_y[m * n..(m + 1) * n].copy_from_slice(&self.node_y[sy..sy + n]);
            self.regrid_a[m * half..(m + 1) * half].copy_from_slice(&self.node_a[sa..sa + half]);
        }
        for (m, &t) in times.iter().enumerate() {
            let idx = nn - 8 + m;
            let (sy, sa) = ((idx % SLOTS) * n, (idx % SLOTS) * half);
            self.node_t[idx % SLOTS] = t;
            self.node_y[sy..sy + n].copy_from_slice(&self.regrid_y[m * n..(m + 1) * n]);
            self.node_a[sa..sa + half].copy_from_slice(&self.regrid_a[m * half..(m + 1) * half]);
        }
        self.h *= 2.0;
        self.h_mag *= 2.0;
        self.first = nn - 8;
        self.dense_base = nn;
        self.init_sums(nn, nn - 8);
    }

    /// The node polynomial about `dense_base` at `t`: positions by the double integral and
    /// velocities by the single integral of the 9-node acceleration interpolant.
    fn poly(&self, t: f64, out: &mut [f64]) {
        let base = self.dense_base;
        let w0 = self.first.max(base.saturating_sub(8));
        let p = (base - w0) as f64 - 4.0;
        let theta = (t - self.node_t[base % SLOTS]) / self.h;
        let mut nodes = [0.0; 9];
        for (m, x) in nodes.iter_mut().enumerate() {
            *x = m as f64 - 4.0 - p;
        }
        let mut w1 = [0.0; 9];
        let mut w2 = [0.0; 9];
        lagrange_integrals(&nodes, theta, &mut w1, &mut w2);
        let (half, h) = (self.half, self.h);
        let yb = self.y_of(base);
        let off = self.offsets(w0);
        for (c, o) in out.iter_mut().enumerate() {
            let i = c % half;
            let (s1, s2) = (0..9).fold((0.0, 0.0), |(s1, s2), m| {
                let a = self.node_a[off[m] + i];
                (s1 + w1[m] * a, s2 + w2[m] * a)
            });
            *o = if c < half { yb[i] + h * theta * yb[half + i] + h * h * s2 } else { yb[half + i] + h * s1 };
        }
    }

    pub(super) fn interpolate(&self, _core: &Core, t: f64, out: &mut [f64]) {
        self.poly(t, out);
    }

    pub(super) fn truncate(&mut self, core: &mut Core, t_new: f64) {
        let mut y = std::mem::take(&mut self.ytmp);
        self.poly(t_new, &mut y);
        core.replace_last(t_new, &y, None, None, Dense::Multistep);
        self.ytmp = y;
        self.restart_pending = true;
    }
}
