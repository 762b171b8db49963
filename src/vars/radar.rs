//! Radar observations of the paper's output processor: range, range rate, azimuth and
//! elevation of a vehicle seen from a station fixed on the central body, as a tracking radar
//! measures them (geometric, no refraction or light time).

use crate::body::CentralBody;
use crate::frame::geodetic::{geodetic_to_body_fixed, Geodetic};
use crate::frame::ned_from_earth_fixed;
use nalgebra::{Matrix3, RowVector3, SMatrix, Vector3};

/// Partial derivatives of (range m, range rate m/s, azimuth rad, elevation rad) with respect
/// to the inertial state (r m, v m/s), one row per observable.
pub type ObservationPartials = SMatrix<f64, 4, 6>;

/// A tracking station on the central body's surface.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Station {
    /// Name, as in `[station.NAME]`.
    pub name: String,
    /// Geodetic position on the central body's ellipsoid.
    pub geodetic: Geodetic,
    /// Lowest elevation at which the station sees the vehicle, rad.
    pub min_elevation_rad: f64,
    /// Position in body-fixed axes, m.
    #[serde(skip)]
    position_bf_m: Vector3<f64>,
    /// Rotation body-fixed → local North-East-Down at the station.
    #[serde(skip)]
    ned_from_bf: Matrix3<f64>,
}

/// What a station measures of a vehicle at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Distance from the station, m.
    pub range_m: f64,
    /// Rate of change of the range, m/s (positive receding).
    pub range_rate_m_s: f64,
    /// Azimuth, clockwise from north, rad in [0, 2π).
    pub azimuth_rad: f64,
    /// Elevation above the local geodetic horizontal, rad.
    pub elevation_rad: f64,
}

impl Station {
    /// The station `name` at `geodetic` on `body`'s ellipsoid, seeing above `min_elevation_rad`.
    pub fn new(name: &str, geodetic: Geodetic, min_elevation_rad: f64, body: &CentralBody) -> Self {
        Station {
            name: name.to_owned(),
            geodetic,
            min_elevation_rad,
            position_bf_m: geodetic_to_body_fixed(&geodetic, &body.ellipsoid),
            ned_from_bf: *ned_from_earth_fixed(geodetic.lat_rad, geodetic.lon_rad).matrix(),
        }
    }

    /// The observation of a vehicle at inertial position `r_m` and velocity `v_m_s`
    /// (integration frame, relative to the body's centre) at time `t_s`.
    pub fn observe(&self, body: &CentralBody, t_s: f64, r_m: &Vector3<f64>, v_m_s: &Vector3<f64>) -> Observation {
        let rho = body.rotation.to_body_fixed(t_s, r_m) - self.position_bf_m;
        let v_rel = body.rotation.to_body_fixed(t_s, &body.relative_velocity(r_m, v_m_s));
        let range_m = rho.norm();
        let ned = self.ned_from_bf * rho;
        Observation {
            range_m,
            range_rate_m_s: rho.dot(&v_rel) / range_m,
            azimuth_rad: ned.y.atan2(ned.x).rem_euclid(std::f64::consts::TAU),
            elevation_rad: (-ned.z / range_m).clamp(-1.0, 1.0).asin(),
        }
    }

    /// ∂(range, range rate, azimuth, elevation)/∂(r, v) of [`Self::observe`] at the same
    /// arguments, analytic: with ρ the station-to-vehicle vector and u the vehicle's velocity
    /// relative to the rotating body, both in body-fixed axes (C the inertial → body-fixed
    /// rotation, ω the body's angular velocity), ∂ρ/∂r = C, ∂u/∂r = −C [ω×], ∂u/∂v = C;
    /// range rate ρ̂·u; azimuth and elevation from the local NED components of ρ.
    pub fn partials(
        &self,
        body: &CentralBody,
        t_s: f64,
        r_m: &Vector3<f64>,
        v_m_s: &Vector3<f64>,
    ) -> ObservationPartials {
        let c = body.rotation.inertial_to_body(t_s);
        let rho = c * r_m - self.position_bf_m;
        let u = c * body.relative_velocity(r_m, v_m_s);
        let range = rho.norm();
        let rho_hat = rho / range;
        let range_rate = rho_hat.dot(&u);
        let du_dr = -c * body.rotation.omega_rad_s().cross_matrix();
        let mut h = ObservationPartials::zeros();
        let range_r: RowVector3<f64> = rho_hat.transpose() * c;
        h.fixed_view_mut::<1, 3>(0, 0).copy_from(&range_r);
        let rate_rho: RowVector3<f64> = ((u - rho_hat * range_rate) / range).transpose();
        h.fixed_view_mut::<1, 3>(1, 0).copy_from(&(rate_rho * c + rho_hat.transpose() * du_dr));
        h.fixed_view_mut::<1, 3>(1, 3).copy_from(&(rho_hat.transpose() * c));
        let n = self.ned_from_bf * rho;
        let h2 = n.x * n.x + n.y * n.y;
        let horizontal = h2.sqrt();
        let az_n = RowVector3::new(-n.y / h2, n.x / h2, 0.0);
        let n2 = range * range;
        let el_n = RowVector3::new(n.z * n.x / (horizontal * n2), n.z * n.y / (horizontal * n2), -horizontal / n2);
        let n_r = self.ned_from_bf * c;
        h.fixed_view_mut::<1, 3>(2, 0).copy_from(&(az_n * n_r));
        h.fixed_view_mut::<1, 3>(3, 0).copy_from(&(el_n * n_r));
        h
    }

