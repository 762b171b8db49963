//! Time tests: ERFA reference values in `tests/reference/data/ephem_erfa_*.tsv`
//! (generator `tests/reference/gen_ephem_erfa.py`), and identities.

use super::*;

fn data(name: &str) -> Vec<Vec<String>> {
    let path = format!("{}/tests/reference/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split('\t').map(str::to_string).collect())
        .collect()
}

fn tai_label(y: i32, mo: u8, d: u8, h: u8, mi: u8, sec: f64) -> Epoch {
    Epoch::from_gregorian_tai(y, mo, d, h, mi, 0, 0) + Duration::from_seconds(sec)
}

#[test]
fn val_erfa_tai_minus_utc_1960_2024() {
    let mut worst = (0.0_f64, String::new());
    let mut n = 0;
    for r in data("ephem_erfa_utc_tai.tsv") {
        let (y, mo, d, h, mi): (i32, u8, u8, u8, u8) = (
            r[0].parse().unwrap(),
            r[1].parse().unwrap(),
            r[2].parse().unwrap(),
            r[3].parse().unwrap(),
            r[4].parse().unwrap(),
        );
        let sec: f64 = r[5].parse().unwrap();
        let dat_erfa: f64 = r[6].parse().unwrap();
        let utctai_erfa: f64 = r[7].parse().unwrap();
        let text = format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{sec:06.3} UTC");
        if y < 1960 {
            assert_eq!(parse_epoch(&text), Err(TimeError::UtcBefore1960 { year: y }));
            continue;
        }
        let dat = tai_minus_utc_s(y, mo, d, f64::from(h) * 3600.0 + f64::from(mi) * 60.0 + sec).unwrap();
        let e1 = (dat - dat_erfa).abs();
        let epoch = parse_epoch(&text).unwrap();
        let delta = (epoch - tai_label(y, mo, d, h, mi, sec)).to_seconds();
        let e2 = (delta - utctai_erfa).abs();
        // dat: same formula, 1e-9 s; utctai: ERFA goes through f64 Julian dates (~3e-7 s noise).
        if e1 > 1e-9 || e2 > 1e-6 {
            panic!("{text}: dat {dat} vs erfa {dat_erfa}; tai-utc {delta} vs erfa utctai {utctai_erfa}");
        }
        if e2 > worst.0 {
            worst = (e2, text.clone());
        }
        n += 1;
    }
    assert!(n > 250, "only {n} rows");
    eprintln!("tai-utc vs erfa utctai: max {:.2e} s at {} over {n} rows", worst.0, worst.1);
}

#[test]
fn regress_hifitime_utc_after_1972_matches() {
    // After 1972 hifitime's leap-second table and SOFA's agree: our UTC epochs equal hifitime's.
    for r in data("ephem_erfa_utc_tai.tsv") {
        let y: i32 = r[0].parse().unwrap();
        if y < 1972 {
            continue;
        }
        let (mo, d, h, mi): (u8, u8, u8, u8) =
            (r[1].parse().unwrap(), r[2].parse().unwrap(), r[3].parse().unwrap(), r[4].parse().unwrap());
        let sec: f64 = r[5].parse().unwrap();
        let ours = parse_epoch(&format!("{y}-{mo:02}-{d:02}T{h:02}:{mi:02}:{sec:06.3} UTC")).unwrap();
        let (s, ns) = parse_seconds(&format!("{sec:.3}")).unwrap();
        let theirs = Epoch::from_gregorian_utc(y, mo, d, h, mi, s, ns);
        assert!((ours - theirs).to_seconds().abs() < 1e-9, "{y}-{mo}-{d} {h}:{mi}:{sec}");
    }
}

#[test]
fn val_erfa_besselian_epochs() {
    for r in data("ephem_erfa_besselian.tsv") {
        let mjd_tt: f64 = r[0].parse().unwrap();
        let b_erfa: f64 = r[1].parse().unwrap();
        let e = epoch_from_jd(MJD_OFFSET_DAYS, mjd_tt, Scale::Tt).unwrap();
        let b = besselian_epoch(&e);
        assert!((b - b_erfa).abs() < 1e-11, "mjd {mjd_tt}: B {b} vs erfa {b_erfa}");
        let back = epoch_from_besselian(b_erfa).unwrap();
        let (j1, j2) = jd_tt(&back);
        let err_s = ((j1 - MJD_OFFSET_DAYS - mjd_tt) + j2) * SECONDS_PER_DAY;
        assert!(err_s.abs() < 1e-4, "B {b_erfa}: jd off by {err_s} s");
    }
}

#[test]
fn val_b1950_is_jd_2433282_42345905_tt() {
    let b = parse_epoch("B1950.0").unwrap();
    let jd = parse_epoch("JD 2433282.42345905 TT").unwrap();
    assert!((b - jd).to_seconds().abs() < 1e-5, "{b} {jd} {}", (b - jd).to_seconds());
    assert!((besselian_epoch(&jd) - 1950.0).abs() < 1e-12);
    let (j1, j2) = jd_tt(&jd);
    assert!(((j1 - B1950_JD_TT) + j2).abs() * SECONDS_PER_DAY < 3e-5);
}

#[test]
fn val_erfa_tdb_minus_tt_hifitime() {
    // hifitime's TDB uses a one-term series; ERFA eraDtdb is the full Fairhead & Bretagnon one.
    // Their difference bounds the TDB error of our ephemeris argument.
    let mut worst = 0.0_f64;
    for r in data("ephem_erfa_tdb_tt.tsv") {
        let mjd: f64 = r[0].parse().unwrap();
        let dtdb: f64 = r[1].parse().unwrap();
        let e = epoch_from_jd(MJD_OFFSET_DAYS, mjd, Scale::Tt).unwrap();
        let ours = tdb_s_past_j2000(&e) - tt_s_past_j2000(&e);
        worst = worst.max((ours - dtdb).abs());
    }
    eprintln!("hifitime tdb-tt vs erfa dtdb: max {worst:.2e} s");
    assert!(worst < 5e-5, "tdb-tt off by {worst} s");
}

#[test]
fn j2000_definitions() {
    let tt = parse_epoch("2000-01-01T12:00:00 TT").unwrap();
    assert_eq!(tt_s_past_j2000(&tt), 0.0);
    let tdb = parse_epoch("2000-01-01 12:00:00 TDB").unwrap();
    assert!(tdb_s_past_j2000(&tdb).abs() < 1e-9);
    let j = parse_epoch("J2000.0").unwrap();
    assert!((j - tt).to_seconds().abs() < 1e-9);
    assert!((julian_epoch(&parse_epoch("JD 2469807.5 TT").unwrap()) - 2050.0).abs() < 1e-12);
    // TT - TAI = 32.184 s exactly.
    let tai = parse_epoch("2000-01-01T11:59:27.816 TAI").unwrap();
    assert!((tai - tt).to_seconds().abs() < 1e-9);
    let jd_tdb = parse_epoch("JD 2451546.25 TDB").unwrap();
    assert!((tdb_s_past_j2000(&jd_tdb) - 1.25 * 86_400.0).abs() < 1e-9);
    let mjd = parse_epoch("MJD 51544.5 TT").unwrap();
    assert!((mjd - tt).to_seconds().abs() < 1e-9);
}

#[test]
fn jd_utc_before_1972_uses_drift() {
    // 1968-12-21 12:51:00 UTC: TAI-UTC = 4.21317 + (40211.535417 - 39126) * 0.002592 s [SOFA dat].
    let cal = parse_epoch("1968-12-21T12:51:00 UTC").unwrap();
    let jd = parse_epoch("JD 2440212.03541666667 UTC").unwrap();
    assert!((cal - jd).to_seconds().abs() < 1e-5, "{}", (cal - jd).to_seconds());
    let expected = 4.213_170_0 + (40_211.0 + (12.0 * 3600.0 + 51.0 * 60.0) / 86400.0 - 39_126.0) * 0.002_592;
    let got = (cal - tai_label(1968, 12, 21, 12, 51, 0.0)).to_seconds();
    assert!((got - expected).abs() < 1e-9);
    // hifitime alone would say 0 s; the difference is what this module exists for.
    assert!(got > 7.0);
}

#[test]
fn utc_calendar_round_trip() {
    for text in [
        "1960-01-01T00:00:00.000 UTC",
        "1961-07-31T23:59:59.500 UTC",
        "1968-12-21T12:51:00.000 UTC",
        "1971-12-31T23:59:59.900 UTC",
        "1971-12-31T23:59:60.100 UTC",
        "1972-01-01T00:00:00.000 UTC",
        "2016-12-31T23:59:60.500 UTC",
        "2017-01-01T00:00:00.250 UTC",
        "2024-02-29T06:07:08.125 UTC",
    ] {
        let c = utc_calendar(&parse_epoch(text).unwrap()).unwrap();
        assert_eq!(c.to_string(), text);
    }
    let e = parse_epoch("1959-12-31T23:59:59 TAI").unwrap();
    assert!(matches!(utc_calendar(&e), Err(TimeError::UtcBefore1960 { .. })));
}

#[test]
fn leap_second_only_at_end_of_leap_day() {
    let a = parse_epoch("2016-12-31T23:59:60 UTC").unwrap();
    let b = parse_epoch("2017-01-01T00:00:00 UTC").unwrap();
    assert!(((b - a).to_seconds() - 1.0).abs() < 1e-9);
    assert!(matches!(parse_epoch("2016-12-30T23:59:60 UTC"), Err(TimeError::InvalidCalendar { .. })));
}

#[test]
fn parse_errors_are_clear() {
    assert_eq!(
        parse_epoch("2000-01-01T12:00:00"),
        Err(TimeError::MissingScale { input: "2000-01-01T12:00:00".into() })
    );
    assert_eq!(
        parse_epoch("2000-01-01 12:00:00"),
        Err(TimeError::MissingScale { input: "2000-01-01 12:00:00".into() })
    );
    let e = parse_epoch("2000-01-01T12:00:00 UTX").unwrap_err();
    assert!(e.to_string().contains("did you mean `UTC`"), "{e}");
    assert!(matches!(parse_epoch("JD 2451545.0"), Err(TimeError::MissingScale { .. })));
    assert!(matches!(parse_epoch("JD 24515x45.0 TT"), Err(TimeError::Syntax { .. })));
    assert!(matches!(parse_epoch("2000-13-01T00:00:00 TT"), Err(TimeError::InvalidCalendar { .. })));
    assert!(matches!(parse_epoch("B1950.0 UTC"), Err(TimeError::Syntax { .. })));
    assert!(matches!(parse_epoch("1950-01-01T00:00:00 UTC"), Err(TimeError::UtcBefore1960 { year: 1950 })));
    assert!(matches!(parse_epoch(""), Err(TimeError::Syntax { .. })));
}

#[test]
fn seconds_parse_to_the_nanosecond() {
    assert_eq!(parse_seconds("05.123456789"), Some((5, 123_456_789)));
    assert_eq!(parse_seconds("05.1234567895"), Some((5, 123_456_790)));
    assert_eq!(parse_seconds("59.9999999999"), Some((60, 0)));
    assert_eq!(parse_seconds("5."), Some((5, 0)));
    assert_eq!(parse_seconds("x"), None);
    assert_eq!(split_decimal("2433282.42345905"), Some((2_433_282, 0.42345905)));
    assert_eq!(split_decimal("-1.5"), Some((-1, -0.5)));
}

#[test]
fn calendar_mjd_round_trip() {
    for mjd in [-100_000_i64, 0, 15_019, 36_934, 40_211, 51_544, 60_000, 88_069] {
        let (y, m, d) = calendar_of_mjd(mjd);
        assert_eq!(mjd_of_midnight(y, m, d), mjd as f64, "{y}-{m}-{d}");
    }
    assert_eq!(calendar_of_mjd(51_544), (2000, 1, 1));
}
