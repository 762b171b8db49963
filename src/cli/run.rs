//! `mats run`: fly a deck and write its outputs.

use anyhow::{Context, Result};
use mats::mission::run::PrintPoint;
use mats::mission::{PhaseEventRecord, Sink};
use mats::output::{write_summary, CsvSink, FanOut, TextPrint};
use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Arguments of `mats run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// The mission deck (TOML).
    pub deck: PathBuf,
    /// Output directory [default: out/<deck stem>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override any deck input by its path, e.g. --set phase.20.print_interval_s=1.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Do not show a progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Run `mats run`.
pub fn main(args: RunArgs) -> Result<()> {
    run(&args.deck, args.out, &args.overrides, args.quiet)
}

/// Shows a spinner with the simulation time once a run has lasted a second.
struct Progress {
    started: Instant,
    bar: Option<indicatif::ProgressBar>,
    enabled: bool,
}

impl Progress {
    fn tick(&mut self, vehicle: &str, t_s: f64) {
        if !self.enabled || self.started.elapsed() < Duration::from_secs(1) {
            return;
        }
        let bar = self.bar.get_or_insert_with(|| {
            let b = indicatif::ProgressBar::new_spinner();
            b.enable_steady_tick(Duration::from_millis(200));
            b
        });
        bar.set_message(format!("{vehicle}: t = {t_s:.1} s"));
    }
}

impl Sink for Progress {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        self.tick(p.vehicle, p.d.s.t_s);
        Ok(())
    }
    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        self.tick(&e.vehicle, e.t_s);
        Ok(())
    }
}

fn run(deck: &Path, out: Option<PathBuf>, overrides: &[String], quiet: bool) -> Result<()> {
    let mission = mats::deck::load_file(deck, overrides)?;
    let stem = deck.file_stem().map_or_else(|| "mission".into(), |s| s.to_string_lossy().into_owned());
    let dir = out.unwrap_or_else(|| Path::new("out").join(&stem));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating output directory {}", dir.display()))?;
    let create = |name: &str| -> Result<BufWriter<File>> {
        let p = dir.join(name);
        Ok(BufWriter::new(File::create(&p).with_context(|| format!("creating {}", p.display()))?))
    };
    let header = mats::deck::header_print(&mission);
    create("header.txt")?.write_all(header.as_bytes())?;
    let mut print_out = create("print.txt")?;
    print_out.write_all(header.as_bytes())?;
    writeln!(print_out)?;
    let mut csv = CsvSink::new(create("trajectory.csv")?, &mission.output.csv_extra)?;
    let mut print = TextPrint::new(print_out, &mission.output.print);
    let mut progress =
        Progress { started: Instant::now(), bar: None, enabled: !quiet && std::io::stderr().is_terminal() };
    let result = {
        let mut fan = FanOut::new();
        fan.push(&mut csv);
        fan.push(&mut print);
        fan.push(&mut progress);
        mats::mission::run(&mission, &mut fan)
    };
    if let Some(bar) = progress.bar.take() {
        bar.finish_and_clear();
    }
    // Flush whatever was written, whether the run succeeded or not.
    csv.finish().context("writing trajectory.csv")?;
    print.finish().context("writing print.txt")?;
    let summary = result
        .with_context(|| format!("run of {} stopped; outputs so far are in {}", deck.display(), dir.display()))?;
    write_summary(&mission, &summary, create("summary.json")?).context("writing summary.json")?;
    for (name, f) in &summary.finals {
        eprintln!(
            "{name}: t = {} s, phase {}, r = [{:.3}, {:.3}, {:.3}] m, v = [{:.6}, {:.6}, {:.6}] m/s, mass {} kg",
            f.t_s, f.phase, f.r_m[0], f.r_m[1], f.r_m[2], f.v_m_s[0], f.v_m_s[1], f.v_m_s[2], f.mass_kg
        );
    }
    eprintln!("outputs in {} ({} steps, {} rhs evaluations)", dir.display(), summary.steps, summary.rhs_evaluations);
    Ok(())
}
