//! The targeting iterator and the extremum search against closed-form orbital mechanics:
//! point-mass gravity, no drag, a non-rotating Earth, so every goal has an exact answer from
//! the vis-viva and angular-momentum relations (Vallado, *Fundamentals of Astrodynamics and
//! Applications*, 4th ed., §1.4 and §2.2).

use mats::iterate::solve;

const MU: f64 = 3.986004418e14;
const RE: f64 = 6378137.0;
const ALT0_M: f64 = 300_000.0;

/// A coast of 600 s from 300 km altitude on the equator with a given inertial speed and
/// flight-path angle; `iterate` is appended.
fn deck(iterate: &str) -> String {
    format!(
        r#"
[mission]
name = "targeting"
epoch = "2000-01-01T12:00:00 TT"

[central_body]
mu_m3_s2 = 3.986004418e14
equatorial_radius_m = 6378137.0
flattening = 0.0
rotation_rate_rad_s = 0.0
greenwich_angle_deg = 0.0

[vehicle.sat]
mass_kg = 100.0
initial.geodetic = {{ lat_deg = 0.0, lon_deg = 0.0, alt_m = {ALT0_M:?}, speed_m_s = 7600.0, fpa_deg = 2.0, az_deg = 90.0, inertial = true }}

[phase.10]
gravity = {{ model = "point" }}
drag = false
rel_tol = 1e-13
abs_tol = 1e-9
duration_s = 600.0

{iterate}
"#
    )
}

fn solved(text: &str) -> mats::iterate::Solution {
    let mission = mats::deck::load_str(text, "targeting.toml", &[]).expect("deck loads");
    let s = solve(&mission, "targeting.toml", None).unwrap_or_else(|e| panic!("{e:#?}"));
    assert!(s.converged, "not converged:\n{}", s.report);
    s
}

/// One goal, one input: the speed at 300 km (fpa 0) that puts apoapsis at 1000 km altitude.
/// Closed form v = √(μ (2/r0 − 1/a)), a = (r0 + ra)/2. Goal tolerance 1 mm on the apoapsis;
/// the speed must agree to 1e-6 m/s (apoapsis moves ~3.5 km per m/s here).
#[test]
fn val_newton_speed_for_apoapsis_altitude() {
    let text = deck(
        r#"[iterate]
vary = [{ path = "vehicle.sat.initial.geodetic.speed_m_s", perturbation = 0.1 }]
goal = [{ var = "apo_alt_km", phase = 10, value = 1000.0, tol = 1e-6 }]
"#,
    )
    .replace("fpa_deg = 2.0", "fpa_deg = 0.0")
    .replace("speed_m_s = 7600.0", "speed_m_s = 7800.0");
    let s = solved(&text);
    let (r0, ra) = (RE + ALT0_M, RE + 1_000_000.0);
    let want = (MU * (2.0 / r0 - 2.0 / (r0 + ra))).sqrt();
    println!("apoapsis targeting: speed error {:.3e} m/s in {} trajectories", s.x[0] - want, s.trajectories);
    assert!((s.x[0] - want).abs() < 1e-6, "speed {} m/s, closed form {want} m/s\n{}", s.x[0], s.report);
    assert!(s.trajectories <= 12, "{} trajectories\n{}", s.trajectories, s.report);
}

/// The `[iterate]` table of the two-goal problem: speed and flight-path angle for a = 7200 km
/// and e = 0.1.
const SMA_ECC_ITERATE: &str = r#"[iterate]
vary = [
    { path = "vehicle.sat.initial.geodetic.speed_m_s", perturbation = 0.1, max_step = 200.0 },
    { path = "vehicle.sat.initial.geodetic.fpa_deg", perturbation = 0.01, min = -10.0, max = 10.0 },
]
goal = [
    { var = "sma_km", phase = 10, value = 7200.0, tol = 1e-7 },
    { var = "ecc", phase = 10, value = 0.1, tol = 1e-11 },
]
"#;

