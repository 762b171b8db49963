//! `mats replay BAG`: publish a recording on ROS 2 with its recorded timing, `/clock`
//! included, for people without the ROS 2 CLI (`ros2 bag play` does the same with it).
//! Ctrl-C or SIGTERM stops the replay.

use anyhow::{anyhow, bail, Context, Result};
use mats::record::{read_info, read_messages};
use mats::ros::{ReplayMessage, ReplayOptions};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Arguments of `mats replay`.
#[derive(clap::Args)]
pub struct ReplayArgs {
    /// The recording (.mcap).
    pub bag: PathBuf,
    /// Playback rate: 1 real time, 2 twice as fast, 0 as fast as possible.
    #[arg(long, default_value_t = 1.0)]
    pub rate: f64,
    /// Start at this log time, s since T = 0 (earlier messages skipped, /tf_static kept).
    #[arg(long, default_value_t = 0.0, value_name = "T")]
    pub start: f64,
    /// Publish only these topics (default: all).
    #[arg(long, num_args = 1.., value_name = "TOPIC")]
    pub topics: Vec<String>,
    /// Start again from the beginning (or --start) at the end, until stopped.
    #[arg(long = "loop")]
    pub repeat: bool,
    /// Wall time to wait for subscribers to match before the first message, s.
    #[arg(long, default_value_t = 1.0, value_name = "S")]
    pub wait: f64,
    /// ROS 2 namespace of the node (the topics are published as recorded).
    #[arg(long, default_value = "/mats")]
    pub ros_namespace: String,
    /// DDS domain id.
    #[arg(long, default_value_t = 0)]
    pub ros_domain: u16,
    /// Talk DDS on the loopback interface only.
    #[arg(long)]
    pub ros_loopback: bool,
}

/// The messages of one pass over `bag`; a recording cut short ends the pass at the cut (with
/// a warning, once per pass).
fn pass(bag: &Path) -> Result<impl Iterator<Item = ReplayMessage>> {
    let mut iter = read_messages(bag)?;
    let path = bag.to_path_buf();
    Ok(std::iter::from_fn(move || match iter.next()? {
        Ok(m) => Some(ReplayMessage {
            topic: m.topic.to_string(),
            type_name: m.type_name.to_string(),
            log_time_ns: m.log_time_ns,
            cdr: m.data,
        }),
        Err(e) => {
            eprintln!("warning: {}: {e}", path.display());
            None
        }
    }))
}

/// Run `mats replay`.
pub fn main(args: ReplayArgs) -> Result<()> {
    let info = read_info(&args.bag)?;
    let known: Vec<&str> = info.topics.iter().map(|t| t.topic.as_str()).collect();
    for t in &args.topics {
        if !known.contains(&t.as_str()) {
            bail!("--topics {t}: not in {}; it has: {}", args.bag.display(), known.join(", "));
        }
    }
    let topics: Vec<(String, String)> = info.topics.iter().map(|t| (t.topic.clone(), t.type_name.clone())).collect();
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed)).context("installing the Ctrl-C handler")?;
    let opts = ReplayOptions {
        rate: args.rate,
        discovery_wait_s: args.wait,
        stop: Some(Arc::clone(&stop)),
        start_s: args.start,
        topics: args.topics.clone(),
    };
    let cfg = mats::ros::RosConfig {
        namespace: args.ros_namespace.clone(),
        domain_id: args.ros_domain,
        loopback_only: args.ros_loopback,
        node_name: "replay".to_owned(),
        ..mats::ros::RosConfig::default()
    };
    let mut node = mats::ros::RosNode::start(cfg).context("starting the ROS 2 node")?;
    let bag = args.bag.clone();
    let mut first = true;
    let mut failed: Option<anyhow::Error> = None;
    let next_pass = || {
        if !first && !args.repeat {
            return None;
        }
        first = false;
        match pass(&bag) {
            Ok(p) => Some(p),
            Err(e) => {
                failed = Some(e);
                None
            }
        }
    };
    let stats = mats::ros::replay_passes(&mut node, &topics, next_pass, &opts).context("replaying")?;
    if let Some(e) = failed {
        return Err(e);
    }
    eprintln!(
        "replayed {}: {} messages on {} topics in {} pass(es){}{}{}",
        args.bag.display(),
        stats.published,
        stats.topics,
        stats.passes,
        if stats.skipped > 0 { format!(", {} skipped (not little-endian CDR)", stats.skipped) } else { String::new() },
        if stats.dropped > 0 { format!(", {} dropped (send window full)", stats.dropped) } else { String::new() },
        if stats.stopped { ", stopped on request" } else { "" },
    );
    if stats.published == 0 && !stats.stopped {
        return Err(anyhow!("nothing was published: no message at or after --start {} s on the topics", args.start));
    }
    Ok(())
}
