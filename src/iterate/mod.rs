//! The iterator of the MATS paper: vary any deck inputs to meet goals on any computed
//! variables (a generalised Newton–Raphson with least-squares corrections, for square, over-
//! and under-determined systems: n-point boundary-value problems across phases), or maximise
//! or minimise one variable over one input (quadratic-interpolation extremum search).
//!
//! Each trajectory is the whole mission flown from the deck with the search variables applied
//! as `--set` overrides, so a search variable is any numeric input and the converged answer is
//! a list of overrides that reproduces the trajectory exactly (`mats run --set …`, recorded in
//! run.mcap). Goals read a variable at the end of a phase (its last occurrence) or at a
//! vehicle's final state.
//!
//! What this is not: an optimal-control solver (no adjoint or collocation) nor variational
//! equations: partials come from finite differences of whole trajectories, as in MATS.

mod config;
mod extremum;
mod newton;

pub use config::{Goal, IterateConfig, Objective, Probe, ProbeAt, Vary};
pub use extremum::{search, ExtremumResult};
pub use newton::{solve as newton_solve, Bounds, Flown, NewtonResult, Trial};

use crate::deck::DeckError;
use crate::mission::{Mission, PhaseEventRecord, RunError, RunSummary, Sink};
use std::fmt::Write;
use std::path::Path;

/// Why the iterator could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IterateError {
    /// The mission has no `[iterate]` section.
    #[error("the deck has no [iterate] section")]
    NoIterator,
    /// A search variable has no number in the deck and no `start`.
    #[error("[[iterate.vary]] `{path}`: the deck has no number there; give `start`")]
    NoStartValue {
        /// The deck path.
        path: String,
    },
    /// A trajectory's deck (with the search variables applied) was rejected.
    #[error("trajectory {n} with {inputs}: the deck was rejected")]
    Deck {
        /// Trajectory number, 1-based.
        n: u32,
        /// The search variables as overrides.
        inputs: String,
        /// Why.
        #[source]
        source: Box<DeckError>,
    },
    /// A trajectory failed to fly.
    #[error("trajectory {n} with {inputs} failed")]
    Run {
        /// Trajectory number, 1-based.
        n: u32,
        /// The search variables as overrides.
        inputs: String,
        /// Why.
        #[source]
        source: Box<RunError>,
    },
    /// A goal's phase was not flown (or the vehicle never ended a phase).
    #[error("trajectory {n}: {what} was not reached, so `{var}` cannot be read there")]
    NotReached {
        /// Trajectory number.
        n: u32,
        /// The phase or vehicle.
        what: String,
        /// The variable.
        var: &'static str,
    },
}

/// The outcome of an iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The search variables found, input units, in `[[iterate.vary]]` order.
    pub x: Vec<f64>,
    /// The same as `--set PATH=VALUE` overrides.
    pub overrides: Vec<String>,
    /// The goal values (or the extremum value) there.
    pub values: Vec<f64>,
    /// Whether the goals were met to their tolerances (or the extremum converged).
    pub converged: bool,
    /// Trajectories flown.
    pub trajectories: u32,
    /// Each partials matrix the Newton–Raphson iterator computed, d goal / d input (goal unit
    /// per input unit; rows: goals, columns: inputs); none for the extremum search.
    pub partials: Vec<Vec<Vec<f64>>>,
    /// A readable table of every trajectory.
    pub report: String,
}

/// Discards print points and events: the iterator needs only the phase-end states.
struct Quiet;