    /// Whether the station sees a vehicle with this observation (elevation at or above the
    /// station's minimum).
    pub fn sees(&self, o: &Observation) -> bool {
        o.elevation_rad >= self.min_elevation_rad
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::{Ellipsoid, UniformRotation};

    fn sphere(rate_rad_s: f64) -> CentralBody {
        let mut b = CentralBody::earth_wgs84();
        b.ellipsoid = Ellipsoid::sphere(6_378_137.0);
        b.rotation = UniformRotation::about_z(0.0, rate_rad_s);
        b
    }

    fn at(lat_deg: f64, lon_deg: f64, alt_m: f64) -> Geodetic {
        Geodetic { lat_rad: lat_deg.to_radians(), lon_rad: lon_deg.to_radians(), alt_m }
    }

    /// The analytic partials equal central differences of the observation (steps 1 m and
    /// 1 mm/s; truncation ~1e-10 relative) on the rotating WGS-84 Earth, for a vehicle in
    /// a general position and velocity. Tolerance 1e-7 of each row's largest entry.
    #[test]
    fn partials_match_central_differences() {
        let body = CentralBody::earth_wgs84();
        let st = Station::new("s", at(28.5, -80.6, 3.0), 0.0, &body);
        let t = 777.0;
        let r = Vector3::new(1.1e6, -5.3e6, 3.4e6);
        let v = Vector3::new(4200.0, 2100.0, -3900.0);
        let h = st.partials(&body, t, &r, &v);
        let obs = |r: &Vector3<f64>, v: &Vector3<f64>| {
            let o = st.observe(&body, t, r, v);
            nalgebra::Vector4::new(o.range_m, o.range_rate_m_s, o.azimuth_rad, o.elevation_rad)
        };
        for k in 0..6 {
            let step = if k < 3 { 1.0 } else { 1e-3 };
            let mut dr = Vector3::zeros();
            let mut dv = Vector3::zeros();
            if k < 3 {
                dr[k] = step
            } else {
                dv[k - 3] = step
            }
            let fd = (obs(&(r + dr), &(v + dv)) - obs(&(r - dr), &(v - dv))) / (2.0 * step);
            for row in 0..4 {
                let scale = h.row(row).abs().max();
                assert!(
                    (h[(row, k)] - fd[row]).abs() < 1e-7 * scale,
                    "row {row} col {k}: {} vs {}",
                    h[(row, k)],
                    fd[row]
                );
            }
        }
    }

    /// A vehicle 500 km up, 10° of longitude east of an equatorial station on a sphere: range
    /// by the law of cosines, elevation `atan2((R + h) cos Δ − R, (R + h) sin Δ)`, azimuth 90°.
    #[test]
    fn equatorial_geometry_closed_form() {
        let body = sphere(0.0);
        let st = Station::new("s", at(0.0, 0.0, 0.0), 0.0, &body);
        let (big_r, h, d) = (6_378_137.0f64, 500_000.0, 10f64.to_radians());
        let r = Vector3::new(d.cos(), d.sin(), 0.0) * (big_r + h);
        let o = st.observe(&body, 0.0, &r, &Vector3::zeros());
        let range = (big_r.powi(2) + (big_r + h).powi(2) - 2.0 * big_r * (big_r + h) * d.cos()).sqrt();
        let el = ((big_r + h) * d.cos() - big_r).atan2((big_r + h) * d.sin());
        assert!((o.range_m - range).abs() < 1e-8 * range, "{o:?}");
        assert!((o.elevation_rad - el).abs() < 1e-12 && (o.azimuth_rad - 90f64.to_radians()).abs() < 1e-12, "{o:?}");
        assert!(st.sees(&o) == (el >= 0.0));
    }

    /// Straight up from a station at 40° N on the rotating WGS-84 Earth, rising at 1 km/s in
    /// the rotating frame: elevation 90°, range = height, range rate 1 km/s; a vehicle that
    /// co-rotates has zero range rate.
    #[test]
    fn overhead_rise_and_co_rotation() {
        let body = CentralBody::earth_wgs84();
        let st = Station::new("s", at(40.0, -75.0, 100.0), 0.0, &body);
        let up_g = at(40.0, -75.0, 100_100.0);
        let r_bf = geodetic_to_body_fixed(&up_g, &body.ellipsoid);
        let t = 1234.5;
        let r = body.rotation.to_inertial(t, &r_bf);
        let normal = body.rotation.to_inertial(t, &(st.ned_from_bf.transpose() * Vector3::new(0.0, 0.0, -1.0)));
        let co_rotating = body.rotation.omega_rad_s().cross(&r);
        let o = st.observe(&body, t, &r, &(co_rotating + normal * 1000.0));
        assert!((o.range_m - 100_000.0).abs() < 1e-6, "{o:?}");
        assert!((o.elevation_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{o:?}");
        assert!((o.range_rate_m_s - 1000.0).abs() < 1e-9, "{o:?}");
        assert!(st.observe(&body, t, &r, &co_rotating).range_rate_m_s.abs() < 1e-9);
    }
}
