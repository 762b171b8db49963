//! The lunar_flyby deck: the Moon and Sun decide whether the probe survives its second perigee.
//! Regression values from this build (analytic ephemeris vs the JPL DE421 kernel when
//! `MATS_DE421` names it); the ephemerides and the third-body law themselves are validated in
//! `env::ephemeris` and `env::gravity`.

use mats::mission::run::PrintPoint;
use mats::mission::{PhaseEventRecord, Sink};
use std::path::Path;

struct Null;
impl Sink for Null {
    fn print_point(&mut self, _p: &PrintPoint) -> std::io::Result<()> {
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

fn end_time(overrides: &[String]) -> f64 {
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/lunar_flyby.toml");
    let m = mats::deck::load_file(&deck, overrides).unwrap();
    mats::mission::run(&m, &mut Null).unwrap().finals[0].1.t_s
}

#[test]
fn regress_lunar_flyby_third_bodies_decide_impact() {
    let analytic = end_time(&[]);
    let two_body = end_time(&["phase.10.third_bodies=[]".into(), "phase.10.srp.area_m2=0".into()]);
    println!("impact with Moon+Sun (analytic): t = {analytic} s; without: flight ends at {two_body} s");
    assert!((analytic - 812_244.50).abs() < 0.5, "impact moved to {analytic} s");
    assert_eq!(two_body, 864_000.0, "without third bodies the probe must survive 10 days");
    match std::env::var("MATS_DE421") {
        Ok(path) if Path::new(&path).exists() => {
            let de421 = end_time(&[format!("ephemeris.spk={path:?}")]);
            println!("impact with DE421: t = {de421} s; analytic − DE421 = {} s", analytic - de421);
            assert!((de421 - 812_245.50).abs() < 0.5, "DE421 impact moved to {de421} s");
        }
        _ => println!("skipping the DE421 run: set MATS_DE421 to de421.bsp (PyPI skyfield-data)"),
    }
}
