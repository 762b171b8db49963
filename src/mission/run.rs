//! The run loop: each vehicle flies its phase chain; the sequencer steps the integrator,
//! evaluates criteria on accepted steps, locates crossings, applies phase changes and services
//! print interrupts.

use super::{initial_state, Mission};
use crate::cosim::{
    AttitudeCommand, Command, GuidanceLink, GuidanceQuery, InterruptKind, LinkAnswer, PhaseRequest, TimeoutPolicy,
};
use crate::dynamics::six_dof::{set_rotation, DIM_6DOF};
use crate::dynamics::variational::STM_LEN;

/// The longest state vector a phase integrates: the 3DOF full layout with the STM (the 6DOF
/// state is shorter).
const MAX_STATE: usize = crate::dynamics::FULL_DIM + STM_LEN;
const _: () = assert!(DIM_6DOF <= MAX_STATE);
use crate::dynamics::{build_forces, DynamicsError, Flight, PointMass3Dof, Propulsion, RigidBody, RunContext};
use crate::integrate::{IntegrateError, Integrator, StepOutcome};
use crate::phase::locate::illinois;
use crate::phase::{Criterion, MassChange, Phase};
use crate::steering::{LaunchFrame, Steering};
use crate::vars::{Derived, Var};
use nalgebra::UnitQuaternion;
use nalgebra::Vector3;
use serde::Serialize;

mod interrupt;
use interrupt::interrupt;

/// Kinds of phase events.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseEventKind {
    /// A phase started.
    PhaseStart,
    /// A phase ended because a criterion fired.
    PhaseEnd,
    /// Mass was dropped or set at a phase start.
    Jettison,
    /// A vehicle separated from its parent and began its own flight.
    Separation,
    /// The vehicle's flight ended (last phase over).
    RunEnd,
    /// A guidance interrupt was serviced (a command applied).
    Interrupt,
    /// A guidance query timed out (or the peer disconnected); the phase's policy applied.
    Timeout,
    /// A guidance command was invalid and rejected; the phase's policy applied.
    CommandRejected,
    /// A guidance command ended the phase or jumped to another phase.
    Jump,
}

/// One phase event, as reported to sinks and in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseEventRecord {
    /// Time since T = 0, s.
    pub t_s: f64,
    /// Vehicle name.
    pub vehicle: String,
    /// Phase id.
    pub phase: u32,
    /// What happened.
    pub kind: PhaseEventKind,
    /// Criteria that fired (text), for phase ends; several when they tie.
    pub criterion: Option<String>,
    /// Free-form detail (mass values, next phase).
    pub detail: Option<String>,
}

/// Final state of a vehicle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleFinal {
    /// Time since T = 0, s.
    pub t_s: f64,
    /// Position in the integration frame, m.
    pub r_m: [f64; 3],
    /// Velocity in the integration frame, m/s.
    pub v_m_s: [f64; 3],
    /// Mass, kg.
    pub mass_kg: f64,
    /// Last phase flown.
    pub phase: u32,
}

/// Everything a run reports at the end.
#[derive(Debug, Clone, Default, Serialize)]
pub struct RunSummary {
    /// Final state per vehicle, in deck order.
    pub finals: Vec<(String, VehicleFinal)>,
    /// Every phase event in the order it happened (per vehicle, vehicles in flight order).
    pub events: Vec<PhaseEventRecord>,
    /// Right-hand-side evaluations, all vehicles.
    pub rhs_evaluations: u64,
    /// Accepted integration steps, all vehicles.
    pub steps: u64,
    /// The state at the end of every phase flown, in the order flown (for the iterator's
    /// constraints; not written to summary.json).
    #[serde(skip)]
    pub phase_ends: Vec<PhaseEndState>,
}

/// The state of a vehicle when one of its phases ended.
#[derive(Debug, Clone, Copy)]
pub struct PhaseEndState {
    /// Index of the vehicle in the mission.
    pub vehicle: usize,
    /// Phase id.
    pub phase: u32,
    /// Everything derived at the phase end.
    pub d: Derived,
}

/// A print point handed to sinks.
pub struct PrintPoint<'a> {
    /// Vehicle name.
    pub vehicle: &'a str,
    /// Phase id.
    pub phase: u32,
    /// Everything derivable at the instant.
    pub d: &'a Derived,
}

