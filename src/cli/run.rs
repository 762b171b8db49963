//! `mats run`: fly a deck and write its outputs: header.txt, print.txt, trajectory.csv,
//! summary.json and the recording run.mcap (unless `--no-record`).
//!
//! Ctrl-C and SIGTERM stop the run at its next step: the outputs written so far are flushed,
//! the recording is finalized, and the command fails with "stopped on request". A second
//! signal exits at once (the recording then keeps its completed chunks, without its summary).

use anyhow::{anyhow, Context, Result};
use mats::mission::run::PrintPoint;
use mats::mission::{Mission, PhaseEventRecord, RunError, Sink};
use mats::output::{write_summary_with, CsvSink, FanOut, TextPrint};
use mats::record::{Recorder, RecorderSink, RecordingInfo, RecordingStats, SinkOptions};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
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
    /// Do not record the run (no run.mcap).
    #[arg(long, conflicts_with = "record")]
    pub no_record: bool,
    /// Write the recording to PATH instead of <out>/run.mcap.
    #[arg(long, value_name = "PATH")]
    pub record: Option<PathBuf>,
    /// Run as a ROS 2 node: publish /clock, states, odometry, /tf and events, and answer the
    /// deck's guidance interrupts from an external node (lockstep).
    #[arg(long)]
    pub ros: bool,
    /// ROS 2 namespace of the topics.
    #[arg(long, default_value = "/mats", requires = "ros")]
    pub ros_namespace: String,
    /// DDS domain id.
    #[arg(long, default_value_t = 0, requires = "ros")]
    pub ros_domain: u16,
    /// Talk DDS on the loopback interface only.
    #[arg(long, requires = "ros")]
    pub ros_loopback: bool,
    /// Real-time mode: pace simulation time to FACTOR x the wall clock (1 when given without
    /// a value; 0 is lockstep). Guidance queries do not block: the newest valid command
    /// received is applied at the next interrupt. Put the deck before this flag.
    #[arg(long, value_name = "FACTOR", num_args = 0..=1, default_missing_value = "1", requires = "ros")]
    pub realtime: Option<f64>,
    /// Wall-clock seconds to wait for a guidance answer (real-time: without any answer) before
    /// the phase's timeout policy applies, for every guided phase (overrides the deck's
    /// `timeout_s`); 0 waits without limit.
    #[arg(long, value_name = "SECONDS", requires = "ros")]
    pub ros_timeout_s: Option<f64>,
}

