//! `mats info` and `mats diff`: inspect and compare recordings.

use anyhow::{anyhow, bail, Context, Result};
use mats::interface::mats_msgs::{EventKind, PhaseEvent};
use mats::record::compare::{self, DiffReport, Tolerances, Variable};
use mats::record::{read_info, BagInfo, OVERRIDES_ATTACHMENT};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `mats info`.
#[derive(clap::Args)]
pub struct InfoArgs {
    /// The recording (.mcap).
    pub bag: PathBuf,
    /// Print only the attached deck, as it was run (before overrides), e.g. to re-run it.
    #[arg(long)]
    pub deck: bool,
}

/// Arguments of `mats diff`.
#[derive(clap::Args)]
pub struct DiffArgs {
    /// The first recording.
    pub a: PathBuf,
    /// The second recording.
    pub b: PathBuf,
    /// Fail (exit status 1) when a difference exceeds a tolerance: `X` for every variable in
    /// its own unit (and event times in s), `NAME=X` for one variable (e.g. position_m=0.01,
    /// t_s=1e-6 for event times); repeatable.
    #[arg(long, value_name = "X|NAME=X")]
    pub tol: Vec<String>,
    /// Compare only this vehicle.
    #[arg(long, value_name = "NAME")]
    pub vehicle: Option<String>,
}

/// Run `mats info`.
pub fn info(args: InfoArgs) -> Result<()> {
    let info = read_info(&args.bag)?;
    if args.deck {
        let deck = info.deck().ok_or_else(|| anyhow!("{} has no deck attachment", args.bag.display()))?;
        print!("{}", String::from_utf8_lossy(&deck.data));
        return Ok(());
    }
    print!("{}", info_text(&info));
    if let Some(e) = &info.stopped_early {
        eprintln!("warning: {:#}", anyhow!(clone_error(e)));
    }
    Ok(())
}

/// A printable copy of a reader error (the error itself is not `Clone`).
fn clone_error(e: &mats::record::RecordError) -> String {
    let mut s = e.to_string();
    let mut src = std::error::Error::source(e);
    while let Some(c) = src {
        let _ = write!(s, ": {c}");
        src = c.source();
    }
    s
}

fn seconds(ns: u64) -> String {
    format!("{:.9} s", ns as f64 * 1e-9)
}

/// The `mats info` text.
fn info_text(info: &BagInfo) -> String {
    let mut o = String::new();
    let size = std::fs::metadata(&info.path).map(|m| m.len()).unwrap_or(0);
    let state = if info.finalized { "finalized" } else { "NOT finalized (cut short; completed chunks read)" };
    let _ = writeln!(o, "file:      {} ({size} bytes, {state})", info.path.display());
    let _ = writeln!(o, "profile:   {} (written by {})", info.profile, info.library);
    let meta = info.mats_metadata();
    let get = |k: &str| meta.and_then(|m| m.get(k)).map_or("?", String::as_str);
    let _ = writeln!(o, "epoch:     T = 0 at {} (deck: {})", get("epoch"), get("deck_epoch"));
    match (info.start_ns, info.end_ns) {
        (Some(a), Some(b)) => {
            let _ = writeln!(
                o,
                "time:      {} … {} since T = 0 (duration {})",
                seconds(a),
                seconds(b),
                seconds(info.duration_ns())
            );
        }
        _ => {
            let _ = writeln!(o, "time:      no messages");
        }
    }
    let _ = writeln!(o, "messages:  {}", info.message_count);
    let _ = writeln!(o, "\ntopics:");
    let wt = info.topics.iter().map(|t| t.topic.len()).max().unwrap_or(5).max(5);
    let wy = info.topics.iter().map(|t| t.type_name.len()).max().unwrap_or(4).max(4);
    let _ = writeln!(o, "  {:<wt$}  {:<wy$}  {:>9}", "topic", "type", "messages");
    for t in &info.topics {
        let _ = writeln!(o, "  {:<wt$}  {:<wy$}  {:>9}", t.topic, t.type_name, t.message_count);
    }
    for (name, m) in &info.metadata {
        let _ = writeln!(o, "\nmetadata `{name}`:");
        let wk = m.keys().map(String::len).max().unwrap_or(0);
        for (k, v) in m {
            let mut lines = v.lines();
            let _ = writeln!(o, "  {k:<wk$}  {}", lines.next().unwrap_or(""));
            for l in lines {
                let _ = writeln!(o, "  {:<wk$}  {l}", "");
            }
        }
    }
    let _ = writeln!(o, "\nattachments:");
    for a in &info.attachments {
        let _ = writeln!(o, "  {} ({}, {} bytes)", a.name, a.media_type, a.data.len());
    }
    if let Some(ov) = info.attachments.iter().find(|a| a.name == OVERRIDES_ATTACHMENT) {
        let _ = writeln!(o, "\noverrides (--set), applied to the deck below:");
        for l in String::from_utf8_lossy(&ov.data).lines() {
            let _ = writeln!(o, "  {l}");
        }
    }
    match info.deck() {
        Some(d) => {
            let _ = writeln!(o, "\ndeck `{}` (as run; `mats info --deck` prints it alone):", d.name);
            for l in String::from_utf8_lossy(&d.data).lines() {
                let _ = writeln!(o, "  | {l}");
            }
        }
        None => {
            let _ = writeln!(o, "\nno deck attached");
        }
    }
    o
}

