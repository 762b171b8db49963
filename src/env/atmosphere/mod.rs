//! Atmosphere models: ambient temperature, pressure, density and speed of sound as functions of
//! geometric altitude above the reference surface, plus wind profiles.
//!
//! Models behind the one [`Atmosphere`] trait:
//! - [`Exponential`]: isothermal exponential density, for quick studies and closed-form checks;
//! - [`UsStandard1962`]: U.S. Standard Atmosphere 1962, −5 km to 700 km;
//! - [`UsStandard1976`]: U.S. Standard Atmosphere 1976, −5 km to 1000 km, including the
//!   diffusive upper atmosphere above 86 km (species number densities);
//! - [`Ardc1959`]: ARDC 1959 model atmosphere, only its sourced part, 0 to 105 km;
//! - [`TabulatedAtmosphere`]: user profiles (any of T, p, ρ, a versus altitude) that supersede a
//!   standard model, the missing quantities completed from the gas laws;
//! - winds ([`Wind`], [`WindProfile`]) as north/east/down components versus altitude.
//!
//! [`model_by_name`] resolves a deck name ("exponential", "us1962", "us1976", "ardc1959").
//!
//! What it is not: no weather, no latitude, season, solar or geomagnetic dependence (no
//! NRLMSISE/Jacchia), no humidity; altitude is geometric height above whatever reference surface
//! the caller uses (the standards assume mean sea level at 45° N). An altitude outside a model's
//! range is an error carrying the altitude and the range, never a NaN or a silent clamp. Models
//! evaluate without allocating; every integral the 1976 upper atmosphere needs is done once, at
//! construction.

mod ardc1959;
mod exponential;
mod layers;
mod tabulated;
mod us1962;
mod us1976;
mod us1976_upper;
mod wind;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_us1976;

pub use ardc1959::Ardc1959;
pub use exponential::Exponential;
pub use tabulated::{AltitudeFn, Profiles, TabulatedAtmosphere};
pub use us1962::UsStandard1962;
pub use us1976::{SpeciesNumberDensities, UsStandard1976};
pub use wind::{Wind, WindProfile};

/// Standard acceleration of gravity g0, m/s² (COESA 1962 and USSA-1976, Table 2), also the
/// constant g0′ that converts geometric to geopotential metres.
pub const G0_M_S2: f64 = 9.80665;
/// Universal gas constant R* of the 1962 and 1976 standards, J/(kmol·K) (USSA-1976 Table 2;
/// deliberately not CODATA, so that the standards' tables are reproduced).
pub const R_STAR_J_KMOL_K: f64 = 8314.32;
/// Sea-level mean molar mass of air M0, kg/kmol (COESA 1962; USSA-1976 Table 2).
pub const M0_KG_KMOL: f64 = 28.9644;
/// Specific gas constant of sea-level air R*/M0 = 287.0531 J/(kg·K).
pub const R_AIR_J_KG_K: f64 = R_STAR_J_KMOL_K / M0_KG_KMOL;
/// Ratio of specific heats of air γ used by the standards (USSA-1976 Table 2).
pub const GAMMA_AIR: f64 = 1.4;
/// Effective Earth radius r0 for geopotential altitude, m (COESA 1962; USSA-1976 Table 2).
pub const R0_GEOPOTENTIAL_M: f64 = 6_356_766.0;
/// Standard sea-level pressure, Pa (COESA 1962; USSA-1976).
pub const P0_PA: f64 = 101_325.0;
/// Standard sea-level temperature, K (COESA 1962; USSA-1976).
pub const T0_K: f64 = 288.15;

/// Ambient state at a geometric altitude above the reference surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereState {
    /// Temperature, K. Kinetic temperature, except where a model documents otherwise
    /// (US 1962 above 90 km reports its molecular-scale temperature).
    pub temperature_k: f64,
    /// Static pressure, Pa.
    pub pressure_pa: f64,
    /// Mass density, kg/m³.
    pub density_kg_m3: f64,
    /// Speed of sound, m/s. Each model documents what it returns where its standard stops
    /// defining it (above 90 km for 1962, above 86 km for 1976).
    pub speed_of_sound_m_s: f64,
}

/// An atmosphere model: the ambient state as a function of geometric altitude.
pub trait Atmosphere: Send + Sync {
    /// Ambient state at geometric altitude `alt_m` (m) above the reference surface.
    /// Errors if `alt_m` is not finite or is outside [`Atmosphere::valid_range_m`].
    fn state(&self, alt_m: f64) -> Result<AtmosphereState, AtmosphereError>;
    /// Short model name, as accepted by [`model_by_name`] where applicable.
    fn name(&self) -> &'static str;
    /// Inclusive geometric altitude range (min, max) in m over which `state` answers.
    fn valid_range_m(&self) -> (f64, f64);
}