/// Run `mats run`.
pub fn main(args: RunArgs) -> Result<()> {
    let stop = install_stop_handler()?;
    run(&args, &stop)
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

/// Cancels the run once Ctrl-C or SIGTERM has set the flag.
struct StopRequest(Arc<AtomicBool>);

impl Sink for StopRequest {
    fn print_point(&mut self, _p: &PrintPoint) -> std::io::Result<()> {
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
    fn cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Installs the Ctrl-C / SIGTERM handler: the first signal sets the returned flag, a second
/// one exits at once with status 130.
fn install_stop_handler() -> Result<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = Arc::clone(&flag);
    ctrlc::set_handler(move || {
        if f.swap(true, Ordering::Relaxed) {
            eprintln!("mats: second stop request: exiting now (the recording keeps its completed chunks)");
            std::process::exit(130);
        }
        eprintln!("mats: stop requested: finishing the outputs (again to exit at once)");
    })
    .context("installing the Ctrl-C/SIGTERM handler")?;
    Ok(flag)
}

/// What the recording says about this run (also used by `mats rerun`).
pub(crate) fn recording_info(deck: &Path, deck_text: &str, mission: &Mission, overrides: &[String]) -> RecordingInfo {
    let mut extra = BTreeMap::new();
    extra.insert("mission".to_string(), mission.name.clone());
    extra.insert("frame".to_string(), mission.frame.name().to_string());
    extra.insert("deck_epoch".to_string(), mission.epoch_text.clone());
    extra.insert("namespace".to_string(), SinkOptions::default().namespace);
    RecordingInfo {
        deck_name: file_name(deck),
        deck_text: deck_text.to_string(),
        overrides: overrides.to_vec(),
        command_line: std::env::args().collect(),
        mats_version: env!("CARGO_PKG_VERSION").to_string(),
        epoch: mission.epoch,
        extra_metadata: extra,
    }
}

fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(|| p.display().to_string(), |f| f.to_string_lossy().into_owned())
}

/// Load the deck; when it has an `[iterate]` section, solve it first and return the mission
/// with the solution's overrides appended (so the recording reproduces it), the overrides and
/// the iteration report. A search that does not converge is an error (the report is printed).
fn solve_iterator(args: &RunArgs, deck_text: &str) -> Result<(Mission, Vec<String>, Option<String>)> {
    let deck = args.deck.as_path();
    let name = file_name(deck);
    let mission = mats::deck::load_str_in(deck_text, &name, &args.overrides, deck.parent())?;
    if mission.iterate.is_none() {
        return Ok((mission, args.overrides.clone(), None));
    }
    let solution = mats::iterate::solve(&mission, &name, deck.parent())?;
    eprint!("{}", solution.report);
    if !solution.converged {
        anyhow::bail!("the iterator did not converge in {} trajectories", solution.trajectories);
    }
    let mut overrides = args.overrides.clone();
    overrides.extend(solution.overrides.iter().cloned());
    let mission = mats::deck::load_str_in(deck_text, &name, &overrides, deck.parent())?;
    Ok((mission, overrides, Some(solution.report)))
}

fn run(args: &RunArgs, stop: &Arc<AtomicBool>) -> Result<()> {
    let deck = args.deck.as_path();
    let deck_text = std::fs::read_to_string(deck).with_context(|| format!("cannot read deck {}", deck.display()))?;
    let (mut mission, overrides, iteration) = solve_iterator(args, &deck_text)?;
    if let Some(t) = args.ros_timeout_s {
        if !(t.is_finite() && t >= 0.0) {
            return Err(anyhow!("--ros-timeout-s {t} must be finite and >= 0"));
        }
        for g in mission.phases.iter_mut().filter_map(|p| p.guidance.as_mut()) {
            g.timeout_s = t;
        }
    }
    let realtime = match args.realtime {
        Some(f) if !(f.is_finite() && f >= 0.0) => return Err(anyhow!("--realtime {f} must be finite and >= 0")),
        Some(f) if f > 0.0 => Some(f),
        _ => None,
    };
    let stem = deck.file_stem().map_or_else(|| "mission".into(), |s| s.to_string_lossy().into_owned());
    let dir = args.out.clone().unwrap_or_else(|| Path::new("out").join(&stem));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating output directory {}", dir.display()))?;
    let create = |name: &str| -> Result<BufWriter<File>> {
        let p = dir.join(name);
        Ok(BufWriter::new(File::create(&p).with_context(|| format!("creating {}", p.display()))?))
    };
    if let Some(report) = &iteration {
        create("iterate.txt")?.write_all(report.as_bytes())?;
    }
    let header = mats::deck::header_print(&mission);
    create("header.txt")?.write_all(header.as_bytes())?;
    let mut print_out = create("print.txt")?;
    print_out.write_all(header.as_bytes())?;
    writeln!(print_out)?;
    let mut csv = CsvSink::new(create("trajectory.csv")?, &mission.output.csv_extra)?;
    let mut print = TextPrint::new(print_out, &mission.output.print);
    let mut stm = match mission.phases.iter().any(|p| p.variational) {
        true => Some(mats::output::StmCsv::new(create("stm.csv")?)?),
        false => None,
    };
    let mut stations = match mission.stations.is_empty() {
        false => {
            let partials = mission.phases.iter().any(|p| p.variational);
            Some(mats::output::StationsCsv::new(create("stations.csv")?, &mission.stations, &mission.body, partials)?)
        }
        true => None,
    };
    let record_path = (!args.no_record).then(|| args.record.clone().unwrap_or_else(|| dir.join("run.mcap")));
    let mut recorder = match &record_path {
        Some(path) => {
            let info = recording_info(deck, &deck_text, &mission, &overrides);
            let rec = Recorder::create(path, &info)?;
            Some(RecorderSink::new(rec, &mission, &SinkOptions::default())?)
        }
        None => None,
    };
    let mut progress =
        Progress { started: Instant::now(), bar: None, enabled: !args.quiet && std::io::stderr().is_terminal() };
    let mut stop_request = StopRequest(Arc::clone(stop));
    let mut pacer = match realtime {
        Some(f) => Some(mats::cosim::Pacer::new(f, mats::cosim::SystemClock::default())?),
        None => None,
    };
    let mut extra = serde_json::Map::new();
    let mut report: Vec<String> = Vec::new();
    let result = {
        let mut fan = FanOut::new();
        fan.push(&mut csv);
        fan.push(&mut print);
        if let Some(s) = stm.as_mut() {
            fan.push(s);
        }
        if let Some(s) = stations.as_mut() {
            fan.push(s);
        }
        if let Some(r) = recorder.as_mut() {
            fan.push(r);
        }
        fan.push(&mut progress);
        fan.push(&mut stop_request);
        if args.ros {
            let cfg = mats::ros::RosConfig {
                namespace: args.ros_namespace.clone(),
                domain_id: args.ros_domain,
                loopback_only: args.ros_loopback,
                frame_id: mission.frame.name().to_owned(),
                ..mats::ros::RosConfig::default()
            };
            let mut node = mats::ros::RosNode::start(cfg).context("starting the ROS 2 node")?;
            let mut links = mats::ros::VehicleLinks::new(&mut node, &mission).context("creating guidance links")?;
            let mut ros = mats::ros::RosSink::new(&mut node, &mission).context("creating publishers")?;
            if let Some(p) = pacer.as_mut() {
                // Before the publisher: a state goes out when it is due on the wall clock.
                fan.push(p);
            }
            // Before the first state goes out, so the peer has matched every topic by then.
            handshake_guided(&mut links, &mission)?;
            ros.settle_discovery();
            let result = {
                fan.push(&mut ros);
                match realtime {
                    None => {
                        let r = mats::mission::run_with_guidance(&mission, &mut fan, &mut links);
                        (r, None)
                    }
                    Some(_) => {
                        let mut rt = mats::cosim::RealtimeLink::new(
                            &mut links,
                            mats::cosim::SystemClock::default(),
                            mats::cosim::realtime::mission_validator(&mission),
                        );
                        let r = mats::mission::run_with_guidance(&mission, &mut fan, &mut rt);
                        (r, Some(rt.stats()))
                    }
                }
            };
            let (result, latch) = result;
            if let Err(e) = &result {
                ros.publish_error(&e.to_string());
            }
            ros.finish().context("publishing on ROS 2")?;
            let link_stats = match latch {
                Some(latch) => {
                    extra.insert("latch".into(), serde_json::to_value(latch)?);
                    report.push(format!(
                        "guidance (real-time): {} interrupts, {} commands latched, {} kept, {} superseded, {} rejected, {} stale, {} timeouts, {} disconnects",
                        latch.interrupts, latch.latched, latch.kept, latch.superseded, latch.rejected, latch.stale, latch.timeouts, latch.disconnects
                    ));
                    links.stats()
                }
                None => links.stats(),
            };
            let mut per_vehicle = serde_json::Map::new();
            for (name, s) in link_stats.iter().filter(|(_, s)| s.exchanges > 0) {
                per_vehicle.insert(name.clone(), serde_json::to_value(s)?);
                report.push(format!(
                    "guidance link `{name}`: {} queries, {} answered, {} timeouts, {} disconnects, {} stale, {} malformed",
                    s.exchanges, s.answered, s.timeouts, s.disconnects, s.stale, s.malformed
                ));
            }
            extra.insert("guidance".into(), serde_json::Value::Object(per_vehicle));
            result
        } else {
            mats::mission::run(&mission, &mut fan)
        }
    };
    if let Some(bar) = progress.bar.take() {
        bar.finish_and_clear();
    }
    if let Some(p) = &pacer {
        let s = p.stats();
        let mut v = serde_json::to_value(s)?;
        v["mean_lateness_s"] = s.mean_lateness_s().into();
        extra.insert("realtime".into(), v);
        report.push(format!(
            "realtime x{}: {} points paced, {:.3} s sim in {:.3} s wall; overruns: {} (max {:.3} ms, mean {:.3} ms late)",
            s.factor,
            s.paced_points,
            s.sim_span_s,
            s.wall_span_s,
            s.overruns,
            s.max_lateness_s * 1e3,
            s.mean_lateness_s() * 1e3
        ));
    }
    for line in &report {
        eprintln!("{line}");
    }
    // Flush and finalize everything, whether the run succeeded or not, before reporting.
    let stopped = stop.load(Ordering::Relaxed);
    if let (Err(e), Some(r)) = (&result, recorder.as_mut()) {
        let why = if stopped { format!("stopped on request: {e}") } else { e.to_string() };
        r.record_error(&why);
    }
    let recording = recorder.map(RecorderSink::finish);
    let csv_done = csv.finish().context("writing trajectory.csv");
    let print_done = print.finish().context("writing print.txt");
    let summary = match (result, recording) {
        (Err(RunError::Cancelled { vehicle, phase, t_s, .. }), Some(Err(e))) => {
            return Err(anyhow!(e)).context(format!(
                "the recording failed, so the run was stopped at t = {t_s} s (vehicle `{vehicle}`, phase {phase}); outputs so far are in {}",
                dir.display()
            ));
        }
        (Err(RunError::Cancelled { vehicle, phase, t_s, .. }), recording) if stopped => {
            let rec = match recording {
                Some(Ok(stats)) => format!("; recording {} finalized", describe(&stats)),
                _ => String::new(),
            };
            return Err(anyhow!(
                "stopped on request at t = {t_s} s (vehicle `{vehicle}`, phase {phase}); outputs so far are in {}{rec}",
                dir.display()
            ));
        }
        (Err(e), recording) => {
            if let Some(Err(r)) = recording {
                eprintln!("mats: the recording failed as well: {:#}", anyhow!(r));
            }
            return Err(anyhow!(e)).context(format!(
                "run of {} stopped; outputs so far are in {}",
                deck.display(),
                dir.display()
            ));
        }
        (Ok(_), Some(Err(e))) => {
            return Err(anyhow!(e)).context("the run finished but its recording failed");
        }
        (Ok(summary), recording) => {
            csv_done?;
            print_done?;
            if let Some(Ok(stats)) = recording {
                eprintln!("recording {}", describe(&stats));
            }
            summary
        }
    };
    write_summary_with(&mission, &summary, extra, create("summary.json")?).context("writing summary.json")?;
    for snap in mats::mission::snapshot::saved(&mission, &summary.phase_ends) {
        let path = dir.join(snap.file_name());
        snap.write(&path)?;
        eprintln!("saved {}", path.display());
    }
    for (name, f) in &summary.finals {
        eprintln!(
            "{name}: t = {} s, phase {}, r = [{:.3}, {:.3}, {:.3}] m, v = [{:.6}, {:.6}, {:.6}] m/s, mass {} kg",
            f.t_s, f.phase, f.r_m[0], f.r_m[1], f.r_m[2], f.v_m_s[0], f.v_m_s[1], f.v_m_s[2], f.mass_kg
        );
    }
    eprintln!("outputs in {} ({} steps, {} rhs evaluations)", dir.display(), summary.steps, summary.rhs_evaluations);
    Ok(())
}

/// The start-up handshake of every vehicle that has guided phases, before the run: the peer
/// has then discovered the engine's topics before the first state is published (volatile
/// topics lose what was sent before), and real-time pacing does not start with a discovery
/// wait. A peer that does not answer within the phase's timeout is reported and the run goes
/// on (lockstep: the first interrupt retries the handshake and its policy applies;
/// real-time: commands are latched whenever they come).
fn handshake_guided(links: &mut mats::ros::VehicleLinks, mission: &Mission) -> Result<()> {
    for (vi, v) in mission.vehicles.iter().enumerate() {
        let timeout = mission.phases.iter().filter(|p| p.vehicle == vi).find_map(|p| p.guidance.as_ref());
        let Some(g) = timeout else { continue };
        if !links.handshake(&v.name, g.timeout_s).context("guidance handshake")? {
            eprintln!(
                "mats: no guidance peer answered the handshake of `{}` within {} s; running on",
                v.name, g.timeout_s
            );
        }
    }
    Ok(())
}

/// "PATH (N messages, B bytes)".
fn describe(stats: &RecordingStats) -> String {
    format!("{} ({} messages, {} bytes)", stats.path.display(), stats.message_count, stats.bytes)
}
