//! The validated, immutable description of a mission, as the deck loader produces it.

use crate::body::CentralBody;
pub use crate::frame::InertialFrame as IntegrationFrame;
use crate::phase::Phase;
use crate::vars::elements::Elements;
use crate::vars::Var;
use nalgebra::Vector3;
use serde::Serialize;

/// How a vehicle's state at the start of its first phase is given.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialState {
    /// Position (m) and velocity (m/s) in the integration frame.
    Cartesian {
        /// Position, m.
        r_m: Vector3<f64>,
        /// Velocity, m/s.
        v_m_s: Vector3<f64>,
    },
    /// Osculating elements about the central body.
    #[serde(skip)]
    Keplerian(Elements),
    /// Geodetic position with a speed, flight-path angle and azimuth.
    Geodetic {
        /// Geodetic latitude, rad.
        lat_rad: f64,
        /// Longitude, rad.
        lon_rad: f64,
        /// Altitude above the ellipsoid, m.
        alt_m: f64,
        /// Speed, m/s (relative to the rotating body unless `inertial`).
        speed_m_s: f64,
        /// Flight-path angle above the local horizontal, rad.
        fpa_rad: f64,
        /// Azimuth clockwise from north, rad.
        az_rad: f64,
        /// Whether speed/fpa/azimuth are inertial rather than body-relative.
        inertial: bool,
    },
    /// At rest on a launch pad on the rotating body.
    Pad {
        /// Geodetic latitude, rad.
        lat_rad: f64,
        /// Longitude, rad.
        lon_rad: f64,
        /// Altitude above the ellipsoid, m.
        alt_m: f64,
        /// Firing azimuth, clockwise from north, rad.
        azimuth_rad: f64,
    },
    /// A saved phase end of an earlier run (`save = true`): the flight continues from it at
    /// its time, mass, propellant, attitude and body rates.
    Restore(Box<super::snapshot::Snapshot>),
    /// The state of another vehicle at the start of one of its phases (a separated stage).
    FromVehicle {
        /// Index of the parent vehicle.
        vehicle: usize,
        /// Phase of the parent at whose start this vehicle separates.
        phase: u32,
    },
}

/// A vehicle's fixed properties and starting point.
#[derive(Debug, Clone, Serialize)]
pub struct Vehicle {
    /// Name as in the deck.
    pub name: String,
    /// Initial mass, kg.
    pub mass_kg: f64,
    /// Aerodynamic reference area, m².
    pub area_m2: f64,
    /// Drag coefficient: a constant or a table of variables (usually `mach`).
    #[serde(skip)]
    pub cd: crate::vehicle::Quantity,
    /// Initial state.
    pub initial: InitialState,
    /// Id of the first phase flown.
    pub first_phase: u32,
    /// Propellant on board at the start, kg.
    pub propellant_kg: f64,
    /// Engines, in deck order.
    #[serde(skip)]
    pub engines: Vec<crate::vehicle::Engine>,
    /// Rigid-body data for 6DOF phases (`None`: the vehicle flies 3DOF only).
    #[serde(skip)]
    pub rigid_body: Option<crate::dynamics::six_dof::config::RigidBodyConfig>,
    /// Normal- and side-force coefficients, centre of gravity and centres of pressure.
    #[serde(skip)]
    pub aero: crate::vehicle::Aero,
    /// Ablative mass and area loss (acts in phases with `ablation = true`).
    #[serde(skip)]
    pub ablation: Option<crate::vehicle::Ablation>,
}

/// Output requests.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputConfig {
    /// Variables of the text print, in order.
    #[serde(serialize_with = "ser_vars")]
    pub print: Vec<Var>,
    /// Extra variables appended to `trajectory.csv` after the fixed columns.
    #[serde(serialize_with = "ser_vars")]
    pub csv_extra: Vec<Var>,
}

fn ser_vars<S: serde::Serializer>(v: &[Var], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(v.iter().map(|x| x.name()))
}

/// A mission: everything a run needs, validated.
#[derive(Debug, Clone, Serialize)]
pub struct Mission {
    /// Mission name.
    pub name: String,
    /// Epoch of T = 0 as given in the deck (with its time scale).
    pub epoch_text: String,
    /// Epoch of T = 0.
    #[serde(skip)]
    pub epoch: hifitime::Epoch,
    /// Integration frame orientation.
    pub frame: IntegrationFrame,
    /// The central body.
    pub body: CentralBody,
    /// Vehicles.
    pub vehicles: Vec<Vehicle>,
    /// Phases, ascending by id.
    pub phases: Vec<Phase>,
    /// Output requests.
    pub output: OutputConfig,
    /// Guard against endless phase loops: the most phase changes a vehicle may make.
    pub max_phase_changes: u32,
    /// The deck text the mission was loaded from (after overrides).
    #[serde(skip)]
    pub deck_text: String,
    /// The `--set` overrides applied, as given.
    pub overrides: Vec<String>,
    /// Offline guidance commands from the deck (`[[command]]`), by interrupt sequence number.
    #[serde(skip)]
    pub commands: Vec<crate::cosim::Command>,
    /// JPL SPK kernel for third bodies and the Sun; `None` uses the embedded analytic Sun and Moon.
    pub spk_path: Option<std::path::PathBuf>,
    /// The targeting iterator or extremum search of the deck's `[iterate]` section.
    #[serde(skip)]
    pub iterate: Option<crate::iterate::IterateConfig>,
    /// Tracking stations whose radar observations go to `stations.csv`.
    pub stations: Vec<crate::vars::radar::Station>,
}

impl Mission {
    /// The phase with id `id`.
    pub fn phase(&self, id: u32) -> Option<&Phase> {
        self.phases.binary_search_by_key(&id, |p| p.id).ok().map(|i| &self.phases[i])
    }

    /// Index of a vehicle by name.
    pub fn vehicle_index(&self, name: &str) -> Option<usize> {
        self.vehicles.iter().position(|v| v.name == name)
    }
}
