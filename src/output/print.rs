//! The fixed-width text print: a block of the print list's variables at every print point,
//! and a line per phase event.

use crate::mission::run::PrintPoint;
use crate::mission::{PhaseEventKind, PhaseEventRecord, Sink};
use crate::vars::Var;
use std::io::Write;

const WIDTH: usize = 16;

/// Writes the text print (`print.txt`).
pub struct TextPrint<W: Write> {
    out: W,
    vars: Vec<Var>,
    lines_since_header: usize,
}

impl<W: Write> TextPrint<W> {
    /// A text print of `vars` (the resolved print list) to `out`.
    pub fn new(out: W, vars: &[Var]) -> Self {
        TextPrint { out, vars: vars.to_vec(), lines_since_header: usize::MAX }
    }

    fn header(&mut self) -> std::io::Result<()> {
        let mut names = format!("{:<10}{:>6}", "vehicle", "phase");
        let mut units = format!("{:<10}{:>6}", "", "");
        for v in &self.vars {
            names.push_str(&format!("{:>WIDTH$}", v.name()));
            units.push_str(&format!("{:>WIDTH$}", format!("[{}]", v.unit())));
        }
        writeln!(self.out, "{names}\n{units}")?;
        self.lines_since_header = 0;
        Ok(())
    }

    /// Flush and return the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Format a value in at most WIDTH−1 characters, fixed-point where it reads well.
fn cell(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-3..1e9).contains(&a) {
        let decimals = if a >= 1e6 { 3 } else { 6 };
        format!("{x:>WIDTH$.decimals$}")
    } else {
        format!("{x:>WIDTH$.8e}")
    }
}

impl<W: Write> Sink for TextPrint<W> {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        if self.lines_since_header >= 50 {
            self.header()?;
        }
        let mut line = format!("{:<10}{:>6}", p.vehicle, p.phase);
        for v in &self.vars {
            line.push_str(&cell(v.eval(p.d)));
        }
        writeln!(self.out, "{line}")?;
        self.lines_since_header += 1;
        Ok(())
    }

    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        let what = match e.kind {
            PhaseEventKind::PhaseStart => "phase start".to_owned(),
            PhaseEventKind::PhaseEnd => format!("phase end: {}", e.criterion.as_deref().unwrap_or("")),
            PhaseEventKind::Jettison => "mass change".to_owned(),
            PhaseEventKind::Separation => "separation".to_owned(),
            PhaseEventKind::RunEnd => "end of flight".to_owned(),
            PhaseEventKind::Interrupt => "guidance interrupt".to_owned(),
            PhaseEventKind::Timeout => "guidance timeout".to_owned(),
            PhaseEventKind::CommandRejected => "guidance command rejected".to_owned(),
            PhaseEventKind::Jump => "guidance phase request".to_owned(),
        };
        let detail = e.detail.as_deref().map(|d| format!(" ({d})")).unwrap_or_default();
        writeln!(self.out, "*** t = {:.9} s  {}  phase {}  {what}{detail}", e.t_s, e.vehicle, e.phase)?;
        if e.kind == PhaseEventKind::PhaseStart {
            self.lines_since_header = usize::MAX;
        }
        Ok(())
    }
}
