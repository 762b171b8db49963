//! The validated iterator inputs of a deck's `[iterate]` section.

use crate::vars::Var;

/// A search variable: any numeric deck input, addressed by its `--set` path.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// Deck path, e.g. `phase.20.steering.pitch_deg`.
    pub path: String,
    /// Finite-difference perturbation for the partials, in the input's unit.
    pub perturbation: f64,
    /// Start value (`None`: the value written in the deck).
    pub start: Option<f64>,
    /// Lower bound, input unit.
    pub min: f64,
    /// Upper bound, input unit.
    pub max: f64,
    /// Largest change per iteration, input unit.
    pub max_step: f64,
}

/// Where a constraint or objective variable is read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProbeAt {
    /// At the end of this phase (its last occurrence in a repeat series).
    PhaseEnd(u32),
    /// At the final state of this vehicle (index in the mission).
    Final(usize),
}

/// A computed variable at an instant of the trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// The variable (symbol table).
    pub var: Var,
    /// Where it is read.
    pub at: ProbeAt,
}

/// A constraint: `probe` must equal `value` within `tol` (units of the variable).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// The constrained variable.
    pub probe: Probe,
    /// Desired value.
    pub value: f64,
    /// Convergence tolerance, > 0.
    pub tol: f64,
}

/// What the iterator solves for.
#[derive(Debug, Clone, PartialEq)]
pub enum Objective {
    /// Newton–Raphson: meet every goal (square, over- or under-determined, least squares).
    Goals(Vec<Goal>),
    /// Maximise or minimise one variable over a single search variable.
    Extremum {
        /// The variable.
        probe: Probe,
        /// `true` to maximise.
        maximize: bool,
        /// Converged when the change from the closest previous value is below this.
        tol: f64,
    },
}

/// The iterator of a deck.
#[derive(Debug, Clone, PartialEq)]
pub struct IterateConfig {
    /// Search variables.
    pub vary: Vec<Vary>,
    /// Goals or an extremum.
    pub objective: Objective,
    /// Most trajectories flown before giving up (nominal, perturbed and trial runs).
    pub max_trajectories: u32,
    /// Print the partials matrix each time it is computed.
    pub print_partials: bool,
    /// Partials given in the deck, d goal / d input (rows: goals, columns: inputs), used in
    /// place of the first perturbed trajectories.
    pub partials: Option<Vec<Vec<f64>>>,
}
