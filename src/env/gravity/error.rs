//! Errors of the gravity module.

use std::path::PathBuf;

/// Everything that can go wrong when building a gravity field.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GravityError {
    /// A numeric parameter is out of its valid range.
    #[error("gravity parameter {name} = {value:e} is invalid: must be {requirement}")]
    InvalidParameter {
        /// Parameter name, with its unit (`mu_m3_s2`, `r_ref_m`, …).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// A truncation degree above what the coefficient set holds.
    #[error("gravity model {model}: degree {requested} requested but the model has degree {available} at most")]
    DegreeTooHigh {
        /// Model name.
        model: String,
        /// Requested degree.
        requested: usize,
        /// Highest degree the model holds.
        available: usize,
    },
    /// A truncation order above the truncation degree.
    #[error("gravity model {model}: order {order} is above degree {degree}")]
    OrderAboveDegree {
        /// Model name.
        model: String,
        /// Requested order.
        order: usize,
        /// Requested degree.
        degree: usize,
    },
    /// A coefficient index outside the set (m > n or n above its degree).
    #[error("gravity model {model}: coefficient (n = {n}, m = {m}) outside degree {max_degree} (m must be <= n)")]
    CoefficientIndex {
        /// Model name.
        model: String,
        /// Degree index.
        n: usize,
        /// Order index.
        m: usize,
        /// Highest degree of the set.
        max_degree: usize,
    },
    /// A non-finite coefficient value.
    #[error("gravity model {model}: coefficient (n = {n}, m = {m}) is not finite")]
    NonFiniteCoefficient {
        /// Model name.
        model: String,
        /// Degree index.
        n: usize,
        /// Order index.
        m: usize,
    },
    /// A model or constant-set name that is not known.
    #[error("unknown {what} \"{name}\"{}; known: {known}", did_you_mean(.suggestion))]
    UnknownName {
        /// What kind of name (`gravity model`, `zonal constant set`).
        what: &'static str,
        /// The name given.
        name: String,
        /// The closest known name, if one is close.
        suggestion: Option<&'static str>,
        /// The known names, comma separated.
        known: &'static str,
    },
    /// A zonal specification without a named set misses a value.
    #[error("zonal gravity without a named set needs {field}")]
    MissingZonalValue {
        /// The missing field (`mu_m3_s2`, `r_ref_m`, `j2`).
        field: &'static str,
    },
    /// A gravity file that could not be read.
    #[error("cannot read gravity file {}: {source}", .path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A syntax or content error in an ICGEM `.gfc` file (or an embedded coefficient table).
    #[error("gravity file {source_name}, line {line}: {kind}")]
    Gfc {
        /// File path or embedded-model name.
        source_name: String,
        /// 1-based line number (for a missing header key: the line of `end_of_head`).
        line: usize,
        /// What is wrong.
        kind: GfcErrorKind,
    },
}

/// What is wrong in a line of an ICGEM `.gfc` file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GfcErrorKind {
    /// The header never ends.
    #[error("no end_of_head line found")]
    MissingEndOfHead,
    /// A required header keyword is missing.
    #[error("header keyword {key} is missing")]
    MissingHeaderKey {
        /// The keyword.
        key: &'static str,
    },
    /// A header value that does not parse or is out of range.
    #[error("header value of {key} is invalid: \"{text}\"")]
    BadHeaderValue {
        /// The keyword.
        key: &'static str,
        /// The text found.
        text: String,
    },
    /// A `norm` other than `fully_normalized` / `unnormalized`.
    #[error("unsupported norm \"{text}\" (supported: fully_normalized, unnormalized)")]
    UnsupportedNorm {
        /// The text found.
        text: String,
    },
    /// A data line starting with an unknown keyword.
    #[error("unknown data keyword \"{keyword}\" (expected gfc, gfct, trnd, dot, acos or asin)")]
    UnknownKeyword {
        /// The keyword found.
        keyword: String,
    },
    /// A data line with too few fields.
    #[error("{found} fields, at least {expected} expected")]
    TooFewFields {
        /// Fields found.
        found: usize,
        /// Fields expected.
        expected: usize,
    },
    /// A field that is not a number.
    #[error("field {field} is not a valid number: \"{text}\"")]
    BadNumber {
        /// The field (`n`, `m`, `C`, `S`).
        field: &'static str,
        /// The text found.
        text: String,
    },
    /// A degree above the header's `max_degree`.
    #[error("degree {n} above the header's max_degree {max_degree}")]
    DegreeAboveMax {
        /// Degree found.
        n: usize,
        /// Header max_degree.
        max_degree: usize,
    },
    /// An order above the degree.
    #[error("order {m} above degree {n}")]
    OrderAboveDegree {
        /// Degree found.
        n: usize,
        /// Order found.
        m: usize,
    },
    /// The same coefficient given twice.
    #[error("coefficient (n = {n}, m = {m}) given again (first at line {first_line}); several time intervals are not supported")]
    Duplicate {
        /// Degree.
        n: usize,
        /// Order.
        m: usize,
        /// Line of the first occurrence.
        first_line: usize,
    },
}

fn did_you_mean(suggestion: &Option<&'static str>) -> String {
    match suggestion {
        Some(s) => format!(" (did you mean \"{s}\"?)"),
        None => String::new(),
    }
}

/// The known name closest to `name` (case-insensitive), if it is close enough to be a typo.
pub(crate) fn closest_name(name: &str, known: &[&'static str]) -> Option<&'static str> {
    let lower = name.to_ascii_lowercase();
    known
        .iter()
        .map(|k| (strsim::normalized_damerau_levenshtein(&lower, k), *k))
        .filter(|(score, _)| *score >= 0.5)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, k)| k)
}
