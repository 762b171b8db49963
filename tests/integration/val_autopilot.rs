//! The 6DOF attitude autopilot against closed forms: a commanded attitude step and a
//! commanded body rate are second-order responses `θ̈ + 2ζωn θ̇ + ωn² θ = 0` about a fixed axis
//! (whatever the products of inertia), a saturated loop accelerates at limit / inertia, and a
//! constant disturbance moment leaves the steady error `M / (I ωn²)`. Also: the deck rejects
//! a non-physical autopilot, and a 6DOF vehicle without one still refuses attitude commands.

use crate::common;

use common::Points;
use mats::dynamics::six_dof::autopilot::attitude_error_body_rad;
use mats::mission::PhaseEventKind;
use nalgebra::{UnitQuaternion, Vector3};

/// Natural frequency of the autopilot in these decks, rad/s.
const WN: f64 = 2.0;
/// Damping ratio of the autopilot in these decks.
const ZETA: f64 = 0.6;

/// A rigid body in field-free space with an autopilot, one guidance interrupt at the phase
/// start answered by `command` (TOML lines of a `[[command]]` entry), flown for 8 s.
fn deck(inertia: [f64; 6], autopilot_extra: &str, engine: &str, command: &str) -> String {
    let [ixx, iyy, izz, ixy, ixz, iyz] = inertia;
    format!(
        r#"
[mission]
name = "autopilot"
epoch = "2000-01-01T12:00:00 TT"

[central_body]
rotation_rate_rad_s = 0.0
greenwich_angle_deg = 0.0

[vehicle.body]
mass_kg = 100.0
propellant_kg = 50.0
initial.cartesian = {{ r_m = [7000000.0, 0.0, 0.0], v_m_s = [0.0, 0.0, 0.0] }}
{engine}

[vehicle.body.rigid_body]
ixx_kg_m2 = {ixx:?}
iyy_kg_m2 = {iyy:?}
izz_kg_m2 = {izz:?}
ixy_kg_m2 = {ixy:?}
ixz_kg_m2 = {ixz:?}
iyz_kg_m2 = {iyz:?}
euler_ned_deg = [20.0, -35.0, 50.0]
autopilot = {{ bandwidth_rad_s = {WN:?}, damping = {ZETA:?} {autopilot_extra} }}

[phase.1]
dof = 6
integrator = "rkf78"
rel_tol = 1e-13
abs_tol = 1e-14
step_s = 0.01
max_step_s = 0.05
print_interval_s = 0.1
gravity = {{ model = "none" }}
drag = false
engines_on = {engines_on}
guidance = {{ at_phase_start = true, timeout_s = 1.0, on_timeout = "abort" }}
duration_s = 8.0

[[command]]
sequence = 1
{command}
"#,
        engines_on = !engine.is_empty(),
    )
}

fn fly(text: &str) -> Vec<mats::vars::Derived> {
    let mission = mats::deck::load_str(text, "autopilot.toml", &[]).expect("deck loads");
    let mut sink = Points::default();
    mats::mission::run(&mission, &mut sink).expect("run");
    sink.0
}

/// The initial attitude (body → integration frame) the deck's Euler angles give.
fn initial_attitude(inertia: [f64; 6]) -> UnitQuaternion<f64> {
    fly(&deck(inertia, "", "", ""))[0].s.attitude
}

/// Underdamped response of `θ̈ + 2ζωn θ̇ + ωn² θ = 0` from `θ(0) = x0`, `θ̇(0) = v0`.
fn second_order(t: f64, x0: f64, v0: f64) -> f64 {
    let wd = WN * (1.0 - ZETA * ZETA).sqrt();
    let decay = (-ZETA * WN * t).exp();
    decay * (x0 * (wd * t).cos() + (v0 + ZETA * WN * x0) / wd * (wd * t).sin())
}

/// Inertia with products, so body and principal axes differ.
const INERTIA: [f64; 6] = [12.0, 18.0, 25.0, 1.5, -2.0, 0.8];

/// Attitude step of 40° about a body axis that is not principal: the remaining error stays on
/// that axis and follows the closed form. Tolerance 1e-11 rad (the integrator runs at 1e-13).
#[test]
fn val_autopilot_attitude_step_is_a_second_order_response() {
    let q0 = initial_attitude(INERTIA);
    let axis = Vector3::new(1.0, 2.0, -2.0) / 3.0;
    let step = 40f64.to_radians();
    let target = q0 * UnitQuaternion::from_scaled_axis(axis * step);
    let c = target.into_inner().coords;
    let command = format!("attitude_quat = [{:?}, {:?}, {:?}, {:?}]", c.w, c.x, c.y, c.z);
    let points = fly(&deck(INERTIA, "", "", &command));
    let mut worst = 0.0f64;
    for d in points.iter().filter(|d| d.s.t_s > 0.0) {
        let expect = axis * second_order(d.s.t_s, step, 0.0);
        let got = attitude_error_body_rad(&d.s.attitude, &target);
        worst = worst.max((got - expect).norm());
        assert!((d.s.attitude_error_rad - expect.norm()).abs() < 1e-11, "t {}: att_err", d.s.t_s);
    }
    println!("attitude step: largest deviation from the closed form {worst:.2e} rad");
    assert!(worst < 1e-11, "attitude step deviates by {worst:e} rad");
    assert!(points.len() > 70);
}

