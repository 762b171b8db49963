//! The messages mats speaks, as plain Rust data: mirrors of the `mats_msgs` package in `msg/`
//! and of the standard ROS 2 messages it publishes (`builtin_interfaces/Time`,
//! `std_msgs/Header`, `geometry_msgs/*`, `nav_msgs/Odometry`, `tf2_msgs/TFMessage`,
//! `rosgraph_msgs/Clock`), each with its `.msg` text as a [`MessageSchema`], and their CDR
//! encoding (the exact bytes of an RTPS payload and of an MCAP `cdr` message).
//!
//! Each struct mirrors its `.msg` file field for field, in order, with serde derives; tests
//! parse every `.msg` text and compare it with what the serde implementation emits, so the two
//! cannot drift. This module is not a ROS node: it has no DDS, no ros2-client and no I/O (the
//! `ros` module adds `impl ros2_client::Message` to these types; `record` writes them to MCAP).

mod cdr;
pub mod mats_msgs;
mod schema;
mod standard;

#[cfg(test)]
mod introspect;
#[cfg(test)]
mod tests;

pub use cdr::{decode_cdr, encode_cdr, encode_cdr_into, CDR_LE_HEADER};
pub use schema::{parse_msg, MessageSchema, MsgConstant, MsgDefinition, MsgField, MsgParseError};
pub use standard::{builtin_interfaces, geometry_msgs, nav_msgs, rosgraph_msgs, std_msgs, tf2_msgs};

use serde::de::DeserializeOwned;
use serde::Serialize;

/// A message type with a known ROS 2 schema.
pub trait RosMessage: Serialize + DeserializeOwned {
    /// The type's name, `.msg` text and dependencies.
    const SCHEMA: &'static MessageSchema;
}

/// Every schema this module defines: the standard types, then `mats_msgs`.
pub const ALL_SCHEMAS: [&MessageSchema; 18] = [
    &builtin_interfaces::TIME,
    &std_msgs::HEADER,
    &geometry_msgs::POINT,
    &geometry_msgs::QUATERNION,
    &geometry_msgs::VECTOR3,
    &geometry_msgs::POSE,
    &geometry_msgs::POSE_WITH_COVARIANCE,
    &geometry_msgs::TWIST,
    &geometry_msgs::TWIST_WITH_COVARIANCE,
    &geometry_msgs::TRANSFORM,
    &geometry_msgs::TRANSFORM_STAMPED,
    &nav_msgs::ODOMETRY,
    &tf2_msgs::TF_MESSAGE,
    &rosgraph_msgs::CLOCK,
    &mats_msgs::VEHICLE_STATE,
    &mats_msgs::PHASE_EVENT,
    &mats_msgs::GUIDANCE_QUERY,
    &mats_msgs::GUIDANCE_COMMAND,
];

/// Errors of message encoding, decoding and conversion. The CDR library's error, where there
/// is one, is the [`source`](std::error::Error::source).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum InterfaceError {
    /// The CDR serializer refused a value.
    #[error("cdr encoding of {type_name} failed")]
    Encode {
        /// ROS type being encoded.
        type_name: &'static str,
        /// What the serializer reported.
        source: cdr_encoding::Error,
    },
    /// The CDR payload could not be decoded as the expected type.
    #[error("cdr decoding of a {len}-byte payload as {type_name} failed")]
    Decode {
        /// ROS type expected.
        type_name: &'static str,
        /// Payload length including the 4-byte encapsulation header, bytes.
        len: usize,
        /// What the deserializer reported.
        source: cdr_encoding::Error,
    },
    /// The payload is shorter than the encapsulation header.
    #[error("cdr payload of {len} bytes is shorter than the 4-byte encapsulation header")]
    TooShort {
        /// Payload length, bytes.
        len: usize,
    },
    /// The encapsulation header names a representation other than plain CDR.
    #[error(
        "unsupported cdr encapsulation {0:02x} {1:02x} (expected 00 01 little-endian or 00 00 big-endian plain cdr)"
    )]
    UnsupportedEncapsulation(u8, u8),
    /// A time does not fit `builtin_interfaces/Time` (i32 seconds).
    #[error("time {ns} ns is outside the ±68-year range of builtin_interfaces/Time")]
    TimeOutOfRange {
        /// The time, ns.
        ns: i64,
    },
    /// A `u8` kind field holds a value with no constant.
    #[error("{field} = {value} is not one of the defined constants")]
    UnknownConstant {
        /// `Message.field`.
        field: &'static str,
        /// The value found.
        value: u8,
    },
}
