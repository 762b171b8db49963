//! Validation of the attitude options (rate tables, orbit-plane orientation, attitude
//! initialisation from direction cosines), canted engines, normal and side force, and
//! ablation, each against a closed form or an exact identity with a stated tolerance.

use mats::mission::run::PrintPoint;
use mats::mission::{PhaseEventRecord, Sink};
use mats::vars::{Derived, Var};
use nalgebra::{UnitQuaternion, Vector3};

#[derive(Default)]
struct Collect {
    points: Vec<(u32, Derived)>,
}

impl Sink for Collect {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        self.points.push((p.phase, *p.d));
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

fn fly(deck: &str) -> (Collect, mats::mission::RunSummary) {
    let m = mats::deck::load_str(deck, "test.toml", &[]).unwrap_or_else(|e| panic!("{e:?}"));
    let mut c = Collect::default();
    let s = mats::mission::run(&m, &mut c).unwrap();
    (c, s)
}

fn load_err(deck: &str) -> String {
    let e = mats::deck::load_str(deck, "bad.toml", &[]).expect_err("deck must be rejected");
    format!("{e}: {e:?}")
}

/// A body-axes initial attitude: 30° about z, then 20° about the new y (rows: body axes).
fn start_attitude() -> (UnitQuaternion<f64>, String) {
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians());
    let m = q.to_rotation_matrix();
    let rows: Vec<String> = (0..3)
        .map(|i| {
            let c = m.matrix().column(i);
            format!("[{:.17e}, {:.17e}, {:.17e}]", c[0], c[1], c[2])
        })
        .collect();
    (q, format!("[{}]", rows.join(", ")))
}

/// Field-free coasting vehicle far from the Earth: only the attitude law does anything.
fn free_deck(steering: &str, attitude_init: &str, duration_s: f64) -> String {
    format!(
        r#"
[mission]
name = "attitude"
epoch = "2000-01-01T12:00:00 TT"
[vehicle.v]
mass_kg = 100.0
[vehicle.v.initial.cartesian]
r_m = [1.0e11, 0.0, 0.0]
v_m_s = [0.0, 0.0, 0.0]
[phase.10]
integrator = "rkf78"
rel_tol = 1e-13
abs_tol = 1e-14
max_step_s = 1.0
gravity = {{ model = "none" }}
drag = false
attitude_init = {attitude_init}
steering = {steering}
print_interval_s = 5.0
duration_s = {duration_s}
"#
    )
}

/// Rate tables with constant rates equal the analytic rotation q0·exp(ω t), which is also the
/// closed-form `body_rates` law; the start attitude comes from given direction cosines.
/// Tolerance 1e-10 rad over 20 s (RKF7(8) at rel_tol 1e-13).
#[test]
fn val_rate_tables_constant_equal_analytic_rotation() {
    let (q0, rows) = start_attitude();
    let init = format!("{{ body_axes = {rows} }}");
    let steering = r#"{ law = "rate_tables", roll_rate_deg_s = 3.0, pitch_rate_deg_s = -2.0, yaw_rate_deg_s = 5.0 }"#;
    let (c, _) = fly(&free_deck(steering, &init, 20.0));
    let (closed, _) = fly(&free_deck(r#"{ law = "body_rates", rates_deg_s = [3.0, -2.0, 5.0] }"#, &init, 20.0));
    let w = Vector3::new(3.0, -2.0, 5.0).map(f64::to_radians);
    let mut worst: f64 = 0.0;
    for ((_, d), (_, dc)) in c.points.iter().zip(&closed.points) {
        let want = q0 * UnitQuaternion::from_scaled_axis(w * d.s.t_s);
        worst = worst.max(d.s.attitude.angle_to(&want)).max(dc.s.attitude.angle_to(&want));
    }
    println!("{} points, max attitude error {worst:e} rad", c.points.len());
    assert!(c.points.len() >= 5);
    assert!(worst < 1e-10, "max error {worst} rad");
}

/// A pitch-rate table of time in phase, q(t) = 2t deg/s (linear, so interpolation is exact),
/// turns the body about y by t² deg: q0·Ry(t²). Tolerance 1e-10 rad.
#[test]
fn val_rate_table_ramp_equals_integrated_angle() {
    let (q0, rows) = start_attitude();
    let init = format!("{{ body_axes = {rows} }}");
    let steering = r#"{ law = "rate_tables", pitch_rate_deg_s = { args = ["t_phase_s"], breakpoints = [[0.0, 10.0]], values = [0.0, 20.0], method = "linear", extremity = "extrapolate" } }"#;
    let (c, _) = fly(&free_deck(steering, &init, 10.0));
    let mut worst: f64 = 0.0;
    for (_, d) in &c.points {
        let t = d.s.t_s;
        let want = q0 * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), (t * t).to_radians());
        worst = worst.max(d.s.attitude.angle_to(&want));
    }
    println!("{} points, max attitude error {worst:e} rad (final turn 100 deg)", c.points.len());
    assert!(worst < 1e-10, "max error {worst} rad");
}

