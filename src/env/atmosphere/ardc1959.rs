//! ARDC 1959 model atmosphere (Minzner, Champion & Pond, AFCRC-TR-59-267), sourced part only.

use super::layers::GeopotentialLayers;
use super::{check_altitude, geopotential_m, Atmosphere, AtmosphereError, AtmosphereState, G0_M_S2, GAMMA_AIR, P0_PA};

/// Geopotential layer bases, km′ (chakravala/Geophysics.jl `src/planets.jl`, `ARDC`;
/// consistent with Anderson, *Introduction to Flight*, §3.4, which uses ARDC 1959).
const HB_KM: [f64; 7] = [0.0, 11.0, 25.0, 47.0, 53.0, 79.0, 90.0];
/// Temperature gradients, K/km′ (same source).
const LAPSE_K_KM: [f64; 7] = [-6.5, 0.0, 3.0, 0.0, -4.5, 0.0, 4.0];
/// Sea-level temperature, K (same source: 288.16 K, not 288.15).
const T0_ARDC_K: f64 = 288.16;
/// Sea-level density, kg/m³ (same source).
const RHO0_ARDC_KG_M3: f64 = 1.2250;

/// ARDC 1959 model atmosphere, geometric altitude 0 to 105 km: **only this part is sourced**.
///
/// Temperature piecewise linear in geopotential altitude (bases 0, 11, 25, 47, 53, 79, 90 km′,
/// gradients −6.5, 0, +3, 0, −4.5, 0, +4 K/km′) from T0 = 288.16 K, p0 = 101 325 Pa,
/// ρ0 = 1.2250 kg/m³; so T = 216.66 K over 11–25 km′, 282.66 K over 47–53 km′, 165.66 K over
/// 79–90 km′. The official ARDC constants (M0, R*) and its layers above about 105 km (the
/// model runs to 700 km) were not found in any available source, so:
/// - the gas constant is derived from the three cited sea-level values,
///   R = p0/(ρ0·T0) = 287.0429 J/(kg·K) (so the sea-level state satisfies p = ρRT exactly);
///   candidates such as R*/M0 with M0 = 28.966 (287.0372) differ by 2e-5, i.e. about 3e-4
///   in pressure at 105 km;
/// - geopotential uses r0 = 6356.766 km and g0′ = 9.80665 (the 1962 values);
/// - altitudes above 105 km (or below 0) are an error. For ARDC 1959 above 105 km, supply
///   user tables ([`super::TabulatedAtmosphere`]) over a base model, as the report allows.
///
/// The temperature is kinetic (M = M0 throughout the sourced range) and the speed of sound is
/// √(γ·R·T) with γ = 1.4. No ARDC tabulated values were found to test against; the tests check
/// the cited base temperatures, sea-level state and hydrostatic consistency.
#[derive(Debug, Clone)]
pub struct Ardc1959 {
    layers: GeopotentialLayers<7>,
    r_j_kg_k: f64,
}

impl Ardc1959 {
    const NAME: &'static str = "ardc1959";
    const RANGE_M: (f64, f64) = (0.0, 105.0e3);

    /// Builds the model.
    pub fn new() -> Self {
        let r_j_kg_k = P0_PA / (RHO0_ARDC_KG_M3 * T0_ARDC_K);
        let layers = GeopotentialLayers::new(
            HB_KM.map(|h| h * 1e3),
            LAPSE_K_KM.map(|l| l * 1e-3),
            T0_ARDC_K,
            P0_PA,
            G0_M_S2 / r_j_kg_k,
        );
        Self { layers, r_j_kg_k }
    }

    /// The sourced geometric altitude range (0, 105 km), m; the same as `valid_range_m`.
    pub fn sourced_range_m() -> (f64, f64) {
        Self::RANGE_M
    }

    /// The specific gas constant used, p0/(ρ0·T0), J/(kg·K).
    pub fn gas_constant_j_kg_k(&self) -> f64 {
        self.r_j_kg_k
    }
}

impl Default for Ardc1959 {
    fn default() -> Self {
        Self::new()
    }
}

impl Atmosphere for Ardc1959 {
    fn state(&self, alt_m: f64) -> Result<AtmosphereState, AtmosphereError> {
        check_altitude(Self::NAME, alt_m, Self::RANGE_M)?;
        let (t, p) = self.layers.eval(geopotential_m(alt_m));
        Ok(AtmosphereState {
            temperature_k: t,
            pressure_pa: p,
            density_kg_m3: p / (self.r_j_kg_k * t),
            speed_of_sound_m_s: (GAMMA_AIR * self.r_j_kg_k * t).sqrt(),
        })
    }

    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn valid_range_m(&self) -> (f64, f64) {
        Self::RANGE_M
    }
}
