//! An external guidance node for `mats run DECK --ros`: answers every
//! `mats_msgs/GuidanceQuery` on `<ns>/<vehicle>/guidance/query` with a
//! `mats_msgs/GuidanceCommand` on `<ns>/<vehicle>/guidance/command`, carrying the query's
//! sequence number. It uses only ros2-client and the `mats_msgs` mirrors; any ROS 2 node
//! (rclcpp, rclpy: see `guidance_node.py`) speaking the same two topics works the same.
//!
//! Steering law (a linear-tangent pitch program, kept simple on purpose): the pitch angle θ
//! above the local horizontal follows `tan θ = tan θ0 − k·t`, t the time since the phase
//! started, clamped to [0°, 90°]; the body x axis (the nose) is
//! `cos θ · h + sin θ · u`, where `u = r/|r|` is the geocentric up direction and `h` the
//! horizontal direction of the launch azimuth (`cos az · north + sin az · east`, north/east
//! from the inertial z axis). Body y is `x × u` (horizontal, to the right of the flight plane),
//! body z completes the right-handed frame (down when level). The command is that attitude
//! (body → integration frame) as a quaternion; throttles and engines are left unchanged.
//! The handshake (sequence 0) is answered with `ATTITUDE_NONE`.
//!
//! ```sh
//! cargo run --example guidance_node -- --vehicle ascent --pitch0-deg 85 --tan-rate-per-s 0.05
//! ```

use anyhow::Context as _;
use clap::Parser;
use futures::StreamExt;
use mats::interface::geometry_msgs::Quaternion;
use mats::interface::mats_msgs::{GuidanceCommand, GuidanceQuery};
use mats::ros::{command_qos, dds_context, query_qos};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use ros2_client::{MessageTypeName, Name, NodeName, NodeOptions};
use std::time::Duration;

/// Command-line arguments.
#[derive(Parser, Debug)]
#[command(about = "mats guidance node: linear-tangent pitch program over the lockstep topics")]
struct Args {
    /// Topic namespace of mats (its `--ros` namespace).
    #[arg(long, default_value = "/mats")]
    namespace: String,
    /// Vehicle to guide (its name in the deck).
    #[arg(long)]
    vehicle: String,
    /// DDS domain id (ROS_DOMAIN_ID).
    #[arg(long, default_value_t = 0)]
    domain: u16,
    /// Keep all DDS traffic on 127.0.0.1.
    #[arg(long)]
    loopback: bool,
    /// Initial pitch θ0 above the local horizontal, deg.
    #[arg(long, default_value_t = 85.0)]
    pitch0_deg: f64,
    /// Rate k of the tangent of the pitch angle, 1/s.
    #[arg(long, default_value_t = 0.05)]
    tan_rate_per_s: f64,
    /// Launch azimuth, deg clockwise from north.
    #[arg(long, default_value_t = 90.0)]
    azimuth_deg: f64,
    /// Stop after this many answered queries (0: run until Ctrl-C).
    #[arg(long, default_value_t = 0)]
    max_queries: u64,
}

/// The commanded attitude (body → integration frame) for position `r_m` at time `t_s` since
/// the phase start.
fn steer(args: &Args, r_m: &Vector3<f64>, t_s: f64) -> UnitQuaternion<f64> {
    let up = r_m.normalize();
    let east = {
        let e = Vector3::z().cross(&up);
        if e.norm() > 1e-9 {
            e.normalize()
        } else {
            Vector3::x()
        }
    };
    let north = up.cross(&east);
    let az = args.azimuth_deg.to_radians();
    let h = north * az.cos() + east * az.sin();
    let tan_theta = args.pitch0_deg.to_radians().tan() - args.tan_rate_per_s * t_s;
    let theta = tan_theta.atan().clamp(0.0, std::f64::consts::FRAC_PI_2);
    let x = h * theta.cos() + up * theta.sin();
    let y = x.cross(&up).normalize();
    let z = x.cross(&y);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[x, y, z]))
}

/// The answer to one query.
fn answer(args: &Args, q: &GuidanceQuery) -> GuidanceCommand {
    let mut c = GuidanceCommand { header: q.header.clone(), sequence: q.sequence, ..GuidanceCommand::default() };
    if q.interrupt != GuidanceQuery::HANDSHAKE {
        let att = steer(args, &Vector3::from(q.state.position_m), q.state.time_since_phase_start_s);
        c.attitude_mode = GuidanceCommand::ATTITUDE_QUATERNION;
        c.attitude = Quaternion { x: att.i, y: att.j, z: att.k, w: att.w };
    }
    c
}

#[tokio::main(flavor = "current_thread")]
async fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let ctx = dds_context(args.domain, args.loopback)?;
    let options = NodeOptions::new().enable_rosout(false).start_parameter_services(false);
    let mut node = ctx.new_node(NodeName::new(&args.namespace, "guidance")?, options)?;
    tokio::spawn(node.spinner()?.spin());
    let ns = format!("{}/{}/guidance", args.namespace, args.vehicle);
    let qos = query_qos(Duration::from_millis(100));
    let query_topic =
        node.create_topic(&Name::new(&ns, "query")?, MessageTypeName::new("mats_msgs", "GuidanceQuery"), &qos)?;
    let queries = node.create_subscription::<GuidanceQuery>(&query_topic, Some(qos))?;
    let command_topic = node.create_topic(
        &Name::new(&ns, "command")?,
        MessageTypeName::new("mats_msgs", "GuidanceCommand"),
        &command_qos(),
    )?;
    let commands = node.create_publisher::<GuidanceCommand>(&command_topic, Some(command_qos()))?;
    eprintln!("guidance_node: answering {ns}/query on domain {}", args.domain);
    let stream = queries.async_stream();
    futures::pin_mut!(stream);
    let mut answered = 0u64;
    loop {
        tokio::select! {
            item = stream.next() => match item {
                Some(Ok((q, _))) => {
                    commands.publish(answer(&args, &q)).map_err(|e| e.forget_data()).context("publishing a command")?;
                    answered += 1;
                    if args.max_queries > 0 && answered >= args.max_queries {
                        break;
                    }
                }
                Some(Err(e)) => eprintln!("guidance_node: unreadable query skipped: {e}"),
                None => break,
            },
            _ = tokio::signal::ctrl_c() => break,
        }
    }
    eprintln!("guidance_node: answered {answered} queries");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(pitch0_deg: f64, k: f64, azimuth_deg: f64) -> Args {
        Args {
            namespace: "/mats".into(),
            vehicle: "v".into(),
            domain: 0,
            loopback: true,
            pitch0_deg,
            tan_rate_per_s: k,
            azimuth_deg,
            max_queries: 0,
        }
    }

    #[test]
    fn steering_follows_the_linear_tangent_law() {
        // On the equator at longitude 0: up = +x, east = +y, north = +z.
        let r = Vector3::new(6.378e6, 0.0, 0.0);
        let a = args(85.0, 0.05, 90.0);
        for t in [0.0, 60.0, 150.0, 300.0] {
            let nose = steer(&a, &r, t) * Vector3::x();
            let theta = (85f64.to_radians().tan() - 0.05 * t).atan().max(0.0);
            let expected = Vector3::new(theta.sin(), theta.cos(), 0.0);
            assert!((nose - expected).norm() < 1e-12, "t = {t}: {nose:?} vs {expected:?}");
        }
        // Level flight: body z points down (−up).
        let z = steer(&a, &r, 1e4) * Vector3::z();
        assert!((z + Vector3::x()).norm() < 1e-12, "{z:?}");
    }
}
