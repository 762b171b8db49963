//! Initial conditions and constants of the eight NESC atmospheric check cases, in SI, for the
//! decks `launch_configs/nesc/atmos_0N.toml`.
//!
//! Sources: NASA/TM-2015-218675 and its DAVE-ML models (`models/*.dml` in the reference folder),
//! cross-checked against the t = 0 rows and the force, moment and gravity columns of the
//! reference files (tests `val_case_setup_*` in this module's tests); where a transcription
//! (`nasa_2015_scenario*.json|yaml`) disagrees with the data, the data win and the row says so.
//!
//! **Common to all cases.** Release at geodetic latitude 0, longitude 0, altitude 30 000 ft =
//! 9144 m (above the ellipsoid; above the sphere in 04–05). Euler angles (yaw, pitch, roll)
//! = 0 relative to NED: body x north, y east, z down. Velocity relative to the Earth 0 (NED).
//! Run 30 s; the reference files have a sample every 0.1 s. Atmosphere U.S. Standard 1976
//! (it matters only where there is drag or damping). Body rates below are relative to
//! *inertial* space, as the reference files give them (`bodyAngularRateWrtEi`): relative to
//! the Earth they are these minus `C_b←n ω_e` = (ω_e, 0, 0) at the release attitude, i.e.
//! roll −0.004178 deg/s for the spheres of 01, 06–08 (the TM tables list Earth-relative rates).
//!
//! | case | vehicle | Earth and gravity | aero | wind | body rates wrt inertial (deg/s) |
//! |---|---|---|---|---|---|
//! | 01 | sphere | WGS-84, J2, rotating | none (CD = 0; the json's 0.1 is wrong: the files show zero force) | calm | 0, 0, 0 |
//! | 02 | brick | WGS-84, J2, rotating | none | calm | 10, 20, 30 |
//! | 03 | brick | WGS-84, J2, rotating | rate damping Clp = Cmq = Cnr = −1/rad, CD = 0 (the DML's 0.01 is not used: zero force in the files) | calm | 10, 20, 30 |
//! | 04 | sphere | sphere R, inverse-square, not rotating | CD = 0.1 | calm | 10, 20, 30 (constant) |
//! | 05 | sphere | sphere R, inverse-square, rotating | CD = 0.1 | calm | 10, 20, 30 (constant) |
//! | 06 | sphere | WGS-84, J2, rotating | CD = 0.1 | calm | 0, 0, 0 |
//! | 07 | sphere | WGS-84, J2, rotating | CD = 0.1 | steady 20 ft/s from the west: NED (0, +6.096, 0) m/s | 0, 0, 0 |
//! | 08 | sphere | WGS-84, J2, rotating | CD = 0.1 | east wind −20 ft/s + 0.003 s⁻¹ × h (h geodetic altitude; 70 ft/s at release) | 0, 0, 0 |
//!
//! **Vehicles.** Sphere (`cannonball_*.dml`): mass 1 slug = 14.593 902 937 kg, Ixx = Iyy = Izz =
//! 3.6 slug·ft² = 4.880 944 614 kg·m², no products, c.g. at the reference point, reference
//! area 0.196 349 5 ft² = 0.018 241 465 m² (6 in diameter). Brick (`brick_*.dml`, 8 × 4 × 2.25 in):
//! mass 0.155 404 754 slug = 2.267 961 886 kg, Ixx = 0.001 894 22, Iyy = 0.006 211 019,
//! Izz = 0.007 194 665 slug·ft² (0.002 568 217, 0.008 421 012, 0.009 754 656 kg·m²), no products,
//! c.g. at the reference point; S = 2/9 ft², b = 1/3 ft, c̄ = 2/3 ft (the DML rounds them to
//! 0.22222, 0.33333, 0.66667; sim 04 uses the fractions). Damping moments:
//! `L = q̄ S b · Clp · p b / 2V`, `M = q̄ S c̄ · Cmq · q c̄ / 2V`, `N = q̄ S b · Cnr · r b / 2V`, with
//! p, q, r the body rates relative to *inertial* space and V the true airspeed (reproduces
//! sim 04's moment columns to 1e-12).
//!
//! **Earth.** WGS-84 (NIMA TR8350.2, 3rd ed., 2000): a = 6 378 137 m, 1/f = 298.257 223 563,
//! GM = 3.986 004 418e14 m³/s², ω = 7.292 115e-5 rad/s, J2 = −√5 C̄₂₀ = 1.082 629 821 31e-3
//! (C̄₂₀ = −4.841 667 749 85e-4). That J2 reproduces the local gravity of sims 04 and 06 at
//! release, 32.106 535 952 ft/s², to 3e-12; the 1.0826269e-3 quoted in the reference README
//! gives 32.106 535 812 (4e-9 lower; a 1e-4 ft effect on altitude). Cases 04–05: a sphere of
//! radius R = 20 902 254.5305 ft = 6 371 007.1809 m (the WGS-84 equal-area radius; sims 04 and 06
//! start at r = R + 30 000 ft) with GM as above; simupy-flight's 20 902 255.199 ft changes the
//! altitude by < 0.001 ft over the run. Case 04 does not rotate (ω = 0).
//!
//! **Participants.** Sims 01, 02, 04, 06 give all compared columns; sim 03 gives no Euler
//! angles or body rates; cases 04–05 have only sims 02, 04, 06. Sim 02 in 04–05 is an
//! outlier (starts with 0.01 ft/s north velocity, ends 18 ft higher, Euler angles 4° off the
//! closed form), so those envelopes are wide; sim 06's brick rates in 02 are 0.003 deg/s off
//! the exact torque-free solution, which sims 01 and 04 match to 3e-10 deg/s.

