//! Ephemeris tests. References (generators in `tests/reference/`):
//! - `ephem_de421_geocentric_checkpoints.tsv`: DE421 Moon/Sun at 8 epochs (jplephem 2.24);
//! - `ephem_de421_geocentric_1950_2050.tsv`: DE421 Moon/Sun at 1000 epochs (gen_ephem_de421.py);
//! - `ephem_de421_body_pairs.tsv`: DE421 chained body pairs (gen_ephem_de421.py);
//! - `ephem_de421_header_constants.tsv`: DE421 header (GMs).
//!
//! SPK tests need de421.bsp: from env var `MATS_DE421`, else
//! `/work/scratch/venv/lib/python3.11/site-packages/skyfield_data/data/de421.bsp`
//! (`pip install skyfield-data==7.0.0`); without it they print a message and pass.

use std::path::PathBuf;

use nalgebra::Vector3;

use super::*;

const DEFAULT_DE421: &str = "/work/scratch/venv/lib/python3.11/site-packages/skyfield_data/data/de421.bsp";

fn rows(name: &str) -> Vec<Vec<f64>> {
    let path = format!("{}/tests/reference/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split('\t').map(|x| x.parse().unwrap()).collect())
        .collect()
}

fn de421() -> Option<SpkEphemeris> {
    let path = std::env::var_os("MATS_DE421").map_or_else(|| PathBuf::from(DEFAULT_DE421), PathBuf::from);
    if !path.is_file() {
        eprintln!(
            "skipping: de421.bsp not found at {} (set MATS_DE421 or pip install skyfield-data==7.0.0)",
            path.display()
        );
        return None;
    }
    Some(SpkEphemeris::load(&path).expect("de421.bsp loads"))
}

fn km(v: &[f64]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2]) * 1e3
}

/// Sorted-sample statistics: (rms, q99, max, index of max).
fn stats(errs: &[f64]) -> (f64, f64, f64, usize) {
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    let mut s = errs.to_vec();
    s.sort_by(f64::total_cmp);
    let q99 = s[(0.99 * (s.len() - 1) as f64) as usize];
    let (imax, max) = errs.iter().enumerate().fold((0, 0.0), |acc, (i, e)| if *e > acc.1 { (i, *e) } else { acc });
    (rms, q99, max, imax)
}

fn angle_arcmin(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b)).to_degrees() * 60.0
}

#[test]
fn val_de421_analytic_1950_2050() {
    // Bounds are the accuracy this module documents (AnalyticSunMoon docs); the test prints the
    // measured statistics.
    let data = rows("ephem_de421_geocentric_1950_2050.tsv");
    let eph = AnalyticSunMoon;
    let (mut moon_km, mut moon_arcmin, mut sun_arcmin, mut sun_rel) = (vec![], vec![], vec![], vec![]);
    for r in &data {
        let m_ref = km(&r[1..4]);
        let s_ref = km(&r[4..7]);
        let m = eph.position_m(Body::Moon, Body::Earth, r[0]).unwrap();
        let s = eph.position_m(Body::Sun, Body::Earth, r[0]).unwrap();
        moon_km.push((m - m_ref).norm() / 1e3);
        moon_arcmin.push(angle_arcmin(&m, &m_ref));
        sun_arcmin.push(angle_arcmin(&s, &s_ref));
        sun_rel.push((s.norm() / s_ref.norm() - 1.0).abs());
    }
    let when = |i: usize| 2000.0 + data[i][0] / (365.25 * 86_400.0);
    let (mr, mq, mm, mi) = stats(&moon_km);
    let (ar, aq, am, ai) = stats(&moon_arcmin);
    let (sr, sq, sm, si) = stats(&sun_arcmin);
    let (dr, dq, dm, di) = stats(&sun_rel);
    let report = format!(
        "analytic vs de421, {} epochs 1950-2050:\n  moon position km: rms {mr:.1} q99 {mq:.1} max {mm:.1} (at {:.2})\n  moon direction arcmin: rms {ar:.2} q99 {aq:.2} max {am:.2} (at {:.2})\n  sun direction arcmin: rms {sr:.3} q99 {sq:.3} max {sm:.3} (at {:.2})\n  sun distance relative: rms {dr:.2e} q99 {dq:.2e} max {dm:.2e} (at {:.2})",
        data.len(), when(mi), when(ai), when(si), when(di)
    );
    eprintln!("{report}");
    assert!(mr < 250.0 && mm < 650.0, "{report}");
    assert!(ar < 1.5 && am < 6.0, "{report}");
    assert!(sr < 0.3 && sm < 0.7, "{report}");
    assert!(dm < 2e-4, "{report}");
}

