//! Tests against the NESC reference files (found through [`data_dir`]); a missing folder fails
//! with a message naming `MATS_NESC_DIR`.

use std::f64::consts::PI;
use std::path::PathBuf;

use nalgebra::{Matrix3, Vector3};

use super::cases::{self, Aero, Planet, Wind};
use super::*;
use crate::constants::M_PER_FT;
use crate::dynamics::rigid_body as rb;

fn dir() -> PathBuf {
    let d = data_dir();
    assert!(d.is_dir(), "NESC reference folder {} not found: set {DATA_DIR_ENV}", d.display());
    d
}

fn runs(case: u8) -> Vec<SimRun> {
    load_case_runs(&dir(), case).unwrap_or_else(|e| panic!("case {case}: {e}"))
}

fn sim(runs: &[SimRun], k: u8) -> &SimRun {
    runs.iter().find(|r| r.sim() == k).unwrap_or_else(|| panic!("no sim {k:02}"))
}

fn col<'a>(r: &'a SimRun, header: &str) -> &'a [f64] {
    r.column(header).unwrap_or_else(|| panic!("sim {:02} has no column {header}", r.sim()))
}

/// Tolerance for unit round trips (ref → SI → ref), reference units.
fn roundoff() -> Tolerances {
    Quantity::ALL.iter().fold(Tolerances::default(), |t, &q| t.with(q, 1e-9))
}

#[test]
fn conv_parse_by_header_and_errors() {
    let p = std::path::Path::new("Atmos_09_sim_01.csv");
    let r = SimRun::parse("time,b_ft,a_deg\n0.0,1.5,-2E1\n\n0.1,2.5,3.0\n", 9, 1, p).unwrap();
    assert_eq!(r.column("a_deg"), Some(&[-20.0, 3.0][..]));
    assert_eq!(r.time_s(), &[0.0, 0.1]);
    let e = SimRun::parse("time,a\n0.0,1.0\n0.1,x\n", 9, 1, p).unwrap_err();
    assert!(e.to_string().contains("line 3, column `a`: cannot read `x`"), "{e}");
    let e = SimRun::parse("time,a\n0.0,1.0\n0.1\n", 9, 1, p).unwrap_err();
    assert!(matches!(e, NescError::RaggedRow { line: 3, expected: 2, found: 1, .. }), "{e}");
    let e = SimRun::parse("time,a\n0.1,1.0\n0.1,2.0\n", 9, 1, p).unwrap_err();
    assert!(matches!(e, NescError::TimeNotIncreasing { index: 1, .. }), "{e}");
    assert!(matches!(SimRun::parse("a,b\n1,2\n", 9, 1, p), Err(NescError::NoTimeColumn { .. })));
    assert!(matches!(load_case_runs(&dir(), 9), Err(NescError::UnknownCase { case: 9 })));
    let e = load_case_runs(std::path::Path::new("/nonexistent/nesc"), 1).unwrap_err();
    assert!(e.to_string().contains(DATA_DIR_ENV), "{e}");
}

#[test]
fn val_envelope_contains_each_participating_sim() {
    for case in 1..=8 {
        let runs = runs(case);
        let env = Envelope::from_runs(&runs).unwrap();
        assert_eq!(env.grid_t_s().len(), 301, "case {case}: grid 0, 0.1, …, 30 s");
        assert!((env.grid_t_s()[300] - 30.0).abs() < 1e-9);
        let mut edge = [f64::NEG_INFINITY; 12];
        for r in &runs {
            let cmp = compare(&env, &Candidate::from_reference_run(r).unwrap(), &roundoff());
            for c in &cmp.columns {
                let has = r.quantity(c.quantity).is_some();
                let expect = if has { ColumnStatus::Pass } else { ColumnStatus::NotProvided };
                assert_eq!(c.status, expect, "case {case} sim {:02} {}: {c:?}", r.sim(), c.quantity.header());
                if let Some(w) = c.worst {
                    edge[c.quantity.index()] = edge[c.quantity.index()].max(w.excursion);
                }
            }
        }
        // The envelope is tight: some sim reaches its edge (excursion 0, up to round-off).
        for c in env.columns() {
            let e = edge[c.quantity.index()];
            assert!(e > -1e-9, "case {case} {}: no sim touches the envelope (best {e:.3e})", c.quantity.header());
        }
    }
}

