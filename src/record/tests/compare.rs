//! Comparison of recorded runs on states with known, hand-made differences.

use super::*;
use crate::record::compare::{diff, first_divergence, RecordedRun, Tolerances, Variable, Violation};
use std::path::PathBuf;

fn st(vehicle: &str, i: u64) -> VehicleState {
    VehicleState { vehicle: vehicle.to_string(), attitude: Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 }, ..state(i) }
}

fn run_of(states: Vec<VehicleState>, events: Vec<PhaseEvent>) -> RecordedRun {
    RecordedRun { path: PathBuf::from("x.mcap"), states, events, truncated: None }
}

fn two_vehicles() -> Vec<VehicleState> {
    let mut v: Vec<VehicleState> = (0..20).map(|i| st("stage1", i)).collect();
    v.extend((5..15).map(|i| st("stage2", i)));
    v
}

#[test]
fn identical_sequences_do_not_diverge() {
    let a = two_vehicles();
    assert_eq!(first_divergence(&a, &a.clone()), None);
}

#[test]
fn first_divergence_names_field_time_and_values() {
    let a = two_vehicles();
    let mut b = a.clone();
    // One ulp in stage2's mass at i = 9 (t = 0.9 s), and in stage1's altitude at i = 12.
    let k2 = 20 + 4;
    b[k2].mass_kg = f64::from_bits(a[k2].mass_kg.to_bits() + 1);
    b[12].altitude_m = f64::from_bits(a[12].altitude_m.to_bits() + 1);
    let d = first_divergence(&a, &b).expect("diverges");
    assert_eq!(d.vehicle, "stage2");
    assert_eq!(d.variable, Variable::Mass);
    assert!(near(d.t_s, 0.9), "{d:?}");
    assert_eq!((d.a, d.b), (a[k2].mass_kg, b[k2].mass_kg));
    // -0.0 and 0.0 are different bits.
    let mut c = a.clone();
    c[0].body_rates_rad_s[0] = -0.0;
    let d = first_divergence(&a, &c).expect("sign bit differs");
    assert_eq!((d.variable, d.t_s), (Variable::Wx, 0.0));
}

#[test]
fn first_divergence_in_length_and_missing_vehicle() {
    let a = two_vehicles();
    let b: Vec<VehicleState> =
        a.iter().filter(|s| !(s.vehicle == "stage1" && s.header.stamp.to_nanos() >= 1_500_000_000)).cloned().collect();
    let d = first_divergence(&a, &b).expect("shorter");
    assert_eq!((d.variable, d.a, d.b), (Variable::Count, 20.0, 15.0));
    assert!(near(d.t_s, 1.5));
    let only1: Vec<VehicleState> = a.iter().filter(|s| s.vehicle == "stage1").cloned().collect();
    let d = first_divergence(&only1, &a).expect("missing vehicle");
    assert_eq!((d.vehicle.as_str(), d.variable, d.a, d.b), ("stage2", Variable::Count, 0.0, 10.0));
    assert!(near(d.t_s, 0.5));
}

/// Stamps are whole ns: times agree to well below 1 ns.
fn near(t: f64, expected: f64) -> bool {
    (t - expected).abs() < 1e-12
}

