//! 6DOF rigid-body checks beyond the NESC cases: conservation laws of the torque-free body,
//! the closed-form precession of an axisymmetric body, 3DOF = 6DOF for a sphere without
//! moments, Earth-relative initial rates, and the deck's rejection of non-physical input.

use crate::common;

use common::Points;
use mats::dynamics::rigid_body::inertia_tensor;
use nalgebra::Vector3;

/// A body in field-free space (no gravity, no air), 6DOF, sampled every 0.5 s for 60 s.
fn free_body_deck(inertia: [f64; 6], rates_deg_s: [f64; 3]) -> String {
    let [ixx, iyy, izz, ixy, ixz, iyz] = inertia;
    let [p, q, r] = rates_deg_s;
    format!(
        r#"
[mission]
name = "free_body"
epoch = "2000-01-01T12:00:00 TT"

[central_body]
rotation_rate_rad_s = 0.0
greenwich_angle_deg = 0.0

[vehicle.body]
mass_kg = 10.0
initial.cartesian = {{ r_m = [7000000.0, 0.0, 0.0], v_m_s = [0.0, 0.0, 0.0] }}

[vehicle.body.rigid_body]
ixx_kg_m2 = {ixx:?}
iyy_kg_m2 = {iyy:?}
izz_kg_m2 = {izz:?}
ixy_kg_m2 = {ixy:?}
ixz_kg_m2 = {ixz:?}
iyz_kg_m2 = {iyz:?}
euler_ned_deg = [20.0, -35.0, 50.0]
rates_deg_s = [{p:?}, {q:?}, {r:?}]

[phase.1]
dof = 6
integrator = "rkf78"
variable_step = true
rel_tol = 1e-14
abs_tol = 1e-14
step_s = 0.01
max_step_s = 0.5
print_interval_s = 0.5
gravity = {{ model = "none" }}
drag = false
duration_s = 60.0
"#
    )
}

fn fly(text: &str, overrides: &[String]) -> Vec<mats::vars::Derived> {
    let mission = mats::deck::load_str(text, "test.toml", overrides).expect("deck loads");
    let mut sink = Points::default();
    mats::mission::run(&mission, &mut sink).expect("run");
    sink.0
}

/// Torque-free asymmetric body with products of inertia: the rotational kinetic energy
/// ½ ωᵀ I ω and the inertial angular momentum C_i←b I ω are constants of the motion
/// (Goldstein, *Classical Mechanics*, §5.5). Tolerance 1e-11 relative over 60 s and 2 000+
/// revolutions-worth of rate (the integrator runs at rel_tol 1e-14).
#[test]
fn val_torque_free_conserves_energy_and_angular_momentum() {
    let inertia = [2.0, 3.5, 4.2, 0.3, -0.2, 0.15];
    let points = fly(&free_body_deck(inertia, [40.0, -25.0, 60.0]), &[]);
    let [ixx, iyy, izz, ixy, ixz, iyz] = inertia;
    let i_body = inertia_tensor(ixx, iyy, izz, ixy, ixz, iyz);
    let first = &points[0];
    let energy = |d: &mats::vars::Derived| 0.5 * d.s.omega_body_rad_s.dot(&(i_body * d.s.omega_body_rad_s));
    let momentum = |d: &mats::vars::Derived| d.s.attitude * (i_body * d.s.omega_body_rad_s);
    let (e0, h0) = (energy(first), momentum(first));
    let mut worst = (0.0f64, 0.0f64, 0.0);
    for d in &points {
        let de = ((energy(d) - e0) / e0).abs();
        let dh = (momentum(d) - h0).norm() / h0.norm();
        if de.max(dh) > worst.0.max(worst.1) {
            worst = (de, dh, d.s.t_s);
        }
    }
    println!(
        "torque-free: energy rel err {:.2e}, momentum rel err {:.2e} (worst at t = {} s)",
        worst.0, worst.1, worst.2
    );
    assert!(points.len() > 100, "{} samples", points.len());
    assert!(
        worst.0 < 1e-11 && worst.1 < 1e-11,
        "energy rel err {:.2e}, momentum rel err {:.2e} at t = {} s",
        worst.0,
        worst.1,
        worst.2
    );
}

