//! Precession (IAU 1976) and the two realisations of the mean equator and equinox of B1950.

use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

use super::{r2, r3};
use crate::time::{B1900_DAYS_FROM_J2000_TT, DAYS_PER_TROPICAL_YEAR, J2000_JD};

/// FK4 B1950.0 → FK5 J2000.0 rotation for dynamical state vectors (no E-terms, no proper-motion
/// terms) [Murray 1989, A&A 218, 325, eq. 28; Standish 1982; = Astropy `B1950_TO_J2000_M`
/// (FK4NoETerms → FK5) and SPICE "FK4" transposed]. Row-major: v_J2000 = M · v_B1950.
pub const FK4_B1950_TO_J2000: [[f64; 3]; 3] = [
    [0.999_925_679_495_687_7, -0.011_181_483_220_466_2, -0.004_859_003_815_359_2],
    [0.011_181_483_239_171_7, 0.999_937_484_893_313_5, -0.000_027_162_594_714_2],
    [0.004_859_003_772_314_3, -0.000_027_170_293_744_0, 0.999_988_194_602_374_2],
];

/// Which realisation of "mean equator and equinox of B1950" a mission uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum B1950Realisation {
    /// FK4 (the default): the B1950 frame of the star catalogues and of the state vectors of the
    /// 1950s–1980s, related to J2000 by [`FK4_B1950_TO_J2000`]. Differs from `Iau1976` by the FK4
    /// equinox correction, a rotation of 0.525″ about Z.
    #[default]
    Fk4,
    /// J2000 precessed back to B1950 with IAU 1976 precession (SPICE's "B1950" frame, ERFA
    /// `eraPmat76` at B1950.0). Use it for data produced by SPICE-based tools in "B1950".
    Iau1976,
}

impl B1950Realisation {
    /// The rotation J2000 → mean of B1950 in this realisation.
    pub fn j2000_to_b1950(self) -> Matrix3<f64> {
        match self {
            B1950Realisation::Fk4 => fk4_b1950_to_j2000().transpose(),
            B1950Realisation::Iau1976 => {
                let days = B1900_DAYS_FROM_J2000_TT + 50.0 * DAYS_PER_TROPICAL_YEAR;
                pmat76(J2000_JD, days)
            }
        }
    }
}

/// [`FK4_B1950_TO_J2000`] as a matrix.
pub fn fk4_b1950_to_j2000() -> Matrix3<f64> {
    let m = FK4_B1950_TO_J2000;
    Matrix3::new(m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2])
}

/// IAU 1976 precession angles ζ_A, z_A, θ_A (rad) from epoch `ep0` to epoch `ep1`, both two-part
/// TT Julian dates [Lieske et al. 1977, A&A 58, 1; ERFA `eraPrec76`].
pub fn prec76(ep0: (f64, f64), ep1: (f64, f64)) -> (f64, f64, f64) {
    // Arcseconds to radians.
    const DAS2R: f64 = std::f64::consts::PI / (180.0 * 3600.0);
    const DJC: f64 = 36_525.0;
    let t0 = ((ep0.0 - J2000_JD) + ep0.1) / DJC;
    let t = ((ep1.0 - ep0.0) + (ep1.1 - ep0.1)) / DJC;
    let tas2r = t * DAS2R;
    let w = 2306.2181 + (1.39656 - 0.000139 * t0) * t0;
    let zeta = (w + ((0.30188 - 0.000344 * t0) + 0.017998 * t) * t) * tas2r;
    let z = (w + ((1.09468 + 0.000066 * t0) + 0.018203 * t) * t) * tas2r;
    let theta =
        ((2004.3109 + (-0.85330 - 0.000217 * t0) * t0) + ((-0.42665 - 0.000217 * t0) - 0.041833 * t) * t) * tas2r;
    (zeta, z, theta)
}

/// IAU 1976 precession matrix from J2000 to the mean equator and equinox of the TT date
/// `jd1 + jd2` [ERFA `eraPmat76`: R3(−z_A) · R2(θ_A) · R3(−ζ_A)].
pub fn pmat76(jd1: f64, jd2: f64) -> Matrix3<f64> {
    let (zeta, z, theta) = prec76((J2000_JD, 0.0), (jd1, jd2));
    r3(-z) * r2(theta) * r3(-zeta)
}