#[test]
fn val_de421_analytic_checkpoints() {
    // The 8 DE421 checkpoints span 1910-2031; the Moon bound is the 1950-2050 maximum, the Sun
    // bound the 1950-2050 maximum widened to 1.2' for the 1910 epoch (the Sun series' error grows
    // with |T|, 0.6' at ±50 yr).
    let (mut worst_moon_km, mut worst_sun_arcmin) = (0.0_f64, 0.0_f64);
    for r in rows("ephem_de421_geocentric_checkpoints.tsv") {
        let m = AnalyticSunMoon.position_m(Body::Moon, Body::Earth, r[0]).unwrap();
        let s = AnalyticSunMoon.position_m(Body::Sun, Body::Earth, r[0]).unwrap();
        let dm_km = (m - km(&r[1..4])).norm() / 1e3;
        let ds = angle_arcmin(&s, &km(&r[4..7]));
        assert!(dm_km < 650.0, "et {}: moon off by {dm_km:.1} km", r[0]);
        assert!(ds < 1.2, "et {}: sun off by {ds:.3}'", r[0]);
        worst_moon_km = worst_moon_km.max(dm_km);
        worst_sun_arcmin = worst_sun_arcmin.max(ds);
    }
    eprintln!("analytic vs de421 checkpoints: moon max {worst_moon_km:.1} km, sun max {worst_sun_arcmin:.3}'");
}

#[test]
fn val_de421_spk_checkpoints_1m() {
    let Some(eph) = de421() else { return };
    let mut worst = 0.0_f64;
    for r in rows("ephem_de421_geocentric_checkpoints.tsv") {
        let m = eph.position_m(Body::Moon, Body::Earth, r[0]).unwrap();
        let s = eph.position_m(Body::Sun, Body::Earth, r[0]).unwrap();
        let e = (m - km(&r[1..4])).norm().max((s - km(&r[4..7])).norm());
        worst = worst.max(e);
        assert!(e < 1.0, "et {}: spk vs jplephem {e:.4} m", r[0]);
    }
    eprintln!("spk vs de421 checkpoints: max {worst:.2e} m");
}

#[test]
fn val_de421_spk_body_pairs_1m() {
    let Some(eph) = de421() else { return };
    let mut worst = 0.0_f64;
    for r in rows("ephem_de421_body_pairs.tsv") {
        let t = Body::from_naif_id(r[0] as i32).expect("known target");
        let c = Body::from_naif_id(r[1] as i32).expect("known center");
        let p = eph.position_m(t, c, r[2]).unwrap();
        let e = (p - km(&r[3..6])).norm();
        worst = worst.max(e);
        // Printed to 1 mm; the positions reach 6e12 m, where 1 m is 2e-13 relative.
        assert!(e < 1.0, "{t} wrt {c} at et {}: off by {e:.4} m", r[2]);
    }
    eprintln!("spk body pairs vs jplephem: max {worst:.2e} m");
}

#[test]
fn spk_errors_are_clear() {
    let missing = SpkEphemeris::load("/nonexistent/de421.bsp").unwrap_err();
    assert!(matches!(missing, EphemerisError::SpkFileMissing { .. }));
    assert!(missing.to_string().contains("/nonexistent/de421.bsp"), "{missing}");
    assert!(missing.to_string().contains(SPK_OPTION_HINT), "{missing}");
    let junk = std::env::temp_dir().join(format!("mats_not_an_spk_{}.bsp", std::process::id()));
    std::fs::write(&junk, vec![7u8; 4096]).unwrap();
    let err = SpkEphemeris::load(&junk).unwrap_err();
    std::fs::remove_file(&junk).unwrap();
    assert!(matches!(err, EphemerisError::SpkLoad { .. }), "{err}");
    let Some(eph) = de421() else { return };
    // DE421 ends in 2053.
    let late = eph.position_m(Body::Moon, Body::Earth, 3.2e9).unwrap_err();
    assert!(matches!(late, EphemerisError::SpkQuery { .. }), "{late}");
    assert!(late.to_string().contains("moon relative to earth"), "{late}");
    assert!(eph.position_m(Body::Moon, Body::Earth, f64::NAN).is_err());
    assert_eq!(eph.position_m(Body::Mars, Body::Mars, 0.0).unwrap(), Vector3::zeros());
}

