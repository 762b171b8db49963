//! Whole-mission cost: `mats::mission::run` on the reference decks with a sink that discards
//! everything (deck loading is done once, outside the timing).
//!
//! - `missions/leo_j2_one_day`: point mass + J2, one day, RKF7(8) at the deck's tolerance
//!   (1e-15; 0.4 mm from the reference, tests/integration/val_leo_j2.rs). Target ≤ 10 ms.
//! - `missions/leo_sh12_one_day`: EIGEN-6S 12×12 in a uniformly rotating Earth, one day,
//!   RKF7(8) at the deck's tolerance (0.4 mm, tests/integration/val_leo_sh12.rs). Target ≤ 30 ms.
//! - `missions/ballistic_sphere`: 46 s drop through the US 1976 atmosphere to the ground,
//!   with the impact located to 1e-9 s (tests/integration/val_ballistic_sphere.rs).
//! - `missions/nesc_atmos_02_tumbling_brick_30s`: NESC case 2, 6DOF, 30 s with a print every
//!   0.1 s (300 steps of RKF7(8)); inside the check-case envelope (tests/integration/val_nesc.rs).
//!   Target ≤ 2 ms.
//! - `missions/two_stage_to_orbit_all_print_points`: the pad-to-orbit deck with its first stage
//!   to impact and the special series that follows a non-ignited upper stage to impact.
//! - `missions/spacecraft_slew_900s_autopilot`: 6DOF with the attitude autopilot and the
//!   gravity-gradient torque, 900 s, guidance answered by the deck's command script.
//!
//! Per-step costs of each integrator on a J2 right-hand side are in `benches/integrators.rs`.
//! Run with `cargo bench --bench missions`.

use std::path::Path;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use mats::mission::run::PrintPoint;
use mats::mission::{Mission, PhaseEventRecord, Sink};

/// Discards print points and events.
struct NullSink;

impl Sink for NullSink {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        black_box(p.d.s.t_s);
        Ok(())
    }
    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

fn deck(name: &str) -> Mission {
    deck_with(name, &[])
}

fn deck_with(name: &str, overrides: &[&str]) -> Mission {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs").join(name);
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    mats::deck::load_file(&path, &overrides).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn missions(c: &mut Criterion) {
    let mut group = c.benchmark_group("missions");
    for (label, file) in [
        ("leo_j2_one_day", "leo_j2.toml"),
        ("leo_sh12_one_day", "leo_sh12.toml"),
        ("ballistic_sphere", "ballistic_sphere.toml"),
        ("two_stage_to_orbit_all_print_points", "two_stage_to_orbit.toml"),
        ("orbit_apsides_21_located_events", "orbit_apsides.toml"),
        ("nesc_atmos_02_tumbling_brick_30s", "nesc/atmos_02.toml"),
        ("spacecraft_slew_900s_autopilot", "spacecraft_slew.toml"),
    ] {
        let mission = deck(file);
        let summary = mats::mission::run(&mission, &mut NullSink).expect("reference deck runs");
        println!(
            "{label}: {} steps, {} rhs evaluations, final t = {} s",
            summary.steps, summary.rhs_evaluations, summary.finals[0].1.t_s
        );
        group.bench_function(label, |b| {
            b.iter(|| mats::mission::run(black_box(&mission), &mut NullSink).expect("reference deck runs"))
        });
    }
    // Event-location overhead: the apsides deck against the same flight ended by a clock
    // criterion at the same time (no crossings to locate, same print interval).
    let clock_only = deck_with(
        "orbit_apsides.toml",
        &["phase.10.end=[{ var = \"t_s\", op = \"reach\", value = 67364.70199288978 }]", "phase.20.repeat.count=1"],
    );
    group.bench_function("orbit_apsides_clock_only_same_span", |b| {
        b.iter(|| mats::mission::run(black_box(&clock_only), &mut NullSink).expect("deck runs"))
    });
    group.finish();
}

criterion_group!(benches, missions);
criterion_main!(benches);
