//! Table interpolation: functions of one to four arguments given as tabulated values on a
//! grid of breakpoints, as in TRW's MATS table module.
//!
//! Each dimension has its own breakpoints (stored, or equally spaced; strictly ascending or
//! strictly descending), its own method ([`Method`]: constant, step, linear, quadratic,
//! Akima least-oscillatory, Lagrange polynomial of order 1..=7) and its own extremity rule
//! ([`Extremity`]: clamp, extrapolate, error). A multi-dimensional table is the tensor
//! product of the 1-D methods: the last dimension is interpolated first, for each stencil
//! point of the outer dimensions, then the next-to-last, and so on out to the first. For
//! methods linear in the data (all but Akima) the order does not matter.
//!
//! The argument of each dimension is named by a string (a variable of the symbol table);
//! this module only stores the names. Binding them to computed variables, and evaluating the
//! variables, is the caller's job. The module is not a fitting or smoothing tool: every
//! method except `constant` passes through the tabulated values.
//!
//! [`Table::eval`] does not allocate: breakpoint location is a binary search (stored) or
//! O(1) (equally spaced), and the per-dimension stencils live on the stack.

mod axis;
mod error;
mod spec;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_nd;

use std::sync::Arc;

pub use axis::Axis;
pub use error::TableError;
pub use spec::{Breakpoints, Extremity, Method, PerDim, TableSpec, Values};

use axis::{Grid, Kernel, Refusal, MAX_STENCIL};

/// Most dimensions a table may have.
pub const MAX_DIMS: usize = 4;

/// A validated, immutable table; share it by reference.
#[derive(Debug, Clone)]
pub struct Table {
    name: Option<String>,
    units: Option<String>,
    /// Name used in evaluation errors.
    label: Arc<str>,
    args: Vec<Arc<str>>,
    grids: Vec<Grid>,
    /// Flat-index stride of each dimension in `values` (last dimension 1).
    strides: [usize; MAX_DIMS],
    /// Values, row-major, every dimension reordered to ascending breakpoints.
    values: Vec<f64>,
}

impl Table {
    /// Builds a table from its deck form, checking everything [`Table::new`] checks plus the
    /// lengths of `args`, `method`, `extremity` and the shape of nested `values`.
    pub fn from_spec(spec: &TableSpec) -> Result<Table, TableError> {
        let dims = spec.breakpoints.len();
        if !(1..=MAX_DIMS).contains(&dims) {
            return Err(TableError::DimensionCount { dims });
        }
        if spec.args.len() != dims {
            return Err(TableError::ArgNameCount { args: spec.args.len(), dims });
        }
        spec.method.check_len(dims).map_err(|got| TableError::PerDimCount { what: "method", got, dims })?;
        spec.extremity.check_len(dims).map_err(|got| TableError::PerDimCount { what: "extremity", got, dims })?;
        let sizes: Vec<usize> = spec.breakpoints.iter().map(Breakpoints::len).collect();
        let mut values = Vec::new();
        flatten(&spec.values, &sizes, 0, &mut String::from("values"), &mut values)?;
        let axes = (0..dims)
            .map(|d| {
                // The lengths were checked above, so every dimension has a setting.
                let method = spec.method.get(d).expect("method length checked");
                let extremity = spec.extremity.get(d).expect("extremity length checked");
                Axis::new(spec.args[d].clone(), spec.breakpoints[d].clone(), method, extremity)
            })
            .collect();
        let mut table = Table::new(axes, values)?;
        table.units.clone_from(&spec.units);
        if let Some(name) = &spec.name {
            table.label = Arc::from(name.as_str());
            table.name = Some(name.clone());
        }
        Ok(table)
    }

    /// Builds a table from its dimensions and its values, row-major in the breakpoint order
    /// given (last dimension fastest).
    ///
    /// Checks: 1..=4 dimensions; non-empty argument names; breakpoints finite and strictly
    /// monotonic; equal spacing with a finite non-zero step; enough breakpoints for each
    /// method (constant exactly 1, step 1, linear and akima 2, quadratic 3, polynomial k
    /// k+1, k in 1..=7); as many values as the product of the breakpoint counts; every
    /// value finite.
    pub fn new(axes: Vec<Axis>, values: Vec<f64>) -> Result<Table, TableError> {
        let dims = axes.len();
        if !(1..=MAX_DIMS).contains(&dims) {
            return Err(TableError::DimensionCount { dims });
        }
        if let Some(dim) = axes.iter().position(|a| a.arg.is_empty()) {
            return Err(TableError::EmptyArgName { dim });
        }
        let sizes: Vec<usize> = axes.iter().map(|a| a.breakpoints.len()).collect();
        let expected = sizes
            .iter()
            .try_fold(1_usize, |acc, &n| acc.checked_mul(n))
            .ok_or_else(|| TableError::SizeOverflow { sizes: sizes.clone() })?;
        if let Some(d) = sizes.iter().position(|&n| n == 0) {
            return Err(TableError::EmptyAxis { dim: d, arg: axes[d].arg.clone() });
        }
        if values.len() != expected {
            return Err(TableError::ValueCount { got: values.len(), expected, sizes });
        }
        // Every count is at most `values.len()` now, so building the grids is bounded.
        let grids = axes.iter().enumerate().map(|(d, a)| Grid::new(d, a)).collect::<Result<Vec<_>, _>>()?;
        let mut strides = [1_usize; MAX_DIMS];
        for d in (0..dims.saturating_sub(1)).rev() {
            strides[d] = strides[d + 1] * sizes[d + 1];
        }
        if let Some(f) = values.iter().position(|v| !v.is_finite()) {
            return Err(TableError::NonFiniteValue { index: unflatten(f, &sizes), value: values[f] });
        }
        let values = if grids.iter().any(|g| g.descending) {
            let mut out = vec![0.0; values.len()];
            for (f, &v) in values.iter().enumerate() {
                let mut to = 0;
                for (d, i) in unflatten(f, &sizes).into_iter().enumerate() {
                    let i = if grids[d].descending { sizes[d] - 1 - i } else { i };
                    to += i * strides[d];
                }
                out[to] = v;
            }
            out
        } else {
            values
        };
        Ok(Table {
            name: None,
            units: None,
            label: Arc::from("unnamed"),
            args: axes.iter().map(|a| Arc::from(a.arg.as_str())).collect(),
            grids,
            strides,
            values,
        })
    }

