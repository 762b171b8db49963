//! U.S. Standard Atmosphere 1976 (NASA-TM-X-74335 / NOAA-S/T 76-1562), −5 km to 1000 km.

use super::layers::GeopotentialLayers;
use super::us1976_upper::{Upper1976, AVOGADRO_KMOL, BOLTZMANN_J_K, Z12_M, Z7_M};
use super::{
    check_altitude, geopotential_m, Atmosphere, AtmosphereError, AtmosphereState, G0_M_S2, GAMMA_AIR, M0_KG_KMOL,
    P0_PA, R_STAR_J_KMOL_K, T0_K,
};

/// Geopotential layer bases, km′ (Table 4; the last layer runs to 84.852 km′ = 86 km).
const HB_KM: [f64; 7] = [0.0, 11.0, 20.0, 32.0, 47.0, 51.0, 71.0];
/// Molecular-scale temperature gradients, K/km′ (Table 4).
const LAPSE_K_KM: [f64; 7] = [-6.5, 0.0, 1.0, 2.8, 0.0, -2.8, -2.0];
/// M/M0 from 80 to 86 km every 0.5 km geometric (Table 8), giving the kinetic temperature
/// T = TM·M/M0 there (TM, p and ρ are unaffected).
const M_RATIO_80_86: [f64; 13] = [
    1.0, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786, 0.999741, 0.999694, 0.999641,
    0.999579,
];

/// M/M0 at geometric altitude `z` (m), 80–86 km, linear between the Table 8 entries; 1 below.
pub(crate) fn molecular_weight_ratio(z: f64) -> f64 {
    if z <= 80.0e3 {
        return 1.0;
    }
    let u = ((z - 80.0e3) / 500.0).min(12.0);
    let k = (u as usize).min(11);
    let t = u - k as f64;
    M_RATIO_80_86[k] + t * (M_RATIO_80_86[k + 1] - M_RATIO_80_86[k])
}

/// Number densities of the upper-atmosphere species, m⁻³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeciesNumberDensities {
    /// Molecular nitrogen N2.
    pub n2_m3: f64,
    /// Atomic oxygen O.
    pub o_m3: f64,
    /// Molecular oxygen O2.
    pub o2_m3: f64,
    /// Argon Ar.
    pub ar_m3: f64,
    /// Helium He.
    pub he_m3: f64,
    /// Atomic hydrogen H (zero below 150 km, where the Standard neglects it).
    pub h_m3: f64,
}

/// U.S. Standard Atmosphere 1976, geometric altitude −5 km to 1000 km.
///
/// - **−5 to 86 km**: molecular-scale temperature TM linear in geopotential altitude (Table 4
///   bases 0, 11, 20, 32, 47, 51, 71 km′), hydrostatic pressure, ρ = p·M0/(R*·TM),
///   a = √(γ·R*·TM/M0). The kinetic temperature equals TM below 80 km and is TM·M/M0 from 80
///   to 86 km (Table 8, interpolated linearly; at most 4.2e-4 below TM). Constants as
///   [`super::UsStandard1962`] (g0, R* = 8314.32, M0 = 28.9644, r0 = 6356.766 km).
/// - **86 to 1000 km**: the Standard's own upper formulation: kinetic temperature segments
///   (isothermal 186.8673 K to 91 km, elliptical to 110 km, +12 K/km to 120 km, then
///   T∞ − (T∞ − T10)·e^(−λξ) with T∞ = 1000 K), number densities of N2, O, O2, Ar, He by
///   molecular and eddy diffusion with the Table 7 transport terms, atomic hydrogen from
///   150 km by the flux solution; p = N·k·T, ρ = Σ n_i·M_i/N_A. The diffusion equations are
///   integrated once, at construction (a few ms); evaluation interpolates and integrates
///   nothing. See [`UsStandard1976::number_densities_m3`] for the species.
///
/// At 86 km the two formulations meet with the Standard's own step of about 1e-5 in p and ρ
/// (Table 9 number densities vs the hydrostatic lower part); 86 km itself uses the lower part.
/// H appears at 150 km, a step of 7e-6 in pressure, also the Standard's.
///
/// Speed of sound: the Standard defines it only to 86 km. Above, `speed_of_sound_m_s` is the
/// same ideal-gas expression continued with the local mean molar mass, √(γ·R*·T/M) with
/// M = ρ·N_A/N and γ = 1.4; it is continuous with the value below 86 km but is an
/// extrapolation (atomic species have γ ≈ 5/3; the continuum assumption fails).
#[derive(Debug, Clone)]
pub struct UsStandard1976 {
    lower: GeopotentialLayers<7>,
    upper: Upper1976,
}

