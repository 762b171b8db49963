//! Non-Earth central bodies: the Moon (point mass, and the DE421 triaxial field in the IAU 2009
//! lunar frame), a fixed-pole planet (Mars, zonal J2 about its tilted pole) and the Sun, each
//! against an independent reference with a stated tolerance:
//!
//! * Moon and Sun point mass: the Kepler closed form (Newton on Kepler's equation, written here).
//! * Triaxial Moon: the acceleration in J2000 axes against a finite-difference gradient of the
//!   potential written here in spherical-harmonic form (P20, P22), in the lunar frame CSPICE
//!   computes (`tests/reference/data/ephem_spice_iau_moon.tsv`, gen_ephem_moon_frame.py).
//! * J2 about a tilted pole: node and perigee rates against the first-order closed form.
//! * Bad central-body input: errors that name the problem.

use mats::body::{CentralBody, SpinAxes};
use mats::dynamics::CentralGravity;
use mats::env::ephemeris::Body;
use mats::env::gravity::MoonTriaxial;
use mats::mission::run::PrintPoint;
use mats::mission::{PhaseEventRecord, Sink};
use nalgebra::{Matrix3, Vector3};
use std::path::Path;

/// Keeps (t, r, v) of every print point.
#[derive(Default)]
struct Track(Vec<(f64, Vector3<f64>, Vector3<f64>)>);

