"""Eclipse Cyclone DDS (PyPI `cyclonedds` 11.0.1) IdlStruct mirrors of the messages mats speaks,
written from the .msg files (msg/msg/*.msg and the standard ROS 2 Jazzy definitions), with the
DDS type names rmw gives them (`pkg::msg::dds_::Type_`). An independent decoder of mats's CDR:
nothing here is generated from the Rust code.
"""
from dataclasses import dataclass

import cyclonedds.idl.types as t
from cyclonedds.idl import IdlStruct


def _n(pkg, name):
    return f"{pkg}::msg::dds_::{name}_"


@dataclass
class Time(IdlStruct, typename=_n("builtin_interfaces", "Time")):
    sec: t.int32
    nanosec: t.uint32


@dataclass
class Header(IdlStruct, typename=_n("std_msgs", "Header")):
    stamp: Time
    frame_id: str


@dataclass
class Quaternion(IdlStruct, typename=_n("geometry_msgs", "Quaternion")):
    x: t.float64
    y: t.float64
    z: t.float64
    w: t.float64


@dataclass
class Vector3(IdlStruct, typename=_n("geometry_msgs", "Vector3")):
    x: t.float64
    y: t.float64
    z: t.float64


@dataclass
class Point(IdlStruct, typename=_n("geometry_msgs", "Point")):
    x: t.float64
    y: t.float64
    z: t.float64


@dataclass
class Pose(IdlStruct, typename=_n("geometry_msgs", "Pose")):
    position: Point
    orientation: Quaternion


@dataclass
class PoseWithCovariance(IdlStruct, typename=_n("geometry_msgs", "PoseWithCovariance")):
    pose: Pose
    covariance: t.array[t.float64, 36]


@dataclass
class Twist(IdlStruct, typename=_n("geometry_msgs", "Twist")):
    linear: Vector3
    angular: Vector3


@dataclass
class TwistWithCovariance(IdlStruct, typename=_n("geometry_msgs", "TwistWithCovariance")):
    twist: Twist
    covariance: t.array[t.float64, 36]


@dataclass
class Odometry(IdlStruct, typename=_n("nav_msgs", "Odometry")):
    header: Header
    child_frame_id: str
    pose: PoseWithCovariance
    twist: TwistWithCovariance


@dataclass
class Transform(IdlStruct, typename=_n("geometry_msgs", "Transform")):
    translation: Vector3
    rotation: Quaternion


@dataclass
class TransformStamped(IdlStruct, typename=_n("geometry_msgs", "TransformStamped")):
    header: Header
    child_frame_id: str
    transform: Transform


@dataclass
class TFMessage(IdlStruct, typename=_n("tf2_msgs", "TFMessage")):
    transforms: t.sequence[TransformStamped]


@dataclass
class Clock(IdlStruct, typename=_n("rosgraph_msgs", "Clock")):
    clock: Time


@dataclass
class VehicleState(IdlStruct, typename=_n("mats_msgs", "VehicleState")):
    header: Header
    vehicle: str
    phase: t.uint32
    time_since_phase_start_s: t.float64
    epoch: str
    position_m: t.array[t.float64, 3]
    velocity_m_s: t.array[t.float64, 3]
    attitude: Quaternion
    body_rates_rad_s: t.array[t.float64, 3]
    mass_kg: t.float64
    latitude_deg: t.float64
    longitude_deg: t.float64
    altitude_m: t.float64
    velocity_ned_m_s: t.array[t.float64, 3]
    mach: t.float64
    dynamic_pressure_pa: t.float64
    sensed_acceleration_body_m_s2: t.array[t.float64, 3]


@dataclass
class PhaseEvent(IdlStruct, typename=_n("mats_msgs", "PhaseEvent")):
    header: Header
    vehicle: str
    phase: t.uint32
    next_phase: t.uint32
    kind: t.uint8
    criterion: str
    detail: str


@dataclass
class GuidanceQuery(IdlStruct, typename=_n("mats_msgs", "GuidanceQuery")):
    header: Header
    sequence: t.uint64
    interrupt: t.uint8
    engine_count: t.uint32
    timeout_s: t.float64
    state: VehicleState


@dataclass
class GuidanceCommand(IdlStruct, typename=_n("mats_msgs", "GuidanceCommand")):
    header: Header
    sequence: t.uint64
    attitude_mode: t.uint8
    attitude: Quaternion
    body_rates_rad_s: t.array[t.float64, 3]
    throttle: t.sequence[t.float64]
    engine_on: t.sequence[bool]
    phase_request: t.uint8
    jump_to_phase: t.uint32


@dataclass
class TruncatedGuidanceCommand(IdlStruct, typename=_n("mats_msgs", "GuidanceCommand")):
    """Same DDS type name, only the header: a payload too short to decode (malformed on purpose)."""
    header: Header


ATTITUDE_NONE, ATTITUDE_QUATERNION, ATTITUDE_BODY_RATES = 0, 1, 2
PHASE_REQUEST_NONE, PHASE_REQUEST_END_PHASE, PHASE_REQUEST_JUMP = 0, 1, 2
HANDSHAKE = 0
