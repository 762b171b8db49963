//! User atmosphere profiles that supersede a standard model, completed from the gas laws.

use super::{check_altitude, Atmosphere, AtmosphereError, AtmosphereState, GAMMA_AIR, R_AIR_J_KG_K};

/// A profile: geometric altitude (m) → value (SI). Usually an interpolating table.
pub type AltitudeFn = Box<dyn Fn(f64) -> f64 + Send + Sync>;

/// The user profiles; `None` where no table is given.
#[derive(Default)]
pub struct Profiles {
    /// Temperature, K.
    pub temperature_k: Option<AltitudeFn>,
    /// Pressure, Pa.
    pub pressure_pa: Option<AltitudeFn>,
    /// Density, kg/m³.
    pub density_kg_m3: Option<AltitudeFn>,
    /// Speed of sound, m/s.
    pub speed_of_sound_m_s: Option<AltitudeFn>,
}

impl Profiles {
    /// True if the profiles fix T and p without any base model: T from a temperature, a
    /// speed-of-sound or a pressure-and-density table, and p from a pressure or density table.
    pub fn determines_state(&self) -> bool {
        let t = self.temperature_k.is_some()
            || self.speed_of_sound_m_s.is_some()
            || (self.pressure_pa.is_some() && self.density_kg_m3.is_some());
        t && (self.pressure_pa.is_some() || self.density_kg_m3.is_some())
    }
}

impl std::fmt::Debug for Profiles {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Profiles")
            .field("temperature_k", &self.temperature_k.is_some())
            .field("pressure_pa", &self.pressure_pa.is_some())
            .field("density_kg_m3", &self.density_kg_m3.is_some())
            .field("speed_of_sound_m_s", &self.speed_of_sound_m_s.is_some())
            .finish()
    }
}

/// A standard model superseded by user profiles of temperature, pressure, density and/or
/// speed of sound.
///
/// Every given profile is used as given. The missing quantities come from the gas laws
/// p = ρ·R·T and a = √(γ·R·T) (R = R*/M0 = 287.0531 J/(kg·K), γ = 1.4 unless changed with
/// [`TabulatedAtmosphere::with_gas_constants`]) and, only where the tables cannot fix the
/// state, from the base model. The rule, applied in this order at each altitude:
/// 1. T = the temperature table; else p/(ρ·R) if pressure and density tables are both given;
///    else a²/(γ·R) from the speed-of-sound table; else the base model's T.
/// 2. p = the pressure table; else ρ·R·T from the density table; else the base model's p.
/// 3. ρ = the density table; else p/(R·T).
/// 4. a = the speed-of-sound table; else √(γ·R·T).
///
/// So with all four given, nothing is computed (consistency is the user's); with three, the
/// fourth follows from the gas laws (T, p, ρ → a; T, p, a → ρ; T, ρ, a → p; p, ρ, a → T);
/// with two independent ones (any pair except T and a) the other two follow; T and a together
/// fix only the temperature, so the pressure is the base model's and ρ = p/(R·T); a single
/// table of T or a takes p from the base, a single table of p or ρ takes T from the base.
/// The base model is consulted only when rule 1 or 2 falls through to it.
pub struct TabulatedAtmosphere {
    base: Box<dyn Atmosphere>,
    profiles: Profiles,
    r_j_kg_k: f64,
    gamma: f64,
    range_m: (f64, f64),
}

impl TabulatedAtmosphere {
    /// User `profiles` over the `base` model; valid over the base model's range.
    pub fn new(base: Box<dyn Atmosphere>, profiles: Profiles) -> Self {
        let range_m = base.valid_range_m();
        Self { base, profiles, r_j_kg_k: R_AIR_J_KG_K, gamma: GAMMA_AIR, range_m }
    }

