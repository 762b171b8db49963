//! The deck's TOML shape: what a user may write. Every table denies unknown keys so a typo is
//! an error with its location. Values here are as written (units in the key names); the
//! resolver turns them into SI and validates them.

use serde::Deserialize;
use std::collections::BTreeMap;

/// The whole deck.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeckInput {
    pub mission: MissionInput,
    #[serde(default)]
    pub central_body: Option<CentralBodyInput>,
    #[serde(default)]
    pub output: Option<OutputInput>,
    #[serde(default)]
    pub ephemeris: Option<EphemerisInput>,
    /// Offline guidance commands, answered in place of an external node.
    #[serde(default)]
    pub command: Vec<CommandInput>,
    pub vehicle: BTreeMap<String, VehicleInput>,
    pub phase: BTreeMap<String, PhaseInput>,
    /// The targeting iterator or extremum search.
    #[serde(default)]
    pub iterate: Option<IterateInput>,
    /// Tracking stations on the central body (radar observations in `stations.csv`).
    #[serde(default)]
    pub station: BTreeMap<String, StationInput>,
}

/// `[station.NAME]`: a tracking station at a geodetic position on the central body.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationInput {
    pub lat_deg: f64,
    pub lon_deg: f64,
    /// Height above the ellipsoid, m (default 0).
    pub alt_m: Option<f64>,
    /// Lowest elevation at which the station sees the vehicle, deg (default 0).
    pub min_elevation_deg: Option<f64>,
}

/// `[iterate]`: vary deck inputs to meet goals (Newton–Raphson) or to maximise or minimise
/// one variable (extremum search).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IterateInput {
    pub max_trajectories: Option<u32>,
    pub print_partials: Option<bool>,
    /// d goal / d input (rows: goals, columns: inputs) in place of the first perturbed trajectories.
    pub partials: Option<Vec<Vec<f64>>>,
    pub vary: Vec<VaryInput>,
    #[serde(default)]
    pub goal: Vec<GoalInput>,
    pub extremum: Option<ExtremumInput>,
}

/// `[[iterate.vary]]`: a numeric deck input by its `--set` path; `max_step` defaults to
/// 1000 perturbations.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VaryInput {
    pub path: String,
    pub perturbation: f64,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub max_step: Option<f64>,
}

/// `[[iterate.goal]]`: `var` at the end of `phase` (or the vehicle's final state) = `value`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalInput {
    pub var: String,
    pub phase: Option<u32>,
    pub vehicle: Option<String>,
    pub value: f64,
    pub tol: f64,
}

/// `[iterate.extremum]`: maximise or minimise `var` at the end of `phase`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExtremumInput {
    pub var: String,
    pub phase: Option<u32>,
    pub vehicle: Option<String>,
    pub sense: String,
    pub tol: f64,
}

/// `[mission]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionInput {
    pub name: String,
    /// Epoch of T = 0 with its time scale, e.g. "2000-01-01T12:00:00 TT".
    pub epoch: String,
    #[serde(default)]
    pub central_body: Option<String>,
    #[serde(default)]
    pub frame: Option<String>,
    #[serde(default)]
    pub max_phase_changes: Option<u32>,
}

/// `[central_body]`: overrides of the body's constants.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CentralBodyInput {
    pub mu_m3_s2: Option<f64>,
    pub mu_km3_s2: Option<f64>,
    pub equatorial_radius_m: Option<f64>,
    pub equatorial_radius_km: Option<f64>,
    pub flattening: Option<f64>,
    pub inverse_flattening: Option<f64>,
    pub rotation_rate_rad_s: Option<f64>,
    pub greenwich_angle_deg: Option<f64>,
}

/// `[output]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputInput {
    /// Prebuilt print list: "standard" or "orbital".
    pub print: Option<String>,
    /// Replace the print list entirely.
    pub print_vars: Option<Vec<String>>,
    /// Append to the print list.
    pub append: Option<Vec<String>>,
    /// Extra CSV columns.
    pub csv: Option<Vec<String>>,
}

