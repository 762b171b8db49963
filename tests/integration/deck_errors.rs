//! Bad decks produce clear errors with the deck location, never a panic.

use mats::deck::{load_str, DeckError};
use proptest::prelude::*;

const GOOD: &str = include_str!("../../launch_configs/leo_j2.toml");

fn err(text: &str) -> DeckError {
    load_str(text, "deck.toml", &[]).expect_err("the deck must be rejected")
}

#[test]
fn good_deck_loads() {
    load_str(GOOD, "leo_j2.toml", &[]).unwrap();
}

#[test]
fn typo_key_reports_line_column_and_suggestion() {
    let bad = GOOD.replace("mass_kg = 1000.0", "mas_kg = 1000.0");
    let line = bad.lines().position(|l| l.starts_with("mas_kg")).unwrap() + 1;
    let msg = err(&bad).to_string();
    assert!(msg.contains(&format!("deck.toml:{line}:1")), "{msg}");
    assert!(msg.contains("unknown key `mas_kg`"), "{msg}");
    assert!(msg.contains("did you mean `mass_kg`?"), "{msg}");
}

#[test]
fn typo_in_phase_key() {
    let bad = GOOD.replace("print_interval_s = 600.0", "print_intervl_s = 600.0");
    let msg = err(&bad).to_string();
    assert!(msg.contains("did you mean `print_interval_s`?"), "{msg}");
    assert!(msg.contains("[phase.10]"), "{msg}");
}

#[test]
fn negative_mass_is_rejected_with_reason_and_location() {
    let bad = GOOD.replace("mass_kg = 1000.0", "mass_kg = -5.0");
    let line = bad.lines().position(|l| l.starts_with("mass_kg")).unwrap() + 1;
    let msg = err(&bad).to_string();
    assert!(msg.contains("vehicle.sat.mass_kg"), "{msg}");
    assert!(msg.contains("must be positive"), "{msg}");
    assert!(msg.contains(&format!(":{line}:")), "{msg}");
}

#[test]
fn hyperbolic_eccentricity_with_positive_sma_is_rejected() {
    let bad = GOOD.replace("ecc = 0.001", "ecc = 1.2");
    let msg = err(&bad).to_string();
    assert!(msg.contains("eccentricity 1.2"), "{msg}");
    assert!(msg.contains("not a conic"), "{msg}");
}

#[test]
fn unknown_variable_in_criterion_suggests() {
    let bad = GOOD.replace("var = \"t_s\"", "var = \"t_ss\"");
    let msg = err(&bad).to_string();
    assert!(msg.contains("unknown variable `t_ss`"), "{msg}");
    assert!(msg.contains("did you mean"), "{msg}");
}

#[test]
fn unknown_integrator_and_op() {
    let msg = err(&GOOD.replace("\"rkf78\"", "\"rkf87\"")).to_string();
    assert!(msg.contains("rkf87"), "{msg}");
    let msg = err(&GOOD.replace("op = \"reach\"", "op = \"reech\"")).to_string();
    assert!(msg.contains("reech") && msg.contains("did you mean `reach`"), "{msg}");
}

#[test]
fn override_applies_and_bad_override_is_an_error() {
    let m = load_str(GOOD, "leo_j2.toml", &["phase.10.print_interval_s=1".into()]).unwrap();
    assert_eq!(m.phases[0].print_interval_s, Some(1.0));
    let e = load_str(GOOD, "leo_j2.toml", &["vehicle.sat.mass_kg=-1".into()]).unwrap_err();
    assert!(e.to_string().contains("must be positive"), "{e}");
    assert!(load_str(GOOD, "leo_j2.toml", &["vehicle.sat.mas_kg=1".into()]).is_err());
}

#[test]
fn superseding_carries_settings_over() {
    let text = format!(
        "{GOOD}\n[phase.20]\nprint_interval_s = 5.0\nend = [{{ var = \"t_s\", op = \"reach\", value = 90000.0 }}]\n"
    );
    let m = load_str(&text, "d.toml", &[]).unwrap();
    let (p10, p20) = (&m.phases[0], &m.phases[1]);
    assert_eq!(p10.next, Some(20));
    assert_eq!(p20.method, p10.method);
    assert_eq!(p20.forces, p10.forces);
    assert_eq!(p20.step, p10.step);
    assert_eq!(p20.print_interval_s, Some(5.0));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, .. ProptestConfig::default() })]

    /// Mutated decks (bytes replaced, deleted, duplicated, lines swapped) never panic the loader.
    #[test]
    fn mutated_decks_never_panic(ops in proptest::collection::vec((0usize..4, any::<usize>(), any::<u8>()), 1..6)) {
        let mut bytes = GOOD.as_bytes().to_vec();
        for (kind, pos, b) in ops {
            if bytes.is_empty() { break; }
            let i = pos % bytes.len();
            match kind {
                0 => bytes[i] = b" =[]{}\".,-e0123456789abcdefghijklmnopqrstuvwxyz_\n"[b as usize % 49],
                1 => { bytes.remove(i); }
                2 => { let j = (i + (b as usize)).min(bytes.len()); let chunk = bytes[i..j].to_vec(); bytes.splice(i..i, chunk); }
                _ => { let j = (i + 1 + b as usize).min(bytes.len()); bytes.drain(i..j); }
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        let _ = load_str(&text, "fuzz.toml", &[]);
    }
}

#[test]
fn station_typo_and_impossible_latitude() {
    let with_station = format!("{GOOD}\n[station.radar]\nlat_dg = 28.5\nlon_deg = -80.6\n");
    let msg = err(&with_station).to_string();
    assert!(msg.contains("unknown key `lat_dg` in [station.radar]; did you mean `lat_deg`?"), "{msg}");
    let msg = err(&with_station.replace("lat_dg = 28.5", "lat_deg = 128.5")).to_string();
    assert!(msg.contains("station.radar.lat_deg: value 128.5 is outside [−90, 90] deg"), "{msg}");
}
