//! Numerical integrators for the equations of motion, driven one accepted step at a time.
//!
//! The phase sequencer owns the loop: it calls [`Integrator::step`] with a time it must not pass,
//! looks at the new state, locates criteria crossings inside the last step with
//! [`Integrator::interpolate`] / [`Integrator::state_at`], and cuts the step back to the event
//! with [`Integrator::truncate_last_step`]. Six methods sit behind the one concrete type, each
//! with fixed or variable step:
//!
//! | method | order | fixed step: rhs calls/step | variable step: error estimate |
//! |---|---|---|---|
//! | improved Euler (Heun) | 2 | 2 | step doubling (Richardson), 5 calls/step |
//! | Runge–Kutta–Gill | 4 | 4 | step doubling (Richardson), 11 calls/step |
//! | Adams–Moulton PECE, RK–Gill starter | 4 | 2 | Milne's device, halve / double the step |
//! | Gauss–Jackson (Cowell, summed form), free flight only | 8 (measured 10–11) | 2–3 | Milne's device on corrector − predictor, halve / double |
//! | Runge–Kutta–Fehlberg 7(8) | 7 | 11 | embedded 8th-order solution, 13 calls/step |
//! | Dormand–Prince 5(4) | 5 | 6 | embedded 4th-order solution, 6 calls/step (FSAL) |
//!
//! **Error norm** (every variable-step method): a step is accepted when
//! `max_i |e_i| / (abs_tol + rel_tol · max(|y_i|, |y_new_i|)) ≤ 1`, where `e_i` is the method's
//! estimate of the local error that step committed in component `i` of the state it propagates.
//! It is a max norm, so the bound holds for every component; `abs_tol` is in the units of each
//! component (m and m/s alike for an orbit state), so let `rel_tol` dominate. The step size
//! controller is the standard one (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., 1993,
//! §II.4): `h_new = h · min(5, max(0.2, 0.9 · err^(−1/(k+1))))` with `err ∝ h^(k+1)`, and no growth
//! right after a rejection. The tolerance bounds the *local* error per step; the global error
//! is larger: it accumulates over the steps, and in orbit the along-track drift that velocity
//! errors cause amplifies it further.
//!
//! RKF7(8)'s error estimate 41/840·(k1 + k11 − k12 − k13) vanishes identically when the
//! right-hand side does not depend on the state (a pure quadrature, e.g. a thrusting vehicle in
//! field-free space): cap `max_step_s` or use Dormand–Prince there.
//!
//! RKF7(8) propagates the 7th-order solution (as Fehlberg intended), so its error estimate is
//! the actual local error of the propagated solution, not a bound of a less accurate one. In
//! double precision its useful range is wide: on a 1-day LEO its position error falls about 7×
//! per decade of `rel_tol` down to `rel_tol = 1e-17` (about 1e-6 m), and below that round-off
//! wins and the error stops falling while the step count explodes
//! (`tests::accuracy::val_rkf78_roundoff_floor`). About 1 mm over a day takes `rel_tol ≈ 3e-15`.
//! Gauss–Jackson's estimate (Milne's device on its ordinate formulas) is the truncation error of
//! each state, which the summed form does not accumulate step by step: it is conservative.
//!
//! Gauss–Jackson is named for its eighth differences; in the summed form the truncation errors
//! of successive windows cancel in the step increments, and its measured global order is 10 to
//! 11 (`tests::accuracy`). On a 1-day J2 LEO it reaches 0.3 mm with about 3600 rhs calls where
//! RKF7(8) needs about 25 000 for 0.9 mm (`benches/integrators.rs`).
//!
//! **Dense output** (for event location): one-step methods interpolate with Hermite
//! polynomials on the cached derivatives — quintic through three nodes (the point before
//! `t_prev`, or the midpoint of a doubled step), cubic on the first step after a start, which
//! is therefore less accurate; multistep methods use their own polynomials. A located event is
//! then made exact with [`Integrator::state_at`] / [`Integrator::truncate_last_step`], which
//! re-take the step for one-step methods.
//!
//! Multistep methods run on an equally spaced grid; with a variable step they halve it (and
//! restart) or double it (from every other node of their history), so their steps are
//! `initial_step_s · 2^k`. To land exactly on `t_limit` they evaluate
//! their own polynomial at the non-grid point (MATS's "extrapolation with the predictor to
//! intermediate non-normal points"), leaving the grid and its history untouched, so they never
//! evaluate the rhs past `t_limit` — except during the Gauss–Jackson start-up, which evaluates the
//! rhs up to 9 steps ahead of the start point whatever `t_limit` is.
//!
//! What this module is not: it knows nothing of phases, vehicles or frames; it does not locate
//! events (the sequencer does, with the dense output here); it does not integrate stiff
//! problems (all methods are explicit); Gauss–Jackson does not take states with non-position
//! components such as mass (free flight only).