/// Where print points and events go (CSV, text print, recorder, ROS publisher…).
pub trait Sink {
    /// A print point.
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()>;
    /// A phase event.
    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()>;
    /// A guidance exchange: the query the engine sent and what it did with the answer (the
    /// command applied, `None` when the policy kept the previous one).
    fn guidance(&mut self, _query: &GuidanceQuery, _applied: Option<&Command>) -> std::io::Result<()> {
        Ok(())
    }
    /// The answer a guidance link returned for `query`, exactly as received (before
    /// validation: it may yet be rejected); called before [`guidance`](Self::guidance) for the
    /// same query. The recorder keeps it so that `mats rerun` can feed the same bytes back.
    fn guidance_answer(&mut self, _query: &GuidanceQuery, _answer: &Command) -> std::io::Result<()> {
        Ok(())
    }
    /// Whether the run should stop now (Ctrl-C, a lost recorder); checked after every step.
    fn cancelled(&self) -> bool {
        false
    }
}

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The integrator failed (step below minimum, non-finite state).
    #[error("vehicle `{vehicle}`, phase {phase}, t = {t_s} s")]
    Numerical {
        /// Vehicle.
        vehicle: String,
        /// Phase.
        phase: u32,
        /// Time of the failure, s.
        t_s: f64,
        /// Cause.
        source: IntegrateError,
    },
    /// A force model failed.
    #[error("vehicle `{vehicle}`, phase {phase}, t = {t_s} s")]
    Model {
        /// Vehicle.
        vehicle: String,
        /// Phase.
        phase: u32,
        /// Time, s.
        t_s: f64,
        /// Cause.
        source: DynamicsError,
    },
    /// The phase chain did not end.
    #[error("vehicle `{vehicle}` made {changes} phase changes without finishing (limit mission.max_phase_changes); last phase {phase}")]
    EndlessLoop {
        /// Vehicle.
        vehicle: String,
        /// Phase changes made.
        changes: u32,
        /// Last phase.
        phase: u32,
    },
    /// A vehicle separates from a parent phase that was never flown.
    #[error("vehicle `{vehicle}` separates at phase {phase} of `{parent}`, which that vehicle never started")]
    SeparationNotReached {
        /// Vehicle.
        vehicle: String,
        /// Parent vehicle.
        parent: String,
        /// Parent phase.
        phase: u32,
    },
    /// A mass change would leave no mass.
    #[error("vehicle `{vehicle}`, phase {phase}: jettison of {jettison_kg} kg exceeds the mass {mass_kg} kg")]
    MassExhausted {
        /// Vehicle.
        vehicle: String,
        /// Phase.
        phase: u32,
        /// Mass before, kg.
        mass_kg: f64,
        /// Jettisoned, kg.
        jettison_kg: f64,
    },
    /// The run-wide models (ephemeris kernel, frames) could not be set up.
    #[error("setting up the run")]
    Setup(#[source] DynamicsError),
    /// A sink asked the run to stop (Ctrl-C or SIGTERM).
    #[error("vehicle `{vehicle}`, phase {phase}: run stopped at t = {t_s} s on request")]
    Cancelled {
        /// Vehicle.
        vehicle: String,
        /// Phase.
        phase: u32,
        /// Time at which it stopped, s.
        t_s: f64,
    },
    /// Guidance failed and the phase's policy is `abort`.
    #[error("vehicle `{vehicle}`, phase {phase}, t = {t_s} s: guidance interrupt {sequence}: {reason}; policy abort")]
    GuidanceAbort {
        /// Vehicle.
        vehicle: String,
        /// Phase.
        phase: u32,
        /// Time, s.
        t_s: f64,
        /// Interrupt sequence number.
        sequence: u64,
        /// What went wrong.
        reason: String,
    },
    /// The guidance link failed outright.
    #[error("guidance link")]
    Link(#[from] crate::cosim::LinkError),
    /// A sink could not write.
    #[error("writing output")]
    Output(#[from] std::io::Error),
}

/// State handed from a parent vehicle to a separating one: (t, r, v).
type Separation = (f64, Vector3<f64>, Vector3<f64>);

/// What every flight of a run shares.
struct Env<'a> {
    mission: &'a Mission,
    ctx: &'a RunContext,
    link: std::cell::RefCell<&'a mut dyn GuidanceLink>,
    sequence: std::cell::Cell<u64>,
}

/// Fly every vehicle of the mission with no external guidance: interrupts are answered by the
/// deck's `[[command]]` script, or with a hold command where it has none.
pub fn run(mission: &Mission, sink: &mut dyn Sink) -> Result<RunSummary, RunError> {
    let mut script = crate::cosim::ScriptedGuidance::new(mission.commands.clone());
    run_with_guidance(mission, sink, &mut script)
}

/// Fly every vehicle of the mission, servicing guidance interrupts through `link`; vehicles
/// that separate from another fly after it.
pub fn run_with_guidance(
    mission: &Mission,
    sink: &mut dyn Sink,
    link: &mut dyn GuidanceLink,
) -> Result<RunSummary, RunError> {
    let ctx = RunContext::new(mission).map_err(RunError::Setup)?;
    let env = Env { mission, ctx: &ctx, link: std::cell::RefCell::new(link), sequence: std::cell::Cell::new(0) };
    let mut summary = RunSummary::default();
    let mut separations: Vec<((usize, u32), Separation)> = Vec::new();
    let mut finals: Vec<Option<VehicleFinal>> = vec![None; mission.vehicles.len()];
    for vi in flight_order(mission) {
        let v = &mission.vehicles[vi];
        let start = match initial_state(&v.initial, &mission.body) {
            Some((r, vel)) => (if let super::InitialState::Restore(s) = &v.initial { s.t_s } else { 0.0 }, r, vel),
            None => {
                let super::InitialState::FromVehicle { vehicle: parent, phase } = v.initial else {
                    unreachable!("initial_state returns None only for FromVehicle")
                };
                let found = separations.iter().find(|(k, _)| *k == (parent, phase)).map(|(_, s)| *s);
                let s = found.ok_or_else(|| RunError::SeparationNotReached {
                    vehicle: v.name.clone(),
                    parent: mission.vehicles[parent].name.clone(),
                    phase,
                })?;
                let ev = PhaseEventRecord {
                    t_s: s.0,
                    vehicle: v.name.clone(),
                    phase: v.first_phase,
                    kind: PhaseEventKind::Separation,
                    criterion: None,
                    detail: Some(format!("from `{}` at the start of its phase {phase}", mission.vehicles[parent].name)),
                };
                sink.event(&ev)?;
                summary.events.push(ev);
                s
            }
        };
        let fin = fly(&env, vi, start, sink, &mut summary, &mut separations)?;
        finals[vi] = Some(fin);
    }
    summary.finals = mission
        .vehicles
        .iter()
        .zip(finals)
        .map(|(v, f)| (v.name.clone(), f.expect("every vehicle is flown once")))
        .collect();
    Ok(summary)
}

/// Vehicles in an order where every parent flies before the vehicles separating from it.
fn flight_order(mission: &Mission) -> Vec<usize> {
    let n = mission.vehicles.len();
    let mut order = Vec::with_capacity(n);
    let mut placed = vec![false; n];
    while order.len() < n {
        let before = order.len();
        for (i, v) in mission.vehicles.iter().enumerate() {
            if placed[i] {
                continue;
            }
            let ready = match v.initial {
                super::InitialState::FromVehicle { vehicle, .. } => placed[vehicle],
                _ => true,
            };
            if ready {
                placed[i] = true;
                order.push(i);
            }
        }
        if order.len() == before {
            // A separation cycle: fly the rest in deck order; the missing parent state is
            // reported as SeparationNotReached.
            order.extend((0..n).filter(|i| !placed[*i]));
            break;
        }
    }
    order
}

/// A vehicle's state between phases.
#[derive(Clone)]
struct FlightState {
    /// Time since T = 0, s.
    t: f64,
    /// Position (m) and velocity (m/s), integration frame.
    rv: [f64; 6],
    /// Mass, kg.
    mass: f64,
    /// Propellant remaining, kg.
    propellant: f64,
    /// Attitude at the end of the last phase, body → integration frame.
    attitude: UnitQuaternion<f64>,
    /// Body rates relative to inertial space at the end of the last phase, body axes, rad/s.
    omega_body_rad_s: Vector3<f64>,
    /// State transition matrix since the start of the variational phases (row-major).
    stm: Option<[f64; STM_LEN]>,
    /// The vehicle's launch frame.
    launch: LaunchFrame,
    /// Everything derived at the end of the last phase flown.
    end: Option<Derived>,
}

/// A special series in flight: the state and repeat frames preserved when phase `trigger`
/// ended, restored when phase `through` ends.
struct SpecialFrame {
    trigger: u32,
    through: u32,
    saved: FlightState,
    repeats: Vec<RepeatFrame>,
}

struct RepeatFrame {
    start: u32,
    through: u32,
    done: u32,
    count: u32,
}

/// Fly one vehicle from `start` through its phases.
fn fly(
    env: &Env,
    vi: usize,
    start: Separation,
    sink: &mut dyn Sink,
    summary: &mut RunSummary,
    separations: &mut Vec<((usize, u32), Separation)>,
) -> Result<VehicleFinal, RunError> {
    let mission = env.mission;
    let vehicle = &mission.vehicles[vi];
    let name = vehicle.name.as_str();
    let (t0, r0, v0) = start;
    let launch = super::launch_frame(&vehicle.initial, &mission.body, &r0, &v0);
    let mut st = FlightState {
        t: t0,
        rv: [r0.x, r0.y, r0.z, v0.x, v0.y, v0.z],
        mass: vehicle.mass_kg,
        propellant: vehicle.propellant_kg,
        attitude: crate::steering::attitude_from_x(&launch.up, &-launch.downrange, &launch.crossrange()),
        omega_body_rad_s: Vector3::zeros(),
        stm: None,
        launch,
        end: None,
    };
    if let Some(rb) = &vehicle.rigid_body {
        (st.attitude, st.omega_body_rad_s) =
            super::initial::initial_rotation(&rb.initial, &mission.body, t0, &r0, st.attitude);
    }
    if let super::InitialState::Restore(s) = &vehicle.initial {
        st.mass = s.mass_kg;
        st.propellant = s.propellant_kg;
        let [w, x, y, z] = s.attitude_wxyz;
        st.attitude = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(w, x, y, z));
        st.omega_body_rad_s = Vector3::from(s.omega_body_rad_s);
        st.stm = s.stm.as_deref().and_then(|phi| phi.try_into().ok());
    }
    let mut phase_id = vehicle.first_phase;
    let mut changes = 0u32;
    let mut repeats: Vec<RepeatFrame> = Vec::new();
    let mut specials: Vec<SpecialFrame> = Vec::new();
    let emit = |sink: &mut dyn Sink, summary: &mut RunSummary, ev: PhaseEventRecord| -> Result<(), RunError> {
        sink.event(&ev)?;
        summary.events.push(ev);
        Ok(())
    };
    loop {
        let phase = mission.phase(phase_id).expect("phase ids are validated at load");
        if let Some(r) = phase.repeat {
            if repeats.last().is_none_or(|f| f.start != phase.id) {
                repeats.push(RepeatFrame { start: phase.id, through: r.through, done: 1, count: r.count });
            }
        }
        if let Some(change) = phase.mass_change {
            let mass = st.mass;
            let before = mass;
            st.mass = match change {
                MassChange::SetKg(m) => m,
                MassChange::JettisonKg(dm) => {
                    if dm >= mass {
                        return Err(RunError::MassExhausted {
                            vehicle: name.into(),
                            phase: phase.id,
                            mass_kg: mass,
                            jettison_kg: dm,
                        });
                    }
                    mass - dm
                }
            };
            let ev = PhaseEventRecord {
                t_s: st.t,
                vehicle: name.into(),
                phase: phase.id,
                kind: PhaseEventKind::Jettison,
                criterion: None,
                detail: Some(format!("mass {before} kg -> {} kg", st.mass)),
            };
            emit(sink, summary, ev)?;
        }
        if let Some(p) = phase.set_propellant_kg {
            st.propellant = p;
        }
        let y = st.rv;
        separations.push(((vi, phase.id), (st.t, Vector3::new(y[0], y[1], y[2]), Vector3::new(y[3], y[4], y[5]))));
        emit(
            sink,
            summary,
            PhaseEventRecord {
                t_s: st.t,
                vehicle: name.into(),
                phase: phase.id,
                kind: PhaseEventKind::PhaseStart,
                criterion: None,
                detail: None,
            },
        )?;
        let (ended, jump) = fly_phase(env, vehicle, phase, &mut st, sink, summary)?;
        if let Some(d) = st.end {
            summary.phase_ends.push(PhaseEndState { vehicle: vi, phase: phase.id, d });
        }
        let text = ended.join("; ");
        // Before a special series' return restores an earlier state.
        let t_end = st.t;
        let (next, detail) = match (jump, phase.special) {
            (Some(j), _) => (Some(j), format!("next phase {j}")),
            (None, Some(s)) => {
                specials.push(SpecialFrame {
                    trigger: phase.id,
                    through: s.through,
                    saved: st.clone(),
                    repeats: std::mem::take(&mut repeats),
                });
                (
                    Some(s.first),
                    format!("next phase {} (special series {}..={} from this state)", s.first, s.first, s.through),
                )
            }
            (None, None) => successor(mission, phase.id, &mut st, &mut repeats, &mut specials),
        };
        let detail = next.map(|_| detail);
        emit(
            sink,
            summary,
            PhaseEventRecord {
                t_s: t_end,
                vehicle: name.into(),
                phase: phase.id,
                kind: PhaseEventKind::PhaseEnd,
                criterion: Some(text),
                detail,
            },
        )?;
        let Some(next) = next else {
            let derived = st.end.take().expect("a flown phase leaves its end state");
            sink.print_point(&PrintPoint { vehicle: name, phase: phase.id, d: &derived })?;
            emit(
                sink,
                summary,
                PhaseEventRecord {
                    t_s: st.t,
                    vehicle: name.into(),
                    phase: phase.id,
                    kind: PhaseEventKind::RunEnd,
                    criterion: None,
                    detail: None,
                },
            )?;
            let y = st.rv;
            return Ok(VehicleFinal {
                t_s: st.t,
                r_m: [y[0], y[1], y[2]],
                v_m_s: [y[3], y[4], y[5]],
                mass_kg: st.mass,
                phase: phase.id,
            });
        };
        changes += 1;
        if changes > mission.max_phase_changes {
            return Err(RunError::EndlessLoop { vehicle: name.into(), changes, phase: phase.id });
        }
        phase_id = next;
    }
}