impl UsStandard1976 {
    const NAME: &'static str = "us1976";
    const RANGE_M: (f64, f64) = (-5.0e3, Z12_M);

    /// Builds the model; integrates the upper-atmosphere diffusion equations (a few ms).
    pub fn new() -> Self {
        Self { lower: lower_layers(), upper: Upper1976::new() }
    }

    /// Number densities of N2, O, O2, Ar, He and H at geometric altitude `alt_m`, m⁻³;
    /// defined from 86 km to 1000 km only (errors outside).
    pub fn number_densities_m3(&self, alt_m: f64) -> Result<SpeciesNumberDensities, AtmosphereError> {
        check_altitude(Self::NAME, alt_m, (Z7_M, Z12_M))?;
        let [n2_m3, o_m3, o2_m3, ar_m3, he_m3, h_m3] = self.upper.species(alt_m);
        Ok(SpeciesNumberDensities { n2_m3, o_m3, o2_m3, ar_m3, he_m3, h_m3 })
    }

    #[cfg(test)]
    pub(crate) fn with_upper(upper: Upper1976) -> Self {
        Self { lower: lower_layers(), upper }
    }

    #[cfg(test)]
    pub(crate) fn lower_bases(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.lower.bases()
    }
}

fn lower_layers() -> GeopotentialLayers<7> {
    GeopotentialLayers::new(
        HB_KM.map(|h| h * 1e3),
        LAPSE_K_KM.map(|l| l * 1e-3),
        T0_K,
        P0_PA,
        G0_M_S2 * M0_KG_KMOL / R_STAR_J_KMOL_K,
    )
}

impl Default for UsStandard1976 {
    fn default() -> Self {
        Self::new()
    }
}

impl Atmosphere for UsStandard1976 {
    fn state(&self, alt_m: f64) -> Result<AtmosphereState, AtmosphereError> {
        check_altitude(Self::NAME, alt_m, Self::RANGE_M)?;
        if alt_m <= Z7_M {
            let (tm, p) = self.lower.eval(geopotential_m(alt_m));
            Ok(AtmosphereState {
                temperature_k: tm * molecular_weight_ratio(alt_m),
                pressure_pa: p,
                density_kg_m3: p * M0_KG_KMOL / (R_STAR_J_KMOL_K * tm),
                speed_of_sound_m_s: (GAMMA_AIR * R_STAR_J_KMOL_K * tm / M0_KG_KMOL).sqrt(),
            })
        } else {
            let u = self.upper.eval(alt_m);
            let molar_mass = u.density_kg_m3 * AVOGADRO_KMOL / u.number_density_m3;
            Ok(AtmosphereState {
                temperature_k: u.temperature_k,
                pressure_pa: u.number_density_m3 * BOLTZMANN_J_K * u.temperature_k,
                density_kg_m3: u.density_kg_m3,
                speed_of_sound_m_s: (GAMMA_AIR * R_STAR_J_KMOL_K * u.temperature_k / molar_mass).sqrt(),
            })
        }
    }

    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn valid_range_m(&self) -> (f64, f64) {
        Self::RANGE_M
    }
}
