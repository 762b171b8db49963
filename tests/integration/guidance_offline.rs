//! Guidance interrupts through the offline command script (`[[command]]`): the same path a
//! live ROS 2 node uses, without ROS. Checks when interrupts happen, that commands are applied
//! and held, that a phase request ends the phase, that invalid commands follow the policy, and
//! that the same commands give a bit-identical trajectory.

use mats::mission::{PhaseEventKind, PhaseEventRecord, RunError};

use crate::common;
use common::Events;

const DECK: &str = r#"
[mission]
name = "guided"
epoch = "2000-01-01T12:00:00 TT"
[vehicle.r]
mass_kg = 1000.0
propellant_kg = 600.0
[[vehicle.r.engines]]
name = "e"
thrust_vac_n = 10000.0
isp_vac_s = 300.0
[vehicle.r.initial.cartesian]
r_m = [1.0e11, 0.0, 0.0]
v_m_s = [0.0, 0.0, 0.0]
[phase.10]
integrator = "dopri54"
rel_tol = 1e-12
gravity = { model = "none" }
drag = false
engines_on = true
steering = { law = "inertial_hold" }
guidance = { every_s = 1.0, at_phase_start = true, timeout_s = 1.0, on_timeout = "abort" }
end = [{ var = "t_phase_s", op = "reach", value = 10.0 }]
[[command]]
sequence = 1
attitude_quat = [0.7071067811865476, 0.0, 0.0, 0.7071067811865476]
throttle = [0.5]
[[command]]
sequence = 3
end_phase = true
"#;

fn run(text: &str) -> Result<(mats::mission::RunSummary, Vec<PhaseEventRecord>), RunError> {
    let m = mats::deck::load_str(text, "guided.toml", &[]).unwrap();
    let mut ev = Events::default();
    let s = mats::mission::run(&m, &mut ev)?;
    Ok((s, ev.0))
}

#[test]
fn scripted_commands_are_applied_held_and_end_the_phase() {
    let (s, events) = run(DECK).unwrap();
    let f = &s.finals[0].1;
    // Interrupts at t = 0 (phase start, seq 1), 1 s (seq 2), 2 s (seq 3 ends the phase).
    assert_eq!(f.t_s, 2.0);
    let interrupts = events.iter().filter(|e| e.kind == PhaseEventKind::Interrupt).count();
    assert_eq!(interrupts, 3);
    assert!(events.iter().any(|e| e.kind == PhaseEventKind::Jump));
    // Thrust 5 kN along the commanded attitude's body x, i.e. the inertial +y axis (a 90°
    // rotation about z), for 2 s: Δv = Isp g0 ln(m0/m1) with ṁ = 5000/(300 g0).
    let mdot: f64 = 5000.0 / (300.0 * 9.806_65);
    let dv = 300.0 * 9.806_65 * (1000.0f64 / (1000.0 - 2.0 * mdot)).ln();
    assert!(f.v_m_s[0].abs() < 1e-9 && f.v_m_s[2].abs() < 1e-12, "{:?}", f.v_m_s);
    assert!((f.v_m_s[1] - dv).abs() < 1e-9 * dv, "{} vs {dv}", f.v_m_s[1]);
    assert!((f.mass_kg - (1000.0 - 2.0 * mdot)).abs() < 1e-9);
}

#[test]
fn same_commands_give_bit_identical_trajectories() {
    let (a, _) = run(DECK).unwrap();
    let (b, _) = run(DECK).unwrap();
    let (fa, fb) = (&a.finals[0].1, &b.finals[0].1);
    assert_eq!(fa.r_m.map(f64::to_bits), fb.r_m.map(f64::to_bits));
    assert_eq!(fa.v_m_s.map(f64::to_bits), fb.v_m_s.map(f64::to_bits));
    assert_eq!(fa.mass_kg.to_bits(), fb.mass_kg.to_bits());
}

#[test]
fn invalid_command_is_rejected_and_the_policy_applies() {
    // A jump to a phase that does not exist: rejected at the interrupt; policy abort stops the
    // run with the reason; policy hold keeps going.
    let bad = DECK.replace("sequence = 3\nend_phase = true", "sequence = 2\njump_to_phase = 99");
    let err = run(&bad).unwrap_err().to_string();
    assert!(err.contains("interrupt 2") && err.contains("unknown phase 99") && err.contains("abort"), "{err}");
    let hold = bad.replace("on_timeout = \"abort\"", "on_timeout = \"hold\"");
    let (s, events) = run(&hold).unwrap();
    assert_eq!(s.finals[0].1.t_s, 10.0);
    assert!(events.iter().any(|e| e.kind == PhaseEventKind::CommandRejected));
    // A non-unit quaternion in the deck is refused at load.
    let nonunit = DECK.replace("0.7071067811865476, 0.0, 0.0, 0.7071067811865476", "1.0, 0.0, 0.0, 1.0");
    let e = mats::deck::load_str(&nonunit, "guided.toml", &[]).unwrap_err().to_string();
    assert!(e.contains("quaternion norm"), "{e}");
}
