//! `mats rerun BAG`: re-fly the deck attached to a recording and compare.
//!
//! Offline (the default), the recorded guidance commands answer the interrupts in place of the
//! node that gave them ([`RecordedGuidance`], no ROS, no wall clock), the new run is recorded
//! to `<out>/rerun.mcap`, and every recorded state is compared bit for bit with the new one
//! ([`compare::first_divergence`]); the guidance commands are compared as bytes. The first
//! divergence is printed and the command fails; otherwise it prints
//! `identical: N states, M commands`.
//!
//! With `--ros` the deck is flown against a live guidance node instead (as `mats run --ros`),
//! and the `mats diff` report of the recording against the new run is printed; `--tol` makes
//! that a pass/fail check.

use anyhow::{anyhow, bail, Context, Result};
use mats::interface::mats_msgs::GuidanceCommand;
use mats::interface::RosMessage;
use mats::mission::{Mission, RunSummary};
use mats::output::FanOut;
use mats::record::compare::{self, first_divergence};
use mats::record::{read_info, read_messages, RecordedGuidance, Recorder, RecorderSink, SinkOptions};
use mats::record::{RecordingStats, OVERRIDES_ATTACHMENT};
use std::path::{Path, PathBuf};

/// Arguments of `mats rerun`.
#[derive(clap::Args)]
pub struct RerunArgs {
    /// The recording (.mcap) whose deck and guidance commands are re-run.
    pub bag: PathBuf,
    /// Output directory of the new recording, rerun.mcap [default: out/rerun-<bag stem>/].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// More overrides, applied after the recorded ones (a what-if: the recorded commands then
    /// answer a changed deck, and the comparison shows what changed).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub overrides: Vec<String>,
    /// Directory that relative paths in the deck (SPK kernels) are relative to [default: the
    /// current directory].
    #[arg(long, value_name = "DIR")]
    pub deck_dir: Option<PathBuf>,
    /// Print only the verdict line.
    #[arg(long)]
    pub quiet: bool,
    /// Fly against a live ROS 2 guidance node instead of the recorded commands and print how
    /// the new run differs from the recording.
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
    /// With --ros: fail when a difference exceeds a tolerance (as `mats diff --tol`).
    #[arg(long, value_name = "X|NAME=X", requires = "ros")]
    pub tol: Vec<String>,
}

/// The deck and overrides of a recording.
struct RecordedDeck {
    name: String,
    text: String,
    overrides: Vec<String>,
}

fn recorded_deck(bag: &Path) -> Result<RecordedDeck> {
    let info = read_info(bag)?;
    let deck = info.deck().ok_or_else(|| {
        anyhow!(
            "{} has no deck attachment (application/toml): it was not recorded by `mats run`, so it cannot be re-run",
            bag.display()
        )
    })?;
    let text = String::from_utf8(deck.data.clone())
        .map_err(|e| anyhow!("{}: the deck attachment `{}` is not UTF-8: {e}", bag.display(), deck.name))?;
    let overrides = info
        .attachments
        .iter()
        .find(|a| a.name == OVERRIDES_ATTACHMENT)
        .map(|a| String::from_utf8_lossy(&a.data).lines().filter(|l| !l.is_empty()).map(str::to_string).collect())
        .unwrap_or_default();
    Ok(RecordedDeck { name: deck.name.clone(), text, overrides })
}

