//! Triaxial (degree-2) Moon: point mass plus C20 and C22 in the Moon's principal-axis frame.

use nalgebra::Vector3;

use super::GravityField;

/// JPL DE421 header constants (PyPI `de421` 2008.1, `constants.npy`; copied to
/// `shared/reference/ephemeris/de421_header_constants.tsv`).
mod de421 {
    /// Earth–Moon barycentre GM, AU³/day² (`GMB`).
    pub const GMB_AU3_DAY2: f64 = 8.997011408268049e-10;
    /// Earth/Moon mass ratio (`EMRAT`).
    pub const EMRAT: f64 = 81.3005690699153;
    /// Astronomical unit, km (`AU`).
    pub const AU_KM: f64 = 149597870.6996262;
    /// Lunar reference radius, km (`AM`).
    pub const AM_KM: f64 = 1738.0;
    /// Lunar J2, unnormalised (`J2M`).
    pub const J2M: f64 = 2.032732576370724e-4;
    /// Lunar C22, unnormalised (`C22M`).
    pub const C22M: f64 = 2.238976709652413e-5;
}

/// Degree-2 triaxial Moon in the lunar principal-axis frame (x towards the mean Earth
/// direction, the axis of least moment of inertia; z the rotation axis, the axis of greatest
/// moment): `U = μ/r + μR²/r⁵ [C20 (3z² − r²)/2 + 3 C22 (x² − y²)]` with unnormalised C20 = −J2
/// and C22. Closed-form gradient; no degree-3 or higher terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoonTriaxial {
    mu_m3_s2: f64,
    r_ref_m: f64,
    c20: f64,
    c22: f64,
}

impl MoonTriaxial {
    /// The DE421 Moon: GM = GMB/(1+EMRAT) = 4.9028001e12 m³/s², R = 1738 km,
    /// C20 = −J2M = −2.032732576e-4, C22 = 2.238976710e-5 (JPL DE421 header). These are the
    /// values DE421 integrates with, in its principal-axis lunar frame.
    pub fn de421() -> Self {
        let au_m = de421::AU_KM * 1e3;
        let day_s = 86400.0;
        let mu_m3_s2 = de421::GMB_AU3_DAY2 / (1.0 + de421::EMRAT) * au_m * au_m * au_m / (day_s * day_s);
        Self { mu_m3_s2, r_ref_m: de421::AM_KM * 1e3, c20: -de421::J2M, c22: de421::C22M }
    }

    /// A triaxial body with `mu_m3_s2` (m³/s²), reference radius `r_ref_m` (m) and the
    /// unnormalised `c20`, `c22` (finite).
    pub fn new(mu_m3_s2: f64, r_ref_m: f64, c20: f64, c22: f64) -> Result<Self, super::GravityError> {
        super::check_mu(mu_m3_s2)?;
        super::check_radius(r_ref_m)?;
        for (name, value) in [("c20", c20), ("c22", c22)] {
            if !value.is_finite() {
                return Err(super::GravityError::InvalidParameter { name, value, requirement: "finite" });
            }
        }
        Ok(Self { mu_m3_s2, r_ref_m, c20, c22 })
    }

    /// Unnormalised C20 (= −J2).
    pub fn c20(&self) -> f64 {
        self.c20
    }

    /// Unnormalised C22.
    pub fn c22(&self) -> f64 {
        self.c22
    }

    /// Diagonal of the quadratic form Q = qx x² + qy y² + qz z² with U2 = μR² Q / r⁵.
    fn quadratic(&self) -> [f64; 3] {
        let half = 0.5 * self.c20;
        [3.0 * self.c22 - half, -3.0 * self.c22 - half, self.c20]
    }
}

impl GravityField for MoonTriaxial {
    fn acceleration(&self, r_bf_m: &Vector3<f64>) -> Vector3<f64> {
        let [qx, qy, qz] = self.quadratic();
        let (x, y, z) = (r_bf_m.x, r_bf_m.y, r_bf_m.z);
        let r2 = r_bf_m.norm_squared();
        let r = r2.sqrt();
        let q = qx * x * x + qy * y * y + qz * z * z;
        let k = self.mu_m3_s2 * self.r_ref_m * self.r_ref_m / (r2 * r2 * r);
        // ∇(Q/r⁵) = ∇Q/r⁵ − 5 Q r/r⁷.
        let radial = -self.mu_m3_s2 / (r2 * r) - 5.0 * k * q / r2;
        Vector3::new(radial * x + 2.0 * k * qx * x, radial * y + 2.0 * k * qy * y, radial * z + 2.0 * k * qz * z)
    }

    fn potential(&self, r_bf_m: &Vector3<f64>) -> f64 {
        let [qx, qy, qz] = self.quadratic();
        let (x, y, z) = (r_bf_m.x, r_bf_m.y, r_bf_m.z);
        let r2 = r_bf_m.norm_squared();
        let r = r2.sqrt();
        let q = qx * x * x + qy * y * y + qz * z * z;
        self.mu_m3_s2 / r + self.mu_m3_s2 * self.r_ref_m * self.r_ref_m * q / (r2 * r2 * r)
    }

    fn mu_m3_s2(&self) -> f64 {
        self.mu_m3_s2
    }

    fn reference_radius_m(&self) -> f64 {
        self.r_ref_m
    }
}
