//! Frame tests: identities here, validation against ERFA, CSPICE and DE421 reference files in
//! `tests/reference/data/` (generators beside them).

use hifitime::Epoch;
use nalgebra::{Matrix3, Vector3};

use super::*;
use crate::time::{parse_epoch, MJD_OFFSET_DAYS};

const ARCSEC: f64 = std::f64::consts::PI / (180.0 * 3600.0);

fn data(name: &str) -> Vec<Vec<f64>> {
    let path = format!("{}/tests/reference/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split('\t').map(|x| x.parse().unwrap()).collect())
        .collect()
}

fn mat(v: &[f64]) -> Matrix3<f64> {
    Matrix3::from_row_slice(&v[..9])
}

/// Rotation angle of R_a · R_bᵀ, rad.
fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    // atan2 of the antisymmetric and symmetric parts: accurate for small angles too.
    let d = a * b.transpose();
    let s = Vector3::new(d[(2, 1)] - d[(1, 2)], d[(0, 2)] - d[(2, 0)], d[(1, 0)] - d[(0, 1)]).norm() / 2.0;
    s.atan2((d.trace() - 1.0) / 2.0)
}

#[test]
fn val_erfa_pmat76() {
    for r in data("ephem_erfa_pmat76.tsv") {
        let m = precession::pmat76(MJD_OFFSET_DAYS, r[0]);
        let err = (m - mat(&r[1..])).abs().max();
        assert!(err < 1e-13, "mjd {}: pmat76 off by {err:e}", r[0]);
    }
}

#[test]
fn val_picante_spice_b1950_matrix() {
    // SPICE "B1950" (J2000 -> B1950 by IAU 1976 precession), from the Picante test of
    // InertialFrames.B1950 as quoted in shared/notes/environment.md §4.
    let spice = Matrix3::new(
        0.999_925_707_952_362_9,
        0.011_178_938_126_427_692,
        0.004_859_003_841_454_428_5,
        -0.011_178_938_137_770_135,
        0.999_937_513_349_988_7,
        -2.715_792_625_877_751e-5,
        -0.004_859_003_815_359_27,
        -2.716_259_471_424_704e-5,
        0.999_988_194_602_374_2,
    );
    let ours = B1950Realisation::Iau1976.j2000_to_b1950();
    let err = (ours - spice).abs().max();
    assert!(err < 1e-10, "iau1976 b1950 vs spice: {err:e}");
}

#[test]
fn val_fk4_matrix_differs_from_iau1976_by_equinox_correction() {
    // Murray's FK4 matrix followed by ERFA's pmat76(B1950) must be a pure rotation about Z of
    // 0.525" (the FK4 equinox correction at B1950, Fricke 1982): an independent check of the
    // transcribed FK4 matrix.
    let p_b1950 = data("ephem_erfa_pmat76.tsv")
        .into_iter()
        .find(|r| (r[0] - 33_281.923_459_05).abs() < 1e-9)
        .expect("pmat76 row at B1950");
    let fk4_to_iau76 = mat(&p_b1950[1..]) * precession::fk4_b1950_to_j2000();
    let z_angle = fk4_to_iau76[(0, 1)].atan2(fk4_to_iau76[(0, 0)]) / ARCSEC;
    let off_z = [fk4_to_iau76[(0, 2)], fk4_to_iau76[(1, 2)], fk4_to_iau76[(2, 0)], fk4_to_iau76[(2, 1)]];
    assert!((z_angle.abs() - 0.525).abs() < 0.001, "z rotation {z_angle}\"");
    assert!(off_z.iter().all(|x| x.abs() < 1e-9), "not about z: {off_z:?}");
    let rot = Rotation::new(
        FrameId::Inertial(InertialFrame::MeanOf1950),
        FrameId::Inertial(InertialFrame::J2000),
        precession::fk4_b1950_to_j2000(),
    );
    assert!(rot.is_ok(), "fk4 matrix not orthonormal: {rot:?}");
}

#[test]
fn val_erfa_gmst82() {
    for r in data("ephem_erfa_gmst82.tsv") {
        let g = gmst82_rad(r[0], r[1]);
        assert!((g - r[2]).abs() < 1e-12, "jd {}+{}: {g} vs {}", r[0], r[1], r[2]);
    }
    // The 1960s check value in the notes: 1.75297 rad at JD 2438761.5 UT1.
    assert!((gmst82_rad(2_438_761.5, 0.0) - 1.75297).abs() < 1e-5);
}

