//! Vehicle propulsion: engines with thrust, flow and specific impulse from constants or tables,
//! the atmospheric pressure correction, throttle, and their force in body axes.
//!
//! An engine's tables take any variable of the symbol table as argument (most often
//! `t_phase_s`, `alt_m` or `mach`); the dynamics evaluates those arguments and hands them in.
//! This module does not integrate mass or orient the vehicle.

mod engine;

pub use engine::{Engine, EngineOutput, Quantity};
