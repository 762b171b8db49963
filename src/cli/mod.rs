//! Subcommands of the `mats` binary, one module each.

pub mod bag;
pub mod env;
pub mod nesc;
pub mod replay;
pub mod rerun;
pub mod run;
