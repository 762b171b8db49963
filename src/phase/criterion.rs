//! Termination criteria: a variable of the symbol table crossing a value.

use crate::vars::Var;
use serde::{Deserialize, Serialize};

/// How a criterion's variable must pass its value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrossOp {
    /// The variable goes from below the value to at or above it.
    Rise,
    /// The variable goes from above the value to at or below it.
    Fall,
    /// The variable passes the value in either direction after the phase has started.
    Cross,
    /// The variable arrives at the value from whichever side it started on; fires at once if it
    /// already equals the value when the phase starts (zero-duration phases).
    Reach,
}

/// One termination criterion of a phase: `var op value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    /// The variable watched.
    pub var: Var,
    /// The kind of passage.
    pub op: CrossOp,
    /// The value, in the variable's unit.
    pub value: f64,
}

impl Criterion {
    /// Signed distance g = var − value at a sample, in the variable's unit.
    #[inline]
    pub fn g(&self, var_value: f64) -> f64 {
        var_value - self.value
    }

    /// Whether the criterion fires between two accepted samples with distances `g0` (start of
    /// step) and `g1` (end of step); `g_start` is the distance at the start of the phase.
    pub fn fires_between(&self, g0: f64, g1: f64, g_start: f64) -> bool {
        match self.op {
            CrossOp::Rise => g0 < 0.0 && g1 >= 0.0,
            CrossOp::Fall => g0 > 0.0 && g1 <= 0.0,
            CrossOp::Cross => (g0 < 0.0 && g1 >= 0.0) || (g0 > 0.0 && g1 <= 0.0),
            CrossOp::Reach => {
                if g_start < 0.0 {
                    g0 < 0.0 && g1 >= 0.0
                } else if g_start > 0.0 {
                    g0 > 0.0 && g1 <= 0.0
                } else {
                    true
                }
            }
        }
    }

    /// Whether the criterion is satisfied at the very start of a phase (only `reach` with the
    /// variable already at its value).
    pub fn fires_at_start(&self, g_start: f64) -> bool {
        self.op == CrossOp::Reach && g_start == 0.0
    }

    /// Whether the variable is a clock that the sequencer can land on exactly by limiting the
    /// step instead of root finding.
    pub fn is_clock(&self) -> bool {
        matches!(self.var, Var::TimeS | Var::PhaseTimeS | Var::TimeMin)
    }
}

impl std::fmt::Display for Criterion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let op = match self.op {
            CrossOp::Rise => "rise",
            CrossOp::Fall => "fall",
            CrossOp::Cross => "cross",
            CrossOp::Reach => "reach",
        };
        write!(f, "{} {} {} {}", self.var.name(), op, self.value, self.var.unit())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(op: CrossOp) -> Criterion {
        Criterion { var: Var::Fpa, op, value: 0.0 }
    }

    #[test]
    fn directions() {
        assert!(c(CrossOp::Rise).fires_between(-1.0, 1.0, -2.0));
        assert!(!c(CrossOp::Rise).fires_between(1.0, -1.0, -2.0));
        assert!(c(CrossOp::Fall).fires_between(1.0, -1.0, 2.0));
        assert!(c(CrossOp::Cross).fires_between(1.0, -1.0, 2.0));
        assert!(c(CrossOp::Cross).fires_between(-1.0, 0.0, 2.0));
        assert!(!c(CrossOp::Cross).fires_between(0.0, 1.0, 2.0));
        assert!(c(CrossOp::Reach).fires_between(1.0, -1.0, 2.0));
        assert!(!c(CrossOp::Reach).fires_between(-1.0, 1.0, 2.0));
        assert!(c(CrossOp::Reach).fires_at_start(0.0));
        assert!(!c(CrossOp::Cross).fires_at_start(0.0));
    }
}
