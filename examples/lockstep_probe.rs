//! Drives `mats::ros::RosGuidanceLink` the way the engine's interrupt loop does, for the
//! interop test (`tests/python/test_ros_interop.py`) until `mats run DECK --ros` replaces it:
//! a handshake, then `--count` periodic queries with synthetic states, printing one JSON line
//! per exchange on stdout (the decoded command, whether it validates, the wall time waited)
//! and a summary line with the link's counters. With `--telemetry` it also publishes, as the
//! engine does at an interrupt, `/clock` and the vehicle's state (state, odom, /tf, and the
//! launch-site frame on /tf_static) before each query, and RUN_START / RUN_END events.
//!
//! Query `seq` (1-based) carries: t = 0.5·seq s, phase 10, position (R + 1000·seq m, 0, 0),
//! velocity (0, 7000 + seq, 0) m/s, attitude = rotation of 0.01·seq rad about body y, body
//! rates (0, 0.001·seq, 0) rad/s, engine count `--engines`.
//!
//! ```sh
//! cargo run --example lockstep_probe -- --domain 7 --loopback --count 100
//! ```

use clap::Parser;
use mats::body::CentralBody;
use mats::cosim::{AttitudeCommand, GuidanceLink, GuidanceQuery, InterruptKind, LinkAnswer, PhaseRequest};
use mats::interface::builtin_interfaces::Time;
use mats::interface::mats_msgs::{PhaseEvent, VehicleState};
use mats::interface::std_msgs::Header;
use mats::ros::{fill_vehicle_state, RosConfig, RosNode, StateInput};
use mats::vars::{Derived, Sample};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use serde_json::json;
use std::time::Instant;

/// Command-line arguments.
#[derive(Parser, Debug)]
struct Args {
    /// Topic namespace.
    #[arg(long, default_value = "/mats")]
    namespace: String,
    /// Vehicle name.
    #[arg(long, default_value = "probe")]
    vehicle: String,
    /// DDS domain id.
    #[arg(long, default_value_t = 0)]
    domain: u16,
    /// Keep DDS on 127.0.0.1.
    #[arg(long)]
    loopback: bool,
    /// Queries after the handshake.
    #[arg(long, default_value_t = 20)]
    count: u64,
    /// Timeout of each query, s (0: none).
    #[arg(long, default_value_t = 5.0)]
    timeout_s: f64,
    /// Timeout of the handshake, s.
    #[arg(long, default_value_t = 20.0)]
    handshake_timeout_s: f64,
    /// Engines of the synthetic vehicle.
    #[arg(long, default_value_t = 2)]
    engines: u32,
    /// Stop at the first query that is not answered.
    #[arg(long)]
    stop_on_failure: bool,
    /// Publish clock, state, odom, tf and events too.
    #[arg(long)]
    telemetry: bool,
}

fn event(vehicle: &str, t_s: f64, kind: u8) -> anyhow::Result<PhaseEvent> {
    let stamp = Time::from_nanos((t_s * 1e9).round() as i64)?;
    Ok(PhaseEvent {
        header: Header { stamp, frame_id: "j2000".into() },
        vehicle: vehicle.into(),
        phase: 10,
        next_phase: 10,
        kind,
        criterion: String::new(),
        detail: "lockstep probe".into(),
    })
}

fn command_json(c: &mats::cosim::Command) -> serde_json::Value {
    // NaN is not JSON: non-finite numbers are written as strings ("NaN", "inf").
    let num = |x: f64| if x.is_finite() { json!(x) } else { json!(x.to_string()) };
    let attitude = match c.attitude {
        AttitudeCommand::Hold => json!({"mode": "hold"}),
        AttitudeCommand::Quaternion(q) => {
            json!({"mode": "quaternion", "w": num(q.w), "x": num(q.i), "y": num(q.j), "z": num(q.k)})
        }
        AttitudeCommand::BodyRates(w) => json!({"mode": "body_rates", "rates": [num(w.x), num(w.y), num(w.z)]}),
    };
    let phase_request = match c.phase_request {
        PhaseRequest::None => json!("none"),
        PhaseRequest::EndPhase => json!("end_phase"),
        PhaseRequest::Jump(p) => json!({"jump": p}),
    };
    json!({
        "sequence": c.sequence,
        "attitude": attitude,
        "throttle": c.throttle.iter().map(|&x| num(x)).collect::<Vec<_>>(),
        "engine_on": c.engine_on,
        "phase_request": phase_request,
    })
}

