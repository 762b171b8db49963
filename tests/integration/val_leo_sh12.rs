//! Validation: the "leo_sh12" reference case (EIGEN-6S 12×12, uniformly rotating Earth, one day)
//! against an independent Python propagation, `tests/reference/gen_leo_sh12.py`: its own
//! spherical-harmonic evaluation (Legendre functions in spherical coordinates, checked against
//! pyshtools to 2e-15) integrated by a 6-stage Gauss–Legendre method at two step sizes (agreeing
//! to 1e-7 m) and by scipy DOP853 (agreeing to 5e-6 m). The reference is good to ~1e-5 m, so the
//! 1 mm bound below is the engine's error, not the reference's.

use mats::mission::run::PrintPoint;
use mats::mission::{PhaseEventRecord, Sink};
use nalgebra::Vector3;
use std::path::Path;

/// Records the state at every print point.
#[derive(Default)]
struct StateSink {
    states: Vec<(f64, Vector3<f64>, Vector3<f64>)>,
}

impl Sink for StateSink {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        self.states.push((p.d.s.t_s, p.d.s.r_m, p.d.s.v_m_s));
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

fn manifest(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Rows (t_s, r_m, v_m_s) of the reference file.
fn reference() -> Vec<(f64, Vector3<f64>, Vector3<f64>)> {
    let path = manifest("tests/reference/data/leo_sh12_reference.tsv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("t_s") && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split('\t').map(|x| x.parse().expect("number")).collect();
            (v[0], Vector3::new(v[1], v[2], v[3]), Vector3::new(v[4], v[5], v[6]))
        })
        .collect()
}

#[test]
fn val_leo_sh12_starts_from_the_leo_j2_state() {
    let sh12 = mats::deck::load_file(&manifest("launch_configs/leo_sh12.toml"), &[]).expect("leo_sh12 loads");
    let j2 = mats::deck::load_file(&manifest("launch_configs/leo_j2.toml"), &[]).expect("leo_j2 loads");
    let (r1, v1) = mats::mission::initial_state(&sh12.vehicles[0].initial, &sh12.body).expect("cartesian");
    let (r2, v2) = mats::mission::initial_state(&j2.vehicles[0].initial, &j2.body).expect("keplerian");
    let (dr, dv) = ((r1 - r2).norm(), (v1 - v2).norm());
    assert!(dr < 1e-6 && dv < 1e-9, "leo_sh12 starts {dr:e} m / {dv:e} m/s away from leo_j2");
    let reference = reference();
    assert_eq!((reference[0].1 - r1).norm(), 0.0, "reference starts elsewhere");
    assert_eq!((reference[0].2 - v1).norm(), 0.0, "reference starts elsewhere");
}

#[test]
fn val_leo_sh12_rkf78_within_1mm_of_python_reference() {
    let mission = mats::deck::load_file(&manifest("launch_configs/leo_sh12.toml"), &[]).expect("leo_sh12 loads");
    let mut sink = StateSink::default();
    let summary = mats::mission::run(&mission, &mut sink).expect("leo_sh12 runs");
    let reference = reference();
    assert_eq!(reference.len(), 9, "reference rows (every 3 h over one day)");
    let mut report = Vec::new();
    let (mut worst_r, mut worst_v, mut worst_t) = (0.0_f64, 0.0_f64, 0.0);
    for (t, r_ref, v_ref) in &reference {
        let (_, r, v) =
            sink.states.iter().find(|(ts, _, _)| ts == t).unwrap_or_else(|| panic!("no print point at t = {t} s"));
        let (dr, dv) = ((r - r_ref).norm(), (v - v_ref).norm());
        report.push(format!("t = {t:>7} s: |dr| = {dr:.3e} m, |dv| = {dv:.3e} m/s"));
        if dr > worst_r {
            (worst_r, worst_t) = (dr, *t);
        }
        worst_v = worst_v.max(dv);
    }
    let f = &summary.finals[0].1;
    assert_eq!(f.t_s, 86_400.0, "the run must end exactly at one day");
    let last = reference.last().expect("rows");
    let dr_final = (Vector3::from(f.r_m) - last.1).norm();
    let report = format!(
        "{}\nfinal |dr| = {dr_final:.3e} m; max |dr| = {worst_r:.3e} m at t = {worst_t} s, max |dv| = \
         {worst_v:.3e} m/s; {} rhs evaluations, {} steps",
        report.join("\n"),
        summary.rhs_evaluations,
        summary.steps
    );
    println!("{report}");
    assert!(worst_r < 1e-3 && dr_final < 1e-3, "position error above 1 mm:\n{report}");
    assert!(worst_v < 1e-6, "velocity error above 1 µm/s:\n{report}");
}

/// The reference is good to ~1e-5 m (see its header); Gauss–Jackson 8 at a fixed 15 s step, a
/// method unrelated to both reference integrators, must land within that.
#[test]
fn val_leo_sh12_gauss_jackson8_within_reference_accuracy() {
    let ov: Vec<String> =
        ["phase.10.integrator=\"gauss_jackson8\"", "phase.10.variable_step=false", "phase.10.step_s=15"]
            .iter()
            .map(|s| s.to_string())
            .collect();
    let mission = mats::deck::load_file(&manifest("launch_configs/leo_sh12.toml"), &ov).expect("leo_sh12 loads");
    let summary = mats::mission::run(&mission, &mut StateSink::default()).expect("leo_sh12 runs");
    let f = &summary.finals[0].1;
    let last = reference().pop().expect("rows");
    let (dr, dv) = ((Vector3::from(f.r_m) - last.1).norm(), (Vector3::from(f.v_m_s) - last.2).norm());
    println!("gauss_jackson8 fixed 15 s: final |dr| = {dr:.3e} m, |dv| = {dv:.3e} m/s");
    assert!(dr < 1e-5 && dv < 1e-8, "gauss_jackson8: |dr| = {dr:e} m, |dv| = {dv:e} m/s");
}
