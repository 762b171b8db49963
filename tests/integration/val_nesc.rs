//! NASA NESC atmospheric check cases 1–8 (NASA/TM-2015-218675): each deck in
//! `launch_configs/nesc/` is flown and its altitude, latitude, longitude, NED velocity, Euler
//! angles and body rates must lie inside the min–max envelope of the participating
//! simulations, widened by the tolerances of `mats::nesc::Tolerances::default()` (stated in
//! its docs: 0.1 ft, 1e-6 deg, 0.01 ft/s, 0.01 deg, 0.001 deg/s). On failure the per-column
//! table (largest excursion, where, envelope width) is printed.

use mats::nesc::{data_dir, default_deck_dir, report, run_case};

fn check(case: u8) {
    let r = run_case(case, &default_deck_dir(), &data_dir()).unwrap_or_else(|e| panic!("case {case}: {e:#?}"));
    let table = report(std::slice::from_ref(&r.comparison));
    println!("{table}");
    assert!(r.comparison.passed(), "case {case:02} outside the envelope:\n{table}");
}

#[test]
fn val_nesc_atmos_01_dragless_sphere() {
    check(1);
}

#[test]
fn val_nesc_atmos_02_tumbling_brick_no_damping() {
    check(2);
}

#[test]
fn val_nesc_atmos_03_tumbling_brick_with_damping() {
    check(3);
}

#[test]
fn val_nesc_atmos_04_sphere_round_nonrotating_earth() {
    check(4);
}

#[test]
fn val_nesc_atmos_05_sphere_round_rotating_earth() {
    check(5);
}

#[test]
fn val_nesc_atmos_06_sphere_wgs84_no_wind() {
    check(6);
}

#[test]
fn val_nesc_atmos_07_sphere_steady_wind() {
    check(7);
}

#[test]
fn val_nesc_atmos_08_sphere_wind_shear() {
    check(8);
}
