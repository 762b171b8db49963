//! Comparing recorded runs: the largest difference per vehicle and variable between two
//! recordings ([`diff`], for `mats diff`), a pass/fail check against tolerances
//! ([`DiffReport::check`]), and the first bit-for-bit divergence between two state sequences
//! ([`first_divergence`], for `mats rerun`).
//!
//! States are matched by their stamp (ns since T = 0) and, among states with the same stamp
//! (a phase change prints twice at one instant), by their order: two runs on the same print
//! grid compare point for point; states whose stamp the other run lacks are counted, not
//! interpolated.

use super::{read_messages, RecordError};
use crate::interface::mats_msgs::{PhaseEvent, VehicleState};
use crate::interface::{decode_cdr, RosMessage};
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// A scalar compared between two states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Variable {
    /// Stamp, s since T = 0 (also the unit of event-time tolerances).
    Time,
    /// Phase number.
    Phase,
    /// Time since the phase started, s.
    PhaseTime,
    /// Position x, m, integration frame.
    X,
    /// Position y, m.
    Y,
    /// Position z, m.
    Z,
    /// |r_a − r_b|, m.
    Position,
    /// Velocity x, m/s, integration frame.
    Vx,
    /// Velocity y, m/s.
    Vy,
    /// Velocity z, m/s.
    Vz,
    /// |v_a − v_b|, m/s.
    Velocity,
    /// Attitude quaternion x.
    Qx,
    /// Attitude quaternion y.
    Qy,
    /// Attitude quaternion z.
    Qz,
    /// Attitude quaternion w.
    Qw,
    /// Angle of the rotation between the two attitudes, deg.
    Attitude,
    /// Body rate x, rad/s.
    Wx,
    /// Body rate y, rad/s.
    Wy,
    /// Body rate z, rad/s.
    Wz,
    /// Mass, kg.
    Mass,
    /// Geodetic latitude, deg.
    Lat,
    /// Longitude, deg (differences wrapped to ±180°).
    Lon,
    /// Altitude above the ellipsoid, m.
    Alt,
    /// Earth-relative velocity north, m/s.
    Vn,
    /// Earth-relative velocity east, m/s.
    Ve,
    /// Earth-relative velocity down, m/s.
    Vd,
    /// Mach number.
    Mach,
    /// Dynamic pressure, Pa.
    Q,
    /// Sensed acceleration x, m/s², body axes.
    Ax,
    /// Sensed acceleration y, m/s².
    Ay,
    /// Sensed acceleration z, m/s².
    Az,
    /// Number of states (for a divergence in length: `a`, `b` are the counts).
    Count,
}

use Variable as V;

/// Every field compared bit for bit by [`first_divergence`], in that order.
pub const STATE_FIELDS: [Variable; 28] = [
    V::Time,
    V::Phase,
    V::PhaseTime,
    V::X,
    V::Y,
    V::Z,
    V::Vx,
    V::Vy,
    V::Vz,
    V::Qx,
    V::Qy,
    V::Qz,
    V::Qw,
    V::Wx,
    V::Wy,
    V::Wz,
    V::Mass,
    V::Lat,
    V::Lon,
    V::Alt,
    V::Vn,
    V::Ve,
    V::Vd,
    V::Mach,
    V::Q,
    V::Ax,
    V::Ay,
    V::Az,
];

/// The variables `mats diff` reports, in that order.
pub const DIFF_VARIABLES: [Variable; 18] = [
    V::X,
    V::Y,
    V::Z,
    V::Position,
    V::Vx,
    V::Vy,
    V::Vz,
    V::Velocity,
    V::Mass,
    V::Lat,
    V::Lon,
    V::Alt,
    V::Vn,
    V::Ve,
    V::Vd,
    V::Mach,
    V::Q,
    V::Attitude,
];

