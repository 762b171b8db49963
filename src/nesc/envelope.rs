//! The compared quantities and the min–max envelope of the participating simulations.
//!
//! **Grid.** The sorted union of the sims' time samples inside the span they all cover
//! (latest first sample to earliest last sample), with samples closer than 1e-6 s merged. For
//! the NESC files this is t = 0, 0.1, …, 30 s (301 points; sim 06's times carry 1e-13 s noise).
//! **Interpolation.** Each sim is interpolated linearly onto the grid; a sample within 1e-6 s
//! of a grid time is used as published. **Envelope.** At each grid time, `lo`/`hi` = min/max over the sims
//! that have the column. Angles that wrap (longitude, yaw, roll: period 360°) are first
//! unwrapped to within ±180° of the first sim's value, so `lo`/`hi` may leave (−180°, 180°].

use std::f64::consts::PI;

use super::{load_case_runs, NescError, SimRun};
use crate::constants::M_PER_FT;

/// Samples of different sims closer than this (s) are one grid point.
const GRID_MERGE_S: f64 = 1e-6;

/// A compared column: its NESC header, reference unit and mats (SI) unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Quantity {
    /// `altitudeMsl_ft`: geodetic altitude above the ellipsoid (above the sphere in cases
    /// 04–05), ft ↔ `alt_m`.
    Altitude,
    /// `latitude_deg`: geodetic latitude, deg ↔ `lat_rad`.
    Latitude,
    /// `longitude_deg`: longitude east, deg ↔ `lon_rad`.
    Longitude,
    /// `feVelocity_ft_s_X`: north velocity relative to the Earth, ft/s ↔ `v_north_m_s`.
    VelNorth,
    /// `feVelocity_ft_s_Y`: east velocity relative to the Earth, ft/s ↔ `v_east_m_s`.
    VelEast,
    /// `feVelocity_ft_s_Z`: down velocity relative to the Earth, ft/s ↔ `v_down_m_s`.
    VelDown,
    /// `eulerAngle_deg_Yaw`: 3-2-1 yaw of body relative to NED, deg ↔ `yaw_rad`.
    Yaw,
    /// `eulerAngle_deg_Pitch`: 3-2-1 pitch relative to NED, deg ↔ `pitch_rad`.
    Pitch,
    /// `eulerAngle_deg_Roll`: 3-2-1 roll relative to NED, deg ↔ `roll_rad`.
    Roll,
    /// `bodyAngularRateWrtEi_deg_s_Roll`: body x rate relative to inertial space, deg/s ↔ `p_rad_s`.
    RollRate,
    /// `bodyAngularRateWrtEi_deg_s_Pitch`: body y rate relative to inertial space, deg/s ↔ `q_rad_s`.
    PitchRate,
    /// `bodyAngularRateWrtEi_deg_s_Yaw`: body z rate relative to inertial space, deg/s ↔ `r_rad_s`.
    YawRate,
}

impl Quantity {
    /// All compared quantities, in report order.
    pub const ALL: [Quantity; 12] = [
        Quantity::Altitude,
        Quantity::Latitude,
        Quantity::Longitude,
        Quantity::VelNorth,
        Quantity::VelEast,
        Quantity::VelDown,
        Quantity::Yaw,
        Quantity::Pitch,
        Quantity::Roll,
        Quantity::RollRate,
        Quantity::PitchRate,
        Quantity::YawRate,
    ];

    /// Position in [`Quantity::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Column header in the NESC files.
    pub fn header(self) -> &'static str {
        match self {
            Quantity::Altitude => "altitudeMsl_ft",
            Quantity::Latitude => "latitude_deg",
            Quantity::Longitude => "longitude_deg",
            Quantity::VelNorth => "feVelocity_ft_s_X",
            Quantity::VelEast => "feVelocity_ft_s_Y",
            Quantity::VelDown => "feVelocity_ft_s_Z",
            Quantity::Yaw => "eulerAngle_deg_Yaw",
            Quantity::Pitch => "eulerAngle_deg_Pitch",
            Quantity::Roll => "eulerAngle_deg_Roll",
            Quantity::RollRate => "bodyAngularRateWrtEi_deg_s_Roll",
            Quantity::PitchRate => "bodyAngularRateWrtEi_deg_s_Pitch",
            Quantity::YawRate => "bodyAngularRateWrtEi_deg_s_Yaw",
        }
    }

    /// Name of the candidate (SI) value.
    pub fn mats_name(self) -> &'static str {
        match self {
            Quantity::Altitude => "alt_m",
            Quantity::Latitude => "lat_rad",
            Quantity::Longitude => "lon_rad",
            Quantity::VelNorth => "v_north_m_s",
            Quantity::VelEast => "v_east_m_s",
            Quantity::VelDown => "v_down_m_s",
            Quantity::Yaw => "yaw_rad",
            Quantity::Pitch => "pitch_rad",
            Quantity::Roll => "roll_rad",
            Quantity::RollRate => "p_rad_s",
            Quantity::PitchRate => "q_rad_s",
            Quantity::YawRate => "r_rad_s",
        }
    }

    /// Unit of the reference column (and of envelopes, tolerances and statistics).
    pub fn ref_unit(self) -> &'static str {
        match self {
            Quantity::Altitude => "ft",
            Quantity::Latitude | Quantity::Longitude | Quantity::Yaw | Quantity::Pitch | Quantity::Roll => "deg",
            Quantity::VelNorth | Quantity::VelEast | Quantity::VelDown => "ft/s",
            Quantity::RollRate | Quantity::PitchRate | Quantity::YawRate => "deg/s",
        }
    }

    /// SI value per reference unit: 0.3048 m/ft (exact, [`M_PER_FT`]) or π/180 rad/deg.
    /// Candidate values are divided by this to compare in reference units.
    pub fn si_per_ref(self) -> f64 {
        match self.ref_unit() {
            "ft" | "ft/s" => M_PER_FT,
            _ => PI / 180.0,
        }
    }

    /// Period in reference units of a wrapping angle (360° for longitude, yaw, roll).
    pub fn period_ref(self) -> Option<f64> {
        matches!(self, Quantity::Longitude | Quantity::Yaw | Quantity::Roll).then_some(360.0)
    }
}