/// Closed form of the two-goal problem: v² = μ (2/r0 − 1/a), h = r0 v cos γ = √(μ a (1 − e²));
/// returns (speed m/s, flight-path angle deg).
fn sma_ecc_closed_form() -> (f64, f64) {
    let (r0, a, e) = (RE + ALT0_M, 7_200_000.0, 0.1);
    let v = (MU * (2.0 / r0 - 1.0 / a)).sqrt();
    (v, ((MU * a * (1.0 - e * e)).sqrt() / (r0 * v)).acos().to_degrees())
}

/// Two goals, two inputs across the same phase: speed and flight-path angle for a = 7200 km and
/// e = 0.1 (r0 lies between periapsis and apoapsis).
#[test]
fn val_newton_speed_and_fpa_for_sma_and_ecc() {
    let s = solved(&deck(SMA_ECC_ITERATE));
    let (v, gamma) = sma_ecc_closed_form();
    println!(
        "sma/ecc targeting: speed error {:.3e} m/s, fpa error {:.3e} deg in {} trajectories",
        s.x[0] - v,
        s.x[1] - gamma,
        s.trajectories
    );
    assert!((s.x[0] - v).abs() < 1e-5, "speed {} vs {v}\n{}", s.x[0], s.report);
    // Two solutions ±γ exist; the iteration starts at +2° and must find +γ.
    assert!((s.x[1] - gamma).abs() < 1e-7, "fpa {} vs {gamma}\n{}", s.x[1], s.report);
}

/// Extremum: at a speed below circular, the periapsis altitude is largest for a horizontal
/// velocity (γ = 0, the start point is then apoapsis, r_p = 2a − r0). Start at γ = 3°.
#[test]
fn val_extremum_periapsis_over_fpa() {
    let text = deck(
        r#"[iterate]
vary = [{ path = "vehicle.sat.initial.geodetic.fpa_deg", perturbation = 0.5, start = 3.0, max_step = 2.0 }]
extremum = { var = "peri_alt_km", phase = 10, sense = "max", tol = 1e-9 }
"#,
    )
    .replace("speed_m_s = 7600.0", "speed_m_s = 7500.0");
    let s = solved(&text);
    let r0 = RE + ALT0_M;
    let a = 1.0 / (2.0 / r0 - 7500.0f64.powi(2) / MU);
    let want_km = (2.0 * a - r0 - RE) / 1e3;
    println!(
        "extremum: fpa {:.3e} deg, periapsis error {:.3e} km in {} trajectories",
        s.x[0],
        s.values[0] - want_km,
        s.trajectories
    );
    assert!(s.x[0].abs() < 2e-3, "fpa {} deg, want 0\n{}", s.x[0], s.report);
    assert!((s.values[0] - want_km).abs() < 1e-6, "periapsis {} km vs {want_km}\n{}", s.values[0], s.report);
}

/// Bad iterator input is a clear error at load, with a suggestion for a mistyped variable.
#[test]
fn err_iterator_inputs_rejected_with_reason() {
    let cases = [
        (
            "[iterate]\nvary = [{ path = \"phase.10.duration_s\", perturbation = 1.0 }]\ngoal = [{ var = \"apo_alt\", phase = 10, value = 1.0, tol = 1.0 }]\n",
            "did you mean",
        ),
        (
            "[iterate]\nvary = [{ path = \"phase.10.duration_s\", perturbation = 1.0 }]\ngoal = [{ var = \"ecc\", phase = 99, value = 1.0, tol = 1.0 }]\n",
            "no phase 99",
        ),
        (
            "[iterate]\nvary = [{ path = \"phase.10.duration_s\", perturbation = 0.0 }]\ngoal = [{ var = \"ecc\", phase = 10, value = 1.0, tol = 1.0 }]\n",
            "must not be zero",
        ),
        (
            "[iterate]\nvary = [{ path = \"phase.10.duration_s\", perturbation = 1.0 }]\ngoal = [{ var = \"ecc\", phase = 10, value = 1.0, tol = 0.0 }]\n",
            "must be positive",
        ),
        ("[iterate]\nvary = [{ path = \"phase.10.duration_s\", perturbation = 1.0 }]\n", "needs [[iterate.goal]]"),
    ];
    for (section, want) in cases {
        let Err(e) = mats::deck::load_str(&deck(section), "targeting.toml", &[]) else {
            panic!("accepted:\n{section}")
        };
        let text = format!("{e:#}");
        assert!(text.contains(want), "`{text}` does not say `{want}`");
    }
    let no_value = deck(
        "[iterate]\nvary = [{ path = \"phase.10.step_s\", perturbation = 1.0 }]\ngoal = [{ var = \"ecc\", phase = 10, value = 1.0, tol = 1.0 }]\n",
    );
    let mission = mats::deck::load_str(&no_value, "targeting.toml", &[]).expect("loads");
    let err = solve(&mission, "targeting.toml", None).expect_err("no start value");
    assert!(err.to_string().contains("give `start`"), "{err}");
}