mod adams;
mod gauss_jackson;
mod onestep;
mod poly;
mod tableau;
#[cfg(test)]
mod tests;
mod types;

pub use types::{IntegrateError, Method, Stats, StepControl, StepOutcome};

use adams::AdamsWork;
use gauss_jackson::GjWork;
use onestep::{RkKind, RkWork};

/// Right-hand side of the system `y' = f(t, y)`.
pub trait OdeSystem {
    /// Write `dy/dt` at time `t` (s since the mission's T = 0) and state `y` into `dydt`
    /// (both of the integrator's dimension). Must not allocate: it is called in the hot loop.
    /// A failure the model cannot express as a number should write NaN (the integrator then
    /// stops with [`IntegrateError::NonFinite`]) and keep the cause for the caller.
    ///
    /// For Gauss–Jackson the state is `[q (n/2 positions), q̇ (n/2 velocities)]` and only the
    /// second half of `dydt` (the accelerations) is used.
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);
}

/// The dense output that applies to the last step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Dense {
    /// No step yet: the state is constant.
    Point,
    /// Hermite interpolation through `(t_prev, y_prev, f_prev)`, `(t, y, f)` and, when
    /// `Core::aux_valid`, the auxiliary node.
    Hermite,
    /// The multistep engine's own polynomial.
    Multistep,
}

/// State shared by all methods: the last two accepted points and the Hermite auxiliary node.
struct Core {
    method: Method,
    control: StepControl,
    dim: usize,
    started: bool,
    t: f64,
    y: Vec<f64>,
    /// `f(t, y)` when `f_valid`.
    f: Vec<f64>,
    f_valid: bool,
    t_prev: f64,
    y_prev: Vec<f64>,
    /// `f(t_prev, y_prev)` when `f_prev_valid`.
    f_prev: Vec<f64>,
    f_prev_valid: bool,
    /// A third Hermite node: the point before `t_prev`, or the midpoint of a doubled step.
    t_aux: f64,
    y_aux: Vec<f64>,
    f_aux: Vec<f64>,
    aux_valid: bool,
    steps_since_start: u64,
    dense: Dense,
    last_step_s: f64,
    stats: Stats,
}

/// How the auxiliary Hermite node changes when a step is accepted.
enum Aux<'a> {
    /// The old `(t_prev, y_prev, f_prev)` becomes the auxiliary node.
    ShiftPrev,
    /// The midpoint of the step (step doubling).
    Mid(f64, &'a [f64], &'a [f64]),
    /// No auxiliary node (multistep polynomial dense output).
    Drop,
}

