//! Lockstep round trip over loopback DDS, Rust ↔ Rust: `RosGuidanceLink::exchange` against a
//! ros2-client peer on its own thread (its own participant, as a separate node would have)
//! that answers every query at once.
//!
//! First prints the latency distribution of 5,000 exchanges (median, p99, max) and the
//! interrupts per second, bare and with the telemetry the engine publishes at each interrupt
//! (`/clock`, state, odom, `/tf`); then criterion measures the bare exchange. Run:
//! `cargo bench --bench lockstep`. Target: ≥ 5,000 interrupts/s.

use criterion::Criterion;
use futures::StreamExt;
use mats::body::CentralBody;
use mats::cosim::{GuidanceLink, GuidanceQuery, InterruptKind, LinkAnswer};
use mats::interface::mats_msgs::{self, GuidanceCommand, VehicleState};
use mats::ros::{
    command_qos, dds_context, fill_vehicle_state, query_qos, RosConfig, RosGuidanceLink, RosNode, StateInput,
};
use mats::vars::{Derived, Sample};
use nalgebra::{UnitQuaternion, Vector3};
use ros2_client::{MessageTypeName, Name, NodeName, NodeOptions};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

const DOMAIN: u16 = 90;
const SAMPLES: usize = 5_000;

/// The echo peer: answers every query with its sequence number, until `stop`.
fn spawn_peer(stop: Arc<AtomicBool>) -> std::thread::JoinHandle<()> {
    std::thread::spawn(move || {
        let rt = tokio::runtime::Builder::new_current_thread().enable_all().build().expect("peer runtime");
        rt.block_on(async move {
            let ctx = dds_context(DOMAIN, true).expect("peer participant");
            let opts = NodeOptions::new().enable_rosout(false).start_parameter_services(false);
            let mut node = ctx.new_node(NodeName::new("/mats", "bench_peer").expect("name"), opts).expect("peer node");
            tokio::spawn(node.spinner().expect("spinner").spin());
            let ns = "/mats/bench/guidance";
            let qq = query_qos(Duration::from_millis(100));
            let qt = node.create_topic(&Name::new(ns, "query").expect("name"), MessageTypeName::new("mats_msgs", "GuidanceQuery"), &qq).expect("topic");
            let sub = node.create_subscription::<mats_msgs::GuidanceQuery>(&qt, Some(qq)).expect("reader");
            let ct = node.create_topic(&Name::new(ns, "command").expect("name"), MessageTypeName::new("mats_msgs", "GuidanceCommand"), &command_qos()).expect("topic");
            let publ = node.create_publisher::<GuidanceCommand>(&ct, Some(command_qos())).expect("writer");
            let stream = sub.async_stream();
            futures::pin_mut!(stream);
            let mut tick = tokio::time::interval(Duration::from_millis(50));
            while !stop.load(Ordering::Relaxed) {
                tokio::select! {
                    Some(Ok((q, _))) = stream.next() => {
                        let c = GuidanceCommand { header: q.header, sequence: q.sequence, attitude_mode: GuidanceCommand::ATTITUDE_QUATERNION, attitude: q.state.attitude, ..GuidanceCommand::default() };
                        publ.publish(c).expect("answer");
                    }
                    _ = tick.tick() => {}
                }
            }
        });
    })
}

struct Rig {
    node: RosNode,
    link: RosGuidanceLink,
    d: Derived,
    seq: u64,
    wire: VehicleState,
}

fn query(seq: u64, d: &Derived) -> GuidanceQuery<'_> {
    GuidanceQuery {
        sequence: seq,
        kind: if seq == 0 { InterruptKind::Handshake } else { InterruptKind::Periodic },
        vehicle: "bench",
        phase: 10,
        state: d,
        attitude: UnitQuaternion::identity(),
        body_rates_rad_s: Vector3::zeros(),
        sensed_accel_body_m_s2: Vector3::zeros(),
    }
}

impl Rig {
    /// One interrupt: optionally the telemetry, then the exchange.
    fn interrupt(&mut self, telemetry: bool) {
        if telemetry {
            let input = StateInput {
                vehicle: "bench",
                phase: 10,
                d: &self.d,
                attitude: UnitQuaternion::identity(),
                body_rates_rad_s: Vector3::zeros(),
                sensed_accel_body_m_s2: Vector3::zeros(),
            };
            fill_vehicle_state(&mut self.wire, &input, "j2000", "").expect("state");
            self.node.publish_clock(self.d.s.t_s).expect("clock");
            self.node.publish_state(&self.wire, None).expect("state");
        }
        let q = query(self.seq, &self.d);
        let a = self.link.exchange(&q, 5.0).expect("exchange");
        assert!(
            matches!(a, LinkAnswer::Command(ref c) if c.sequence == self.seq),
            "query {} answered with {a:?}",
            self.seq
        );
        self.seq += 1;
    }
}

fn report(rig: &mut Rig, telemetry: bool) {
    let mut t = Vec::with_capacity(SAMPLES);
    let start = Instant::now();
    for _ in 0..SAMPLES {
        let t0 = Instant::now();
        rig.interrupt(telemetry);
        t.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    let total_s = start.elapsed().as_secs_f64();
    t.sort_by(f64::total_cmp);
    let pct = |p: f64| t[((t.len() - 1) as f64 * p).round() as usize];
    println!(
        "lockstep {}: {SAMPLES} interrupts, median {:.1} µs, p99 {:.1} µs, max {:.1} µs, {:.0} interrupts/s",
        if telemetry { "with telemetry (clock, state, odom, tf)" } else { "bare exchange" },
        pct(0.5),
        pct(0.99),
        t[t.len() - 1],
        SAMPLES as f64 / total_s,
    );
}

fn main() {
    let stop = Arc::new(AtomicBool::new(false));
    let peer = spawn_peer(Arc::clone(&stop));
    let cfg = RosConfig { domain_id: DOMAIN, loopback_only: true, ..RosConfig::default() };
    let mut node = RosNode::start(cfg).expect("node");
    let link = node.guidance_link("bench").expect("link");
    let body = CentralBody::earth_wgs84();
    let d = Derived::new(
        &Sample::kinematic(1.0, 0.0, Vector3::new(6.6e6, 0.0, 0.0), Vector3::new(0.0, 7.8e3, 0.0), 1e3),
        &body,
    );
    let mut rig = Rig { node, link, d, seq: 0, wire: VehicleState::default() };
    let q = query(0, &rig.d);
    assert!(matches!(rig.link.exchange(&q, 20.0).expect("handshake"), LinkAnswer::Command(_)), "no peer");
    rig.seq = 1;
    for _ in 0..500 {
        rig.interrupt(false); // warm up
    }
    report(&mut rig, false);
    report(&mut rig, true);
    let mut c = Criterion::default().configure_from_args();
    c.bench_function("lockstep_round_trip_rust_peer", |b| b.iter(|| rig.interrupt(false)));
    c.final_summary();
    println!("link counters: {:?}", rig.link.stats());
    stop.store(true, Ordering::Relaxed);
    drop(rig);
    let _ = peer.join();
}
