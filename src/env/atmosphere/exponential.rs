//! Isothermal exponential atmosphere: ρ = ρ0·exp(−(h − h_ref)/H), constant temperature,
//! pressure from the ideal gas law with R_air = R*/M0.

use super::{
    check_altitude, Atmosphere, AtmosphereError, AtmosphereState, G0_M_S2, GAMMA_AIR, P0_PA, R_AIR_J_KG_K, T0_K,
};

/// Exponential density profile with a constant temperature.
///
/// Pressure is ρ·R_air·T and the speed of sound √(γ·R_air·T), with R_air = R*/M0 =
/// 287.0531 J/(kg·K) and γ = 1.4. The profile is hydrostatic only if
/// `scale_height_m` = R_air·T/g0 (as [`Exponential::earth`] is); any other combination is a
/// density fit whose pressure is merely the gas-law companion of that density.
/// Valid from −5 km to 1000 km (the span of the standards it stands in for; a modelling
/// choice, not a source).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exponential {
    /// Density at `ref_alt_m`, kg/m³ (> 0).
    pub rho0_kg_m3: f64,
    /// Density scale height H, m (> 0). Raising it thickens the upper atmosphere.
    pub scale_height_m: f64,
    /// Reference geometric altitude where the density is `rho0_kg_m3`, m.
    pub ref_alt_m: f64,
    /// Constant temperature, K (> 0).
    pub temperature_k: f64,
}

impl Exponential {
    const NAME: &'static str = "exponential";
    const RANGE_M: (f64, f64) = (-5.0e3, 1.0e6);

    /// A validated exponential atmosphere.
    pub fn new(
        rho0_kg_m3: f64,
        scale_height_m: f64,
        ref_alt_m: f64,
        temperature_k: f64,
    ) -> Result<Self, AtmosphereError> {
        let model = Self { rho0_kg_m3, scale_height_m, ref_alt_m, temperature_k };
        model.validate()?;
        Ok(model)
    }

    /// Standard Earth default: the isothermal hydrostatic atmosphere at the standard sea-level
    /// state, T = 288.15 K, ρ0 = p0/(R_air·T0) = 1.224999 kg/m³ at h = 0 (so p(0) = 101 325 Pa),
    /// H = R_air·T0/g0 = 8434.5 m (so dp/dh = −ρ·g0 holds exactly).
    pub fn earth() -> Self {
        Self {
            rho0_kg_m3: P0_PA / (R_AIR_J_KG_K * T0_K),
            scale_height_m: R_AIR_J_KG_K * T0_K / G0_M_S2,
            ref_alt_m: 0.0,
            temperature_k: T0_K,
        }
    }

    fn validate(&self) -> Result<(), AtmosphereError> {
        let bad = |parameter, value, requirement| AtmosphereError::InvalidParameter {
            model: Self::NAME,
            parameter,
            value,
            requirement,
        };
        if !(self.rho0_kg_m3.is_finite() && self.rho0_kg_m3 > 0.0) {
            return Err(bad("rho0_kg_m3", self.rho0_kg_m3, "finite and > 0"));
        }
        if !(self.scale_height_m.is_finite() && self.scale_height_m > 0.0) {
            return Err(bad("scale_height_m", self.scale_height_m, "finite and > 0"));
        }
        if !self.ref_alt_m.is_finite() {
            return Err(bad("ref_alt_m", self.ref_alt_m, "finite"));
        }
        if !(self.temperature_k.is_finite() && self.temperature_k > 0.0) {
            return Err(bad("temperature_k", self.temperature_k, "finite and > 0"));
        }
        Ok(())
    }
}

impl Atmosphere for Exponential {
    fn state(&self, alt_m: f64) -> Result<AtmosphereState, AtmosphereError> {
        check_altitude(Self::NAME, alt_m, Self::RANGE_M)?;
        self.validate()?;
        let rho = self.rho0_kg_m3 * (-(alt_m - self.ref_alt_m) / self.scale_height_m).exp();
        let rt = R_AIR_J_KG_K * self.temperature_k;
        Ok(AtmosphereState {
            temperature_k: self.temperature_k,
            pressure_pa: rho * rt,
            density_kg_m3: rho,
            speed_of_sound_m_s: (GAMMA_AIR * rt).sqrt(),
        })
    }

    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn valid_range_m(&self) -> (f64, f64) {
        Self::RANGE_M
    }
}