/// The phase after phase `ended` (and the event detail saying so), honouring repeat series
/// and returning from special series: when `ended` closes the innermost special series, the
/// state preserved at its start is restored into `st` and the successor is that of the phase
/// that started the series (which may close an outer series in turn).
fn successor(
    mission: &Mission,
    mut ended: u32,
    st: &mut FlightState,
    repeats: &mut Vec<RepeatFrame>,
    specials: &mut Vec<SpecialFrame>,
) -> (Option<u32>, String) {
    let mut restored = String::new();
    while let Some(frame) = specials.pop_if(|f| f.through == ended) {
        *st = frame.saved;
        *repeats = frame.repeats;
        ended = frame.trigger;
        restored = format!("; special series done, state of phase {ended} at t = {} s restored", st.t);
    }
    let phase = mission.phase(ended).expect("phase ids are validated at load");
    let next = next_phase(phase, repeats);
    let text = match next {
        Some(n) => format!("next phase {n}{restored}"),
        None => format!("end{restored}"),
    };
    (next, text)
}

/// The phase after `phase`, honouring repeat series.
fn next_phase(phase: &Phase, repeats: &mut Vec<RepeatFrame>) -> Option<u32> {
    while let Some(top) = repeats.last_mut() {
        if top.through != phase.id {
            break;
        }
        if top.done < top.count {
            top.done += 1;
            return Some(top.start);
        }
        repeats.pop();
    }
    phase.next
}

