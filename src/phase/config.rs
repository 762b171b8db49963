//! The resolved configuration of a phase: every setting filled in, defaults and superseding
//! already applied by the deck loader.

use super::Criterion;
use crate::integrate::{Method, StepControl};
use serde::Serialize;

/// Central-body gravity model of a phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GravityConfig {
    /// No central-body gravity (test cases in field-free space).
    None,
    /// Point mass μ/r².
    Point,
    /// Zonal harmonics J2, J3, J4 (unnormalised) about the body's z axis, with reference
    /// radius `r_ref_m`.
    Zonal {
        /// J2, J3, J4 (dimensionless; 0 to omit a term).
        j: [f64; 3],
        /// Reference radius of the coefficients, m.
        r_ref_m: f64,
    },
    /// Fully normalised spherical harmonics from a named embedded field or an ICGEM file; μ and
    /// the reference radius are the field's own.
    Harmonics {
        /// "egm96", "jgm3", "eigen6s", or a path to an ICGEM `.gfc` file.
        field: String,
        /// Maximum degree used.
        degree: usize,
        /// Maximum order used (≤ degree).
        order: usize,
    },
    /// Degree-2 triaxial field (point mass + unnormalised C20, C22) in the body-fixed
    /// principal-axis frame, μ the central body's: the DE421 Moon.
    Triaxial {
        /// Unnormalised C20 (= −J2).
        c20: f64,
        /// Unnormalised C22.
        c22: f64,
        /// Reference radius of the coefficients, m.
        r_ref_m: f64,
    },
}

/// An altitude profile given as a 1-D table whose argument is geometric altitude (m).
pub type AltitudeTable = crate::table::TableSpec;

/// Input tables that supersede parts of the standard model (the gas laws complete the rest).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct AtmosphereTables {
    /// Temperature (K) against altitude.
    pub temperature_k: Option<AltitudeTable>,
    /// Pressure (Pa) against altitude.
    pub pressure_pa: Option<AltitudeTable>,
    /// Density (kg/m³) against altitude.
    pub density_kg_m3: Option<AltitudeTable>,
    /// Speed of sound (m/s) against altitude.
    pub speed_of_sound_m_s: Option<AltitudeTable>,
}

/// Wind relative to the rotating body, in local geodetic North-East-Down axes.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub enum WindConfig {
    /// Still air.
    #[default]
    None,
    /// The same NED wind (m/s) at every altitude.
    Constant([f64; 3]),
    /// North, east and down components (m/s) as tables of altitude; a missing one is zero.
    Tables(Box<WindTables>),
}

/// North, east and down wind components (m/s) as tables of altitude; a missing one is zero.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindTables {
    /// North component.
    pub north_m_s: Option<AltitudeTable>,
    /// East component.
    pub east_m_s: Option<AltitudeTable>,
    /// Down component.
    pub down_m_s: Option<AltitudeTable>,
}

/// Solar radiation pressure (cannonball) settings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SrpConfig {
    /// Area exposed to sunlight, m².
    pub area_m2: f64,
    /// Reflectivity coefficient Cr (1 absorbing … 2 mirror).
    pub cr: f64,
    /// Shadow model: "none", "cylindrical", "conical".
    pub shadow: String,
    /// Add the Poynting–Robertson drag term.
    pub poynting_robertson: bool,
}

/// Atmosphere used for drag in a phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AtmosphereConfig {
    /// Model name: "exponential", "us1962", "us1976", "ardc1959".
    pub model: String,
    /// Exponential model: density at the reference altitude, kg/m³.
    pub rho0_kg_m3: f64,
    /// Exponential model: scale height, m.
    pub scale_height_m: f64,
    /// Exponential model: reference altitude, m.
    pub ref_alt_m: f64,
    /// Input tables superseding the model.
    pub tables: AtmosphereTables,
}

/// The forces acting during a phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForceConfig {
    /// Central-body gravity.
    pub gravity: GravityConfig,
    /// Aerodynamic drag with the vehicle's constant Cd and reference area.
    pub drag: bool,
    /// Whether the atmosphere co-rotates with the central body (drag uses v − ω×r).
    pub corotating_atmosphere: bool,
    /// The atmosphere (used when `drag` is on, and for air data outputs).
    pub atmosphere: AtmosphereConfig,
    /// Wind.
    pub wind: WindConfig,
    /// Third bodies attracting the vehicle (inverse square, with the indirect term).
    pub third_bodies: Vec<crate::env::ephemeris::Body>,
    /// Solar radiation pressure, if on.
    pub srp: Option<SrpConfig>,
}