#[test]
fn conv_gmst82_rate_is_omega_gmst82() {
    let dt_days = 1000.0 / 86_400.0;
    let rate = (gmst82_rad(2_451_545.0, dt_days) - gmst82_rad(2_451_545.0, 0.0)) / 1000.0;
    assert!((rate / OMEGA_EARTH_GMST82_RAD_S - 1.0).abs() < 1e-11, "{rate}");
    assert!((OMEGA_EARTH_GMST82_RAD_S - 7.292_115_855_3e-5).abs() < 1e-14);
}

#[test]
fn val_erfa_greenwich_of_date_and_theta0() {
    let frames_76 = InertialFrames::new(B1950Realisation::Iau1976);
    for r in data("ephem_erfa_greenwich.tsv") {
        let text = format!("{:04}-{:02}-{:02}T{:02}:{:02}:{:06.3} UTC", r[0], r[1], r[2], r[3], r[4], r[5]);
        let t0 = parse_epoch(&text).unwrap();
        let frames = frames_76.with_greenwich_at(&t0, 0.0).unwrap();
        let g = frames.rotation(InertialFrame::J2000, InertialFrame::Greenwich).unwrap();
        let err = angle_between(g.matrix(), &mat(&r[6..15]));
        // ERFA goes through f64 Julian dates (~20 µs of time = 1.5e-9 rad).
        assert!(err < 5e-9, "{text}: greenwich off by {err:e} rad");
        let e = EarthRotation::from_gmst(&frames, InertialFrame::J2000, &t0, 0.0, OMEGA_EARTH_WGS84_RAD_S).unwrap();
        assert!((e.theta0_rad - r[15]).abs() < 5e-9, "{text}: theta0 j2000 {} vs {}", e.theta0_rad, r[15]);
        let e =
            EarthRotation::from_gmst(&frames, InertialFrame::MeanOf1950, &t0, 0.0, OMEGA_EARTH_WGS84_RAD_S).unwrap();
        assert!((e.theta0_rad - r[16]).abs() < 5e-9, "{text}: theta0 b1950 {} vs {}", e.theta0_rad, r[16]);
        let e = EarthRotation::from_gmst(&frames, InertialFrame::Greenwich, &t0, 0.0, OMEGA_EARTH_WGS84_RAD_S).unwrap();
        assert_eq!(e.theta0_rad, 0.0);
    }
}

#[test]
fn val_spice_iau_moon_rotation_and_rate() {
    let mut worst = (0.0_f64, 0.0_f64);
    for r in data("ephem_spice_iau_moon.tsv") {
        let o = MoonOrientation::at(r[0]);
        let ang = angle_between(o.j2000_to_moon_fixed().matrix(), &mat(&r[1..10]));
        let rate_err = (o.j2000_to_moon_fixed_rate() - mat(&r[10..19])).abs().max();
        worst = (worst.0.max(ang), worst.1.max(rate_err));
        // f64 resolution of W ≈ 4.8e5 deg at 1900 is ~1e-12 rad.
        assert!(ang < 5e-12, "et {}: moon frame off by {ang:e} rad", r[0]);
        // Rate elements are ~2.7e-6 1/s.
        assert!(rate_err < 1e-16, "et {}: moon frame rate off by {rate_err:e} 1/s", r[0]);
    }
    eprintln!("iau moon vs cspice: max angle {:.2e} rad, max rate error {:.2e} 1/s", worst.0, worst.1);
}

