//! The integration and validation tests of mats, one module per area, linked into a single
//! test binary (one link of the engine instead of one per file keeps the build small).

mod common;

mod cli_env;
mod deck_errors;
mod guidance_offline;
mod realtime;
mod record_bags;
mod record_cli;
mod record_rerun;
mod record_sink;
mod sequencer;
mod special_series;
mod val_attitude_aero;
mod val_autopilot;
mod val_ballistic_sphere;
mod val_gravity_gradient;
mod val_impact;
mod val_iterate;
mod val_leo_j2;
mod val_leo_sh12;
mod val_lunar_flyby;
mod val_lunar_orbit;
mod val_nesc;
mod val_powered;
mod val_six_dof;
mod val_snapshot;
mod val_variational;