impl Core {
    /// Accept a step to `t_new`; `f_new` is `f(t_new, y_new)` when known.
    fn push_step(&mut self, t_new: f64, y_new: &[f64], f_new: Option<&[f64]>, aux: Aux<'_>, dense: Dense) {
        match aux {
            Aux::ShiftPrev => {
                self.aux_valid = self.steps_since_start > 0 && self.f_prev_valid && self.t_prev != self.t;
                if self.aux_valid {
                    self.t_aux = self.t_prev;
                    std::mem::swap(&mut self.y_aux, &mut self.y_prev);
                    std::mem::swap(&mut self.f_aux, &mut self.f_prev);
                }
            }
            Aux::Mid(tm, ym, fm) => {
                self.t_aux = tm;
                self.y_aux.copy_from_slice(ym);
                self.f_aux.copy_from_slice(fm);
                self.aux_valid = true;
            }
            Aux::Drop => self.aux_valid = false,
        }
        self.t_prev = self.t;
        std::mem::swap(&mut self.y_prev, &mut self.y);
        std::mem::swap(&mut self.f_prev, &mut self.f);
        self.f_prev_valid = self.f_valid;
        self.finish_step(t_new, y_new, f_new, dense);
        self.steps_since_start += 1;
        self.stats.accepted_steps += 1;
    }

    /// Replace the end of the last step (truncation); `t_prev` and `y_prev` stay.
    fn replace_last(
        &mut self,
        t_new: f64,
        y_new: &[f64],
        f_new: Option<&[f64]>,
        mid: Option<(f64, &[f64], &[f64])>,
        dense: Dense,
    ) {
        if let Some((tm, ym, fm)) = mid {
            self.t_aux = tm;
            self.y_aux.copy_from_slice(ym);
            self.f_aux.copy_from_slice(fm);
            self.aux_valid = true;
        } else if self.aux_valid && (self.t_aux - self.t_prev) * (self.t - self.t_prev) > 0.0 {
            // The old auxiliary node was the midpoint of the step being cut: it no longer applies.
            self.aux_valid = false;
        }
        self.finish_step(t_new, y_new, f_new, dense);
    }

    fn finish_step(&mut self, t_new: f64, y_new: &[f64], f_new: Option<&[f64]>, dense: Dense) {
        self.t = t_new;
        self.y.copy_from_slice(y_new);
        self.f_valid = f_new.is_some();
        if let Some(f) = f_new {
            self.f.copy_from_slice(f);
        }
        self.last_step_s = self.t - self.t_prev;
        self.dense = dense;
    }

    /// Evaluate the Hermite interpolant at `t` into `out`.
    fn hermite(&self, t: f64, out: &mut [f64]) {
        let h = self.t - self.t_prev;
        if h == 0.0 {
            let n = out.len();
            out.copy_from_slice(&self.y[..n]);
            return;
        }
        let s = t - self.t_prev;
        if self.aux_valid {
            let ts = [self.t_aux - self.t_prev, 0.0, h];
            for (i, o) in out.iter_mut().enumerate() {
                *o = poly::hermite3(
                    &ts,
                    [self.y_aux[i], self.y_prev[i], self.y[i]],
                    [self.f_aux[i], self.f_prev[i], self.f[i]],
                    s,
                );
            }
        } else {
            for (i, o) in out.iter_mut().enumerate() {
                *o = poly::hermite2(h, self.y_prev[i], self.y[i], self.f_prev[i], self.f[i], s);
            }
        }
    }
}