/// `[vehicle.NAME]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleInput {
    pub mass_kg: f64,
    #[serde(default)]
    pub area_m2: Option<f64>,
    #[serde(default)]
    pub cd: Option<QuantityInput>,
    #[serde(default)]
    pub first_phase: Option<u32>,
    /// Propellant on board at the start, kg (for the `propellant_kg` variable and burn-out).
    #[serde(default)]
    pub propellant_kg: Option<f64>,
    #[serde(default)]
    pub engines: Vec<EngineInput>,
    pub initial: InitialInput,
    /// Normal-force coefficient (along −z body).
    #[serde(default)]
    pub cn: Option<QuantityInput>,
    /// Side-force coefficient (along +y body).
    #[serde(default)]
    pub cy: Option<QuantityInput>,
    /// Centre of gravity along body x, m (6DOF only).
    #[serde(default)]
    pub cg_x_m: Option<QuantityInput>,
    /// Centre-of-gravity offset in pitch (body z), m (6DOF only).
    #[serde(default)]
    pub cg_offset_pitch_m: Option<QuantityInput>,
    /// Centre-of-gravity offset in yaw (body y), m (6DOF only).
    #[serde(default)]
    pub cg_offset_yaw_m: Option<QuantityInput>,
    /// Centre of pressure in the pitch plane, body x, m (6DOF only).
    #[serde(default)]
    pub cp_pitch_x_m: Option<QuantityInput>,
    /// Centre of pressure in the yaw plane, body x, m (6DOF only).
    #[serde(default)]
    pub cp_yaw_x_m: Option<QuantityInput>,
    /// `[vehicle.NAME.ablation]`: mass and area loss tables.
    #[serde(default)]
    pub ablation: Option<AblationInput>,
    /// Mass properties and initial rotation for 6DOF phases.
    #[serde(default)]
    pub rigid_body: Option<RigidBodyInput>,
}

/// `[vehicle.NAME.rigid_body]`: inertia about the c.g. in body axes (products with the
/// `∫xy dm` sign), the initial attitude relative to local NED and the initial body rates (the
/// c.g. is the vehicle's `cg_x_m`, `cg_offset_pitch_m`, `cg_offset_yaw_m`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidBodyInput {
    pub ixx_kg_m2: QuantityInput,
    pub iyy_kg_m2: QuantityInput,
    pub izz_kg_m2: QuantityInput,
    pub ixy_kg_m2: Option<QuantityInput>,
    pub ixz_kg_m2: Option<QuantityInput>,
    pub iyz_kg_m2: Option<QuantityInput>,
    /// Yaw, pitch, roll (3-2-1) relative to local geodetic North-East-Down, deg.
    pub euler_ned_deg: Option<[f64; 3]>,
    /// Or the attitude as a unit quaternion [w, x, y, z] body → local NED.
    pub quat_ned: Option<[f64; 4]>,
    /// Initial body rates p, q, r, deg/s.
    pub rates_deg_s: Option<[f64; 3]>,
    /// "inertial" (default) or "earth".
    pub rates_relative_to: Option<String>,
    pub aero: Option<AeroMomentsInput>,
    pub autopilot: Option<AutopilotInput>,
}

/// `[vehicle.NAME.rigid_body.autopilot]`: the attitude loop that executes guidance attitude
/// commands in 6DOF phases.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutopilotInput {
    /// Natural frequency of the attitude loop, rad/s.
    pub bandwidth_rad_s: f64,
    /// Damping ratio (default 0.7).
    pub damping: Option<f64>,
    /// Largest control moment per body axis, N·m (default: unlimited).
    pub max_moment_nm: Option<[f64; 3]>,
}

/// `aero = { span_m, chord_m, cl, cm, cn, clp_per_rad, … }`: moment coefficients about the
/// moment reference point (the body origin).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroMomentsInput {
    pub span_m: Option<f64>,
    pub chord_m: Option<f64>,
    pub cl: Option<QuantityInput>,
    pub cm: Option<QuantityInput>,
    pub cn: Option<QuantityInput>,
    pub clp_per_rad: Option<f64>,
    pub clr_per_rad: Option<f64>,
    pub cmq_per_rad: Option<f64>,
    pub cm_alpha_dot_per_rad: Option<f64>,
    pub cnp_per_rad: Option<f64>,
    pub cnr_per_rad: Option<f64>,
}

/// `[vehicle.NAME.ablation]`: `mass_rate_kg_s` (≥ 0) and optional `area_loss_m2`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AblationInput {
    pub mass_rate_kg_s: QuantityInput,
    pub area_loss_m2: Option<QuantityInput>,
}

/// A number or a table of variables.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum QuantityInput {
    Number(f64),
    Table(crate::table::TableSpec),
}