use crate::constants::{KG_PER_SLUG, M_PER_FT};

/// Geodetic latitude at release, deg (all cases).
pub const INITIAL_LAT_DEG: f64 = 0.0;
/// Longitude at release, deg (all cases).
pub const INITIAL_LON_DEG: f64 = 0.0;
/// Altitude at release, m: 30 000 ft above the ellipsoid (the sphere in 04–05).
pub const INITIAL_ALT_M: f64 = 30_000.0 * M_PER_FT;
/// Run duration, s.
pub const DURATION_S: f64 = 30.0;
/// Sample interval of the reference files, s.
pub const REFERENCE_STEP_S: f64 = 0.1;

/// WGS-84 semi-major axis, m (NIMA TR8350.2).
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS-84 inverse flattening (NIMA TR8350.2).
pub const WGS84_INV_F: f64 = 298.257_223_563;
/// Earth's GM, m³/s² (WGS-84, NIMA TR8350.2), all cases.
pub const GM_M3_S2: f64 = 3.986_004_418e14;
/// WGS-84 rotation rate, rad/s (NIMA TR8350.2); zero in case 04.
pub const OMEGA_EARTH_RAD_S: f64 = 7.292_115e-5;
/// J2 = −√5 C̄₂₀ with the WGS-84 C̄₂₀ = −4.84166774985e-4 (NIMA TR8350.2); matches sims 04/06.
pub const J2: f64 = 1.082_629_821_31e-3;
/// Radius of the spherical Earth of cases 04–05, m (= 20 902 254.5305 ft, as sims 04 and 06).
pub const SPHERE_EARTH_RADIUS_M: f64 = 6_371_007.180_9;

/// Sphere mass, kg (1 slug, `cannonball_inertia.dml`).
pub const SPHERE_MASS_KG: f64 = KG_PER_SLUG;
/// Sphere moments of inertia Ixx = Iyy = Izz, kg·m² (3.6 slug·ft²).
pub const SPHERE_INERTIA_KG_M2: f64 = 3.6 * KG_PER_SLUG * M_PER_FT * M_PER_FT;
/// Sphere reference area, m² (0.1963495 ft², `cannonball_aero.dml`).
pub const SPHERE_S_REF_M2: f64 = 0.196_349_5 * M_PER_FT * M_PER_FT;
/// Sphere drag coefficient where it has drag (cases 04–08), `cannonball_aero.dml`.
pub const SPHERE_CD: f64 = 0.1;

/// Brick mass, kg (0.155404754 slug, `brick_inertia.dml`).
pub const BRICK_MASS_KG: f64 = 0.155_404_754 * KG_PER_SLUG;
/// Brick principal moments Ixx, Iyy, Izz, kg·m² (0.00189422, 0.006211019, 0.007194665 slug·ft²).
pub const BRICK_INERTIA_KG_M2: [f64; 3] = [
    0.001_894_22 * KG_PER_SLUG * M_PER_FT * M_PER_FT,
    0.006_211_019 * KG_PER_SLUG * M_PER_FT * M_PER_FT,
    0.007_194_665 * KG_PER_SLUG * M_PER_FT * M_PER_FT,
];
/// Brick reference area, m² (2/9 ft²; DML 0.22222).
pub const BRICK_S_REF_M2: f64 = 2.0 / 9.0 * M_PER_FT * M_PER_FT;
/// Brick reference span b, m (1/3 ft; DML 0.33333).
pub const BRICK_SPAN_M: f64 = M_PER_FT / 3.0;
/// Brick reference chord c̄, m (2/3 ft; DML 0.66667).
pub const BRICK_CHORD_M: f64 = 2.0 * M_PER_FT / 3.0;
/// Brick damping derivatives Clp, Cmq, Cnr, per rad (case 03; `brick_aero.dml` Mod C);
/// Clr = Cnp = 0.
pub const BRICK_DAMPING_PER_RAD: [f64; 3] = [-1.0, -1.0, -1.0];

/// The falling body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vehicle {
    /// 1-slug, 6-inch sphere.
    Sphere,
    /// 5-lbm face brick.
    Brick,
}

