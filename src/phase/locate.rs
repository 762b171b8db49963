//! Root finding for criteria crossings: the Illinois variant of regula falsi on a bracket,
//! which converges superlinearly and never leaves the bracket.

/// Find t in [a, b] where `g(t)` = 0, given g(a) = `ga` and g(b) = `gb` of opposite signs (or
/// `gb` = 0). Returns the bracket end on the far side of the root (the first instant at which
/// the criterion is satisfied) once the bracket is narrower than `tol`.
pub fn illinois<E>(
    mut a: f64,
    mut ga: f64,
    mut b: f64,
    mut gb: f64,
    tol: f64,
    mut g: impl FnMut(f64) -> Result<f64, E>,
) -> Result<f64, E> {
    // The sign of g on the satisfied side, fixed once (−0.0 and 0.0 must not flip it).
    let satisfied_sign = if gb != 0.0 { gb.signum() } else { -ga.signum() };
    let mut side = 0i8;
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        let mut t = if ga != gb { (a * gb - b * ga) / (gb - ga) } else { 0.5 * (a + b) };
        // Keep the trial strictly inside the bracket.
        let lo = a.min(b);
        let hi = a.max(b);
        if !(t > lo && t < hi) {
            t = 0.5 * (a + b);
        }
        let gt = g(t)?;
        if gt == 0.0 || gt.signum() == satisfied_sign {
            b = t;
            gb = gt;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = t;
            ga = gt;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_roots_to_tolerance() {
        let f = |t: f64| Ok::<_, ()>((t - 1.234_567_890_123).powi(3) + 0.1 * (t - 1.234_567_890_123));
        let r = illinois(0.0, f(0.0).unwrap(), 3.0, f(3.0).unwrap(), 1e-12, f).unwrap();
        assert!((r - 1.234_567_890_123).abs() < 1e-11);
        // The returned end is on the satisfied side.
        assert!(f(r).unwrap() >= 0.0);
        let cosine = |t: f64| Ok::<_, ()>(t.cos());
        let r = illinois(0.0, 1.0, 3.0, 3f64.cos(), 1e-9, cosine).unwrap();
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    }

    #[test]
    fn works_backwards_in_time() {
        let f = |t: f64| Ok::<_, ()>(-(t + 5.0));
        let r = illinois(0.0, f(0.0).unwrap(), -10.0, f(-10.0).unwrap(), 1e-10, f).unwrap();
        assert!((r + 5.0).abs() < 1e-9);
    }
}
