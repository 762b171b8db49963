//! `trajectory.csv`: one row per print point per vehicle.

use crate::mission::run::PrintPoint;
use crate::mission::{PhaseEventRecord, Sink};
use crate::vars::Var;
use std::io::Write;

/// The fixed leading columns of `trajectory.csv` (contract).
pub const FIXED_COLUMNS: &[Var] =
    &[Var::TimeS, Var::X, Var::Y, Var::Z, Var::Vx, Var::Vy, Var::Vz, Var::Mass, Var::Alt, Var::Lat, Var::Lon];

/// Writes print points as CSV rows: `vehicle,phase,` then the fixed columns, then extras.
/// Floats are written with Rust's shortest round-trip representation, so the file reproduces
/// the computed values bit for bit.
pub struct CsvSink<W: Write> {
    out: W,
    extra: Vec<Var>,
    row: String,
}

impl<W: Write> CsvSink<W> {
    /// A CSV sink writing to `out`, with `extra` columns after the fixed ones; writes the header.
    pub fn new(mut out: W, extra: &[Var]) -> std::io::Result<Self> {
        let mut header = String::from("vehicle,phase");
        for v in FIXED_COLUMNS.iter().chain(extra.iter().filter(|v| !FIXED_COLUMNS.contains(v))) {
            header.push(',');
            header.push_str(v.name());
        }
        writeln!(out, "{header}")?;
        Ok(CsvSink {
            out,
            extra: extra.iter().copied().filter(|v| !FIXED_COLUMNS.contains(v)).collect(),
            row: String::with_capacity(512),
        })
    }

    /// Flush and return the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<W: Write> Sink for CsvSink<W> {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        use std::fmt::Write as _;
        self.row.clear();
        let _ = write!(self.row, "{},{}", p.vehicle, p.phase);
        for v in FIXED_COLUMNS.iter().chain(self.extra.iter()) {
            let _ = write!(self.row, ",{:?}", v.eval(p.d));
        }
        self.row.push('\n');
        self.out.write_all(self.row.as_bytes())
    }

    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}