/// Earth shape, gravity and rotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Planet {
    /// WGS-84 ellipsoid, J2 gravity, rotating.
    Wgs84J2,
    /// Sphere of [`SPHERE_EARTH_RADIUS_M`], inverse-square gravity; rotating or not.
    Sphere {
        /// Whether it turns at [`OMEGA_EARTH_RAD_S`].
        rotating: bool,
    },
}

/// Aerodynamics of the case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Aero {
    /// No force, no moment.
    None,
    /// Drag only, coefficient `cd` on the vehicle's reference area.
    Drag {
        /// Drag coefficient.
        cd: f64,
    },
    /// Rate damping of the brick, [`BRICK_DAMPING_PER_RAD`]; no force.
    BrickDamping,
}

/// Wind relative to the Earth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wind {
    /// Still air.
    Calm,
    /// Constant wind, NED, m/s.
    Steady {
        /// (north, east, down) m/s.
        ned_m_s: [f64; 3],
    },
    /// East wind `east_at_zero_m_s + gradient_per_s · h`, h geodetic altitude in m.
    ShearEast {
        /// East wind at h = 0, m/s.
        east_at_zero_m_s: f64,
        /// d(east wind)/dh, 1/s.
        gradient_per_s: f64,
    },
}

/// What differs between the cases (the rest is in the module constants).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseSetup {
    /// Case number NN.
    pub number: u8,
    /// Short title.
    pub title: &'static str,
    /// The falling body.
    pub vehicle: Vehicle,
    /// Earth model.
    pub planet: Planet,
    /// Aerodynamics.
    pub aero: Aero,
    /// Wind.
    pub wind: Wind,
    /// Initial body rates relative to inertial space, body axes, (p, q, r) deg/s.
    pub omega_body_wrt_inertial_deg_s: [f64; 3],
}

const STILL: [f64; 3] = [0.0, 0.0, 0.0];
const TUMBLE: [f64; 3] = [10.0, 20.0, 30.0];

/// The eight atmospheric cases, index = number − 1.
pub const CASES: [CaseSetup; 8] = [
    CaseSetup {
        number: 1,
        title: "dragless sphere",
        vehicle: Vehicle::Sphere,
        planet: Planet::Wgs84J2,
        aero: Aero::None,
        wind: Wind::Calm,
        omega_body_wrt_inertial_deg_s: STILL,
    },
    CaseSetup {
        number: 2,
        title: "tumbling brick, no damping",
        vehicle: Vehicle::Brick,
        planet: Planet::Wgs84J2,
        aero: Aero::None,
        wind: Wind::Calm,
        omega_body_wrt_inertial_deg_s: TUMBLE,
    },
    CaseSetup {
        number: 3,
        title: "tumbling brick with damping",
        vehicle: Vehicle::Brick,
        planet: Planet::Wgs84J2,
        aero: Aero::BrickDamping,
        wind: Wind::Calm,
        omega_body_wrt_inertial_deg_s: TUMBLE,
    },
    CaseSetup {
        number: 4,
        title: "sphere with drag, round non-rotating Earth",
        vehicle: Vehicle::Sphere,
        planet: Planet::Sphere { rotating: false },
        aero: Aero::Drag { cd: SPHERE_CD },
        wind: Wind::Calm,
        omega_body_wrt_inertial_deg_s: TUMBLE,
    },
    CaseSetup {
        number: 5,
        title: "sphere with drag, round rotating Earth",
        vehicle: Vehicle::Sphere,
        planet: Planet::Sphere { rotating: true },
        aero: Aero::Drag { cd: SPHERE_CD },
        wind: Wind::Calm,
        omega_body_wrt_inertial_deg_s: TUMBLE,
    },
    CaseSetup {
        number: 6,
        title: "sphere with drag, WGS-84, no wind",
        vehicle: Vehicle::Sphere,
        planet: Planet::Wgs84J2,
        aero: Aero::Drag { cd: SPHERE_CD },
        wind: Wind::Calm,
        omega_body_wrt_inertial_deg_s: STILL,
    },
    CaseSetup {
        number: 7,
        title: "sphere with drag, steady wind",
        vehicle: Vehicle::Sphere,
        planet: Planet::Wgs84J2,
        aero: Aero::Drag { cd: SPHERE_CD },
        wind: Wind::Steady { ned_m_s: [0.0, 20.0 * M_PER_FT, 0.0] },
        omega_body_wrt_inertial_deg_s: STILL,
    },
    CaseSetup {
        number: 8,
        title: "sphere with drag, 2-D wind shear",
        vehicle: Vehicle::Sphere,
        planet: Planet::Wgs84J2,
        aero: Aero::Drag { cd: SPHERE_CD },
        wind: Wind::ShearEast { east_at_zero_m_s: -20.0 * M_PER_FT, gradient_per_s: 0.003 },
        omega_body_wrt_inertial_deg_s: STILL,
    },
];

/// The setup of case `number` (1–8).
pub fn case(number: u8) -> Option<&'static CaseSetup> {
    CASES.get(usize::from(number).checked_sub(1)?)
}
