//! `ros2_client::Message` for the `interface` types, ROS 2 type names, and a pre-serialized
//! payload type for re-publishing recorded CDR unchanged.

use super::RosError;
use crate::interface::builtin_interfaces::Time;
use crate::interface::geometry_msgs::{
    Point, Pose, PoseWithCovariance, Quaternion, Transform, TransformStamped, Twist, TwistWithCovariance, Vector3,
};
use crate::interface::mats_msgs::{GuidanceCommand, GuidanceQuery, PhaseEvent, VehicleState};
use crate::interface::nav_msgs::Odometry;
use crate::interface::rosgraph_msgs::Clock;
use crate::interface::std_msgs::Header;
use crate::interface::tf2_msgs::TFMessage;
use crate::interface::RosMessage;
use ros2_client::MessageTypeName;
use serde::ser::SerializeTuple;
use serde::{Serialize, Serializer};

macro_rules! impl_message {
    ($($t:ty),* $(,)?) => {
        $(impl ros2_client::Message for $t {})*
    };
}

impl_message!(
    Time,
    Header,
    Point,
    Quaternion,
    Vector3,
    Pose,
    PoseWithCovariance,
    Twist,
    TwistWithCovariance,
    Transform,
    TransformStamped,
    Odometry,
    TFMessage,
    Clock,
    VehicleState,
    PhaseEvent,
    GuidanceQuery,
    GuidanceCommand,
);

/// The ros2-client type name of a ROS 2 type given as `package/msg/Type`
/// (DDS name `package::msg::dds_::Type_`).
pub fn dds_type_name(ros_type: &str) -> Result<MessageTypeName, RosError> {
    let mut parts = ros_type.split('/');
    match (parts.next(), parts.next(), parts.next(), parts.next()) {
        (Some(pkg), Some("msg"), Some(name), None) if !pkg.is_empty() && !name.is_empty() => {
            Ok(MessageTypeName::new(pkg, name))
        }
        _ => Err(RosError::TypeName(ros_type.to_owned())),
    }
}

/// The type name of an `interface` message.
pub(crate) fn type_name_of<T: RosMessage>() -> MessageTypeName {
    MessageTypeName::new(T::SCHEMA.package(), T::SCHEMA.type_name())
}

/// A CDR body (without the 4-byte encapsulation header) that serializes to exactly its own
/// bytes: a tuple of `u8`, which CDR writes without length prefix or padding. The writer adds a
/// little-endian encapsulation header, so only little-endian bodies are republished this way.
/// Alignment in CDR counts from the start of the body, so the bytes stay valid.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RawCdr(pub Vec<u8>);

impl Serialize for RawCdr {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(self.0.len())?;
        for b in &self.0 {
            t.serialize_element(b)?;
        }
        t.end()
    }
}
