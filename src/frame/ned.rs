//! Local North-East-Down axes at a geodetic point on a rotating body.

use nalgebra::Matrix3;

use super::{FrameId, Rotation};

/// Earth-fixed → local North-East-Down rotation at geodetic latitude `lat_rad` and longitude
/// `lon_rad` (east positive). Down is along the inward ellipsoid normal, so the geodetic (not
/// geocentric) latitude is the right argument; for a sphere they coincide. Rows are N, E, D:
/// N = (−sinφ cosλ, −sinφ sinλ, cosφ), E = (−sinλ, cosλ, 0), D = (−cosφ cosλ, −cosφ sinλ, −sinφ).
pub fn ned_from_earth_fixed(lat_rad: f64, lon_rad: f64) -> Rotation {
    ned_rotation(FrameId::EarthFixed, lat_rad, lon_rad)
}

/// Body-fixed (`body_frame`, e.g. [`FrameId::MoonFixed`]) → local North-East-Down rotation at
/// latitude `lat_rad` and east longitude `lon_rad`; same axes as [`ned_from_earth_fixed`].
pub fn ned_rotation(body_frame: FrameId, lat_rad: f64, lon_rad: f64) -> Rotation {
    let (sp, cp) = lat_rad.sin_cos();
    let (sl, cl) = lon_rad.sin_cos();
    let m = Matrix3::new(-sp * cl, -sp * sl, cp, -sl, cl, 0.0, -cp * cl, -cp * sl, -sp);
    Rotation::from_trusted(body_frame, FrameId::LocalNed, m)
}
