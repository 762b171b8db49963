//! `mats nesc`: fly the NASA NESC atmospheric check cases and print mats against the envelope
//! of the participating simulations, one table per case.

use anyhow::{bail, Result};
use mats::nesc::{data_dir, default_deck_dir, report, run_case};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `mats nesc`.
#[derive(clap::Args)]
pub struct NescArgs {
    /// Cases to fly (1–8) [default: all].
    pub cases: Vec<u8>,
    /// Folder of the decks atmos_NN.toml [default: the shipped launch_configs/nesc].
    #[arg(long)]
    pub decks: Option<PathBuf>,
    /// Folder holding the Atmos_NN_* reference folders [default: $MATS_NESC_DIR or the
    /// shipped tests/reference/nesc].
    #[arg(long)]
    pub data: Option<PathBuf>,
}

/// Run `mats nesc`: exits non-zero when any case leaves its envelope.
pub fn main(args: NescArgs) -> Result<()> {
    let cases = if args.cases.is_empty() { (1..=8).collect() } else { args.cases };
    let decks = args.decks.unwrap_or_else(default_deck_dir);
    let data = args.data.unwrap_or_else(data_dir);
    let mut failed = Vec::new();
    for case in cases {
        let started = Instant::now();
        let r = run_case(case, &decks, &data)?;
        let wall = started.elapsed();
        print!("{}", report(std::slice::from_ref(&r.comparison)));
        println!(
            "  run: {} steps, {} rhs evaluations, {:.1} ms wall (engine and comparison)\n",
            r.summary.steps,
            r.summary.rhs_evaluations,
            wall.as_secs_f64() * 1e3
        );
        if !r.comparison.passed() {
            failed.push(case);
        }
    }
    if !failed.is_empty() {
        bail!("cases {failed:?} left their envelopes");
    }
    Ok(())
}
