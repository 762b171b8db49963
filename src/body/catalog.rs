//! Constants of the solar-system bodies a mission can be centred on: GM (JPL DE421), reference
//! ellipsoid and IAU rotation elements (IAU WGCCRE 2009, Archinal et al. 2011, Celest. Mech.
//! Dyn. Astr. 109, 101, Tables 1–2 and 4–5; the values of NAIF's `pck00010.tpc`).
//!
//! The giant planets, Mars and Pluto are their system barycenters in the ephemerides (see
//! [`Body`]); the GM is then the system's, the radius and rotation the planet's.
//!
//! Rotation: for every body but the Earth and the Moon the pole (α0, δ0) is frozen at the
//! mission epoch and the prime meridian turns at the constant rate dW/dt, so the body-fixed
//! frame is a uniform rotation about a fixed axis. Neglected: the secular pole drift (≤ 0.11°
//! per century, Mars), the periodic nutation-precession terms of Mercury (W ≤ 0.01°) and
//! Jupiter (α, δ ≤ 0.002°), and for Neptune the drift of its single term over the mission
//! (N moves 52.3° per century; the term is applied at the epoch). The Earth keeps its own
//! model (WGS-84, uniform rotation about the integration frame's z axis, Greenwich angle from
//! GMST); the Moon uses the full IAU 2009 libration series at every evaluation.

use nalgebra::{Matrix3, Vector3};

use super::{CentralBody, Ellipsoid, SpinAxes, UniformRotation};
use crate::env::ephemeris::Body;
use crate::frame::{r1, r3, MoonOrientation};

const SECONDS_PER_CENTURY: f64 = 36_525.0 * 86_400.0;

/// IAU rotation elements of one body: α0 = a0 + a1·T, δ0 = d0 + d1·T (deg, T in Julian
/// centuries TDB past J2000), W = w0 + w1·d (deg, d in days TDB past J2000).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IauRotation {
    /// Pole right ascension at J2000 and its rate: (deg, deg/century).
    pub pole_ra_deg: (f64, f64),
    /// Pole declination at J2000 and its rate: (deg, deg/century).
    pub pole_dec_deg: (f64, f64),
    /// Prime meridian at J2000 and its rate: (deg, deg/day).
    pub pm_deg: (f64, f64),
}

impl IauRotation {
    /// Pole right ascension, declination and prime-meridian angle at `tdb_s` (rad), and dW/dt
    /// (rad/s). Neptune's nutation term (0.70 sin N, −0.51 cos N, −0.48 sin N with
    /// N = 357.85° + 52.316° T) is added when `neptune` is set.
    fn angles(&self, tdb_s: f64, neptune: bool) -> (f64, f64, f64, f64) {
        let t = tdb_s / SECONDS_PER_CENTURY;
        let d = tdb_s / 86_400.0;
        let (mut a, mut de, mut w) = (
            self.pole_ra_deg.0 + self.pole_ra_deg.1 * t,
            self.pole_dec_deg.0 + self.pole_dec_deg.1 * t,
            self.pm_deg.0 + self.pm_deg.1 * d,
        );
        if neptune {
            let (s, c) = (357.85 + 52.316 * t).to_radians().sin_cos();
            a += 0.70 * s;
            de -= 0.51 * c;
            w -= 0.48 * s;
        }
        (a.to_radians(), de.to_radians(), w.to_radians(), self.pm_deg.1.to_radians() / 86_400.0)
    }
}

/// The IAU 2009 rotation elements of `body` [pck00010.tpc BODYnnn_POLE_RA, _POLE_DEC, _PM];
/// `None` for the Earth (own model), the Moon (libration series in `frame::moon`) and the
/// Earth–Moon barycenter.
pub fn iau_rotation(body: Body) -> Option<IauRotation> {
    let e = |ra: (f64, f64), dec: (f64, f64), pm: (f64, f64)| {
        Some(IauRotation { pole_ra_deg: ra, pole_dec_deg: dec, pm_deg: pm })
    };
    match body {
        Body::Sun => e((286.13, 0.0), (63.87, 0.0), (84.176, 14.1844)),
        Body::Mercury => e((281.0097, -0.0328), (61.4143, -0.0049), (329.5469, 6.138_502_5)),
        Body::Venus => e((272.76, 0.0), (67.16, 0.0), (160.20, -1.481_368_8)),
        Body::Mars => e((317.68143, -0.1061), (52.88650, -0.0609), (176.630, 350.891_982_26)),
        Body::Jupiter => e((268.056595, -0.006499), (64.495303, 0.002413), (284.95, 870.536)),
        Body::Saturn => e((40.589, -0.036), (83.537, -0.004), (38.90, 810.793_902_4)),
        Body::Uranus => e((257.311, 0.0), (-15.175, 0.0), (203.81, -501.160_092_8)),
        Body::Neptune => e((299.36, 0.0), (43.46, 0.0), (253.18, 536.312_849_2)),
        Body::Pluto => e((132.993, 0.0), (-6.163, 0.0), (302.695, 56.362_522_5)),
        Body::Earth | Body::Moon | Body::EarthMoonBarycenter => None,
    }
}