/// The shipped two-burn GEO deck converges within its trajectory budget and its converged
/// trajectory, flown again from the returned overrides, meets both goals (regression of the
/// deck: the goals are its own).
#[test]
fn regress_gto_to_geo_deck_converges() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/gto_to_geo_targeted.toml");
    let mission = mats::deck::load_file(&path, &[]).expect("deck loads");
    let s = solve(&mission, "gto_to_geo_targeted.toml", path.parent()).expect("iterates");
    assert!(s.converged, "{}", s.report);
    assert!(s.trajectories <= 30, "{} trajectories\n{}", s.trajectories, s.report);
    let flown = mats::deck::load_file(&path, &s.overrides).expect("deck loads");
    let mut sink = Quiet;
    let summary = mats::mission::run(&flown, &mut sink).expect("runs");
    let at = |phase: u32| summary.phase_ends.iter().rev().find(|e| e.phase == phase).expect("phase flown").d;
    let apogee_km = at(30).geo.alt_m / 1e3;
    let sma_km = at(40).el.sma_m / 1e3;
    assert!((apogee_km - 35786.0).abs() <= 0.01, "apogee {apogee_km} km");
    assert!((sma_km - 42164.137).abs() <= 0.01, "sma {sma_km} km");
}

struct Quiet;

impl mats::mission::Sink for Quiet {
    fn print_point(&mut self, _p: &mats::mission::run::PrintPoint) -> std::io::Result<()> {
        Ok(())
    }
    fn event(&mut self, _e: &mats::mission::PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

/// The paper's input partials: the sma/ecc problem solved once, then again with the first
/// partials matrix of that run given in the deck. The second run skips the first generation
/// of perturbed trajectories (two here) and meets the same closed form.
#[test]
fn val_newton_with_input_partials_skips_the_first_perturbations() {
    let first = solved(&deck(SMA_ECC_ITERATE));
    let p = &first.partials[0];
    let given = format!("partials = [{:?}, {:?}]\n", p[0], p[1]);
    let second = solved(&deck(&SMA_ECC_ITERATE.replace("vary = [", &format!("{given}vary = ["))));
    println!("input partials: {} trajectories instead of {}", second.trajectories, first.trajectories);
    assert!(second.trajectories + 2 <= first.trajectories, "{}\n{}", second.report, first.report);
    let (v, gamma) = sma_ecc_closed_form();
    assert!((second.x[0] - v).abs() < 1e-5 && (second.x[1] - gamma).abs() < 1e-7, "{:?}\n{}", second.x, second.report);
    // A partials matrix of the wrong shape is a deck error.
    let bad = deck(&SMA_ECC_ITERATE.replace("vary = [", "partials = [[1.0, 2.0]]\nvary = ["));
    let err = mats::deck::load_str(&bad, "targeting.toml", &[]).expect_err("wrong shape").to_string();
    assert!(err.contains("give 2 rows (goals) of 2 numbers (inputs)"), "{err}");
}