/// Orbit-plane steering at pitch 0, yaw 0 thrusts along the horizontal in-plane direction:
/// at every print point body x equals (ĥ × r̂) to 1e-12, and since every force lies in the
/// plane the orbit normal does not move (inclination and node to 1e-9 deg) while the orbit
/// is raised. At yaw 90 body x is the orbit normal.
#[test]
fn val_orbit_plane_pitch_zero_is_horizontal_in_plane() {
    let deck = |yaw: f64| {
        format!(
            r#"
[mission]
name = "orbit_plane"
epoch = "2000-01-01T12:00:00 TT"
[vehicle.v]
mass_kg = 1000.0
propellant_kg = 300.0
[[vehicle.v.engines]]
name = "e"
thrust_vac_n = 2000.0
isp_vac_s = 320.0
[vehicle.v.initial.keplerian]
sma_km = 7000.0
ecc = 0.01
inc_deg = 30.0
raan_deg = 40.0
argp_deg = 10.0
ta_deg = 20.0
[phase.10]
integrator = "rkf78"
rel_tol = 1e-12
gravity = {{ model = "point" }}
drag = false
engines_on = true
steering = {{ law = "orbit_plane", pitch_deg = 0.0, yaw_deg = {yaw} }}
print_interval_s = 20.0
duration_s = 200.0
"#
        )
    };
    let (c, _) = fly(&deck(0.0));
    let (first, last) = (&c.points[0].1, &c.points.last().unwrap().1);
    let mut worst: f64 = 0.0;
    for (_, d) in &c.points {
        let up = d.s.r_m.normalize();
        let h = d.s.r_m.cross(&d.s.v_m_s).normalize();
        worst = worst.max((d.s.attitude * Vector3::x() - h.cross(&up)).norm());
    }
    let di = (Var::Inc.eval(last) - Var::Inc.eval(first)).abs();
    let dn = (Var::Raan.eval(last) - Var::Raan.eval(first)).abs();
    let da = Var::Sma.eval(last) - Var::Sma.eval(first);
    println!("body x error {worst:e}; Δi {di:e} deg, ΔΩ {dn:e} deg, Δa {da} m");
    assert!(worst < 1e-12, "body x off the in-plane horizontal by {worst}");
    assert!(di < 1e-9 && dn < 1e-9, "plane moved: Δi {di}, ΔΩ {dn}");
    assert!(da > 1.0e5, "thrust along the motion raises the orbit");
    let (c, _) = fly(&deck(90.0));
    for (_, d) in &c.points {
        let h = d.s.r_m.cross(&d.s.v_m_s).normalize();
        let err = (d.s.attitude * Vector3::x() - h).norm();
        assert!(err < 1e-12, "t = {} s: body x off the orbit normal by {err}", d.s.t_s);
    }
}

