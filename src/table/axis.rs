//! One dimension of a table: its validated breakpoints (stored ascending), the location of an
//! argument among them, and the 1-D interpolation kernel of each method.
//!
//! A kernel is the stencil of breakpoints a method reads at one argument plus the rule that
//! turns their values into the interpolated value. For every method but Akima the rule is a
//! fixed set of weights; Akima's rule is non-linear in the values, so it is applied to them.

use super::{Breakpoints, Extremity, Method, TableError};

/// Most breakpoints one 1-D kernel reads: order 7 Lagrange uses 8, Akima 6.
pub(crate) const MAX_STENCIL: usize = 8;

/// One dimension of a table, for building a [`Table`](super::Table) in code.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Name of the variable that is this dimension's argument.
    pub arg: String,
    /// Breakpoints, strictly ascending or strictly descending.
    pub breakpoints: Breakpoints,
    /// Interpolation method along this dimension.
    pub method: Method,
    /// Behaviour outside the breakpoint range.
    pub extremity: Extremity,
}

impl Axis {
    /// A dimension with argument `arg`; validated when the table is built.
    pub fn new(arg: impl Into<String>, breakpoints: Breakpoints, method: Method, extremity: Extremity) -> Axis {
        Axis { arg: arg.into(), breakpoints, method, extremity }
    }
}

/// A validated dimension. Breakpoints are stored ascending whatever the input order; the
/// table's values are reordered to match.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    /// Breakpoints, strictly ascending.
    pub(crate) coords: Vec<f64>,
    /// `1 / spacing` for equally spaced breakpoints (O(1) location), else `None` (binary search).
    inv_step: Option<f64>,
    /// True when the breakpoints were given in descending order (matters for `Step` only).
    pub(crate) descending: bool,
    pub(crate) method: Method,
    pub(crate) extremity: Extremity,
}

/// Why an argument was refused by a dimension.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Refusal {
    NonFinite,
    OutOfRange,
}

/// How a kernel turns its stencil values into one value.
#[derive(Debug, Clone, Copy)]
enum Form {
    /// Weighted sum.
    Weights([f64; MAX_STENCIL]),
    /// Akima cubic on segment `seg` (index within the stencil) at argument `x`.
    Akima { x: f64, seg: usize },
}

/// The breakpoints `start..start + len` a dimension reads at one argument, and how.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Kernel {
    pub(crate) start: usize,
    pub(crate) len: usize,
    form: Form,
}

impl Kernel {
    /// Placeholder for unused dimensions.
    pub(crate) const UNIT: Kernel =
        Kernel { start: 0, len: 1, form: Form::Weights([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]) };

    fn single(index: usize) -> Kernel {
        Kernel { start: index, ..Kernel::UNIT }
    }

    /// The interpolated value from the stencil's values `y` (length `self.len`).
    pub(crate) fn apply(&self, y: &[f64], grid: &Grid) -> f64 {
        match self.form {
            Form::Weights(w) => y.iter().zip(w.iter()).map(|(y, w)| y * w).sum(),
            Form::Akima { x, seg } => akima_eval(&grid.coords[self.start..self.start + self.len], y, seg, x),
        }
    }
}

