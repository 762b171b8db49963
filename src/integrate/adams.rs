//! Adams–Bashforth–Moulton 4th-order predictor–corrector (PECE) with a Runge–Kutta–Gill
//! starter, fixed or variable step (Milne's device, halving by restart, doubling from the
//! history).
//!
//! Coefficients (F. Bashforth and J. C. Adams, *An attempt to test the theories of capillary
//! action*, Cambridge 1883; F. R. Moulton, *New methods in exterior ballistics*, Chicago 1926;
//! as tabulated in Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §III.1):
//! predictor `y_{n+1} = y_n + h/24 (55 f_n − 59 f_{n−1} + 37 f_{n−2} − 9 f_{n−3})`,
//! corrector `y_{n+1} = y_n + h/24 (9 f_{n+1} + 19 f_n − 5 f_{n−1} + f_{n−2})`.
//! Their error constants are 251/720 and −19/720, so the corrector's local error is
//! `−19/270 (y_c − y_p)` (Milne's device; J. D. Lambert, *Numerical Methods for Ordinary
//! Differential Systems*, Wiley 1991, §4.3).

use super::onestep::{RkKind, RkWork};
use super::poly::lagrange_integrals;
use super::{
    all_finite, clip_step, eval, initial_step, variable_params, Aux, Core, Dense, IntegrateError, OdeSystem,
    StepControl,
};

/// History slots: 7 nodes let the step double by taking every other one.
const SLOTS: usize = 7;
/// Predictor weights (× 1/24) on `f_n, f_{n−1}, f_{n−2}, f_{n−3}`.
const AB4: [f64; 4] = [55.0 / 24.0, -59.0 / 24.0, 37.0 / 24.0, -9.0 / 24.0];
/// Corrector weights (× 1/24) on `f_{n+1}, f_n, f_{n−1}, f_{n−2}`.
const AM4: [f64; 4] = [9.0 / 24.0, 19.0 / 24.0, -5.0 / 24.0, 1.0 / 24.0];
/// Milne's factor `19/270`.
const MILNE: f64 = 19.0 / 270.0;
/// Grid points closer than this fraction of a step to `t_limit` are moved onto it.
const SNAP: f64 = 1e-9;

pub(super) struct AdamsWork {
    rk: RkWork,
    n: usize,
    /// Signed grid step (0 before the first restart).
    h: f64,
    h_mag: f64,
    f_hist: Vec<f64>,
    t_hist: [f64; SLOTS],
    head: usize,
    /// Equally spaced nodes ending at `head`.
    count: usize,
    y_head: Vec<f64>,
    yp: Vec<f64>,
    fp: Vec<f64>,
    yc: Vec<f64>,
    fc: Vec<f64>,
    restart_pending: bool,
    /// The last step was a Gill starter step (Hermite dense output, exact truncation).
    last_starter: bool,
}

impl AdamsWork {
    pub(super) fn new(n: usize) -> AdamsWork {
        let v = || vec![0.0; n];
        AdamsWork {
            rk: RkWork::new(RkKind::Gill, n),
            n,
            h: 0.0,
            h_mag: 0.0,
            f_hist: vec![0.0; SLOTS * n],
            t_hist: [0.0; SLOTS],
            head: 0,
            count: 0,
            y_head: v(),
            yp: v(),
            fp: v(),
            yc: v(),
            fc: v(),
            restart_pending: true,
            last_starter: false,
        }
    }

    pub(super) fn reset(&mut self, control: &StepControl) {
        self.rk.reset(control);
        self.h_mag = initial_step(control);
        self.h = 0.0;
        self.restart_pending = true;
        self.last_starter = false;
    }

    fn slot(&self, back: usize) -> usize {
        (self.head + SLOTS - back) % SLOTS
    }

    fn f_at(&self, back: usize) -> &[f64] {
        let s = self.slot(back) * self.n;
        &self.f_hist[s..s + self.n]
    }

