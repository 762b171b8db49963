//! Comparing recorded runs: the largest difference per vehicle and variable between two
//! recordings ([`diff`], for `mats diff`), a pass/fail check against tolerances
//! ([`DiffReport::check`]), and the first bit-for-bit divergence between two state sequences
//! ([`first_divergence`], for `mats rerun`).
//!
//! States are matched by their stamp (ns since T = 0) and, among states with the same stamp
//! (a phase change prints twice at one instant), by their order: two runs on the same print
//! grid compare point for point; states whose stamp the other run lacks are counted, not
//! interpolated.

mod variable;

pub use variable::{Variable, DIFF_VARIABLES, STATE_FIELDS};

use super::{read_messages, RecordError};
use crate::interface::mats_msgs::{PhaseEvent, VehicleState};
use crate::interface::{decode_cdr, RosMessage};
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use Variable as V;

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

/// Whether `x` is within `tol`; false for NaN.
fn within(x: f64, tol: f64) -> bool {
    x <= tol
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
                if !within(d.max_abs, t) {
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
                } else if let Some(dt) = p.dt_s().filter(|dt| !within(dt.abs(), t)) {
                    out.push(Violation::EventTime { vehicle: p.vehicle.clone(), index: i, dt_s: dt, tol: t });
                }
            }
        }
        out
    }
}
