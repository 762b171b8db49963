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
