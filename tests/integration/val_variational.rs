//! Variational equations: the state transition matrix integrated with the trajectory against
//! an independent finite-difference estimate from re-flown, perturbed trajectories, the
//! symplectic identity Φᵀ J Φ = J of a conservative field, and the carry-over of Φ across
//! phases.

use crate::common;

use common::Points;
use nalgebra::{DMatrix, Vector3};

const R0: [f64; 3] = [6_878_137.0, 0.0, 0.0];
const V0: [f64; 3] = [0.0, 6_700.0, 3_868.0];

/// A LEO with Earth J2 (EGM96), no drag, for `t1` s in phase 10 then to 5 800 s in phase 20.
fn deck(r: [f64; 3], v: [f64; 3], t1: f64) -> String {
    format!(
        r#"
[mission]
name = "stm"
epoch = "2000-01-01T12:00:00 TT"

[vehicle.sat]
mass_kg = 100.0
initial.cartesian = {{ r_m = {r:?}, v_m_s = {v:?} }}

[phase.10]
variational = true
drag = false
rel_tol = 1e-13
abs_tol = 1e-9
duration_s = {t1:?}

[phase.20]
end = [{{ var = "t_s", op = "reach", value = 5800.0 }}]
"#
    )
}

fn final_state(text: &str) -> mats::vars::Derived {
    let mission = mats::deck::load_str(text, "stm.toml", &[]).expect("deck loads");
    let mut sink = Points::default();
    mats::mission::run(&mission, &mut sink).expect("runs");
    *sink.0.last().expect("a final print point")
}

fn stm(d: &mats::vars::Derived) -> DMatrix<f64> {
    DMatrix::from_row_slice(6, 6, &d.s.stm.expect("the phase carries the STM"))
}

/// Each column of Φ(5800 s, 0) against the central difference of two trajectories with the
/// initial position (±1 m) or velocity (±1 mm/s) perturbed: agreement to 1e-6 of the column
/// (the differences' own error is second order in the perturbation, ~1e-8 here).
#[test]
fn val_stm_matches_perturbed_trajectories() {
    let nominal = final_state(&deck(R0, V0, 5800.0));
    let phi = stm(&nominal);
    let mut worst = (0.0f64, 0usize);
    for j in 0..6 {
        let h = if j < 3 { 1.0 } else { 1e-3 };
        let shifted = |s: f64| {
            let (mut r, mut v) = (R0, V0);
            if j < 3 {
                r[j] += s * h;
            } else {
                v[j - 3] += s * h;
            }
            let d = final_state(&deck(r, v, 5800.0));
            let x = d.s.r_m;
            let u = d.s.v_m_s;
            Vector3::new(x.x, x.y, x.z).iter().chain(u.iter()).copied().collect::<Vec<f64>>()
        };
        let (plus, minus) = (shifted(1.0), shifted(-1.0));
        let fd: Vec<f64> = (0..6).map(|i| (plus[i] - minus[i]) / (2.0 * h)).collect();
        let col = phi.column(j);
        let err = (0..6).map(|i| (col[i] - fd[i]).powi(2)).sum::<f64>().sqrt() / col.norm();
        if err > worst.0 {
            worst = (err, j);
        }
    }
    println!("STM vs perturbed trajectories: worst column {} differs by {:.3e} relative", worst.1, worst.0);
    assert!(worst.0 < 1e-6, "column {} differs by {:.3e} relative", worst.1, worst.0);
}

/// A conservative, time-independent field gives a symplectic Φ: Φᵀ J Φ = J with
/// J = [[0, I], [−I, 0]], to 1e-8 relative to |Φ|².
#[test]
fn val_stm_is_symplectic() {
    let phi = stm(&final_state(&deck(R0, V0, 5800.0)));
    let mut j = DMatrix::zeros(6, 6);
    for i in 0..3 {
        j[(i, i + 3)] = 1.0;
        j[(i + 3, i)] = -1.0;
    }
    let err = (phi.transpose() * &j * &phi - &j).norm() / phi.norm_squared();
    println!("symplectic residual |Φᵀ J Φ − J| / |Φ|² = {err:.3e}");
    assert!(err < 1e-8, "|Φᵀ J Φ − J| / |Φ|² = {err:.3e}");
}

