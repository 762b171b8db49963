//! Rust mirrors of the standard ROS 2 messages mats publishes, field for field, with their
//! Jazzy `.msg` texts (in `std_msgs_text/`).

/// Serde for `float64[N]` arrays longer than serde's built-in limit of 32 (the 6×6
/// covariances): a fixed-length tuple, so CDR writes no length prefix.
pub(crate) mod fixed_array {
    use serde::de::{self, SeqAccess, Visitor};
    use serde::ser::SerializeTuple;
    use serde::{Deserializer, Serializer};
    use std::fmt;

    pub fn serialize<S: Serializer, const N: usize>(v: &[f64; N], s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(N)?;
        for x in v {
            t.serialize_element(x)?;
        }
        t.end()
    }

    struct ArrayVisitor<const N: usize>;

    impl<'de, const N: usize> Visitor<'de> for ArrayVisitor<N> {
        type Value = [f64; N];

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "an array of {N} float64")
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; N], A::Error> {
            let mut out = [0.0; N];
            for (i, slot) in out.iter_mut().enumerate() {
                *slot = seq.next_element()?.ok_or_else(|| de::Error::invalid_length(i, &self))?;
            }
            Ok(out)
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
        d.deserialize_tuple(N, ArrayVisitor::<N>)
    }
}

/// `builtin_interfaces`: time.
pub mod builtin_interfaces {
    use crate::interface::schema::MessageSchema;
    use crate::interface::{InterfaceError, RosMessage};
    use serde::{Deserialize, Serialize};

    /// Schema of `builtin_interfaces/msg/Time`.
    pub const TIME: MessageSchema = MessageSchema {
        name: "builtin_interfaces/msg/Time",
        text: include_str!("std_msgs_text/builtin_interfaces/Time.msg"),
        deps: &[],
    };

    /// A point in time as seconds and nanoseconds; in mats, simulation time since T = 0.
    #[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
    pub struct Time {
        /// Whole seconds, s (may be negative).
        pub sec: i32,
        /// Nanoseconds within the second, ns, in [0, 1e9).
        pub nanosec: u32,
    }

    impl Time {
        /// The time `ns` nanoseconds after zero (negative: before), rounded down to the
        /// second for `sec` so that `nanosec` stays in [0, 1e9). Fails when the seconds do not
        /// fit an `i32` (beyond ±68 years).
        pub fn from_nanos(ns: i64) -> Result<Self, InterfaceError> {
            let sec = ns.div_euclid(1_000_000_000);
            let nanosec = ns.rem_euclid(1_000_000_000) as u32;
            let sec = i32::try_from(sec).map_err(|_| InterfaceError::TimeOutOfRange { ns })?;
            Ok(Self { sec, nanosec })
        }

        /// Nanoseconds since zero.
        pub fn to_nanos(self) -> i64 {
            i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
        }
    }

    impl RosMessage for Time {
        const SCHEMA: &'static MessageSchema = &TIME;
    }
}

/// `std_msgs`: the header.
pub mod std_msgs {
    use super::builtin_interfaces::{Time, TIME};
    use crate::interface::schema::MessageSchema;
    use crate::interface::RosMessage;
    use serde::{Deserialize, Serialize};

    /// Schema of `std_msgs/msg/Header`.
    pub const HEADER: MessageSchema = MessageSchema {
        name: "std_msgs/msg/Header",
        text: include_str!("std_msgs_text/std_msgs/Header.msg"),
        deps: &[&TIME],
    };

    /// Time stamp and frame of the data in a stamped message.
    #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
    pub struct Header {
        /// Time of the data; in mats, simulation time since T = 0.
        pub stamp: Time,
        /// Name of the frame the data is expressed in.
        pub frame_id: String,
    }

    impl RosMessage for Header {
        const SCHEMA: &'static MessageSchema = &HEADER;
    }
}

/// `geometry_msgs`: points, vectors, rotations, poses, twists, transforms.
pub mod geometry_msgs {
    use super::std_msgs::{Header, HEADER};
    use crate::interface::schema::MessageSchema;
    use crate::interface::RosMessage;
    use serde::{Deserialize, Serialize};

