//! NESC 6-DOF atmospheric check cases (NASA/TM-2015-218675): the reference trajectories, their
//! envelope, and the comparison of a mats time history against it.
//!
//! Each case `NN` (1–8) has the results of several independent simulations,
//! `Atmos_NN_*/Atmos_NN_sim_KK.csv`, in US customary units with the unit in each header. This
//! module reads them by header name ([`SimRun`]), builds the min–max envelope across the
//! participating simulations on a common time grid ([`Envelope`]), and checks a candidate time
//! history given in SI ([`Candidate`]) against the envelope widened by a stated tolerance per
//! column ([`compare`], [`Tolerances`]), with per-column statistics and a text table
//! ([`report`]). [`cases`] holds each case's initial conditions and constants for the decks.
//!
//! The data directory is a run-time parameter: [`data_dir`] reads `MATS_NESC_DIR`, default
//! `<crate>/tests/reference/nesc`. Only the `Atmos_NN_*/*.csv` files are read.
//!
//! [`run_case`] flies a case's deck (`launch_configs/nesc/atmos_NN.toml`) with the engine and
//! compares it; the module knows nothing of the models itself. It compares altitude, latitude, longitude, NED velocity, Euler
//! angles and body rates, not the other columns of the files (atmosphere, forces, Mach).

pub mod cases;
mod compare;
mod envelope;
mod fly;
mod report;
mod run;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

pub use compare::{compare, Candidate, CandidateSample, ColumnStats, ColumnStatus, Comparison, Tolerances, Worst};
pub use envelope::{Envelope, EnvelopeColumn, Quantity};
pub use fly::{deck_path, default_deck_dir, fly, run_case, CaseResult};
pub use report::report;
pub use run::{load_case_runs, SimRun};

/// Environment variable naming the folder that holds the `Atmos_NN_*` case folders.
pub const DATA_DIR_ENV: &str = "MATS_NESC_DIR";

/// The NESC reference folder: `$MATS_NESC_DIR` if set, else `<crate>/tests/reference/nesc`.
pub fn data_dir() -> PathBuf {
    std::env::var_os(DATA_DIR_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/nesc"))
}

/// Errors reading the reference files or comparing a candidate.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum NescError {
    /// An envelope asked of no runs.
    #[error("no simulation runs given for the envelope")]
    NoRuns,
    /// The data folder does not exist.
    #[error("NESC reference folder {} not found (set {env} to the folder holding the Atmos_NN_* case folders)", .path.display())]
    DirNotFound {
        /// The folder looked for.
        path: PathBuf,
        /// The environment variable that overrides it.
        env: &'static str,
    },
    /// An I/O error on a file or folder.
    #[error("reading {}: {source}", .path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Case number outside 1–8.
    #[error("unknown NESC atmospheric case {case}: the cases are 1 to 8")]
    UnknownCase {
        /// The number asked for.
        case: u8,
    },
    /// No `Atmos_NN_*` folder for the case.
    #[error("no folder Atmos_{case:02}_* in {}", .dir.display())]
    CaseNotFound {
        /// The case.
        case: u8,
        /// The folder searched.
        dir: PathBuf,
    },
    /// The case folder has no `Atmos_NN_sim_KK.csv`.
    #[error("no Atmos_{case:02}_sim_KK.csv files in {}", .dir.display())]
    NoSimFiles {
        /// The case.
        case: u8,
        /// The case folder.
        dir: PathBuf,
    },
    /// A file name not of the form `Atmos_NN_sim_KK.csv`.
    #[error("{}: file name is not Atmos_NN_sim_KK.csv", .path.display())]
    BadFileName {
        /// The file.
        path: PathBuf,
    },
    /// No header line.
    #[error("{}: empty file, no header line", .path.display())]
    EmptyFile {
        /// The file.
        path: PathBuf,
    },
    /// The header has no `time` column.
    #[error("{}: no `time` column in the header", .path.display())]
    NoTimeColumn {
        /// The file.
        path: PathBuf,
    },
    /// A row with a different number of fields than the header.
    #[error("{} line {line}: {found} fields but the header has {expected}", .path.display())]
    RaggedRow {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// Fields in the header.
        expected: usize,
        /// Fields in the row.
        found: usize,
    },
    /// A field that is not a number.
    #[error("{} line {line}, column `{column}`: cannot read `{text}` as a number", .path.display())]
    BadNumber {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// Header of the column.
        column: String,
        /// The field text.
        text: String,
    },
    /// Time samples not strictly increasing.
    #[error("{what}: time not increasing at sample {index}: {t_prev_s} s then {t_s} s")]
    TimeNotIncreasing {
        /// Which series (file path or `candidate`).
        what: String,
        /// Index of the offending sample.
        index: usize,
        /// Previous time, s.
        t_prev_s: f64,
        /// This time, s.
        t_s: f64,
    },
    /// Fewer than two samples.
    #[error("{what}: {found} samples, at least 2 needed")]
    TooFewSamples {
        /// Which series.
        what: String,
        /// Samples found.
        found: usize,
    },
    /// Runs of different cases given to one envelope.
    #[error("envelope needs runs of one case, got cases {a} and {b}")]
    MixedCases {
        /// First case seen.
        a: u8,
        /// The other case.
        b: u8,
    },
    /// The simulations share no time span.
    #[error("sims of case {case} share no time span: latest start {start_s} s, earliest end {end_s} s")]
    NoCommonSpan {
        /// The case.
        case: u8,
        /// Latest first sample, s.
        start_s: f64,
        /// Earliest last sample, s.
        end_s: f64,
    },
    /// A candidate column whose length differs from its time column.
    #[error("candidate {quantity}: {found} values for {expected} times")]
    LengthMismatch {
        /// The quantity (mats name).
        quantity: &'static str,
        /// Number of times.
        expected: usize,
        /// Number of values.
        found: usize,
    },
    /// A check-case deck could not be loaded.
    #[error("check-case deck")]
    Deck(#[source] Box<crate::deck::DeckError>),
    /// A check-case deck failed to run.
    #[error("check-case run")]
    Run(#[source] Box<crate::mission::RunError>),
    /// A NaN or infinite candidate value.
    #[error("candidate {quantity} not finite at sample {index}: {value}")]
    NotFinite {
        /// The quantity (mats name, or `t_s`).
        quantity: &'static str,
        /// Sample index.
        index: usize,
        /// The value.
        value: f64,
    },
}
