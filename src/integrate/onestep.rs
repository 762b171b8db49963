//! One-step methods: improved Euler, Runge–Kutta–Gill (both with step doubling for the variable
//! step) and the embedded pairs RKF7(8) and DOPRI5(4).

use super::tableau::{Tableau, GILL_A, GILL_B, GILL_C, GILL_NODES};
use super::{
    all_finite, clip_step, controller_factor, eval, initial_step, variable_params, Aux, Core, Dense, IntegrateError,
    OdeSystem, Stats, StepControl, Tol,
};

/// Which one-step method.
#[derive(Clone, Copy)]
pub(super) enum RkKind {
    /// Improved Euler: K. Heun, "Neue Methode zur approximativen Integration der
    /// Differentialgleichungen einer unabhängigen Veränderlichen", Z. Math. Phys. 45, 23–38,
    /// 1900: `y₁ = y + h/2 (f(t, y) + f(t + h, y + h f(t, y)))`.
    Heun,
    /// Runge–Kutta–Gill, register form (see `tableau::GILL_A`).
    Gill,
    /// An embedded pair.
    Embedded(&'static Tableau),
}

impl RkKind {
    /// Order of the propagated solution.
    fn order(self) -> u32 {
        match self {
            RkKind::Heun => 2,
            RkKind::Gill => 4,
            RkKind::Embedded(t) => {
                if t.fsal {
                    5
                } else {
                    7
                }
            }
        }
    }

    /// The error estimate behaves as `h^(k+1)`.
    fn err_k(self) -> u32 {
        match self {
            RkKind::Heun | RkKind::Gill => self.order(),
            RkKind::Embedded(t) => t.err_k,
        }
    }

    /// Variable step by step doubling (Richardson) rather than an embedded estimate.
    fn doubles(self) -> bool {
        matches!(self, RkKind::Heun | RkKind::Gill)
    }
}

/// Work buffers and step-size state of a one-step method (also the Gill starter of the
/// multistep methods).
pub(super) struct RkWork {
    kind: RkKind,
    n: usize,
    /// Stage derivatives, `stages × n`.
    k: Vec<f64>,
    ytmp: Vec<f64>,
    /// End of the trial step and `f` there.
    pub(super) y1: Vec<f64>,
    pub(super) f1: Vec<f64>,
    /// Midpoint of a doubled step and `f` there.
    pub(super) ymid: Vec<f64>,
    pub(super) fmid: Vec<f64>,
    yfull: Vec<f64>,
    /// Gill's carry at the current point, at `t_prev`, at the end of the trial, and scratch.
    pub(super) q: Vec<f64>,
    q_prev: Vec<f64>,
    q1: Vec<f64>,
    qtmp: Vec<f64>,
    /// Magnitude of the next trial step, s.
    h_mag: f64,
}

impl RkWork {
    pub(super) fn new(kind: RkKind, n: usize) -> RkWork {
        let stages = match kind {
            RkKind::Heun | RkKind::Gill => 1,
            RkKind::Embedded(t) => t.stages,
        };
        let v = || vec![0.0; n];
        RkWork {
            kind,
            n,
            k: vec![0.0; stages * n],
            ytmp: v(),
            y1: v(),
            f1: v(),
            ymid: v(),
            fmid: v(),
            yfull: v(),
            q: v(),
            q_prev: v(),
            q1: v(),
            qtmp: v(),
            h_mag: 0.0,
        }
    }

    pub(super) fn reset(&mut self, control: &StepControl) {
        self.h_mag = initial_step(control);
        self.q.fill(0.0);
        self.q_prev.fill(0.0);
    }

    /// Trial step of `h` from `(t, y, f)` with Gill carry `q`: writes `y1`, `f1` (when `need_f`),
    /// `q1`, and for `doubled` steps `ymid`, `fmid`. Returns the normalised error when `tol` is
    /// given, else 0.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn trial<S: OdeSystem>(
        &mut self,
        sys: &mut S,
        st: &mut Stats,
        t: f64,
        y: &[f64],
        f: &[f64],
        q: &[f64],
        h: f64,
        tol: Option<Tol>,
        doubled: bool,
        need_f: bool,
    ) -> f64 {
        self.q1.copy_from_slice(q);
        match self.kind {
            RkKind::Embedded(tab) => {
                let err = erk(sys, st, tab, t, y, f, h, &mut self.k, &mut self.ytmp, &mut self.y1, tol, need_f);
                if need_f {
                    if tab.fsal {
                        self.f1.copy_from_slice(&self.k[(tab.stages - 1) * self.n..]);
                    } else {
                        eval(sys, st, t + h, &self.y1, &mut self.f1);
                    }
                }
                err
            }
            RkKind::Heun | RkKind::Gill if doubled => {
                let hh = 0.5 * h;
                let tm = t + hh;
                if tol.is_some() {
                    self.qtmp.copy_from_slice(q);
                    basic(self.kind, sys, st, t, y, f, h, &mut self.qtmp, &mut self.k, &mut self.yfull);
                }
                basic(self.kind, sys, st, t, y, f, hh, &mut self.q1, &mut self.k, &mut self.ymid);
                eval(sys, st, tm, &self.ymid, &mut self.fmid);
                basic(self.kind, sys, st, tm, &self.ymid, &self.fmid, hh, &mut self.q1, &mut self.k, &mut self.y1);
                if need_f {
                    eval(sys, st, t + h, &self.y1, &mut self.f1);
                }
                match tol {
                    // Richardson: the two half steps err by (y_half − y_full)/(2^p − 1).
                    Some(tol) => {
                        let scale = 1.0 / (f64::from(1u32 << self.kind.order()) - 1.0);
                        (0..self.n)
                            .map(|i| tol.ratio((self.y1[i] - self.yfull[i]) * scale, y[i], self.y1[i]))
                            .fold(0.0, f64::max)
                    }
                    None => 0.0,
                }
            }
            RkKind::Heun | RkKind::Gill => {
                basic(self.kind, sys, st, t, y, f, h, &mut self.q1, &mut self.k, &mut self.y1);
                if need_f {
                    eval(sys, st, t + h, &self.y1, &mut self.f1);
                }
                0.0
            }
        }
    }