/// The most criteria a phase can have: four from the deck plus the implicit burn-out.
const MAX_CRITERIA: usize = 5;

/// Time at which a clock criterion is met, if it is a clock criterion.
fn clock_target(c: &Criterion, t0: f64) -> Option<f64> {
    match c.var {
        Var::TimeS => Some(c.value),
        Var::TimeMin => Some(c.value * 60.0),
        Var::PhaseTimeS => Some(t0 + c.value),
        _ => None,
    }
}

/// Fly one phase from `st`; on return it holds the state at the phase end. Returns the text of
/// the criteria that fired (several when they tie).
fn fly_phase(
    env: &Env,
    vehicle: &super::Vehicle,
    phase: &Phase,
    st: &mut FlightState,
    sink: &mut dyn Sink,
    summary: &mut RunSummary,
) -> Result<(Vec<String>, Option<u32>), RunError> {
    let name = vehicle.name.as_str();
    let t0 = st.t;
    let model_err =
        |t_s: f64, source: DynamicsError| RunError::Model { vehicle: name.into(), phase: phase.id, t_s, source };
    let num_err =
        |t_s: f64, source: IntegrateError| RunError::Numerical { vehicle: name.into(), phase: phase.id, t_s, source };
    let mission = env.mission;
    let forces = build_forces(&phase.forces, &mission.body).map_err(|e| model_err(t0, e))?;
    let mut tr = PointMass3Dof::new(&mission.body, &forces, env.ctx, st.mass, &vehicle.cd, vehicle.area_m2);
    tr.t_phase_start_s = t0;
    tr.aero = Some(&vehicle.aero);
    tr.ablation = vehicle.ablation.as_ref().filter(|_| phase.ablation);
    if let Some(init) = &phase.attitude_init {
        let (r, v) = (Vector3::new(st.rv[0], st.rv[1], st.rv[2]), Vector3::new(st.rv[3], st.rv[4], st.rv[5]));
        st.attitude = init.attitude(&st.launch, &r, &v, &mission.body.relative_velocity(&r, &v));
    }
    tr.propellant_start_kg = st.propellant;
    tr.prop = Some(Propulsion {
        engines: &vehicle.engines,
        config: phase.propulsion.clone(),
        steering: phase.steering.clone(),
        launch: st.launch,
        start_attitude: st.attitude,
        start_t_s: t0,
    });
    let rigid = match (phase.six_dof, &vehicle.rigid_body) {
        (true, Some(cfg)) => {
            let mut rb = RigidBody::new(cfg, st.mass).map_err(|e| model_err(t0, e.into()))?;
            rb.gravity_gradient = phase.gravity_gradient_torque;
            Some(rb)
        }
        _ => None,
    };
    let mut sys = Flight { tr, rigid, variational_base: None };
    let guided_engines = phase.guidance.is_some() && !vehicle.engines.is_empty();
    let carries_mass = guided_engines || sys.tr.powered();
    let dim = if phase.six_dof {
        DIM_6DOF
    } else if guided_engines {
        sys.dim().max(7)
    } else {
        sys.dim()
    };
    let base_dim = dim;
    let dim = if phase.variational { base_dim + STM_LEN } else { base_dim };
    if phase.variational {
        sys.variational_base = Some(base_dim);
    }
    let mut y = [0.0; MAX_STATE];
    let y = &mut y[..dim];
    PointMass3Dof::pack_state(&st.rv, st.mass, &st.attitude, &mut y[..base_dim]);
    if phase.six_dof {
        set_rotation(y, &st.attitude, &st.omega_body_rad_s);
    }
    if phase.variational {
        y[base_dim..].copy_from_slice(&st.stm.unwrap_or_else(crate::dynamics::variational::identity));
    }
    let derive = |sys: &mut Flight, tt: f64, yy: &[f64]| Derived::new(&sys.sample(tt, t0, yy), &mission.body);
    // The phase's criteria, plus burn-out when engines burn.
    let mut criteria = phase.criteria.clone();
    let mut texts = phase.criteria_text.clone();
    if carries_mass {
        criteria.push(Criterion { var: Var::Propellant, op: crate::phase::CrossOp::Reach, value: 0.0 });
        texts.push("propellant_kg reach 0 kg (burn-out)".into());
    }
    let fired_text = |idx: Vec<usize>| idx.into_iter().map(|i| texts[i].clone()).collect::<Vec<_>>();
    let finish = |st: &mut FlightState, sys: &mut Flight, t_end: f64, y_end: &[f64]| {
        let s = sys.sample(t_end, t0, y_end);
        st.end = Some(Derived::new(&s, &mission.body));
        st.t = t_end;
        st.rv.copy_from_slice(&y_end[..6]);
        st.mass = s.mass_kg;
        st.propellant = s.propellant_kg;
        st.attitude = s.attitude;
        st.omega_body_rad_s = s.omega_body_rad_s;
        st.stm = s.stm;
    };

    let d0 = derive(&mut sys, t0, y);
    st.attitude = d0.s.attitude;
    sink.print_point(&PrintPoint { vehicle: name, phase: phase.id, d: &d0 })?;
    if let Some(g) = phase.guidance.as_ref().filter(|g| g.at_phase_start) {
        let out = interrupt(env, vehicle, phase, g, InterruptKind::PhaseStart, &d0, &mut sys, sink, summary)?;
        if let Some(stop) = out {
            let fin = derive(&mut sys, t0, y);
            st.attitude = fin.s.attitude;
            st.end = Some(fin);
            return Ok(stop);
        }
    }
    let n = criteria.len();
    let g_start: Vec<f64> = criteria.iter().map(|c| c.g(c.var.eval(&d0))).collect();
    let at_start: Vec<usize> = (0..n).filter(|&i| criteria[i].fires_at_start(g_start[i])).collect();
    if !at_start.is_empty() {
        st.end = Some(d0);
        return Ok((fired_text(at_start), None));
    }
    // Direction of integration: backwards only when a clock criterion lies in the past.
    let targets: Vec<Option<f64>> = criteria.iter().map(|c| clock_target(c, t0)).collect();
    let dir = if targets.iter().flatten().any(|&tt| tt > t0) || targets.iter().flatten().all(|&tt| tt >= t0) {
        1.0
    } else {
        -1.0
    };
    let mut integ = Integrator::new(phase.method, phase.step, dim).map_err(|e| num_err(t0, e))?;
    integ.start(&mut sys, t0, y).map_err(|e| num_err(t0, e))?;
    // Criterion values live in fixed arrays: the stepping loop allocates nothing.
    let mut g_prev = [0.0; MAX_CRITERIA];
    g_prev[..n].copy_from_slice(&g_start);
    let mut next_print = phase.print_interval_s.map(|dt| t0 + dir * dt);
    let mut k_print = 1u64;
    let every = phase.guidance.as_ref().and_then(|g| g.every_s);
    let mut next_interrupt = every.map(|dt| t0 + dir * dt);
    let mut k_interrupt = 1u64;
    let mut buf = [0.0; MAX_STATE];
    let buf = &mut buf[..dim];
    let horizon = dir * f64::MAX;
    loop {
        let mut t_limit = horizon;
        for tt in targets.iter().flatten() {
            if (tt - integ.t()) * dir > 0.0 && (tt - t_limit) * dir < 0.0 {
                t_limit = *tt;
            }
        }
        for tp in [next_print, next_interrupt].into_iter().flatten() {
            if (tp - t_limit) * dir < 0.0 {
                t_limit = tp;
            }
        }
        if sink.cancelled() {
            return Err(RunError::Cancelled { vehicle: name.into(), phase: phase.id, t_s: integ.t() });
        }
        let outcome = integ.step(&mut sys, t_limit).map_err(|e| num_err(integ.t(), e))?;
        if let Some(e) = sys.tr.fault.take() {
            return Err(model_err(integ.t(), e));
        }
        let (ta, tb) = (integ.t_prev(), integ.t());
        // Non-clock criteria: sample at the step end and at the maximum check interval inside.
        let mut earliest: Option<(f64, Vec<usize>)> = None;
        // Derive the end state only when a located criterion, a print or an interrupt needs it.
        let located = targets.iter().any(Option::is_none);
        let serviced = next_print == Some(tb) || next_interrupt == Some(tb);
        let d_end = (located || serviced).then(|| derive(&mut sys, tb, integ.y()));
        let mut g_end = [0.0; MAX_CRITERIA];
        if let Some(d) = &d_end {
            for (g, c) in g_end.iter_mut().zip(&criteria) {
                *g = c.g(c.var.eval(d));
            }
        }
        let span = (tb - ta).abs();
        let subs =
            if span > phase.max_check_interval_s { (span / phase.max_check_interval_s).ceil() as usize } else { 1 };
        for (i, c) in criteria.iter().enumerate() {
            if targets[i].is_some() {
                continue;
            }
            let (mut sa, mut ga) = (ta, g_prev[i]);
            let mut bracket = None;
            for k in 1..=subs {
                let (sb, gb) = if k == subs {
                    (tb, g_end[i])
                } else {
                    let s = ta + (tb - ta) * (k as f64 / subs as f64);
                    integ.interpolate(s, buf);
                    (s, c.g(c.var.eval(&derive(&mut sys, s, buf))))
                };
                if c.fires_between(ga, gb, g_start[i]) {
                    bracket = Some((sa, ga, sb, gb));
                    break;
                }
                (sa, ga) = (sb, gb);
            }
            let Some((a, ga, b, gb)) = bracket else { continue };
            let root = locate_crossing(&mut integ, &mut sys, c, phase.event_tol_s, (a, ga, b, gb), &derive)
                .map_err(|e| num_err(b, e))?;
            match &mut earliest {
                Some((te, idx)) if ((root - *te) * dir).abs() <= phase.event_tol_s => idx.push(i),
                Some((te, idx)) if (root - *te) * dir < 0.0 => {
                    *te = root;
                    *idx = vec![i];
                }
                None => earliest = Some((root, vec![i])),
                _ => {}
            }
        }
        if let Some((te, fired)) = earliest {
            // A clock criterion landing at the same instant ties with the located one.
            let mut fired = fired;
            for (i, tt) in targets.iter().enumerate() {
                if let Some(tt) = tt {
                    if (tt - te).abs() <= phase.event_tol_s {
                        fired.push(i);
                    }
                }
            }
            fired.sort_unstable();
            if te != tb {
                integ.truncate_last_step(&mut sys, te).map_err(|e| num_err(te, e))?;
            }
            finish_step(summary, &integ);
            let (te, ye) = (integ.t(), integ.y());
            finish(st, &mut sys, te, ye);
            return Ok((fired_text(fired), None));
        }
        let at_limit = matches!(outcome, StepOutcome::ReachedLimit) || tb == t_limit;
        if at_limit {
            if targets.contains(&Some(tb)) {
                let fired: Vec<usize> =
                    targets.iter().enumerate().filter(|(_, tt)| **tt == Some(tb)).map(|(i, _)| i).collect();
                finish_step(summary, &integ);
                finish(st, &mut sys, tb, integ.y());
                return Ok((fired_text(fired), None));
            }
            if next_print == Some(tb) {
                let d = d_end.as_ref().expect("derived at a print time");
                sink.print_point(&PrintPoint { vehicle: name, phase: phase.id, d })?;
                k_print += 1;
                next_print = phase.print_interval_s.map(|dt| t0 + dir * dt * k_print as f64);
            }
            if next_interrupt == Some(tb) {
                let g = phase.guidance.as_ref().expect("periodic interrupts come from a guidance config");
                let d = d_end.as_ref().expect("derived at an interrupt time");
                let out = interrupt(env, vehicle, phase, g, InterruptKind::Periodic, d, &mut sys, sink, summary)?;
                k_interrupt += 1;
                next_interrupt = every.map(|dt| t0 + dir * dt * k_interrupt as f64);
                if let Some(stop) = out {
                    finish_step(summary, &integ);
                    finish(st, &mut sys, tb, integ.y());
                    return Ok(stop);
                }
                // A command changes the right-hand side: restart (multistep methods rebuild).
                let mut yy = [0.0; MAX_STATE];
                yy[..dim].copy_from_slice(integ.y());
                if phase.six_dof {
                    // Project the quaternion back onto the unit sphere at the restart.
                    let q = crate::dynamics::six_dof::state_attitude(&yy);
                    let w = crate::dynamics::six_dof::state_rates(&yy);
                    set_rotation(&mut yy, &q, &w);
                }
                integ.start(&mut sys, tb, &yy[..dim]).map_err(|e| num_err(tb, e))?;
                let d_now = derive(&mut sys, tb, &yy[..dim]);
                for (g, c) in g_prev.iter_mut().zip(&criteria) {
                    *g = c.g(c.var.eval(&d_now));
                }
                continue;
            }
        }
        g_prev = g_end;
    }
}

