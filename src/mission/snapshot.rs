//! Save and restore: a vehicle's state at the end of a phase, written as JSON by a phase with
//! `save = true` and read back as an initial state (`initial.restore = { file = … }`), so a
//! long mission can be continued from a saved point. The state transition matrix of a
//! variational phase travels with it, so a restored variational phase continues Φ. f64
//! values round-trip exactly through the JSON text (shortest-representation output, and
//! `serde_json`'s `float_roundtrip` parsing: the default parser can be one ulp off), so a
//! restored run continues bit for bit.

use super::run::PhaseEndState;
use super::Mission;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Why a snapshot could not be read or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SnapshotError {
    /// An I/O error on the file.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file is not a snapshot.
    #[error("{}: not a mats snapshot: {source}", .path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// The parse error.
        source: serde_json::Error,
    },
}

/// A vehicle's state when a phase ended, with the mission it belongs to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Mission name.
    pub mission: String,
    /// Epoch of T = 0 with its time scale, as written in the deck.
    pub epoch: String,
    /// Integration frame name.
    pub frame: String,
    /// Vehicle name.
    pub vehicle: String,
    /// The phase that ended.
    pub phase: u32,
    /// Time since T = 0, s.
    pub t_s: f64,
    /// Position, integration frame, m.
    pub r_m: [f64; 3],
    /// Velocity, integration frame, m/s.
    pub v_m_s: [f64; 3],
    /// Mass, kg.
    pub mass_kg: f64,
    /// Propellant on board, kg.
    pub propellant_kg: f64,
    /// Attitude body → integration frame, `[w, x, y, z]`.
    pub attitude_wxyz: [f64; 4],
    /// Body rates relative to inertial space, body axes, rad/s.
    pub omega_body_rad_s: [f64; 3],
    /// State transition matrix ∂(r, v)/∂(r₀, v₀) since the start of the variational phases,
    /// row-major 6 × 6, when the phase integrated it (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stm: Option<Vec<f64>>,
}

impl Snapshot {
    /// The snapshot of a phase end of `mission`.
    pub fn from_end(mission: &Mission, end: &PhaseEndState) -> Self {
        let s = &end.d.s;
        let q = s.attitude;
        Snapshot {
            mission: mission.name.clone(),
            epoch: mission.epoch_text.clone(),
            frame: mission.frame.name().to_owned(),
            vehicle: mission.vehicles[end.vehicle].name.clone(),
            phase: end.phase,
            t_s: s.t_s,
            r_m: s.r_m.into(),
            v_m_s: s.v_m_s.into(),
            mass_kg: s.mass_kg,
            propellant_kg: s.propellant_kg,
            attitude_wxyz: [q.w, q.i, q.j, q.k],
            omega_body_rad_s: s.omega_body_rad_s.into(),
            stm: s.stm.map(|phi| phi.to_vec()),
        }
    }

    /// The file name a phase end is saved under: `save_<vehicle>_<phase>.json`.
    pub fn file_name(&self) -> String {
        format!("save_{}_{}.json", self.vehicle, self.phase)
    }

    /// Write as JSON to `path`.
    pub fn write(&self, path: &Path) -> Result<(), SnapshotError> {
        let text = serde_json::to_string_pretty(self).expect("a snapshot serialises");
        std::fs::write(path, text + "\n").map_err(|source| SnapshotError::Io { path: path.to_owned(), source })
    }

    /// Read a snapshot file.
    pub fn read(path: &Path) -> Result<Self, SnapshotError> {
        let text =
            std::fs::read_to_string(path).map_err(|source| SnapshotError::Io { path: path.to_owned(), source })?;
        serde_json::from_str(&text).map_err(|source| SnapshotError::Format { path: path.to_owned(), source })
    }
}

/// The snapshots of every phase end of a run whose phase has `save = true` (the last
/// occurrence of each, in flight order).
pub fn saved(mission: &Mission, ends: &[PhaseEndState]) -> Vec<Snapshot> {
    let mut out: Vec<Snapshot> = Vec::new();
    for e in ends.iter().filter(|e| mission.phase(e.phase).is_some_and(|p| p.save)) {
        let s = Snapshot::from_end(mission, e);
        match out.iter_mut().find(|o| o.vehicle == s.vehicle && o.phase == s.phase) {
            Some(o) => *o = s,
            None => out.push(s),
        }
    }
    out
}