    /// Make the trial's Gill carry the current one.
    pub(super) fn commit_carry(&mut self) {
        std::mem::swap(&mut self.q_prev, &mut self.q);
        std::mem::swap(&mut self.q, &mut self.q1);
    }

    /// One accepted step (one-step methods).
    pub(super) fn step<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t_limit: f64,
    ) -> Result<(), IntegrateError> {
        let var = variable_params(&core.control);
        let doubled = var.is_some() && self.kind.doubles();
        let mut rejected = false;
        loop {
            let (h, landed) = clip_step(core.t, t_limit, self.h_mag);
            let q = std::mem::take(&mut self.q);
            let err =
                self.trial(sys, &mut core.stats, core.t, &core.y, &core.f, &q, h, var.map(|v| v.0), doubled, true);
            self.q = q;
            if !(err.is_finite() && all_finite(&self.y1) && all_finite(&self.f1)) {
                return Err(IntegrateError::NonFinite { t_s: core.t + h });
            }
            if let Some((_, h_min, h_max)) = var {
                if err > 1.0 {
                    core.stats.rejected_steps += 1;
                    let next = h.abs() * controller_factor(err, self.kind.err_k(), true);
                    if h.abs() <= h_min {
                        return Err(IntegrateError::StepBelowMinimum { step_s: next, min_step_s: h_min, t_s: core.t });
                    }
                    self.h_mag = next.max(h_min);
                    rejected = true;
                    continue;
                }
                let mut next = h.abs() * controller_factor(err, self.kind.err_k(), rejected);
                if landed {
                    // A step cut short to land says nothing against the step proposed before.
                    next = next.max(self.h_mag);
                }
                self.h_mag = next.clamp(h_min, h_max);
            }
            let t_new = if landed { t_limit } else { core.t + h };
            self.commit_carry();
            let aux = if doubled { Aux::Mid(core.t + 0.5 * h, &self.ymid, &self.fmid) } else { Aux::ShiftPrev };
            core.push_step(t_new, &self.y1, Some(&self.f1), aux, Dense::Hermite);
            return Ok(());
        }
    }

    /// Re-take the last step from `(t_prev, y_prev)` to `t` into `y1` (and `f1` when `need_f`),
    /// with the same structure as the accepted one; returns whether it was doubled.
    fn retake<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t: f64,
        need_f: bool,
    ) -> Result<bool, IntegrateError> {
        let doubled = variable_params(&core.control).is_some() && self.kind.doubles();
        let h = t - core.t_prev;
        let q = std::mem::take(&mut self.q_prev);
        self.trial(sys, &mut core.stats, core.t_prev, &core.y_prev, &core.f_prev, &q, h, None, doubled, need_f);
        self.q_prev = q;
        if !all_finite(&self.y1) || (need_f && !all_finite(&self.f1)) {
            return Err(IntegrateError::NonFinite { t_s: t });
        }
        Ok(doubled)
    }

    /// The exact state at `t` in the last step, leaving the integrator as it is.
    pub(super) fn redo<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t: f64,
        out: &mut [f64],
    ) -> Result<(), IntegrateError> {
        if t == core.t_prev {
            out.copy_from_slice(&core.y_prev);
            return Ok(());
        }
        if t == core.t {
            out.copy_from_slice(&core.y);
            return Ok(());
        }
        self.retake(core, sys, t, false)?;
        out.copy_from_slice(&self.y1);
        Ok(())
    }

    /// Cut the last step to end at `t_new` (re-taken, not interpolated).
    pub(super) fn truncate<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t_new: f64,
    ) -> Result<(), IntegrateError> {
        if t_new == core.t_prev {
            self.y1.copy_from_slice(&core.y_prev);
            self.f1.copy_from_slice(&core.f_prev);
            self.q.copy_from_slice(&self.q_prev);
            core.replace_last(t_new, &self.y1, Some(&self.f1), None, core.dense);
            return Ok(());
        }
        let doubled = self.retake(core, sys, t_new, true)?;
        std::mem::swap(&mut self.q, &mut self.q1);
        let mid = if doubled { Some((0.5 * (core.t_prev + t_new), &self.ymid[..], &self.fmid[..])) } else { None };
        core.replace_last(t_new, &self.y1, Some(&self.f1), mid, core.dense);
        Ok(())
    }
}

