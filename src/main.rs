//! The `mats` command line: run, check and inspect mission decks and recordings.

mod cli;

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Mission analysis and trajectory simulation.
#[derive(Parser)]
#[command(name = "mats", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a mission deck and write trajectory.csv, print.txt, summary.json into --out.
    Run(cli::run::RunArgs),
    /// Validate a deck and print the header (the fully resolved inputs) without running.
    Check {
        /// The mission deck (TOML).
        deck: PathBuf,
        /// Override any deck input by its path.
        #[arg(long = "set", value_name = "PATH=VALUE")]
        overrides: Vec<String>,
    },
    /// List the variables of the symbol table (name, unit, meaning).
    Vars,
    /// Print environment model values (atmosphere, gravity, ephemeris) as CSV.
    #[command(subcommand_required = false)]
    Env(cli::env::EnvArgs),
    /// Show a recording's topics, message counts, duration, attached deck and metadata.
    Info(cli::bag::InfoArgs),
    /// Compare two recordings per vehicle and variable; --tol makes it a pass/fail check.
    Diff(cli::bag::DiffArgs),
    /// Fly the NASA NESC atmospheric check cases 1–8 and compare with the reference envelope.
    Nesc(cli::nesc::NescArgs),
    /// Re-fly a recording's deck with its recorded guidance commands and compare bit for bit
    /// (--ros: against a live guidance node, reporting the differences).
    Rerun(cli::rerun::RerunArgs),
    /// Publish a recording on ROS 2 with its recorded timing (scaled by --rate), /clock included.
    Replay(cli::replay::ReplayArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => cli::run::main(args),
        Command::Check { deck, overrides } => check(&deck, &overrides),
        Command::Vars => vars(),
        Command::Env(args) => cli::env::main(args),
        Command::Info(args) => cli::bag::info(args),
        Command::Diff(args) => cli::bag::diff(args),
        Command::Nesc(args) => cli::nesc::main(args),
        Command::Rerun(args) => cli::rerun::main(args),
        Command::Replay(args) => cli::replay::main(args),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn vars() -> Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{:<18} {:<8} meaning", "name", "unit")?;
    for v in mats::vars::Var::ALL {
        writeln!(out, "{:<18} {:<8} {}", v.name(), v.unit(), v.doc())?;
    }
    Ok(())
}

fn check(deck: &Path, overrides: &[String]) -> Result<()> {
    let mission = mats::deck::load_file(deck, overrides)?;
    print!("{}", mats::deck::header_print(&mission));
    Ok(())
}
