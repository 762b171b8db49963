//! `mats info` and `mats diff`: inspect and compare recordings.

use anyhow::Result;

/// Arguments of `mats info`.
#[derive(clap::Args)]
pub struct InfoArgs {}

/// Arguments of `mats diff`.
#[derive(clap::Args)]
pub struct DiffArgs {}

/// Run `mats info`.
pub fn info(_args: InfoArgs) -> Result<()> {
    Ok(())
}

/// Run `mats diff`.
pub fn diff(_args: DiffArgs) -> Result<()> {
    Ok(())
}