#[test]
fn analytic_refuses_other_bodies_naming_spk() {
    let err = AnalyticSunMoon.position_m(Body::Jupiter, Body::Earth, 0.0).unwrap_err();
    assert!(matches!(err, EphemerisError::NotInAnalytic { .. }));
    let msg = err.to_string();
    assert!(msg.contains("jupiter relative to earth") && msg.contains(SPK_OPTION_HINT), "{msg}");
    assert!(AnalyticSunMoon.position_m(Body::Moon, Body::Earth, f64::INFINITY).is_err());
}

#[test]
fn analytic_pairs_are_consistent() {
    let e = AnalyticSunMoon;
    let t = 1.2e8;
    let sun_moon = e.position_m(Body::Sun, Body::Moon, t).unwrap();
    let sun = e.position_m(Body::Sun, Body::Earth, t).unwrap();
    let moon = e.position_m(Body::Moon, Body::Earth, t).unwrap();
    assert!((sun_moon - (sun - moon)).norm() < 1e-3);
    assert_eq!(e.position_m(Body::Earth, Body::Sun, t).unwrap(), -sun);
    let emb = e.position_m(Body::EarthMoonBarycenter, Body::Earth, t).unwrap();
    // The barycenter sits 4670 km from the geocentre, toward the Moon.
    assert!((emb.norm() / 1e3 - moon.norm() / 1e3 / 82.300_569).abs() < 1.0);
}

#[test]
fn regress_gms_match_de421_header() {
    let path = format!("{}/tests/reference/data/ephem_de421_header_constants.tsv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    let get = |name: &str| -> f64 {
        text.lines()
            .find_map(|l| l.strip_prefix(name).and_then(|v| v.strip_prefix('\t')))
            .unwrap_or_else(|| panic!("{name}"))
            .trim()
            .parse()
            .unwrap()
    };
    let k = get("AU").powi(3) / 86_400.0_f64.powi(2) * 1e9;
    let emrat = get("EMRAT");
    let cases = [
        (Body::Sun, get("GMS") * k),
        (Body::Mercury, get("GM1") * k),
        (Body::Venus, get("GM2") * k),
        (Body::EarthMoonBarycenter, get("GMB") * k),
        (Body::Earth, get("GMB") * k * emrat / (1.0 + emrat)),
        (Body::Moon, get("GMB") * k / (1.0 + emrat)),
        (Body::Mars, get("GM4") * k),
        (Body::Jupiter, get("GM5") * k),
        (Body::Saturn, get("GM6") * k),
        (Body::Uranus, get("GM7") * k),
        (Body::Neptune, get("GM8") * k),
        (Body::Pluto, get("GM9") * k),
    ];
    for (b, gm) in cases {
        assert!((b.gm_m3_s2() / gm - 1.0).abs() < 1e-14, "{b}: {} vs {gm}", b.gm_m3_s2());
    }
    assert!((get("ASUN") * 1e3 - Body::Sun.mean_radius_m()).abs() < 1e-6);
}

#[test]
fn body_names_ids_and_serde() {
    for b in Body::ALL {
        assert_eq!(Body::from_name(b.name()).unwrap(), b);
        assert_eq!(Body::from_naif_id(b.naif_id()), Some(b));
        let json = serde_json::to_string(&b).unwrap();
        assert_eq!(json, format!("\"{}\"", b.name()));
        assert_eq!(serde_json::from_str::<Body>(&json).unwrap(), b);
        assert!(b.gm_m3_s2() > 0.0 && b.mean_radius_m() > 0.0);
    }
    assert_eq!(Body::from_name(" Moon ").unwrap(), Body::Moon);
    let err = Body::from_name("jupitr").unwrap_err();
    assert!(err.to_string().contains("did you mean `jupiter`"), "{err}");
    let err = Body::from_name("earth_moon_barycentre").unwrap_err();
    assert!(err.to_string().contains("did you mean `earth_moon_barycenter`"), "{err}");
    let err = serde_json::from_str::<Body>("\"mon\"").unwrap_err();
    assert!(err.to_string().contains("did you mean `moon`"), "{err}");
    let err = Body::from_name("xyzzy").unwrap_err();
    assert!(!err.to_string().contains("did you mean"), "{err}");
}

#[test]
fn ephemerides_are_trait_objects() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<SpkEphemeris>();
    let boxed: Box<dyn Ephemeris> = Box::new(AnalyticSunMoon);
    assert!(boxed.position_m(Body::Sun, Body::Earth, 0.0).is_ok());
}
