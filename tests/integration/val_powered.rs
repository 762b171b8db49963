//! Validation of powered flight: the rocket equation, mass bookkeeping across jettison and
//! burn-out, and the zero-lift turn, each against a closed form or an exact identity.

use mats::mission::run::PrintPoint;
use mats::mission::{PhaseEventKind, PhaseEventRecord, Sink};
use mats::vars::Var;
use std::path::Path;

#[derive(Default)]
struct Collect {
    points: Vec<(String, u32, f64, f64, f64)>,
    events: Vec<PhaseEventRecord>,
}

impl Sink for Collect {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        let d = p.d;
        self.points.push((p.vehicle.to_owned(), p.phase, d.s.t_s, Var::Alpha.eval(d), Var::Propellant.eval(d)));
        Ok(())
    }
    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        self.events.push(e.clone());
        Ok(())
    }
}

/// Tsiolkovsky: Δv = Isp·g0·ln(m0/m1) in field-free vacuum with a fixed thrust direction,
/// to 1e-9 relative (the burn-out time is located to 1e-9 s). Dormand–Prince, not RKF7(8):
/// this right-hand side does not depend on the state (a pure quadrature), and Fehlberg's 7(8)
/// error estimate, 41/840·(k1 + k11 − k12 − k13), then vanishes identically (k1 = k12 and
/// k11 = k13 are evaluated at the same times), so its step control cannot see the error.
#[test]
fn val_rocket_equation_vacuum_no_gravity() {
    let deck = r#"
[mission]
name = "rocket_equation"
epoch = "2000-01-01T12:00:00 TT"
[vehicle.r]
mass_kg = 1000.0
propellant_kg = 600.0
[[vehicle.r.engines]]
name = "e"
thrust_vac_n = 100000.0
isp_vac_s = 300.0
exit_area_m2 = 0.3
[vehicle.r.initial.cartesian]
r_m = [1.0e11, 0.0, 0.0]
v_m_s = [0.0, 0.0, 0.0]
[phase.10]
integrator = "dopri54"
rel_tol = 1e-13
abs_tol = 1e-12
gravity = { model = "none" }
drag = false
engines_on = true
steering = { law = "inertial_hold" }
end = []
"#;
    let m = mats::deck::load_str(deck, "rocket_equation.toml", &[]).unwrap();
    let s = mats::mission::run(&m, &mut Collect::default()).unwrap();
    let f = &s.finals[0].1;
    let dv = (f.v_m_s[0].powi(2) + f.v_m_s[1].powi(2) + f.v_m_s[2].powi(2)).sqrt();
    let expected = 300.0 * 9.806_65 * (1000.0f64 / 400.0).ln();
    let rel = (dv - expected).abs() / expected;
    println!("Δv = {dv} m/s, Tsiolkovsky {expected} m/s, relative error {rel:e}; final mass {} kg", f.mass_kg);
    assert!(rel < 1e-9, "relative error {rel}");
    assert!((f.mass_kg - 400.0).abs() < 1e-6, "final mass {}", f.mass_kg);
    // Burn time = propellant / flow = 600 kg / (1e5 / (300 g0)) s.
    let burn = 600.0 / (100_000.0 / (300.0 * 9.806_65));
    assert!((f.t_s - burn).abs() < 1e-8, "burn-out at {} s, expected {burn} s", f.t_s);
}

fn two_stage() -> (mats::mission::Mission, Collect, mats::mission::RunSummary) {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/two_stage_to_orbit.toml");
    let m = mats::deck::load_file(&deck, &[]).unwrap();
    let mut c = Collect::default();
    let s = mats::mission::run(&m, &mut c).unwrap();
    (m, c, s)
}

/// Mass bookkeeping: final mass = lift-off mass − first-stage propellant − first-stage dry mass
/// − second-stage propellant burnt − fairing, exactly (to the burn-out location tolerance).
#[test]
fn regress_two_stage_mass_bookkeeping_and_orbit() {
    let (_m, c, s) = two_stage();
    let launcher = &s.finals.iter().find(|(n, _)| n == "launcher").unwrap().1;
    let remaining = c.points.iter().rev().find(|p| p.0 == "launcher").unwrap().4;
    let expected = 534_570.0 - 395_700.0 - 25_600.0 - (92_670.0 - remaining) - 1_700.0;
    println!("final mass {} kg, expected {expected} kg, propellant left {remaining} kg", launcher.mass_kg);
    assert!((launcher.mass_kg - expected).abs() < 1e-6);
    assert!((launcher.mass_kg - remaining - 18_900.0).abs() < 1e-6, "dry + payload must be 18900 kg");
    let burnouts = s.events.iter().filter(|e| e.criterion.as_deref().is_some_and(|c| c.contains("burn-out"))).count();
    assert!(burnouts >= 1);
    assert!(s.events.iter().any(|e| e.kind == PhaseEventKind::Separation && e.vehicle == "stage1"));
    let stage1 = &s.finals.iter().find(|(n, _)| n == "stage1").unwrap().1;
    assert_eq!(stage1.phase, 100);
}

/// The zero-lift turn holds the angle of attack at zero (body x along the air-relative velocity).
#[test]
fn val_zero_lift_turn_keeps_alpha_zero() {
    let (_m, c, _s) = two_stage();
    let worst = c.points.iter().filter(|p| p.0 == "launcher" && p.1 == 30).map(|p| p.3.abs()).fold(0.0, f64::max);
    println!("max |alpha| in the zero-lift turn: {worst:e} deg");
    assert!(worst < 1e-6, "alpha reached {worst} deg");
}
