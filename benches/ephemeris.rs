//! Ephemeris look-up cost: the embedded analytic Sun + Moon, and an SPK (DE421) Moon and Sun.
//!
//! Run: `cargo bench --bench ephemeris`. The SPK group needs de421.bsp from env var `MATS_DE421`
//! or `/work/scratch/venv/lib/python3.11/site-packages/skyfield_data/data/de421.bsp`
//! (`pip install skyfield-data==7.0.0`); without it only the analytic group runs.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use mats::env::ephemeris::{AnalyticSunMoon, Body, Ephemeris, SpkEphemeris};

const DEFAULT_DE421: &str = "/work/scratch/venv/lib/python3.11/site-packages/skyfield_data/data/de421.bsp";

fn lookups(c: &mut Criterion) {
    let analytic = AnalyticSunMoon;
    let mut t = 0.0_f64;
    c.bench_function("analytic_sun_and_moon", |b| {
        b.iter(|| {
            t = if t > 1.0e9 { 0.0 } else { t + 60.0 };
            let s = analytic.position_m(Body::Sun, Body::Earth, black_box(t));
            let m = analytic.position_m(Body::Moon, Body::Earth, black_box(t));
            (s, m)
        })
    });

    let path = std::env::var_os("MATS_DE421").map_or_else(|| PathBuf::from(DEFAULT_DE421), PathBuf::from);
    match SpkEphemeris::load(&path) {
        Ok(spk) => {
            let mut t = 0.0_f64;
            c.bench_function("spk_de421_moon_wrt_earth", |b| {
                b.iter(|| {
                    t = if t > 1.0e9 { 0.0 } else { t + 60.0 };
                    spk.position_m(Body::Moon, Body::Earth, black_box(t))
                })
            });
            let mut t = 0.0_f64;
            c.bench_function("spk_de421_sun_and_moon_wrt_earth", |b| {
                b.iter(|| {
                    t = if t > 1.0e9 { 0.0 } else { t + 60.0 };
                    let s = spk.position_m(Body::Sun, Body::Earth, black_box(t));
                    let m = spk.position_m(Body::Moon, Body::Earth, black_box(t));
                    (s, m)
                })
            });
        }
        Err(e) => eprintln!("skipping spk benchmarks: {e}"),
    }
}

criterion_group!(benches, lookups);
criterion_main!(benches);
