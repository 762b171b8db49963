//! Rust mirrors of the `mats_msgs` package (`msg/msg/*.msg`), field for field; see the `.msg`
//! texts for the unit and frame of every field. The `u8` kind fields have typed counterparts
//! ([`EventKind`], [`InterruptKind`], [`AttitudeMode`], [`PhaseRequest`]).

use super::schema::MessageSchema;
use super::standard::geometry_msgs::{Quaternion, QUATERNION};
use super::standard::std_msgs::{Header, HEADER};
use super::{InterfaceError, RosMessage};
use serde::{Deserialize, Serialize};

/// Schema of `mats_msgs/msg/VehicleState`.
pub const VEHICLE_STATE: MessageSchema = MessageSchema {
    name: "mats_msgs/msg/VehicleState",
    text: include_str!("../../msg/msg/VehicleState.msg"),
    deps: &[&HEADER, &QUATERNION],
};

/// Schema of `mats_msgs/msg/PhaseEvent`.
pub const PHASE_EVENT: MessageSchema = MessageSchema {
    name: "mats_msgs/msg/PhaseEvent",
    text: include_str!("../../msg/msg/PhaseEvent.msg"),
    deps: &[&HEADER],
};

/// Schema of `mats_msgs/msg/GuidanceQuery`.
pub const GUIDANCE_QUERY: MessageSchema = MessageSchema {
    name: "mats_msgs/msg/GuidanceQuery",
    text: include_str!("../../msg/msg/GuidanceQuery.msg"),
    deps: &[&HEADER, &VEHICLE_STATE],
};

/// Schema of `mats_msgs/msg/GuidanceCommand`.
pub const GUIDANCE_COMMAND: MessageSchema = MessageSchema {
    name: "mats_msgs/msg/GuidanceCommand",
    text: include_str!("../../msg/msg/GuidanceCommand.msg"),
    deps: &[&HEADER, &QUATERNION],
};

/// Every `mats_msgs` type, in the order of `msg/CMakeLists.txt`.
pub const ALL: [&MessageSchema; 4] = [&VEHICLE_STATE, &PHASE_EVENT, &GUIDANCE_QUERY, &GUIDANCE_COMMAND];

/// State of one vehicle at one instant (`mats_msgs/msg/VehicleState`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleState {
    /// Stamp = sim time since T = 0; frame_id = integration frame name.
    pub header: Header,
    /// Vehicle name from the deck.
    pub vehicle: String,
    /// Active phase number.
    pub phase: u32,
    /// Time since the active phase started, s.
    pub time_since_phase_start_s: f64,
    /// Absolute epoch of the stamp with its time scale, e.g. `1965-03-23T14:24:00 UTC`.
    pub epoch: String,
    /// Position, m, integration frame.
    pub position_m: [f64; 3],
    /// Inertial velocity, m/s, integration frame.
    pub velocity_m_s: [f64; 3],
    /// Rotation body → integration frame.
    pub attitude: Quaternion,
    /// Body angular velocity relative to the integration frame, rad/s, body frame.
    pub body_rates_rad_s: [f64; 3],
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Geodetic latitude, deg, reference ellipsoid.
    pub latitude_deg: f64,
    /// Longitude, deg, east positive, (-180, 180].
    pub longitude_deg: f64,
    /// Height above the reference ellipsoid, m.
    pub altitude_m: f64,
    /// Earth-relative velocity, m/s, local north-east-down frame.
    pub velocity_ned_m_s: [f64; 3],
    /// Mach number (no unit).
    pub mach: f64,
    /// Dynamic pressure, Pa.
    pub dynamic_pressure_pa: f64,
    /// Sensed non-gravitational specific force, m/s², body frame.
    pub sensed_acceleration_body_m_s2: [f64; 3],
}

/// A phase change or other run event (`mats_msgs/msg/PhaseEvent`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseEvent {
    /// Stamp = sim time of the event since T = 0; frame_id = integration frame name.
    pub header: Header,
    /// Vehicle name; empty for run-wide events.
    pub vehicle: String,
    /// Phase the event belongs to.
    pub phase: u32,
    /// Following phase (PHASE_END, CRITERION, JUMP), else equal to `phase`.
    pub next_phase: u32,
    /// One of the [`EventKind`] values.
    pub kind: u8,
    /// Text of the criterion that fired, or empty.
    pub criterion: String,
    /// Free-text detail, may be empty.
    pub detail: String,
}

/// A guidance request at an interrupt (`mats_msgs/msg/GuidanceQuery`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct GuidanceQuery {
    /// Stamp = sim time of the query since T = 0; frame_id = integration frame name.
    pub header: Header,
    /// Query number: 0 for the handshake, then strictly increasing per vehicle.
    pub sequence: u64,
    /// One of the [`InterruptKind`] values.
    pub interrupt: u8,
    /// Engines on the active configuration: the length the answer's arrays must have.
    pub engine_count: u32,
    /// Wall-clock wait before the timeout policy applies, s; 0 = no limit.
    pub timeout_s: f64,
    /// Vehicle state at the interrupt.
    pub state: VehicleState,
}

