//! Solar radiation pressure on a cannonball (sphere of constant area), the shadow function of
//! the central body and the Moon (cylindrical or conical with penumbra), and the optional
//! Poynting–Robertson drag term.
//!
//! The model evaluates accelerations from positions the caller supplies (from
//! `crate::env::ephemeris`), all relative to one origin and in one inertial frame. Not here:
//! flat-plate or attitude-dependent models, Earth albedo and infrared, solar-flux variation
//! (the flux is the constant at 1 AU scaled by 1/r²), atmospheric refraction at the limb.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Solar radiation pressure at 1 AU, N/m² [Montenbruck & Gill, *Satellite Orbits* (2000),
/// §3.4.1: P⊙ = Φ/c = 1367 W/m² / c ≈ 4.56e-6].
pub const P_SUN_1AU_N_M2: f64 = 4.56e-6;
/// Astronomical unit, m [IAU 2012 Resolution B2, exact].
pub const AU_M: f64 = 149_597_870_700.0;
/// Speed of light, m/s [SI definition, exact].
pub const C_M_S: f64 = 299_792_458.0;
/// Solar radius used for the apparent solar disk, m [IAU 2009 / DE421 ASUN = 696000 km].
pub const R_SUN_M: f64 = 696_000e3;

/// Errors from the radiation model's inputs.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum RadiationError {
    /// A parameter outside its valid range.
    #[error("{what} = {value} is out of range: {expected}")]
    OutOfRange {
        /// Parameter name with unit.
        what: &'static str,
        /// Value given.
        value: f64,
        /// What is allowed.
        expected: &'static str,
    },
    /// The spacecraft is at the Sun's centre (or a position is not finite).
    #[error("spacecraft-sun distance {distance_m} m is not a positive finite number")]
    BadGeometry {
        /// |r_sun − r_sat|.
        distance_m: f64,
    },
}

/// How the central body and the Moon shade the spacecraft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShadowModel {
    /// No shadow: always in full sunlight.
    None,
    /// Cylindrical shadow of the occulter's radius behind it, no penumbra: ν ∈ {0, 1}.
    Cylindrical,
    /// Conical umbra and penumbra from the apparent disks of Sun and occulter (the default)
    /// [M&G §3.4.2, eqs. 3.79–3.87].
    #[default]
    Conical,
}

/// A body that can hide the Sun: its centre (same origin and frame as the spacecraft) and radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Occulter {
    /// Centre of the body, m.
    pub center_m: Vector3<f64>,
    /// Radius of the body, m (mean radius; add an atmosphere height here if wanted).
    pub radius_m: f64,
}

/// Where things are at one instant, all relative to the same origin, same inertial frame.
#[derive(Debug, Clone, Copy)]
pub struct SrpGeometry<'a> {
    /// Spacecraft position, m.
    pub r_sat_m: Vector3<f64>,
    /// Sun position, m.
    pub r_sun_m: Vector3<f64>,
    /// Spacecraft velocity relative to the Sun, m/s (used only by the Poynting–Robertson term).
    pub v_sat_rel_sun_m_s: Vector3<f64>,
    /// Bodies that may shade the spacecraft (typically the central body and the Moon).
    pub occulters: &'a [Occulter],
}

/// The acceleration and the sunlit fraction ν it was computed with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SrpOutput {
    /// Acceleration, m/s², same frame as the inputs.
    pub accel_m_s2: Vector3<f64>,
    /// Fraction of the solar disk visible, 0 (umbra) … 1 (full sun).
    pub nu: f64,
}

/// Cannonball solar radiation pressure: a = ν P⊙ (1 AU/r)² Cr (A/m) ŝ, with ŝ the unit vector
/// from the Sun to the spacecraft and r their distance [M&G eq. 3.75]; optionally plus the
/// Poynting–Robertson term −ν P⊙ (1 AU/r)² Cr (A/m) (ṙ/c ŝ + v/c) [Burns, Lamy & Soter 1979,
/// Icarus 40, 1, eq. 5, with Cr in the role of Q_pr; v is the velocity relative to the Sun].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolarRadiation {
    /// Reflectivity coefficient Cr: 1 for a black body, up to 2 for a mirror facing the Sun;
    /// 1.2–1.5 is typical of spacecraft. Raising it raises the acceleration in proportion.
    pub cr: f64,
    /// Cross-section area presented to the Sun, m².
    pub area_m2: f64,
    /// Shadow model (default conical).
    pub shadow: ShadowModel,
    /// Whether to add the Poynting–Robertson term (default false; it is ~v/c ≈ 1e-4 of the
    /// pressure near the Earth and matters only over very long heliocentric arcs).
    pub poynting_robertson: bool,
    /// Pressure at 1 AU, N/m² (default [`P_SUN_1AU_N_M2`]).
    pub p_sun_1au_n_m2: f64,
}

