//! `summary.json` (contract): final state per vehicle and every phase event.

use crate::mission::{Mission, RunSummary};
use serde_json::{json, Map, Value};

/// Write the summary of a run as pretty JSON.
pub fn write_summary(mission: &Mission, summary: &RunSummary, out: impl std::io::Write) -> std::io::Result<()> {
    write_summary_with(mission, summary, Map::new(), out)
}

/// [`write_summary`] with extra top-level keys (e.g. `guidance` link counters, `realtime`
/// pacing statistics of `mats run --ros`).
pub fn write_summary_with(
    mission: &Mission,
    summary: &RunSummary,
    extra: Map<String, Value>,
    out: impl std::io::Write,
) -> std::io::Result<()> {
    let mut vehicles = Map::new();
    for (name, f) in &summary.finals {
        vehicles.insert(name.clone(), json!({ "final": f }));
    }
    let doc = json!({
        "mission": mission.name,
        "epoch": mission.epoch_text,
        "frame": mission.frame.name(),
        "vehicles": Value::Object(vehicles),
        "events": summary.events,
        "iterations": [],
        "stats": { "steps": summary.steps, "rhs_evaluations": summary.rhs_evaluations },
    });
    let mut doc = doc;
    if let Value::Object(m) = &mut doc {
        m.extend(extra);
    }
    serde_json::to_writer_pretty(out, &doc).map_err(std::io::Error::other)
}