impl Variable {
    /// Every variable.
    pub const ALL: [Variable; 32] = [
        V::Time,
        V::Phase,
        V::PhaseTime,
        V::X,
        V::Y,
        V::Z,
        V::Position,
        V::Vx,
        V::Vy,
        V::Vz,
        V::Velocity,
        V::Qx,
        V::Qy,
        V::Qz,
        V::Qw,
        V::Attitude,
        V::Wx,
        V::Wy,
        V::Wz,
        V::Mass,
        V::Lat,
        V::Lon,
        V::Alt,
        V::Vn,
        V::Ve,
        V::Vd,
        V::Mach,
        V::Q,
        V::Ax,
        V::Ay,
        V::Az,
        V::Count,
    ];

    /// Name (the `trajectory.csv` column where there is one), used by `--tol NAME=X`.
    pub fn name(self) -> &'static str {
        match self {
            V::Time => "t_s",
            V::Phase => "phase",
            V::PhaseTime => "t_phase_s",
            V::X => "x_m",
            V::Y => "y_m",
            V::Z => "z_m",
            V::Position => "position_m",
            V::Vx => "vx_m_s",
            V::Vy => "vy_m_s",
            V::Vz => "vz_m_s",
            V::Velocity => "velocity_m_s",
            V::Qx => "qx",
            V::Qy => "qy",
            V::Qz => "qz",
            V::Qw => "qw",
            V::Attitude => "attitude_deg",
            V::Wx => "wx_rad_s",
            V::Wy => "wy_rad_s",
            V::Wz => "wz_rad_s",
            V::Mass => "mass_kg",
            V::Lat => "lat_deg",
            V::Lon => "lon_deg",
            V::Alt => "alt_m",
            V::Vn => "vn_m_s",
            V::Ve => "ve_m_s",
            V::Vd => "vd_m_s",
            V::Mach => "mach",
            V::Q => "q_pa",
            V::Ax => "ax_body_m_s2",
            V::Ay => "ay_body_m_s2",
            V::Az => "az_body_m_s2",
            V::Count => "state_count",
        }
    }

    /// Unit of the variable ("1" for none).
    pub fn unit(self) -> &'static str {
        match self {
            V::Time | V::PhaseTime => "s",
            V::X | V::Y | V::Z | V::Position | V::Alt => "m",
            V::Vx | V::Vy | V::Vz | V::Velocity | V::Vn | V::Ve | V::Vd => "m/s",
            V::Attitude | V::Lat | V::Lon => "deg",
            V::Wx | V::Wy | V::Wz => "rad/s",
            V::Mass => "kg",
            V::Q => "Pa",
            V::Ax | V::Ay | V::Az => "m/s2",
            V::Phase | V::Qx | V::Qy | V::Qz | V::Qw | V::Mach | V::Count => "1",
        }
    }

    /// The variable named `name` (see [`name`](Self::name)).
    pub fn from_name(name: &str) -> Option<Variable> {
        Variable::ALL.iter().copied().find(|v| v.name() == name)
    }

    /// The value in `s`; for the difference norms (position, velocity, attitude) the norm of
    /// the vector (|r|, |v|) or the rotation angle from the identity, deg. NaN for `Count`.
    pub fn value(self, s: &VehicleState) -> f64 {
        let q = &s.attitude;
        match self {
            V::Time => s.header.stamp.to_nanos() as f64 * 1e-9,
            V::Phase => f64::from(s.phase),
            V::PhaseTime => s.time_since_phase_start_s,
            V::X => s.position_m[0],
            V::Y => s.position_m[1],
            V::Z => s.position_m[2],
            V::Position => norm(&s.position_m),
            V::Vx => s.velocity_m_s[0],
            V::Vy => s.velocity_m_s[1],
            V::Vz => s.velocity_m_s[2],
            V::Velocity => norm(&s.velocity_m_s),
            V::Qx => q.x,
            V::Qy => q.y,
            V::Qz => q.z,
            V::Qw => q.w,
            V::Attitude => 2.0 * norm(&[q.x, q.y, q.z]).atan2(q.w.abs()).to_degrees(),
            V::Wx => s.body_rates_rad_s[0],
            V::Wy => s.body_rates_rad_s[1],
            V::Wz => s.body_rates_rad_s[2],
            V::Mass => s.mass_kg,
            V::Lat => s.latitude_deg,
            V::Lon => s.longitude_deg,
            V::Alt => s.altitude_m,
            V::Vn => s.velocity_ned_m_s[0],
            V::Ve => s.velocity_ned_m_s[1],
            V::Vd => s.velocity_ned_m_s[2],
            V::Mach => s.mach,
            V::Q => s.dynamic_pressure_pa,
            V::Ax => s.sensed_acceleration_body_m_s2[0],
            V::Ay => s.sensed_acceleration_body_m_s2[1],
            V::Az => s.sensed_acceleration_body_m_s2[2],
            V::Count => f64::NAN,
        }
    }

    /// |a − b|: the norm of the vector difference for position and velocity, the angle of
    /// the relative rotation for the attitude (deg), the wrapped difference for longitude.
    pub fn difference(self, a: &VehicleState, b: &VehicleState) -> f64 {
        match self {
            V::Position => norm(&sub(&a.position_m, &b.position_m)),
            V::Velocity => norm(&sub(&a.velocity_m_s, &b.velocity_m_s)),
            V::Attitude => {
                let (p, q) = (&a.attitude, &b.attitude);
                // Relative rotation p⁻¹ q, without normalising either (both are unit).
                let w = p.w * q.w + p.x * q.x + p.y * q.y + p.z * q.z;
                let x = p.w * q.x - p.x * q.w - p.y * q.z + p.z * q.y;
                let y = p.w * q.y + p.x * q.z - p.y * q.w - p.z * q.x;
                let z = p.w * q.z - p.x * q.y + p.y * q.x - p.z * q.w;
                2.0 * norm(&[x, y, z]).atan2(w.abs()).to_degrees()
            }
            V::Lon => {
                let d = (a.longitude_deg - b.longitude_deg).rem_euclid(360.0);
                if d > 180.0 {
                    360.0 - d
                } else {
                    d
                }
            }
            _ => (self.value(a) - self.value(b)).abs(),
        }
    }

    /// The bits compared by [`first_divergence`] (the f64 bits; the stamp as ns).
    fn bits(self, s: &VehicleState) -> u64 {
        match self {
            V::Time => s.header.stamp.to_nanos() as u64,
            V::Phase => u64::from(s.phase),
            _ => self.value(s).to_bits(),
        }
    }
}