/// A guidance answer (`mats_msgs/msg/GuidanceCommand`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct GuidanceCommand {
    /// Stamp = sim time of the query answered; frame_id = integration frame name.
    pub header: Header,
    /// Sequence number of the query answered.
    pub sequence: u64,
    /// One of the [`AttitudeMode`] values.
    pub attitude_mode: u8,
    /// Commanded rotation body → integration frame (ATTITUDE_QUATERNION).
    pub attitude: Quaternion,
    /// Commanded body rates, rad/s, body frame (ATTITUDE_BODY_RATES).
    pub body_rates_rad_s: [f64; 3],
    /// Throttle per engine, 0..1; empty = unchanged.
    pub throttle: Vec<f64>,
    /// Engine on/off per engine; empty = unchanged.
    pub engine_on: Vec<bool>,
    /// One of the [`PhaseRequest`] values.
    pub phase_request: u8,
    /// Target phase for PHASE_REQUEST_JUMP.
    pub jump_to_phase: u32,
}

impl RosMessage for VehicleState {
    const SCHEMA: &'static MessageSchema = &VEHICLE_STATE;
}
impl RosMessage for PhaseEvent {
    const SCHEMA: &'static MessageSchema = &PHASE_EVENT;
}
impl RosMessage for GuidanceQuery {
    const SCHEMA: &'static MessageSchema = &GUIDANCE_QUERY;
}
impl RosMessage for GuidanceCommand {
    const SCHEMA: &'static MessageSchema = &GUIDANCE_COMMAND;
}

/// Declares a `u8`-backed enum mirroring a group of `.msg` constants, with the constants as
/// associated items of the message struct and a checked conversion from `u8`.
macro_rules! msg_enum {
    (
        $(#[$meta:meta])* $name:ident for $msg:ident . $field:literal {
            $($(#[$vmeta:meta])* $variant:ident = $konst:ident = $value:literal,)*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[repr(u8)]
        #[non_exhaustive]
        pub enum $name {
            $($(#[$vmeta])* $variant = $value,)*
        }

        impl $name {
            /// Every value, with the `.msg` constant name.
            pub const ALL: &'static [(&'static str, $name)] = &[$((stringify!($konst), $name::$variant),)*];
        }

        impl $msg {
            $(
                #[doc = concat!("`", stringify!($konst), "` value of `", $field, "`.")]
                pub const $konst: u8 = $value;
            )*
        }

        impl From<$name> for u8 {
            fn from(v: $name) -> u8 {
                v as u8
            }
        }

        impl TryFrom<u8> for $name {
            type Error = InterfaceError;
            fn try_from(value: u8) -> Result<Self, InterfaceError> {
                match value {
                    $($value => Ok($name::$variant),)*
                    _ => Err(InterfaceError::UnknownConstant {
                        field: concat!(stringify!($msg), ".", $field),
                        value,
                    }),
                }
            }
        }
    };
}

msg_enum! {
    /// `PhaseEvent.kind`: what happened.
    EventKind for PhaseEvent . "kind" {
        /// A phase began.
        PhaseStart = PHASE_START = 0,
        /// A phase ended.
        PhaseEnd = PHASE_END = 1,
        /// A phase-end criterion was met.
        Criterion = CRITERION = 2,
        /// A stage or mass item was jettisoned.
        Jettison = JETTISON = 3,
        /// An interrupt fired.
        Interrupt = INTERRUPT = 4,
        /// A guidance answer timed out.
        Timeout = TIMEOUT = 5,
        /// A guidance command was refused.
        CommandRejected = COMMAND_REJECTED = 6,
        /// The sequence jumped.
        Jump = JUMP = 7,
        /// The run ended normally.
        RunEnd = RUN_END = 8,
        /// The run stopped on an error.
        Error = ERROR = 9,
        /// The run started.
        RunStart = RUN_START = 10,
    }
}

msg_enum! {
    /// `GuidanceQuery.interrupt`: why the query was sent.
    InterruptKind for GuidanceQuery . "interrupt" {
        /// Handshake before the run.
        Handshake = HANDSHAKE = 0,
        /// Periodic guidance interrupt.
        Periodic = PERIODIC = 1,
        /// A phase has just started.
        PhaseStart = PHASE_START = 2,
        /// A phase is about to end.
        PhaseEnd = PHASE_END = 3,
        /// A phase criterion was crossed.
        Criterion = CRITERION = 4,
    }
}

msg_enum! {
    /// `GuidanceCommand.attitude_mode`: how to read the attitude fields.
    AttitudeMode for GuidanceCommand . "attitude_mode" {
        /// Hold the previous attitude command.
        None = ATTITUDE_NONE = 0,
        /// Command the quaternion in `attitude`.
        Quaternion = ATTITUDE_QUATERNION = 1,
        /// Command the rates in `body_rates_rad_s`.
        BodyRates = ATTITUDE_BODY_RATES = 2,
    }
}

msg_enum! {
    /// `GuidanceCommand.phase_request`: the phase change asked for.
    PhaseRequest for GuidanceCommand . "phase_request" {
        /// No phase change.
        None = PHASE_REQUEST_NONE = 0,
        /// End the active phase now.
        EndPhase = PHASE_REQUEST_END_PHASE = 1,
        /// End the active phase and continue with `jump_to_phase`.
        Jump = PHASE_REQUEST_JUMP = 2,
    }
}