/// Reference ellipsoid of `body` [IAU 2009 radii, Archinal et al. 2011 Tables 4–5 =
/// pck00010.tpc BODYnnn_RADII; equatorial and polar radius, the two equatorial radii being
/// equal for every body here]: the Earth WGS-84; the Sun, Mercury, Venus, Moon and Pluto
/// spheres of their mean radius.
pub fn reference_ellipsoid(body: Body) -> Ellipsoid {
    let oblate = |a_km: f64, b_km: f64| Ellipsoid { a_m: a_km * 1e3, flattening: (a_km - b_km) / a_km };
    match body {
        Body::Earth | Body::EarthMoonBarycenter => Ellipsoid::WGS84,
        Body::Mars => oblate(3396.19, 3376.20),
        Body::Jupiter => oblate(71492.0, 66854.0),
        Body::Saturn => oblate(60268.0, 54364.0),
        Body::Uranus => oblate(25559.0, 24973.0),
        Body::Neptune => oblate(24764.0, 24341.0),
        other => Ellipsoid::sphere(other.mean_radius_m()),
    }
}

/// Errors from building a central body.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum BodyError {
    /// A body that has no surface or rotation to fly about.
    #[error("{body} cannot be the central body (it is a barycenter, not a body); use earth or moon")]
    NotABody {
        /// The body asked for.
        body: Body,
    },
}

impl CentralBody {
    /// The solar-system body `body` as the centre of an integration frame whose axes are
    /// `frame_to_j2000`ᵀ·J2000 (the matrix takes integration-frame components to J2000), at a
    /// mission epoch of `tdb0_s` TDB seconds past J2000. GM from DE421 ([`Body::gm_m3_s2`]),
    /// ellipsoid from [`reference_ellipsoid`], rotation from [`iau_rotation`] (pole frozen at
    /// the epoch) or, for the Moon, [`MoonOrientation`]. The Earth is [`CentralBody::earth_wgs84`]
    /// (its Greenwich angle is the caller's to set).
    pub fn solar_system(body: Body, tdb0_s: f64, frame_to_j2000: &Matrix3<f64>) -> Result<CentralBody, BodyError> {
        let rotation = match body {
            Body::Earth => return Ok(CentralBody::earth_wgs84()),
            Body::EarthMoonBarycenter => return Err(BodyError::NotABody { body }),
            Body::Moon => {
                let o = MoonOrientation::at(tdb0_s);
                let omega = frame_to_j2000.transpose() * o.angular_velocity_j2000_rad_s();
                UniformRotation {
                    theta0_rad: o.w_rad,
                    rate_rad_s: o.w_dot_rad_s,
                    axes: SpinAxes::Moon { tdb0_s, frame_to_j2000: *frame_to_j2000, omega_frame_rad_s: omega },
                }
            }
            other => {
                let el = iau_rotation(other).expect("every body but earth, moon and the barycenter has elements");
                let (alpha, delta, w, w_dot) = el.angles(tdb0_s, other == Body::Neptune);
                let pole = r1(std::f64::consts::FRAC_PI_2 - delta) * r3(std::f64::consts::FRAC_PI_2 + alpha);
                UniformRotation {
                    theta0_rad: w.rem_euclid(std::f64::consts::TAU),
                    rate_rad_s: w_dot,
                    axes: SpinAxes::FixedPole { frame_to_equator: pole * frame_to_j2000 },
                }
            }
        };
        Ok(CentralBody {
            name: body.name().to_owned(),
            id: body,
            mu_m3_s2: body.gm_m3_s2(),
            ellipsoid: reference_ellipsoid(body),
            rotation,
        })
    }