#[test]
fn diff_finds_the_largest_difference_and_when() {
    let a = two_vehicles();
    let mut b = a.clone();
    for (k, s) in b.iter_mut().enumerate().filter(|(_, s)| s.vehicle == "stage1") {
        s.position_m[0] += 0.001 * k as f64; // grows to 0.019 m at i = 19
        s.position_m[1] += 0.5 * (k == 7) as u8 as f64; // a 0.5 m jump at i = 7
    }
    b[3].longitude_deg = 179.9;
    let mut a = a;
    a[3].longitude_deg = -179.9;
    b[4].attitude = Quaternion { x: 0.0, y: 0.0, z: (5f64).to_radians().sin(), w: (5f64).to_radians().cos() };
    let r = diff(&run_of(a.clone(), vec![]), &run_of(b, vec![]), None);
    assert_eq!(r.vehicles.len(), 2);
    let v = &r.vehicles[0];
    assert_eq!((v.vehicle.as_str(), v.compared, v.only_a, v.only_b), ("stage1", 20, 0, 0));
    let get = |var| v.variables.iter().find(|d| d.variable == var).expect("reported");
    let x = get(Variable::X);
    assert!((x.max_abs - 0.019).abs() < 1e-8 && near(x.t_s, 1.9), "{x:?}");
    let y = get(Variable::Y);
    assert!((y.max_abs - 0.5).abs() < 1e-8 && near(y.t_s, 0.7), "{y:?}");
    let p = get(Variable::Position);
    assert!((p.max_abs - (0.5f64.powi(2) + 0.007f64.powi(2)).sqrt()).abs() < 1e-8 && near(p.t_s, 0.7), "{p:?}");
    let lon = get(Variable::Lon);
    assert!((lon.max_abs - 0.2).abs() < 1e-9 && near(lon.t_s, 0.3), "wrapped: {lon:?}");
    let att = get(Variable::Attitude);
    assert!((att.max_abs - 10.0).abs() < 1e-9 && near(att.t_s, 0.4), "{att:?}");
    assert_eq!(get(Variable::Mass).max_abs, 0.0);
    assert_eq!(r.vehicles[1].variables.iter().map(|d| d.max_abs).fold(0.0, f64::max), 0.0);
    let only2 = diff(&run_of(a.clone(), vec![]), &run_of(a, vec![]), Some("stage2"));
    assert_eq!(only2.vehicles.len(), 1);
}

#[test]
fn diff_matches_by_time_and_counts_unmatched() {
    let a: Vec<VehicleState> = (0..10).map(|i| st("v", i)).collect();
    let b: Vec<VehicleState> = (0..10).filter(|i| i % 2 == 0).map(|i| st("v", i)).chain([st("v", 40)]).collect();
    let r = diff(&run_of(a, vec![]), &run_of(b, vec![]), None);
    let v = &r.vehicles[0];
    assert_eq!((v.compared, v.only_a, v.only_b), (5, 5, 1));
    let viol = r.check(&Tolerances { all: Some(1.0), ..Default::default() });
    assert_eq!(viol, [Violation::UnmatchedStates { vehicle: "v".into(), only_a: 5, only_b: 1 }]);
}

#[test]
fn tolerances_per_variable_and_events() {
    let a: Vec<VehicleState> = (0..5).map(|i| st("v", i)).collect();
    let mut b = a.clone();
    b[2].mass_kg += 0.25;
    let ev = |t: u64, kind: u8| PhaseEvent {
        header: header(t),
        vehicle: "v".into(),
        phase: 10,
        next_phase: 10,
        kind,
        ..Default::default()
    };
    let ea = vec![ev(0, PhaseEvent::PHASE_START), ev(NS, PhaseEvent::PHASE_END)];
    let eb = vec![ev(0, PhaseEvent::PHASE_START), ev(NS + 2000, PhaseEvent::PHASE_END)];
    let r = diff(&run_of(a, ea), &run_of(b, eb), None);
    let pass = Tolerances { all: None, per_variable: vec![(Variable::Mass, 0.3)] };
    assert!(r.check(&pass).is_empty());
    let fail = Tolerances { all: Some(1.0), per_variable: vec![(Variable::Mass, 0.2), (Variable::Time, 1e-6)] };
    let v = r.check(&fail);
    assert_eq!(v.len(), 2, "{v:?}");
    assert!(matches!(&v[0], Violation::Variable { variable: Variable::Mass, t_s, .. } if near(*t_s, 0.2)));
    assert!(matches!(&v[1], Violation::EventTime { index: 1, dt_s, .. } if (*dt_s - 2e-6).abs() < 1e-15));
    assert!(v[0].to_string().contains("mass_kg differs by 2.5"), "{}", v[0]);
}

#[test]
fn variable_names_round_trip() {
    for v in Variable::ALL {
        assert_eq!(Variable::from_name(v.name()), Some(v));
    }
    assert_eq!(Variable::from_name("nope"), None);
}
