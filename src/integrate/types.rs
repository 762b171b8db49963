//! The configuration, outcome, counter and error types of the integrators.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// Integration method (deck names in parentheses).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Method {
    /// Improved Euler, Heun's 2nd-order Runge–Kutta (`improved_euler`). For very small steps
    /// (high-rate guidance and control loops).
    #[serde(rename = "improved_euler")]
    ImprovedEuler,
    /// Runge–Kutta–Gill 4th order in Gill's round-off-reducing form (`rk_gill`).
    #[serde(rename = "rk_gill")]
    RungeKuttaGill,
    /// Adams–Bashforth–Moulton 4th-order predictor–corrector with a Runge–Kutta–Gill starter
    /// (`adams_moulton4`).
    #[serde(rename = "adams_moulton4")]
    AdamsMoulton4,
    /// Gauss–Jackson 8th-order second-sum (Cowell) method for `q'' = a(t, q, q̇)`
    /// (`gauss_jackson8`). Free flight only; even dimension `[q, q̇]`.
    #[serde(rename = "gauss_jackson8")]
    GaussJackson8,
    /// Runge–Kutta–Fehlberg 7(8) embedded pair (`rkf78`).
    #[serde(rename = "rkf78")]
    Rkf78,
    /// Dormand–Prince 5(4) embedded pair (`dopri54`).
    #[serde(rename = "dopri54")]
    DormandPrince54,
}

impl Method {
    /// All methods, in the order of the table in the module documentation.
    pub const ALL: [Method; 6] = [
        Method::ImprovedEuler,
        Method::RungeKuttaGill,
        Method::AdamsMoulton4,
        Method::GaussJackson8,
        Method::Rkf78,
        Method::DormandPrince54,
    ];

    /// The deck name (`"rkf78"`, …).
    pub fn name(self) -> &'static str {
        match self {
            Method::ImprovedEuler => "improved_euler",
            Method::RungeKuttaGill => "rk_gill",
            Method::AdamsMoulton4 => "adams_moulton4",
            Method::GaussJackson8 => "gauss_jackson8",
            Method::Rkf78 => "rkf78",
            Method::DormandPrince54 => "dopri54",
        }
    }

    /// Order of the propagated solution: the global error falls as `h^order` (Gauss–Jackson:
    /// the nominal 8 of its eighth differences; its measured order is 10–11).
    pub fn order(self) -> u32 {
        match self {
            Method::ImprovedEuler => 2,
            Method::RungeKuttaGill | Method::AdamsMoulton4 => 4,
            Method::GaussJackson8 => 8,
            Method::Rkf78 => 7,
            Method::DormandPrince54 => 5,
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = IntegrateError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| IntegrateError::UnknownMethod { name: s.to_owned() })
    }
}

/// Step-size control.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum StepControl {
    /// Constant step `step_s` (s, > 0); only the step that lands on `t_limit` is shorter.
    Fixed {
        /// Step, s.
        step_s: f64,
    },
    /// Error-controlled step (see the module documentation for the norm).
    Variable {
        /// First trial step after each start, s; must lie in `[min_step_s, max_step_s]`.
        initial_step_s: f64,
        /// Smallest step the controller may take, s; needing a smaller one is an error.
        min_step_s: f64,
        /// Largest step, s.
        max_step_s: f64,
        /// Relative tolerance on the local error per step (> 0). Lowering it shortens the steps.
        rel_tol: f64,
        /// Absolute tolerance on the local error per step, in the units of each component (> 0).
        abs_tol: f64,
    },
}

/// Counters since the integrator was constructed (they survive restarts).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps (including multistep start-up steps and landing steps).
    pub accepted_steps: u64,
    /// Rejected trial steps (error too large, or a multistep iteration that did not converge).
    pub rejected_steps: u64,
    /// Calls of [`OdeSystem::rhs`](super::OdeSystem::rhs).
    pub rhs_evaluations: u64,
    /// Multistep history (re)builds.
    pub restarts: u64,
}

/// Why [`Integrator::step`](super::Integrator::step) returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// One step was taken and `t_limit` is still ahead.
    Stepped,
    /// The integrator stands exactly on `t_limit`.
    ReachedLimit,
}

/// Errors of the integrators.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegrateError {
    /// A step size that is not positive and finite.
    #[error("step size {step_s:e} s must be positive and finite")]
    InvalidStep {
        /// The offending step, s.
        step_s: f64,
    },
    /// Inconsistent variable-step bounds.
    #[error(
        "step bounds must satisfy 0 < min {min_step_s:e} s <= initial {initial_step_s:e} s <= max {max_step_s:e} s"
    )]
    InvalidStepBounds {
        /// Initial step, s.
        initial_step_s: f64,
        /// Minimum step, s.
        min_step_s: f64,
        /// Maximum step, s.
        max_step_s: f64,
    },
    /// Tolerances that are not positive and finite.
    #[error("tolerances must be positive and finite: rel_tol = {rel_tol:e}, abs_tol = {abs_tol:e}")]
    InvalidTolerance {
        /// Relative tolerance.
        rel_tol: f64,
        /// Absolute tolerance.
        abs_tol: f64,
    },
    /// A dimension the method cannot take.
    #[error("state dimension {dim} is not valid for {method}: {reason}")]
    InvalidDimension {
        /// The method.
        method: Method,
        /// The dimension asked for.
        dim: usize,
        /// Why not.
        reason: &'static str,
    },
    /// A state slice of the wrong length.
    #[error("state length {got} does not match the integrator dimension {expected}")]
    DimensionMismatch {
        /// The integrator's dimension.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// An unknown method name.
    #[error("unknown integration method \"{name}\" (expected one of improved_euler, rk_gill, adams_moulton4, gauss_jackson8, rkf78, dopri54)")]
    UnknownMethod {
        /// The name given.
        name: String,
    },
    /// `step` (or an evaluation) before `start`.
    #[error("integrator not started: call start() first")]
    NotStarted,
    /// A start time or time limit that is not finite.
    #[error("time {t_s} s is not finite")]
    InvalidTime {
        /// The offending time, s.
        t_s: f64,
    },
    /// The controller needs a step below `min_step_s`.
    #[error("step size {step_s:e} s below minimum {min_step_s:e} s at t = {t_s} s")]
    StepBelowMinimum {
        /// The step the controller asked for, s.
        step_s: f64,
        /// The minimum, s.
        min_step_s: f64,
        /// Time of the last accepted point, s.
        t_s: f64,
    },
    /// A NaN or infinity in the state or its derivative.
    #[error("non-finite state or derivative at t = {t_s} s")]
    NonFinite {
        /// Time of the offending value, s.
        t_s: f64,
    },
    /// A Gauss–Jackson start-up or corrector iteration that did not converge (fixed step).
    #[error("{method} iteration did not converge in {iterations} iterations at t = {t_s} s with step {step_s:e} s; use a smaller step")]
    NotConverged {
        /// The method.
        method: Method,
        /// Time, s.
        t_s: f64,
        /// Step, s.
        step_s: f64,
        /// Iterations done.
        iterations: u32,
    },
    /// A truncation or evaluation time outside the last step.
    #[error("time {t_s} s is outside the last step [{t_prev_s}, {t_end_s}] s")]
    OutsideLastStep {
        /// The time asked for, s.
        t_s: f64,
        /// Start of the last step, s.
        t_prev_s: f64,
        /// End of the last step, s.
        t_end_s: f64,
    },
}