/// Evaluate the rhs, counting the call.
#[inline]
fn eval<S: OdeSystem>(sys: &mut S, stats: &mut Stats, t: f64, y: &[f64], dydt: &mut [f64]) {
    stats.rhs_evaluations += 1;
    sys.rhs(t, y, dydt);
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The step-size parameters both engines read from [`StepControl`].
#[derive(Debug, Clone, Copy)]
struct Tol {
    rel: f64,
    abs: f64,
}

impl Tol {
    /// `|e| / (abs + rel · max(|y0|, |y1|))` for one component.
    #[inline]
    fn ratio(&self, e: f64, y0: f64, y1: f64) -> f64 {
        e.abs() / (self.abs + self.rel * y0.abs().max(y1.abs()))
    }
}

enum Engine {
    OneStep(Box<RkWork>),
    Adams(Box<AdamsWork>),
    GaussJackson(Box<GjWork>),
}

/// A numerical integrator of one method and step control for states of a fixed dimension.
/// All buffers are allocated by [`Integrator::new`]; stepping does not allocate.
pub struct Integrator {
    core: Core,
    engine: Engine,
}

impl Integrator {
    /// Build an integrator for states of dimension `dim`, checking the step control (positive
    /// finite steps, `min ≤ initial ≤ max`, positive finite tolerances) and the dimension
    /// (≥ 1; even for Gauss–Jackson, whose state is `[q, q̇]`).
    pub fn new(method: Method, control: StepControl, dim: usize) -> Result<Self, IntegrateError> {
        validate(method, control, dim)?;
        let v = || vec![0.0; dim];
        let core = Core {
            method,
            control,
            dim,
            started: false,
            t: 0.0,
            y: v(),
            f: v(),
            f_valid: false,
            t_prev: 0.0,
            y_prev: v(),
            f_prev: v(),
            f_prev_valid: false,
            t_aux: 0.0,
            y_aux: v(),
            f_aux: v(),
            aux_valid: false,
            steps_since_start: 0,
            dense: Dense::Point,
            last_step_s: 0.0,
            stats: Stats::default(),
        };
        let engine = match method {
            Method::ImprovedEuler => Engine::OneStep(Box::new(RkWork::new(RkKind::Heun, dim))),
            Method::RungeKuttaGill => Engine::OneStep(Box::new(RkWork::new(RkKind::Gill, dim))),
            Method::Rkf78 => Engine::OneStep(Box::new(RkWork::new(RkKind::Embedded(&tableau::RKF78), dim))),
            Method::DormandPrince54 => Engine::OneStep(Box::new(RkWork::new(RkKind::Embedded(&tableau::DOPRI54), dim))),
            Method::AdamsMoulton4 => Engine::Adams(Box::new(AdamsWork::new(dim))),
            Method::GaussJackson8 => Engine::GaussJackson(Box::new(GjWork::new(dim))),
        };
        Ok(Integrator { core, engine })
    }

    /// (Re)start at `(t0, y0)`: evaluates `f(t0, y0)`, forgets the multistep history (rebuilt
    /// by the next `step`), and resets a variable step to `initial_step_s`.
    pub fn start<S: OdeSystem>(&mut self, sys: &mut S, t0: f64, y0: &[f64]) -> Result<(), IntegrateError> {
        let c = &mut self.core;
        if y0.len() != c.dim {
            return Err(IntegrateError::DimensionMismatch { expected: c.dim, got: y0.len() });
        }
        if !t0.is_finite() {
            return Err(IntegrateError::InvalidTime { t_s: t0 });
        }
        if !all_finite(y0) {
            return Err(IntegrateError::NonFinite { t_s: t0 });
        }
        // Not started until the start state and its derivative are known to be good.
        c.started = false;
        c.t = t0;
        c.y.copy_from_slice(y0);
        eval(sys, &mut c.stats, t0, &c.y, &mut c.f);
        if !all_finite(&c.f) {
            return Err(IntegrateError::NonFinite { t_s: t0 });
        }
        c.f_valid = true;
        c.t_prev = t0;
        c.y_prev.copy_from_slice(y0);
        c.f_prev.copy_from_slice(&c.f);
        c.f_prev_valid = true;
        c.aux_valid = false;
        c.steps_since_start = 0;
        c.dense = Dense::Point;
        c.last_step_s = 0.0;
        c.started = true;
        match &mut self.engine {
            Engine::OneStep(w) => w.reset(&c.control),
            Engine::Adams(w) => w.reset(&c.control),
            Engine::GaussJackson(w) => w.reset(&c.control),
        }
        Ok(())
    }

    /// Take one accepted step towards `t_limit` (either side of `t()`), never past it: the step
    /// that would pass it is shortened to land on it exactly. Returns at once, with
    /// `ReachedLimit` and no step, when `t() == t_limit`.
    pub fn step<S: OdeSystem>(&mut self, sys: &mut S, t_limit: f64) -> Result<StepOutcome, IntegrateError> {
        if !self.core.started {
            return Err(IntegrateError::NotStarted);
        }
        if !t_limit.is_finite() {
            return Err(IntegrateError::InvalidTime { t_s: t_limit });
        }
        if t_limit == self.core.t {
            return Ok(StepOutcome::ReachedLimit);
        }
        match &mut self.engine {
            Engine::OneStep(w) => w.step(&mut self.core, sys, t_limit)?,
            Engine::Adams(w) => w.step(&mut self.core, sys, t_limit)?,
            Engine::GaussJackson(w) => w.step(&mut self.core, sys, t_limit)?,
        }
        Ok(if self.core.t == t_limit { StepOutcome::ReachedLimit } else { StepOutcome::Stepped })
    }

    /// Time of the current (last accepted) point, s.
    pub fn t(&self) -> f64 {
        self.core.t
    }

    /// State at [`Integrator::t`].
    pub fn y(&self) -> &[f64] {
        &self.core.y
    }

    /// Time at the start of the last step, s (the start time before any step).
    pub fn t_prev(&self) -> f64 {
        self.core.t_prev
    }

    /// State at [`Integrator::t_prev`].
    pub fn y_prev(&self) -> &[f64] {
        &self.core.y_prev
    }

    /// Signed length of the last accepted step, s (negative when integrating backwards).
    pub fn last_step_s(&self) -> f64 {
        self.core.last_step_s
    }

    /// The method.
    pub fn method(&self) -> Method {
        self.core.method
    }

    /// The state dimension.
    pub fn dim(&self) -> usize {
        self.core.dim
    }

    /// Counters of steps and rhs calls.
    pub fn stats(&self) -> Stats {
        self.core.stats
    }

    /// Dense output on the last step `[t_prev, t]`, written into `out` (length `dim()`; only
    /// `min(out.len(), dim())` components are written). One-step methods use Hermite
    /// interpolation on the cached derivatives: quintic through three nodes (the point before
    /// `t_prev`, or the midpoint of a doubled step) or cubic on the first step after a start.
    /// Adams–Moulton uses its 4-point derivative polynomial and Gauss–Jackson its 9-point
    /// acceleration polynomial, integrated from the grid point. Outside the step it
    /// extrapolates (less accurately). Before the first step it returns the start state.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let n = out.len().min(self.core.dim);
        let out = &mut out[..n];
        let c = &self.core;
        match (c.dense, &self.engine) {
            (Dense::Point, _) => out.copy_from_slice(&c.y[..n]),
            (Dense::Hermite, _) => c.hermite(t, out),
            (Dense::Multistep, Engine::Adams(w)) => w.interpolate(c, t, out),
            (Dense::Multistep, Engine::GaussJackson(w)) => w.interpolate(c, t, out),
            (Dense::Multistep, Engine::OneStep(_)) => out.copy_from_slice(&c.y[..n]),
        }
    }

    /// The integrator's own state at `t` in the last step `[t_prev, t]`, without changing
    /// anything: one-step methods re-take the step from `(t_prev, y_prev)` with the shorter
    /// length (exactly what [`Integrator::truncate_last_step`] would give); multistep methods
    /// evaluate their polynomial.
    pub fn state_at<S: OdeSystem>(&mut self, sys: &mut S, t: f64, out: &mut [f64]) -> Result<(), IntegrateError> {
        self.check_in_last_step(t, out.len())?;
        match &mut self.engine {
            Engine::OneStep(w) => w.redo(&mut self.core, sys, t, out),
            Engine::Adams(w) => w.state_at(&mut self.core, sys, t, out),
            Engine::GaussJackson(w) => {
                w.interpolate(&self.core, t, out);
                Ok(())
            }
        }
    }

    /// Make the last step end at `t_new_end` in `[t_prev, t]`: one-step methods re-take it from
    /// `(t_prev, y_prev)` with the shorter length (exact, not interpolated); multistep methods
    /// take their polynomial's value and restart at the next `step`.
    pub fn truncate_last_step<S: OdeSystem>(&mut self, sys: &mut S, t_new_end: f64) -> Result<(), IntegrateError> {
        self.check_in_last_step(t_new_end, self.core.dim)?;
        if t_new_end == self.core.t {
            return Ok(());
        }
        match &mut self.engine {
            Engine::OneStep(w) => w.truncate(&mut self.core, sys, t_new_end),
            Engine::Adams(w) => w.truncate(&mut self.core, sys, t_new_end),
            Engine::GaussJackson(w) => {
                w.truncate(&mut self.core, t_new_end);
                Ok(())
            }
        }
    }

    fn check_in_last_step(&self, t: f64, len: usize) -> Result<(), IntegrateError> {
        let c = &self.core;
        if !c.started {
            return Err(IntegrateError::NotStarted);
        }
        if len != c.dim {
            return Err(IntegrateError::DimensionMismatch { expected: c.dim, got: len });
        }
        let (lo, hi) = if c.t_prev <= c.t { (c.t_prev, c.t) } else { (c.t, c.t_prev) };
        if !(t >= lo && t <= hi) {
            return Err(IntegrateError::OutsideLastStep { t_s: t, t_prev_s: c.t_prev, t_end_s: c.t });
        }
        Ok(())
    }
}