impl Sink for Track {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        self.0.push((p.d.s.t_s, p.d.s.r_m, p.d.s.v_m_s));
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

fn run(deck: &str) -> Track {
    let m = mats::deck::load_str(deck, "test.toml", &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut track = Track::default();
    mats::mission::run(&m, &mut track).expect("the run succeeds");
    track
}

/// Position and velocity on a Kepler orbit (a m, e, angles rad, mean anomaly `m_rad`), in the
/// axes the elements refer to.
fn kepler(mu: f64, a: f64, e: f64, i: f64, raan: f64, argp: f64, m_rad: f64) -> (Vector3<f64>, Vector3<f64>) {
    let mut ea = m_rad;
    for _ in 0..50 {
        ea -= (ea - e * ea.sin() - m_rad) / (1.0 - e * ea.cos());
    }
    let (s, c) = ea.sin_cos();
    let b = a * (1.0 - e * e).sqrt();
    let edot = (mu / a.powi(3)).sqrt() / (1.0 - e * c);
    let r_pf = Vector3::new(a * (c - e), b * s, 0.0);
    let v_pf = Vector3::new(-a * s * edot, b * c * edot, 0.0);
    let rz = |t: f64| Matrix3::new(t.cos(), -t.sin(), 0.0, t.sin(), t.cos(), 0.0, 0.0, 0.0, 1.0);
    let rx = |t: f64| Matrix3::new(1.0, 0.0, 0.0, 0.0, t.cos(), -t.sin(), 0.0, t.sin(), t.cos());
    let q = rz(raan) * rx(i) * rz(argp);
    (q * r_pf, q * v_pf)
}

fn kepler_deck(body: &str, extra: &str, sma_km: f64, days: f64) -> String {
    format!(
        r#"
[mission]
name = "kepler"
epoch = "2024-01-10T00:00:00 TDB"
central_body = "{body}"
frame = "j2000"
{extra}
[vehicle.sat]
mass_kg = 100.0
[vehicle.sat.initial.keplerian]
sma_km = {sma_km}
ecc = 0.1
inc_deg = 30.0
raan_deg = 40.0
argp_deg = 60.0
ta_deg = 0.0
[phase.10]
integrator = "rkf78"
rel_tol = 1e-15
abs_tol = 1e-9
gravity = {{ model = "point" }}
print_interval_s = {step}
end = [{{ var = "t_s", op = "reach", value = {end} }}]
"#,
        step = days * 86400.0 / 4.0,
        end = days * 86400.0,
    )
}

fn check_kepler(body: Body, sma_m: f64, days: f64, tol_rel: f64) {
    let track = run(&kepler_deck(body.name(), "", sma_m / 1e3, days));
    let mu = body.gm_m3_s2();
    let n = (mu / sma_m.powi(3)).sqrt();
    let mut worst: f64 = 0.0;
    for (t, r, v) in &track.0 {
        let (r_ref, v_ref) = kepler(mu, sma_m, 0.1, 30f64.to_radians(), 40f64.to_radians(), 60f64.to_radians(), n * t);
        let err = (r - r_ref).norm() / r_ref.norm();
        let err_v = (v - v_ref).norm() / v_ref.norm();
        println!("{body} t = {t:>12.1} s: |dr|/r = {err:.2e}, |dv|/v = {err_v:.2e}");
        worst = worst.max(err).max(err_v);
    }
    assert_eq!(track.0.len(), 5, "print points at 0, ¼, ½, ¾, 1 of the run");
    assert!(worst < tol_rel, "{body}: worst relative error {worst:.2e} > {tol_rel:e}");
}

/// Moon-centred point mass: 2200 km × e 0.1 for one day (≈ 10 orbits) against Kepler;
/// rkf78 at rel_tol 1e-15 holds it to ≤ 1e-9 relative (2 mm; measured 4e-11, at rel_tol 1e-13
/// the truncation error alone is 1.5e-9).
#[test]
fn val_kepler_moon_point_mass() {
    check_kepler(Body::Moon, 2_200e3, 1.0, 1e-9);
}

/// Sun-centred point mass: a = 1 AU, e = 0.1, for one year against Kepler, ≤ 1e-9 relative
/// (150 m).
#[test]
fn val_kepler_sun_heliocentric() {
    check_kepler(Body::Sun, 149_597_870_700.0, 365.25, 1e-9);
}

/// The triaxial Moon potential in spherical-harmonic form, written independently of
/// `env::gravity::moon`: U2 = μR²/r³ [C20 P20(sin φ) + C22 P22(sin φ) cos 2λ], with
/// P20 = (3 sin²φ − 1)/2 and P22 = 3 cos²φ (unnormalised; Kaula 1966, eq. 1.31), in the lunar
/// body-fixed frame.
fn u2_moon(mu: f64, r_ref: f64, c20: f64, c22: f64, r_bf: &Vector3<f64>) -> f64 {
    let r = r_bf.norm();
    let sin_phi = r_bf.z / r;
    let cos2_phi = 1.0 - sin_phi * sin_phi;
    let lambda = r_bf.y.atan2(r_bf.x);
    mu * r_ref * r_ref / r.powi(3)
        * (c20 * (3.0 * sin_phi * sin_phi - 1.0) / 2.0 + c22 * 3.0 * cos2_phi * (2.0 * lambda).cos())
}

/// The central-gravity acceleration about the Moon, in J2000 axes, at the epochs CSPICE gives
/// the IAU_MOON frame for: (a − point mass) against a 4th-order central-difference gradient of
/// the potential above evaluated in the CSPICE frame, ≤ 1e-8 relative to the C20/C22 part.
/// The time offset (T = 0 one day before the CSPICE epoch) exercises the libration series.
#[test]
fn val_moon_triaxial_acceleration_in_spice_lunar_frame() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/data/ephem_spice_iau_moon.tsv");
    let text = std::fs::read_to_string(path).expect("reference data is checked in");
    let field = MoonTriaxial::de421();
    let (mu, r_ref) = (Body::Moon.gm_m3_s2(), 1_738e3);
    let gravity =
        CentralGravity::Field(Box::new(MoonTriaxial::new(mu, r_ref, field.c20(), field.c22()).expect("valid")));
    let positions =
        [Vector3::new(1.9e6, 0.3e6, -0.4e6), Vector3::new(-0.5e6, 1.2e6, 1.5e6), Vector3::new(0.2e6, -0.1e6, -2.4e6)];
    let mut worst: f64 = 0.0;
    let mut rows = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let v: Vec<f64> = line.split('\t').map(|x| x.parse().expect("numbers")).collect();
        let (et, m_spice) = (v[0], Matrix3::from_row_slice(&v[1..10]));
        let dt = 86_400.0;
        let body = CentralBody::solar_system(Body::Moon, et - dt, &Matrix3::identity()).expect("a body");
        assert!(matches!(body.rotation.axes, SpinAxes::Moon { .. }));
        for r in &positions {
            let a = gravity.acceleration(dt, r, &body) + r * (mu / r.norm().powi(3));
            let u = |p: &Vector3<f64>| u2_moon(mu, r_ref, field.c20(), field.c22(), &(m_spice * p));
            let h = 10.0;
            let grad = Vector3::from_fn(|k, _| {
                let e = Vector3::ith(k, h);
                (-u(&(r + 2.0 * e)) + 8.0 * u(&(r + e)) - 8.0 * u(&(r - e)) + u(&(r - 2.0 * e))) / (12.0 * h)
            });
            let err = (a - grad).norm() / grad.norm();
            worst = worst.max(err);
        }
        rows += 1;
    }
    println!("triaxial moon vs FD of the SH potential in the CSPICE frame: {rows} epochs, worst {worst:.2e}");
    assert!(rows >= 8, "reference rows read: {rows}");
    assert!(worst < 1e-8, "worst relative error {worst:.2e}");
}