/// Φ carries across phases: two variational phases (split at 2 000 s) give the Φ of one.
#[test]
fn val_stm_carries_across_phases() {
    let one = stm(&final_state(&deck(R0, V0, 5800.0)));
    // Phase 20 inherits `variational = true` from phase 10 (superseding).
    let text = deck(R0, V0, 2000.0);
    let two = stm(&final_state(&text));
    let err = (&one - &two).norm() / one.norm();
    assert!(err < 1e-9, "split vs single phase: {err:.3e}");
    let off = deck(R0, V0, 2000.0).replace("[phase.20]\n", "[phase.20]\nvariational = false\n");
    assert!(final_state(&off).s.stm.is_none(), "a phase without variational equations carries no STM");
}

/// Variational equations need a 3DOF phase and a first-order integrator.
#[test]
fn err_variational_inputs_rejected() {
    let text = deck(R0, V0, 5800.0);
    let Err(e) = mats::deck::load_str(&text, "stm.toml", &["phase.10.integrator=\"gauss_jackson8\"".into()]) else {
        panic!("gauss_jackson8 with variational accepted")
    };
    assert!(format!("{e:#}").contains("cannot carry the variational equations"), "{e:#}");
}

/// The observation partials of `stations.csv` (∂(range, range rate, azimuth, elevation)/∂(r₀,
/// v₀) = H Φ) against central differences of the observations of re-flown trajectories whose
/// initial state is perturbed (1 m, 1 mm/s), for a 20-minute LEO arc seen from a station on
/// the rotating Earth. Tolerance 1e-6 of each row's largest entry (measured 4e-8; the
/// central differences' truncation and the integrator's 1e-13 set the floor).
#[test]
fn val_observation_partials_match_perturbed_trajectories() {
    let r0 = [6_878_137.0, 0.0, 0.0];
    let v0 = [0.0, 6_620.0, 3_760.0];
    let deck = |r: [f64; 3], v: [f64; 3]| {
        format!(
            r#"
[mission]
name = "observation_partials"
epoch = "2000-01-01T12:00:00 TT"
[station.radar]
lat_deg = 25.0
lon_deg = 40.0
[vehicle.sat]
mass_kg = 100.0
initial.cartesian = {{ r_m = {r:?}, v_m_s = {v:?} }}
[phase.1]
integrator = "rkf78"
rel_tol = 1e-13
abs_tol = 1e-10
gravity = {{ model = "zonal", set = "wgs84" }}
drag = false
variational = true
print_interval_s = 300.0
duration_s = 1200.0
"#
        )
    };
    let rows = |text: &str| -> Vec<Vec<f64>> {
        let m = mats::deck::load_str(text, "partials.toml", &[]).expect("deck loads");
        let mut out = Vec::new();
        {
            let mut csv = mats::output::StationsCsv::new(&mut out, &m.stations, &m.body, true).expect("header");
            mats::mission::run(&m, &mut csv).expect("runs");
        }
        let text = String::from_utf8(out).expect("utf-8");
        let mut lines = text.lines();
        assert_eq!(lines.next().expect("header").split(',').count(), 9 + 24);
        lines
            .map(|l| l.split(',').skip(4).filter(|x| *x != "radar").map(|x| x.parse().expect("number")).collect())
            .collect()
    };
    let nominal = rows(&deck(r0, v0));
    assert_eq!(nominal.len(), 5);
    // Columns after the skip: range, range rate, az deg, el deg, visible, then 24 partials.
    let observables = |row: &[f64]| [row[0], row[1], row[2].to_radians(), row[3].to_radians()];
    let mut worst = 0.0f64;
    for k in 0..6 {
        let step = if k < 3 { 1.0 } else { 1e-3 };
        let (mut rp, mut rm, mut vp, mut vm) = (r0, r0, v0, v0);
        if k < 3 {
            rp[k] += step;
            rm[k] -= step;
        } else {
            vp[k - 3] += step;
            vm[k - 3] -= step;
        }
        let (plus, minus) = (rows(&deck(rp, vp)), rows(&deck(rm, vm)));
        for (i, row) in nominal.iter().enumerate().skip(1) {
            let (a, b) = (observables(&plus[i]), observables(&minus[i]));
            for obs in 0..4 {
                let scale = (0..6).map(|c| row[5 + obs * 6 + c].abs()).fold(0.0, f64::max);
                let mut fd = (a[obs] - b[obs]) / (2.0 * step);
                if obs == 2 {
                    // Azimuth differences across north wrap by 2π.
                    fd = ((a[obs] - b[obs] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI)
                        / (2.0 * step);
                }
                let err = (row[5 + obs * 6 + k] - fd).abs() / scale;
                worst = worst.max(err);
                assert!(err < 1e-6, "point {i}, observable {obs}, component {k}: {} vs {fd}", row[5 + obs * 6 + k]);
            }
        }
    }
    println!("observation partials vs re-flown trajectories: worst {worst:.1e} of the row scale");
}
