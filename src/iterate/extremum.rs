//! The extremum search of the MATS paper: maximise (or minimise) a function of one search
//! variable by quadratic interpolation through three trajectories, evaluating the vertex,
//! until the function changes by less than the tolerance from the best previous value.

use super::newton::Bounds;

/// Steps taken outward while looking for a bracket (each twice the last).
const MAX_EXPANSIONS: u32 = 30;

/// The end of an extremum search.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtremumResult {
    /// Search variable at the best value found.
    pub x: f64,
    /// The function there (in the caller's sense, not negated).
    pub value: f64,
    /// Whether the tolerance was met.
    pub converged: bool,
    /// Every trajectory flown: (x, function value).
    pub trials: Vec<(f64, f64)>,
}

/// Search for the extremum of `f` from `x0`; `maximize` chooses the sense. Converged when the
/// vertex's value differs from the best previous value by less than `tol`.
pub fn search<E>(
    x0: f64,
    bounds: &Bounds,
    maximize: bool,
    tol: f64,
    max_trajectories: u32,
    mut f: impl FnMut(f64) -> Result<f64, E>,
) -> Result<ExtremumResult, E> {
    let sign = if maximize { 1.0 } else { -1.0 };
    let mut trials: Vec<(f64, f64)> = Vec::new();
    let mut g = |x: f64, trials: &mut Vec<(f64, f64)>| -> Result<f64, E> {
        let v = f(x)?;
        trials.push((x, v));
        Ok(sign * v)
    };
    let clamp = |x: f64| x.clamp(bounds.min, bounds.max);
    let done = |trials: &Vec<(f64, f64)>, x: f64, converged: bool| {
        let value = trials.iter().find(|t| t.0 == x).map_or(f64::NAN, |t| t.1);
        ExtremumResult { x, value, converged, trials: trials.clone() }
    };
    // Bracket: (a, ga) < (b, gb) > (c, gc) with a, b, c in order of search direction.
    let mut h = bounds.perturbation;
    let (mut a, mut b) = (x0, clamp(x0 + h));
    let (mut ga, mut gb) = (g(a, &mut trials)?, g(b, &mut trials)?);
    if gb < ga {
        (a, b, ga, gb) = (b, a, gb, ga);
        h = -h;
    }
    let mut c = clamp(b + h);
    let mut gc = g(c, &mut trials)?;
    let mut expansions = 0;
    while gc >= gb {
        if expansions >= MAX_EXPANSIONS || c == b || trials.len() as u32 >= max_trajectories {
            return Ok(done(&trials, c, false));
        }
        h = (2.0 * h).clamp(-bounds.max_step, bounds.max_step);
        (a, ga, b, gb) = (b, gb, c, gc);
        c = clamp(b + h);
        gc = g(c, &mut trials)?;
        expansions += 1;
    }
    let mut pts = [(a, ga), (b, gb), (c, gc)];
    pts.sort_by(|p, q| p.0.total_cmp(&q.0));
    while (trials.len() as u32) < max_trajectories {
        let [(x1, g1), (x2, g2), (x3, g3)] = pts;
        let num = (x2 - x1).powi(2) * (g2 - g3) - (x2 - x3).powi(2) * (g2 - g1);
        let den = (x2 - x1) * (g2 - g3) - (x2 - x3) * (g2 - g1);
        if den == 0.0 {
            return Ok(done(&trials, x2, true));
        }
        let xv = (x2 - 0.5 * num / den).clamp(x1, x3);
        if xv == x2 {
            return Ok(done(&trials, x2, true));
        }
        let gv = g(xv, &mut trials)?;
        if (gv - g2).abs() < tol {
            let best = if gv > g2 { xv } else { x2 };
            return Ok(done(&trials, best, true));
        }
        pts = match (xv > x2, gv > g2) {
            (true, true) => [(x2, g2), (xv, gv), (x3, g3)],
            (true, false) => [(x1, g1), (x2, g2), (xv, gv)],
            (false, true) => [(x1, g1), (xv, gv), (x2, g2)],
            (false, false) => [(xv, gv), (x2, g2), (x3, g3)],
        };
    }
    Ok(done(&trials, pts[1].0, false))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The maximum of sin on [0, π] is at π/2; the minimum of (x − 3)⁴ + x at x = 3 − (1/4)^(1/3).
    #[test]
    fn finds_smooth_extrema() {
        let b = Bounds { perturbation: 0.1, min: -10.0, max: 10.0, max_step: 1.0 };
        let r = search(0.3, &b, true, 1e-14, 50, |x| Ok::<_, ()>(x.sin())).unwrap();
        assert!(r.converged && (r.x - std::f64::consts::FRAC_PI_2).abs() < 1e-6, "{r:?}");
        let r = search(0.0, &b, false, 1e-14, 80, |x| Ok::<_, ()>((x - 3.0).powi(4) + x)).unwrap();
        let want = 3.0 - 0.25f64.cbrt();
        assert!(r.converged && (r.x - want).abs() < 1e-3, "{} vs {want}: {r:?}", r.x);
    }
}
