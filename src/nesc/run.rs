//! One participating simulation's time history, read from `Atmos_NN_sim_KK.csv` by header.

use std::path::{Path, PathBuf};

use super::{envelope::Quantity, NescError, DATA_DIR_ENV};

/// The columns of one reference file, by header name, in the file's own (US customary) units.
#[derive(Debug, Clone)]
pub struct SimRun {
    case: u8,
    sim: u8,
    path: PathBuf,
    headers: Vec<String>,
    columns: Vec<Vec<f64>>,
    time_col: usize,
}

impl SimRun {
    /// Reads `Atmos_NN_sim_KK.csv`; case `NN` and simulation `KK` come from the file name.
    pub fn load(path: &Path) -> Result<Self, NescError> {
        let (case, sim) = parse_file_name(path).ok_or_else(|| NescError::BadFileName { path: path.to_owned() })?;
        let text = std::fs::read_to_string(path).map_err(|source| NescError::Io { path: path.to_owned(), source })?;
        Self::parse(&text, case, sim, path)
    }

    /// Parses CSV text: a header line of column names, then rows of numbers. Blank lines are
    /// skipped; `path` is only used in error messages. The `time` column must increase.
    pub fn parse(text: &str, case: u8, sim: u8, path: &Path) -> Result<Self, NescError> {
        let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| NescError::EmptyFile { path: path.to_owned() })?;
        let headers: Vec<String> = header.split(',').map(|h| h.trim().trim_matches('"').to_owned()).collect();
        let time_col = headers
            .iter()
            .position(|h| h == "time")
            .ok_or_else(|| NescError::NoTimeColumn { path: path.to_owned() })?;
        let mut columns = vec![Vec::new(); headers.len()];
        for (i, line) in lines {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != headers.len() {
                return Err(NescError::RaggedRow {
                    path: path.to_owned(),
                    line: i + 1,
                    expected: headers.len(),
                    found: fields.len(),
                });
            }
            for (c, f) in fields.iter().enumerate() {
                let v: f64 = f.trim().parse().map_err(|_| NescError::BadNumber {
                    path: path.to_owned(),
                    line: i + 1,
                    column: headers[c].clone(),
                    text: f.trim().to_owned(),
                })?;
                columns[c].push(v);
            }
        }
        check_time(&columns[time_col], &path.display().to_string())?;
        Ok(Self { case, sim, path: path.to_owned(), headers, columns, time_col })
    }

    /// Case number NN (1–8).
    pub fn case(&self) -> u8 {
        self.case
    }

    /// Participating simulation number KK.
    pub fn sim(&self) -> u8 {
        self.sim
    }

    /// The file read.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Column headers in file order.
    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// Time since release, s.
    pub fn time_s(&self) -> &[f64] {
        &self.columns[self.time_col]
    }

    /// The column with this exact header, in the file's units, or `None`.
    pub fn column(&self, header: &str) -> Option<&[f64]> {
        self.headers.iter().position(|h| h == header).map(|i| self.columns[i].as_slice())
    }

    /// The column of a compared quantity (reference units, see [`Quantity::header`]).
    pub fn quantity(&self, q: Quantity) -> Option<&[f64]> {
        self.column(q.header())
    }
}

/// Checks that a time column is finite, strictly increasing and has at least two samples.
pub(super) fn check_time(t: &[f64], what: &str) -> Result<(), NescError> {
    if t.len() < 2 {
        return Err(NescError::TooFewSamples { what: what.to_owned(), found: t.len() });
    }
    for (index, w) in t.windows(2).enumerate() {
        if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
            return Err(NescError::TimeNotIncreasing {
                what: what.to_owned(),
                index: index + 1,
                t_prev_s: w[0],
                t_s: w[1],
            });
        }
    }
    Ok(())
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> NescError + '_ {
    move |source| NescError::Io { path: path.to_owned(), source }
}

/// `Atmos_NN_sim_KK.csv` → (NN, KK).
fn parse_file_name(path: &Path) -> Option<(u8, u8)> {
    let name = path.file_name()?.to_str()?;
    let rest = name.strip_prefix("Atmos_")?.strip_suffix(".csv")?;
    let (case, sim) = rest.split_once("_sim_")?;
    Some((case.parse().ok()?, sim.parse().ok()?))
}

/// All participating simulations of case `case` under `dir` (the folder holding the
/// `Atmos_NN_*` case folders), sorted by simulation number.
pub fn load_case_runs(dir: &Path, case: u8) -> Result<Vec<SimRun>, NescError> {
    if !(1..=8).contains(&case) {
        return Err(NescError::UnknownCase { case });
    }
    if !dir.is_dir() {
        return Err(NescError::DirNotFound { path: dir.to_owned(), env: DATA_DIR_ENV });
    }
    let prefix = format!("Atmos_{case:02}_");
    let mut case_dir = None;
    for entry in std::fs::read_dir(dir).map_err(io(dir))? {
        let entry = entry.map_err(io(dir))?;
        if entry.file_name().to_string_lossy().starts_with(&prefix) && entry.path().is_dir() {
            case_dir = Some(entry.path());
            break;
        }
    }
    let case_dir = case_dir.ok_or_else(|| NescError::CaseNotFound { case, dir: dir.to_owned() })?;
    let mut runs = Vec::new();
    for entry in std::fs::read_dir(&case_dir).map_err(io(&case_dir))? {
        let path = entry.map_err(io(&case_dir))?.path();
        if parse_file_name(&path).is_some_and(|(c, _)| c == case) {
            runs.push(SimRun::load(&path)?);
        }
    }
    if runs.is_empty() {
        return Err(NescError::NoSimFiles { case, dir: case_dir });
    }
    runs.sort_by_key(|r| r.sim);
    Ok(runs)
}
