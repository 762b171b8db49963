//! Validation: the "leo_j2" reference case (point mass + J2, one day) against the independent
//! reference state given in the engine-core issue (two independent integrators agree on it to
//! 6e-6 m). mats with RKF7(8) at a tight tolerance must land within 1 mm; the test also prints
//! the error of every integrator family at its default settings for this deck.

use mats::mission::run::PrintPoint;
use mats::mission::{PhaseEventRecord, Sink};
use nalgebra::Vector3;
use std::path::Path;

struct NullSink;
impl Sink for NullSink {
    fn print_point(&mut self, _p: &PrintPoint) -> std::io::Result<()> {
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

const R_REF_KM: [f64; 3] = [-846.280366882512, -4648.407608606571, -4862.066978098696];
const V_REF_KM_S: [f64; 3] = [7.169336103710, 1.228504447191, -2.414113751730];

fn final_error(overrides: &[String]) -> (f64, f64, u64) {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/leo_j2.toml");
    let mission = mats::deck::load_file(&deck, overrides).expect("leo_j2 deck loads");
    let summary = mats::mission::run(&mission, &mut NullSink).expect("leo_j2 runs");
    let f = &summary.finals[0].1;
    assert_eq!(f.t_s, 86_400.0, "the run must end exactly at one day");
    let r = Vector3::from(f.r_m);
    let v = Vector3::from(f.v_m_s);
    let r_ref = Vector3::from(R_REF_KM) * 1e3;
    let v_ref = Vector3::from(V_REF_KM_S) * 1e3;
    ((r - r_ref).norm(), (v - v_ref).norm(), summary.rhs_evaluations)
}

#[test]
fn val_leo_j2_rkf78_within_1mm() {
    let (dr, dv, evals) = final_error(&[]);
    println!("rkf78 (deck settings): |dr| = {dr:.3e} m, |dv| = {dv:.3e} m/s, {evals} rhs evaluations");
    assert!(dr < 1e-3, "position error {dr} m exceeds 1 mm");
    assert!(dv < 1e-6, "velocity error {dv} m/s exceeds 1 µm/s");
}

/// Every integrator family at its default settings (variable step, deck tolerance, or a fixed
/// step where the method's variable-step mode is not the point): prints the error; asserts
/// only what each family's order makes certain at these steps.
#[test]
fn val_leo_j2_every_integrator_family() {
    let cases: &[(&str, &[&str], f64)] = &[
        ("rkf78", &["phase.10.integrator=\"rkf78\""], 1e-3),
        ("dopri54", &["phase.10.integrator=\"dopri54\""], 1.0),
        (
            "rk_gill fixed 10 s",
            &["phase.10.integrator=\"rk_gill\"", "phase.10.variable_step=false", "phase.10.step_s=10"],
            10.0,
        ),
        (
            "adams_moulton4 fixed 10 s",
            &["phase.10.integrator=\"adams_moulton4\"", "phase.10.variable_step=false", "phase.10.step_s=10"],
            50.0,
        ),
        (
            "gauss_jackson8 fixed 30 s",
            &["phase.10.integrator=\"gauss_jackson8\"", "phase.10.variable_step=false", "phase.10.step_s=30"],
            1e-2,
        ),
        (
            "improved_euler fixed 1 s",
            &["phase.10.integrator=\"improved_euler\"", "phase.10.variable_step=false", "phase.10.step_s=1"],
            2e4,
        ),
    ];
    let mut failures = Vec::new();
    for (label, ov, bound) in cases {
        let ov: Vec<String> = ov.iter().map(|s| s.to_string()).collect();
        let (dr, dv, evals) = final_error(&ov);
        println!("{label:<28} |dr| = {dr:.3e} m, |dv| = {dv:.3e} m/s, {evals} rhs evaluations");
        if dr.is_nan() || dr >= *bound {
            failures.push(format!("{label}: {dr} m ≥ {bound} m"));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}