/// A canted engine on a vehicle held at given direction cosines in field-free vacuum: the
/// velocity gained is Isp·g0·ln(m0/m1) along q0·(cos p cos y, cos p sin y, −sin p), so each
/// component equals Δv times the cosines/sines of the cant angles. Tolerance 1e-9 relative.
#[test]
fn val_canted_engine_thrust_direction() {
    let (q0, rows) = start_attitude();
    let deck = format!(
        r#"
[mission]
name = "cant"
epoch = "2000-01-01T12:00:00 TT"
[vehicle.r]
mass_kg = 1000.0
propellant_kg = 600.0
[[vehicle.r.engines]]
name = "e"
thrust_vac_n = 100000.0
isp_vac_s = 300.0
cant_pitch_deg = 3.0
cant_yaw_deg = -1.5
location_body_m = [-5.0, 0.0, 0.1]
[vehicle.r.initial.cartesian]
r_m = [1.0e11, 0.0, 0.0]
v_m_s = [0.0, 0.0, 0.0]
[phase.10]
integrator = "dopri54"
rel_tol = 1e-13
abs_tol = 1e-12
gravity = {{ model = "none" }}
drag = false
engines_on = true
attitude_init = {{ body_axes = {rows} }}
steering = {{ law = "inertial_hold" }}
end = []
"#
    );
    let (_, s) = fly(&deck);
    let f = &s.finals[0].1;
    let dv_body = q0.inverse() * Vector3::from(f.v_m_s);
    let dv = 300.0 * 9.806_65 * (1000.0f64 / 400.0).ln();
    let (p, y) = (3f64.to_radians(), (-1.5f64).to_radians());
    let want = Vector3::new(dv * p.cos() * y.cos(), dv * p.cos() * y.sin(), -dv * p.sin());
    let rel = (dv_body - want).norm() / dv;
    println!("Δv body {dv_body:?}, closed form {want:?}, relative error {rel:e}");
    assert!(rel < 1e-9, "relative error {rel}");
}

/// A vehicle in level flight through a known exponential atmosphere, pitched 5° above the
/// air-relative velocity (local-horizontal steering on the velocity azimuth), with
/// CN = 0.04·α_pitch and CY = −0.03·α_yaw (tables of the angles of attack). The sensed
/// acceleration in body axes at the start must be the drag −q·S·CD·v̂_air/m plus the normal
/// force (0, 0, −q·S·CN/m); rolled 90° the same angle becomes a yaw angle of attack and the side
/// force (0, q·S·CY/m, 0) appears instead. Tolerance 1e-12 relative.
#[test]
fn val_normal_and_side_force_from_tables() {
    let deck = |roll: f64| {
        format!(
            r#"
[mission]
name = "aero"
epoch = "2000-01-01T12:00:00 TT"
[vehicle.v]
mass_kg = 500.0
area_m2 = 2.0
cd = 0.3
cn = {{ args = ["alpha_pitch_deg"], breakpoints = [[-20.0, 20.0]], values = [-0.8, 0.8], method = "linear", extremity = "clamp" }}
cy = {{ args = ["alpha_yaw_deg"], breakpoints = [[-20.0, 20.0]], values = [0.6, -0.6], method = "linear", extremity = "clamp" }}
[vehicle.v.initial.geodetic]
lat_deg = 0.0
lon_deg = 0.0
alt_m = 20000.0
speed_m_s = 600.0
fpa_deg = 0.0
az_deg = 90.0
[phase.10]
integrator = "rkf78"
gravity = {{ model = "point" }}
atmosphere = {{ model = "exponential", rho0_kg_m3 = 1.225, scale_height_m = 7000.0 }}
steering = {{ law = "local_horizontal", pitch_deg = 5.0, az_deg = 90.0, roll_deg = {roll} }}
duration_s = 1.0
"#
        )
    };
    for roll in [0.0, 90.0] {
        let (c, _) = fly(&deck(roll));
        let d = &c.points[0].1;
        let (rho, v, m) = (Var::Density.eval(d), Var::Airspeed.eval(d), d.s.mass_kg);
        let (ap, ay) = (Var::AlphaPitch.eval(d), Var::AlphaYaw.eval(d));
        let q = 0.5 * rho * v * v;
        let qs_m = q * 2.0 / m;
        let a = 5f64.to_radians();
        // Air velocity in body axes: 5° below body x, toward +z (roll 0) or +y (roll 90).
        let (drag, force, alpha) = if roll == 0.0 {
            let vhat = Vector3::new(a.cos(), 0.0, a.sin());
            (-vhat * qs_m * 0.3, Vector3::new(0.0, 0.0, -qs_m * 0.04 * ap), ap)
        } else {
            let vhat = Vector3::new(a.cos(), a.sin(), 0.0);
            (-vhat * qs_m * 0.3, Vector3::new(0.0, qs_m * (-0.03) * ay, 0.0), ay)
        };
        let want = drag + force;
        let got = d.s.sensed_accel_body_m_s2;
        let rel = (got - want).norm() / want.norm();
        println!("roll {roll}: α_pitch {ap} deg, α_yaw {ay} deg; sensed {got:?}, hand {want:?}, rel {rel:e}");
        assert!((alpha - 5.0).abs() < 1e-9, "angle of attack {alpha} deg, expected 5");
        assert!(rel < 1e-12, "relative error {rel}");
        assert!((Var::LiftAccel.eval(d) - force.norm()).abs() < 1e-12 * force.norm());
    }
}

