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

/// Keeps the derived state of every print point (the vehicle's name is dropped).
#[derive(Default)]
pub struct Points(pub Vec<mats::vars::Derived>);

impl Sink for Points {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        self.0.push(*p.d);
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}