fn outcome(a: &LinkAnswer) -> &'static str {
    match a {
        LinkAnswer::Command(_) => "command",
        LinkAnswer::Timeout => "timeout",
        LinkAnswer::Disconnected => "disconnected",
        LinkAnswer::Keep => "keep",
    }
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let cfg = RosConfig {
        namespace: args.namespace.clone(),
        domain_id: args.domain,
        loopback_only: args.loopback,
        timeout_s: args.timeout_s,
        ..RosConfig::default()
    };
    let mut node = RosNode::start(cfg)?;
    let mut link = node.guidance_link(&args.vehicle)?;
    link.set_engine_count(args.engines);
    link.set_epoch_label(Box::new(|t_s, out| out.push_str(&format!("T+{t_s:.3} s"))));
    let body = CentralBody::earth_wgs84();
    let r0 = body.ellipsoid.a_m;
    let state = |seq: u64| {
        let r = Vector3::new(r0 + 1000.0 * seq as f64, 0.0, 0.0);
        let v = Vector3::new(0.0, 7000.0 + seq as f64, 0.0);
        Derived::new(&Sample::kinematic(0.5 * seq as f64, 0.0, r, v, 1000.0), &body)
    };
    let mut failures = 0u64;
    let mut wire_state = VehicleState::default();
    if args.telemetry {
        node.add_vehicle(&args.vehicle)?;
        node.publish_event(&event(&args.vehicle, 0.0, PhaseEvent::RUN_START)?)?;
    }
    for seq in 0..=args.count {
        let d = state(seq);
        let q = GuidanceQuery {
            sequence: seq,
            kind: if seq == 0 { InterruptKind::Handshake } else { InterruptKind::Periodic },
            vehicle: &args.vehicle,
            phase: 10,
            state: &d,
            attitude: UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.01 * seq as f64),
            body_rates_rad_s: Vector3::new(0.0, 0.001 * seq as f64, 0.0),
            sensed_accel_body_m_s2: Vector3::new(20.0, 0.0, 0.0),
        };
        if args.telemetry {
            let input = StateInput {
                vehicle: q.vehicle,
                phase: q.phase,
                d: &d,
                attitude: q.attitude,
                body_rates_rad_s: q.body_rates_rad_s,
                sensed_accel_body_m_s2: q.sensed_accel_body_m_s2,
            };
            fill_vehicle_state(&mut wire_state, &input, "j2000", &format!("T+{:.3} s", d.s.t_s))?;
            let m = body.rotation.inertial_to_body(d.s.t_s);
            let inertial_to_ecef = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
            node.publish_clock(d.s.t_s)?;
            node.publish_state(&wire_state, Some(&inertial_to_ecef))?;
        }
        let timeout = if seq == 0 { args.handshake_timeout_s } else { args.timeout_s };
        let t0 = Instant::now();
        let a = link.exchange(&q, timeout)?;
        let elapsed_s = t0.elapsed().as_secs_f64();
        let mut line = json!({
            "event": if seq == 0 { "handshake" } else { "exchange" },
            "seq": seq,
            "outcome": outcome(&a),
            "elapsed_s": elapsed_s,
            "discarded": link.discarded(),
            "query_attitude": {"w": q.attitude.w, "x": q.attitude.i, "y": q.attitude.j, "z": q.attitude.k},
        });
        if let LinkAnswer::Command(c) = &a {
            line["command"] = command_json(c);
            line["valid"] = match c.clone().validate(args.engines as usize, |p| p == 10 || p == 20) {
                Ok(_) => json!(true),
                Err(e) => {
                    line["error"] = json!(e.to_string());
                    json!(false)
                }
            };
        } else {
            failures += 1;
        }
        println!("{line}");
        if failures > 0 && args.stop_on_failure {
            break;
        }
    }
    if args.telemetry {
        node.publish_event(&event(&args.vehicle, 0.5 * args.count as f64, PhaseEvent::RUN_END)?)?;
        // Let reliable readers fetch the last samples before the participant goes away.
        std::thread::sleep(std::time::Duration::from_millis(500));
    }
    let s = link.stats();
    println!(
        "{}",
        json!({
            "event": "summary", "exchanges": s.exchanges, "answered": s.answered, "timeouts": s.timeouts,
            "disconnects": s.disconnects, "stale": s.stale, "malformed": s.malformed,
            "handshake_queries": s.handshake_queries, "handshake_done": s.handshake_done,
        })
    );
    Ok(())
}