impl fmt::Display for Variable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn sub(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn t_s(s: &VehicleState) -> f64 {
    s.header.stamp.to_nanos() as f64 * 1e-9
}

/// The states and events of one recording.
#[derive(Debug)]
pub struct RecordedRun {
    /// The file.
    pub path: PathBuf,
    /// Every `mats_msgs/VehicleState` on a `…/state` topic, in file order (all vehicles).
    pub states: Vec<VehicleState>,
    /// Every `mats_msgs/PhaseEvent`, in file order.
    pub events: Vec<PhaseEvent>,
    /// Why reading stopped early (a recording cut short); what precedes it was read.
    pub truncated: Option<RecordError>,
}

impl RecordedRun {
    /// Vehicle names in order of first appearance (states, then events).
    pub fn vehicles(&self) -> Vec<&str> {
        let mut names: Vec<&str> = Vec::new();
        let all = self.states.iter().map(|s| s.vehicle.as_str());
        for n in all.chain(self.events.iter().map(|e| e.vehicle.as_str())) {
            if !n.is_empty() && !names.contains(&n) {
                names.push(n);
            }
        }
        names
    }

    /// The states of `vehicle`, in file order.
    pub fn states_of<'a>(&'a self, vehicle: &'a str) -> impl Iterator<Item = &'a VehicleState> + 'a {
        self.states.iter().filter(move |s| s.vehicle == vehicle)
    }
}