/// Osculating elements (a, e, i, Ω, ω) of (r, v) in the axes of `r`.
fn elements(mu: f64, r: &Vector3<f64>, v: &Vector3<f64>) -> [f64; 5] {
    let h = r.cross(v);
    let node = Vector3::z().cross(&h);
    let e_vec = v.cross(&h) / mu - r / r.norm();
    let a = 1.0 / (2.0 / r.norm() - v.norm_squared() / mu);
    let i = (h.z / h.norm()).acos();
    let raan = node.y.atan2(node.x);
    let argp = (node.cross(&e_vec).dot(&h) / h.norm()).atan2(node.dot(&e_vec));
    [a, e_vec.norm(), i, raan, argp]
}

/// Least-squares slope of `y` (unwrapped) against `t`.
fn slope(t: &[f64], y: &[f64]) -> f64 {
    let mut unwrapped: Vec<f64> = Vec::with_capacity(y.len());
    let mut offset: f64 = 0.0;
    for (k, &v) in y.iter().enumerate() {
        if k > 0 {
            let d = v + offset - unwrapped[k - 1];
            offset -= (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        }
        unwrapped.push(v + offset);
    }
    let n = t.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / n, unwrapped.iter().sum::<f64>() / n);
    let sxy: f64 = t.iter().zip(&unwrapped).map(|(a, b)| (a - mt) * (b - my)).sum();
    let sxx: f64 = t.iter().map(|a| (a - mt) * (a - mt)).sum();
    sxy / sxx
}

/// J2 about Mars's IAU pole (tilted 37° from the J2000 z axis, so the zonal field is evaluated
/// in body-fixed axes): the node and perigee rates measured in the Mars equatorial frame
/// (least-squares slopes over 20 days, ≈ 80 orbits) against the first-order closed form
/// dΩ/dt = −3/2 n J2 (R/p)² cos i, dω/dt = 3/4 n J2 (R/p)² (5 cos² i − 1) with the mean a, e, i
/// (Vallado, *Fundamentals of Astrodynamics*, 4th ed., eqs. 9-41 and 9-42), ≤ 1e-3 relative:
/// the neglected second-order terms are ~ J2 (R/p)² ≈ 3e-4.
#[test]
fn val_j2_secular_rates_about_a_tilted_pole() {
    let (j2, mu, r_eq) = (1.96e-3, Body::Mars.gm_m3_s2(), 3_396_190.0);
    let (rp, e0, inc) = (7_200e3, 0.1, 50.0_f64);
    let speed = (mu * (1.0 + e0) / rp).sqrt();
    let deck = format!(
        r#"
[mission]
name = "mars_j2"
epoch = "2024-01-10T00:00:00 TDB"
central_body = "mars"
[vehicle.sat]
mass_kg = 100.0
[vehicle.sat.initial.geodetic]
lat_deg = 0.0
lon_deg = 0.0
alt_m = {alt}
speed_m_s = {speed}
fpa_deg = 0.0
az_deg = {az}
inertial = true
[phase.10]
integrator = "rkf78"
rel_tol = 1e-12
gravity = {{ model = "zonal", j2 = {j2} }}
print_interval_s = 600.0
end = [{{ var = "t_s", op = "reach", value = 1728000.0 }}]
"#,
        alt = rp - r_eq,
        az = 90.0 - inc,
    );
    let track = run(&deck);
    let m = mats::deck::load_str(&deck, "t.toml", &[]).expect("valid");
    let SpinAxes::FixedPole { frame_to_equator } = m.body.rotation.axes else { panic!("mars has a fixed pole") };
    let els: Vec<[f64; 5]> =
        track.0.iter().map(|(_, r, v)| elements(mu, &(frame_to_equator * r), &(frame_to_equator * v))).collect();
    let t: Vec<f64> = track.0.iter().map(|x| x.0).collect();
    let mean = |k: usize| els.iter().map(|e| e[k]).sum::<f64>() / els.len() as f64;
    let (a, e, i) = (mean(0), mean(1), mean(2));
    assert!((i.to_degrees() - inc).abs() < 0.05, "inclination to the Mars equator {} deg", i.to_degrees());
    let n = (mu / a.powi(3)).sqrt();
    let k = n * j2 * (r_eq / (a * (1.0 - e * e))).powi(2);
    let (raan_dot, argp_dot) = (-1.5 * k * i.cos(), 0.75 * k * (5.0 * i.cos().powi(2) - 1.0));
    let raan_meas = slope(&t, &els.iter().map(|e| e[3]).collect::<Vec<_>>());
    let argp_meas = slope(&t, &els.iter().map(|e| e[4]).collect::<Vec<_>>());
    let (err_raan, err_argp) = ((raan_meas / raan_dot - 1.0).abs(), (argp_meas / argp_dot - 1.0).abs());
    println!("dΩ/dt measured {raan_meas:.6e} vs closed form {raan_dot:.6e} rad/s: rel {err_raan:.2e}");
    println!("dω/dt measured {argp_meas:.6e} vs closed form {argp_dot:.6e} rad/s: rel {err_argp:.2e}");
    assert!(err_raan < 1e-3 && err_argp < 1e-3);
}