impl Sink for Quiet {
    fn print_point(&mut self, _p: &crate::mission::run::PrintPoint) -> std::io::Result<()> {
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

fn overrides_for(vary: &[Vary], x: &[f64]) -> Vec<String> {
    vary.iter().zip(x).map(|(v, x)| format!("{}={x:?}", v.path)).collect()
}

fn read(probe: &Probe, summary: &RunSummary, mission: &Mission, n: u32) -> Result<f64, IterateError> {
    let found = match probe.at {
        ProbeAt::PhaseEnd(id) => summary.phase_ends.iter().rev().find(|e| e.phase == id),
        ProbeAt::Final(vi) => summary.phase_ends.iter().rev().find(|e| e.vehicle == vi),
    };
    let what = match probe.at {
        ProbeAt::PhaseEnd(id) => format!("the end of phase {id}"),
        ProbeAt::Final(vi) => format!("the final state of `{}`", mission.vehicles[vi].name),
    };
    let d = found.ok_or(IterateError::NotReached { n, what, var: probe.var.name() })?;
    Ok(probe.var.eval(&d.d))
}

/// Run the iterator of `mission` (loaded from deck text `mission.deck_text`, named `file`,
/// relative paths under `base_dir`).
pub fn solve(mission: &Mission, file: &str, base_dir: Option<&Path>) -> Result<Solution, IterateError> {
    let cfg = mission.iterate.as_ref().ok_or(IterateError::NoIterator)?;
    let text = mission.deck_text.as_str();
    let x0 = cfg
        .vary
        .iter()
        .map(|v| {
            v.start
                .or_else(|| crate::deck::overrides::read_number(text, &v.path))
                .ok_or_else(|| IterateError::NoStartValue { path: v.path.clone() })
        })
        .collect::<Result<Vec<f64>, _>>()?;
    let mut n = 0u32;
    // Flies one trajectory; returns it with its 1-based number.
    let mut fly = |x: &[f64]| -> Result<(Mission, RunSummary, u32), IterateError> {
        n += 1;
        let ov = overrides_for(&cfg.vary, x);
        let inputs = ov.join(" ");
        let m = crate::deck::load_str_in(text, file, &ov, base_dir).map_err(|e| IterateError::Deck {
            n,
            inputs: inputs.clone(),
            source: Box::new(e),
        })?;
        let s =
            crate::mission::run(&m, &mut Quiet).map_err(|e| IterateError::Run { n, inputs, source: Box::new(e) })?;
        Ok((m, s, n))
    };
    let bounds: Vec<Bounds> = cfg
        .vary
        .iter()
        .map(|v| Bounds { perturbation: v.perturbation, min: v.min, max: v.max, max_step: v.max_step })
        .collect();
    let mut report = String::new();
    match &cfg.objective {
        Objective::Goals(goals) => {
            // Given partials are d goal / d input; the iterator works in goal tolerances per
            // perturbation.
            let given = cfg.partials.as_ref().map(|p| {
                nalgebra::DMatrix::from_fn(goals.len(), bounds.len(), |i, k| {
                    p[i][k] * bounds[k].perturbation / goals[i].tol
                })
            });
            let res = newton::solve(&x0, &bounds, cfg.max_trajectories, given, |x| {
                let (m, s, n) = fly(x)?;
                goals.iter().map(|g| Ok((read(&g.probe, &s, &m, n)? - g.value) / g.tol)).collect()
            })?;
            let values: Vec<f64> = res.scaled_residuals.iter().zip(goals).map(|(r, g)| g.value + r * g.tol).collect();
            write_newton_report(&mut report, cfg, goals, &res);
            let partials = res
                .partials
                .iter()
                .map(|p| {
                    (0..goals.len()).map(|i| (0..bounds.len()).map(|k| p[(i, k)] * goals[i].tol).collect()).collect()
                })
                .collect();
            Ok(Solution {
                overrides: overrides_for(&cfg.vary, &res.x),
                x: res.x,
                values,
                partials,
                converged: res.converged,
                trajectories: res.trials.len() as u32,
                report,
            })
        }
        Objective::Extremum { probe, maximize, tol } => {
            let res = extremum::search(x0[0], &bounds[0], *maximize, *tol, cfg.max_trajectories, |x| {
                let (m, s, n) = fly(&[x])?;
                read(probe, &s, &m, n)
            })?;
            let _ = writeln!(
                report,
                "extremum search: {} `{}` over `{}`",
                if *maximize { "maximise" } else { "minimise" },
                probe.var.name(),
                cfg.vary[0].path
            );
            let _ = writeln!(report, "{:>4} {:>22} {:>22}", "traj", cfg.vary[0].path, probe.var.name());
            for (k, (x, v)) in res.trials.iter().enumerate() {
                let _ = writeln!(report, "{:>4} {x:>22.12} {v:>22.12}", k + 1);
            }
            let verdict = if res.converged { "converged" } else { "NOT converged" };
            let _ = writeln!(
                report,
                "{verdict}: {} = {} gives {} = {}",
                cfg.vary[0].path,
                res.x,
                probe.var.name(),
                res.value
            );
            Ok(Solution {
                overrides: overrides_for(&cfg.vary, &[res.x]),
                x: vec![res.x],
                partials: Vec::new(),
                values: vec![res.value],
                converged: res.converged,
                trajectories: res.trials.len() as u32,
                report,
            })
        }
    }
}

fn write_newton_report(out: &mut String, cfg: &IterateConfig, goals: &[Goal], res: &NewtonResult) {
    let _ = writeln!(out, "Newton-Raphson iterator: {} inputs, {} goals", cfg.vary.len(), goals.len());
    for g in goals {
        let at = match g.probe.at {
            ProbeAt::PhaseEnd(id) => format!("end of phase {id}"),
            ProbeAt::Final(vi) => format!("final state of vehicle {vi}"),
        };
        let _ = writeln!(out, "  goal {} = {} ± {} at the {at}", g.probe.var.name(), g.value, g.tol);
    }
    let _ = write!(out, "{:>4} {:<9}", "traj", "kind");
    for v in &cfg.vary {
        let _ = write!(out, " {:>20}", v.path.rsplit('.').next().unwrap_or(&v.path));
    }
    let _ = writeln!(out, " {:>12}", "max |err|/tol");
    for (k, t) in res.trials.iter().enumerate() {
        let kind = match t.kind {
            Flown::Nominal => "nominal",
            Flown::Perturbed => "perturbed",
            Flown::Rejected => "rejected",
        };
        let _ = write!(out, "{:>4} {kind:<9}", k + 1);
        for x in &t.x {
            let _ = write!(out, " {x:>20.12}");
        }
        let worst = t.scaled_residuals.iter().fold(0.0f64, |a, r| a.max(r.abs()));
        let _ = writeln!(out, " {worst:>12.4e}");
    }
    if cfg.print_partials {
        for (k, p) in res.partials.iter().enumerate() {
            let _ = writeln!(out, "partials {} (d goal / d input, per tolerance):{p:.6e}", k + 1);
        }
    }
    let verdict = if res.converged { "converged" } else { "NOT converged" };
    let _ = writeln!(
        out,
        "{verdict} after {} trajectories: {}",
        res.trials.len(),
        overrides_for(&cfg.vary, &res.x).join(" ")
    );
}
