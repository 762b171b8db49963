//! `summary.json` (contract): final state per vehicle and every phase event.

use crate::mission::{Mission, RunSummary};
use serde_json::{json, Map, Value};

/// Write the summary of a run as pretty JSON.
pub fn write_summary(mission: &Mission, summary: &RunSummary, out: impl std::io::Write) -> std::io::Result<()> {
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
    serde_json::to_writer_pretty(out, &doc).map_err(std::io::Error::other)
}