fn validate(method: Method, control: StepControl, dim: usize) -> Result<(), IntegrateError> {
    let pos = |x: f64| x.is_finite() && x > 0.0;
    match control {
        StepControl::Fixed { step_s } => {
            if !pos(step_s) {
                return Err(IntegrateError::InvalidStep { step_s });
            }
        }
        StepControl::Variable { initial_step_s, min_step_s, max_step_s, rel_tol, abs_tol } => {
            for s in [initial_step_s, min_step_s, max_step_s] {
                if !pos(s) {
                    return Err(IntegrateError::InvalidStep { step_s: s });
                }
            }
            if !(min_step_s <= initial_step_s && initial_step_s <= max_step_s) {
                return Err(IntegrateError::InvalidStepBounds { initial_step_s, min_step_s, max_step_s });
            }
            if !pos(rel_tol) || !pos(abs_tol) {
                return Err(IntegrateError::InvalidTolerance { rel_tol, abs_tol });
            }
        }
    }
    if dim == 0 {
        return Err(IntegrateError::InvalidDimension { method, dim, reason: "the state is empty" });
    }
    if method == Method::GaussJackson8 && !dim.is_multiple_of(2) {
        return Err(IntegrateError::InvalidDimension {
            method,
            dim,
            reason: "the state must be [q, q̇] with as many velocities as positions",
        });
    }
    Ok(())
}