fn finish_step(summary: &mut RunSummary, integ: &Integrator) {
    let s = integ.stats();
    summary.rhs_evaluations += s.rhs_evaluations;
    summary.steps += s.accepted_steps;
}

/// Locate the first instant in the bracket where `c` is satisfied, evaluating the criterion on
/// the integrator's exact state at each trial time (a re-taken step for one-step methods, the
/// method's own interpolating polynomial for multistep methods).
fn locate_crossing(
    integ: &mut Integrator,
    sys: &mut Flight,
    c: &Criterion,
    tol: f64,
    (a, ga, b, gb): (f64, f64, f64, f64),
    derive: &impl Fn(&mut Flight, f64, &[f64]) -> Derived,
) -> Result<f64, IntegrateError> {
    let mut buf = [0.0; MAX_STATE];
    let dim = integ.dim();
    let buf = &mut buf[..dim];
    let (t_prev, t_end) = (integ.t_prev(), integ.t());
    let mut g_exact = |tt: f64| -> Result<f64, IntegrateError> {
        integ.state_at(sys, tt, buf)?;
        Ok(c.g(c.var.eval(&derive(sys, tt, buf))))
    };
    // The bracket ends came from the interpolant; confirm them on the exact state.
    let ga_x = if a == t_prev { ga } else { g_exact(a)? };
    let gb_x = if b == t_end { gb } else { g_exact(b)? };
    let (a, ga, b, gb) =
        if ga_x.signum() != gb_x.signum() || gb_x == 0.0 { (a, ga_x, b, gb_x) } else { (a, ga, b, gb) };
    illinois(a, ga, b, gb, tol, g_exact)
}