/// A mass change applied at the start of a phase (before its first step).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MassChange {
    /// Set the mass to this value, kg.
    SetKg(f64),
    /// Drop this much mass (stage or fairing jettison), kg.
    JettisonKg(f64),
}

/// A repeat series: after phase `through` ends, go back to the phase that declares the repeat,
/// until the series has run `count` times in all.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Repeat {
    /// Total number of executions of the series (≥ 1).
    pub count: u32,
    /// Id of the last phase of the series.
    pub through: u32,
}

/// A special phase series (the paper's adjunct series): when the declaring phase ends, its end
/// state is preserved, phases `first` ..= `through` of the same vehicle are flown from it (in
/// their own sequence), and then the preserved state is restored and the declaring phase's
/// successor flies as if the series had not happened. Series may nest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Special {
    /// Id of the first phase of the series.
    pub first: u32,
    /// Id of the last phase of the series; the state is restored when it ends.
    pub through: u32,
}

/// Engines and throttles of a phase (one entry per engine of the vehicle).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PropulsionConfig {
    /// Whether each engine burns (ignition and cutoff happen at phase changes).
    pub engines_on: Vec<bool>,
    /// Throttle of each engine, 0–1.
    pub throttle: Vec<f64>,
}

impl PropulsionConfig {
    /// Whether any engine burns with a positive throttle.
    pub fn any_on(&self) -> bool {
        self.engines_on.iter().zip(&self.throttle).any(|(on, t)| *on && *t > 0.0)
    }
}

/// Guidance interrupts of a phase: when the engine stops and asks the external node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GuidanceConfig {
    /// Interrupt every this many seconds of simulation time from the phase start; `None`: none.
    pub every_s: Option<f64>,
    /// Interrupt when the phase starts.
    pub at_phase_start: bool,
    /// Wall-clock time to wait for an answer, s (0: forever).
    pub timeout_s: f64,
    /// What happens on a timeout or an invalid answer.
    #[serde(skip)]
    pub policy: crate::cosim::TimeoutPolicy,
    /// The policy's deck name.
    pub policy_name: String,
}

/// One phase, fully resolved.
#[derive(Debug, Clone, Serialize)]
pub struct Phase {
    /// Numeric id (phases run in ascending id order unless `next` says otherwise).
    pub id: u32,
    /// Index of the vehicle in `Mission::vehicles`.
    pub vehicle: usize,
    /// Integration method.
    pub method: Method,
    /// Step control.
    pub step: StepControl,
    /// Print interval, s; `None` prints only at phase boundaries.
    pub print_interval_s: Option<f64>,
    /// Termination criteria (1 to 4); the earliest to fire ends the phase.
    #[serde(skip)]
    pub criteria: Vec<Criterion>,
    /// Criteria as text, for the header print.
    pub criteria_text: Vec<String>,
    /// Mass change at phase start.
    pub mass_change: Option<MassChange>,
    /// Propellant on board set at phase start (a new stage's load), kg.
    pub set_propellant_kg: Option<f64>,
    /// The phase that follows; `None` ends the vehicle's flight.
    pub next: Option<u32>,
    /// Forces.
    pub forces: ForceConfig,
    /// Time tolerance for locating criteria crossings, s.
    pub event_tol_s: f64,
    /// Criteria are sampled at least this often inside a step so short excursions are caught, s.
    pub max_check_interval_s: f64,
    /// Repeat series starting at this phase.
    pub repeat: Option<Repeat>,
    /// Special series flown from this phase's end state.
    pub special: Option<Special>,
    /// Engines on/off and throttles.
    pub propulsion: PropulsionConfig,
    /// The attitude law.
    #[serde(skip)]
    pub steering: crate::steering::Steering,
    /// The attitude law as text, for the header print.
    pub steering_text: String,
    /// Guidance interrupts.
    pub guidance: Option<GuidanceConfig>,
    /// Whether the phase integrates the rigid-body rotation (6DOF) instead of steering (3DOF).
    pub six_dof: bool,
    /// Whether the phase integrates the variational equations (the state transition matrix).
    pub variational: bool,
    /// Whether the vehicle's state at the end of this phase is saved (`save_<vehicle>_<id>.json`).
    pub save: bool,
    /// Attitude set at the phase start before the law takes effect (not carried over).
    #[serde(skip)]
    pub attitude_init: Option<crate::steering::AttitudeInit>,
    /// Whether the vehicle's ablation tables act in this phase.
    pub ablation: bool,
    /// Whether the central body's gravity-gradient torque acts on the rigid body (6DOF).
    pub gravity_gradient_torque: bool,
}
