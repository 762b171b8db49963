//! Fly a check-case deck with the engine and compare its time history with the envelope.

use super::{compare, Candidate, CandidateSample, Comparison, Envelope, NescError, Tolerances};
use crate::mission::run::PrintPoint;
use crate::mission::{Mission, PhaseEventRecord, RunSummary, Sink};
use std::path::{Path, PathBuf};

/// Collects one [`CandidateSample`] per distinct print time.
#[derive(Default)]
struct Collect {
    samples: Vec<CandidateSample>,
}

impl Sink for Collect {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        let d = p.d;
        if self.samples.last().is_some_and(|s| s.t_s >= d.s.t_s) {
            return Ok(());
        }
        let e = d.euler_ned;
        self.samples.push(CandidateSample {
            t_s: d.s.t_s,
            alt_m: d.geo.alt_m,
            lat_rad: d.geo.lat_rad,
            lon_rad: d.geo.lon_rad,
            v_ned_m_s: d.v_ned_m_s.into(),
            euler_321_rad: [e.yaw_rad, e.pitch_rad, e.roll_rad],
            omega_body_wrt_inertial_rad_s: d.s.omega_body_rad_s.into(),
        });
        Ok(())
    }

    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

/// A check case flown: the comparison with the envelope and the run's statistics.
pub struct CaseResult {
    /// mats against the envelope of the participating simulations.
    pub comparison: Comparison,
    /// Steps and right-hand-side evaluations of the run.
    pub summary: RunSummary,
}

/// The deck of case `case` in `deck_dir` (`atmos_NN.toml`).
pub fn deck_path(deck_dir: &Path, case: u8) -> PathBuf {
    deck_dir.join(format!("atmos_{case:02}.toml"))
}

/// The decks shipped with mats: `<crate>/launch_configs/nesc`.
pub fn default_deck_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/nesc")
}

/// Fly `mission` (its print points are the samples) and return its time history.
pub fn fly(mission: &Mission) -> Result<(Candidate, RunSummary), NescError> {
    let mut sink = Collect::default();
    let summary = crate::mission::run(mission, &mut sink).map_err(|e| NescError::Run(Box::new(e)))?;
    Ok((Candidate::from_samples(&sink.samples)?, summary))
}

/// Load the deck of `case` from `deck_dir`, fly it, and compare it with the envelope built from
/// the reference files in `data_dir` at the default [`Tolerances`].
pub fn run_case(case: u8, deck_dir: &Path, data_dir: &Path) -> Result<CaseResult, NescError> {
    let envelope = Envelope::load(data_dir, case)?;
    let mission = crate::deck::load_file(&deck_path(deck_dir, case), &[]).map_err(|e| NescError::Deck(Box::new(e)))?;
    let (candidate, summary) = fly(&mission)?;
    Ok(CaseResult { comparison: compare(&envelope, &candidate, &Tolerances::default()), summary })
}