/// Ablation: a mass-loss rate table ṁ(t) = 2 + 0.2 t kg/s over 10 s removes ∫ = 30 kg, exactly
/// (to 1e-9 kg), leaving the propellant untouched; the drag area is S − ΔS(t) with
/// ΔS(t) = 0.05 t m², checked at every print point against ½ρV²·CD·(S − ΔS)/m to 1e-12.
#[test]
fn val_ablation_mass_and_area_loss() {
    let deck = r#"
[mission]
name = "ablation"
epoch = "2000-01-01T12:00:00 TT"
[vehicle.c]
mass_kg = 1000.0
propellant_kg = 50.0
area_m2 = 3.0
cd = 1.2
[vehicle.c.ablation]
mass_rate_kg_s = { args = ["t_phase_s"], breakpoints = [[0.0, 10.0]], values = [2.0, 4.0], method = "linear", extremity = "clamp" }
area_loss_m2 = { args = ["t_phase_s"], breakpoints = [[0.0, 10.0]], values = [0.0, 0.5], method = "linear", extremity = "clamp" }
[vehicle.c.initial.geodetic]
lat_deg = 0.0
lon_deg = 0.0
alt_m = 60000.0
speed_m_s = 7000.0
fpa_deg = -5.0
az_deg = 90.0
[phase.10]
integrator = "rkf78"
rel_tol = 1e-12
gravity = { model = "point" }
atmosphere = { model = "exponential", rho0_kg_m3 = 1.225, scale_height_m = 7000.0 }
ablation = true
steering = { law = "zero_lift" }
print_interval_s = 2.0
duration_s = 10.0
[phase.20]
ablation = false
duration_s = 5.0
"#;
    let (c, s) = fly(deck);
    let f = &s.finals[0].1;
    println!("final mass {} kg, expected 970 kg", f.mass_kg);
    assert!((f.mass_kg - 970.0).abs() < 1e-9, "final mass {}", f.mass_kg);
    let mut worst: f64 = 0.0;
    for (phase, d) in &c.points {
        let t = d.s.t_s - d.s.t_phase_start_s;
        let area = if *phase == 10 { 3.0 - 0.05 * t } else { 3.0 };
        let want = 0.5 * Var::Density.eval(d) * Var::Airspeed.eval(d).powi(2) * 1.2 * area / d.s.mass_kg;
        worst = worst.max((d.s.drag_accel_m_s2 - want).abs() / want);
        assert!((Var::Propellant.eval(d) - 50.0).abs() < 1e-9, "propellant moved: {}", Var::Propellant.eval(d));
        assert!((Var::RefArea.eval(d) - area).abs() < 1e-12);
    }
    println!("{} points, max relative drag error {worst:e}", c.points.len());
    assert!(worst < 1e-12);
}