/// One step of Heun's or Gill's method from `(t, y)` with `f = f(t, y)`, into `out`
/// (`q` is Gill's carry, updated; unused by Heun). `k` holds one derivative.
#[allow(clippy::too_many_arguments)]
fn basic<S: OdeSystem>(
    kind: RkKind,
    sys: &mut S,
    st: &mut Stats,
    t: f64,
    y: &[f64],
    f: &[f64],
    h: f64,
    q: &mut [f64],
    k: &mut [f64],
    out: &mut [f64],
) {
    let n = y.len();
    let k = &mut k[..n];
    match kind {
        RkKind::Heun => {
            for i in 0..n {
                out[i] = y[i] + h * f[i];
            }
            eval(sys, st, t + h, out, k);
            for i in 0..n {
                out[i] = y[i] + 0.5 * h * (f[i] + k[i]);
            }
        }
        _ => {
            out.copy_from_slice(y);
            for j in 0..4 {
                let kj: &[f64] = if j == 0 {
                    f
                } else {
                    eval(sys, st, t + GILL_NODES[j] * h, out, k);
                    k
                };
                for i in 0..n {
                    let hk = h * kj[i];
                    let r = GILL_A[j] * (hk - GILL_B[j] * q[i]);
                    let y_old = out[i];
                    out[i] = y_old + r;
                    // The increment actually stored, so q also carries the rounding of y.
                    let r_stored = out[i] - y_old;
                    q[i] += 3.0 * r_stored - GILL_C[j] * hk;
                }
            }
        }
    }
}

/// One step of an embedded pair from `(t, y)` with `f = f(t, y)`: the propagated solution into
/// `out`; the normalised error when `tol` is given. With `need_f` and FSAL, the last stage
/// (`f(t + h, out)`) is left in `k`.
#[allow(clippy::too_many_arguments)]
fn erk<S: OdeSystem>(
    sys: &mut S,
    st: &mut Stats,
    tab: &Tableau,
    t: f64,
    y: &[f64],
    f: &[f64],
    h: f64,
    k: &mut [f64],
    ytmp: &mut [f64],
    out: &mut [f64],
    tol: Option<Tol>,
    need_f: bool,
) -> f64 {
    let n = y.len();
    k[..n].copy_from_slice(f);
    let stages = if tol.is_some() || tab.fsal { tab.stages } else { tab.stages_fixed };
    for s in 1..stages {
        // `out` serves as the accumulator of Σ a_sj k_j until the solution is formed.
        combine(tab.a[s], k, out);
        for i in 0..n {
            ytmp[i] = y[i] + h * out[i];
        }
        if tab.fsal && s == stages - 1 {
            // The last row of a is b: this stage point is the new solution.
            out.copy_from_slice(ytmp);
            if !need_f && tol.is_none() {
                return 0.0;
            }
        }
        let (_, rest) = k.split_at_mut(s * n);
        eval(sys, st, t + tab.c[s] * h, ytmp, &mut rest[..n]);
    }
    if !tab.fsal {
        combine(tab.b, k, out);
        for i in 0..n {
            out[i] = y[i] + h * out[i];
        }
    }
    let Some(tol) = tol else { return 0.0 };
    combine(tab.e, k, ytmp);
    let mut err: f64 = 0.0;
    for i in 0..n {
        err = err.max(tol.ratio(h * ytmp[i], y[i], out[i]));
    }
    err
}

/// `acc = Σ_j w_j k_j` over the nonzero weights, component by component in the order of `j`.
/// Orbit states (6 components) take a fixed-size path the compiler unrolls.
#[inline]
fn combine(w: &[f64], k: &[f64], acc: &mut [f64]) {
    if let Ok(acc6) = <&mut [f64; 6]>::try_from(&mut *acc) {
        combine_fixed(w, k, acc6);
        return;
    }
    let n = acc.len();
    acc.fill(0.0);
    for (j, &wj) in w.iter().enumerate() {
        if wj != 0.0 {
            for (a, kv) in acc.iter_mut().zip(&k[j * n..(j + 1) * n]) {
                *a += wj * kv;
            }
        }
    }
}

#[inline]
fn combine_fixed<const N: usize>(w: &[f64], k: &[f64], acc: &mut [f64; N]) {
    let mut sum = [0.0; N];
    for (&wj, kj) in w.iter().zip(k.chunks_exact(N)) {
        if wj != 0.0 {
            for i in 0..N {
                sum[i] += wj * kj[i];
            }
        }
    }
    *acc = sum;
}
