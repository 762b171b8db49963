//! Vehicle data: engines with thrust, flow and specific impulse from constants or tables, the
//! atmospheric pressure correction, throttle, their location and orientation in the body and
//! their force in body axes; aerodynamic normal- and side-force coefficients, centre of gravity
//! and centres of pressure; ablation.
//!
//! Tables take any variable of the symbol table as argument (most often `t_phase_s`, `alt_m`,
//! `mach` or `alpha_pitch_deg`); the dynamics evaluates those arguments and hands them in.
//! This module does not integrate mass or orient the vehicle.

mod aero;
mod engine;

pub use aero::{Ablation, Aero};
pub use engine::{cant_direction, Engine, EngineOutput, Quantity};