impl SolarRadiation {
    /// A cannonball with reflectivity `cr` (0–2.5) and area `area_m2` (≥ 0), conical shadow,
    /// no Poynting–Robertson, P⊙ = 4.56e-6 N/m².
    pub fn new(cr: f64, area_m2: f64) -> Result<Self, RadiationError> {
        let s = Self {
            cr,
            area_m2,
            shadow: ShadowModel::default(),
            poynting_robertson: false,
            p_sun_1au_n_m2: P_SUN_1AU_N_M2,
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the parameters (for values set directly or deserialised).
    pub fn validate(&self) -> Result<(), RadiationError> {
        let checks = [
            ("cr", self.cr, (0.0..=2.5).contains(&self.cr), "0 <= cr <= 2.5"),
            ("area_m2", self.area_m2, self.area_m2 >= 0.0 && self.area_m2.is_finite(), "a finite area >= 0"),
            (
                "p_sun_1au_n_m2",
                self.p_sun_1au_n_m2,
                self.p_sun_1au_n_m2 >= 0.0 && self.p_sun_1au_n_m2.is_finite(),
                "a finite pressure >= 0",
            ),
        ];
        for (what, value, ok, expected) in checks {
            if !ok {
                return Err(RadiationError::OutOfRange { what, value, expected });
            }
        }
        Ok(())
    }

    /// The acceleration on a spacecraft of `mass_kg` in geometry `g`.
    pub fn acceleration(&self, g: &SrpGeometry<'_>, mass_kg: f64) -> Result<SrpOutput, RadiationError> {
        if !(mass_kg > 0.0 && mass_kg.is_finite()) {
            return Err(RadiationError::OutOfRange { what: "mass_kg", value: mass_kg, expected: "a finite mass > 0" });
        }
        let d = g.r_sat_m - g.r_sun_m;
        let r = d.norm();
        if !(r > 0.0 && r.is_finite()) {
            return Err(RadiationError::BadGeometry { distance_m: r });
        }
        let nu = self.sunlit_fraction(g);
        let s_hat = d / r;
        let k = nu * self.p_sun_1au_n_m2 * (AU_M / r).powi(2) * self.cr * self.area_m2 / mass_kg;
        let mut a = s_hat * k;
        if self.poynting_robertson {
            let rdot = g.v_sat_rel_sun_m_s.dot(&s_hat);
            a -= (s_hat * rdot + g.v_sat_rel_sun_m_s) * (k / C_M_S);
        }
        Ok(SrpOutput { accel_m_s2: a, nu })
    }

    /// ν: the product of the sunlit fractions for each occulter (exact unless two bodies cover
    /// the Sun at once, which only a simultaneous Earth and Moon eclipse does).
    pub fn sunlit_fraction(&self, g: &SrpGeometry<'_>) -> f64 {
        let mut nu = 1.0;
        for o in g.occulters {
            let sat = g.r_sat_m - o.center_m;
            let sun = g.r_sun_m - o.center_m;
            nu *= match self.shadow {
                ShadowModel::None => 1.0,
                ShadowModel::Cylindrical => shadow_cylindrical(&sat, &sun, o.radius_m),
                ShadowModel::Conical => shadow_conical(&sat, &sun, o.radius_m, R_SUN_M),
            };
        }
        nu
    }
}

/// Cylindrical shadow [M&G §3.4.2]: 0 if the spacecraft (at `r_sat_m` from the occulter's
/// centre) is behind the occulter (away from the Sun at `r_sun_m`) and within `radius_m` of the
/// shadow axis, else 1.
pub fn shadow_cylindrical(r_sat_m: &Vector3<f64>, r_sun_m: &Vector3<f64>, radius_m: f64) -> f64 {
    let e = r_sun_m.normalize();
    let s = r_sat_m.dot(&e);
    if s < 0.0 && (r_sat_m - e * s).norm() < radius_m {
        0.0
    } else {
        1.0
    }
}

/// Conical shadow with penumbra [M&G §3.4.2, eqs. 3.79–3.87]: the visible fraction of the solar
/// disk (radius `r_sun_radius_m`, centre at `r_sun_m`) seen from `r_sat_m` past an occulter of
/// radius `radius_m` at the origin.
pub fn shadow_conical(r_sat_m: &Vector3<f64>, r_sun_m: &Vector3<f64>, radius_m: f64, r_sun_radius_m: f64) -> f64 {
    let to_sun = r_sun_m - r_sat_m;
    let ds = to_sun.norm();
    let dr = r_sat_m.norm();
    if dr <= radius_m {
        return 0.0; // inside the occulter
    }
    let a = (r_sun_radius_m / ds).min(1.0).asin();
    let b = (radius_m / dr).asin();
    let c = (-r_sat_m.dot(&to_sun) / (dr * ds)).clamp(-1.0, 1.0).acos();
    disk_visible_fraction(a, b, c)
}

/// Fraction of a disk of angular radius `a` left visible by a disk of angular radius `b` whose
/// centre is `c` away (rad) [M&G eqs. 3.83–3.87; plane approximation of the sky, good for
/// a, b ≪ 1 rad and used by M&G for all cases].
pub fn disk_visible_fraction(a: f64, b: f64, c: f64) -> f64 {
    if c >= a + b {
        1.0
    } else if c <= b - a {
        0.0
    } else if c <= a - b {
        1.0 - (b * b) / (a * a)
    } else {
        // x: distance from the Sun's centre to the chord through the two intersection points,
        // y: half the chord. The angles are taken with atan2 rather than M&G's acos(x/a) and
        // acos((c − x)/b): acos near 1 loses half the digits, which for a large occulter
        // (b ≈ 65° at LEO) is a 3e-4 error in ν near the outer contact.
        let x = (c * c + a * a - b * b) / (2.0 * c);
        let y = ((a - x) * (a + x)).max(0.0).sqrt();
        let area = a * a * y.atan2(x) + b * b * y.atan2(c - x) - c * y;
        (1.0 - area / (std::f64::consts::PI * a * a)).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests;