/// Axisymmetric body (Ixx = Iyy = It, Izz = Ia), torque-free: ωz is constant and (ωx, ωy)
/// rotates in body axes at λ = (Ia − It) ωz / It (Goldstein §5.6):
/// ωx = ωx0 cos λt − ωy0 sin λt, ωy = ωx0 sin λt + ωy0 cos λt. Tolerance 1e-10 rad/s.
#[test]
fn val_axisymmetric_precession_closed_form() {
    let (it, ia) = (3.0, 5.0);
    let w0 = [30.0f64, -10.0, 90.0].map(f64::to_radians);
    let points = fly(&free_body_deck([it, it, ia, 0.0, 0.0, 0.0], w0.map(f64::to_degrees)), &[]);
    let lambda = (ia - it) * w0[2] / it;
    let mut worst = (0.0f64, 0.0);
    for d in &points {
        let t = d.s.t_s;
        let (s, c) = (lambda * t).sin_cos();
        let want = Vector3::new(w0[0] * c - w0[1] * s, w0[0] * s + w0[1] * c, w0[2]);
        let err = (d.s.omega_body_rad_s - want).norm();
        if err > worst.0 {
            worst = (err, t);
        }
    }
    println!("axisymmetric precession: body rate error {:.3e} rad/s (at t = {} s)", worst.0, worst.1);
    assert!(worst.0 < 1e-10, "body rate error {:.3e} rad/s at t = {} s", worst.0, worst.1);
}

/// A sphere with drag and no moments: the 6DOF run's translational state equals the 3DOF
/// run's (the same forces act; only the rotational states are added). NESC case 06's deck
/// flown both ways; tolerance 1e-6 m and 1e-8 m/s after 30 s of fall.
#[test]
fn val_sphere_three_dof_equals_six_dof() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/nesc/atmos_06.toml");
    let text = std::fs::read_to_string(path).expect("deck");
    let six = fly(&text, &[]);
    let three = fly(&text, &["phase.10.dof=3".into()]);
    assert_eq!(six.len(), three.len());
    let (a, b) = (six.last().unwrap(), three.last().unwrap());
    assert!((a.s.t_s - 30.0).abs() < 1e-9);
    let dr = (a.s.r_m - b.s.r_m).norm();
    let dv = (a.s.v_m_s - b.s.v_m_s).norm();
    println!("3DOF vs 6DOF sphere after 30 s: |dr| = {dr:.3e} m, |dv| = {dv:.3e} m/s");
    assert!(dr < 1e-6 && dv < 1e-8, "3DOF vs 6DOF: |dr| = {dr:.3e} m, |dv| = {dv:.3e} m/s");
    assert!(a.geo.alt_m < 9144.0 - 1000.0, "the sphere fell: alt {} m", a.geo.alt_m);
}

/// Rates given relative to the Earth get the Earth's rate added: at the equator with body x
/// north, ω_b/i = ω_b/e + (ω_e, 0, 0), the NESC TM's conversion (roll 0.004178 deg/s).
#[test]
fn val_earth_relative_initial_rates() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/nesc/atmos_01.toml");
    let text = std::fs::read_to_string(path).expect("deck");
    let set = [
        "vehicle.sphere.rigid_body.rates_relative_to=\"earth\"".to_string(),
        "vehicle.sphere.rigid_body.rates_deg_s=[1.0, 2.0, 3.0]".into(),
        "phase.10.duration_s=0.1".into(),
    ];
    let points = fly(&text, &set);
    let w = points[0].s.omega_body_rad_s.map(f64::to_degrees);
    let we = 7.292115e-5f64.to_degrees();
    let want = Vector3::new(1.0 + we, 2.0, 3.0);
    assert!((w - want).norm() < 1e-12, "inertial rates {w:?} deg/s, want {want:?}");
    let rel = points[0].omega_body_wrt_body_rad_s.map(f64::to_degrees);
    assert!((rel - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-12, "Earth-relative rates {rel:?}");
}