/// Brute-force envelope from the raw rows (every file has its k-th row at t = 0.1 k s).
fn brute_hi_lo(runs: &[SimRun], header: &str) -> (Vec<f64>, Vec<f64>) {
    let with: Vec<&SimRun> = runs.iter().filter(|r| r.column(header).is_some()).collect();
    let n = with[0].time_s().len();
    let mut hi = vec![f64::NEG_INFINITY; n];
    let mut lo = vec![f64::INFINITY; n];
    for r in with {
        for (k, (&t, &v)) in r.time_s().iter().zip(col(r, header)).enumerate() {
            assert!((t - 0.1 * k as f64).abs() < 1e-9, "sim {:02} row {k} at {t} s", r.sim());
            hi[k] = hi[k].max(v);
            lo[k] = lo[k].min(v);
        }
    }
    (hi, lo)
}

#[test]
fn val_shifted_sim_falls_outside_with_right_statistics() {
    // Case 06, sim 04 with altitude + 5 ft at every time.
    let r6 = runs(6);
    let env = Envelope::from_runs(&r6).unwrap();
    let base = Candidate::from_reference_run(sim(&r6, 4)).unwrap();
    let alt: Vec<f64> = base.values(Quantity::Altitude).unwrap().iter().map(|a| a + 5.0 * M_PER_FT).collect();
    let cmp = compare(&env, &base.clone().with(Quantity::Altitude, alt).unwrap(), &Tolerances::default());
    let (hi, _) = brute_hi_lo(&r6, "altitudeMsl_ft");
    let x = col(sim(&r6, 4), "altitudeMsl_ft");
    let (k_max, e_max) =
        (0..hi.len())
            .map(|k| (k, x[k] + 5.0 - hi[k]))
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    let c = cmp.column(Quantity::Altitude).unwrap();
    let w = c.worst.unwrap();
    assert_eq!(c.status, ColumnStatus::Fail);
    assert_eq!(c.n_outside, 301, "5 ft exceeds width + tolerance (≤ 1.0 ft) everywhere");
    assert!(
        (w.excursion - e_max).abs() < 1e-9 && (w.t_s - 0.1 * k_max as f64).abs() < 1e-9,
        "worst {w:?}, brute force {e_max} ft at {} s",
        0.1 * k_max as f64
    );
    assert!((w.hi - hi[k_max]).abs() < 1e-9);
    assert!(cmp.columns.iter().filter(|c| c.quantity != Quantity::Altitude).all(|c| c.status == ColumnStatus::Pass));
    assert!(!cmp.passed());
    let text = report(&[cmp]);
    assert!(
        text.contains("altitudeMsl_ft") && text.contains("FAIL") && text.contains("case 06: FAIL (11 of 12"),
        "{text}"
    );

    // Case 02, sim 04 pitch rate + 0.01 deg/s from t = 10 s: outside where x + 0.01 > hi + tol.
    let r2 = runs(2);
    let env = Envelope::from_runs(&r2).unwrap();
    let base = Candidate::from_reference_run(sim(&r2, 4)).unwrap();
    let shift = |t: f64| if t >= 10.0 - 1e-9 { 0.01_f64 } else { 0.0 };
    let q: Vec<f64> = base
        .t_s()
        .iter()
        .zip(base.values(Quantity::PitchRate).unwrap())
        .map(|(&t, &v)| v + shift(t).to_radians())
        .collect();
    let cmp = compare(&env, &base.clone().with(Quantity::PitchRate, q).unwrap(), &Tolerances::default());
    let (hi, _) = brute_hi_lo(&r2, "bodyAngularRateWrtEi_deg_s_Pitch");
    let x = col(sim(&r2, 4), "bodyAngularRateWrtEi_deg_s_Pitch");
    let expected = (0..hi.len()).filter(|&k| x[k] + shift(0.1 * k as f64) - hi[k] > 1e-3).count();
    let c = cmp.column(Quantity::PitchRate).unwrap();
    assert!(expected > 150 && expected <= 201, "expected count {expected}");
    assert_eq!(c.n_outside, expected);
    assert!(c.worst.unwrap().t_s >= 10.0 - 1e-9);
}