    macro_rules! schema {
        ($konst:ident, $name:literal, [$($dep:expr),*]) => {
            #[doc = concat!("Schema of `geometry_msgs/msg/", $name, "`.")]
            pub const $konst: MessageSchema = MessageSchema {
                name: concat!("geometry_msgs/msg/", $name),
                text: include_str!(concat!("std_msgs_text/geometry_msgs/", $name, ".msg")),
                deps: &[$(&$dep),*],
            };
        };
    }
    schema!(POINT, "Point", []);
    schema!(QUATERNION, "Quaternion", []);
    schema!(VECTOR3, "Vector3", []);
    schema!(POSE, "Pose", [POINT, QUATERNION]);
    schema!(POSE_WITH_COVARIANCE, "PoseWithCovariance", [POSE]);
    schema!(TWIST, "Twist", [VECTOR3]);
    schema!(TWIST_WITH_COVARIANCE, "TwistWithCovariance", [TWIST]);
    schema!(TRANSFORM, "Transform", [VECTOR3, QUATERNION]);
    schema!(TRANSFORM_STAMPED, "TransformStamped", [HEADER, TRANSFORM]);

    /// A position, m, in the frame of the enclosing message.
    #[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
    pub struct Point {
        /// x, m.
        pub x: f64,
        /// y, m.
        pub y: f64,
        /// z, m.
        pub z: f64,
    }

    /// A rotation as a unit quaternion (x, y, z vector part, w scalar part). The default is
    /// the identity, as in the `.msg` definition.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    pub struct Quaternion {
        /// Vector part x.
        pub x: f64,
        /// Vector part y.
        pub y: f64,
        /// Vector part z.
        pub z: f64,
        /// Scalar part.
        pub w: f64,
    }

    impl Default for Quaternion {
        fn default() -> Self {
            Self { x: 0.0, y: 0.0, z: 0.0, w: 1.0 }
        }
    }

    /// A free vector (unit and frame from the enclosing message).
    #[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
    pub struct Vector3 {
        /// x component.
        pub x: f64,
        /// y component.
        pub y: f64,
        /// z component.
        pub z: f64,
    }

    /// Position and orientation.
    #[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
    pub struct Pose {
        /// Position, m.
        pub position: Point,
        /// Orientation.
        pub orientation: Quaternion,
    }

    /// A pose with its 6×6 row-major covariance (x, y, z, rotations about x, y, z).
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    pub struct PoseWithCovariance {
        /// The pose.
        pub pose: Pose,
        /// Row-major 6×6 covariance, m² / rad² / m·rad.
        #[serde(with = "crate::interface::standard::fixed_array")]
        pub covariance: [f64; 36],
    }

    impl Default for PoseWithCovariance {
        fn default() -> Self {
            Self { pose: Pose::default(), covariance: [0.0; 36] }
        }
    }

    /// Linear and angular velocity.
    #[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
    pub struct Twist {
        /// Linear velocity, m/s.
        pub linear: Vector3,
        /// Angular velocity, rad/s.
        pub angular: Vector3,
    }

    /// A twist with its 6×6 row-major covariance.
    #[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
    pub struct TwistWithCovariance {
        /// The twist.
        pub twist: Twist,
        /// Row-major 6×6 covariance, (m/s)² / (rad/s)² / mixed.
        #[serde(with = "crate::interface::standard::fixed_array")]
        pub covariance: [f64; 36],
    }

    impl Default for TwistWithCovariance {
        fn default() -> Self {
            Self { twist: Twist::default(), covariance: [0.0; 36] }
        }
    }

    /// Translation and rotation of one frame relative to another.
    #[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
    pub struct Transform {
        /// Translation, m.
        pub translation: Vector3,
        /// Rotation.
        pub rotation: Quaternion,
    }

    /// The transform from `header.frame_id` to `child_frame_id` at `header.stamp`.
    #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
    pub struct TransformStamped {
        /// Stamp and parent frame.
        pub header: Header,
        /// Child frame name.
        pub child_frame_id: String,
        /// Pose of the child frame in the parent frame.
        pub transform: Transform,
    }

    impl RosMessage for Point {
        const SCHEMA: &'static MessageSchema = &POINT;
    }
    impl RosMessage for Quaternion {
        const SCHEMA: &'static MessageSchema = &QUATERNION;
    }
    impl RosMessage for Vector3 {
        const SCHEMA: &'static MessageSchema = &VECTOR3;
    }
    impl RosMessage for Pose {
        const SCHEMA: &'static MessageSchema = &POSE;
    }
    impl RosMessage for PoseWithCovariance {
        const SCHEMA: &'static MessageSchema = &POSE_WITH_COVARIANCE;
    }
    impl RosMessage for Twist {
        const SCHEMA: &'static MessageSchema = &TWIST;
    }
    impl RosMessage for TwistWithCovariance {
        const SCHEMA: &'static MessageSchema = &TWIST_WITH_COVARIANCE;
    }
    impl RosMessage for Transform {
        const SCHEMA: &'static MessageSchema = &TRANSFORM;
    }
    impl RosMessage for TransformStamped {
        const SCHEMA: &'static MessageSchema = &TRANSFORM_STAMPED;
    }
}

