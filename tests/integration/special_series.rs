//! Special phase series (the paper's adjunct series): at the end of a phase the state is
//! preserved, a series of phases is flown from it, then the state is restored and the mission
//! goes on. Checked: the main trajectory is bit-identical with and without the series; the
//! series flies exactly what the same phases flown in line would; series nest; bad series are
//! deck errors.

use mats::mission::{PhaseEventKind, RunSummary};

/// A burn (phase 10), a coast (20) and a second burn (30); phase 10's end state is also
/// followed, in a special series, by a longer burn (100) and a coast to apoapsis (110).
const DECK: &str = r#"
[mission]
name = "special"
epoch = "2000-01-01T12:00:00 TT"

[vehicle.sat]
mass_kg = 1000.0
propellant_kg = 600.0
[[vehicle.sat.engines]]
name = "e"
thrust_vac_n = 4000.0
isp_vac_s = 300.0
[vehicle.sat.initial.keplerian]
sma_km = 6778.0
ecc = 0.001
inc_deg = 51.6
raan_deg = 10.0
argp_deg = 20.0
ta_deg = 30.0

[phase.10]
engines_on = true
steering = { law = "inertial_velocity" }
drag = false
print_interval_s = 20.0
duration_s = 60.0
special = { first = 100, through = 110 }

[phase.20]
engines_on = false
duration_s = 2000.0

[phase.30]
engines_on = true
duration_s = 30.0

[phase.100]
engines_on = true
duration_s = 120.0

[phase.110]
engines_on = false
end = [{ var = "fpa_deg", op = "fall", value = 0.0 }]
"#;

fn run(text: &str) -> (RunSummary, Vec<(u32, mats::vars::Derived)>) {
    let m = mats::deck::load_str(text, "special.toml", &[]).expect("deck loads");
    let mut sink = Phased::default();
    let s = mats::mission::run(&m, &mut sink).expect("runs");
    (s, sink.0)
}

/// Print points with their phase.
#[derive(Default)]
struct Phased(Vec<(u32, mats::vars::Derived)>);

impl mats::mission::Sink for Phased {
    fn print_point(&mut self, p: &mats::mission::run::PrintPoint) -> std::io::Result<()> {
        self.0.push((p.phase, *p.d));
        Ok(())
    }
    fn event(&mut self, _e: &mats::mission::PhaseEventRecord) -> std::io::Result<()> {
        Ok(())
    }
}

fn end_of(s: &RunSummary, phase: u32) -> &mats::vars::Derived {
    &s.phase_ends.iter().find(|e| e.phase == phase).unwrap_or_else(|| panic!("phase {phase} ended")).d
}

#[test]
fn val_special_series_leaves_the_main_trajectory_bit_identical() {
    let (with, points) = run(DECK);
    let main_only = &DECK[..DECK.find("[phase.100]").expect("series phases")];
    let without = main_only.replace("special = { first = 100, through = 110 }\n", "");
    let (plain, plain_points) = run(&without);
    assert_eq!(with.finals, plain.finals, "the main trajectory changed");
    let main: Vec<_> = points.iter().filter(|(p, _)| *p < 100).map(|(p, d)| (*p, d.s.t_s, d.s.r_m)).collect();
    let reference: Vec<_> = plain_points.iter().map(|(p, d)| (*p, d.s.t_s, d.s.r_m)).collect();
    assert_eq!(main, reference, "main print points differ");
    // The series flew: 120 s more of burning, then up to apoapsis.
    let (burn, apo) = (end_of(&with, 100), end_of(&with, 110));
    let back = with.events.iter().find(|e| e.phase == 110 && e.kind == PhaseEventKind::PhaseEnd).expect("event");
    assert_eq!(back.t_s, apo.s.t_s, "the series' last phase ends at its own time");
    assert!(back.detail.as_deref().is_some_and(|d| d.ends_with("state of phase 10 at t = 60 s restored")), "{back:?}");
    assert_eq!(burn.s.t_s, 180.0);
    assert!(apo.fpa_rad.to_degrees().abs() < 1e-6 && apo.s.t_s > burn.s.t_s, "{:?}", (apo.s.t_s, apo.fpa_rad));
}

#[test]
fn val_special_series_flies_what_the_phases_fly_in_line() {
    let (with, _) = run(DECK);
    // The same phases in line: 10 goes straight on to 100 and 110.
    let in_line = DECK.replace("special = { first = 100, through = 110 }\n", "next = 100\n");
    let (line, _) = run(&in_line);
    assert_eq!(line.phase_ends.iter().map(|e| e.phase).collect::<Vec<_>>(), vec![10, 100, 110]);
    let (a, b) = (end_of(&with, 110), end_of(&line, 110));
    assert_eq!((a.s.t_s, a.s.r_m, a.s.v_m_s, a.s.mass_kg), (b.s.t_s, b.s.r_m, b.s.v_m_s, b.s.mass_kg));
}

#[test]
fn special_series_nest_and_restore_in_order() {
    // Phase 100 of the series starts its own series 200 (a coast of 500 s).
    let nested = DECK.replace(
        "[phase.110]",
        "special = { first = 200 }\n\n[phase.200]\nengines_on = false\nduration_s = 500.0\n\n[phase.110]",
    );
    let (s, _) = run(&nested);
    let order: Vec<u32> = s.phase_ends.iter().map(|e| e.phase).collect();
    assert_eq!(order, vec![10, 100, 200, 110, 20, 30]);
    let (plain, _) = run(DECK);
    assert_eq!(s.finals, plain.finals, "the main trajectory changed");
    assert_eq!(end_of(&s, 110).s.r_m, end_of(&plain, 110).s.r_m, "the outer series changed");
    assert_eq!(end_of(&s, 200).s.t_s, end_of(&s, 100).s.t_s + 500.0);
}

#[test]
fn bad_special_series_are_deck_errors() {
    for (bad, want) in [
        ("special = { first = 100, through = 90 }", "series end 90 is before its first phase 100"),
        ("special = { first = 5, through = 110 }", "cannot start a special series that contains it"),
        ("special = { first = 100, through = 115 }", "special series phase 115 is not a phase of the same vehicle"),
    ] {
        let text = DECK.replace("special = { first = 100, through = 110 }", bad);
        let err = mats::deck::load_str(&text, "special.toml", &[]).expect_err(bad).to_string();
        assert!(err.contains(want), "{bad}: {err}");
    }
    let overlapping = DECK.replace("[phase.30]\n", "[phase.30]\nspecial = { first = 105, through = 120 }\n")
        + "\n[phase.120]\nduration_s = 1.0\n";
    let err = mats::deck::load_str(&overlapping, "special.toml", &[]).expect_err("overlap").to_string();
    assert!(err.contains("special series 105..=120 overlaps series 100..=110"), "{err}");
}
