//! Positions of the Sun, Moon and planets for third-body gravity, radiation pressure and
//! shadows: the [`Ephemeris`] trait, the [`Body`] ids with their DE421 GMs and IAU mean radii, an
//! embedded low-precision Sun/Moon series ([`AnalyticSunMoon`], the default, so every deck runs
//! without files) and JPL SPK kernels read through `anise` ([`SpkEphemeris`]).
//!
//! All positions are geometric (no light time, no aberration), in metres, in the ICRF/J2000
//! axes, at an epoch given as TDB seconds past J2000 (`crate::time::tdb_s_past_j2000`). Rotating
//! them into the mission's integration frame is the caller's job (`crate::frame`).
//!
//! Not here: velocities (not needed by the force models), body orientations (see
//! `crate::frame::moon`), reading PCK/BPC orientation files.

pub mod analytic;
pub mod spk;

use std::fmt;
use std::path::PathBuf;

use nalgebra::Vector3;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

pub use analytic::AnalyticSunMoon;
pub use spk::SpkEphemeris;

/// The deck option that selects an SPK kernel, named in error messages.
pub const SPK_OPTION_HINT: &str = "ephemeris.spk = \"path/to/de421.bsp\"";

/// A source of body positions.
pub trait Ephemeris: Send + Sync {
    /// Position of `target` relative to `center`, m, ICRF/J2000 axes, geometric, at
    /// `tdb_s_past_j2000` TDB seconds past J2000.
    fn position_m(&self, target: Body, center: Body, tdb_s_past_j2000: f64) -> Result<Vector3<f64>, EphemerisError>;
}

/// Solar-system bodies. The giant planets and Pluto are their *system barycenters* (NAIF 5–9),
/// which is what the DE kernels carry; the planet itself is off by up to ~230 km (Jupiter),
/// ~290 km (Saturn) and ~2100 km (Pluto–Charon). Mars is the Mars barycenter (NAIF 4; Phobos and
/// Deimos move Mars < 0.25 m from it). GMs are the matching system values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Body {
    /// The Sun (NAIF 10).
    Sun,
    /// Mercury (NAIF 199).
    Mercury,
    /// Venus (NAIF 299).
    Venus,
    /// The Earth (NAIF 399).
    Earth,
    /// The Moon (NAIF 301).
    Moon,
    /// Earth–Moon barycenter (NAIF 3).
    EarthMoonBarycenter,
    /// Mars system barycenter (NAIF 4).
    Mars,
    /// Jupiter system barycenter (NAIF 5).
    Jupiter,
    /// Saturn system barycenter (NAIF 6).
    Saturn,
    /// Uranus system barycenter (NAIF 7).
    Uranus,
    /// Neptune system barycenter (NAIF 8).
    Neptune,
    /// Pluto system barycenter (NAIF 9).
    Pluto,
}

impl Body {
    /// Every body, in declaration order.
    pub const ALL: [Body; 12] = [
        Body::Sun,
        Body::Mercury,
        Body::Venus,
        Body::Earth,
        Body::Moon,
        Body::EarthMoonBarycenter,
        Body::Mars,
        Body::Jupiter,
        Body::Saturn,
        Body::Uranus,
        Body::Neptune,
        Body::Pluto,
    ];

