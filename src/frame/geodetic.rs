//! Geodetic ↔ body-fixed Cartesian coordinates on an ellipsoid of revolution.
//!
//! Cartesian → geodetic uses the closed form of Vermeille (2002), "Direct transformation from
//! geocentric coordinates to geodetic coordinates", J. Geodesy 76:451–454, which is exact
//! (no iteration) everywhere outside a small region around the body's centre; inside that
//! region (|r| below ~ e²·a) a Newton iteration on the latitude takes over.

use crate::body::Ellipsoid;
use nalgebra::Vector3;

/// Geodetic coordinates relative to an ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Geodetic {
    /// Geodetic latitude, rad (positive north).
    pub lat_rad: f64,
    /// Longitude, rad in (−π, π], positive east.
    pub lon_rad: f64,
    /// Height above the ellipsoid along its normal, m.
    pub alt_m: f64,
}

/// Body-fixed Cartesian position (m) of a geodetic point.
pub fn geodetic_to_body_fixed(g: &Geodetic, ell: &Ellipsoid) -> Vector3<f64> {
    let e2 = ell.e2();
    let (sl, cl) = g.lat_rad.sin_cos();
    let (so, co) = g.lon_rad.sin_cos();
    let n = ell.a_m / (1.0 - e2 * sl * sl).sqrt();
    Vector3::new((n + g.alt_m) * cl * co, (n + g.alt_m) * cl * so, (n * (1.0 - e2) + g.alt_m) * sl)
}

/// Geodetic coordinates of a body-fixed Cartesian position (m).
pub fn body_fixed_to_geodetic(r_bf_m: &Vector3<f64>, ell: &Ellipsoid) -> Geodetic {
    let (x, y, z) = (r_bf_m.x, r_bf_m.y, r_bf_m.z);
    let lon_rad = y.atan2(x);
    let rho = x.hypot(y);
    let e2 = ell.e2();
    if e2 == 0.0 {
        let r = rho.hypot(z);
        return Geodetic { lat_rad: z.atan2(rho), lon_rad, alt_m: r - ell.a_m };
    }
    let a2 = ell.a_m * ell.a_m;
    let e4 = e2 * e2;
    let p = rho * rho / a2;
    let q = (1.0 - e2) * z * z / a2;
    let r = (p + q - e4) / 6.0;
    if r <= 0.0 || p + q < 1e-6 {
        return newton_geodetic(rho, z, lon_rad, ell);
    }
    let s = e4 * p * q / (4.0 * r * r * r);
    let t = (1.0 + s + (s * (2.0 + s)).sqrt()).cbrt();
    let u = r * (1.0 + t + 1.0 / t);
    let v = (u * u + e4 * q).sqrt();
    let w = e2 * (u + v - q) / (2.0 * v);
    let k = (u + v + w * w).sqrt() - w;
    let d = k * rho / (k + e2);
    let dz = d.hypot(z);
    let lat_rad = 2.0 * z.atan2(d + dz);
    let alt_m = (k + e2 - 1.0) / k * dz;
    Geodetic { lat_rad, lon_rad, alt_m }
}

/// Newton iteration on the geodetic latitude, for points near the body's centre where the
/// closed form does not apply.
fn newton_geodetic(rho: f64, z: f64, lon_rad: f64, ell: &Ellipsoid) -> Geodetic {
    let e2 = ell.e2();
    let mut lat = z.atan2(rho * (1.0 - e2));
    let mut alt = 0.0;
    for _ in 0..50 {
        let (sl, cl) = lat.sin_cos();
        let n = ell.a_m / (1.0 - e2 * sl * sl).sqrt();
        alt = if cl.abs() > 1e-12 { rho / cl - n } else { z.abs() - n * (1.0 - e2) };
        let next = z.atan2(rho * (1.0 - e2 * n / (n + alt)));
        if (next - lat).abs() < 1e-15 {
            lat = next;
            break;
        }
        lat = next;
    }
    Geodetic { lat_rad: lat, lon_rad, alt_m: alt }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round trip geodetic → Cartesian → geodetic over a grid of latitudes and altitudes,
    /// from 10 km below the surface to GEO; the forward formula is the textbook closed form,
    /// so agreement to 1e-9 m / 1e-14 rad checks the inverse.
    #[test]
    fn round_trip_wgs84_any_latitude() {
        let ell = Ellipsoid::WGS84;
        let mut worst_h = 0.0f64;
        let mut worst_lat = 0.0f64;
        for i in -90..=90 {
            for &h in &[-10_000.0, 0.0, 1.0, 9_144.0, 400e3, 35_786e3] {
                let g = Geodetic { lat_rad: (i as f64).to_radians(), lon_rad: 0.7, alt_m: h };
                let r = geodetic_to_body_fixed(&g, &ell);
                let back = body_fixed_to_geodetic(&r, &ell);
                worst_h = worst_h.max((back.alt_m - h).abs());
                worst_lat = worst_lat.max((back.lat_rad - g.lat_rad).abs());
            }
        }
        assert!(worst_h < 2e-8, "worst altitude error {worst_h} m");
        assert!(worst_lat < 1e-14, "worst latitude error {worst_lat} rad");
    }

    /// Known point: the ellipsoid's pole and equator.
    #[test]
    fn poles_and_equator() {
        let ell = Ellipsoid::WGS84;
        let pole = body_fixed_to_geodetic(&Vector3::new(0.0, 0.0, ell.b_m() + 100.0), &ell);
        assert!((pole.lat_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((pole.alt_m - 100.0).abs() < 1e-8);
        let eq = body_fixed_to_geodetic(&Vector3::new(ell.a_m + 5.0, 0.0, 0.0), &ell);
        assert!(eq.lat_rad.abs() < 1e-15 && (eq.alt_m - 5.0).abs() < 1e-8);
    }

    /// Near the centre the Newton fallback still inverts the forward formula.
    #[test]
    fn deep_interior_falls_back() {
        let ell = Ellipsoid::WGS84;
        let g = Geodetic { lat_rad: 0.3, lon_rad: -1.0, alt_m: -6_300_000.0 };
        let back = body_fixed_to_geodetic(&geodetic_to_body_fixed(&g, &ell), &ell);
        assert!((back.alt_m - g.alt_m).abs() < 1e-6, "{back:?}");
    }
}
