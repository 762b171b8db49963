//! The symbol table: every computed variable mats knows, by name, with its unit and meaning.
//!
//! Phase criteria, output lists, table arguments and iterator constraints all name variables
//! from this table; names are resolved once, at deck load, into the typed [`Var`]. A variable is
//! evaluated from a [`Sample`] (the state at one instant plus what the force models computed
//! there) through [`Derived`], which computes the shared intermediate quantities once.
//! This module does not integrate anything and knows nothing of phases.

pub mod elements;
pub mod impact;
pub mod radar;
pub mod sample;
mod table;

pub use sample::{Air, Derived, Sample};
pub use table::Var;

/// A variable name that is not in the symbol table, with the closest known names.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown variable `{name}`{}", did_you_mean(.suggestions))]
pub struct UnknownVar {
    /// The name as given.
    pub name: String,
    /// Closest known names, best first (may be empty).
    pub suggestions: Vec<&'static str>,
}

fn did_you_mean(s: &[&str]) -> String {
    match s {
        [] => String::new(),
        [one] => format!("; did you mean `{one}`?"),
        many => {
            format!("; did you mean one of {}?", many.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", "))
        }
    }
}

/// Names from `candidates` within a small edit distance of `name`, best first.
pub fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let mut scored: Vec<(f64, &str)> =
        candidates.into_iter().map(|c| (strsim::jaro_winkler(name, c), c)).filter(|(s, _)| *s > 0.8).collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    scored.into_iter().take(3).map(|(_, c)| c).collect()
}

impl std::str::FromStr for Var {
    type Err = UnknownVar;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Var::ALL.iter().copied().find(|v| v.name() == s).ok_or_else(|| UnknownVar {
            name: s.to_owned(),
            suggestions: suggest(s, Var::ALL.iter().map(|v| v.name())),
        })
    }
}
