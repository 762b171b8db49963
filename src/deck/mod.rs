//! The mission deck: TOML text → validated [`Mission`].
//!
//! A deck names its inputs symbolically (`vehicle.sat.mass_kg`, `phase.20.print_interval_s`);
//! every input can be overridden by that path (`--set`), a phase lists only what changes from
//! the vehicle's previous phase (superseding), and every error carries its deck location and,
//! for a misspelt key or name, the closest valid one. This module does not run anything.

mod error;
mod header;
mod locate;
pub mod overrides;
mod resolve;
mod schema;

pub use error::{DeckError, Location};
pub use header::header_print;

/// A minimal mission about the Moon (epoch 2024-01-01 TDB), for tests that need the Moon's
/// central body with its IAU orientation.
#[cfg(test)]
pub(crate) fn moon_test_mission() -> crate::mission::Mission {
    load_str(
        "[mission]\nname = \"m\"\nepoch = \"2024-01-01T00:00:00 TDB\"\ncentral_body = \"moon\"\n\
         [vehicle.s]\nmass_kg = 1.0\ninitial.cartesian = { r_m = [1.9e6, 0.0, 0.0], v_m_s = [0.0, 1600.0, 0.0] }\n\
         [phase.1]\nduration_s = 1.0\n",
        "m.toml",
        &[],
    )
    .expect("moon deck")
}

use crate::mission::Mission;
use std::path::Path;

/// Load and validate a deck file, applying `--set` overrides (`PATH=VALUE`) first.
pub fn load_file(path: &Path, overrides: &[String]) -> Result<Mission, DeckError> {
    let text =
        std::fs::read_to_string(path).map_err(|source| DeckError::Read { path: path.display().to_string(), source })?;
    let file = path.file_name().map_or_else(|| path.display().to_string(), |f| f.to_string_lossy().into_owned());
    load_str_in(&text, &file, overrides, path.parent())
}

/// Load and validate deck text; `file` names it in error messages.
pub fn load_str(text: &str, file: &str, overrides: &[String]) -> Result<Mission, DeckError> {
    load_str_in(text, file, overrides, None)
}

/// Load deck text whose relative paths (SPK kernels) are relative to `base_dir`.
pub fn load_str_in(
    text: &str,
    file: &str,
    overrides: &[String],
    base_dir: Option<&Path>,
) -> Result<Mission, DeckError> {
    let text = overrides::apply(text, overrides)?;
    let input: schema::DeckInput = toml::from_str(&text).map_err(|e| resolve::syntax_error(&text, file, &e))?;
    let mut mission = resolve::resolve(input, &text, file, base_dir)?;
    mission.deck_text = text;
    mission.overrides = overrides.to_vec();
    Ok(mission)
}
