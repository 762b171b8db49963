//! Gravity-gradient torque in 6DOF against the classical pitch libration of a satellite in a
//! circular orbit (Hughes, *Spacecraft Attitude Dynamics*, 1986, §9.3): with roll along the
//! velocity, pitch about the negative orbit normal and yaw to nadir, the pitch angle θ
//! relative to the orbiting (LVLH) frame obeys `I_y θ̈ = −(3/2) n² (I_x − I_z) sin 2θ`. It
//! conserves `½ I_y θ̇² + (3/2) n² (I_x − I_z) sin² θ` and oscillates with the pendulum period
//! `T = 4 K(sin² θ₀) / (n √(3 (I_x − I_z) / I_y))` at any amplitude θ₀.

use crate::common;

use common::Points;
use nalgebra::Vector3;

const MU_M3_S2: f64 = 3.986004418e14;
const A_M: f64 = 7.0e6;
const INERTIA: [f64; 3] = [150.0, 120.0, 50.0];

/// An equatorial circular orbit starting over (0°, 0°); the body axes are the LVLH axes
/// pitched up by `pitch_deg`, rotating with the orbit.
fn deck(pitch_deg: f64, gravity_gradient: bool) -> String {
    let [ixx, iyy, izz] = INERTIA;
    let v = (MU_M3_S2 / A_M).sqrt();
    let n_deg_s = (MU_M3_S2 / A_M.powi(3)).sqrt().to_degrees();
    format!(
        r#"
[mission]
name = "libration"
epoch = "2000-01-01T12:00:00 TT"

[central_body]
mu_km3_s2 = 398600.4418
rotation_rate_rad_s = 0.0
greenwich_angle_deg = 0.0

[vehicle.sat]
mass_kg = 400.0
initial.cartesian = {{ r_m = [{A_M:?}, 0.0, 0.0], v_m_s = [0.0, {v:?}, 0.0] }}

[vehicle.sat.rigid_body]
ixx_kg_m2 = {ixx:?}
iyy_kg_m2 = {iyy:?}
izz_kg_m2 = {izz:?}
euler_ned_deg = [90.0, {pitch_deg:?}, 0.0]
rates_deg_s = [0.0, {w:?}, 0.0]

[phase.1]
dof = 6
integrator = "rkf78"
rel_tol = 1e-13
abs_tol = 1e-12
step_s = 10.0
max_step_s = 20.0
print_interval_s = 10.0
gravity = {{ model = "point" }}
drag = false
gravity_gradient_torque = {gravity_gradient}
duration_s = 15000.0
"#,
        w = -n_deg_s,
    )
}

fn fly(text: &str) -> Vec<mats::vars::Derived> {
    let mission = mats::deck::load_str(text, "libration.toml", &[]).expect("deck loads");
    let mut sink = Points::default();
    mats::mission::run(&mission, &mut sink).expect("run");
    sink.0
}

/// Pitch angle relative to LVLH (rad), its rate (rad/s) and the orbit rate (rad/s); asserts
/// that the body stays in the orbit plane (roll and yaw below 1e-9 rad).
fn pitch(d: &mats::vars::Derived) -> (f64, f64, f64) {
    let (r, v) = (d.s.r_m, d.s.v_m_s);
    let h = r.cross(&v);
    let (z_l, y_l) = (-r.normalize(), -h.normalize());
    let x_l = y_l.cross(&z_l);
    let x_b = d.s.attitude * Vector3::x();
    let y_b = d.s.attitude * Vector3::y();
    assert!((y_b - y_l).norm() < 1e-9, "t {}: the pitch axis left the orbit normal", d.s.t_s);
    let theta = (-x_b.dot(&z_l)).atan2(x_b.dot(&x_l));
    let orbit_rate = h.norm() / r.norm_squared();
    (theta, d.s.omega_body_rad_s.y + orbit_rate, orbit_rate)
}

/// Complete elliptic integral of the first kind K(m), by the arithmetic-geometric mean.
fn elliptic_k(m: f64) -> f64 {
    let (mut a, mut b) = (1.0, (1.0 - m).sqrt());
    while (a - b).abs() > 1e-16 * a {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

/// Times where θ rises through zero, by linear interpolation between print points.
fn upward_crossings(points: &[mats::vars::Derived]) -> Vec<f64> {
    let series: Vec<(f64, f64)> = points.iter().map(|d| (d.s.t_s, pitch(d).0)).collect();
    series
        .windows(2)
        .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1))
        .collect()
}

/// A 20° libration: the energy integral holds to 1e-11 of its value (the integrator runs at
/// 1e-13) and the period matches the elliptic-integral closed form to 1e-7 (the crossings are
/// interpolated linearly over 10 s, where θ̈ ≈ 0).
#[test]
fn val_gravity_gradient_pitch_libration() {
    let theta0 = 20f64.to_radians();
    let points = fly(&deck(20.0, true));
    let [ix, iy, iz] = INERTIA;
    let integral = |d: &mats::vars::Derived| {
        let (theta, rate, n) = pitch(d);
        0.5 * iy * rate * rate + 1.5 * n * n * (ix - iz) * theta.sin().powi(2)
    };
    let j0 = integral(&points[0]);
    let drift = points.iter().map(|d| ((integral(d) - j0) / j0).abs()).fold(0.0, f64::max);
    let n = (MU_M3_S2 / A_M.powi(3)).sqrt();
    let omega0 = n * (3.0 * (ix - iz) / iy).sqrt();
    let period = 4.0 * elliptic_k(theta0.sin().powi(2)) / omega0;
    let crossings = upward_crossings(&points);
    assert!(crossings.len() >= 3, "{} crossings", crossings.len());
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let period_err = (measured - period).abs() / period;
    println!("libration: integral drift {drift:.2e}, period {measured:.6} s vs {period:.6} s ({period_err:.2e})");
    assert!(drift < 1e-11, "energy integral drifts by {drift:e}");
    assert!(period_err < 1e-7, "period {measured} s vs closed form {period} s");
    let largest = points.iter().map(|d| pitch(d).0.abs()).fold(0.0, f64::max);
    assert!((largest - theta0).abs() < 1e-3, "amplitude {largest} rad");
}

/// Without the torque the body keeps its inertial rate, which is the orbit rate: the pitch
/// angle stays at its initial value to 1e-9 rad.
#[test]
fn without_gravity_gradient_the_pitch_stays() {
    let points = fly(&deck(20.0, false));
    for d in &points {
        assert!((pitch(d).0 - 20f64.to_radians()).abs() < 1e-9, "t {}", d.s.t_s);
        assert_eq!(d.s.gravity_gradient_moment_body_nm, Vector3::zeros());
    }
}