/// `[[vehicle.NAME.engines]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineInput {
    pub name: String,
    pub thrust_vac_n: Option<QuantityInput>,
    pub isp_vac_s: Option<QuantityInput>,
    pub mass_flow_kg_s: Option<QuantityInput>,
    #[serde(default)]
    pub exit_area_m2: Option<f64>,
    #[serde(default)]
    pub direction_body: Option<[f64; 3]>,
    #[serde(default)]
    pub location_body_m: Option<[f64; 3]>,
    /// Thrust misalignment from body x in pitch (toward −z), deg; excludes `direction_body`.
    #[serde(default)]
    pub cant_pitch_deg: Option<f64>,
    /// Thrust misalignment from body x in yaw (toward +y), deg.
    #[serde(default)]
    pub cant_yaw_deg: Option<f64>,
}

/// `steering = { law = "...", … }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteeringInput {
    pub law: String,
    pub pitch_deg: Option<QuantityInput>,
    pub yaw_deg: Option<QuantityInput>,
    pub roll_deg: Option<QuantityInput>,
    pub az_deg: Option<QuantityInput>,
    pub rates_deg_s: Option<[f64; 3]>,
    /// `rate_tables`: rates about body x, y, z, deg/s (numbers or tables).
    pub roll_rate_deg_s: Option<QuantityInput>,
    pub pitch_rate_deg_s: Option<QuantityInput>,
    pub yaw_rate_deg_s: Option<QuantityInput>,
}

/// `attitude_init = { align = "launch_vertical" | "inertial_velocity" | "relative_velocity" }`
/// or `attitude_init = { body_axes = [[x], [y], [z]] }` (rows: body axes in the integration
/// frame).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeInitInput {
    pub align: Option<String>,
    pub body_axes: Option<[[f64; 3]; 3]>,
}

/// A bool for every engine, or one per engine.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum PerEngine<T> {
    All(T),
    Each(Vec<T>),
}

/// `[vehicle.NAME.initial.KIND]`: exactly one kind.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum InitialInput {
    Cartesian(CartesianInput),
    Keplerian(KeplerianInput),
    Geodetic(GeodeticInput),
    Pad(PadInput),
    FromVehicle(FromVehicleInput),
    Restore(RestoreInput),
}

/// `initial.restore = { file = "save_sat_20.json" }`: a snapshot saved by a `save = true` phase.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestoreInput {
    pub file: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CartesianInput {
    pub r_m: Option<[f64; 3]>,
    pub r_km: Option<[f64; 3]>,
    pub v_m_s: Option<[f64; 3]>,
    pub v_km_s: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KeplerianInput {
    pub sma_km: Option<f64>,
    pub sma_m: Option<f64>,
    pub ecc: f64,
    pub inc_deg: f64,
    pub raan_deg: f64,
    pub argp_deg: f64,
    pub ta_deg: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeodeticInput {
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub alt_m: f64,
    pub speed_m_s: f64,
    pub fpa_deg: f64,
    pub az_deg: f64,
    #[serde(default)]
    pub inertial: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PadInput {
    pub lat_deg: f64,
    pub lon_deg: f64,
    #[serde(default)]
    pub alt_m: f64,
    pub azimuth_deg: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FromVehicleInput {
    pub vehicle: String,
    pub phase: u32,
}

/// `[phase.ID]`: every key optional; what is missing carries over from the vehicle's previous
/// phase (or the built-in default for its first phase).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseInput {
    pub vehicle: Option<String>,
    pub integrator: Option<String>,
    pub step_s: Option<f64>,
    pub variable_step: Option<bool>,
    pub rel_tol: Option<f64>,
    pub abs_tol: Option<f64>,
    pub min_step_s: Option<f64>,
    pub max_step_s: Option<f64>,
    pub print_interval_s: Option<f64>,
    pub end: Option<Vec<CriterionInput>>,
    pub duration_s: Option<f64>,
    pub set_mass_kg: Option<f64>,
    pub jettison_kg: Option<f64>,
    pub set_propellant_kg: Option<f64>,
    pub next: Option<u32>,
    pub repeat: Option<RepeatInput>,
    /// A special phase series flown from this phase's end state before the mission goes on.
    pub special: Option<SpecialInput>,
    pub event_tol_s: Option<f64>,
    pub max_check_interval_s: Option<f64>,
    pub gravity: Option<GravityInput>,
    pub drag: Option<bool>,
    pub corotating_atmosphere: Option<bool>,
    pub atmosphere: Option<AtmosphereInput>,
    pub wind: Option<WindInput>,
    pub third_bodies: Option<Vec<String>>,
    pub srp: Option<SrpInput>,
    pub engines_on: Option<PerEngine<bool>>,
    pub throttle: Option<PerEngine<f64>>,
    pub steering: Option<SteeringInput>,
    pub guidance: Option<GuidanceInput>,
    /// Degrees of freedom: 3 (point mass, attitude from steering) or 6 (rigid body).
    pub dof: Option<u8>,
    /// Integrate the state transition matrix with the trajectory (3DOF).
    pub variational: Option<bool>,
    /// Save the state at the end of this phase (this phase only; not carried over).
    pub save: Option<bool>,
    /// Attitude at the phase start (applies to this phase only).
    pub attitude_init: Option<AttitudeInitInput>,
    /// Whether the vehicle's ablation tables act (carries over; default false).
    pub ablation: Option<bool>,
    /// Whether the central body's gravity-gradient torque acts in 6DOF (carries over; default
    /// false).
    pub gravity_gradient_torque: Option<bool>,
}

/// `guidance = { every_s = 1.0, at_phase_start = true, timeout_s = 5.0, on_timeout = "abort" }`;
/// `on_timeout = "default"` applies `default_throttle` / `default_engines_on` with the phase's
/// attitude law.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceInput {
    pub every_s: Option<f64>,
    pub at_phase_start: Option<bool>,
    pub timeout_s: Option<f64>,
    pub on_timeout: Option<String>,
    pub default_throttle: Option<Vec<f64>>,
    pub default_engines_on: Option<Vec<bool>>,
    /// `false` turns guidance interrupts off from this phase on.
    pub enabled: Option<bool>,
}

/// `wind = { ned_m_s = [n, e, d] }` or `wind = { north_m_s = TABLE, east_m_s = TABLE, … }`;
/// tables take `args = ["alt_m"]`. `wind = "none"` is written as `wind = {}`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindInput {
    pub ned_m_s: Option<[f64; 3]>,
    pub north_m_s: Option<crate::table::TableSpec>,
    pub east_m_s: Option<crate::table::TableSpec>,
    pub down_m_s: Option<crate::table::TableSpec>,
}

/// `srp = { area_m2 = …, cr = …, shadow = "conical", poynting_robertson = false }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SrpInput {
    pub area_m2: f64,
    pub cr: Option<f64>,
    pub shadow: Option<String>,
    pub poynting_robertson: Option<bool>,
}

