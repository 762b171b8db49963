//! mats — mission analysis and trajectory simulation, after TRW's MATS (1967–70), modernised.
//!
//! A mission deck (TOML) becomes a validated [`mission::Mission`]; the phase sequencer flies
//! each vehicle through its phases, stepping an integrator, locating criteria crossings and
//! servicing print interrupts; output sinks write the results. See ARCHITECTURE.md.

/// Central bodies: μ, ellipsoid, rotation.
pub mod body;
/// Shared physical and conversion constants.
pub mod constants;
/// Co-simulation: guidance interrupts, commands, links.
pub mod cosim;
/// Mission decks: TOML → validated mission, overrides, header print.
pub mod deck;
/// Equations of motion.
pub mod dynamics;
/// Environment models: gravity, atmosphere.
pub mod env;
/// Frames and coordinate conversions.
pub mod frame;
/// Numerical integrators driven step by step.
pub mod integrate;
/// Rust mirrors of the mats_msgs interface package and the standard ROS types, with CDR.
pub mod interface;
/// The targeting iterator (Newton–Raphson) and the extremum search over deck inputs.
pub mod iterate;
/// Missions: configuration and the run loop.
pub mod mission;
/// NASA NESC atmospheric check cases: reference envelopes and comparison.
pub mod nesc;
/// Output sinks: CSV, text print, summary.
pub mod output;
/// Phases, criteria and event location.
pub mod phase;
/// MCAP recording and reading.
pub mod record;
/// The ROS 2 co-simulation node (ros2-client on tokio): publishers and the lockstep guidance link.
pub mod ros;
/// Open-loop attitude steering laws.
pub mod steering;
/// Table interpolation, 1–4 dimensions.
pub mod table;
/// Epochs and time scales (hifitime at the edges).
pub mod time;
/// The symbol table of computed variables.
pub mod vars;
/// Vehicle propulsion: engines.
pub mod vehicle;
