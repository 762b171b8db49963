//! Winds: air velocity relative to the rotating Earth in the local north-east-down frame.

use super::{AltitudeFn, AtmosphereError};

/// Wind profile: north, east and down components of the air velocity (m/s, local NED frame,
/// relative to the rotating Earth) as functions of geometric altitude (m). A missing component
/// is zero. The profile functions are trusted: [`WindProfile::wind_ned_m_s`] passes their values
/// through, [`WindProfile::checked_wind_ned_m_s`] rejects non-finite ones.
pub struct WindProfile {
    kind: Kind,
}

enum Kind {
    Components { north_m_s: Option<AltitudeFn>, east_m_s: Option<AltitudeFn>, down_m_s: Option<AltitudeFn> },
    SpeedFrom { speed_m_s: AltitudeFn, from_deg: AltitudeFn },
}

impl WindProfile {
    /// Profile from NED components (m/s); `None` components are zero.
    pub fn new(north_m_s: Option<AltitudeFn>, east_m_s: Option<AltitudeFn>, down_m_s: Option<AltitudeFn>) -> Self {
        Self { kind: Kind::Components { north_m_s, east_m_s, down_m_s } }
    }

    /// Horizontal wind from its speed (m/s) and the direction it blows **from** (degrees
    /// clockwise from true north, the meteorological convention): a 10 m/s wind from 0° has
    /// north component −10 m/s. No vertical component.
    pub fn from_speed_and_direction(speed_m_s: AltitudeFn, from_deg: AltitudeFn) -> Self {
        Self { kind: Kind::SpeedFrom { speed_m_s, from_deg } }
    }

    /// Wind velocity [north, east, down] in m/s at geometric altitude `alt_m` (m).
    pub fn wind_ned_m_s(&self, alt_m: f64) -> [f64; 3] {
        let c = |f: &Option<AltitudeFn>| f.as_ref().map_or(0.0, |f| f(alt_m));
        match &self.kind {
            Kind::Components { north_m_s, east_m_s, down_m_s } => [c(north_m_s), c(east_m_s), c(down_m_s)],
            Kind::SpeedFrom { speed_m_s, from_deg } => {
                let (s, c) = from_deg(alt_m).to_radians().sin_cos();
                let v = speed_m_s(alt_m);
                [-v * c, -v * s, 0.0]
            }
        }
    }

    /// As [`WindProfile::wind_ned_m_s`], but an error if a component is not finite.
    pub fn checked_wind_ned_m_s(&self, alt_m: f64) -> Result<[f64; 3], AtmosphereError> {
        finite(self.wind_ned_m_s(alt_m), alt_m)
    }
}

/// `w` if all components are finite, else an error naming the first bad one.
fn finite(w: [f64; 3], alt_m: f64) -> Result<[f64; 3], AtmosphereError> {
    const NAMES: [&str; 3] = ["north_m_s", "east_m_s", "down_m_s"];
    match w.iter().position(|v| !v.is_finite()) {
        None => Ok(w),
        Some(i) => Err(AtmosphereError::InvalidWindValue { component: NAMES[i], alt_m, value: w[i] }),
    }
}

impl std::fmt::Debug for WindProfile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.kind {
            Kind::Components { north_m_s, east_m_s, down_m_s } => f
                .debug_struct("WindProfile::Components")
                .field("north_m_s", &north_m_s.is_some())
                .field("east_m_s", &east_m_s.is_some())
                .field("down_m_s", &down_m_s.is_some())
                .finish(),
            Kind::SpeedFrom { .. } => f.write_str("WindProfile::SpeedFrom"),
        }
    }
}

/// The wind model of a mission: none, constant, or a profile versus altitude.
#[derive(Debug, Default)]
pub enum Wind {
    /// Still air.
    #[default]
    None,
    /// The same NED velocity (m/s) at every altitude.
    Constant {
        /// [north, east, down], m/s.
        ned_m_s: [f64; 3],
    },
    /// Components as functions of altitude.
    Profile(WindProfile),
}

impl Wind {
    /// Wind velocity [north, east, down] in m/s at geometric altitude `alt_m` (m).
    pub fn wind_ned_m_s(&self, alt_m: f64) -> [f64; 3] {
        match self {
            Wind::None => [0.0; 3],
            Wind::Constant { ned_m_s } => *ned_m_s,
            Wind::Profile(p) => p.wind_ned_m_s(alt_m),
        }
    }

    /// As [`Wind::wind_ned_m_s`], but an error if a component is not finite.
    pub fn checked_wind_ned_m_s(&self, alt_m: f64) -> Result<[f64; 3], AtmosphereError> {
        finite(self.wind_ned_m_s(alt_m), alt_m)
    }
}