/// The lunar_orbit deck flies its 3 days about the Moon and stays a low orbit (regression of
/// this build: perilune and apolune altitudes within 97–103 km, the C20/C22 and Earth tide
/// moving them by a few km).
#[test]
fn regress_lunar_orbit_deck_stays_low() {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/lunar_orbit.toml");
    let m = mats::deck::load_file(&deck, &[]).expect("the deck loads");
    assert_eq!(m.body.id, Body::Moon);
    let mut track = Track::default();
    let summary = mats::mission::run(&m, &mut track).expect("runs");
    assert_eq!(summary.finals[0].1.t_s, 259_200.0, "no impact in 3 days");
    let alts: Vec<f64> = track.0.iter().map(|(_, r, _)| (r.norm() - 1_737_400.0) / 1e3).collect();
    let (lo, hi) = alts.iter().fold((f64::MAX, f64::MIN), |(l, h), &a| (l.min(a), h.max(a)));
    println!("lunar_orbit altitude range over 3 days: {lo:.3}–{hi:.3} km");
    assert!(lo > 97.0 && hi < 103.0, "altitude range {lo}–{hi} km");
    match std::env::var("MATS_DE421") {
        Ok(path) if Path::new(&path).exists() => {
            let m = mats::deck::load_file(&deck, &[format!("ephemeris.spk={path:?}")]).expect("the deck loads");
            let de421 = mats::mission::run(&m, &mut Track::default()).expect("runs with DE421");
            let (a, b) = (Vector3::from(summary.finals[0].1.r_m), Vector3::from(de421.finals[0].1.r_m));
            println!("final position, analytic Earth/Sun − DE421: {:.3} m", (a - b).norm());
            // The Earth's tide on a 100 km orbit is ~3e-5 m/s²; the analytic Moon is ≲ 500 km
            // off, so its tide differs by ≲ 0.4 %: metres after 3 days, not kilometres.
            assert!((a - b).norm() < 1_000.0, "analytic vs DE421 final positions {} m apart", (a - b).norm());
        }
        _ => println!("skipping the DE421 run: set MATS_DE421 to de421.bsp (PyPI skyfield-data)"),
    }
}

