//! JPL SPK kernels (e.g. DE421, DE440) read through `anise` with default features off: no
//! network, no embedded kernels. Any body pair the kernel's segment tree connects can be asked for.

use std::path::{Path, PathBuf};

use anise::almanac::Almanac;
use anise::naif::SPK;
use anise::prelude::Frame;
use hifitime::Epoch;
use nalgebra::Vector3;

use super::{Body, Ephemeris, EphemerisError};

/// Positions from one SPK file.
pub struct SpkEphemeris {
    almanac: Almanac,
    path: PathBuf,
}

impl std::fmt::Debug for SpkEphemeris {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpkEphemeris").field("path", &self.path).finish()
    }
}

impl SpkEphemeris {
    /// Reads the SPK kernel at `path` into memory (DE421: 16.8 MB, ~60 ms). A missing or
    /// unreadable file is an error naming the path.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, EphemerisError> {
        let path = path.as_ref().to_path_buf();
        if !path.is_file() {
            return Err(EphemerisError::SpkFileMissing { path });
        }
        let p = path.to_str().ok_or_else(|| EphemerisError::SpkPathNotUtf8 { path: path.clone() })?;
        let spk = SPK::load(p).map_err(|e| EphemerisError::SpkLoad { path: path.clone(), source: Box::new(e) })?;
        Ok(Self { almanac: Almanac::from_spk(spk), path })
    }

    /// The kernel's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Ephemeris for SpkEphemeris {
    fn position_m(&self, target: Body, center: Body, tdb_s: f64) -> Result<Vector3<f64>, EphemerisError> {
        if !tdb_s.is_finite() {
            return Err(EphemerisError::NonFiniteEpoch { tdb_s });
        }
        if target == center {
            return Ok(Vector3::zeros());
        }
        // SPK files are indexed by TDB seconds past J2000 (SPICE "ET"); anise reads the epoch back
        // with `to_et_seconds`, so building it with `from_et_seconds` passes the number unchanged.
        let epoch = Epoch::from_et_seconds(tdb_s);
        let state = self
            .almanac
            .translate_geometric(
                Frame::from_ephem_j2000(target.naif_id()),
                Frame::from_ephem_j2000(center.naif_id()),
                epoch,
            )
            .map_err(|e| EphemerisError::SpkQuery {
                path: self.path.clone(),
                target,
                center,
                tdb_s,
                source: Box::new(e),
            })?;
        // anise links its own nalgebra version, so copy the components across.
        let r = &state.radius_km;
        Ok(Vector3::new(r[0], r[1], r[2]) * 1e3)
    }
}
