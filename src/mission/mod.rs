//! Missions: the validated configuration (`Mission`) and the run loop over vehicles that
//! drives the phase sequencer and feeds the output sinks.

mod config;
mod initial;
pub mod run;
pub mod snapshot;

pub use config::{InitialState, IntegrationFrame, Mission, OutputConfig, Vehicle};
pub use initial::{initial_state, launch_frame};
pub use run::{
    run, run_with_guidance, PhaseEndState, PhaseEventKind, PhaseEventRecord, RunError, RunSummary, Sink, VehicleFinal,
};