/// Reads the states and events of the recording at `path` (see [`RecordedRun`]). A recording
/// cut short is read up to the cut, with the reason in `truncated`.
pub fn read_run(path: impl AsRef<Path>) -> Result<RecordedRun, RecordError> {
    let path = path.as_ref();
    let mut run = RecordedRun { path: path.to_path_buf(), states: Vec::new(), events: Vec::new(), truncated: None };
    for m in read_messages(path)? {
        let m = match m {
            Ok(m) => m,
            Err(e) => {
                run.truncated = Some(e);
                break;
            }
        };
        let decode_err = |source| RecordError::Decode {
            path: path.to_path_buf(),
            topic: m.topic.to_string(),
            log_time_ns: m.log_time_ns,
            source,
        };
        if &*m.type_name == VehicleState::SCHEMA.name && m.topic.ends_with("/state") {
            run.states.push(decode_cdr(&m.data).map_err(decode_err)?);
        } else if &*m.type_name == PhaseEvent::SCHEMA.name {
            run.events.push(decode_cdr(&m.data).map_err(decode_err)?);
        }
    }
    Ok(run)
}

/// The first place two state sequences differ in a bit.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    /// Stamp of the state in `a` (of `b` when `a` has none there), s since T = 0.
    pub t_s: f64,
    /// Vehicle.
    pub vehicle: String,
    /// The first field that differs ([`STATE_FIELDS`] order), or [`Variable::Count`] when one
    /// sequence has more states of the vehicle (then `a`, `b` are the counts).
    pub variable: Variable,
    /// Value in `a`.
    pub a: f64,
    /// Value in `b`.
    pub b: f64,
}

impl fmt::Display for Divergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.variable == V::Count {
            write!(
                f,
                "vehicle `{}`: {} states in the first, {} in the second; the first unmatched is at t = {} s",
                self.vehicle, self.a, self.b, self.t_s
            )
        } else {
            write!(
                f,
                "vehicle `{}`, t = {} s: {} = {:e} vs {:e} (difference {:e} {})",
                self.vehicle,
                self.t_s,
                self.variable,
                self.a,
                self.b,
                self.a - self.b,
                self.variable.unit()
            )
        }
    }
}

/// Groups states by vehicle, vehicles in order of first appearance.
fn by_vehicle(states: &[VehicleState]) -> Vec<(&str, Vec<&VehicleState>)> {
    let mut groups: Vec<(&str, Vec<&VehicleState>)> = Vec::new();
    for s in states {
        match groups.iter_mut().find(|(n, _)| *n == s.vehicle) {
            Some((_, g)) => g.push(s),
            None => groups.push((&s.vehicle, vec![s])),
        }
    }
    groups
}

/// The first bit-for-bit difference between the state sequences `a` and `b` (each all
/// vehicles, in recorded order), comparing each vehicle's states in order, field by field
/// ([`STATE_FIELDS`]: stamp, phase and every number; the epoch text and frame name follow
/// from those); None when they are identical. Over vehicles, the divergence with the earliest
/// time is returned (the first vehicle of `a` on a tie).
pub fn first_divergence(a: &[VehicleState], b: &[VehicleState]) -> Option<Divergence> {
    let ga = by_vehicle(a);
    let gb = by_vehicle(b);
    let mut names: Vec<&str> = ga.iter().map(|(n, _)| *n).collect();
    names.extend(gb.iter().map(|(n, _)| *n).filter(|n| !ga.iter().any(|(m, _)| m == n)));
    let empty = Vec::new();
    let mut best: Option<Divergence> = None;
    for name in names {
        let sa = ga.iter().find(|(n, _)| *n == name).map_or(&empty, |(_, g)| g);
        let sb = gb.iter().find(|(n, _)| *n == name).map_or(&empty, |(_, g)| g);
        let found = sa.iter().zip(sb.iter()).find_map(|(x, y)| {
            STATE_FIELDS.iter().find(|f| f.bits(x) != f.bits(y)).map(|&f| Divergence {
                t_s: t_s(x),
                vehicle: name.to_string(),
                variable: f,
                a: f.value(x),
                b: f.value(y),
            })
        });
        let found = found.or_else(|| {
            let n = sa.len().min(sb.len());
            (sa.len() != sb.len()).then(|| Divergence {
                t_s: sa.get(n).or_else(|| sb.get(n)).map_or(0.0, |s| t_s(s)),
                vehicle: name.to_string(),
                variable: V::Count,
                a: sa.len() as f64,
                b: sb.len() as f64,
            })
        });
        if let Some(d) = found {
            if best.as_ref().is_none_or(|b| d.t_s < b.t_s) {
                best = Some(d);
            }
        }
    }
    best
}

