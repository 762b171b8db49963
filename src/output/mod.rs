//! Output sinks: `trajectory.csv`, the fixed-width text print, `stm.csv`, `stations.csv` and
//! `summary.json` (the contract in ARCHITECTURE.md). Sinks receive print points and phase
//! events from the run loop; beyond the symbol table they compute only the radar
//! observations of `stations.csv`.

mod csv;
mod print;
mod stations;
mod stm;
mod summary;

pub use self::csv::CsvSink;
pub use print::TextPrint;
pub use stations::StationsCsv;
pub use stm::StmCsv;
pub use summary::{write_summary, write_summary_with};

use crate::mission::run::PrintPoint;
use crate::mission::{PhaseEventRecord, Sink};

/// Several sinks fed in order.
#[derive(Default)]
pub struct FanOut<'a> {
    sinks: Vec<&'a mut dyn Sink>,
}

impl<'a> FanOut<'a> {
    /// An empty fan-out.
    pub fn new() -> Self {
        FanOut { sinks: Vec::new() }
    }

    /// Add a sink.
    pub fn push(&mut self, s: &'a mut dyn Sink) {
        self.sinks.push(s);
    }
}

impl Sink for FanOut<'_> {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        self.sinks.iter_mut().try_for_each(|s| s.print_point(p))
    }

    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        self.sinks.iter_mut().try_for_each(|s| s.event(e))
    }

    fn guidance(
        &mut self,
        query: &crate::cosim::GuidanceQuery,
        applied: Option<&crate::cosim::Command>,
    ) -> std::io::Result<()> {
        self.sinks.iter_mut().try_for_each(|s| s.guidance(query, applied))
    }

    fn guidance_answer(
        &mut self,
        query: &crate::cosim::GuidanceQuery,
        answer: &crate::cosim::Command,
    ) -> std::io::Result<()> {
        self.sinks.iter_mut().try_for_each(|s| s.guidance_answer(query, answer))
    }

    fn cancelled(&self) -> bool {
        self.sinks.iter().any(|s| s.cancelled())
    }
}