impl Grid {
    /// Validates one dimension (`dim` and `arg` only label errors).
    pub(crate) fn new(dim: usize, axis: &Axis) -> Result<Grid, TableError> {
        let arg = || axis.arg.clone();
        let n = axis.breakpoints.len();
        if n == 0 {
            return Err(TableError::EmptyAxis { dim, arg: arg() });
        }
        let (mut coords, equal) = match axis.breakpoints {
            Breakpoints::Stored(ref v) => {
                if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                    return Err(TableError::NonFiniteBreakpoint { dim, arg: arg(), index, value });
                }
                (v.clone(), false)
            }
            Breakpoints::Equal { start, step, count } => {
                let last = start + (count - 1) as f64 * step;
                if !(start.is_finite() && step.is_finite() && step != 0.0 && last.is_finite()) {
                    return Err(TableError::BadSpacing { dim, arg: arg(), start, step, count });
                }
                let v = (0..count).map(|i| start + i as f64 * step).collect();
                (v, true)
            }
        };
        let descending = n >= 2 && coords[1] < coords[0];
        for (i, w) in coords.windows(2).enumerate() {
            let ok = if descending { w[1] < w[0] } else { w[1] > w[0] };
            if !ok {
                return Err(TableError::NotMonotonic { dim, arg: arg(), index: i + 1, prev: w[0], value: w[1] });
            }
        }
        if descending {
            coords.reverse();
        }
        match axis.method {
            Method::Constant if n != 1 => {
                return Err(TableError::ConstantSize { dim, arg: arg(), have: n });
            }
            Method::Polynomial(order) if !(1..=Method::MAX_ORDER).contains(&order) => {
                return Err(TableError::BadOrder { dim, arg: arg(), order });
            }
            m if n < m.min_points() => {
                return Err(TableError::TooFewBreakpoints {
                    dim,
                    arg: arg(),
                    method: m,
                    needed: m.min_points(),
                    have: n,
                });
            }
            _ => {}
        }
        let inv_step = (equal && n >= 2).then(|| 1.0 / (coords[1] - coords[0]));
        Ok(Grid { coords, inv_step, descending, method: axis.method, extremity: axis.extremity })
    }

    /// Smallest and largest breakpoint.
    pub(crate) fn range(&self) -> (f64, f64) {
        (self.coords[0], self.coords[self.coords.len() - 1])
    }

    /// Index `i` of the interval `[c[i], c[i+1])` holding `x`, clamped to `0..=n-2`
    /// (so `x` equal to the last breakpoint is in the last interval). Needs `n >= 2`.
    fn interval(&self, x: f64) -> usize {
        let c = &self.coords;
        let last = c.len() - 2;
        match self.inv_step {
            Some(inv) => {
                // O(1) guess, then correct the rounding of (x - c0) / h against the stored
                // breakpoints so the result is identical to the binary search.
                let u = (x - c[0]) * inv;
                let mut i = if u > 0.0 { (u as usize).min(last) } else { 0 };
                while i < last && x >= c[i + 1] {
                    i += 1;
                }
                while i > 0 && x < c[i] {
                    i -= 1;
                }
                i
            }
            None => c.partition_point(|&v| v <= x).saturating_sub(1).min(last),
        }
    }

    /// The kernel of this dimension at argument `x`, after the extremity rule.
    pub(crate) fn kernel(&self, x: f64) -> Result<Kernel, Refusal> {
        if !x.is_finite() {
            return Err(Refusal::NonFinite);
        }
        if self.method == Method::Constant {
            return Ok(Kernel::UNIT);
        }
        let (lo, hi) = self.range();
        let x = if x < lo || x > hi {
            match self.extremity {
                Extremity::Clamp => x.clamp(lo, hi),
                Extremity::Extrapolate => x,
                Extremity::Error => return Err(Refusal::OutOfRange),
            }
        } else {
            x
        };
        let n = self.coords.len();
        if n == 1 {
            return Ok(Kernel::single(0));
        }
        let c = &self.coords;
        let i = self.interval(x);
        Ok(match self.method {
            Method::Constant => Kernel::UNIT,
            Method::Step => {
                let j = if !self.descending {
                    if x >= c[n - 1] {
                        n - 1
                    } else {
                        i
                    }
                } else if x <= c[0] {
                    0
                } else if x == c[i] {
                    i
                } else {
                    i + 1
                };
                Kernel::single(j)
            }
            Method::Linear => {
                let t = (x - c[i]) / (c[i + 1] - c[i]);
                let mut w = [0.0; MAX_STENCIL];
                w[0] = 1.0 - t;
                w[1] = t;
                Kernel { start: i, len: 2, form: Form::Weights(w) }
            }
            Method::Quadratic => lagrange_kernel(c, i, x, 2),
            Method::Polynomial(k) => lagrange_kernel(c, i, x, usize::from(k)),
            Method::Akima => {
                let start = i.saturating_sub(2);
                let end = (i + 3).min(n - 1);
                Kernel { start, len: end - start + 1, form: Form::Akima { x, seg: i - start } }
            }
        })
    }
}

