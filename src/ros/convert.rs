//! Between the engine's types and the wire messages: the state and query mats sends, and the
//! decoding of the command it receives (decoding only: the engine validates with
//! [`Command::validate`]).

use super::{time_from_s, RosError};
use crate::cosim::{Command, GuidanceQuery};
use crate::interface::geometry_msgs::Quaternion;
use crate::interface::mats_msgs::{self, GuidanceCommand, VehicleState};
use crate::interface::InterfaceError;
use crate::vars::Derived;
use nalgebra::{UnitQuaternion, Vector3};

/// What a [`VehicleState`] is built from: the engine's state and its attitude.
#[derive(Debug, Clone, Copy)]
pub struct StateInput<'a> {
    /// Vehicle name.
    pub vehicle: &'a str,
    /// Active phase id.
    pub phase: u32,
    /// The state and everything derived from it.
    pub d: &'a Derived,
    /// Attitude, body → integration frame.
    pub attitude: UnitQuaternion<f64>,
    /// Body angular rates, rad/s, body axes.
    pub body_rates_rad_s: Vector3<f64>,
    /// Sensed (non-gravitational) acceleration, m/s², body axes.
    pub sensed_accel_body_m_s2: Vector3<f64>,
}

fn xyz(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Wire quaternion (x, y, z, w) of a rotation.
pub(crate) fn wire_quaternion(q: &UnitQuaternion<f64>) -> Quaternion {
    let c = q.quaternion().coords; // nalgebra stores (i, j, k, w)
    Quaternion { x: c[0], y: c[1], z: c[2], w: c[3] }
}

/// Writes `src` into `out`, reusing its strings' capacity: stamp = `d.s.t_s` rounded to the
/// nanosecond, `frame_id`, and `epoch` (the absolute epoch label of the stamp; may be empty).
/// Dynamic pressure is 0.5 ρ V² with the true airspeed; Mach is [`crate::vars::Sample::mach`].
pub fn fill_vehicle_state(
    out: &mut VehicleState,
    src: &StateInput,
    frame_id: &str,
    epoch: &str,
) -> Result<(), RosError> {
    let s = &src.d.s;
    out.header.stamp = time_from_s(s.t_s)?;
    set_str(&mut out.header.frame_id, frame_id);
    set_str(&mut out.vehicle, src.vehicle);
    out.phase = src.phase;
    out.time_since_phase_start_s = s.t_s - s.t_phase_start_s;
    set_str(&mut out.epoch, epoch);
    out.position_m = xyz(&s.r_m);
    out.velocity_m_s = xyz(&s.v_m_s);
    out.attitude = wire_quaternion(&src.attitude);
    out.body_rates_rad_s = xyz(&src.body_rates_rad_s);
    out.mass_kg = s.mass_kg;
    out.latitude_deg = src.d.geo.lat_rad.to_degrees();
    out.longitude_deg = src.d.geo.lon_rad.to_degrees();
    out.altitude_m = src.d.geo.alt_m;
    out.velocity_ned_m_s = xyz(&src.d.v_ned_m_s);
    out.mach = s.mach();
    out.dynamic_pressure_pa = 0.5 * s.air.density_kg_m3 * s.airspeed_m_s * s.airspeed_m_s;
    out.sensed_acceleration_body_m_s2 = xyz(&src.sensed_accel_body_m_s2);
    Ok(())
}

fn set_str(out: &mut String, s: &str) {
    if out != s {
        out.clear();
        out.push_str(s);
    }
}

/// Writes the wire query of `q` into `out` (see [`fill_vehicle_state`] for the state).
/// `timeout_s` is what the engine waits (0 = no limit); `engine_count` the length the answer's
/// arrays must have when not empty.
pub fn fill_query(
    out: &mut mats_msgs::GuidanceQuery,
    q: &GuidanceQuery,
    frame_id: &str,
    epoch: &str,
    engine_count: u32,
    timeout_s: f64,
) -> Result<(), RosError> {
    let input = StateInput {
        vehicle: q.vehicle,
        phase: q.phase,
        d: q.state,
        attitude: q.attitude,
        body_rates_rad_s: q.body_rates_rad_s,
        sensed_accel_body_m_s2: q.sensed_accel_body_m_s2,
    };
    fill_vehicle_state(&mut out.state, &input, frame_id, epoch)?;
    out.header.stamp = out.state.header.stamp;
    set_str(&mut out.header.frame_id, frame_id);
    out.sequence = q.sequence;
    out.interrupt = q.kind.code();
    out.engine_count = engine_count;
    out.timeout_s = timeout_s;
    Ok(())
}

/// Decodes a wire command into the engine's [`Command`] (the recorder's decoding, one place):
/// see [`crate::record::command_from_wire`].
pub fn command_from_wire(c: GuidanceCommand) -> Result<Command, InterfaceError> {
    crate::record::command_from_wire(c)
}
