//! Save and restore: a run continued from a saved phase end is bit-identical to the run flown
//! in one go (the JSON snapshot round-trips every f64 exactly and each phase starts its own
//! integrator); a snapshot from another mission epoch is rejected.

use crate::common;

use common::Points;
use mats::mission::snapshot::{saved, Snapshot};

/// A powered 6DOF-free ascent-like deck: a burn (phase 10, saved) then a coast (phase 20).
const DECK: &str = r#"
[mission]
name = "save_restore"
epoch = "2000-01-01T12:00:00 TT"

[vehicle.r]
mass_kg = 1000.0
propellant_kg = 600.0
[[vehicle.r.engines]]
name = "e"
thrust_vac_n = 20000.0
isp_vac_s = 300.0
[vehicle.r.initial.keplerian]
sma_km = 6778.0
ecc = 0.001
inc_deg = 51.6
raan_deg = 10.0
argp_deg = 20.0
ta_deg = 30.0

[phase.10]
engines_on = true
steering = { law = "inertial_velocity" }
drag = false
print_interval_s = 10.0
duration_s = 60.0
save = true

[phase.20]
engines_on = false
duration_s = 3000.0
"#;

#[test]
fn val_restored_run_continues_bit_for_bit() {
    let full = mats::deck::load_str(DECK, "save.toml", &[]).expect("deck");
    let mut sink = Points::default();
    let summary = mats::mission::run(&full, &mut sink).expect("runs");
    let snaps = saved(&full, &summary.phase_ends);
    assert_eq!(snaps.len(), 1, "{snaps:?}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(snaps[0].file_name());
    snaps[0].write(&path).unwrap();
    assert_eq!(Snapshot::read(&path).unwrap(), snaps[0], "the JSON round trip is exact");

    let set = [
        "vehicle.r.initial={ restore = { file = \"save_r_10.json\" } }".to_string(),
        "vehicle.r.first_phase=20".into(),
    ];
    let text = mats::deck::overrides::apply(DECK, &set).unwrap();
    let restored = mats::deck::load_str_in(&text, "save.toml", &[], Some(dir.path())).expect("restore deck");
    let mut sink2 = Points::default();
    let summary2 = mats::mission::run(&restored, &mut sink2).expect("runs");
    let (a, b) = (&summary.finals[0].1, &summary2.finals[0].1);
    assert_eq!((a.t_s, a.r_m, a.v_m_s, a.mass_kg), (b.t_s, b.r_m, b.v_m_s, b.mass_kg), "restored run differs");
    assert!(a.mass_kg < 1000.0 - 100.0, "the saved phase burned: {} kg", a.mass_kg);
}

#[test]
fn err_snapshot_from_another_epoch_is_rejected() {
    let full = mats::deck::load_str(DECK, "save.toml", &[]).expect("deck");
    let mut sink = Points::default();
    let summary = mats::mission::run(&full, &mut sink).expect("runs");
    let dir = tempfile::tempdir().unwrap();
    let snap = &saved(&full, &summary.phase_ends)[0];
    snap.write(&dir.path().join(snap.file_name())).unwrap();
    let set = [
        "vehicle.r.initial={ restore = { file = \"save_r_10.json\" } }".to_string(),
        "vehicle.r.first_phase=20".into(),
        "mission.epoch=\"2001-01-01T12:00:00 TT\"".into(),
    ];
    let text = mats::deck::overrides::apply(DECK, &set).unwrap();
    let Err(e) = mats::deck::load_str_in(&text, "save.toml", &[], Some(dir.path())) else { panic!("accepted") };
    assert!(format!("{e:#}").contains("the snapshot was saved with epoch"), "{e:#}");
    let Err(e) = mats::deck::load_str_in(&text, "save.toml", &[], None) else { panic!("accepted") };
    assert!(format!("{e:#}").contains("save_r_10.json"), "{e:#}");
}

/// The state transition matrix travels with the snapshot: a variational coast saved at its
/// end and continued by a restored variational phase gives the same Φ(t, t₀) bit for bit as
/// the run flown in one go (Φ composes across the save).
#[test]
fn val_restored_run_continues_the_state_transition_matrix() {
    let deck = DECK
        .replace("engines_on = true", "engines_on = false")
        .replace("save = true", "save = true\nvariational = true");
    let full = mats::deck::load_str(&deck, "save.toml", &[]).expect("deck");
    let mut sink = Points::default();
    let summary = mats::mission::run(&full, &mut sink).expect("runs");
    let snap = &saved(&full, &summary.phase_ends)[0];
    assert!(snap.stm.as_ref().is_some_and(|phi| phi.len() == 36), "the snapshot holds Φ");
    let dir = tempfile::tempdir().unwrap();
    snap.write(&dir.path().join(snap.file_name())).unwrap();
    let set = [
        "vehicle.r.initial={ restore = { file = \"save_r_10.json\" } }".to_string(),
        "vehicle.r.first_phase=20".into(),
    ];
    let text = mats::deck::overrides::apply(&deck, &set).unwrap();
    let restored = mats::deck::load_str_in(&text, "save.toml", &[], Some(dir.path())).expect("restore deck");
    let mut sink2 = Points::default();
    mats::mission::run(&restored, &mut sink2).expect("runs");
    let (a, b) = (sink.0.last().expect("points"), sink2.0.last().expect("points"));
    assert_eq!(a.s.t_s, b.s.t_s);
    let (phi_a, phi_b) = (a.s.stm.expect("Φ in one go"), b.s.stm.expect("Φ restored"));
    assert_eq!(phi_a, phi_b, "restored Φ differs");
    // And Φ is far from the identity a restart of the variational equations would give.
    let identity = mats::dynamics::variational::identity();
    let distance = phi_a.iter().zip(identity).map(|(a, i)| (a - i).abs()).fold(0.0, f64::max);
    assert!(distance > 1000.0, "Φ − I is only {distance}");
}