/// Lagrange kernel of order `k` at `x`, `x` in (or beyond the end of) interval `i`.
fn lagrange_kernel(c: &[f64], i: usize, x: f64, k: usize) -> Kernel {
    let n = c.len();
    let m = k + 1;
    // Odd order (even point count): centre on the interval. Even order: centre on the
    // nearest breakpoint, ties to the larger one.
    let centre_lo = if k % 2 == 1 {
        i as isize - (k as isize - 1) / 2
    } else {
        let nearest = if x - c[i] < c[i + 1] - x { i } else { i + 1 };
        nearest as isize - (k / 2) as isize
    };
    let start = centre_lo.clamp(0, (n - m) as isize) as usize;
    let xs = &c[start..start + m];
    let mut w = [0.0; MAX_STENCIL];
    for (j, wj) in w[..m].iter_mut().enumerate() {
        let mut p = 1.0;
        for (l, &xl) in xs.iter().enumerate() {
            if l != j {
                p *= (x - xl) / (xs[j] - xl);
            }
        }
        *wj = p;
    }
    Kernel { start, len: m, form: Form::Weights(w) }
}

/// Akima's tangent at a breakpoint from the slopes of the two segments before it (`m1`, `m2`)
/// and the two after it (`m3`, `m4`), as in Akima (1970); when both weights vanish
/// (m1 = m2 and m3 = m4) the tangent is (m2 + m3) / 2, as the paper prescribes.
fn akima_tangent(m1: f64, m2: f64, m3: f64, m4: f64) -> f64 {
    let w_left = (m4 - m3).abs();
    let w_right = (m2 - m1).abs();
    let den = w_left + w_right;
    if den == 0.0 {
        0.5 * (m2 + m3)
    } else {
        (w_left * m2 + w_right * m3) / den
    }
}

/// Akima cubic on segment `seg` of the stencil `xs`, `ys` at `x` (beyond the segment the same
/// cubic is continued). The stencil holds up to two breakpoints either side of the segment;
/// slopes of missing segments come from Akima's end rule, m[-1] = 2 m[0] - m[1],
/// m[-2] = 2 m[-1] - m[0] (and mirrored at the far end), i.e. a quadratic through the end
/// points. With two breakpoints only, the single slope is used everywhere (linear).
fn akima_eval(xs: &[f64], ys: &[f64], seg: usize, x: f64) -> f64 {
    let len = xs.len();
    let nseg = len - 1;
    // slopes[k] is the slope of stencil segment seg + k - 2, k = 0..5.
    let mut slopes = [0.0_f64; 5];
    let lo = 2 - seg;
    let hi = (nseg + 2 - seg).min(5);
    for (k, s) in slopes.iter_mut().enumerate().take(hi).skip(lo) {
        let g = seg + k - 2;
        *s = (ys[g + 1] - ys[g]) / (xs[g + 1] - xs[g]);
    }
    if hi - lo == 1 {
        let m = slopes[lo];
        slopes = [m; 5];
    } else {
        for k in (0..lo).rev() {
            slopes[k] = 2.0 * slopes[k + 1] - slopes[k + 2];
        }
        for k in hi..5 {
            slopes[k] = 2.0 * slopes[k - 1] - slopes[k - 2];
        }
    }
    let [m0, m1, m2, m3, m4] = slopes;
    let t0 = akima_tangent(m0, m1, m2, m3);
    let t1 = akima_tangent(m1, m2, m3, m4);
    let (x0, x1) = (xs[seg], xs[seg + 1]);
    let (y0, y1) = (ys[seg], ys[seg + 1]);
    // Akima (1970): the cubic written as p(x) = y0 + t0 dx + p2 dx^2 + p3 dx^3, dx = x - x0; exact for
    // constant data (m = t0 = t1 = 0 gives p = y0).
    let h = x1 - x0;
    let m = (y1 - y0) / h;
    let p2 = (3.0 * m - 2.0 * t0 - t1) / h;
    let p3 = (t0 + t1 - 2.0 * m) / (h * h);
    let dx = x - x0;
    y0 + dx * (t0 + dx * (p2 + dx * p3))
}
