//! Gravity evaluation cost. Target: one 12×12 spherical-harmonic acceleration ≤ 1 µs.
//! Run: `cargo bench --bench gravity`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;

use mats::env::gravity::{third_body_acceleration, GravityField, SphericalHarmonics, Zonal};

fn bench_gravity(c: &mut Criterion) {
    let r_ecef_m = Vector3::new(4.1e6, -3.3e6, 4.7e6);
    let egm96 = SphericalHarmonics::egm96(12, 12).expect("embedded model to degree 12");
    c.bench_function("sh_egm96_12x12_acceleration", |b| b.iter(|| egm96.acceleration(black_box(&r_ecef_m))));
    c.bench_function("sh_egm96_12x12_potential", |b| b.iter(|| egm96.potential(black_box(&r_ecef_m))));
    let zonal = Zonal::egm96();
    c.bench_function("zonal_j2_j4_acceleration", |b| b.iter(|| zonal.acceleration(black_box(&r_ecef_m))));
    let r_sun_m = Vector3::new(-2.6e10, 1.33e11, 5.8e10);
    c.bench_function("third_body_sun_acceleration", |b| {
        b.iter(|| third_body_acceleration(1.32712440041e20, black_box(&r_ecef_m), black_box(&r_sun_m)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(3));
    targets = bench_gravity
}
criterion_main!(benches);