/// Non-physical or inconsistent rigid-body input is rejected with the reason.
#[test]
fn err_rigid_body_inputs_rejected_with_reason() {
    let base = free_body_deck([2.0, 3.0, 4.0, 0.0, 0.0, 0.0], [0.0; 3]);
    let cases: [(&[&str], &str); 6] = [
        (&["vehicle.body.rigid_body.ixx_kg_m2=-1.0"], "positive definite"),
        (&["vehicle.body.rigid_body.izz_kg_m2=9.0"], "triangle"),
        (&["vehicle.body.rigid_body.ixy_kg_m2=5.0"], "positive definite"),
        (&["phase.1.dof=4"], "use 3 (point mass) or 6"),
        (&["phase.1.integrator=\"gauss_jackson8\""], "first-order method"),
        (&["vehicle.body.rigid_body.rates_relative_to=\"body_frame\""], "not a rates frame"),
    ];
    for (set, want) in cases {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let err = mats::deck::load_str(&base, "test.toml", &set).err().unwrap_or_else(|| panic!("{set:?} accepted"));
        let text = format!("{err:#}");
        assert!(text.contains(want), "{set:?}: error `{text}` does not say `{want}`");
        assert!(text.contains("test.toml"), "{set:?}: error `{text}` has no location");
    }
    let no_rigid = base.replace("[vehicle.body.rigid_body]", "[vehicle.body.unused]");
    assert!(mats::deck::load_str(&no_rigid, "test.toml", &[]).is_err());
    let mut text = base.clone();
    let start = text.find("[vehicle.body.rigid_body]").unwrap();
    let end = text.find("[phase.1]").unwrap();
    text.replace_range(start..end, "");
    let Err(err) = mats::deck::load_str(&text, "test.toml", &[]) else { panic!("6DOF without rigid body accepted") };
    assert!(format!("{err:#}").contains("needs [vehicle.body.rigid_body]"), "{err:#}");
}

/// An engine off the c.g. line pitches the body: thrust T along body x applied at
/// (−1, 0, 0.1) m with the c.g. at (0, 0, c) gives M = (r_e − r_cg) × F = (0, (0.1 − c) T, 0);
/// from rest about a principal axis the pitch rate grows as q = (0.1 − c) T t / Iyy exactly
/// (no gyroscopic coupling with p = r = 0). Field-free, 2 s burn; tolerance 1e-12 relative.
#[test]
fn val_engine_offset_makes_thrust_moment() {
    let base = free_body_deck([2.0, 3.0, 4.0, 0.0, 0.0, 0.0], [0.0; 3]).replace(
        "[vehicle.body.rigid_body]",
        "[[vehicle.body.engines]]\nname = \"main\"\nthrust_vac_n = 100.0\nisp_vac_s = 300.0\n\
         location_body_m = [-1.0, 0.0, 0.1]\n\n[vehicle.body.rigid_body]",
    );
    for cg_z in [0.0, 0.04] {
        let set = [
            "vehicle.body.propellant_kg=5.0".to_string(),
            "phase.1.engines_on=true".into(),
            "phase.1.duration_s=2.0".into(),
            "vehicle.body.rigid_body.euler_ned_deg=[0.0, 0.0, 0.0]".into(),
            format!("vehicle.body.cg_offset_pitch_m={cg_z:?}"),
        ];
        let points = fly(&base, &set);
        let end = points.last().unwrap();
        let want = (0.1 - cg_z) * 100.0 * end.s.t_s / 3.0;
        let w = end.s.omega_body_rad_s;
        assert!((end.s.t_s - 2.0).abs() < 1e-12);
        assert!((w.y - want).abs() < 1e-12 * want, "c.g. z {cg_z}: q = {} rad/s, want {want}", w.y);
        assert!(w.x.abs() < 1e-15 && w.z.abs() < 1e-15, "c.g. z {cg_z}: p, r = {}, {}", w.x, w.z);
    }
}