/// `{ var = "...", op = "rise|fall|cross|reach", value = ... }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriterionInput {
    pub var: String,
    pub op: crate::phase::CrossOp,
    pub value: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RepeatInput {
    pub count: u32,
    pub through: Option<u32>,
}

/// `special = { first = 100, through = 120 }`: when this phase ends, fly phases `first` ..=
/// `through` (default `first`) from its end state, then restore that state and go on.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecialInput {
    pub first: u32,
    pub through: Option<u32>,
}

/// `gravity = { model = "point" | "zonal" | "harmonics" | "moon_triaxial", … }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravityInput {
    pub model: String,
    /// Zonal constant set: "wgs84", "egm96", "jgm3".
    pub set: Option<String>,
    pub j2: Option<f64>,
    pub j3: Option<f64>,
    pub j4: Option<f64>,
    pub r_ref_m: Option<f64>,
    /// Harmonics field: "egm96", "jgm3", "eigen6s" or a .gfc path.
    pub field: Option<String>,
    pub degree: Option<usize>,
    pub order: Option<usize>,
}

/// `atmosphere = { model = "...", … }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereInput {
    pub model: String,
    pub rho0_kg_m3: Option<f64>,
    pub scale_height_m: Option<f64>,
    pub ref_alt_m: Option<f64>,
    pub temperature_k: Option<crate::table::TableSpec>,
    pub pressure_pa: Option<crate::table::TableSpec>,
    pub density_kg_m3: Option<crate::table::TableSpec>,
    pub speed_of_sound_m_s: Option<crate::table::TableSpec>,
}

/// `[ephemeris]`: where third-body positions come from.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EphemerisInput {
    /// Path of a JPL SPK kernel (e.g. de421.bsp); absent = the embedded analytic Sun and Moon.
    pub spk: Option<String>,
}

/// `[[command]]`: the answer to guidance interrupt `sequence` (1, 2, … in the order the run
/// raises them). Attitude: `attitude_quat = [w, x, y, z]` (body → integration frame) or
/// `body_rates_deg_s = [p, q, r]`; `throttle`, `engines_on` per engine; `end_phase = true` or
/// `jump_to_phase = ID`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandInput {
    pub sequence: u64,
    pub attitude_quat: Option<[f64; 4]>,
    pub body_rates_deg_s: Option<[f64; 3]>,
    #[serde(default)]
    pub throttle: Vec<f64>,
    #[serde(default)]
    pub engines_on: Vec<bool>,
    pub end_phase: Option<bool>,
    pub jump_to_phase: Option<u32>,
}
