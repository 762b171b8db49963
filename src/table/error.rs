//! Errors of the table module: construction (bad spec) and evaluation (bad argument).

use std::sync::Arc;

use super::Method;

/// Why a table could not be built or evaluated.
///
/// Construction errors name the dimension (0-based) and its argument; evaluation errors also
/// name the table (`unnamed` when the spec has no name). Evaluation errors share the names by
/// `Arc`, so returning one does not allocate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// Fewer than 1 or more than 4 dimensions.
    #[error("table has {dims} dimensions; 1 to 4 are supported")]
    DimensionCount {
        /// Number of dimensions given.
        dims: usize,
    },
    /// `args` and `breakpoints` have different lengths.
    #[error("table names {args} arguments but gives {dims} breakpoint sets")]
    ArgNameCount {
        /// Number of argument names.
        args: usize,
        /// Number of breakpoint sets.
        dims: usize,
    },
    /// An argument name is empty.
    #[error("dimension {dim}: the argument name is empty")]
    EmptyArgName {
        /// Dimension, 0-based.
        dim: usize,
    },
    /// A per-dimension list (`method`, `extremity`) has the wrong length.
    #[error("table gives {got} `{what}` entries for {dims} dimensions; give one for all or one per dimension")]
    PerDimCount {
        /// Which field.
        what: &'static str,
        /// Entries given.
        got: usize,
        /// Dimensions of the table.
        dims: usize,
    },
    /// A dimension has no breakpoints.
    #[error("dimension {dim} (`{arg}`) has no breakpoints")]
    EmptyAxis {
        /// Dimension, 0-based.
        dim: usize,
        /// Argument name.
        arg: String,
    },
    /// A stored breakpoint is NaN or infinite.
    #[error("dimension {dim} (`{arg}`): breakpoint {index} is {value}, not a finite number")]
    NonFiniteBreakpoint {
        /// Dimension, 0-based.
        dim: usize,
        /// Argument name.
        arg: String,
        /// Breakpoint index, 0-based, in the order given.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// Equal spacing with a zero or non-finite step or start, or an end that overflows.
    #[error("dimension {dim} (`{arg}`): equal spacing start {start}, step {step}, count {count} is invalid; start and step must be finite, the step non-zero, and the last breakpoint finite")]
    BadSpacing {
        /// Dimension, 0-based.
        dim: usize,
        /// Argument name.
        arg: String,
        /// First breakpoint.
        start: f64,
        /// Spacing (negative for descending).
        step: f64,
        /// Number of breakpoints.
        count: usize,
    },
    /// Breakpoints neither strictly ascending nor strictly descending.
    #[error("dimension {dim} (`{arg}`): breakpoints must be strictly ascending or strictly descending, but breakpoint {index} = {value} follows {prev}")]
    NotMonotonic {
        /// Dimension, 0-based.
        dim: usize,
        /// Argument name.
        arg: String,
        /// Index of the first breakpoint that breaks the order, in the order given.
        index: usize,
        /// The breakpoint before it.
        prev: f64,
        /// The breakpoint itself.
        value: f64,
    },
    /// Polynomial order outside 1..=7.
    #[error("dimension {dim} (`{arg}`): polynomial order {order} is outside 1..=7")]
    BadOrder {
        /// Dimension, 0-based.
        dim: usize,
        /// Argument name.
        arg: String,
        /// Order given.
        order: u8,
    },
    /// A dimension has too few breakpoints for its method.
    #[error(
        "dimension {dim} (`{arg}`): method {method} needs at least {needed} breakpoints, the dimension has {have}"
    )]
    TooFewBreakpoints {
        /// Dimension, 0-based.
        dim: usize,
        /// Argument name.
        arg: String,
        /// Method of the dimension.
        method: Method,
        /// Minimum number of breakpoints.
        needed: usize,
        /// Number given.
        have: usize,
    },
    /// A `constant` dimension must have exactly one breakpoint.
    #[error("dimension {dim} (`{arg}`): method constant needs exactly 1 breakpoint, the dimension has {have}")]
    ConstantSize {
        /// Dimension, 0-based.
        dim: usize,
        /// Argument name.
        arg: String,
        /// Number given.
        have: usize,
    },
    /// The product of the breakpoint counts overflows `usize`.
    #[error("breakpoint counts {sizes:?} give more table entries than memory can hold")]
    SizeOverflow {
        /// Breakpoint count per dimension.
        sizes: Vec<usize>,
    },
    /// Flat values whose count differs from the product of the breakpoint counts.
    #[error("table has {got} values but breakpoint counts {sizes:?} need {expected}")]
    ValueCount {
        /// Values given.
        got: usize,
        /// Product of the breakpoint counts.
        expected: usize,
        /// Breakpoint count per dimension.
        sizes: Vec<usize>,
    },
    /// A nested-values array whose length differs from its dimension's breakpoint count.
    #[error("{path} has {got} entries but dimension {dim} has {expected} breakpoints")]
    ValueShape {
        /// Where, e.g. `values[2][0]`.
        path: String,
        /// Dimension, 0-based, that this array runs along.
        dim: usize,
        /// Breakpoint count of that dimension.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// Nested values that are not exactly one level deep per dimension.
    #[error("{path}: nested values must be {dims} levels deep, one per dimension (or give one flat row-major array)")]
    ValueNesting {
        /// Where, e.g. `values[1]`.
        path: String,
        /// Dimensions of the table.
        dims: usize,
    },
    /// A table value is NaN or infinite.
    #[error("value at index {index:?} is {value}, not a finite number")]
    NonFiniteValue {
        /// Breakpoint index per dimension, in the order given.
        index: Vec<usize>,
        /// The offending value.
        value: f64,
    },
    /// `eval` got the wrong number of arguments.
    #[error("table `{table}` takes {dims} arguments, got {got}")]
    ArgCount {
        /// Table name.
        table: Arc<str>,
        /// Dimensions of the table.
        dims: usize,
        /// Arguments given.
        got: usize,
    },
    /// An argument is NaN or infinite.
    #[error("table `{table}`: argument `{arg}` is {value}, not a finite number")]
    NonFiniteArg {
        /// Table name.
        table: Arc<str>,
        /// Argument name.
        arg: Arc<str>,
        /// The offending value.
        value: f64,
    },
    /// An argument outside the breakpoint range of a dimension whose extremity is `error`.
    #[error("table `{table}`: argument `{arg}` = {value} is outside the breakpoint range [{min}, {max}]")]
    OutOfRange {
        /// Table name.
        table: Arc<str>,
        /// Argument name.
        arg: Arc<str>,
        /// Dimension, 0-based.
        dim: usize,
        /// The argument.
        value: f64,
        /// Smallest breakpoint.
        min: f64,
        /// Largest breakpoint.
        max: f64,
    },
}
