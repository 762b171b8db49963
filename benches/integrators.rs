//! Cost of the integrators on a J2 LEO: point mass + J2 (rhs written here, so the bench depends
//! on `mats::integrate` alone; μ = 3.986004418e14 m³/s², Re = 6378137 m, J2 = 1.08262668e-3).
//!
//! - `per_step/<method>`: one day with fixed 30 s steps (2880 steps); criterion's throughput
//!   is steps per second, so its time per element is the cost of one step.
//! - `one_day/<method>`: one day with variable steps at the tolerance that gives about 1 mm
//!   of position error (printed once, against a reference run of RKF7(8) with fixed 10 s
//!   steps, which agrees with Gauss–Jackson at 10 s and with RKF7(8) at 5 s to 5e-6 m).
//!
//! Run with `cargo bench --bench integrators`.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use mats::integrate::{Integrator, Method, OdeSystem, StepControl};

const MU_M3_S2: f64 = 3.986004418e14;
const RE_M: f64 = 6_378_137.0;
const J2: f64 = 1.08262668e-3;
const DAY_S: f64 = 86_400.0;

/// Point mass + J2 in an Earth-centred inertial frame with z along the pole.
struct J2Gravity;

impl OdeSystem for J2Gravity {
    #[inline]
    fn rhs(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        let (x, yy, z) = (y[0], y[1], y[2]);
        let r2 = x * x + yy * yy + z * z;
        let r = r2.sqrt();
        let mu_r3 = MU_M3_S2 / (r2 * r);
        let k = 1.5 * J2 * RE_M * RE_M / r2;
        let zz = 5.0 * z * z / r2;
        let fxy = -mu_r3 * (1.0 + k * (1.0 - zz));
        let fz = -mu_r3 * (1.0 + k * (3.0 - zz));
        dydt[..3].copy_from_slice(&y[3..6]);
        dydt[3] = fxy * x;
        dydt[4] = fxy * yy;
        dydt[5] = fz * z;
    }
}

/// A near-circular LEO at 7000 km, 51.6° inclination.
fn leo() -> [f64; 6] {
    let (a, inc) = (7.0e6, 51.6f64.to_radians());
    let v = (MU_M3_S2 / a).sqrt();
    [a, 0.0, 0.0, 0.0, v * inc.cos(), v * inc.sin()]
}

fn fly(method: Method, control: StepControl) -> ([f64; 6], u64) {
    let mut it = Integrator::new(method, control, 6).expect("valid control");
    let mut sys = J2Gravity;
    it.start(&mut sys, 0.0, &leo()).expect("finite start");
    while it.t() != DAY_S {
        it.step(&mut sys, DAY_S).expect("step");
    }
    let mut y = [0.0; 6];
    y.copy_from_slice(it.y());
    (y, it.stats().accepted_steps)
}

fn variable(rel_tol: f64) -> StepControl {
    StepControl::Variable {
        initial_step_s: 30.0,
        min_step_s: 1e-3,
        max_step_s: 3_600.0,
        rel_tol,
        abs_tol: 1e-3 * rel_tol,
    }
}

/// Variable-step tolerances that give about 1 mm after one day (measured: 0.87 mm in 1899
/// steps, 0.80 mm in 13135 steps, 0.30 mm in 1448 steps; every run prints them again).
const ONE_MM: [(Method, f64); 3] =
    [(Method::Rkf78, 3e-15), (Method::DormandPrince54, 1e-13), (Method::GaussJackson8, 1e-10)];

fn bench(c: &mut Criterion) {
    let (reference, _) = fly(Method::Rkf78, StepControl::Fixed { step_s: 10.0 });
    let pos_err = |y: &[f64; 6]| (0..3).map(|i| (y[i] - reference[i]).powi(2)).sum::<f64>().sqrt();

    let mut g = c.benchmark_group("per_step");
    g.sample_size(20);
    let steps = (DAY_S / 30.0) as u64;
    g.throughput(Throughput::Elements(steps));
    for m in Method::ALL {
        let (y, n) = fly(m, StepControl::Fixed { step_s: 30.0 });
        eprintln!("per_step/{m}: {n} steps of 30 s, position error after one day {:.3e} m", pos_err(&y));
        g.bench_function(m.name(), |b| b.iter(|| fly(black_box(m), StepControl::Fixed { step_s: 30.0 })));
    }
    g.finish();

    let mut g = c.benchmark_group("one_day");
    g.sample_size(20);
    for (m, tol) in ONE_MM {
        let (y, n) = fly(m, variable(tol));
        eprintln!("one_day/{m}: rel_tol {tol:e}, {n} steps, position error {:.3e} m", pos_err(&y));
        g.bench_function(m.name(), |b| b.iter(|| fly(black_box(m), variable(tol))));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