/// The largest difference of one variable over the matched states of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableDiff {
    /// The variable.
    pub variable: Variable,
    /// Largest |a − b| (see [`Variable::difference`]); NaN when a value is NaN.
    pub max_abs: f64,
    /// Time of the largest difference, s since T = 0.
    pub t_s: f64,
    /// Value in the first recording there ([`Variable::value`]).
    pub a: f64,
    /// Value in the second recording there.
    pub b: f64,
    /// Root mean square of |a − b| over the matched states.
    pub rms: f64,
}

/// The comparison of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleDiff {
    /// Vehicle.
    pub vehicle: String,
    /// States matched (same stamp, same order among equal stamps).
    pub compared: usize,
    /// States of the first recording without a match in the second.
    pub only_a: usize,
    /// States of the second recording without a match in the first.
    pub only_b: usize,
    /// Stamp of the last state in each recording, s.
    pub end_t_s: (Option<f64>, Option<f64>),
    /// One entry per [`DIFF_VARIABLES`] (empty when nothing was matched).
    pub variables: Vec<VariableDiff>,
}

/// Two events side by side: the k-th event of a vehicle in each recording.
#[derive(Debug, Clone, PartialEq)]
pub struct EventPair {
    /// Vehicle (empty for run-wide events).
    pub vehicle: String,
    /// The event in the first recording.
    pub a: Option<PhaseEvent>,
    /// The event in the second recording.
    pub b: Option<PhaseEvent>,
}

impl EventPair {
    /// Whether both exist with the same kind, phase and next phase.
    pub fn same_kind(&self) -> bool {
        match (&self.a, &self.b) {
            (Some(a), Some(b)) => a.kind == b.kind && a.phase == b.phase && a.next_phase == b.next_phase,
            _ => false,
        }
    }

    /// Time of the event in b minus in a, s (None unless both exist).
    pub fn dt_s(&self) -> Option<f64> {
        match (&self.a, &self.b) {
            (Some(a), Some(b)) => Some((b.header.stamp.to_nanos() - a.header.stamp.to_nanos()) as f64 * 1e-9),
            _ => None,
        }
    }
}

/// The comparison of two recordings.
#[derive(Debug, Clone, PartialEq)]
pub struct DiffReport {
    /// Vehicles in both, in the first recording's order.
    pub vehicles: Vec<VehicleDiff>,
    /// Vehicles only in the first recording.
    pub only_in_a: Vec<String>,
    /// Vehicles only in the second recording.
    pub only_in_b: Vec<String>,
    /// Events side by side, per vehicle in order.
    pub events: Vec<EventPair>,
}

/// Compares `a` with `b`, every vehicle or only `vehicle`.
pub fn diff(a: &RecordedRun, b: &RecordedRun, vehicle: Option<&str>) -> DiffReport {
    let keep = |n: &str| vehicle.is_none_or(|v| v == n);
    let va: Vec<&str> = a.vehicles().into_iter().filter(|n| keep(n)).collect();
    let vb: Vec<&str> = b.vehicles().into_iter().filter(|n| keep(n)).collect();
    let mut report = DiffReport {
        vehicles: Vec::new(),
        only_in_a: va.iter().filter(|n| !vb.contains(n)).map(|n| n.to_string()).collect(),
        only_in_b: vb.iter().filter(|n| !va.contains(n)).map(|n| n.to_string()).collect(),
        events: Vec::new(),
    };
    for name in va.iter().filter(|n| vb.contains(n)) {
        report.vehicles.push(diff_vehicle(name, a, b));
    }
    let mut names: Vec<&str> = va.clone();
    names.extend(vb.iter().filter(|n| !va.contains(n)));
    if vehicle.is_none() {
        names.push("");
    }
    for name in names {
        let ea: Vec<&PhaseEvent> = a.events.iter().filter(|e| e.vehicle == name).collect();
        let eb: Vec<&PhaseEvent> = b.events.iter().filter(|e| e.vehicle == name).collect();
        for k in 0..ea.len().max(eb.len()) {
            report.events.push(EventPair {
                vehicle: name.to_string(),
                a: ea.get(k).map(|e| (*e).clone()),
                b: eb.get(k).map(|e| (*e).clone()),
            });
        }
    }
    report
}

