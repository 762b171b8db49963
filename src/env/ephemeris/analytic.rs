//! Embedded low-precision geocentric Sun and Moon: the series of Montenbruck & Gill, *Satellite
//! Orbits* (Springer 2000), §3.3.2, eqs. (3.43)–(3.49), referred to the mean ecliptic and equinox
//! of J2000 and rotated to the J2000 equator by ε = 23.43929111°.
//!
//! One change to the book: the Sun's argument of perigee Ω+ω drifts by +0.3226°/century against
//! the fixed J2000 equinox (shared/notes/environment.md §3; the book holds it at 282.94°, which
//! makes the direction error grow to 10′ at ±50 yr). Accuracy against DE421 over 1950–2050,
//! measured in `tests.rs` on 1000 epochs: see [`AnalyticSunMoon`].

use nalgebra::Vector3;

use super::{Body, Ephemeris, EphemerisError};

/// Obliquity of the J2000 ecliptic, rad [M&G eq. 3.45: 23.43929111°].
const EPS_J2000_RAD: f64 = 23.439_291_11 * DEG;
const DEG: f64 = std::f64::consts::PI / 180.0;
const ARCSEC: f64 = DEG / 3600.0;
/// Earth/Moon mass ratio [DE421 header EMRAT].
const EMRAT: f64 = 81.300_569_069_915_3;
const SECONDS_PER_CENTURY: f64 = 36_525.0 * 86_400.0;

/// Geocentric Sun and Moon from short analytic series; the default ephemeris.
///
/// Measured against DE421 at 1000 epochs over 1950–2050 (test `val_de421_analytic_1950_2050`):
/// Moon position rms 218 km, q99 453 km, max 498 km; Moon direction rms 1.3′, max 4.2′;
/// Sun direction rms 0.25′, max 0.57′; Sun distance max 8.5e-5 relative (13 000 km).
/// Outside 1950–2050 it degrades slowly (the secular terms are linear in T): at 1910 the Moon
/// is 304 km and the Sun 0.69′ off. It knows only the Sun, Earth, Moon and Earth–Moon
/// barycenter; any other body is an error naming the SPK option. Cost: ~1 µs for Sun + Moon.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AnalyticSunMoon;

impl AnalyticSunMoon {
    /// Geocentric Sun, m, J2000 axes, at `tdb_s` TDB seconds past J2000 [M&G eq. 3.43–3.44,
    /// with the perigee drift].
    pub fn sun_geocentric_m(tdb_s: f64) -> Vector3<f64> {
        let t = tdb_s / SECONDS_PER_CENTURY;
        // Mean anomaly and longitude of perigee, deg [M&G eq. 3.43; drift 0.3226°/cy, notes §3].
        let m = (357.5256 + 35_999.049 * t) * DEG;
        let perigee = (282.9400 + 0.3226 * t) * DEG;
        let lambda = perigee + m + (6892.0 * m.sin() + 72.0 * (2.0 * m).sin()) * ARCSEC;
        let r_m = (149.619 - 2.499 * m.cos() - 0.021 * (2.0 * m).cos()) * 1e9;
        ecliptic_to_equatorial(r_m, lambda, 0.0)
    }

