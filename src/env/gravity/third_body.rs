//! Third-body (point-mass) perturbation relative to the central body.

use nalgebra::Vector3;

/// Perturbing acceleration (m/s²) of a point mass `mu_body_m3_s2` (m³/s²) at `r_body_m` (m) on
/// a satellite at `r_sat_m` (m), both relative to the central body and in the same frame (any
/// frame; the result is in it): the direct pull minus the pull on the central body,
/// `a = μ [(r_b − r_s)/|r_b − r_s|³ − r_b/|r_b|³]`.
///
/// Evaluated in Battin's form (*An Introduction to the Mathematics and Methods of
/// Astrodynamics*, rev. ed. 1999, ch. 8, the f(q) function of Encke's method), which avoids the cancellation of the two nearly
/// equal terms when |r_s| ≪ |r_b| (a relative error of about ε·|r_b|/|r_s| in the plain form,
/// ~2e-12 for the Sun on a LEO satellite): with d = r_s − r_b,
/// `q = r_s·(r_s − 2 r_b)/|r_b|²`, `f(q) = q (3 + 3q + q²) / (1 + (1+q)^{3/2})` = (1+q)^{3/2} − 1,
/// `a = −μ (r_s + f(q) r_b) / |d|³`.
///
/// Non-finite when the satellite is at the body (d = 0) or the body at the centre (r_b = 0).
pub fn third_body_acceleration(mu_body_m3_s2: f64, r_sat_m: &Vector3<f64>, r_body_m: &Vector3<f64>) -> Vector3<f64> {
    let d = r_sat_m - r_body_m;
    let q = r_sat_m.dot(&(r_sat_m - 2.0 * r_body_m)) / r_body_m.norm_squared();
    // 1 + q = |d|²/|r_b|² ≥ 0, so the square root is real.
    let f = q * (3.0 + 3.0 * q + q * q) / (1.0 + (1.0 + q) * (1.0 + q).sqrt());
    let d2 = d.norm_squared();
    (r_sat_m + r_body_m * f) * (-mu_body_m3_s2 / (d2 * d2.sqrt()))
}