/// `nav_msgs`: odometry.
pub mod nav_msgs {
    use super::geometry_msgs::{PoseWithCovariance, TwistWithCovariance, POSE_WITH_COVARIANCE, TWIST_WITH_COVARIANCE};
    use super::std_msgs::{Header, HEADER};
    use crate::interface::schema::MessageSchema;
    use crate::interface::RosMessage;
    use serde::{Deserialize, Serialize};

    /// Schema of `nav_msgs/msg/Odometry`.
    pub const ODOMETRY: MessageSchema = MessageSchema {
        name: "nav_msgs/msg/Odometry",
        text: include_str!("std_msgs_text/nav_msgs/Odometry.msg"),
        deps: &[&HEADER, &POSE_WITH_COVARIANCE, &TWIST_WITH_COVARIANCE],
    };

    /// Pose in `header.frame_id` and twist in `child_frame_id`.
    #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
    pub struct Odometry {
        /// Stamp and the frame of the pose.
        pub header: Header,
        /// The frame of the twist.
        pub child_frame_id: String,
        /// Pose, m, in `header.frame_id`.
        pub pose: PoseWithCovariance,
        /// Twist, m/s and rad/s, in `child_frame_id`.
        pub twist: TwistWithCovariance,
    }

    impl RosMessage for Odometry {
        const SCHEMA: &'static MessageSchema = &ODOMETRY;
    }
}

/// `tf2_msgs`: the `/tf` message.
pub mod tf2_msgs {
    use super::geometry_msgs::{TransformStamped, TRANSFORM_STAMPED};
    use crate::interface::schema::MessageSchema;
    use crate::interface::RosMessage;
    use serde::{Deserialize, Serialize};

    /// Schema of `tf2_msgs/msg/TFMessage`.
    pub const TF_MESSAGE: MessageSchema = MessageSchema {
        name: "tf2_msgs/msg/TFMessage",
        text: include_str!("std_msgs_text/tf2_msgs/TFMessage.msg"),
        deps: &[&TRANSFORM_STAMPED],
    };

    /// A batch of transforms, as published on `/tf`.
    #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
    pub struct TFMessage {
        /// The transforms.
        pub transforms: Vec<TransformStamped>,
    }

    impl RosMessage for TFMessage {
        const SCHEMA: &'static MessageSchema = &TF_MESSAGE;
    }
}

/// `rosgraph_msgs`: the `/clock` message.
pub mod rosgraph_msgs {
    use super::builtin_interfaces::{Time, TIME};
    use crate::interface::schema::MessageSchema;
    use crate::interface::RosMessage;
    use serde::{Deserialize, Serialize};

    /// Schema of `rosgraph_msgs/msg/Clock`.
    pub const CLOCK: MessageSchema = MessageSchema {
        name: "rosgraph_msgs/msg/Clock",
        text: include_str!("std_msgs_text/rosgraph_msgs/Clock.msg"),
        deps: &[&TIME],
    };

    /// The simulation clock, published on `/clock`: in mats, time since T = 0.
    #[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
    pub struct Clock {
        /// Current simulation time.
        pub clock: Time,
    }

    impl RosMessage for Clock {
        const SCHEMA: &'static MessageSchema = &CLOCK;
    }
}
