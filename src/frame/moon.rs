//! Moon body-fixed frame from the IAU 2009 rotation elements (Archinal et al. 2011, Celest. Mech.
//! Dyn. Astr. 109, 101, Table 2; the values of NAIF's pck00010.tpc / pck00011.tpc), which
//! approximate the mean-Earth/rotation-axis (ME) frame: X toward the mean sub-Earth point.
//!
//! Checked against CSPICE evaluating the same elements (agreement 1e-12 rad) and, independently,
//! against DE421's integrated principal-axis (PA) orientation at the DE421 epoch 1969-06-28:
//! 107″ apart, of which ≈ 104″ is the fixed ME–PA rotation of DE421 (Williams et al. 2008); the
//! angular velocity agrees to 4e-5. Lunar gravity fields (e.g. GRAIL, LP) are given in PA axes:
//! this frame is ≈ 100″ (≈ 0.9 km at the surface) off them, which matters for precise lunar
//! orbits only.

use nalgebra::{Matrix3, Vector3};

use super::{r1, r3, r3_dot, FrameId, InertialFrame, Rotation};

/// Nutation-precession angles E1..E13 of the Earth–Moon system: (constant deg, rate deg per
/// Julian century TDB) [Archinal et al. 2011, Table 2 footnote; pck00010.tpc BODY3_NUT_PREC_ANGLES].
const E: [(f64, f64); 13] = [
    (125.045, -1_935.536_452_5),
    (250.089, -3_871.072_905),
    (260.008, 475_263.332_872_5),
    (176.625, 487_269.629_985),
    (357.529, 35_999.050_957_5),
    (311.589, 964_468.499_31),
    (134.963, 477_198.869_325),
    (276.617, 12_006.300_765),
    (34.226, 63_863.513_242_5),
    (15.134, -5_806.609_357_5),
    (119.743, 131.840_64),
    (239.961, 6_003.150_382_5),
    (25.053, 473_327.796_42),
];
/// Pole right ascension: α0 = 269.9949 + 0.0031 T + Σ a_i sin E_i, deg [pck00010 BODY301_POLE_RA,
/// BODY301_NUT_PREC_RA].
const RA: (f64, f64, [f64; 13]) =
    (269.9949, 0.0031, [-3.8787, -0.1204, 0.0700, -0.0172, 0.0, 0.0072, 0.0, 0.0, 0.0, -0.0052, 0.0, 0.0, 0.0043]);
/// Pole declination: δ0 = 66.5392 + 0.0130 T + Σ d_i cos E_i, deg [BODY301_POLE_DEC, _NUT_PREC_DEC].
const DEC: (f64, f64, [f64; 13]) =
    (66.5392, 0.0130, [1.5419, 0.0239, -0.0278, 0.0068, 0.0, -0.0029, 0.0009, 0.0, 0.0, 0.0008, 0.0, 0.0, -0.0009]);
/// Prime meridian: W = 38.3213 + 13.17635815 d − 1.4e-12 d² + Σ w_i sin E_i, deg
/// [BODY301_PM, BODY301_NUT_PREC_PM].
const PM: (f64, f64, f64, [f64; 13]) = (
    38.3213,
    13.176_358_15,
    -1.4e-12,
    [3.5610, 0.1208, -0.0642, 0.0158, 0.0252, -0.0066, -0.0047, -0.0046, 0.0028, 0.0052, 0.0040, 0.0019, -0.0044],
);

const SECONDS_PER_CENTURY: f64 = 36_525.0 * 86_400.0;

/// The IAU 2009 orientation angles of the Moon at one epoch, and their rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoonOrientation {
    /// Right ascension of the north pole in J2000, rad.
    pub alpha_rad: f64,
    /// Declination of the north pole in J2000, rad.
    pub delta_rad: f64,
    /// Prime-meridian angle, rad.
    pub w_rad: f64,
    /// dα/dt, rad/s.
    pub alpha_dot_rad_s: f64,
    /// dδ/dt, rad/s.
    pub delta_dot_rad_s: f64,
    /// dW/dt, rad/s.
    pub w_dot_rad_s: f64,
}

impl MoonOrientation {
    /// The angles at `tdb_s` TDB seconds past J2000.
    pub fn at(tdb_s: f64) -> Self {
        let d = tdb_s / 86_400.0;
        let t = tdb_s / SECONDS_PER_CENTURY;
        let (mut a, mut de, mut w) = (RA.0 + RA.1 * t, DEC.0 + DEC.1 * t, PM.0 + (PM.1 + PM.2 * d) * d);
        // Rates in degrees per second.
        let (mut ad, mut ded, mut wd) =
            (RA.1 / SECONDS_PER_CENTURY, DEC.1 / SECONDS_PER_CENTURY, (PM.1 + 2.0 * PM.2 * d) / 86_400.0);
        for (i, (e0, e1)) in E.iter().enumerate() {
            let (s, c) = (e0 + e1 * t).to_radians().sin_cos();
            let edot = e1.to_radians() / SECONDS_PER_CENTURY;
            a += RA.2[i] * s;
            de += DEC.2[i] * c;
            w += PM.3[i] * s;
            ad += RA.2[i] * c * edot;
            ded -= DEC.2[i] * s * edot;
            wd += PM.3[i] * c * edot;
        }
        Self {
            alpha_rad: a.to_radians(),
            delta_rad: de.to_radians(),
            w_rad: w.to_radians().rem_euclid(std::f64::consts::TAU),
            alpha_dot_rad_s: ad.to_radians(),
            delta_dot_rad_s: ded.to_radians(),
            w_dot_rad_s: wd.to_radians(),
        }
    }

    /// J2000 → Moon-fixed rotation R3(W) · R1(90° − δ) · R3(90° + α).
    pub fn j2000_to_moon_fixed(&self) -> Rotation {
        let m = r3(self.w_rad) * r1(self.colat()) * r3(self.node());
        Rotation::from_trusted(FrameId::Inertial(InertialFrame::J2000), FrameId::MoonFixed, m)
    }

    /// Time derivative of the J2000 → Moon-fixed matrix, 1/s.
    pub fn j2000_to_moon_fixed_rate(&self) -> Matrix3<f64> {
        let (rw, rd, ra) = (r3(self.w_rad), r1(self.colat()), r3(self.node()));
        r3_dot(self.w_rad) * rd * ra * self.w_dot_rad_s - rw * r1_dot(self.colat()) * ra * self.delta_dot_rad_s
            + rw * rd * r3_dot(self.node()) * self.alpha_dot_rad_s
    }

    /// The Moon's angular velocity in J2000 axes, rad/s (from −Ṙ Rᵀ = [ω_body]×).
    pub fn angular_velocity_j2000_rad_s(&self) -> Vector3<f64> {
        let r = *self.j2000_to_moon_fixed().matrix();
        let w = -self.j2000_to_moon_fixed_rate() * r.transpose();
        let w_body = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        r.transpose() * w_body
    }

    fn colat(&self) -> f64 {
        std::f64::consts::FRAC_PI_2 - self.delta_rad
    }

    fn node(&self) -> f64 {
        std::f64::consts::FRAC_PI_2 + self.alpha_rad
    }
}

/// Derivative of [`r1`] with respect to its angle.
fn r1_dot(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(0.0, 0.0, 0.0, 0.0, -s, c, 0.0, -c, -s)
}
