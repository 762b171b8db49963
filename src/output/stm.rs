//! `stm.csv`: the state transition matrix at every print point of the phases that integrate
//! the variational equations.

use crate::mission::run::PrintPoint;
use crate::mission::{PhaseEventRecord, Sink};
use std::io::Write;

/// Writes `vehicle,phase,t_s,phi_00,…,phi_55` (Φ = ∂(r, v)/∂(r₀, v₀), row-major; position in
/// m, velocity in m/s, integration frame) for print points that carry the STM.
pub struct StmCsv<W: Write> {
    out: W,
}

impl<W: Write> StmCsv<W> {
    /// Write the header to `out`.
    pub fn new(mut out: W) -> std::io::Result<Self> {
        write!(out, "vehicle,phase,t_s")?;
        for i in 0..6 {
            for j in 0..6 {
                write!(out, ",phi_{i}{j}")?;
            }
        }
        writeln!(out)?;
        Ok(StmCsv { out })
    }
}

impl<W: Write> Sink for StmCsv<W> {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        let Some(phi) = &p.d.s.stm else { return Ok(()) };
        write!(self.out, "{},{},{:?}", p.vehicle, p.phase, p.d.s.t_s)?;
        for x in phi {
            write!(self.out, ",{x:?}")?;
        }
        writeln!(self.out)
    }

    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        self.out.flush()
    }
}