    /// Replaces the gas constant R (J/(kg·K)) and ratio of specific heats γ of the gas laws.
    pub fn with_gas_constants(mut self, r_j_kg_k: f64, gamma: f64) -> Result<Self, AtmosphereError> {
        if !(r_j_kg_k.is_finite() && r_j_kg_k > 0.0) {
            return Err(self.invalid("r_j_kg_k", r_j_kg_k, "finite and > 0"));
        }
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(self.invalid("gamma", gamma, "finite and > 1"));
        }
        self.r_j_kg_k = r_j_kg_k;
        self.gamma = gamma;
        Ok(self)
    }

    /// Sets the valid altitude range (m). A range reaching beyond the base model's is allowed
    /// only if the profiles determine the state on their own ([`Profiles::determines_state`]);
    /// the profiles must then cover it.
    pub fn with_valid_range_m(mut self, min_m: f64, max_m: f64) -> Result<Self, AtmosphereError> {
        if !(min_m.is_finite() && max_m.is_finite() && min_m < max_m) {
            return Err(AtmosphereError::InvalidRange { min_m, max_m });
        }
        let (base_min_m, base_max_m) = self.base.valid_range_m();
        if (min_m < base_min_m || max_m > base_max_m) && !self.profiles.determines_state() {
            return Err(AtmosphereError::RangeNeedsBase {
                min_m,
                max_m,
                base: self.base.name(),
                base_min_m,
                base_max_m,
            });
        }
        self.range_m = (min_m, max_m);
        Ok(self)
    }

    /// The base model.
    pub fn base(&self) -> &dyn Atmosphere {
        self.base.as_ref()
    }

    fn invalid(&self, parameter: &'static str, value: f64, requirement: &'static str) -> AtmosphereError {
        AtmosphereError::InvalidParameter { model: "tabulated", parameter, value, requirement }
    }
}

/// Evaluates a profile and checks its value.
fn eval(profile: &Option<AltitudeFn>, quantity: &'static str, alt_m: f64) -> Result<Option<f64>, AtmosphereError> {
    match profile {
        None => Ok(None),
        Some(f) => {
            let value = f(alt_m);
            if value.is_finite() && value > 0.0 {
                Ok(Some(value))
            } else {
                Err(AtmosphereError::InvalidProfileValue { quantity, alt_m, value })
            }
        }
    }
}

impl Atmosphere for TabulatedAtmosphere {
    fn state(&self, alt_m: f64) -> Result<AtmosphereState, AtmosphereError> {
        check_altitude("tabulated", alt_m, self.range_m)?;
        let p = &self.profiles;
        let t_tab = eval(&p.temperature_k, "temperature_k", alt_m)?;
        let p_tab = eval(&p.pressure_pa, "pressure_pa", alt_m)?;
        let rho_tab = eval(&p.density_kg_m3, "density_kg_m3", alt_m)?;
        let a_tab = eval(&p.speed_of_sound_m_s, "speed_of_sound_m_s", alt_m)?;
        let r = self.r_j_kg_k;
        let mut base: Option<AtmosphereState> = None;
        let mut base_state = || -> Result<AtmosphereState, AtmosphereError> {
            if let Some(s) = base {
                return Ok(s);
            }
            let s = self.base.state(alt_m)?;
            base = Some(s);
            Ok(s)
        };
        // Rule 1: temperature.
        let t = match (t_tab, p_tab, rho_tab, a_tab) {
            (Some(t), _, _, _) => t,
            (None, Some(pr), Some(rho), _) => pr / (rho * r),
            (None, _, _, Some(a)) => a * a / (self.gamma * r),
            _ => base_state()?.temperature_k,
        };
        // Rule 2: pressure.
        let pressure = match (p_tab, rho_tab) {
            (Some(pr), _) => pr,
            (None, Some(rho)) => rho * r * t,
            (None, None) => base_state()?.pressure_pa,
        };
        Ok(AtmosphereState {
            temperature_k: t,
            pressure_pa: pressure,
            density_kg_m3: rho_tab.unwrap_or(pressure / (r * t)),
            speed_of_sound_m_s: a_tab.unwrap_or((self.gamma * r * t).sqrt()),
        })
    }

    fn name(&self) -> &'static str {
        "tabulated"
    }

    fn valid_range_m(&self) -> (f64, f64) {
        self.range_m
    }
}