fn diff_vehicle(name: &str, a: &RecordedRun, b: &RecordedRun) -> VehicleDiff {
    // Key: (stamp ns, occurrence among equal stamps).
    let mut index: HashMap<(i64, u32), &VehicleState> = HashMap::new();
    let mut seen: HashMap<i64, u32> = HashMap::new();
    for s in b.states_of(name) {
        let t = s.header.stamp.to_nanos();
        let k = seen.entry(t).or_insert(0);
        index.insert((t, *k), s);
        *k += 1;
    }
    let n_b = index.len();
    let mut acc: Vec<VariableDiff> = DIFF_VARIABLES
        .iter()
        .map(|&variable| VariableDiff {
            variable,
            max_abs: f64::NEG_INFINITY,
            t_s: f64::NAN,
            a: f64::NAN,
            b: f64::NAN,
            rms: 0.0,
        })
        .collect();
    let (mut compared, mut only_a) = (0, 0);
    let mut seen_a: HashMap<i64, u32> = HashMap::new();
    let mut end_a = None;
    for sa in a.states_of(name) {
        let t = sa.header.stamp.to_nanos();
        end_a = Some(t_s(sa));
        let k = seen_a.entry(t).or_insert(0);
        let key = (t, *k);
        *k += 1;
        let Some(sb) = index.get(&key) else {
            only_a += 1;
            continue;
        };
        compared += 1;
        for e in acc.iter_mut() {
            let d = e.variable.difference(sa, sb);
            e.rms += d * d; // the sum of squares until the end
                            // A NaN difference is the largest and stays.
            let larger = if d.is_nan() { !e.max_abs.is_nan() } else { d > e.max_abs };
            if larger {
                e.max_abs = d;
                e.t_s = t_s(sa);
                e.a = e.variable.value(sa);
                e.b = e.variable.value(sb);
            }
        }
    }
    let end_b = b.states_of(name).last().map(t_s);
    let variables = if compared == 0 {
        Vec::new()
    } else {
        for e in acc.iter_mut() {
            e.rms = (e.rms / compared as f64).sqrt();
        }
        acc
    };
    VehicleDiff {
        vehicle: name.to_string(),
        compared,
        only_a,
        only_b: n_b - compared,
        end_t_s: (end_a, end_b),
        variables,
    }
}

/// Tolerances of a pass/fail comparison.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tolerances {
    /// Applies to every reported variable in its own unit, and to event times (s), unless a
    /// per-variable tolerance is given. None: only the per-variable ones are checked.
    pub all: Option<f64>,
    /// Per-variable tolerances; [`Variable::Time`] (`t_s`) is the event-time tolerance.
    pub per_variable: Vec<(Variable, f64)>,
}

impl Tolerances {
    /// The tolerance of `v`, if any.
    pub fn of(&self, v: Variable) -> Option<f64> {
        self.per_variable.iter().rev().find(|(w, _)| *w == v).map(|(_, t)| *t).or(self.all)
    }
}

