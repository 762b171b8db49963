//! Sinks shared by the integration tests.

use mats::mission::run::PrintPoint;
use mats::mission::{PhaseEventRecord, Sink};

/// Keeps every phase event, ignores print points.
#[derive(Default)]
pub struct Events(pub Vec<PhaseEventRecord>);

impl Sink for Events {
    fn print_point(&mut self, _p: &PrintPoint) -> std::io::Result<()> {
        Ok(())
    }
    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        self.0.push(e.clone());
        Ok(())
    }
}
