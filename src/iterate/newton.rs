//! The generalised Newton–Raphson iterator of the MATS paper: partials by first-order
//! differences of perturbed trajectories, a least-squares (minimum-norm) correction, the
//! partials kept while the error variance improves ("constant slope"), and recomputed at the
//! nominal when a correction does not improve it, so the iteration cannot diverge: it either
//! improves or, with fresh partials, halves its step.

use nalgebra::{DMatrix, DVector};

/// Relative singular-value cut-off of the least-squares solution.
const SVD_CUTOFF: f64 = 1e-12;
/// A correction must lower the squared error by this fraction to count as an improvement
/// (so an input the goals do not respond to stops the iteration instead of creeping).
const STALL_REL: f64 = 1e-9;
/// Step halvings tried with fresh partials before giving up.
const MAX_HALVINGS: u32 = 8;

/// Scaling and limits of one search variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Finite-difference perturbation (also the variable's scale), input unit.
    pub perturbation: f64,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Largest change per correction.
    pub max_step: f64,
}

/// Why one trajectory was flown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flown {
    /// The start, or an accepted correction (the new nominal).
    Nominal,
    /// A perturbed trajectory for the partials.
    Perturbed,
    /// A correction that did not improve the error and was discarded.
    Rejected,
}

/// One trajectory of the iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Why it was flown.
    pub kind: Flown,
    /// Search variables, input units.
    pub x: Vec<f64>,
    /// Residuals in tolerances: (value − goal) / tol.
    pub scaled_residuals: Vec<f64>,
}

/// The end of a Newton iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonResult {
    /// Best search variables found.
    pub x: Vec<f64>,
    /// Their scaled residuals.
    pub scaled_residuals: Vec<f64>,
    /// Whether every |scaled residual| ≤ 1.
    pub converged: bool,
    /// Every trajectory flown, in order.
    pub trials: Vec<Trial>,
    /// Each partials matrix computed (rows: goals, columns: variables, per unit of input).
    pub partials: Vec<DMatrix<f64>>,
}

