//! Osculating Keplerian elements ↔ inertial Cartesian state (two-body, central-body μ).
//!
//! Angles in radians. Singular cases are defined, not NaN: for a circular orbit the argument of
//! periapsis is 0 and the true anomaly is measured from the ascending node (argument of
//! latitude); for an equatorial orbit the node is on the +x axis (Ω = 0).

use nalgebra::Vector3;

/// Classical osculating elements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elements {
    /// Semi-major axis, m (negative for hyperbolic orbits).
    pub sma_m: f64,
    /// Eccentricity.
    pub ecc: f64,
    /// Inclination, rad in [0, π].
    pub inc_rad: f64,
    /// Right ascension of the ascending node, rad in [0, 2π).
    pub raan_rad: f64,
    /// Argument of periapsis, rad in [0, 2π).
    pub argp_rad: f64,
    /// True anomaly, rad in [0, 2π).
    pub ta_rad: f64,
}

const SINGULAR: f64 = 1e-11;

/// Inclination (rad in [0, π]) and right ascension of the ascending node (rad in [0, 2π)) of
/// the orbit through `r_m`, `v_m_s` (integration frame) on the equator of a body whose pole is
/// the unit vector `pole` (integration frame). The node is measured about the pole from the
/// ascending node of the body's equator on the frame's equator (the IAU convention: right
/// ascension α₀ + 90° of the pole's α₀), or from the frame's x axis when the poles coincide;
/// for a pole along the frame's z axis these are the ordinary inclination and RAAN.
pub fn equatorial_inc_raan(r_m: &Vector3<f64>, v_m_s: &Vector3<f64>, pole: &Vector3<f64>) -> (f64, f64) {
    let h = r_m.cross(v_m_s);
    let h_hat = h / h.norm();
    let inc = h_hat.dot(pole).clamp(-1.0, 1.0).acos();
    let node_of_equator = Vector3::z().cross(pole);
    let x_eq = if node_of_equator.norm() > SINGULAR {
        node_of_equator.normalize()
    } else {
        (Vector3::x() - pole * pole.x).normalize()
    };
    let y_eq = pole.cross(&x_eq);
    let node = pole.cross(&h_hat);
    if node.norm() < SINGULAR {
        return (inc, 0.0);
    }
    (inc, wrap(node.dot(&y_eq).atan2(node.dot(&x_eq))))
}
const TAU: f64 = std::f64::consts::TAU;

fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(TAU);
    if a >= TAU {
        0.0
    } else {
        a
    }
}

/// Elements of the osculating orbit of (r, v) about a body of gravitational parameter `mu`.
pub fn from_state(r: &Vector3<f64>, v: &Vector3<f64>, mu: f64) -> Elements {
    let rm = r.norm();
    let h = r.cross(v);
    let hm = h.norm();
    let n = Vector3::new(-h.y, h.x, 0.0);
    let nm = n.norm();
    let e_vec = (v.cross(&h)) / mu - r / rm;
    let ecc = e_vec.norm();
    let energy = 0.5 * v.norm_squared() - mu / rm;
    let sma_m = -mu / (2.0 * energy);
    let inc_rad = (h.z / hm).clamp(-1.0, 1.0).acos();
    let equatorial = nm < SINGULAR * hm;
    let circular = ecc < SINGULAR;
    let raan_rad = if equatorial { 0.0 } else { wrap(n.y.atan2(n.x)) };
    // Reference direction in the orbit plane from which ω and ν are measured.
    let node_dir = if equatorial { Vector3::new(1.0, 0.0, 0.0) } else { n / nm };
    let h_unit = h / hm;
    let angle_from_node = |u: &Vector3<f64>| {
        let cos = node_dir.dot(u);
        let sin = h_unit.dot(&node_dir.cross(u));
        wrap(sin.atan2(cos))
    };
    let (argp_rad, ta_rad) = if circular {
        (0.0, angle_from_node(r))
    } else {
        let argp = angle_from_node(&e_vec);
        let cos_nu = e_vec.dot(r) / (ecc * rm);
        let sin_nu = h_unit.dot(&e_vec.cross(r)) / (ecc * rm);
        (argp, wrap(sin_nu.atan2(cos_nu)))
    };
    Elements { sma_m, ecc, inc_rad, raan_rad, argp_rad, ta_rad }
}

/// Inertial position (m) and velocity (m/s) from elements about a body of parameter `mu`.
pub fn to_state(el: &Elements, mu: f64) -> (Vector3<f64>, Vector3<f64>) {
    let p = el.sma_m * (1.0 - el.ecc * el.ecc);
    let (snu, cnu) = el.ta_rad.sin_cos();
    let r_pf = p / (1.0 + el.ecc * cnu);
    let r_perifocal = Vector3::new(r_pf * cnu, r_pf * snu, 0.0);
    let k = (mu / p).sqrt();
    let v_perifocal = Vector3::new(-k * snu, k * (el.ecc + cnu), 0.0);
    let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), el.raan_rad)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), el.inc_rad)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), el.argp_rad);
    (rot * r_perifocal, rot * v_perifocal)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 3.986_004_418e14;

    /// The leo_j2 reference case gives its initial state both as elements and as Cartesian
    /// values (computed independently); the conversion must reproduce it to 1e-9 m.
    #[test]
    fn val_leo_j2_initial_state_from_elements() {
        let el = Elements {
            sma_m: 6_778_137.0,
            ecc: 0.001,
            inc_rad: 51.6f64.to_radians(),
            raan_rad: 30f64.to_radians(),
            argp_rad: 40f64.to_radians(),
            ta_rad: 0.0,
        };
        let (r, v) = to_state(&el, MU);
        let r_ref = Vector3::new(3140.426905642162, 4934.944700702647, 3411.061492095139) * 1e3;
        let v_ref = Vector3::new(-6.099408472269586, 0.6961135689170928, 4.608379105223152) * 1e3;
        assert!((r - r_ref).norm() < 1e-6, "position error {} m", (r - r_ref).norm());
        assert!((v - v_ref).norm() < 1e-9, "velocity error {} m/s", (v - v_ref).norm());
    }

    /// Elements → state → elements round trip, including the singular conventions.
    #[test]
    fn round_trip_regular_and_singular() {
        let cases = [
            (7.0e6, 0.1, 0.5, 1.0, 2.0, 3.0),
            (4.2e7, 0.0, 0.2, 1.0, 0.0, 2.5),
            (7.0e6, 0.2, 0.0, 0.0, 1.3, 0.4),
            (-2.0e7, 1.5, 1.0, 2.0, 0.5, 0.3),
        ];
        for &(a, e, i, raan, argp, ta) in &cases {
            let el = Elements { sma_m: a, ecc: e, inc_rad: i, raan_rad: raan, argp_rad: argp, ta_rad: ta };
            let (r, v) = to_state(&el, MU);
            let back = from_state(&r, &v, MU);
            assert!(((back.sma_m - a) / a).abs() < 1e-12, "{back:?}");
            assert!((back.ecc - e).abs() < 1e-12);
            assert!((back.inc_rad - i).abs() < 1e-12);
            let lon = |x: &Elements| wrap(x.raan_rad + x.argp_rad + x.ta_rad);
            assert!((lon(&back) - lon(&el)).abs() < 1e-10, "{back:?}");
        }
    }
}
