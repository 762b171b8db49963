//! Odometry and `/tf` transforms from a [`VehicleState`], and the launch-site frame.
//!
//! A `geometry_msgs/Transform` from parent to child is the child's pose in the parent:
//! `p_parent = rotation · p_child + translation`.

use crate::interface::geometry_msgs::{
    Point, Pose, PoseWithCovariance, Quaternion, Transform, TransformStamped, Twist, TwistWithCovariance,
    Vector3 as WireVector3,
};
use crate::interface::mats_msgs::VehicleState;
use crate::interface::nav_msgs::Odometry;
use crate::interface::std_msgs::Header;
use nalgebra::{Quaternion as NaQuaternion, UnitQuaternion, Vector3};

/// Name of the central body's body-fixed frame on `/tf` (REP-105 `earth`).
pub const EARTH_FRAME: &str = "earth";
/// Name of the local east-north-up frame at the launch site on `/tf_static`.
pub const LOCAL_FRAME: &str = "launch_site";

/// The `/tf` name of the integration frame `frame_id`: `mats_<frame_id>`.
pub(crate) fn inertial_tf_frame(frame_id: &str) -> String {
    format!("mats_{frame_id}")
}

/// The `/tf` name of a vehicle's body frame: `<vehicle>/base_link`.
pub(crate) fn base_link(vehicle: &str) -> String {
    format!("{vehicle}/base_link")
}

/// The rotation of a wire quaternion, normalised (identity if its norm is 0 or not finite).
pub(crate) fn unit_from_wire(q: &Quaternion) -> UnitQuaternion<f64> {
    let raw = NaQuaternion::new(q.w, q.x, q.y, q.z);
    let n = raw.norm();
    if n.is_finite() && n > 0.0 {
        UnitQuaternion::from_quaternion(raw)
    } else {
        UnitQuaternion::identity()
    }
}

fn wire_vec(v: &Vector3<f64>) -> WireVector3 {
    WireVector3 { x: v.x, y: v.y, z: v.z }
}

/// Rotation from the local east-north-up frame at geodetic latitude `lat_rad` and longitude
/// `lon_rad` to the body-fixed frame (columns: east, north, up unit vectors in body-fixed axes;
/// up is the ellipsoid normal).
pub fn enu_rotation(lat_rad: f64, lon_rad: f64) -> UnitQuaternion<f64> {
    crate::record::enu_orientation(lat_rad, lon_rad)
}

/// `nav_msgs/Odometry` of a state: pose (position, body → inertial attitude) in
/// `mats_<frame>`, twist in `<vehicle>/base_link` as REP-105 asks (the inertial velocity and the
/// body rates, both in body axes). Covariances are zero: the simulation state is exact.
pub fn odometry_from_state(s: &VehicleState, inertial_frame: &str, child_frame: &str) -> Odometry {
    let q = unit_from_wire(&s.attitude);
    let v_body = q.inverse_transform_vector(&Vector3::from(s.velocity_m_s));
    let [x, y, z] = s.position_m;
    Odometry {
        header: Header { stamp: s.header.stamp, frame_id: inertial_frame.to_owned() },
        child_frame_id: child_frame.to_owned(),
        pose: PoseWithCovariance {
            pose: Pose { position: Point { x, y, z }, orientation: s.attitude },
            covariance: [0.0; 36],
        },
        twist: TwistWithCovariance {
            twist: Twist { linear: wire_vec(&v_body), angular: wire_vec(&Vector3::from(s.body_rates_rad_s)) },
            covariance: [0.0; 36],
        },
    }
}

/// The transform `mats_<frame>` → `<vehicle>/base_link` of a state.
pub(crate) fn base_link_transform(s: &VehicleState, inertial_frame: &str, child_frame: &str) -> TransformStamped {
    let [x, y, z] = s.position_m;
    TransformStamped {
        header: Header { stamp: s.header.stamp, frame_id: inertial_frame.to_owned() },
        child_frame_id: child_frame.to_owned(),
        transform: Transform { translation: WireVector3 { x, y, z }, rotation: s.attitude },
    }
}

/// The transform `mats_<frame>` → `earth` given the rotation inertial → body-fixed.
pub(crate) fn earth_transform(
    s: &VehicleState,
    inertial_frame: &str,
    inertial_to_ecef: &UnitQuaternion<f64>,
) -> TransformStamped {
    TransformStamped {
        header: Header { stamp: s.header.stamp, frame_id: inertial_frame.to_owned() },
        child_frame_id: EARTH_FRAME.to_owned(),
        transform: Transform {
            translation: WireVector3::default(),
            rotation: super::convert::wire_quaternion(&inertial_to_ecef.inverse()),
        },
    }
}

/// The static transform `earth` → `launch_site`: an ENU frame at the position of `s`.
pub(crate) fn site_transform(s: &VehicleState, inertial_to_ecef: &UnitQuaternion<f64>) -> TransformStamped {
    let r_ecef_m = inertial_to_ecef.transform_vector(&Vector3::from(s.position_m));
    let enu = enu_rotation(s.latitude_deg.to_radians(), s.longitude_deg.to_radians());
    TransformStamped {
        header: Header { stamp: s.header.stamp, frame_id: EARTH_FRAME.to_owned() },
        child_frame_id: LOCAL_FRAME.to_owned(),
        transform: Transform { translation: wire_vec(&r_ecef_m), rotation: super::convert::wire_quaternion(&enu) },
    }
}