    /// Unit vector of the body's north pole (spin axis) in integration-frame axes at `t_s`.
    pub fn pole_frame(&self, t_s: f64) -> Vector3<f64> {
        self.rotation.inertial_to_body(t_s).transpose() * Vector3::z()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fixed-pole frame reproduces the IAU formula R3(W)·R1(90° − δ)·R3(90° + α) written
    /// out by hand (pole direction from α, δ; W measured from the node Q = ẑ_J2000 × pole),
    /// and its spin rate is dW/dt.
    #[test]
    fn iau_mars_frame_matches_pole_and_node_geometry() {
        let tdb0 = 7.0e8;
        let mars = CentralBody::solar_system(Body::Mars, tdb0, &Matrix3::identity()).expect("a body");
        let t = tdb0 / SECONDS_PER_CENTURY;
        let (a, d) = ((317.68143 - 0.1061 * t).to_radians(), (52.88650 - 0.0609 * t).to_radians());
        let pole = Vector3::new(d.cos() * a.cos(), d.cos() * a.sin(), d.sin());
        assert!((mars.pole_frame(0.0) - pole).norm() < 1e-15, "pole {:?}", mars.pole_frame(0.0));
        // The node of the body's equator on the J2000 equator is the body-fixed x axis at W = 0.
        let node = Vector3::z().cross(&pole).normalize();
        let dt = 3.0e4;
        let w = (176.630 + 350.891_982_26 * (tdb0 + dt) / 86_400.0).to_radians();
        let x_bf = mars.rotation.to_inertial(dt, &Vector3::x());
        let expect = node * w.cos() + pole.cross(&node) * w.sin();
        // W ≈ 5e4 rad here, so the two ways of summing it differ by f64 rounding (~1e-11 rad).
        assert!((x_bf - expect).norm() < 5e-11, "prime meridian off by {:e}", (x_bf - expect).norm());
        assert!((mars.rotation.omega_rad_s() - pole * 350.891_982_26_f64.to_radians() / 86_400.0).norm() < 1e-20);
    }

    /// Neptune's nutation term is applied at the epoch; Mars's ellipsoid is the IAU one.
    #[test]
    fn neptune_term_and_mars_ellipsoid() {
        let n = CentralBody::solar_system(Body::Neptune, 0.0, &Matrix3::identity()).expect("a body");
        let sn = 357.85_f64.to_radians().sin();
        let cn = 357.85_f64.to_radians().cos();
        let (a, d) = ((299.36 + 0.70 * sn).to_radians(), (43.46 - 0.51 * cn).to_radians());
        let pole = Vector3::new(d.cos() * a.cos(), d.cos() * a.sin(), d.sin());
        assert!((n.pole_frame(0.0) - pole).norm() < 1e-15);
        let e = reference_ellipsoid(Body::Mars);
        assert!((e.b_m() - 3_376_200.0).abs() < 1e-6);
        assert_eq!(
            CentralBody::solar_system(Body::EarthMoonBarycenter, 0.0, &Matrix3::identity()),
            Err(BodyError::NotABody { body: Body::EarthMoonBarycenter })
        );
    }

    /// The Moon-centred body-fixed frame is the IAU 2009 lunar frame composed with the
    /// integration frame, and its angular velocity is the IAU one.
    #[test]
    fn moon_frame_composes_with_the_integration_frame() {
        let tdb0 = 7.6e8;
        let frame_to_j2000 = r3(0.3) * r1(-0.2);
        let moon = CentralBody::solar_system(Body::Moon, tdb0, &frame_to_j2000).expect("a body");
        let dt = 2.0e5;
        let m = MoonOrientation::at(tdb0 + dt).j2000_to_moon_fixed();
        let expect = m.matrix() * frame_to_j2000;
        assert!((moon.rotation.inertial_to_body(dt) - expect).abs().max() < 1e-15);
        let r = Vector3::new(1.0e6, -2.0e6, 0.5e6);
        assert!((moon.rotation.to_inertial(dt, &moon.rotation.to_body_fixed(dt, &r)) - r).norm() < 1e-8);
        assert!((moon.rotation.omega_rad_s().norm() - 2.6617e-6).abs() < 1e-8);
        assert_eq!(moon.ellipsoid.a_m, 1_737_400.0);
    }
}