/// `x` shifted by whole periods to lie within half a period of `anchor`.
pub(super) fn unwrap_near(x: f64, anchor: f64, period: Option<f64>) -> f64 {
    match period {
        Some(p) => x - p * ((x - anchor) / p).round(),
        None => x,
    }
}

/// The sample of `(t, y)` within [`GRID_MERGE_S`] of `tq` if there is one, else the linear
/// interpolation at `tq` (inside `t`'s span), unwrapping a periodic `y`.
pub(super) fn interp_linear(t: &[f64], y: &[f64], tq: f64, period: Option<f64>) -> f64 {
    let j = t.partition_point(|&ti| ti <= tq).clamp(1, t.len() - 1);
    for k in [j - 1, j] {
        if (t[k] - tq).abs() <= GRID_MERGE_S {
            return y[k];
        }
    }
    let (t0, t1) = (t[j - 1], t[j]);
    let (y0, y1) = (y[j - 1], unwrap_near(y[j], y[j - 1], period));
    let s = ((tq - t0) / (t1 - t0)).clamp(0.0, 1.0);
    y0 + s * (y1 - y0)
}

/// The envelope of one column, reference units, on the envelope's grid.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeColumn {
    /// The quantity.
    pub quantity: Quantity,
    /// Simulations that have this column.
    pub sims: Vec<u8>,
    /// Minimum across the sims at each grid time.
    pub lo: Vec<f64>,
    /// Maximum across the sims at each grid time.
    pub hi: Vec<f64>,
}

/// Min–max envelope of the participating simulations of one case (see the module doc for the
/// grid and the interpolation).
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    case: u8,
    sims: Vec<u8>,
    grid_t_s: Vec<f64>,
    columns: Vec<EnvelopeColumn>,
}

impl Envelope {
    /// Reads all sims of `case` under `dir` and builds their envelope.
    pub fn load(dir: &std::path::Path, case: u8) -> Result<Self, NescError> {
        Self::from_runs(&load_case_runs(dir, case)?)
    }

    /// Envelope of the given runs (all of one case; pass a subset to leave a sim out).
    pub fn from_runs(runs: &[SimRun]) -> Result<Self, NescError> {
        let first = runs.first().ok_or(NescError::NoRuns)?;
        let case = first.case();
        if let Some(other) = runs.iter().find(|r| r.case() != case) {
            return Err(NescError::MixedCases { a: case, b: other.case() });
        }
        let start_s = runs.iter().map(|r| r.time_s()[0]).fold(f64::NEG_INFINITY, f64::max);
        let end_s =
            runs.iter().map(|r| *r.time_s().last().expect("checked: ≥ 2 samples")).fold(f64::INFINITY, f64::min);
        if start_s > end_s {
            return Err(NescError::NoCommonSpan { case, start_s, end_s });
        }
        let mut all: Vec<f64> = runs
            .iter()
            .flat_map(|r| r.time_s().iter().copied())
            .filter(|&t| t >= start_s - GRID_MERGE_S && t <= end_s + GRID_MERGE_S)
            .collect();
        all.sort_by(f64::total_cmp);
        let mut grid_t_s: Vec<f64> = Vec::with_capacity(all.len());
        for t in all {
            if grid_t_s.last().is_none_or(|&last| t - last > GRID_MERGE_S) {
                grid_t_s.push(t.clamp(start_s, end_s));
            }
        }
        let mut columns = Vec::new();
        for q in Quantity::ALL {
            let with: Vec<&SimRun> = runs.iter().filter(|r| r.quantity(q).is_some()).collect();
            if with.is_empty() {
                continue;
            }
            let period = q.period_ref();
            let mut lo = Vec::with_capacity(grid_t_s.len());
            let mut hi = Vec::with_capacity(grid_t_s.len());
            for &t in &grid_t_s {
                let mut anchor = None;
                let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
                for r in &with {
                    let v = interp_linear(r.time_s(), r.quantity(q).expect("filtered"), t, period);
                    let v = unwrap_near(v, *anchor.get_or_insert(v), period);
                    a = a.min(v);
                    b = b.max(v);
                }
                lo.push(a);
                hi.push(b);
            }
            columns.push(EnvelopeColumn { quantity: q, sims: with.iter().map(|r| r.sim()).collect(), lo, hi });
        }
        Ok(Self { case, sims: runs.iter().map(|r| r.sim()).collect(), grid_t_s, columns })
    }

    /// Case number.
    pub fn case(&self) -> u8 {
        self.case
    }

    /// Participating simulations.
    pub fn sims(&self) -> &[u8] {
        &self.sims
    }

    /// Common grid, s since release.
    pub fn grid_t_s(&self) -> &[f64] {
        &self.grid_t_s
    }

    /// Envelope columns, in [`Quantity::ALL`] order; quantities no sim has are absent.
    pub fn columns(&self) -> &[EnvelopeColumn] {
        &self.columns
    }

    /// The envelope of one quantity, if any sim has it.
    pub fn column(&self, q: Quantity) -> Option<&EnvelopeColumn> {
        self.columns.iter().find(|c| c.quantity == q)
    }
}
