//! Phases: the configuration of one flight segment, its termination criteria, and the
//! sequencer that steps an integrator through phases, locating criteria crossings on accepted
//! steps.
//!
//! Configuration (`Phase`, immutable, from the deck) is kept apart from run state
//! (`PhaseRun`, in `sequencer`). This module does not know the deck format or the outputs.

mod config;
mod criterion;
pub mod locate;

pub use config::{
    AltitudeTable, AtmosphereConfig, AtmosphereTables, ForceConfig, GravityConfig, GuidanceConfig, MassChange, Phase,
    PropulsionConfig, Repeat, Special, SrpConfig, WindConfig, WindTables,
};
pub use criterion::{Criterion, CrossOp};