/// Body-rate command from rest: the attitude lags the reference `q0 ⊗ exp(ω t)` by
/// `|ω| / ωd · e^(−ζωn t) sin(ωd t)` about the rate axis, and the body rate converges to the
/// command. Tolerances 1e-11 rad, and twice the decayed transient e^(−ζωn·8) for the rate.
#[test]
fn val_autopilot_rate_command_tracks_the_rotating_reference() {
    let rates_deg_s = [3.0, -6.0, 6.0];
    let w = Vector3::from(rates_deg_s).map(f64::to_radians);
    let q0 = initial_attitude(INERTIA);
    let command = format!("body_rates_deg_s = {rates_deg_s:?}");
    let points = fly(&deck(INERTIA, "", "", &command));
    let mut worst = 0.0f64;
    for d in points.iter().filter(|d| d.s.t_s > 0.0) {
        let t = d.s.t_s;
        let reference = q0 * UnitQuaternion::from_scaled_axis(w * t);
        let expect = w.normalize() * second_order(t, 0.0, w.norm());
        worst = worst.max((attitude_error_body_rad(&d.s.attitude, &reference) - expect).norm());
    }
    println!("rate command: largest deviation from the closed form {worst:.2e} rad");
    assert!(worst < 1e-11, "rate command deviates by {worst:e} rad");
    let last = points.last().expect("points");
    let lag = (last.s.omega_body_rad_s - w).norm();
    let bound = w.norm() * (-ZETA * WN * 8.0).exp() * 2.0;
    assert!(lag < bound, "rate lags by {lag} rad/s at 8 s (bound {bound})");
}

/// A 90° step about the principal x axis with a 0.5 N·m limit: the loop saturates and the
/// body accelerates at L / Ixx, so it has turned ½ (L / Ixx) t² while the limit holds.
#[test]
fn val_autopilot_saturated_moment_gives_constant_acceleration() {
    let inertia = [12.0, 18.0, 25.0, 0.0, 0.0, 0.0];
    let limit = 0.5;
    let q0 = initial_attitude(inertia);
    let target = q0 * UnitQuaternion::from_scaled_axis(Vector3::x() * 90f64.to_radians());
    let c = target.into_inner().coords;
    let command = format!("attitude_quat = [{:?}, {:?}, {:?}, {:?}]", c.w, c.x, c.y, c.z);
    let extra = format!(", max_moment_nm = [{limit:?}, 1.0, 1.0]");
    let points = fly(&deck(inertia, &extra, "", &command));
    let mut checked = 0;
    for d in points.iter().filter(|d| d.s.t_s > 0.0) {
        assert!(d.s.control_moment_body_nm.abs().iter().zip([limit, 1.0, 1.0]).all(|(m, l)| *m <= l));
        // Saturated while ωn² θ − 2ζωn ω exceeds L / Ixx, i.e. for the first few seconds.
        if d.s.t_s <= 2.0 + 1e-9 {
            let t = d.s.t_s;
            let turned = (q0.inverse() * d.s.attitude).angle();
            let expect = 0.5 * limit / inertia[0] * t * t;
            assert!((turned - expect).abs() < 1e-10, "t {t}: turned {turned}, closed form {expect}");
            assert_eq!(d.s.control_moment_body_nm.x, limit, "t {t}: not saturated");
            checked += 1;
        }
    }
    assert_eq!(checked, 20);
}

/// An engine 0.1 m off the c.g. along body y with 20 N of thrust along body x makes a constant
/// −2 N·m yawing moment. Holding the initial attitude, the loop settles where
/// `I_zz ωn² θ = 2 N·m` (PD control has this steady error), and the control moment cancels the
/// disturbance. Tolerance: the transient left at 8 s, 1.5 e^(−ζωn 8) ≈ 1e-4 of the steady error.
#[test]
fn val_autopilot_constant_disturbance_leaves_the_pd_steady_error() {
    let inertia = [12.0, 18.0, 25.0, 0.0, 0.0, 0.0];
    let q0 = initial_attitude(inertia);
    let c = q0.into_inner().coords;
    let command = format!("attitude_quat = [{:?}, {:?}, {:?}, {:?}]", c.w, c.x, c.y, c.z);
    let engine = r#"
[[vehicle.body.engines]]
name = "offset"
thrust_vac_n = 20.0
isp_vac_s = 1.0e6
location_body_m = [0.0, 0.1, 0.0]
"#;
    let points = fly(&deck(inertia, "", engine, &command));
    let last = points.last().expect("points");
    let theta_ss = 2.0 / (inertia[2] * WN * WN);
    let decayed = theta_ss * (-ZETA * WN * 8.0).exp() * 1.5;
    let err = attitude_error_body_rad(&last.s.attitude, &q0);
    assert!((err.z - theta_ss).abs() < decayed, "yaw error {} vs {theta_ss}", err.z);
    assert!(err.x.abs() < 1e-12 && err.y.abs() < 1e-12, "error off the yaw axis: {err}");
    // The control moment's transient: I (ωn² + 2ζωn²) times the attitude transient.
    let moment_bound = 2.0 * (1.0 + 2.0 * ZETA) * decayed / theta_ss;
    assert!((last.s.control_moment_body_nm.z - 2.0).abs() < moment_bound, "{}", last.s.control_moment_body_nm);
}