/// Errors of the atmosphere module.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum AtmosphereError {
    /// The altitude is outside the model's range.
    #[error("altitude {alt_m} m is outside the {model} atmosphere range [{min_m}, {max_m}] m")]
    OutOfRange {
        /// Model name.
        model: &'static str,
        /// Requested geometric altitude, m.
        alt_m: f64,
        /// Lower end of the range, m.
        min_m: f64,
        /// Upper end of the range, m.
        max_m: f64,
    },
    /// The altitude is NaN or infinite.
    #[error("altitude {alt_m} m is not a finite number (model {model})")]
    NonFiniteAltitude {
        /// Model name.
        model: &'static str,
        /// The offending value.
        alt_m: f64,
    },
    /// A model parameter is invalid.
    #[error("{model} atmosphere parameter {parameter} = {value} is invalid: must be {requirement}")]
    InvalidParameter {
        /// Model name.
        model: &'static str,
        /// Parameter name.
        parameter: &'static str,
        /// The offending value.
        value: f64,
        /// What the value must satisfy.
        requirement: &'static str,
    },
    /// A user profile returned a non-finite or non-positive value.
    #[error("{quantity} profile returned {value} at altitude {alt_m} m (must be finite and positive)")]
    InvalidProfileValue {
        /// Which profile ("temperature_k", "pressure_pa", "density_kg_m3", "speed_of_sound_m_s").
        quantity: &'static str,
        /// Geometric altitude, m.
        alt_m: f64,
        /// The offending value.
        value: f64,
    },
    /// A wind profile returned a non-finite component.
    #[error("wind profile {component} component is {value} at altitude {alt_m} m (must be finite)")]
    InvalidWindValue {
        /// "north_m_s", "east_m_s" or "down_m_s".
        component: &'static str,
        /// Geometric altitude, m.
        alt_m: f64,
        /// The offending value.
        value: f64,
    },
    /// A user range for a tabulated atmosphere is empty or not finite.
    #[error("invalid altitude range [{min_m}, {max_m}] m: bounds must be finite with min < max")]
    InvalidRange {
        /// Lower end, m.
        min_m: f64,
        /// Upper end, m.
        max_m: f64,
    },
    /// A tabulated range extends beyond its base model although the base is still needed.
    #[error(
        "tabulated range [{min_m}, {max_m}] m extends beyond the {base} range [{base_min_m}, \
         {base_max_m}] m, but the profiles given do not determine temperature and pressure \
         without the base model"
    )]
    RangeNeedsBase {
        /// Requested lower end, m.
        min_m: f64,
        /// Requested upper end, m.
        max_m: f64,
        /// Base model name.
        base: &'static str,
        /// Base model lower end, m.
        base_min_m: f64,
        /// Base model upper end, m.
        base_max_m: f64,
    },
    /// No model with that name.
    #[error(
        "unknown atmosphere model '{name}'{}; known models: {}",
        did_you_mean(.suggestion),
        MODEL_NAMES.join(", ")
    )]
    UnknownModel {
        /// The name asked for.
        name: String,
        /// The closest known name, if any is close.
        suggestion: Option<&'static str>,
    },
}

fn did_you_mean(suggestion: &Option<&'static str>) -> String {
    match suggestion {
        Some(s) => format!(" (did you mean '{s}'?)"),
        None => String::new(),
    }
}

/// Names accepted by [`model_by_name`].
pub const MODEL_NAMES: [&str; 4] = ["exponential", "us1962", "us1976", "ardc1959"];

/// Builds a standard model from its deck name (ASCII case-insensitive, surrounding blanks
/// ignored): "exponential" ([`Exponential::earth`]), "us1962", "us1976", "ardc1959".
/// An unknown name is an error that suggests the closest known name.
pub fn model_by_name(name: &str) -> Result<Box<dyn Atmosphere>, AtmosphereError> {
    let key = name.trim().to_ascii_lowercase();
    match key.as_str() {
        "exponential" => Ok(Box::new(Exponential::earth())),
        "us1962" => Ok(Box::new(UsStandard1962::new())),
        "us1976" => Ok(Box::new(Shared1976(shared_us1976()))),
        "ardc1959" => Ok(Box::new(Ardc1959::new())),
        _ => {
            // closest by edit distance, else a name the input abbreviates ("expo")
            let best = MODEL_NAMES
                .iter()
                .map(|m| (*m, strsim::normalized_damerau_levenshtein(&key, m)))
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .filter(|(_, score)| *score >= 0.5)
                .map(|(m, _)| m);
            let prefix = || MODEL_NAMES.iter().find(|m| key.len() >= 3 && m.starts_with(key.as_str())).copied();
            let suggestion = best.or_else(prefix);
            Err(AtmosphereError::UnknownModel { name: name.to_string(), suggestion })
        }
    }
}

/// The one US 1976 model of the process: its upper-atmosphere tables take milliseconds to
/// integrate, so every phase and run shares them (they are immutable).
pub fn shared_us1976() -> &'static UsStandard1976 {
    static MODEL: std::sync::OnceLock<UsStandard1976> = std::sync::OnceLock::new();
    MODEL.get_or_init(UsStandard1976::new)
}

/// A handle on [`shared_us1976`] usable where a `Box<dyn Atmosphere>` is wanted.
struct Shared1976(&'static UsStandard1976);

impl Atmosphere for Shared1976 {
    fn state(&self, alt_m: f64) -> Result<AtmosphereState, AtmosphereError> {
        self.0.state(alt_m)
    }
    fn name(&self) -> &'static str {
        self.0.name()
    }
    fn valid_range_m(&self) -> (f64, f64) {
        self.0.valid_range_m()
    }
}

/// Checks that `alt_m` is finite and inside `range`.
pub(crate) fn check_altitude(model: &'static str, alt_m: f64, range: (f64, f64)) -> Result<(), AtmosphereError> {
    if !alt_m.is_finite() {
        return Err(AtmosphereError::NonFiniteAltitude { model, alt_m });
    }
    if alt_m < range.0 || alt_m > range.1 {
        return Err(AtmosphereError::OutOfRange { model, alt_m, min_m: range.0, max_m: range.1 });
    }
    Ok(())
}

/// Geopotential altitude H (m′) of geometric altitude `z_m` for effective radius r0:
/// H = r0·Z/(r0 + Z) (COESA 1962 §1.2.3; USSA-1976 eq. 18).
pub(crate) fn geopotential_m(z_m: f64) -> f64 {
    R0_GEOPOTENTIAL_M * z_m / (R0_GEOPOTENTIAL_M + z_m)
}
