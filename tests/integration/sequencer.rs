//! Phase sequencer rules: ties, earliest criterion wins, jump loops are caught, zero-duration
//! phases, backward integration, and the maximum check interval catching a short excursion.

use mats::mission::{PhaseEventKind, PhaseEventRecord, RunError};

use crate::common;
use common::Events;

const BASE: &str = r#"
[mission]
name = "seq"
epoch = "2000-01-01T12:00:00 TT"
max_phase_changes = 50
[vehicle.s]
mass_kg = 100.0
[vehicle.s.initial.keplerian]
sma_km = 7000.0
ecc = 0.01
inc_deg = 30.0
raan_deg = 0.0
argp_deg = 0.0
ta_deg = 0.0
"#;

fn run(phases: &str) -> Result<(mats::mission::RunSummary, Vec<PhaseEventRecord>), RunError> {
    let m = mats::deck::load_str(&format!("{BASE}{phases}"), "seq.toml", &[]).unwrap();
    let mut ev = Events::default();
    let s = mats::mission::run(&m, &mut ev)?;
    Ok((s, ev.0))
}

fn ends(events: &[PhaseEventRecord]) -> Vec<(u32, f64, String)> {
    events
        .iter()
        .filter(|e| e.kind == PhaseEventKind::PhaseEnd)
        .map(|e| (e.phase, e.t_s, e.criterion.clone().unwrap_or_default()))
        .collect()
}

#[test]
fn exact_tie_reports_both_in_criterion_order() {
    let (_, ev) = run(r#"
[phase.10]
drag = false
end = [{ var = "t_phase_s", op = "reach", value = 100.0 }, { var = "t_s", op = "reach", value = 100.0 }]
"#)
    .unwrap();
    let e = ends(&ev);
    assert_eq!(e[0].1, 100.0);
    assert_eq!(e[0].2, "t_phase_s reach 100 s; t_s reach 100 s");
}

#[test]
fn earliest_criterion_wins() {
    // Starting at periapsis the altitude rises; the located crossing (alt 70 km above the
    // start) comes long before the clock criterion at half an orbit.
    let (_, ev) = run(r#"
[phase.10]
drag = false
end = [{ var = "t_s", op = "reach", value = 2900.0 }, { var = "alt_km", op = "rise", value = 660.0 }]
"#)
    .unwrap();
    let e = ends(&ev);
    assert!(e[0].1 < 2900.0 && e[0].2 == "alt_km rise 660 km", "{e:?}");
}

#[test]
fn backward_jump_loop_is_caught() {
    let err = run(r#"
[phase.10]
drag = false
duration_s = 10.0
[phase.20]
next = 10
"#)
    .unwrap_err();
    assert!(matches!(err, RunError::EndlessLoop { changes: 51, .. }), "{err}");
}

#[test]
fn zero_duration_phase_and_forward_jump() {
    let (s, ev) = run(r#"
[phase.10]
drag = false
duration_s = 60.0
next = 30
[phase.20]
duration_s = 1000.0
[phase.30]
jettison_kg = 40.0
duration_s = 0.0
"#)
    .unwrap();
    let e = ends(&ev);
    assert_eq!(e.iter().map(|x| x.0).collect::<Vec<_>>(), vec![10, 30], "phase 20 is skipped");
    assert_eq!(s.finals[0].1.t_s, 60.0);
    assert_eq!(s.finals[0].1.mass_kg, 60.0);
}

#[test]
fn backward_integration_returns_to_the_start() {
    let (s, _) = run(r#"
[phase.10]
drag = false
rel_tol = 1e-13
end = [{ var = "t_s", op = "reach", value = 3000.0 }]
[phase.20]
end = [{ var = "t_s", op = "reach", value = 0.0 }]
"#)
    .unwrap();
    let m = mats::deck::load_str(&format!("{BASE}[phase.10]\nduration_s = 0.0\n"), "seq.toml", &[]).unwrap();
    let (r0, _) = mats::mission::initial_state(&m.vehicles[0].initial, &m.body).unwrap();
    let f = &s.finals[0].1;
    let dr = ((f.r_m[0] - r0.x).powi(2) + (f.r_m[1] - r0.y).powi(2) + (f.r_m[2] - r0.z).powi(2)).sqrt();
    assert_eq!(f.t_s, 0.0);
    assert!(dr < 1e-4, "forward then backward: {dr} m from the start");
}

#[test]
fn max_check_interval_catches_a_short_excursion() {
    // rdot peaks at 66.90 m/s near t = 1465 s and exceeds 66.6 m/s for only ~3 minutes; fixed
    // 600 s steps land at 1200 s and 1800 s, both below, so only sampling inside the step
    // (the maximum check interval) sees the excursion.
    let deck = |mci: f64| {
        format!(
            r#"
[phase.10]
drag = false
variable_step = false
step_s = 600.0
max_check_interval_s = {mci}
end = [{{ var = "rdot_m_s", op = "rise", value = 66.6 }}, {{ var = "t_s", op = "reach", value = 6000.0 }}]
"#
        )
    };
    let (_, fine) = run(&deck(30.0)).unwrap();
    let e = ends(&fine);
    assert!(e[0].2.starts_with("rdot_m_s rise") && e[0].1 > 1200.0 && e[0].1 < 1800.0, "{e:?}");
    let (_, coarse) = run(&deck(1.0e6)).unwrap();
    assert_eq!(ends(&coarse)[0].2, "t_s reach 6000 s", "without sub-step checks the excursion is missed");
}