    /// Geocentric Moon, m, J2000 axes, at `tdb_s` TDB seconds past J2000 [M&G eq. 3.46–3.49].
    pub fn moon_geocentric_m(tdb_s: f64) -> Vector3<f64> {
        let t = tdb_s / SECONDS_PER_CENTURY;
        // Fundamental arguments, deg [M&G eq. 3.47]; −1.3972° T refers L0 to the J2000 equinox.
        let l0 = (218.316_17 + 481_267.880_88 * t - 1.3972 * t) * DEG;
        let l = (134.962_92 + 477_198.867_53 * t) * DEG;
        let lp = (357.525_43 + 35_999.049_44 * t) * DEG;
        let f = (93.272_83 + 483_202.018_73 * t) * DEG;
        let d = (297.850_27 + 445_267.111_35 * t) * DEG;
        // Longitude perturbations, arcsec [M&G eq. 3.48].
        let dlambda = 22_640.0 * l.sin() + 769.0 * (2.0 * l).sin() - 4_586.0 * (l - 2.0 * d).sin()
            + 2_370.0 * (2.0 * d).sin()
            - 668.0 * lp.sin()
            - 412.0 * (2.0 * f).sin()
            - 212.0 * (2.0 * l - 2.0 * d).sin()
            - 206.0 * (l + lp - 2.0 * d).sin()
            + 192.0 * (l + 2.0 * d).sin()
            - 165.0 * (lp - 2.0 * d).sin()
            + 148.0 * (l - lp).sin()
            - 125.0 * d.sin()
            - 110.0 * (l + lp).sin()
            - 55.0 * (2.0 * f - 2.0 * d).sin();
        let lambda = l0 + dlambda * ARCSEC;
        // Latitude, arcsec [M&G eq. 3.48].
        let beta = 18_520.0 * (f + lambda - l0 + (412.0 * (2.0 * f).sin() + 541.0 * lp.sin()) * ARCSEC).sin()
            - 526.0 * (f - 2.0 * d).sin()
            + 44.0 * (l + f - 2.0 * d).sin()
            - 31.0 * (-l + f - 2.0 * d).sin()
            - 25.0 * (-2.0 * l + f).sin()
            - 23.0 * (lp + f - 2.0 * d).sin()
            + 21.0 * (-l + f).sin()
            + 11.0 * (-lp + f - 2.0 * d).sin();
        // Distance, km [M&G eq. 3.49].
        let r_km = 385_000.0
            - 20_905.0 * l.cos()
            - 3_699.0 * (2.0 * d - l).cos()
            - 2_956.0 * (2.0 * d).cos()
            - 570.0 * (2.0 * l).cos()
            + 246.0 * (2.0 * l - 2.0 * d).cos()
            - 205.0 * (lp - 2.0 * d).cos()
            - 171.0 * (l + 2.0 * d).cos()
            - 152.0 * (l + lp - 2.0 * d).cos();
        ecliptic_to_equatorial(r_km * 1e3, lambda, beta * ARCSEC)
    }

    /// Geocentric position of one of the supported bodies, m, J2000 axes.
    fn geocentric_m(body: Body, tdb_s: f64) -> Option<Vector3<f64>> {
        match body {
            Body::Earth => Some(Vector3::zeros()),
            Body::Sun => Some(Self::sun_geocentric_m(tdb_s)),
            Body::Moon => Some(Self::moon_geocentric_m(tdb_s)),
            Body::EarthMoonBarycenter => Some(Self::moon_geocentric_m(tdb_s) / (1.0 + EMRAT)),
            _ => None,
        }
    }
}

/// Spherical ecliptic (J2000) coordinates to Cartesian J2000 equatorial: R1(−ε).
fn ecliptic_to_equatorial(r: f64, lambda: f64, beta: f64) -> Vector3<f64> {
    let (sl, cl) = lambda.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let (x, y, z) = (r * cb * cl, r * cb * sl, r * sb);
    let (se, ce) = EPS_J2000_RAD.sin_cos();
    Vector3::new(x, ce * y - se * z, se * y + ce * z)
}

impl Ephemeris for AnalyticSunMoon {
    fn position_m(&self, target: Body, center: Body, tdb_s: f64) -> Result<Vector3<f64>, EphemerisError> {
        if !tdb_s.is_finite() {
            return Err(EphemerisError::NonFiniteEpoch { tdb_s });
        }
        match (Self::geocentric_m(target, tdb_s), Self::geocentric_m(center, tdb_s)) {
            (Some(t), Some(c)) => Ok(t - c),
            _ => Err(EphemerisError::NotInAnalytic { target, center }),
        }
    }
}
