//! `[iterate]` → [`IterateConfig`]: search variables, goals or an extremum, each checked.

use super::Ctx;
use crate::deck::schema::{IterateInput, VaryInput};
use crate::deck::DeckError;
use crate::iterate::{Goal, IterateConfig, Objective, Probe, ProbeAt, Vary};
use crate::phase::Phase;
use crate::vars::suggest;

/// Default largest change per correction, in perturbations.
const DEFAULT_MAX_STEP_PERTURBATIONS: f64 = 1_000.0;
/// Default trajectory budget of an iteration.
const DEFAULT_MAX_TRAJECTORIES: u32 = 100;

/// Resolve and validate the deck's iterator.
pub(super) fn resolve_iterate(
    cx: &Ctx,
    it: &IterateInput,
    phases: &[Phase],
    vehicles: &[String],
) -> Result<IterateConfig, DeckError> {
    if it.vary.is_empty() {
        return Err(cx.invalid(&["iterate", "vary"], "the iterator needs at least one [[iterate.vary]] input"));
    }
    let vary = it.vary.iter().map(|v| resolve_vary(cx, v)).collect::<Result<Vec<_>, _>>()?;
    let probe = |key: &str, var: &str, phase: Option<u32>, vehicle: &Option<String>| -> Result<Probe, DeckError> {
        let var = cx.var(&["iterate", key, "var"], var)?;
        let at = match (phase, vehicle) {
            (Some(id), _) if phases.iter().any(|p| p.id == id) => ProbeAt::PhaseEnd(id),
            (Some(id), _) => {
                let ids: Vec<u32> = phases.iter().map(|p| p.id).collect();
                return Err(cx.invalid(&["iterate", key, "phase"], format!("no phase {id} (phases: {ids:?})")));
            }
            (None, Some(name)) => match vehicles.iter().position(|n| n == name) {
                Some(i) => ProbeAt::Final(i),
                None => {
                    let s = suggest(name, vehicles.iter().map(String::as_str));
                    let hint = s.first().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
                    return Err(cx.invalid(&["iterate", key, "vehicle"], format!("unknown vehicle `{name}`{hint}")));
                }
            },
            (None, None) if vehicles.len() == 1 => ProbeAt::Final(0),
            (None, None) => {
                return Err(cx.invalid(&["iterate", key], "give `phase` or `vehicle`: the deck has several vehicles"))
            }
        };
        Ok(Probe { var, at })
    };
    let positive = |path: &[&str], v: f64| cx.check(path, v, |x| x > 0.0, "must be positive");
    let objective = match (&it.extremum, it.goal.is_empty()) {
        (Some(_), false) => {
            return Err(
                cx.invalid(&["iterate", "extremum"], "give [[iterate.goal]] entries or [iterate.extremum], not both")
            )
        }
        (None, true) => {
            return Err(cx.invalid(&["iterate"], "the iterator needs [[iterate.goal]] entries or an [iterate.extremum]"))
        }
        (Some(e), true) => {
            if vary.len() != 1 {
                return Err(cx.invalid(
                    &["iterate", "extremum"],
                    format!("the extremum search varies one input; {} are given", vary.len()),
                ));
            }
            let maximize = match e.sense.as_str() {
                "max" | "maximize" => true,
                "min" | "minimize" => false,
                other => {
                    return Err(
                        cx.invalid(&["iterate", "extremum", "sense"], format!("`{other}`: use \"max\" or \"min\""))
                    )
                }
            };
            Objective::Extremum {
                probe: probe("extremum", &e.var, e.phase, &e.vehicle)?,
                maximize,
                tol: positive(&["iterate", "extremum", "tol"], e.tol)?,
            }
        }
        (None, false) => Objective::Goals(
            it.goal
                .iter()
                .map(|g| {
                    Ok(Goal {
                        probe: probe("goal", &g.var, g.phase, &g.vehicle)?,
                        value: cx.check(&["iterate", "goal", "value"], g.value, |_| true, "")?,
                        tol: positive(&["iterate", "goal", "tol"], g.tol)?,
                    })
                })
                .collect::<Result<Vec<_>, DeckError>>()?,
        ),
    };
    let max_trajectories = it.max_trajectories.unwrap_or(DEFAULT_MAX_TRAJECTORIES);
    if max_trajectories < 2 {
        return Err(cx.invalid(&["iterate", "max_trajectories"], "at least 2 trajectories are needed"));
    }
    let partials = match (&it.partials, &objective) {
        (None, _) => None,
        (Some(_), Objective::Extremum { .. }) => {
            return Err(cx.invalid(&["iterate", "partials"], "partials are for goals; the extremum search takes none"))
        }
        (Some(p), Objective::Goals(goals)) => {
            let shape_ok = p.len() == goals.len() && p.iter().all(|row| row.len() == vary.len());
            if !shape_ok {
                return Err(cx.invalid(
                    &["iterate", "partials"],
                    format!("give {} rows (goals) of {} numbers (inputs), d goal / d input", goals.len(), vary.len()),
                ));
            }
            if let Some(bad) = p.iter().flatten().find(|x| !x.is_finite()) {
                return Err(cx.invalid(&["iterate", "partials"], format!("{bad} is not finite")));
            }
            Some(p.clone())
        }
    };
    Ok(IterateConfig {
        vary,
        objective,
        max_trajectories,
        print_partials: it.print_partials.unwrap_or(false),
        partials,
    })
}

fn resolve_vary(cx: &Ctx, v: &VaryInput) -> Result<Vary, DeckError> {
    let path = |k: &'static str| ["iterate", "vary", k];
    if v.path.trim().is_empty() || v.path.starts_with("iterate") {
        return Err(cx.invalid(&path("path"), format!("`{}` is not a deck input to vary", v.path)));
    }
    let perturbation = cx.check(&path("perturbation"), v.perturbation, |x| x != 0.0, "must not be zero")?.abs();
    let min = v.min.unwrap_or(f64::NEG_INFINITY);
    let max = v.max.unwrap_or(f64::INFINITY);
    if min >= max || min.is_nan() || max.is_nan() {
        return Err(cx.invalid(&path("min"), format!("bounds [{min}, {max}] are empty")));
    }
    let max_step = match v.max_step {
        Some(s) => cx.check(&path("max_step"), s, |x| x > 0.0, "must be positive")?,
        None => DEFAULT_MAX_STEP_PERTURBATIONS * perturbation,
    };
    if let Some(s) = v.start {
        cx.check(&path("start"), s, |x| (min..=max).contains(&x), &format!("is outside [{min}, {max}]"))?;
    }
    Ok(Vary { path: v.path.trim().to_owned(), perturbation, start: v.start, min, max, max_step })
}