/// Why a comparison failed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Violation {
    /// A variable differs by more than its tolerance.
    Variable {
        /// Vehicle.
        vehicle: String,
        /// The variable.
        variable: Variable,
        /// Largest difference.
        max_abs: f64,
        /// Where.
        t_s: f64,
        /// Tolerance.
        tol: f64,
    },
    /// A vehicle is in one recording only.
    MissingVehicle {
        /// Vehicle.
        vehicle: String,
        /// Whether the first recording has it (else the second).
        in_a: bool,
    },
    /// States without a match in the other recording (different print grids or lengths).
    UnmatchedStates {
        /// Vehicle.
        vehicle: String,
        /// Unmatched in the first.
        only_a: usize,
        /// Unmatched in the second.
        only_b: usize,
    },
    /// Event sequences differ (kind, phase, next phase, or one has more).
    EventMismatch {
        /// Vehicle.
        vehicle: String,
        /// Index of the event among the vehicle's events.
        index: usize,
    },
    /// An event happens at times further apart than the `t_s` tolerance.
    EventTime {
        /// Vehicle.
        vehicle: String,
        /// Index of the event among the vehicle's events.
        index: usize,
        /// Time in b minus in a, s.
        dt_s: f64,
        /// Tolerance, s.
        tol: f64,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::Variable { vehicle, variable, max_abs, t_s, tol } => write!(
                f,
                "vehicle `{vehicle}`: {variable} differs by {max_abs:.6e} {} at t = {t_s} s, tolerance {tol:e}",
                variable.unit()
            ),
            Violation::MissingVehicle { vehicle, in_a } => {
                let (has, lacks) = if *in_a { ("first", "second") } else { ("second", "first") };
                write!(f, "vehicle `{vehicle}` is in the {has} recording but not in the {lacks}")
            }
            Violation::UnmatchedStates { vehicle, only_a, only_b } => write!(
                f,
                "vehicle `{vehicle}`: {only_a} states of the first and {only_b} of the second have no state at the same time in the other"
            ),
            Violation::EventMismatch { vehicle, index } => {
                write!(f, "vehicle `{vehicle}`: event {index} differs in kind, phase or presence")
            }
            Violation::EventTime { vehicle, index, dt_s, tol } => {
                write!(f, "vehicle `{vehicle}`: event {index} is {dt_s:e} s apart, tolerance {tol:e} s")
            }
        }
    }
}

impl DiffReport {
    /// Everything that fails `tol`: variables beyond their tolerance, vehicles in one
    /// recording only, unmatched states, and (with a `t_s` tolerance) differing event
    /// sequences or event times. Empty = pass.
    pub fn check(&self, tol: &Tolerances) -> Vec<Violation> {
        let mut out = Vec::new();
        for (list, in_a) in [(&self.only_in_a, true), (&self.only_in_b, false)] {
            out.extend(list.iter().map(|v| Violation::MissingVehicle { vehicle: v.clone(), in_a }));
        }
        for v in &self.vehicles {
            if v.only_a > 0 || v.only_b > 0 {
                out.push(Violation::UnmatchedStates { vehicle: v.vehicle.clone(), only_a: v.only_a, only_b: v.only_b });
            }
            for d in &v.variables {
                let Some(t) = tol.of(d.variable) else { continue };
                if !(d.max_abs <= t) {
                    out.push(Violation::Variable {
                        vehicle: v.vehicle.clone(),
                        variable: d.variable,
                        max_abs: d.max_abs,
                        t_s: d.t_s,
                        tol: t,
                    });
                }
            }
        }
        if let Some(t) = tol.of(V::Time) {
            let mut index: HashMap<&str, usize> = HashMap::new();
            let missing = |v: &String| self.only_in_a.contains(v) || self.only_in_b.contains(v);
            for p in self.events.iter().filter(|p| !missing(&p.vehicle)) {
                let k = index.entry(&p.vehicle).or_insert(0);
                let i = *k;
                *k += 1;
                if !p.same_kind() {
                    out.push(Violation::EventMismatch { vehicle: p.vehicle.clone(), index: i });
                } else if let Some(dt) = p.dt_s().filter(|dt| !(dt.abs() <= t)) {
                    out.push(Violation::EventTime { vehicle: p.vehicle.clone(), index: i, dt_s: dt, tol: t });
                }
            }
        }
        out
    }
}
