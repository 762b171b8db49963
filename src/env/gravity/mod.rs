//! Gravity fields of a central body, evaluated in that body's body-fixed frame.
//!
//! What it is for: the gravitational acceleration (m/s²) and potential (m²/s²) at a position
//! `r_bf_m` (m) given in the central body's body-fixed frame (ECEF/ITRF-like for the Earth, the
//! principal-axis frame for the Moon), plus the third-body perturbation of a point mass.
//! Models: [`PointMass`], closed-form zonal J2–J4 ([`Zonal`]), fully normalised spherical
//! harmonics of any degree and order ([`SphericalHarmonics`], EGM96 / JGM-3 / EIGEN-6S to degree
//! 12 embedded, any ICGEM `.gfc` file by path), the DE421 triaxial Moon ([`MoonTriaxial`]), and a
//! serde-able [`GravitySpec`] that builds any of them as a `Box<dyn GravityField>`.
//!
//! What it is not: no frame rotation (the caller rotates inertial ↔ body-fixed), no solid-Earth
//! or ocean tides, no time-variable coefficients (ICGEM `trnd`/`acos`/`asin` terms are read and
//! dropped: the field is the `gfct` mean value at the file's `t0`, not G(t0) = gfct + Σ acos,
//! which pyshtools' reader returns), no permanent-tide conversion between tide systems
//! (coefficients are used as the file gives them), no relativistic terms.
//!
//! Sign convention: the potential is positive, `U = μ/r` for a point mass, and the acceleration
//! is `a = +∇U`. Every model is singular at the origin and returns non-finite values there.

mod coefficients;
mod error;
mod gfc;
mod harmonics;
mod moon;
mod spec;
mod third_body;
mod zonal;

#[cfg(test)]
mod validation_tests;

use nalgebra::Vector3;

pub use coefficients::{EmbeddedModel, GravityCoefficients, TideSystem};
pub use error::{GfcErrorKind, GravityError};
pub use harmonics::SphericalHarmonics;
pub use moon::MoonTriaxial;
pub use spec::{model_by_name, GravitySpec};
pub use third_body::third_body_acceleration;
pub use zonal::{Zonal, ZonalSet};

/// A gravity field of a central body, evaluated in the body's body-fixed frame.
///
/// All methods take `&self` and allocate nothing: implementations keep any per-evaluation state
/// on the stack, so one field can be shared between threads (`Send + Sync`).
pub trait GravityField: Send + Sync {
    /// Gravitational acceleration (m/s², body-fixed frame) at `r_bf_m` (m, body-fixed frame).
    fn acceleration(&self, r_bf_m: &Vector3<f64>) -> Vector3<f64>;
    /// Gravitational potential (m²/s², positive, `a = +∇U`) at `r_bf_m` (m, body-fixed frame).
    fn potential(&self, r_bf_m: &Vector3<f64>) -> f64;
    /// Gravitational parameter GM of the central body (m³/s²).
    fn mu_m3_s2(&self) -> f64;
    /// Reference radius of the field's coefficients (m); 0 for a point mass.
    fn reference_radius_m(&self) -> f64;
}

/// Checks that a gravitational parameter is positive and finite.
pub(crate) fn check_mu(mu_m3_s2: f64) -> Result<(), GravityError> {
    if mu_m3_s2.is_finite() && mu_m3_s2 > 0.0 {
        Ok(())
    } else {
        Err(GravityError::InvalidParameter { name: "mu_m3_s2", value: mu_m3_s2, requirement: "positive and finite" })
    }
}

/// Checks that a reference radius is positive and finite.
pub(crate) fn check_radius(r_ref_m: f64) -> Result<(), GravityError> {
    if r_ref_m.is_finite() && r_ref_m > 0.0 {
        Ok(())
    } else {
        Err(GravityError::InvalidParameter { name: "r_ref_m", value: r_ref_m, requirement: "positive and finite" })
    }
}

/// Newtonian point mass: `a = −μ r / |r|³`, `U = μ / |r|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    mu_m3_s2: f64,
}

impl PointMass {
    /// A point mass with gravitational parameter `mu_m3_s2` (m³/s², positive and finite).
    pub fn new(mu_m3_s2: f64) -> Result<Self, GravityError> {
        check_mu(mu_m3_s2)?;
        Ok(Self { mu_m3_s2 })
    }
}

impl GravityField for PointMass {
    fn acceleration(&self, r_bf_m: &Vector3<f64>) -> Vector3<f64> {
        let r2 = r_bf_m.norm_squared();
        let r = r2.sqrt();
        r_bf_m * (-self.mu_m3_s2 / (r2 * r))
    }

    fn potential(&self, r_bf_m: &Vector3<f64>) -> f64 {
        self.mu_m3_s2 / r_bf_m.norm()
    }

    fn mu_m3_s2(&self) -> f64 {
        self.mu_m3_s2
    }

    fn reference_radius_m(&self) -> f64 {
        0.0
    }
}