#[test]
fn autopilot_rejects_non_physical_gains() {
    for (extra, key) in [
        ("bandwidth_rad_s = -1.0", "bandwidth_rad_s"),
        ("bandwidth_rad_s = 1.0, damping = 0.0", "damping"),
        ("bandwidth_rad_s = 1.0, max_moment_nm = [1.0, 0.0, 1.0]", "max_moment_nm"),
    ] {
        let text = deck(INERTIA, "", "", "").replace(
            &format!("autopilot = {{ bandwidth_rad_s = {WN:?}, damping = {ZETA:?}  }}"),
            &format!("autopilot = {{ {extra} }}"),
        );
        let err = mats::deck::load_str(&text, "autopilot.toml", &[]).expect_err(extra).to_string();
        assert!(err.contains(&format!("autopilot.{key}")), "{extra}: {err}");
    }
}

#[test]
fn six_dof_without_an_autopilot_refuses_attitude_commands() {
    let text = deck(INERTIA, "", "", "body_rates_deg_s = [1.0, 0.0, 0.0]")
        .replace(&format!("autopilot = {{ bandwidth_rad_s = {WN:?}, damping = {ZETA:?}  }}\n"), "")
        .replace("on_timeout = \"abort\"", "on_timeout = \"hold\"");
    assert!(!text.contains("autopilot ="));
    let mission = mats::deck::load_str(&text, "autopilot.toml", &[]).expect("deck loads");
    let mut ev = common::Events::default();
    mats::mission::run(&mission, &mut ev).expect("run");
    let rejected = ev.0.iter().find(|e| e.kind == PhaseEventKind::CommandRejected).expect("a rejection");
    assert!(rejected.detail.as_deref().unwrap_or("").contains("no autopilot"), "{rejected:?}");
}

/// `launch_configs/spacecraft_slew.toml` does what its comment says: the 120° slew never
/// exceeds the 0.2 N·m limits and settles below 0.01° by t = 240 s; from 600 s on, under the
/// gravity-gradient torque, the error is the PD loop's quasi-static `|I⁻¹ M_gg| / ωn²` to 2 %
/// and the control moment cancels `M_gg` to 5 % (the rest follows the rotating reference).
#[test]
fn regress_spacecraft_slew_deck() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/spacecraft_slew.toml");
    let m = mats::deck::load_file(&path, &[]).expect("deck loads");
    let cfg = m.vehicles[0].rigid_body.as_ref().expect("rigid body");
    let inertia = cfg.inertia.tensor(&mut |_| 0.0);
    let wn = cfg.autopilot.expect("autopilot").bandwidth_rad_s;
    let mut sink = Points::default();
    mats::mission::run(&m, &mut sink).expect("run");
    let at = |t: f64| sink.0.iter().rev().find(|d| (d.s.t_s - t).abs() < 1e-9).expect("print point");
    assert!(sink.0.iter().all(|d| d.s.control_moment_body_nm.abs().max() <= 0.2));
    assert!(sink.0.iter().any(|d| d.s.control_moment_body_nm.abs().max() == 0.2), "the slew saturates");
    assert!(at(30.0).s.attitude_error_rad.to_degrees() > 30.0);
    assert!(at(240.0).s.attitude_error_rad.to_degrees() < 0.01, "{}", at(240.0).s.attitude_error_rad);
    for d in sink.0.iter().filter(|d| d.s.t_s >= 600.0) {
        let gg = d.s.gravity_gradient_moment_body_nm;
        let quasi_static = (inertia.try_inverse().expect("inertia") * gg).norm() / (wn * wn);
        let err = d.s.attitude_error_rad;
        assert!((err - quasi_static).abs() < 0.02 * quasi_static, "t {}: {err} vs {quasi_static} rad", d.s.t_s);
        let residual = (d.s.control_moment_body_nm + gg).norm();
        assert!(residual < 0.05 * gg.norm(), "t {}: control leaves {residual} N·m", d.s.t_s);
    }
}