/// Mass properties that change with mass: Izz as a table of mass, spinning about body z with
/// the engine on the axis (no moment). Euler's equation with the İ term, I ω̇ = −İ ω, keeps
/// Izz·r constant, so r(t) = Izz(0) r0 / Izz(t). Tolerance 1e-9 relative (İ comes from a
/// central difference of the linear table, exact up to rounding).
#[test]
fn val_inertia_rate_term_conserves_spin_momentum() {
    let base = free_body_deck([2.0, 3.0, 4.0, 0.0, 0.0, 0.0], [0.0, 0.0, 60.0]).replace(
        "[vehicle.body.rigid_body]",
        "[[vehicle.body.engines]]\nname = \"main\"\nthrust_vac_n = 100.0\nisp_vac_s = 100.0\n\n[vehicle.body.rigid_body]",
    );
    let set = [
        "vehicle.body.propellant_kg=5.0".to_string(),
        "phase.1.engines_on=true".into(),
        "phase.1.duration_s=4.0".into(),
        "vehicle.body.rigid_body.izz_kg_m2={ args = [\"mass_kg\"], breakpoints = [[4.0, 11.0]], values = [2.8, 4.2], \
         method = \"linear\", extremity = \"clamp\" }"
            .into(),
    ];
    let points = fly(&base, &set);
    let izz = |m: f64| 3.0 + (m - 5.0) / 5.0;
    let h0 = izz(10.0) * 60f64.to_radians();
    let end = points.last().unwrap();
    assert!(end.s.mass_kg < 9.8, "mass burned: {} kg", end.s.mass_kg);
    let mut worst = 0.0f64;
    for d in &points {
        worst = worst.max((izz(d.s.mass_kg) * d.s.omega_body_rad_s.z / h0 - 1.0).abs());
    }
    println!("variable inertia: Izz·r drift {worst:.3e} relative");
    assert!(worst < 1e-9, "Izz·r drifts by {worst:.3e} relative");
}

/// An initial attitude quaternion that is not a rotation is rejected, a unit one accepted.
#[test]
fn err_initial_quaternion_must_be_a_rotation() {
    let base =
        free_body_deck([2.0, 3.0, 4.0, 0.0, 0.0, 0.0], [0.0; 3]).replace("euler_ned_deg = [20.0, -35.0, 50.0]\n", "");
    let bad = ["vehicle.body.rigid_body.quat_ned=[1.0, 0.1, 0.0, 0.0]".to_string()];
    let Err(err) = mats::deck::load_str(&base, "test.toml", &bad) else { panic!("non-unit quaternion accepted") };
    assert!(format!("{err:#}").contains("is not a rotation"), "{err:#}");
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let good = [format!("vehicle.body.rigid_body.quat_ned=[{h:?}, 0.0, 0.0, {h:?}]"), "phase.1.duration_s=1.0".into()];
    let points = fly(&base, &good);
    assert!((points[0].euler_ned.yaw_rad.to_degrees() - 90.0).abs() < 1e-9, "{:?}", points[0].euler_ned);
}

/// In a 6DOF phase the attitude is a state: a guidance command that sets it is rejected with
/// the reason (policy hold applies), while a throttle-only command is applied.
#[test]
fn err_attitude_command_in_six_dof_phase_is_rejected() {
    use mats::mission::PhaseEventKind;
    let text = free_body_deck([2.0, 3.0, 4.0, 0.0, 0.0, 0.0], [0.0; 3])
        + r#"
[[command]]
sequence = 1
attitude_quat = [1.0, 0.0, 0.0, 0.0]

[[command]]
sequence = 2
"#;
    let set = [
        "phase.1.guidance={ every_s = 1.0, timeout_s = 1.0, on_timeout = \"hold\" }".to_string(),
        "phase.1.duration_s=2.5".into(),
    ];
    let mission = mats::deck::load_str(&text, "test.toml", &set).expect("deck loads");
    let mut sink = common::Events::default();
    mats::mission::run(&mission, &mut sink).expect("runs");
    let rejected: Vec<_> = sink.0.iter().filter(|e| e.kind == PhaseEventKind::CommandRejected).collect();
    assert_eq!(rejected.len(), 1, "{:#?}", sink.0);
    assert!(rejected[0].detail.as_deref().unwrap_or("").contains("attitude follows the moments"), "{rejected:?}");
    // Commands 2 (throttle only) and 3 (the script holds past its end) are applied.
    assert_eq!(sink.0.iter().filter(|e| e.kind == PhaseEventKind::Interrupt).count(), 2, "{:#?}", sink.0);
}