#[test]
fn val_de421_lunar_libration_at_de421_epoch() {
    // Independent of the IAU elements: DE421's integrated lunar principal-axis orientation at its
    // epoch JDEPOC = 2440400.5 TDB (header PHI, THT, PSI, rad: R_PA = R3(psi) R1(tht) R3(phi)) and
    // its angular velocity (OMEGAX/Y/Z, rad/day, PA axes). The IAU 2009 frame approximates the
    // mean-Earth frame, which differs from PA by a fixed ~104" for DE421 (0.3", 78.6", 67.9"
    // about x, y, z; Williams et al. 2008, DE421 lunar report), plus the IAU series error
    // (tens of "), so 150" catches transcription errors (one wrong term is worth 10-10000")
    // without pretending to more. The rate must agree to 0.1%.
    let path = format!("{}/tests/reference/data/ephem_de421_header_constants.tsv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let get = |name: &str| -> f64 {
        text.lines()
            .find_map(|l| l.strip_prefix(name).and_then(|v| v.strip_prefix('\t')))
            .unwrap_or_else(|| panic!("{name} missing"))
            .trim()
            .parse()
            .unwrap()
    };
    let tdb_s = (get("JDEPOC") - 2_451_545.0) * 86_400.0;
    let pa = r3(get("PSI")) * r1(get("THT")) * r3(get("PHI"));
    let o = MoonOrientation::at(tdb_s);
    let ang = angle_between(o.j2000_to_moon_fixed().matrix(), &pa) / ARCSEC;
    eprintln!("iau 2009 moon frame vs de421 pa at jdepoc: {ang:.1}\"");
    assert!(ang < 150.0, "iau moon frame {ang}\" from de421 pa");
    let w_pa = Vector3::new(get("OMEGAX"), get("OMEGAY"), get("OMEGAZ")) / 86_400.0;
    let w_ours = pa * o.angular_velocity_j2000_rad_s();
    let rel = (w_ours - w_pa).norm() / w_pa.norm();
    eprintln!("moon angular velocity vs de421: relative difference {rel:.2e}");
    assert!(rel < 1e-3, "moon angular velocity off by {rel:e}");
}

#[test]
fn conv_moon_rate_matches_finite_difference() {
    let t = 4.0e8;
    let h = 10.0;
    let fd = (*MoonOrientation::at(t + h).j2000_to_moon_fixed().matrix()
        - *MoonOrientation::at(t - h).j2000_to_moon_fixed().matrix())
        / (2.0 * h);
    let err = (fd - MoonOrientation::at(t).j2000_to_moon_fixed_rate()).abs().max();
    assert!(err < 1e-14, "{err:e}");
}

#[test]
fn rotation_chain_is_checked() {
    let frames = InertialFrames::default();
    let a = frames.rotation(InertialFrame::J2000, InertialFrame::MeanOf1950).unwrap();
    let b = frames.rotation(InertialFrame::MeanOf1950, InertialFrame::J2000).unwrap();
    let id = a.then(&b).unwrap();
    assert!((id.matrix() - Matrix3::identity()).abs().max() < 1e-15);
    assert_eq!(id.from(), FrameId::Inertial(InertialFrame::J2000));
    let err = a.then(&a).unwrap_err();
    assert!(matches!(err, FrameError::ChainMismatch { .. }));
    assert!(err.to_string().contains("mean_of_1950 is not j2000"), "{err}");
    let v = Vector3::new(1.0, 2.0, 3.0);
    assert!(a.apply_in(FrameId::Inertial(InertialFrame::MeanOf1950), &v).is_err());
    assert_eq!(a.apply_in(FrameId::Inertial(InertialFrame::J2000), &v).unwrap(), a.apply(&v));
    assert_eq!(a.inverse().matrix(), b.matrix());
    assert_eq!(frames.rotation(InertialFrame::J2000, InertialFrame::Greenwich), Err(FrameError::GreenwichUndefined));
    let bad = Rotation::new(FrameId::EarthFixed, FrameId::LocalNed, Matrix3::identity() * 1.01);
    assert!(matches!(bad, Err(FrameError::NotARotation { .. })));
}

#[test]
fn greenwich_frame_round_trips_through_b1950() {
    let t0 = parse_epoch("1968-12-21T12:51:00 UTC").unwrap();
    let frames = InertialFrames::default().with_greenwich_at(&t0, 0.0).unwrap();
    let g_b = frames.rotation(InertialFrame::Greenwich, InertialFrame::MeanOf1950).unwrap();
    let b_j = frames.rotation(InertialFrame::MeanOf1950, InertialFrame::J2000).unwrap();
    let j_g = frames.rotation(InertialFrame::J2000, InertialFrame::Greenwich).unwrap();
    let loop_ = g_b.then(&b_j).unwrap().then(&j_g).unwrap();
    assert!((loop_.matrix() - Matrix3::identity()).abs().max() < 1e-15);
    let given = InertialFrames::default().with_greenwich_from_j2000(&j_g).unwrap();
    assert_eq!(given.rotation(InertialFrame::J2000, InertialFrame::Greenwich).unwrap(), j_g);
    assert!(InertialFrames::default().with_greenwich_from_j2000(&g_b).is_err());
}

