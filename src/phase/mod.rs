//! Phases: the configuration of one flight segment, its termination criteria, and the
//! sequencer that steps an integrator through phases, locating criteria crossings on accepted
//! steps.
//!
//! Configuration (`Phase`, immutable, from the deck) is kept apart from run state
//! (`PhaseRun`, in `sequencer`). This module does not know the deck format or the outputs.

mod config;
mod criterion;
pub mod locate;

pub use config::{GuidanceConfig, PropulsionConfig, AltitudeTable, AtmosphereConfig, AtmosphereTables, ForceConfig, SrpConfig, WindConfig, WindTables, GravityConfig, MassChange, Phase, Repeat};
pub use criterion::{Criterion, CrossOp};