fn norm2(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

fn converged(r: &[f64]) -> bool {
    r.iter().all(|x| x.abs() <= 1.0)
}

/// Solve `residual(x) = 0` to |residual| ≤ 1 (the residuals come scaled by their tolerances)
/// from `x0` within `max_trajectories` evaluations. `residual` flies one trajectory. `given`
/// partials (scaled residual per perturbation of each input, as the iterator forms them) take
/// the place of the first generation of perturbed trajectories; like kept partials they are
/// recomputed when a correction does not improve.
pub fn solve<E>(
    x0: &[f64],
    bounds: &[Bounds],
    max_trajectories: u32,
    given: Option<DMatrix<f64>>,
    mut residual: impl FnMut(&[f64]) -> Result<Vec<f64>, E>,
) -> Result<NewtonResult, E> {
    let n = x0.len();
    let mut trials = Vec::new();
    let mut partials = Vec::new();
    let mut fly = |x: &[f64], kind: Flown, trials: &mut Vec<Trial>| -> Result<Vec<f64>, E> {
        let r = residual(x)?;
        trials.push(Trial { kind, x: x.to_vec(), scaled_residuals: r.clone() });
        Ok(r)
    };
    let mut x = x0.to_vec();
    let mut r = fly(&x, Flown::Nominal, &mut trials)?;
    let m = r.len();
    // Partials in scaled variables u = x / perturbation: column j is r(x + h_j e_j) − r(x).
    let mut jac: Option<(DMatrix<f64>, bool)> = given.filter(|j| j.shape() == (m, n)).map(|j| (j, false));
    let budget_left = |trials: &Vec<Trial>| (trials.len() as u32) < max_trajectories;
    while !converged(&r) && budget_left(&trials) {
        let fresh = match &jac {
            Some((_, fresh)) => *fresh,
            None => {
                if trials.len() as u32 + n as u32 > max_trajectories {
                    break;
                }
                let mut j = DMatrix::zeros(m, n);
                for col in 0..n {
                    let mut xp = x.clone();
                    let h = bounds[col].perturbation;
                    xp[col] = if x[col] + h > bounds[col].max { x[col] - h } else { x[col] + h };
                    let sign = (xp[col] - x[col]).signum();
                    let rp = fly(&xp, Flown::Perturbed, &mut trials)?;
                    for row in 0..m {
                        j[(row, col)] = sign * (rp[row] - r[row]);
                    }
                }
                let per_unit = DMatrix::from_fn(m, n, |i, k| j[(i, k)] / bounds[k].perturbation);
                partials.push(per_unit);
                jac = Some((j, true));
                true
            }
        };
        let (j, _) = jac.as_ref().expect("partials computed above");
        let du = least_squares(j, &r);
        let mut dx: Vec<f64> = (0..n).map(|k| du[k] * bounds[k].perturbation).collect();
        let limit = (0..n)
            .map(|k| if dx[k].abs() > bounds[k].max_step { bounds[k].max_step / dx[k].abs() } else { 1.0 })
            .fold(1.0f64, f64::min);
        dx.iter_mut().for_each(|d| *d *= limit);
        let mut improved = false;
        for _ in 0..=MAX_HALVINGS {
            if !budget_left(&trials) {
                break;
            }
            let xt: Vec<f64> = (0..n).map(|k| (x[k] + dx[k]).clamp(bounds[k].min, bounds[k].max)).collect();
            let rt = fly(&xt, Flown::Rejected, &mut trials)?;
            if norm2(&rt) < norm2(&r) * (1.0 - STALL_REL) {
                if let Some(t) = trials.last_mut() {
                    t.kind = Flown::Nominal;
                }
                x = xt;
                r = rt;
                improved = true;
                break;
            }
            if !fresh {
                break;
            }
            dx.iter_mut().for_each(|d| *d *= 0.5);
        }
        match (improved, fresh) {
            (true, _) => {
                if let Some((_, f)) = jac.as_mut() {
                    *f = false;
                }
            }
            (false, false) => jac = None,
            (false, true) => break,
        }
    }
    let ok = converged(&r);
    Ok(NewtonResult { x, scaled_residuals: r, converged: ok, trials, partials })
}

/// Minimum-norm least-squares solution of `J du = −r` by the SVD pseudo-inverse.
fn least_squares(j: &DMatrix<f64>, r: &[f64]) -> DVector<f64> {
    let svd = j.clone().svd(true, true);
    let smax = svd.singular_values.iter().copied().fold(0.0, f64::max);
    let rhs = DVector::from_iterator(r.len(), r.iter().map(|x| -x));
    svd.solve(&rhs, SVD_CUTOFF * smax.max(f64::MIN_POSITIVE)).unwrap_or_else(|_| DVector::zeros(j.ncols()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(h: f64) -> Bounds {
        Bounds { perturbation: h, min: -1e9, max: 1e9, max_step: 1e9 }
    }

    /// x² = 2 and x·y = 3: the solution (√2, 3/√2) to the tolerance, in few trajectories.
    #[test]
    fn solves_square_nonlinear_system() {
        let tol = 1e-10;
        let res = solve(&[1.0, 1.0], &[b(1e-6), b(1e-6)], 60, None, |x: &[f64]| {
            Ok::<_, ()>(vec![(x[0] * x[0] - 2.0) / tol, (x[0] * x[1] - 3.0) / tol])
        })
        .unwrap();
        assert!(res.converged, "{res:?}");
        assert!((res.x[0] - 2f64.sqrt()).abs() < 1e-9 && (res.x[1] - 3.0 / 2f64.sqrt()).abs() < 1e-9, "{:?}", res.x);
        assert!(res.trials.len() < 40, "{} trajectories", res.trials.len());
    }

    /// One goal, two variables (under-determined): the minimum-norm correction from the start.
    #[test]
    fn under_determined_takes_minimum_norm_step() {
        let res = solve(&[0.0, 0.0], &[b(1e-3), b(1e-3)], 20, None, |x: &[f64]| {
            Ok::<_, ()>(vec![(x[0] + x[1] - 2.0) / 1e-9])
        })
        .unwrap();
        assert!(res.converged);
        assert!((res.x[0] - 1.0).abs() < 1e-6 && (res.x[1] - 1.0).abs() < 1e-6, "{:?}", res.x);
    }

    /// Bounds hold: a goal outside them is not met and the iteration stops, not diverges.
    #[test]
    fn respects_bounds_and_stops() {
        let bounds = [Bounds { perturbation: 1e-3, min: 0.0, max: 1.0, max_step: 0.25 }];
        let res = solve(&[0.5], &bounds, 30, None, |x: &[f64]| Ok::<_, ()>(vec![(x[0] - 3.0) / 1e-6])).unwrap();
        assert!(!res.converged);
        assert!(res.trials.iter().all(|t| (0.0..=1.0).contains(&t.x[0])));
        assert!((res.x[0] - 1.0).abs() < 1e-12, "{:?}", res.x);
    }
}
