//! `mats env`: print environment model values as CSV.

use anyhow::Result;

/// Arguments of `mats env`.
#[derive(clap::Args)]
pub struct EnvArgs {}

/// Run `mats env`.
pub fn main(_args: EnvArgs) -> Result<()> {
    Ok(())
}