/// Run `mats rerun`.
pub fn main(args: RerunArgs) -> Result<()> {
    let bag = args.bag.as_path();
    let deck = recorded_deck(bag)?;
    let mut overrides = deck.overrides.clone();
    overrides.extend(args.overrides.iter().cloned());
    let mission = mats::deck::load_str_in(&deck.text, &deck.name, &overrides, args.deck_dir.as_deref())
        .with_context(|| format!("loading the deck attached to {}", bag.display()))?;
    let stem = bag.file_stem().map_or_else(|| "bag".into(), |s| s.to_string_lossy().into_owned());
    let dir = args.out.clone().unwrap_or_else(|| Path::new("out").join(format!("rerun-{stem}")));
    std::fs::create_dir_all(&dir).with_context(|| format!("creating output directory {}", dir.display()))?;
    let new_bag = dir.join("rerun.mcap");
    if new_bag.canonicalize().ok().is_some_and(|p| bag.canonicalize().is_ok_and(|b| b == p)) {
        bail!("the new recording {} would overwrite the one re-run; give another --out", new_bag.display());
    }
    let info = crate::cli::run::recording_info(Path::new(&deck.name), &deck.text, &mission, &overrides);
    let recorder = Recorder::create(&new_bag, &info)?;
    let mut sink = RecorderSink::new(recorder, &mission, &SinkOptions { namespace: args.ros_namespace.clone() })?;
    if args.ros {
        let result = fly_ros(&args, &mission, &mut sink);
        finish(sink, result.map(|_| ()))?;
        let diff = crate::cli::bag::DiffArgs { a: args.bag.clone(), b: new_bag, tol: args.tol.clone(), vehicle: None };
        return crate::cli::bag::diff(diff);
    }
    let mut link = RecordedGuidance::from_recording(bag)
        .with_context(|| format!("reading the guidance commands of {}", bag.display()))?;
    let result = mats::mission::run_with_guidance(&mission, &mut sink, &mut link);
    // A recorded run that stopped on an error stops the same way again: compare what there is.
    let run_error = result.err().map(|e| format!("{:#}", anyhow!(e)));
    finish(sink, Ok(()))?;
    let old = compare::read_run(bag)?;
    if let Some(e) = &old.truncated {
        eprintln!("warning: {e}; comparing the states before the cut");
    }
    let new = compare::read_run(&new_bag)?;
    let states = old.states.len();
    let commands = (guidance_commands(bag)?, guidance_commands(&new_bag)?);
    if !args.quiet {
        println!("re-ran {} ({} with {} override(s))", bag.display(), deck.name, overrides.len());
        println!("new recording: {}", new_bag.display());
        if let Some(e) = &run_error {
            println!("the re-run stopped on an error: {e}");
        }
    }
    if let Some(d) = first_divergence(&old.states, &new.states) {
        println!("first divergence: {d}");
        bail!(
            "the re-run of {} diverges from the recording at t = {} s (vehicle `{}`)",
            bag.display(),
            d.t_s,
            d.vehicle
        );
    }
    if let Some(i) = commands.0.iter().zip(&commands.1).position(|(a, b)| a != b) {
        println!(
            "guidance command {} of the recording differs from the re-run's (recorded at {} ns)",
            i + 1,
            commands.0[i].0
        );
        bail!("the re-run of {} answers guidance differently", bag.display());
    }
    if commands.0.len() != commands.1.len() {
        println!("{} guidance commands recorded, {} in the re-run", commands.0.len(), commands.1.len());
        bail!("the re-run of {} has another number of guidance commands", bag.display());
    }
    println!("identical: {states} states, {} commands", commands.0.len());
    Ok(())
}

/// (log time, topic, CDR bytes) of every guidance command of a recording, in file order.
fn guidance_commands(bag: &Path) -> Result<Vec<(u64, String, Vec<u8>)>> {
    let mut out = Vec::new();
    for m in read_messages(bag)? {
        let Ok(m) = m else { break };
        if &*m.type_name == GuidanceCommand::SCHEMA.name {
            out.push((m.log_time_ns, m.topic.to_string(), m.data));
        }
    }
    Ok(out)
}

/// Finishes the new recording; a run error comes first, the recording's own error second.
fn finish(sink: RecorderSink, result: Result<()>) -> Result<RecordingStats> {
    let recording = sink.finish();
    result?;
    Ok(recording?)
}

/// Flies the deck against a live guidance node, recording into `sink`.
fn fly_ros(args: &RerunArgs, mission: &Mission, sink: &mut RecorderSink) -> Result<RunSummary> {
    let cfg = mats::ros::RosConfig {
        namespace: args.ros_namespace.clone(),
        domain_id: args.ros_domain,
        loopback_only: args.ros_loopback,
        frame_id: mission.frame.name().to_owned(),
        ..mats::ros::RosConfig::default()
    };
    let mut node = mats::ros::RosNode::start(cfg).context("starting the ROS 2 node")?;
    let mut links = mats::ros::VehicleLinks::new(&mut node, mission).context("creating guidance links")?;
    let mut ros = mats::ros::RosSink::new(&mut node, mission).context("creating publishers")?;
    let result = {
        let mut fan = FanOut::new();
        fan.push(sink);
        fan.push(&mut ros);
        mats::mission::run_with_guidance(mission, &mut fan, &mut links)
    };
    ros.finish().context("publishing on ROS 2")?;
    result.context("the run against the live guidance node stopped")
}