/// Shared step-size logic: the trial step towards `t_limit` from `t` with magnitude `h_mag`,
/// shortened to land on `t_limit`. Returns `(h, landed)`.
fn clip_step(t: f64, t_limit: f64, h_mag: f64) -> (f64, bool) {
    let rem = t_limit - t;
    if rem.abs() <= h_mag * (1.0 + 1e-10) {
        (rem, true)
    } else {
        (h_mag.copysign(rem), false)
    }
}

/// Step-size factor of the standard controller for a normalised error `err` with `err ∝ h^(k+1)`.
fn controller_factor(err: f64, k: u32, after_reject: bool) -> f64 {
    const SAFETY: f64 = 0.9;
    const FAC_MIN: f64 = 0.2;
    const FAC_MAX: f64 = 5.0;
    let fac_max = if after_reject { 1.0 } else { FAC_MAX };
    if err == 0.0 {
        return fac_max;
    }
    (SAFETY * err.powf(-1.0 / f64::from(k + 1))).clamp(FAC_MIN, fac_max)
}

/// The `(rel, abs)` tolerances and `(min, max)` step of a variable control.
fn variable_params(control: &StepControl) -> Option<(Tol, f64, f64)> {
    match *control {
        StepControl::Fixed { .. } => None,
        StepControl::Variable { min_step_s, max_step_s, rel_tol, abs_tol, .. } => {
            Some((Tol { rel: rel_tol, abs: abs_tol }, min_step_s, max_step_s))
        }
    }
}

/// The step magnitude a (re)start uses.
fn initial_step(control: &StepControl) -> f64 {
    match *control {
        StepControl::Fixed { step_s } => step_s,
        StepControl::Variable { initial_step_s, .. } => initial_step_s,
    }
}