    /// Rebuild the history from the current point, going in direction `dir`.
    fn restart<S: OdeSystem>(&mut self, core: &mut Core, sys: &mut S, dir: f64) -> Result<(), IntegrateError> {
        if !core.f_valid {
            eval(sys, &mut core.stats, core.t, &core.y, &mut core.f);
            if !all_finite(&core.f) {
                return Err(IntegrateError::NonFinite { t_s: core.t });
            }
            core.f_valid = true;
        }
        if core.dense == Dense::Multistep {
            // The history the last step's polynomial came from is about to be replaced.
            core.dense = Dense::Point;
        }
        self.h = self.h_mag.copysign(dir);
        self.head = 0;
        self.count = 1;
        self.t_hist[0] = core.t;
        self.f_hist[..self.n].copy_from_slice(&core.f);
        self.y_head.copy_from_slice(&core.y);
        self.rk.q.fill(0.0);
        self.restart_pending = false;
        core.stats.restarts += 1;
        Ok(())
    }

    fn push_node(&mut self, t: f64, y: &[f64], f: &[f64]) {
        self.head = (self.head + 1) % SLOTS;
        self.t_hist[self.head] = t;
        let s = self.head * self.n;
        self.f_hist[s..s + self.n].copy_from_slice(f);
        self.y_head.copy_from_slice(y);
        self.count = (self.count + 1).min(SLOTS);
    }

    /// Halve the step after a rejection (error below the minimum step).
    fn halve(&mut self, core: &Core, h_min: f64) -> Result<(), IntegrateError> {
        let next = 0.5 * self.h_mag;
        if next < h_min {
            return Err(IntegrateError::StepBelowMinimum { step_s: next, min_step_s: h_min, t_s: core.t });
        }
        self.h_mag = next;
        Ok(())
    }