#[test]
fn earth_rotation_state_round_trip_and_rate() {
    let e = EarthRotation::new(InertialFrame::MeanOf1950, 1.234, OMEGA_EARTH_WGS84_RAD_S).unwrap();
    let r = Vector3::new(6.5e6, -1.2e6, 2.0e6);
    let v = Vector3::new(100.0, 7500.0, -300.0);
    let (rf, vf) = e.state_to_fixed(350.0, &r, &v);
    let (r2_, v2_) = e.state_to_inertial(350.0, &rf, &vf);
    assert!((r2_ - r).norm() < 1e-8 && (v2_ - v).norm() < 1e-11);
    // A point at rest on the Earth moves with ω × r inertially.
    let (ri, vi) = e.state_to_inertial(10.0, &Vector3::new(6.4e6, 0.0, 0.0), &Vector3::zeros());
    assert!((vi - e.omega_vector_rad_s().cross(&ri)).norm() < 1e-12);
    assert!((vi.norm() - 6.4e6 * OMEGA_EARTH_WGS84_RAD_S).abs() < 1e-9);
    let h = 0.1;
    let fd = (*e.inertial_to_fixed(100.0 + h).matrix() - *e.inertial_to_fixed(100.0 - h).matrix()) / (2.0 * h);
    assert!((fd - e.inertial_to_fixed_rate(100.0)).abs().max() < 1e-13);
    // At theta = 90 deg the inertial Y axis is the Greenwich meridian.
    let q = EarthRotation::new(InertialFrame::J2000, std::f64::consts::FRAC_PI_2, 0.0).unwrap();
    let x_f = q.inertial_to_fixed(0.0).apply(&Vector3::y());
    assert!((x_f - Vector3::x()).norm() < 1e-15);
    assert!(EarthRotation::new(InertialFrame::J2000, f64::NAN, 0.0).is_err());
}

#[test]
fn ned_axes_at_known_points() {
    // At (0, 0): N = +Z, E = +Y, D = -X.
    let r = ned_from_earth_fixed(0.0, 0.0);
    assert!((r.apply(&Vector3::z()) - Vector3::x()).norm() < 1e-15);
    assert!((r.apply(&Vector3::y()) - Vector3::y()).norm() < 1e-15);
    assert!((r.apply(&Vector3::x()) + Vector3::z()).norm() < 1e-15);
    // At the north pole, down is -Z; at lon 90 deg on the equator, east is -X.
    let p = ned_from_earth_fixed(std::f64::consts::FRAC_PI_2, 0.3);
    assert!((p.apply(&Vector3::z()) - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
    let q = ned_from_earth_fixed(0.0, std::f64::consts::FRAC_PI_2);
    assert!((q.apply(&-Vector3::x()) - Vector3::y()).norm() < 1e-15);
    // Proper rotation everywhere, and down is minus the geodetic normal.
    for (lat, lon) in [(0.7, -2.0), (-1.2, 3.0), (0.01, 0.5)] {
        let m = *ned_from_earth_fixed(lat, lon).matrix();
        assert!(Rotation::new(FrameId::EarthFixed, FrameId::LocalNed, m).is_ok());
        let up = Vector3::new(f64::cos(lat) * f64::cos(lon), f64::cos(lat) * f64::sin(lon), f64::sin(lat));
        assert!((m.transpose() * Vector3::z() + up).norm() < 1e-15);
    }
    let moon = ned_rotation(FrameId::MoonFixed, 0.1, 0.2);
    assert_eq!(moon.from(), FrameId::MoonFixed);
}

#[test]
fn serde_names_are_snake_case() {
    let names: Vec<String> = [InertialFrame::Greenwich, InertialFrame::MeanOf1950, InertialFrame::J2000]
        .iter()
        .map(|f| serde_json::to_string(f).unwrap())
        .collect();
    assert_eq!(names, ["\"greenwich\"", "\"mean_of_1950\"", "\"j2000\""]);
    let f: InertialFrame = serde_json::from_str("\"mean_of_1950\"").unwrap();
    assert_eq!(f, InertialFrame::MeanOf1950);
    assert_eq!(f.to_string(), "mean_of_1950");
    let r: B1950Realisation = serde_json::from_str("\"iau1976\"").unwrap();
    assert_eq!(r, B1950Realisation::Iau1976);
    assert_eq!(B1950Realisation::default(), B1950Realisation::Fk4);
}

#[test]
fn with_greenwich_refuses_utc_before_1960() {
    let t0: Epoch = parse_epoch("JD 2433282.5 TT").unwrap();
    let err = InertialFrames::default().with_greenwich_at(&t0, 0.0).unwrap_err();
    assert!(matches!(err, FrameError::Time(_)), "{err}");
}