#[test]
fn val_wrapped_angles_compare_modulo_360() {
    let runs = runs(2);
    let env = Envelope::from_runs(&runs).unwrap();
    let yaw = env.column(Quantity::Yaw).unwrap();
    assert!(yaw.hi.iter().zip(&yaw.lo).all(|(h, l)| h - l < 10.0), "yaw envelope unwrapped across ±180°");
    let base = Candidate::from_reference_run(sim(&runs, 1)).unwrap();
    let turned: Vec<f64> = base.values(Quantity::Yaw).unwrap().iter().map(|y| y + 2.0 * PI).collect();
    let cmp = compare(&env, &base.with(Quantity::Yaw, turned).unwrap(), &roundoff());
    assert!(cmp.passed(), "{}", report(&[cmp]));
}

#[test]
fn conv_candidate_interpolation_off_grid() {
    // A cubic sampled off the grid is reproduced exactly by the 4-point interpolation, and a
    // wrapping angle is interpolated across ±180° without a jump.
    let f = |t: f64| 9144.0 - 4.9 * t * t + 0.01 * t * t * t;
    let t: Vec<f64> = (0..=130).map(|k| 0.2317 * k as f64 - 0.05).collect();
    let y: Vec<f64> = t.iter().map(|&t| f(t)).collect();
    let worst = (0..=300)
        .map(|k| 0.1 * k as f64)
        .map(|tq| (super::compare::eval_at(&t, &y, tq, None) - f(tq)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "cubic interpolation error {worst:.2e} m");
    let yaw = [3.0, 3.1, -3.1, -3.0];
    let mid = super::compare::eval_at(&[0.0, 1.0, 2.0, 3.0], &yaw, 1.5, Some(2.0 * PI));
    assert!((mid.rem_euclid(2.0 * PI) - PI).abs() < 0.01, "across the wrap: {mid}");

    let env = Envelope::from_runs(&runs(1)).unwrap();
    let cand = Candidate::new(t.clone()).unwrap().with(Quantity::Altitude, y).unwrap();
    let cmp = compare(&env, &cand, &Tolerances::default());
    let c = cmp.column(Quantity::Altitude).unwrap();
    assert_eq!((c.n_points, cmp.n_uncovered), (301, 0));
    assert_eq!(cmp.column(Quantity::Pitch).unwrap().status, ColumnStatus::NotProvided);
    let short = Candidate::new(vec![0.0, 10.0]).unwrap();
    let cmp = compare(&env, &short, &Tolerances::default());
    assert_eq!(cmp.n_uncovered, 200);
    assert!(!cmp.passed());
    let e = Candidate::new(vec![0.0, 1.0]).unwrap().with(Quantity::Pitch, vec![0.0]).unwrap_err();
    assert!(matches!(e, NescError::LengthMismatch { expected: 2, found: 1, .. }), "{e}");
    let e = Candidate::new(vec![0.0, f64::NAN]).unwrap_err();
    assert!(matches!(e, NescError::NotFinite { index: 1, .. }), "{e}");
}

/// Local gravity magnitude at the equator (ft/s²) for the case's planet, at radius r (m).
fn gravity_equator_ft_s2(planet: Planet, r_m: f64) -> f64 {
    let g = match planet {
        Planet::Sphere { .. } => cases::GM_M3_S2 / (r_m * r_m),
        Planet::Wgs84J2 => cases::GM_M3_S2 / (r_m * r_m) * (1.0 + 1.5 * cases::J2 * (cases::WGS84_A_M / r_m).powi(2)),
    };
    g / M_PER_FT
}

#[test]
fn val_case_setup_matches_reference_t0() {
    for setup in &cases::CASES {
        let runs = runs(setup.number);
        let r = sim(&runs, 4);
        let at0 = |h: &str| col(r, h)[0];
        let n = setup.number;
        assert!((at0("altitudeMsl_ft") - cases::INITIAL_ALT_M / M_PER_FT).abs() < 1e-9, "case {n} altitude");
        for h in ["latitude_deg", "longitude_deg", "feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z"] {
            assert!(at0(h).abs() < 1e-12, "case {n} {h} = {}", at0(h));
        }
        for h in ["eulerAngle_deg_Yaw", "eulerAngle_deg_Pitch", "eulerAngle_deg_Roll"] {
            assert!(at0(h).abs() < 1e-12, "case {n} {h} = {}", at0(h));
        }
        for (i, axis) in ["Roll", "Pitch", "Yaw"].iter().enumerate() {
            let v = at0(&format!("bodyAngularRateWrtEi_deg_s_{axis}"));
            assert!((v - setup.omega_body_wrt_inertial_deg_s[i]).abs() < 1e-12, "case {n} {axis} rate {v} deg/s");
        }
        let (radius_m, omega) = match setup.planet {
            Planet::Sphere { rotating } => {
                (cases::SPHERE_EARTH_RADIUS_M, if rotating { cases::OMEGA_EARTH_RAD_S } else { 0.0 })
            }
            Planet::Wgs84J2 => (cases::WGS84_A_M, cases::OMEGA_EARTH_RAD_S),
        };
        let r0_m = radius_m + cases::INITIAL_ALT_M;
        let x0 = at0("eiPosition_ft_X");
        assert!((x0 - r0_m / M_PER_FT).abs() < 1e-4, "case {n}: r0 = {x0} ft vs {} ft", r0_m / M_PER_FT);
        let vy = at0("eiVelocity_ft_s_Y");
        assert!((vy - omega * r0_m / M_PER_FT).abs() < 1e-6, "case {n}: inertial east velocity {vy} ft/s");
        let g = at0("localGravity_ft_s2");
        let g_model = gravity_equator_ft_s2(setup.planet, r0_m);
        assert!((g / g_model - 1.0).abs() < 1e-10, "case {n}: local gravity {g} vs {g_model} ft/s²");
        assert_eq!(col(r, "time").len(), (cases::DURATION_S / cases::REFERENCE_STEP_S) as usize + 1);
    }
}

#[test]
fn val_case_setup_aero_and_wind_match_sim04() {
    let ft2 = M_PER_FT * M_PER_FT;
    for setup in &cases::CASES {
        let runs = runs(setup.number);
        let r = sim(&runs, 4);
        let (qbar, rho) = (col(r, "dynamicPressure_lbf_ft2"), col(r, "airDensity_slug_ft3"));
        let (h, ve, vn, vd) = (
            col(r, "altitudeMsl_ft"),
            col(r, "feVelocity_ft_s_Y"),
            col(r, "feVelocity_ft_s_X"),
            col(r, "feVelocity_ft_s_Z"),
        );
        let f: Vec<[f64; 3]> =
            (0..qbar.len()).map(|k| ["X", "Y", "Z"].map(|a| col(r, &format!("aero_bodyForce_lbf_{a}"))[k])).collect();
        let m: Vec<[f64; 3]> = (0..qbar.len())
            .map(|k| ["L", "M", "N"].map(|a| col(r, &format!("aero_bodyMoment_ftlbf_{a}"))[k]))
            .collect();
        let (mut worst_f, mut worst_m, mut worst_v) = (0.0f64, 0.0f64, 0.0f64);
        for k in 1..qbar.len() {
            let v = (2.0 * qbar[k] / rho[k]).sqrt();
            let wind_e = match setup.wind {
                Wind::Calm => 0.0,
                Wind::Steady { ned_m_s } => ned_m_s[1] / M_PER_FT,
                Wind::ShearEast { east_at_zero_m_s, gradient_per_s } => {
                    east_at_zero_m_s / M_PER_FT + gradient_per_s * h[k]
                }
            };
            let v_air = (vn[k] * vn[k] + (ve[k] - wind_e).powi(2) + vd[k] * vd[k]).sqrt();
            worst_v = worst_v.max((v_air / v - 1.0).abs());
            let fmag = f[k].iter().map(|x| x * x).sum::<f64>().sqrt();
            let f_model = match setup.aero {
                Aero::Drag { cd } => qbar[k] * cases::SPHERE_S_REF_M2 / ft2 * cd,
                Aero::None | Aero::BrickDamping => 0.0,
            };
            worst_f = worst_f.max((fmag - f_model).abs() / f_model.max(1e-300).max(fmag));
            let rates =
                ["Roll", "Pitch", "Yaw"].map(|a| col(r, &format!("bodyAngularRateWrtEi_deg_s_{a}"))[k].to_radians());
            let m_model = match setup.aero {
                Aero::BrickDamping => {
                    let (s, b, c) =
                        (cases::BRICK_S_REF_M2 / ft2, cases::BRICK_SPAN_M / M_PER_FT, cases::BRICK_CHORD_M / M_PER_FT);
                    let d = cases::BRICK_DAMPING_PER_RAD;
                    let qs = qbar[k] * s;
                    [
                        qs * b * d[0] * rates[0] * b / (2.0 * v),
                        qs * c * d[1] * rates[1] * c / (2.0 * v),
                        qs * b * d[2] * rates[2] * b / (2.0 * v),
                    ]
                }
                _ => [0.0; 3],
            };
            for i in 0..3 {
                let scale = m_model[i].abs().max(m[k][i].abs());
                if scale > 0.0 {
                    worst_m = worst_m.max((m[k][i] - m_model[i]).abs() / scale);
                }
            }
        }
        let n = setup.number;
        // Sim 04 uses S = π/16 ft² for the sphere, the DML 0.1963495 ft²: 2.1e-7 apart.
        assert!(worst_f < 1e-6, "case {n}: aero force relative error {worst_f:.2e} (tol 1e-6)");
        assert!(worst_m < 1e-9, "case {n}: damping moment relative error {worst_m:.2e} (tol 1e-9)");
        assert!(worst_v < 1e-9, "case {n}: airspeed from the wind model, relative error {worst_v:.2e} (tol 1e-9)");
    }
}

/// ECI → NED at geodetic latitude/longitude (rad) and Earth rotation angle θ (rad).
fn c_ned_from_eci(lat: f64, lon: f64, theta: f64) -> Matrix3<f64> {
    let (sp, cp, sl, cl) = (lat.sin(), lat.cos(), lon.sin(), lon.cos());
    let c_n_e = Matrix3::new(-sp * cl, -sp * sl, cp, -sl, cl, 0.0, -cp * cl, -cp * sl, -sp);
    let (st, ct) = theta.sin_cos();
    c_n_e * Matrix3::new(ct, st, 0.0, -st, ct, 0.0, 0.0, 0.0, 1.0)
}

/// 3-2-1 angles (deg) relative to NED of a body with attitude `q_i_b`, at the position and
/// time of row `k` of `r`.
fn euler_deg(q_i_b: &[f64; 4], r: &SimRun, k: usize, omega_e: f64) -> [f64; 3] {
    let lat = col(r, "latitude_deg")[k].to_radians();
    let lon = col(r, "longitude_deg")[k].to_radians();
    let c_n_b = c_ned_from_eci(lat, lon, omega_e * r.time_s()[k]) * rb::dcm_from_quat(q_i_b);
    let e = rb::euler_321_from_dcm(&c_n_b);
    [e.yaw_rad, e.pitch_rad, e.roll_rad].map(f64::to_degrees)
}

/// Largest difference (deg, modulo 360) between `euler_deg` and the reference row.
fn euler_error_deg(q_i_b: &[f64; 4], r: &SimRun, k: usize, omega_e: f64) -> f64 {
    let mine = euler_deg(q_i_b, r, k, omega_e);
    ["Yaw", "Pitch", "Roll"]
        .iter()
        .zip(mine)
        .map(|(a, m)| ((m - col(r, &format!("eulerAngle_deg_{a}"))[k] + 180.0).rem_euclid(360.0) - 180.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn val_nesc_04_05_spinning_sphere_attitude_closed_form() {
    // Constant inertial body rate: q_i←b(t) = q_i←b(0) ⊗ exp(ω t / 2); no integration.
    let w = Vector3::new(10.0f64, 20.0, 30.0).map(f64::to_radians);
    for (case, omega_e) in [(4u8, 0.0), (5, cases::OMEGA_EARTH_RAD_S)] {
        let runs = runs(case);
        for k_sim in [4u8, 6] {
            let r = sim(&runs, k_sim);
            let q0 = rb::quat_from_dcm(&c_ned_from_eci(0.0, 0.0, 0.0).transpose());
            let mut worst = (0.0f64, 0.0);
            for k in 0..r.time_s().len() {
                let t = r.time_s()[k];
                let q = rb::quat_multiply(&q0, &rb::quat_from_axis_angle(&w.normalize(), w.norm() * t));
                let d = euler_error_deg(&q, r, k, omega_e);
                if d > worst.0 {
                    worst = (d, t);
                }
            }
            assert!(
                worst.0 < 1e-7,
                "case {case:02} sim {k_sim:02}: Euler angles off by {:.2e} deg at {} s (tol 1e-7)",
                worst.0,
                worst.1
            );
        }
    }
}

#[test]
fn val_nesc_02_torque_free_brick_rates_and_attitude() {
    // Euler's equations with the brick inertia (torque-free: translation does not couple),
    // RK4 at 5 ms with renormalisation, against sims 01 and 04 (which agree with an
    // independent DOP853 solution to 3e-10 deg/s).
    let i = cases::BRICK_INERTIA_KG_M2;
    let mp = rb::MassProperties::new(
        cases::BRICK_MASS_KG,
        rb::inertia_tensor(i[0], i[1], i[2], 0.0, 0.0, 0.0),
        Vector3::zeros(),
    )
    .unwrap();
    let runs = runs(2);
    let q0 = rb::quat_from_dcm(&c_ned_from_eci(0.0, 0.0, 0.0).transpose());
    let w0 = cases::case(2).unwrap().omega_body_wrt_inertial_deg_s.map(f64::to_radians);
    let mut y = [q0[0], q0[1], q0[2], q0[3], w0[0], w0[1], w0[2]];
    let f = |y: &[f64; 7]| {
        let mut d = [0.0; 7];
        let (dq, dw) = d.split_at_mut(4);
        rb::rigid_body_derivative(
            y[..4].try_into().unwrap(),
            y[4..].try_into().unwrap(),
            &Vector3::zeros(),
            &mp,
            dq.try_into().unwrap(),
            dw.try_into().unwrap(),
        );
        d
    };
    let (h, per_row) = (0.005, 20);
    let mut states = vec![y];
    for _ in 0..300 {
        for _ in 0..per_row {
            let k1 = f(&y);
            let k2 = f(&std::array::from_fn(|j| y[j] + 0.5 * h * k1[j]));
            let k3 = f(&std::array::from_fn(|j| y[j] + 0.5 * h * k2[j]));
            let k4 = f(&std::array::from_fn(|j| y[j] + h * k3[j]));
            y = std::array::from_fn(|j| y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
            let mut q: [f64; 4] = y[..4].try_into().unwrap();
            rb::renormalize_quaternion(&mut q).unwrap();
            y[..4].copy_from_slice(&q);
        }
        states.push(y);
    }
    for k_sim in [1u8, 4] {
        let r = sim(&runs, k_sim);
        let (mut worst_w, mut worst_e) = ((0.0f64, 0.0), (0.0f64, 0.0));
        for (k, s) in states.iter().enumerate() {
            let t = r.time_s()[k];
            for (j, a) in ["Roll", "Pitch", "Yaw"].iter().enumerate() {
                let d = (s[4 + j].to_degrees() - col(r, &format!("bodyAngularRateWrtEi_deg_s_{a}"))[k]).abs();
                if d > worst_w.0 {
                    worst_w = (d, t);
                }
            }
            let d = euler_error_deg(&s[..4].try_into().unwrap(), r, k, cases::OMEGA_EARTH_RAD_S);
            if d > worst_e.0 {
                worst_e = (d, t);
            }
        }
        assert!(
            worst_w.0 < 1e-7,
            "sim {k_sim:02}: body rates off by {:.2e} deg/s at {} s (tol 1e-7)",
            worst_w.0,
            worst_w.1
        );
        assert!(
            worst_e.0 < 1e-6,
            "sim {k_sim:02}: Euler angles off by {:.2e} deg at {} s (tol 1e-6)",
            worst_e.0,
            worst_e.1
        );
    }
    // The same history through the envelope check (only attitude and rates provided).
    let t: Vec<f64> = (0..=300).map(|k| 0.1 * k as f64).collect();
    let r4 = sim(&runs, 4);
    let mut cand = Candidate::new(t).unwrap();
    for (j, q) in [Quantity::RollRate, Quantity::PitchRate, Quantity::YawRate].into_iter().enumerate() {
        cand = cand.with(q, states.iter().map(|s| s[4 + j]).collect()).unwrap();
    }
    let eul: Vec<[f64; 3]> = states
        .iter()
        .enumerate()
        .map(|(k, s)| euler_deg(&s[..4].try_into().unwrap(), r4, k, cases::OMEGA_EARTH_RAD_S))
        .collect();
    for (i, q) in [Quantity::Yaw, Quantity::Pitch, Quantity::Roll].into_iter().enumerate() {
        cand = cand.with(q, eul.iter().map(|e| e[i].to_radians()).collect()).unwrap();
    }
    let cmp = compare(&Envelope::from_runs(&runs).unwrap(), &cand, &Tolerances::default());
    for q in
        [Quantity::Yaw, Quantity::Pitch, Quantity::Roll, Quantity::RollRate, Quantity::PitchRate, Quantity::YawRate]
    {
        assert_eq!(cmp.column(q).unwrap().status, ColumnStatus::Pass, "{}", report(std::slice::from_ref(&cmp)));
    }
}