    /// Interpolated value at `args` (one per dimension, in the table's argument order and
    /// units). Does not allocate.
    ///
    /// Errors: wrong argument count, a non-finite argument, or an argument outside a
    /// dimension's range when its extremity is `error`. Far extrapolation may overflow to
    /// an infinite or NaN result; that is not checked.
    pub fn eval(&self, args: &[f64]) -> Result<f64, TableError> {
        let dims = self.grids.len();
        if args.len() != dims {
            return Err(TableError::ArgCount { table: self.label.clone(), dims, got: args.len() });
        }
        let mut kernels = [Kernel::UNIT; MAX_DIMS];
        for (d, (grid, &x)) in self.grids.iter().zip(args).enumerate() {
            kernels[d] = grid.kernel(x).map_err(|r| self.refusal(d, x, r))?;
        }
        Ok(self.reduce(0, 0, &kernels[..dims]))
    }

    /// Interpolates dimensions `d..` of the sub-table at flat offset `base`.
    fn reduce(&self, d: usize, base: usize, kernels: &[Kernel]) -> f64 {
        let k = &kernels[d];
        let stride = self.strides[d];
        let mut y = [0.0_f64; MAX_STENCIL];
        let innermost = d + 1 == kernels.len();
        for (j, slot) in y[..k.len].iter_mut().enumerate() {
            let at = base + (k.start + j) * stride;
            *slot = if innermost { self.values[at] } else { self.reduce(d + 1, at, kernels) };
        }
        k.apply(&y[..k.len], &self.grids[d])
    }

    fn refusal(&self, dim: usize, value: f64, r: Refusal) -> TableError {
        let table = self.label.clone();
        let arg = self.args[dim].clone();
        match r {
            Refusal::NonFinite => TableError::NonFiniteArg { table, arg, value },
            Refusal::OutOfRange => {
                let (min, max) = self.grids[dim].range();
                TableError::OutOfRange { table, arg, dim, value, min, max }
            }
        }
    }

    /// Number of dimensions (arguments), 1..=4.
    pub fn dims(&self) -> usize {
        self.grids.len()
    }

    /// Argument (variable) name of each dimension, in argument order.
    pub fn arg_names(&self) -> &[Arc<str>] {
        &self.args
    }

    /// Table name from the spec, if any.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// Unit of the tabulated value from the spec, if any.
    pub fn units(&self) -> Option<&str> {
        self.units.as_deref()
    }

    /// Smallest and largest breakpoint of dimension `dim`; `None` if there is no such
    /// dimension.
    pub fn range(&self, dim: usize) -> Option<(f64, f64)> {
        self.grids.get(dim).map(Grid::range)
    }

    /// Method and extremity rule of dimension `dim`.
    pub fn settings(&self, dim: usize) -> Option<(Method, Extremity)> {
        self.grids.get(dim).map(|g| (g.method, g.extremity))
    }
}

/// Breakpoint index per dimension of flat row-major index `f`.
fn unflatten(mut f: usize, sizes: &[usize]) -> Vec<usize> {
    let mut idx = vec![0; sizes.len()];
    for (i, &n) in idx.iter_mut().zip(sizes).rev() {
        *i = f % n;
        f /= n;
    }
    idx
}

/// Appends the values of `v`, which runs along dimension `level`, to `out` in row-major
/// order, checking the nested shape. A top-level flat array is taken as the whole table.
fn flatten(v: &Values, sizes: &[usize], level: usize, path: &mut String, out: &mut Vec<f64>) -> Result<(), TableError> {
    let dims = sizes.len();
    match v {
        Values::Flat(xs) if level == 0 || level + 1 == dims => {
            if level > 0 && xs.len() != sizes[level] {
                return Err(TableError::ValueShape {
                    path: path.clone(),
                    dim: level,
                    expected: sizes[level],
                    got: xs.len(),
                });
            }
            out.extend_from_slice(xs);
            Ok(())
        }
        Values::Nested(children) if level + 1 < dims => {
            if children.len() != sizes[level] {
                return Err(TableError::ValueShape {
                    path: path.clone(),
                    dim: level,
                    expected: sizes[level],
                    got: children.len(),
                });
            }
            for (i, c) in children.iter().enumerate() {
                let keep = path.len();
                path.push_str(&format!("[{i}]"));
                flatten(c, sizes, level + 1, path, out)?;
                path.truncate(keep);
            }
            Ok(())
        }
        _ => Err(TableError::ValueNesting { path: path.clone(), dims }),
    }
}
