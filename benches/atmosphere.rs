//! Atmosphere evaluation cost: US 1962 and US 1976 `state` at single altitudes and over sweeps,
//! the 1976 species densities, and the 1976 construction (its one-time integration).
//! Run: `cargo bench --bench atmosphere` (the manifest needs `[[bench]] name = "atmosphere",
//! harness = false`).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use mats::env::atmosphere::{Atmosphere, UsStandard1962, UsStandard1976};

fn single(c: &mut Criterion) {
    let us62 = UsStandard1962::new();
    let us76 = UsStandard1976::new();
    for (label, z) in [("10 km", 10e3), ("60 km", 60e3), ("300 km", 300e3)] {
        c.bench_function(&format!("us1962 state {label}"), |b| b.iter(|| us62.state(black_box(z))));
    }
    for (label, z) in [("10 km", 10e3), ("60 km", 60e3), ("105 km", 105e3), ("400 km", 400e3)] {
        c.bench_function(&format!("us1976 state {label}"), |b| b.iter(|| us76.state(black_box(z))));
    }
    c.bench_function("us1976 number densities 400 km", |b| b.iter(|| us76.number_densities_m3(black_box(400e3))));
}

fn sweeps(c: &mut Criterion) {
    // 1024 altitudes in a scrambled order, so the layer search is not branch-predicted;
    // the reported time is per sweep (divide by 1024 for one evaluation).
    let scrambled = |lo: f64, hi: f64| -> Vec<f64> {
        (0..1024u64).map(|i| lo + (hi - lo) * ((i * 613) % 1024) as f64 / 1023.0).collect()
    };
    let models: [(&str, Box<dyn Atmosphere>, f64, f64); 3] = [
        ("us1962 0-90 km", Box::new(UsStandard1962::new()), 0.0, 90e3),
        ("us1976 0-86 km", Box::new(UsStandard1976::new()), 0.0, 86e3),
        ("us1976 86-1000 km", Box::new(UsStandard1976::new()), 86.001e3, 1000e3),
    ];
    for (label, model, lo, hi) in &models {
        let zs = scrambled(*lo, *hi);
        c.bench_function(&format!("{label} density sweep x1024 (dyn)"), |b| {
            b.iter(|| {
                let mut sum = 0.0;
                for &z in &zs {
                    sum += model.state(black_box(z)).map_or(0.0, |s| s.density_kg_m3);
                }
                sum
            })
        });
    }
}

fn construction(c: &mut Criterion) {
    c.bench_function("us1976 construction", |b| b.iter(UsStandard1976::new));
    c.bench_function("us1962 construction", |b| b.iter(UsStandard1962::new));
}

criterion_group!(benches, single, sweeps, construction);
criterion_main!(benches);
