//! The check-case report: one table per case, candidate against the envelope.

use std::fmt::Write;

use super::cases::case;
use super::{ColumnStatus, Comparison};

/// A readable table per comparison: for each column its unit, the largest signed excursion
/// from the sims' min–max envelope (< 0 inside), the time of it, the envelope width there, the
/// tolerance, how many grid times lie outside the widened envelope, and pass/fail; then the
/// verdict of the case. Units are the reference files' (ft, deg, ft/s, deg/s).
pub fn report(comparisons: &[Comparison]) -> String {
    let mut s = String::new();
    for c in comparisons {
        let title = case(c.case).map_or("", |k| k.title);
        let sims: Vec<String> = c.sims.iter().map(|k| format!("{k:02}")).collect();
        let (n, g0, g1) = c.grid;
        let _ = writeln!(s, "NESC atmospheric check case {:02}: {title}", c.case);
        let _ = writeln!(
            s,
            "  envelope of sims {} on {n} grid times, {g0:.1} to {g1:.1} s; candidate {:.1} to {:.1} s",
            sims.join(", "),
            c.candidate_span_s.0,
            c.candidate_span_s.1
        );
        let _ = writeln!(
            s,
            "  excursion = max(lo - x, x - hi): < 0 inside the envelope, > 0 outside; pass if <= tolerance"
        );
        let _ = writeln!(
            s,
            "  {:<33} {:<6} {:>13} {:>9} {:>12} {:>10} {:>9}  status",
            "column", "unit", "excursion", "at t [s]", "width there", "tolerance", "outside"
        );
        for col in &c.columns {
            let q = col.quantity;
            let status = match col.status {
                ColumnStatus::Pass => "pass",
                ColumnStatus::Fail => "FAIL",
                ColumnStatus::NotProvided => "not provided",
            };
            let (exc, at, width) = match col.worst {
                Some(w) => (format!("{:.3e}", w.excursion), format!("{:.2}", w.t_s), format!("{:.3e}", w.width())),
                None => ("-".into(), "-".into(), "-".into()),
            };
            let _ = writeln!(
                s,
                "  {:<33} {:<6} {exc:>13} {at:>9} {width:>12} {:>10.1e} {:>9}  {status}",
                q.header(),
                q.ref_unit(),
                col.tolerance,
                format!("{}/{}", col.n_outside, col.n_points),
            );
        }
        if c.n_uncovered > 0 {
            let _ = writeln!(s, "  {} grid times outside the candidate's span were not compared", c.n_uncovered);
        }
        let passed = c.columns.iter().filter(|k| k.status == ColumnStatus::Pass).count();
        let verdict = if c.passed() { "PASS" } else { "FAIL" };
        let _ = writeln!(s, "  case {:02}: {verdict} ({passed} of {} columns pass)\n", c.case, c.columns.len());
    }
    s
}
