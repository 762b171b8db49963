//! The analytic impact prediction (`iip_lat_deg`, `iip_lon_deg`, `iip_time_s`) against the
//! engine's own integration of the same vacuum flight to the ellipsoid: from every print point
//! of a suborbital arc over the rotating WGS-84 Earth, and of a hyperbolic arrival, the
//! predicted impact matches where and when the integrated trajectory crossed altitude 0.

use crate::common;

use common::Points;
use mats::vars::Var;
use nalgebra::Vector3;

/// A coast under point-mass gravity (no air) from `r_m`, `v_m_s` (J2000) to altitude 0.
fn deck(r_m: Vector3<f64>, v_m_s: Vector3<f64>) -> String {
    format!(
        r#"
[mission]
name = "impact"
epoch = "2024-01-01T00:00:00 TT"
frame = "j2000"

[vehicle.rv]
mass_kg = 500.0
initial.cartesian = {{ r_m = [{:?}, {:?}, {:?}], v_m_s = [{:?}, {:?}, {:?}] }}

[phase.1]
integrator = "rkf78"
rel_tol = 1e-13
abs_tol = 1e-9
step_s = 1.0
max_step_s = 30.0
gravity = {{ model = "point" }}
drag = false
print_interval_s = 30.0
end = [{{ var = "alt_m", op = "fall", value = 0.0 }}, {{ var = "t_s", op = "reach", value = 1.0e5 }}]
"#,
        r_m.x, r_m.y, r_m.z, v_m_s.x, v_m_s.y, v_m_s.z
    )
}

fn fly(text: &str) -> Vec<mats::vars::Derived> {
    let mission = mats::deck::load_str(text, "impact.toml", &[]).expect("deck loads");
    let mut sink = Points::default();
    mats::mission::run(&mission, &mut sink).expect("run");
    sink.0
}

/// Largest differences (deg, deg, s) between each point's prediction and the impact the
/// trajectory reached (its last point, at altitude 0).
fn prediction_errors(points: &[mats::vars::Derived]) -> (f64, f64, f64) {
    let last = points.last().expect("points");
    assert!(last.geo.alt_m.abs() < 1e-3, "the run ends on the surface: {} m", last.geo.alt_m);
    let (lat, lon, t) = (Var::Lat.eval(last), Var::Lon.eval(last), last.s.t_s);
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for d in &points[..points.len() - 1] {
        let (p_lat, p_lon, p_t) = (Var::ImpactLat.eval(d), Var::ImpactLon.eval(d), Var::ImpactTime.eval(d));
        assert!(p_t > 0.0, "t {}: impact predicted in the past ({p_t} s)", d.s.t_s);
        worst.0 = worst.0.max((p_lat - lat).abs());
        worst.1 = worst.1.max((p_lon - lon).abs());
        worst.2 = worst.2.max((d.s.t_s + p_t - t).abs());
    }
    worst
}

/// A 1 900 km suborbital arc from 35° N, launched north-east at 5.5 km/s and 25° above the
/// horizon (inertial), over the rotating WGS-84 ellipsoid. Tolerances 1e-8 deg (1 mm) and
/// 1e-6 s: the prediction stops refining within 1 mm of the surface (measured: 6e-10 deg,
/// 8e-9 s), the integration runs at 1e-13 and the impact event is located to 1e-9 s.
#[test]
fn val_impact_prediction_suborbital_arc() {
    let (lat, lon): (f64, f64) = (35f64.to_radians(), 20f64.to_radians());
    let up = Vector3::new(lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin());
    let east = Vector3::new(-lon.sin(), lon.cos(), 0.0);
    let north = up.cross(&east);
    let r = up * (6_378_137.0 + 120_000.0);
    let horizontal = (north + east).normalize();
    let (speed, gamma) = (5500.0, 25f64.to_radians());
    let v = (horizontal * gamma.cos() + up * gamma.sin()) * speed;
    let points = fly(&deck(r, v));
    assert!(points.len() > 20, "{} points", points.len());
    let (e_lat, e_lon, e_t) = prediction_errors(&points);
    println!("suborbital: lat {e_lat:.1e} deg, lon {e_lon:.1e} deg, time {e_t:.1e} s");
    assert!(e_lat < 1e-8 && e_lon < 1e-8, "lat {e_lat:e}, lon {e_lon:e} deg");
    assert!(e_t < 1e-6, "time {e_t:e} s");
}

/// A hyperbolic arrival (v∞ ≈ 9 km/s) aimed 3 000 km off the centre: the hyperbolic branch of
/// Kepler's equation. Same tolerances (measured: 3e-12 deg, 8e-11 s).
#[test]
fn val_impact_prediction_hyperbolic_arrival() {
    let r = Vector3::new(4.0e7, 1.5e7, 8.0e6);
    let aim = Vector3::new(0.0, 3.0e6, 0.0);
    let v = (aim - r).normalize() * 10_000.0;
    let points = fly(&deck(r, v));
    assert!(Var::Ecc.eval(&points[0]) > 1.0, "the arrival is hyperbolic");
    let (e_lat, e_lon, e_t) = prediction_errors(&points);
    println!("hyperbolic: lat {e_lat:.1e} deg, lon {e_lon:.1e} deg, time {e_t:.1e} s");
    assert!(e_lat < 1e-8 && e_lon < 1e-8, "lat {e_lat:e}, lon {e_lon:e} deg");
    assert!(e_t < 1e-6, "time {e_t:e} s");
}

/// An orbit whose periapsis is above the surface has no impact point: NaN, never a number.
#[test]
fn orbit_has_no_impact_point() {
    let r = Vector3::new(6_378_137.0 + 400_000.0, 0.0, 0.0);
    let v = Vector3::new(0.0, 7_700.0, 0.0);
    let text = deck(r, v).replace("value = 1.0e5", "value = 600.0");
    let points = fly(&text);
    for d in &points {
        assert!(Var::ImpactLat.eval(d).is_nan() && Var::ImpactTime.eval(d).is_nan(), "t {}", d.s.t_s);
    }
}