    /// The deck name (snake_case).
    pub fn name(self) -> &'static str {
        match self {
            Body::Sun => "sun",
            Body::Mercury => "mercury",
            Body::Venus => "venus",
            Body::Earth => "earth",
            Body::Moon => "moon",
            Body::EarthMoonBarycenter => "earth_moon_barycenter",
            Body::Mars => "mars",
            Body::Jupiter => "jupiter",
            Body::Saturn => "saturn",
            Body::Uranus => "uranus",
            Body::Neptune => "neptune",
            Body::Pluto => "pluto",
        }
    }

    /// NAIF integer id used in SPK kernels.
    pub fn naif_id(self) -> i32 {
        match self {
            Body::Sun => 10,
            Body::Mercury => 199,
            Body::Venus => 299,
            Body::Earth => 399,
            Body::Moon => 301,
            Body::EarthMoonBarycenter => 3,
            Body::Mars => 4,
            Body::Jupiter => 5,
            Body::Saturn => 6,
            Body::Uranus => 7,
            Body::Neptune => 8,
            Body::Pluto => 9,
        }
    }

    /// Gravitational parameter GM, m³/s², from the DE421 header (GMS, GM1, GM2, GMB with EMRAT,
    /// GM4…GM9, converted with AU = 149597870.6996262 km and 86400 s/day) [Folkner et al. 2008,
    /// JPL IOM 343R-08-003; header in `tests/reference/data/ephem_de421_header_constants.tsv`].
    pub fn gm_m3_s2(self) -> f64 {
        match self {
            Body::Sun => 1.327_124_400_409_446e20,
            Body::Mercury => 2.203_209e13,
            Body::Venus => 3.248_585_92e14,
            Body::Earth => 3.986_004_362_333_397e14,
            Body::Moon => 4.902_800_076_227_744e12,
            Body::EarthMoonBarycenter => 4.035_032_363_095_674_4e14,
            Body::Mars => 4.282_837_521_4e13,
            Body::Jupiter => 1.267_127_648e17,
            Body::Saturn => 3.794_058_52e16,
            Body::Uranus => 5.794_548_6e15,
            Body::Neptune => 6.836_535e15,
            Body::Pluto => 9.77e11,
        }
    }

    /// Mean radius, m [IAU WGCCRE 2009, Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101,
    /// Tables 4–5 (= NAIF pck00010.tpc); the Sun: 696000 km, also DE421's ASUN]. For the
    /// Earth–Moon barycenter, the Earth's.
    pub fn mean_radius_m(self) -> f64 {
        match self {
            Body::Sun => 696_000e3,
            Body::Mercury => 2_439.7e3,
            Body::Venus => 6_051.8e3,
            Body::Earth | Body::EarthMoonBarycenter => 6_371.008_4e3,
            Body::Moon => 1_737.4e3,
            Body::Mars => 3_389.5e3,
            Body::Jupiter => 69_911e3,
            Body::Saturn => 58_232e3,
            Body::Uranus => 25_362e3,
            Body::Neptune => 24_622e3,
            Body::Pluto => 1_195e3,
        }
    }

    /// The body with deck name `name` (case-insensitive); an unknown name is an error that
    /// suggests the closest known one.
    pub fn from_name(name: &str) -> Result<Body, EphemerisError> {
        let lower = name.trim().to_ascii_lowercase();
        if let Some(b) = Body::ALL.iter().find(|b| b.name() == lower) {
            return Ok(*b);
        }
        let suggestion = Body::ALL
            .iter()
            .map(|b| (b.name(), strsim::jaro_winkler(b.name(), &lower)))
            .filter(|(_, score)| *score > 0.8)
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(n, _)| n);
        Err(EphemerisError::UnknownBody { name: name.to_string(), suggestion })
    }

    /// The body with NAIF id `id`, if it is one of ours.
    pub fn from_naif_id(id: i32) -> Option<Body> {
        Body::ALL.iter().copied().find(|b| b.naif_id() == id)
    }
}

impl fmt::Display for Body {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Body {
    type Err = EphemerisError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Body::from_name(s)
    }
}

impl Serialize for Body {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for Body {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        Body::from_name(&s).map_err(serde::de::Error::custom)
    }
}

/// Errors from ephemeris look-ups and kernel loading.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EphemerisError {
    /// A body name that is not one of [`Body::ALL`].
    #[error("unknown body `{name}`{}; known bodies: sun, mercury, venus, earth, moon, earth_moon_barycenter, mars, jupiter, saturn, uranus, neptune, pluto", .suggestion.map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default())]
    UnknownBody {
        /// The name as given.
        name: String,
        /// Closest known name, if any is close.
        suggestion: Option<&'static str>,
    },
    /// The embedded analytic ephemeris was asked for a body it does not have.
    #[error("the embedded analytic ephemeris has only the sun, earth, moon and earth_moon_barycenter; {target} relative to {center} needs a jpl spk kernel ({SPK_OPTION_HINT}; de421.bsp ships in pypi skyfield-data)")]
    NotInAnalytic {
        /// Requested target.
        target: Body,
        /// Requested center.
        center: Body,
    },
    /// The SPK file does not exist.
    #[error("spk kernel {} not found ({SPK_OPTION_HINT}; de421.bsp ships in pypi skyfield-data under skyfield_data/data/)", .path.display())]
    SpkFileMissing {
        /// Path as given.
        path: PathBuf,
    },
    /// The SPK path is not valid UTF-8 (anise takes `&str` paths).
    #[error("spk kernel path {} is not valid utf-8", .path.display())]
    SpkPathNotUtf8 {
        /// Path as given.
        path: PathBuf,
    },
    /// The file exists but is not a readable SPK.
    #[error("cannot read spk kernel {}: {source}", .path.display())]
    SpkLoad {
        /// Path as given.
        path: PathBuf,
        /// anise's reason.
        #[source]
        source: Box<anise::naif::daf::DAFError>,
    },
    /// The kernel has no chain from target to center at that epoch.
    #[error("spk kernel {} cannot give {target} relative to {center} at tdb {tdb_s} s past j2000: {source}", .path.display())]
    SpkQuery {
        /// Kernel path.
        path: PathBuf,
        /// Requested target.
        target: Body,
        /// Requested center.
        center: Body,
        /// Requested epoch, TDB s past J2000.
        tdb_s: f64,
        /// anise's reason.
        #[source]
        source: Box<anise::ephemerides::EphemerisError>,
    },
    /// The epoch is NaN or infinite.
    #[error("ephemeris epoch must be finite, got {tdb_s} s past j2000")]
    NonFiniteEpoch {
        /// The epoch given.
        tdb_s: f64,
    },
}

#[cfg(test)]
mod tests;