/// Non-physical inputs are rejected with the reason and the numbers.
#[test]
fn regress_nonphysical_attitude_and_vehicle_inputs_rejected() {
    let base = |vehicle_extra: &str, phase_extra: &str| {
        format!(
            r#"
[mission]
name = "bad"
epoch = "2000-01-01T12:00:00 TT"
[vehicle.v]
mass_kg = 100.0
area_m2 = 1.0
{vehicle_extra}
[vehicle.v.initial.cartesian]
r_m = [7.0e6, 0.0, 0.0]
v_m_s = [0.0, 7500.0, 0.0]
[phase.10]
duration_s = 1.0
{phase_extra}
"#
        )
    };
    let cases = [
        ("", "attitude_init = { body_axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]] }", "determinant"),
        ("", "attitude_init = { body_axes = [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] }", "not orthonormal"),
        ("", "attitude_init = { align = \"inertial_velocty\" }", "did you mean `inertial_velocity`"),
        ("[vehicle.v.ablation]\nmass_rate_kg_s = -1.0", "ablation = true", "outside [0, inf]"),
        ("[vehicle.v.ablation]\nmass_rate_kg_s = 1.0\narea_loss_m2 = 2.0", "", "at most the reference area"),
        ("", "ablation = true", "has no [vehicle.v.ablation] tables"),
        (
            "",
            "steering = { law = \"pitch_program\", pitch_deg = { args = [\"alpha_deg\"], breakpoints = [[0.0, 1.0]], values = [0.0, 1.0], method = \"linear\", extremity = \"clamp\" } }",
            "cannot take `alpha_deg`",
        ),
        ("", "steering = { law = \"rate_tables\" }", "needs at least one of"),
        ("", "steering = { law = \"zero_lift\", roll_deg = 10.0 }", "takes no roll_deg"),
        (
            "[[vehicle.v.engines]]\nname = \"e\"\nthrust_vac_n = 1.0\nisp_vac_s = 300.0\ncant_pitch_deg = 1.0\ndirection_body = [1.0, 0.0, 0.0]",
            "",
            "not both",
        ),
    ];
    for (v, p, want) in cases {
        let err = load_err(&base(v, p));
        assert!(err.contains(want), "expected `{want}` in: {err}");
    }
}

/// The capsule deck flies every phase: the deorbit burn ends on its speed criterion with the
/// canted pair delivering cos 10° of the total thrust, the rate-table flip (pitch rate rising
/// linearly to 3 deg/s over 120 s: ½·3·120 = 180°) turns the body by 180° ± 1e-6° about body y
/// between the start of phase 20 and the inertial hold of phase 25,
/// and the entry ablates mass without touching the propellant.
#[test]
fn regress_capsule_deorbit_deck() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/capsule_deorbit.toml");
    let m = mats::deck::load_file(&path, &[]).unwrap();
    let mut c = Collect::default();
    let s = mats::mission::run(&m, &mut c).unwrap();
    let burn = c.points.iter().find(|(p, _)| *p == 10).unwrap().1;
    let want = 4000.0 * 10f64.to_radians().cos();
    assert!((burn.s.sensed_accel_body_m_s2.x * burn.s.mass_kg - want).abs() < 1e-6 * want, "retro thrust");
    let q0 = c.points.iter().find(|(p, _)| *p == 20).unwrap().1.s.attitude;
    let after = c.points.iter().rev().find(|(p, _)| *p == 25).unwrap().1;
    let turn = q0.inverse() * after.s.attitude;
    let angle = turn.angle().to_degrees();
    let axis = turn.axis().expect("a rotation").into_inner();
    println!("flip {angle} deg about body {axis:?}");
    assert!((angle - 180.0).abs() < 1e-6, "flip angle {angle}");
    assert!((axis.y.abs() - 1.0).abs() < 1e-9, "flip axis {axis:?}");
    let entry: Vec<&Derived> = c.points.iter().filter(|(p, _)| *p == 30).map(|(_, d)| d).collect();
    let (first, last) = (entry[0], entry.last().unwrap());
    println!(
        "entry mass {} -> {} kg, area {} -> {} m²",
        first.s.mass_kg, last.s.mass_kg, first.s.ref_area_m2, last.s.ref_area_m2
    );
    assert!(last.s.mass_kg < first.s.mass_kg, "ablation removed no mass");
    assert!((Var::Propellant.eval(last) - Var::Propellant.eval(first)).abs() < 1e-9);
    assert!(last.s.ref_area_m2 < 4.0 && last.s.ref_area_m2 >= 3.96);
    assert_eq!(s.finals[0].1.phase, 30);
}