/// Parses the `--tol` arguments.
fn tolerances(args: &[String]) -> Result<Tolerances> {
    let mut tol = Tolerances::default();
    let number = |s: &str, what: &str| -> Result<f64> {
        let x: f64 = s.trim().parse().with_context(|| format!("--tol {what}: `{s}` is not a number"))?;
        if x.is_nan() || x < 0.0 {
            bail!("--tol {what}: {x} must be a non-negative number");
        }
        Ok(x)
    };
    for a in args {
        match a.split_once('=') {
            Some((name, x)) => {
                let v = Variable::from_name(name.trim()).ok_or_else(|| {
                    let names: Vec<&str> = compare::DIFF_VARIABLES.iter().map(|v| v.name()).chain(["t_s"]).collect();
                    anyhow!("--tol {a}: unknown variable `{name}`; known: {}", names.join(", "))
                })?;
                tol.per_variable.push((v, number(x, a)?));
            }
            None => tol.all = Some(number(a, a)?),
        }
    }
    Ok(tol)
}

/// Run `mats diff`.
pub fn diff(args: DiffArgs) -> Result<()> {
    let tol = tolerances(&args.tol)?;
    let a = compare::read_run(&args.a)?;
    let b = compare::read_run(&args.b)?;
    for r in [&a, &b] {
        if let Some(e) = &r.truncated {
            eprintln!("warning: {}", clone_error(e));
        }
    }
    if let Some(v) = &args.vehicle {
        if !a.vehicles().contains(&v.as_str()) && !b.vehicles().contains(&v.as_str()) {
            bail!("vehicle `{v}` is in neither recording (first has: {})", a.vehicles().join(", "));
        }
    }
    let report = compare::diff(&a, &b, args.vehicle.as_deref());
    print!("{}", diff_text(&args, &report));
    if args.tol.is_empty() {
        return Ok(());
    }
    let violations = report.check(&tol);
    if violations.is_empty() {
        println!("\npass: every difference is within tolerance");
        return Ok(());
    }
    println!("\nFAIL: {} difference(s) beyond tolerance:", violations.len());
    for v in &violations {
        println!("  {v}");
    }
    bail!("{} and {} differ beyond tolerance ({} violations)", args.a.display(), args.b.display(), violations.len())
}

fn kind_name(kind: u8) -> &'static str {
    EventKind::ALL.iter().find(|(_, k)| u8::from(*k) == kind).map_or("?", |(n, _)| n)
}

fn event_cell(e: &Option<PhaseEvent>) -> String {
    match e {
        None => "—".to_string(),
        Some(e) => {
            let t = e.header.stamp.to_nanos() as f64 * 1e-9;
            let next = if e.next_phase != e.phase { format!("→{}", e.next_phase) } else { String::new() };
            let phase = format!("{}{next}", e.phase);
            format!("{t:>16.6}  {:<16} {phase:>6}", kind_name(e.kind))
        }
    }
}

/// The `mats diff` text.
fn diff_text(args: &DiffArgs, r: &DiffReport) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "a: {}\nb: {}", args.a.display(), args.b.display());
    for v in &r.only_in_a {
        let _ = writeln!(o, "vehicle `{v}` only in a");
    }
    for v in &r.only_in_b {
        let _ = writeln!(o, "vehicle `{v}` only in b");
    }
    for v in &r.vehicles {
        let _ = writeln!(
            o,
            "\nvehicle `{}`: {} states compared at equal times ({} only in a, {} only in b); last state at t = {} s (a), {} s (b)",
            v.vehicle,
            v.compared,
            v.only_a,
            v.only_b,
            v.end_t_s.0.map_or("—".into(), |t| t.to_string()),
            v.end_t_s.1.map_or("—".into(), |t| t.to_string()),
        );
        if v.variables.is_empty() {
            continue;
        }
        let _ = writeln!(
            o,
            "  {:<13} {:<5} {:>12} {:>12} {:>16} {:>24} {:>24}",
            "variable", "unit", "max |a-b|", "rms", "at t_s", "a", "b"
        );
        for d in &v.variables {
            let _ = writeln!(
                o,
                "  {:<13} {:<5} {:>12.4e} {:>12.4e} {:>16.6} {:>24.15e} {:>24.15e}",
                d.variable.name(),
                d.variable.unit(),
                d.max_abs,
                d.rms,
                d.t_s,
                d.a,
                d.b
            );
        }
    }
    if !r.events.is_empty() {
        let _ = writeln!(o, "\nevents (a | b):");
        let _ = writeln!(
            o,
            "  {:<10} {:>16}  {:<16} {:>6} | {:>16}  {:<16} {:>6} | {:>12}",
            "vehicle", "t_s", "kind", "phase", "t_s", "kind", "phase", "dt_s (b-a)"
        );
        for p in &r.events {
            let mark = if p.same_kind() { ' ' } else { '*' };
            let dt = p.dt_s().map_or("—".to_string(), |d| format!("{d:.3e}"));
            let _ = writeln!(
                o,
                "{mark} {:<10} {:<41} | {:<41} | {dt:>12}",
                if p.vehicle.is_empty() { "(run)" } else { &p.vehicle },
                event_cell(&p.a),
                event_cell(&p.b)
            );
        }
        if r.events.iter().any(|p| !p.same_kind()) {
            let _ = writeln!(o, "  (* = kind, phase or presence differs)");
        }
    }
    o
}