    pub(super) fn step<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t_limit: f64,
    ) -> Result<(), IntegrateError> {
        let dir = (t_limit - core.t).signum();
        let var = variable_params(&core.control);
        if self.restart_pending || self.h * dir <= 0.0 {
            self.restart(core, sys, dir)?;
        }
        loop {
            if self.count < 4 {
                if self.starter_step(core, sys, t_limit)? {
                    return Ok(());
                }
                continue;
            }
            let t_head = self.t_hist[self.head];
            let theta_limit = (t_limit - t_head) / self.h;
            if theta_limit < 1.0 - SNAP {
                // Land on t_limit with the predictor polynomial; the grid stays as it is.
                let mut y = std::mem::take(&mut self.yp);
                self.poly(theta_limit, &mut y);
                core.push_step(t_limit, &y, None, Aux::Drop, Dense::Multistep);
                self.yp = y;
                self.last_starter = false;
                return Ok(());
            }
            let t_new = if theta_limit <= 1.0 + SNAP { t_limit } else { t_head + self.h };
            let h = self.h;
            for i in 0..self.n {
                let p: f64 = (0..4).map(|m| AB4[m] * self.f_at(m)[i]).sum();
                self.yp[i] = self.y_head[i] + h * p;
            }
            eval(sys, &mut core.stats, t_new, &self.yp, &mut self.fp);
            for i in 0..self.n {
                let c = AM4[0] * self.fp[i] + (1..4).map(|m| AM4[m] * self.f_at(m - 1)[i]).sum::<f64>();
                self.yc[i] = self.y_head[i] + h * c;
            }
            eval(sys, &mut core.stats, t_new, &self.yc, &mut self.fc);
            if !all_finite(&self.yc) || !all_finite(&self.fc) {
                return Err(IntegrateError::NonFinite { t_s: t_new });
            }
            let mut double = false;
            if let Some((tol, h_min, h_max)) = var {
                let err = (0..self.n)
                    .map(|i| tol.ratio(MILNE * (self.yc[i] - self.yp[i]), self.y_head[i], self.yc[i]))
                    .fold(0.0, f64::max);
                if err > 1.0 {
                    core.stats.rejected_steps += 1;
                    self.halve(core, h_min)?;
                    self.restart(core, sys, dir)?;
                    continue;
                }
                // Doubling multiplies a 5th-power local error by 32: double when that stays
                // below half the tolerance and every other node of the history is there.
                double = err < 1.0 / 64.0 && self.count == SLOTS && 2.0 * self.h_mag <= h_max;
            }
            let (yc, fc) = (std::mem::take(&mut self.yc), std::mem::take(&mut self.fc));
            self.push_node(t_new, &yc, &fc);
            core.push_step(t_new, &yc, Some(&fc), Aux::Drop, Dense::Multistep);
            (self.yc, self.fc) = (yc, fc);
            self.last_starter = false;
            if double {
                self.double();
            }
            return Ok(());
        }
    }

    /// One Gill starter step from the head (which is the current point). Returns false when it
    /// was rejected (the history then restarts with half the step).
    fn starter_step<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t_limit: f64,
    ) -> Result<bool, IntegrateError> {
        let var = variable_params(&core.control);
        let doubled = var.is_some();
        let (h, landed) = clip_step(core.t, t_limit, self.h_mag);
        let q = std::mem::take(&mut self.rk.q);
        let err = self.rk.trial(sys, &mut core.stats, core.t, &core.y, &core.f, &q, h, var.map(|v| v.0), doubled, true);
        self.rk.q = q;
        if !(err.is_finite() && all_finite(&self.rk.y1) && all_finite(&self.rk.f1)) {
            return Err(IntegrateError::NonFinite { t_s: core.t + h });
        }
        if let Some((_, h_min, _)) = var {
            if err > 1.0 {
                core.stats.rejected_steps += 1;
                self.halve(core, h_min)?;
                self.restart(core, sys, h.signum())?;
                return Ok(false);
            }
        }
        let t_new = if landed { t_limit } else { core.t + h };
        self.rk.commit_carry();
        let y1 = std::mem::take(&mut self.rk.y1);
        let f1 = std::mem::take(&mut self.rk.f1);
        let aux = if doubled { Aux::Mid(core.t + 0.5 * h, &self.rk.ymid, &self.rk.fmid) } else { Aux::ShiftPrev };
        core.push_step(t_new, &y1, Some(&f1), aux, Dense::Hermite);
        if landed && (h.abs() - self.h_mag).abs() > SNAP * self.h_mag {
            // A shortened step breaks the spacing: start again from here next time.
            self.restart_pending = true;
        } else {
            self.push_node(t_new, &y1, &f1);
        }
        self.rk.y1 = y1;
        self.rk.f1 = f1;
        self.last_starter = true;
        Ok(true)
    }

    /// Keep every other node: the history at twice the step.
    fn double(&mut self) {
        for (to, from) in [(1, 2), (2, 4), (3, 6)] {
            let (st, sf) = (self.slot(to), self.slot(from));
            self.t_hist[st] = self.t_hist[sf];
            self.f_hist.copy_within(sf * self.n..(sf + 1) * self.n, st * self.n);
        }
        self.count = 4;
        self.h *= 2.0;
        self.h_mag *= 2.0;
    }

    /// `y(t_head + θ h)` from the derivative polynomial through the last four nodes.
    fn poly(&self, theta: f64, out: &mut [f64]) {
        let mut w1 = [0.0; 4];
        let mut w2 = [0.0; 4];
        lagrange_integrals(&[0.0, -1.0, -2.0, -3.0], theta, &mut w1, &mut w2);
        for (i, o) in out.iter_mut().enumerate() {
            let s: f64 = (0..4).map(|m| w1[m] * self.f_at(m)[i]).sum();
            *o = self.y_head[i] + self.h * s;
        }
    }

    pub(super) fn interpolate(&self, _core: &Core, t: f64, out: &mut [f64]) {
        self.poly((t - self.t_hist[self.head]) / self.h, out);
    }

    pub(super) fn state_at<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t: f64,
        out: &mut [f64],
    ) -> Result<(), IntegrateError> {
        if self.last_starter {
            self.rk.redo(core, sys, t, out)
        } else {
            self.interpolate(core, t, out);
            Ok(())
        }
    }

    pub(super) fn truncate<S: OdeSystem>(
        &mut self,
        core: &mut Core,
        sys: &mut S,
        t_new: f64,
    ) -> Result<(), IntegrateError> {
        if self.last_starter {
            self.rk.truncate(core, sys, t_new)?;
        } else {
            let mut y = std::mem::take(&mut self.yp);
            self.interpolate(core, t_new, &mut y);
            core.replace_last(t_new, &y, None, None, Dense::Multistep);
            self.yp = y;
        }
        self.restart_pending = true;
        Ok(())
    }
}
