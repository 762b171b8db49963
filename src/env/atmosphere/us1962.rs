//! U.S. Standard Atmosphere 1962 (COESA 1962), −5 km to 700 km.

use super::layers::{GeometricLayers, GeopotentialLayers};
use super::{
    check_altitude, geopotential_m, Atmosphere, AtmosphereError, AtmosphereState, G0_M_S2, GAMMA_AIR, M0_KG_KMOL,
    P0_PA, R0_GEOPOTENTIAL_M, R_STAR_J_KMOL_K, T0_K,
};

/// Geopotential layer bases below 90 km, km′ (COESA 1962 defining table, as corrected in
/// tests/reference/data/atmosphere_us1962_layers.tsv from poliastro `coesa62.dat`,
/// cross-checked with Geophysics.jl `US62`).
const HB_KM: [f64; 8] = [0.0, 11.0, 20.0, 32.0, 47.0, 52.0, 61.0, 79.0];
/// Molecular-scale temperature gradients below 90 km, K/km′ (same source).
const LAPSE_K_KM: [f64; 8] = [-6.5, 0.0, 1.0, 2.8, 0.0, -2.0, -4.0, 0.0];
/// Geometric layer bases from 90 km, km (same source; TM linear in Z above 90 km).
const ZB_UPPER_KM: [f64; 14] =
    [90.0, 100.0, 110.0, 120.0, 150.0, 160.0, 170.0, 190.0, 230.0, 300.0, 400.0, 500.0, 600.0, 700.0];
/// TM gradients from 90 km, K/km (same source).
const LAPSE_UPPER_K_KM: [f64; 14] = [3.0, 5.0, 10.0, 20.0, 15.0, 10.0, 7.0, 5.0, 4.0, 3.3, 2.6, 1.7, 1.1, 0.0];
/// Boundary between the geopotential and the geometric formulation (H = 88.743 km′).
const Z_SPLIT_M: f64 = 90.0e3;

/// U.S. Standard Atmosphere 1962, geometric altitude −5 km to 700 km.
///
/// Built on the molecular-scale temperature TM = T·M0/M: linear in geopotential altitude below
/// 90 km (bases 0, 11, 20, 32, 47, 52, 61, 79 km′), linear in geometric altitude from 90 to
/// 700 km with gravity g0·(r0/(r0+Z))², pressure from the hydrostatic equation in closed form,
/// density ρ = p·M0/(R*·TM). Constants: g0 = 9.80665 m/s², R* = 8314.32 J/(kmol·K),
/// M0 = 28.9644 kg/kmol, r0 = 6356.766 km, T0 = 288.15 K, p0 = 101 325 Pa, γ = 1.4.
///
/// What is reported above 90 km:
/// - `temperature_k` is the **molecular-scale temperature TM**, not the kinetic temperature:
///   the kinetic T = TM·M/M0 needs the 1962 molecular-weight table M(Z), which was not found as
///   data (TM is 180.65 K at 90 km rising to 2700.65 K at 700 km, while the kinetic T tabulated
///   by the standard reaches only about 1508 K).
/// - pressure and density are exact: they need only TM.
/// - the standard defines the speed of sound only to 90 km. Above, `speed_of_sound_m_s` is the
///   same ideal-gas expression continued, √(γ·R*·TM/M0) = √(γ·p/ρ) = √(γ·R*·T/M): continuous
///   at 90 km and usable for Mach numbers, but an extrapolation (γ = 1.4 and the continuum
///   assumption both fail in the thermosphere).
///
/// Below 0 km the troposphere layer is extended to −5 km; there the model is identical to
/// USSA-1976 (same constants and layer), whose tables start at −5 km.
///
/// Accuracy: layer-base pressures match the published 1962 values to ≤ 1.2e-5 up to 79 km′
/// (table rounding); above 90 km the published values are up to 1e-4 (300 km) and 5.7e-4
/// (700 km) higher than this evaluation of the defining equations, for a reason not identified.
#[derive(Debug, Clone)]
pub struct UsStandard1962 {
    lower: GeopotentialLayers<8>,
    upper: GeometricLayers<14>,
}

impl UsStandard1962 {
    const NAME: &'static str = "us1962";
    const RANGE_M: (f64, f64) = (-5.0e3, 700.0e3);

    /// Builds the model (chains the layer-base pressures from sea level).
    pub fn new() -> Self {
        let gmr = G0_M_S2 * M0_KG_KMOL / R_STAR_J_KMOL_K;
        let lower = GeopotentialLayers::new(HB_KM.map(|h| h * 1e3), LAPSE_K_KM.map(|l| l * 1e-3), T0_K, P0_PA, gmr);
        let (tm90, p90) = lower.eval(geopotential_m(Z_SPLIT_M));
        let upper = GeometricLayers::new(
            ZB_UPPER_KM.map(|z| z * 1e3),
            LAPSE_UPPER_K_KM.map(|l| l * 1e-3),
            tm90,
            p90,
            gmr,
            R0_GEOPOTENTIAL_M,
        );
        Self { lower, upper }
    }

    /// Layer bases below 90 km as (Hb m′, TMb K, pb Pa).
    #[cfg(test)]
    pub(crate) fn lower_bases(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.lower.bases()
    }

    /// Layer bases from 90 km as (Zb m, TMb K, pb Pa).
    #[cfg(test)]
    pub(crate) fn upper_bases(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.upper.bases()
    }
}

impl Default for UsStandard1962 {
    fn default() -> Self {
        Self::new()
    }
}

impl Atmosphere for UsStandard1962 {
    fn state(&self, alt_m: f64) -> Result<AtmosphereState, AtmosphereError> {
        check_altitude(Self::NAME, alt_m, Self::RANGE_M)?;
        let (tm, p) = if alt_m <= Z_SPLIT_M { self.lower.eval(geopotential_m(alt_m)) } else { self.upper.eval(alt_m) };
        Ok(AtmosphereState {
            temperature_k: tm,
            pressure_pa: p,
            density_kg_m3: p * M0_KG_KMOL / (R_STAR_J_KMOL_K * tm),
            speed_of_sound_m_s: (GAMMA_AIR * R_STAR_J_KMOL_K * tm / M0_KG_KMOL).sqrt(),
        })
    }

    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn valid_range_m(&self) -> (f64, f64) {
        Self::RANGE_M
    }
}