/// A dragless, liftless body flying straight through still air at 200 m/s, 10 km up (US 1976),
/// pitched 5° nose-up: the pitch angle of attack obeys the short-period equation
/// `α̈ = (q̄ S c̄ / Iyy) (Cmα α + (Cmq + Cmα̇) α̇ c̄ / 2V)` (with a straight flight path α̇ = q).
/// Checked: the damping from Cmα̇ alone equals that from Cmq alone to 1e-12 rad, and the
/// response matches the closed form of the damped oscillator to 1e-6 of α₀ (measured 5.5e-8;
/// the straight line rises 0.2 m above the sphere in 3 s, a 3e-5 change of density at the end).
#[test]
fn val_cm_alpha_dot_damps_like_cmq_on_a_straight_path() {
    let deck = |damping: &str| {
        format!(
            r#"
[mission]
name = "alpha_dot"
epoch = "2000-01-01T12:00:00 TT"
[central_body]
rotation_rate_rad_s = 0.0
greenwich_angle_deg = 0.0
flattening = 0.0
[vehicle.body]
mass_kg = 50.0
area_m2 = 1.0
cd = 0.0
initial.cartesian = {{ r_m = [6388137.0, 0.0, 0.0], v_m_s = [0.0, 200.0, 0.0] }}
[vehicle.body.rigid_body]
ixx_kg_m2 = 100.0
iyy_kg_m2 = 100.0
izz_kg_m2 = 100.0
euler_ned_deg = [90.0, 5.0, 0.0]
aero = {{ span_m = 1.0, chord_m = 1.0, cm = {{ args = ["alpha_pitch_deg"], breakpoints = [[-20.0, 20.0]], values = [{cm20:?}, {cm_20:?}], method = "linear", extremity = "extrapolate" }}, {damping} }}
[phase.1]
dof = 6
integrator = "rkf78"
rel_tol = 1e-12
step_s = 0.001
max_step_s = 0.01
print_interval_s = 0.05
gravity = {{ model = "none" }}
atmosphere = {{ model = "us1976" }}
duration_s = 3.0
"#,
            cm20 = 0.5 * 20f64.to_radians(),
            cm_20 = -0.5 * 20f64.to_radians(),
        )
    };
    let alpha = |points: &[mats::vars::Derived]| -> Vec<(f64, f64)> {
        points.iter().map(|d| (d.s.t_s, d.s.alpha_pitch_rad)).collect()
    };
    let with_cmq = alpha(&fly(&deck("cmq_per_rad = -20.0"), &[]));
    let with_alpha_dot = alpha(&fly(&deck("cm_alpha_dot_per_rad = -20.0"), &[]));
    assert_eq!(with_cmq.len(), with_alpha_dot.len());
    let same = with_cmq.iter().zip(&with_alpha_dot).map(|(a, b)| (a.1 - b.1).abs()).fold(0.0, f64::max);
    // Closed form with the density at the start (US 1976, 10 km: 0.41351 kg/m³).
    let rho = 0.413_510_4;
    let qbar_s_c = 0.5 * rho * 200.0 * 200.0;
    let w0 = (qbar_s_c * 0.5 / 100.0f64).sqrt();
    let zeta = qbar_s_c * 20.0 / (2.0 * 200.0) / 100.0 / (2.0 * w0);
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let a0 = 5f64.to_radians();
    let closed = |t: f64| a0 * (-zeta * w0 * t).exp() * ((wd * t).cos() + zeta * w0 / wd * (wd * t).sin());
    let worst = with_alpha_dot.iter().map(|(t, a)| (a - closed(*t)).abs()).fold(0.0, f64::max);
    println!("Cmα̇ vs Cmq: {same:.1e} rad; vs the closed form: {:.1e} of α₀ (ζ = {zeta:.3})", worst / a0);
    assert!(same < 1e-12, "Cmα̇ and Cmq differ by {same:e} rad");
    assert!(worst < 1e-6 * a0, "closed form off by {:e} of α₀", worst / a0);
}
