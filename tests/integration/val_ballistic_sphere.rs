//! Validation: the "ballistic_sphere" reference case (a 1-slug sphere, Cd = 0.1, dropped from
//! 9144 m over a non-rotating spherical Earth with USSA-1976 density) against an independent
//! Python integration, `tests/reference/gen_ballistic_sphere.py`: the radial 1-D equation with
//! the 1976 troposphere density in closed form from the Standard's constants, scipy DOP853 at
//! rtol 1e-13 (rtol 1e-11 agrees to 8e-11 m and 1e-12 s, so the reference is good to ~1e-10).
//!
//! Error budget of mats on this case: its RKF7(8) at rel_tol 1e-14 and the 1976 model (same
//! constants, so ~1e-15 relative in density) contribute ≪ 1e-6 m; the impact is located to
//! `event_tol_s` = 1e-9 s, i.e. ≤ 3.3e-7 m of altitude at 331 m/s. Tolerances: altitude 1e-6 m,
//! speed 1e-8 m/s, acceleration 1e-10 m/s² along the history; impact time 1e-8 s (10 × the
//! event tolerance) and impact speed 1e-8 m/s (the speed changes by 1.4e-9 m/s per 1e-9 s there).

use mats::mission::run::PrintPoint;
use mats::mission::{PhaseEventRecord, Sink};
use nalgebra::Vector3;
use std::path::Path;

const R_EARTH_M: f64 = 6_378_137.0;

/// One sample of the history: (t_s, alt_m, speed_m_s, radial accel m/s², up positive).
type Row = (f64, f64, f64, f64);

#[derive(Default)]
struct HistorySink {
    rows: Vec<Row>,
}

impl Sink for HistorySink {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        let s = &p.d.s;
        // Radial motion: gravity points down, drag up (against the downward velocity).
        let accel = -s.grav_accel_m_s2 + s.drag_accel_m_s2;
        self.rows.push((s.t_s, p.d.geo.alt_m, p.d.v_m_s, accel));
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

fn reference() -> Vec<Row> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/data/ballistic_sphere_reference.tsv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("t_s") && !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split('\t').map(|x| x.parse().expect("number")).collect();
            (v[0], v[1], v[2], v[3])
        })
        .collect()
}

#[test]
fn val_ballistic_sphere_against_python_reference() {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/ballistic_sphere.toml");
    let mission = mats::deck::load_file(&deck, &[]).expect("ballistic_sphere loads");
    let mut sink = HistorySink::default();
    let summary = mats::mission::run(&mission, &mut sink).expect("ballistic_sphere runs");
    let reference = reference();
    let (impact, history) = reference.split_last().expect("reference rows");
    assert!(history.len() >= 9, "reference history every 5 s");

    let (mut e_alt, mut e_speed, mut e_acc) = ((0.0_f64, 0.0), (0.0_f64, 0.0), (0.0_f64, 0.0));
    for &(t, alt, speed, acc) in history {
        let &(_, a, s, g) =
            sink.rows.iter().find(|r| r.0 == t).unwrap_or_else(|| panic!("no print point at t = {t} s"));
        for (worst, err) in
            [(&mut e_alt, (a - alt).abs()), (&mut e_speed, (s - speed).abs()), (&mut e_acc, (g - acc).abs())]
        {
            if err > worst.0 {
                *worst = (err, t);
            }
        }
    }
    let f = &summary.finals[0].1;
    let r = Vector3::from(f.r_m);
    let (alt_end, speed_end) = (r.norm() - R_EARTH_M, Vector3::from(f.v_m_s).norm());
    let (dt, dspeed) = (f.t_s - impact.0, speed_end - impact.2);
    let report = format!(
        "history ({} points): max |d alt| = {:.3e} m at t = {} s, max |d speed| = {:.3e} m/s at t = {} s, \
         max |d accel| = {:.3e} m/s² at t = {} s\nimpact: t = {:.9} s (ref {:.9}, diff {dt:.3e} s), speed = {:.9} m/s \
         (diff {dspeed:.3e}), altitude at the end {alt_end:.3e} m; {} rhs evaluations",
        history.len(),
        e_alt.0,
        e_alt.1,
        e_speed.0,
        e_speed.1,
        e_acc.0,
        e_acc.1,
        f.t_s,
        impact.0,
        speed_end,
        summary.rhs_evaluations
    );
    println!("{report}");
    assert!(e_alt.0 < 1e-6 && e_speed.0 < 1e-8 && e_acc.0 < 1e-10, "history off:\n{report}");
    assert!(dt.abs() < 1e-8 && dspeed.abs() < 1e-8 && alt_end.abs() < 1e-6, "impact off:\n{report}");
}