/// A uniformly rotating triaxial body (Mars's IAU rotation with a strongly triaxial degree-2
/// field, C22 = 1e-3), no other force: the Jacobi integral
/// J = ½|v|² − U(r_bf) − ω·(r × v) of the rotating field is conserved. Integrated here with a
/// classical RK4 at 5 s over one day; J must hold to ≤ 1e-10 relative (measured 1e-12). This
/// checks that the field turns with the body about its tilted pole: with the field frozen in
/// inertial axes (evaluated at t = 0 throughout) J changes by 9e-3.
#[test]
fn val_jacobi_integral_of_a_rotating_triaxial_body() {
    use mats::env::gravity::GravityField;
    let body = CentralBody::solar_system(Body::Mars, 7.5e8, &Matrix3::identity()).expect("a body");
    let field = MoonTriaxial::new(body.mu_m3_s2, 3_396e3, -2e-3, 1e-3).expect("valid");
    let gravity = CentralGravity::Field(Box::new(field));
    let omega = body.rotation.omega_rad_s();
    let jacobi = |t: f64, r: &Vector3<f64>, v: &Vector3<f64>| {
        0.5 * v.norm_squared() - field.potential(&body.rotation.to_body_fixed(t, r)) - omega.dot(&r.cross(v))
    };
    let f = |t: f64, y: &[Vector3<f64>; 2]| [y[1], gravity.acceleration(t, &y[0], &body)];
    let pole = body.pole_frame(0.0);
    let r0 = pole.cross(&Vector3::x()).normalize() * 4_500e3;
    let v0 = (pole * 0.6 + r0.cross(&pole).normalize() * 0.8) * (body.mu_m3_s2 / r0.norm()).sqrt();
    let (mut t, mut y, dt) = (0.0, [r0, v0], 5.0);
    let j0 = jacobi(t, &y[0], &y[1]);
    let mut worst: f64 = 0.0;
    while t < 86_400.0 {
        let add = |y: &[Vector3<f64>; 2], k: &[Vector3<f64>; 2], h: f64| [y[0] + k[0] * h, y[1] + k[1] * h];
        let k1 = f(t, &y);
        let k2 = f(t + dt / 2.0, &add(&y, &k1, dt / 2.0));
        let k3 = f(t + dt / 2.0, &add(&y, &k2, dt / 2.0));
        let k4 = f(t + dt, &add(&y, &k3, dt));
        for i in 0..2 {
            y[i] += (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (dt / 6.0);
        }
        t += dt;
        worst = worst.max(((jacobi(t, &y[0], &y[1]) - j0) / j0).abs());
    }
    println!("Jacobi integral over one day: worst relative change {worst:.2e}");
    assert!(worst < 1e-10, "Jacobi integral changed by {worst:.2e} relative");
}

/// Central-body mistakes are deck errors that say what is wrong.
#[test]
fn bad_central_body_input_is_a_clear_error() {
    let err = |body: &str, phase_extra: &str| {
        let deck = kepler_deck(body, "", 2_000.0, 0.1).replace("gravity = { model = \"point\" }", phase_extra);
        mats::deck::load_str(&deck, "bad.toml", &[]).expect_err("must be rejected").to_string()
    };
    let e = err("mon", "gravity = { model = \"point\" }");
    assert!(e.contains("unknown body `mon`") && e.contains("did you mean `moon`"), "{e}");
    let e = err("earth", "gravity = { model = \"moon_triaxial\" }");
    assert!(e.contains("needs mission.central_body = \"moon\""), "{e}");
    let e = err("moon", "gravity = { model = \"point\" }\nthird_bodies = [\"moon\"]");
    assert!(e.contains("the central body (moon) cannot also be a third body"), "{e}");
    let e = err("moon", "gravity = { model = \"harmonics\", field = \"egm96\" }");
    assert!(e.contains("embedded fields are earth fields"), "{e}");
    let e = err("mars", "gravity = { model = \"zonal\" }");
    assert!(e.contains("zonal gravity about mars needs `j2`"), "{e}");
    let e = err("earth_moon_barycenter", "gravity = { model = \"point\" }");
    assert!(e.contains("cannot be the central body"), "{e}");
    // Mars third bodies need a kernel: reported before the first step.
    let deck =
        kepler_deck("mars", "", 4_000.0, 0.1).replace("gravity = { model = \"point\" }", "third_bodies = [\"sun\"]");
    let m = mats::deck::load_str(&deck, "mars.toml", &[]).expect("valid deck");
    let e = mats::mission::run(&m, &mut Track::default()).expect_err("no kernel");
    let chain = std::iter::successors(Some(&e as &dyn std::error::Error), |e| e.source())
        .map(|e| e.to_string())
        .collect::<Vec<_>>()
        .join(": ");
    assert!(chain.contains("needs a jpl spk kernel"), "{chain}");
}
