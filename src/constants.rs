//! Physical and conversion constants, each with its definition or source.
//!
//! Model-specific constants (atmosphere layers, gravity coefficients) live with their model;
//! this file holds the ones shared across modules.

/// Standard gravity g0 in m/s² (CGPM 1901, exact).
pub const G0_M_S2: f64 = 9.806_65;
/// Metres per kilometre.
pub const M_PER_KM: f64 = 1_000.0;
/// Metres per international foot (exact, 1959 agreement).
pub const M_PER_FT: f64 = 0.304_8;
/// Kilograms per avoirdupois pound (exact, 1959 agreement).
pub const KG_PER_LB: f64 = 0.453_592_37;
/// Kilograms per slug: 1 lbf·s²/ft = 0.45359237 kg × 9.80665 m/s² / 0.3048 m.
pub const KG_PER_SLUG: f64 = KG_PER_LB * G0_M_S2 / M_PER_FT;
/// Seconds per day.
pub const S_PER_DAY: f64 = 86_400.0;
/// Ratio of specific heats of dry air (U.S. Standard Atmosphere 1962/1976).
pub const GAMMA_AIR: f64 = 1.4;
/// Specific gas constant of dry air in J/(kg·K): R* = 8314.32 J/(kmol·K) over M0 = 28.9644 kg/kmol
/// (U.S. Standard Atmosphere 1976, Table 2).
pub const R_AIR_J_KG_K: f64 = 8_314.32 / 28.964_4;
