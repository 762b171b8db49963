//! A candidate time history (SI) against an [`Envelope`] (reference units).
//!
//! **Units.** Candidate values are divided by [`Quantity::si_per_ref`]: m → ft with
//! 0.3048 m/ft exactly, m/s → ft/s likewise, rad → deg and rad/s → deg/s with π/180. The
//! candidate altitude must be geodetic above the ellipsoid (above the sphere in cases 04–05),
//! the velocity relative to the Earth in NED, the Euler angles 3-2-1 relative to NED, and the
//! body rates relative to *inertial* space, like the reference columns.
//!
//! **Where.** The check runs at the envelope's grid times inside the candidate's span. A
//! candidate sample within 1e-6 s of a grid time is used as is (write mats' output at the
//! reference times, 0.1 s, and nothing is interpolated); otherwise the candidate is
//! interpolated with the cubic Lagrange polynomial through its four nearest samples (angles
//! unwrapped first). Grid times outside the candidate's span fail the comparison.
//!
//! **Measure.** At each grid time the signed excursion is `e = max(lo − x, x − hi)`: negative
//! inside the min–max envelope (minus the distance to the nearer edge), positive outside. A
//! column passes when `e ≤ tolerance` at every compared time, i.e. the candidate stays inside
//! the envelope widened by the tolerance on both sides. A wrapping angle is first shifted by
//! whole turns to lie within 180° of the envelope's middle.

use super::envelope::{unwrap_near, Envelope, Quantity};
use super::run::check_time;
use super::{NescError, SimRun};

/// A candidate sample and a grid time closer than this (s) are the same instant.
const TIME_MATCH_S: f64 = 1e-6;

/// One instant of a mats time history, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CandidateSample {
    /// Time since release, s.
    pub t_s: f64,
    /// Geodetic altitude above the ellipsoid (the sphere in cases 04–05), m.
    pub alt_m: f64,
    /// Geodetic latitude, rad.
    pub lat_rad: f64,
    /// Longitude east, rad.
    pub lon_rad: f64,
    /// Velocity relative to the Earth in local NED axes, m/s.
    pub v_ned_m_s: [f64; 3],
    /// 3-2-1 Euler angles of the body relative to NED, `[yaw, pitch, roll]`, rad.
    pub euler_321_rad: [f64; 3],
    /// Body angular velocity relative to inertial space in body axes, `[p, q, r]`, rad/s.
    pub omega_body_wrt_inertial_rad_s: [f64; 3],
}

impl CandidateSample {
    fn value(&self, q: Quantity) -> f64 {
        match q {
            Quantity::Altitude => self.alt_m,
            Quantity::Latitude => self.lat_rad,
            Quantity::Longitude => self.lon_rad,
            Quantity::VelNorth => self.v_ned_m_s[0],
            Quantity::VelEast => self.v_ned_m_s[1],
            Quantity::VelDown => self.v_ned_m_s[2],
            Quantity::Yaw => self.euler_321_rad[0],
            Quantity::Pitch => self.euler_321_rad[1],
            Quantity::Roll => self.euler_321_rad[2],
            Quantity::RollRate => self.omega_body_wrt_inertial_rad_s[0],
            Quantity::PitchRate => self.omega_body_wrt_inertial_rad_s[1],
            Quantity::YawRate => self.omega_body_wrt_inertial_rad_s[2],
        }
    }
}

/// A candidate time history by column, SI units (see the module doc); a quantity may be absent.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    t_s: Vec<f64>,
    values: [Option<Vec<f64>>; 12],
}

impl Candidate {
    /// A candidate with these sample times (s since release; finite, strictly increasing, ≥ 2).
    pub fn new(t_s: Vec<f64>) -> Result<Self, NescError> {
        check_finite("t_s", &t_s)?;
        check_time(&t_s, "candidate")?;
        Ok(Self { t_s, values: Default::default() })
    }

    /// Adds (or replaces) the column of `q`, SI units ([`Quantity::mats_name`]), one value per time.
    pub fn with(mut self, q: Quantity, values_si: Vec<f64>) -> Result<Self, NescError> {
        if values_si.len() != self.t_s.len() {
            return Err(NescError::LengthMismatch {
                quantity: q.mats_name(),
                expected: self.t_s.len(),
                found: values_si.len(),
            });
        }
        check_finite(q.mats_name(), &values_si)?;
        self.values[q.index()] = Some(values_si);
        Ok(self)
    }

    /// A candidate with every quantity, from samples in time order.
    pub fn from_samples(samples: &[CandidateSample]) -> Result<Self, NescError> {
        let mut c = Self::new(samples.iter().map(|s| s.t_s).collect())?;
        for q in Quantity::ALL {
            c = c.with(q, samples.iter().map(|s| s.value(q)).collect())?;
        }
        Ok(c)
    }

    /// A reference run converted to SI, with the quantities it has: for self-checks of the
    /// envelope and for comparing one participating simulation against the others.
    pub fn from_reference_run(run: &SimRun) -> Result<Self, NescError> {
        let mut c = Self::new(run.time_s().to_vec())?;
        for q in Quantity::ALL {
            if let Some(v) = run.quantity(q) {
                c = c.with(q, v.iter().map(|x| x * q.si_per_ref()).collect())?;
            }
        }
        Ok(c)
    }

    /// Sample times, s.
    pub fn t_s(&self) -> &[f64] {
        &self.t_s
    }

    /// The column of `q` in SI units, if present.
    pub fn values(&self, q: Quantity) -> Option<&[f64]> {
        self.values[q.index()].as_deref()
    }
}

fn check_finite(quantity: &'static str, v: &[f64]) -> Result<(), NescError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(NescError::NotFinite { quantity, index, value: v[index] }),
        None => Ok(()),
    }
}

/// Value of `(t, y)` at `tq`: the sample itself within [`TIME_MATCH_S`], else the cubic
/// Lagrange polynomial through the four nearest samples (linear with fewer than four).
pub(super) fn eval_at(t: &[f64], y: &[f64], tq: f64, period: Option<f64>) -> f64 {
    let n = t.len();
    let j = t.partition_point(|&ti| ti <= tq);
    for k in [j.saturating_sub(1), j.min(n - 1)] {
        if (t[k] - tq).abs() <= TIME_MATCH_S {
            return y[k];
        }
    }
    if n < 4 {
        return super::envelope::interp_linear(t, y, tq, period);
    }
    let i0 = j.saturating_sub(2).min(n - 4);
    let ys: [f64; 4] = std::array::from_fn(|k| unwrap_near(y[i0 + k], y[i0], period));
    (0..4)
        .map(|k| {
            let w: f64 = (0..4).filter(|&m| m != k).map(|m| (tq - t[i0 + m]) / (t[i0 + k] - t[i0 + m])).product();
            w * ys[k]
        })
        .sum()
}

/// Per-column tolerances, reference units: how far the candidate may lie outside the
/// envelope. Defaults (each below the effect of a known modelling mistake, so it still shows):
/// altitude 0.1 ft (an Earth radius off by the 0.67 ft typo reported in one code fails);
/// latitude and longitude 1e-6 deg (0.11 m; the Coriolis drift over 30 s is 5.7e-5 deg);
/// NED velocity 0.01 ft/s (Coriolis east velocity reaches 2.1 ft/s); Euler angles 0.01 deg
/// (the Earth turns the NED frame by 0.125 deg in 30 s); body rates 0.001 deg/s (the Earth
/// rate is 0.0042 deg/s: rates taken relative to the Earth instead of inertial space fail).
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances {
    ref_units: [f64; 12],
}

impl Default for Tolerances {
    fn default() -> Self {
        let mut t = [0.0; 12];
        for q in Quantity::ALL {
            t[q.index()] = match q {
                Quantity::Altitude => 0.1,
                Quantity::Latitude | Quantity::Longitude => 1e-6,
                Quantity::VelNorth | Quantity::VelEast | Quantity::VelDown => 0.01,
                Quantity::Yaw | Quantity::Pitch | Quantity::Roll => 0.01,
                Quantity::RollRate | Quantity::PitchRate | Quantity::YawRate => 1e-3,
            };
        }
        Self { ref_units: t }
    }
}

impl Tolerances {
    /// The tolerance of `q` in its reference unit.
    pub fn get(&self, q: Quantity) -> f64 {
        self.ref_units[q.index()]
    }

    /// These tolerances with `q`'s set to `tol_ref` (reference unit, ≥ 0).
    pub fn with(mut self, q: Quantity, tol_ref: f64) -> Self {
        self.ref_units[q.index()] = tol_ref.max(0.0);
        self
    }
}

/// The worst grid time of a column (largest signed excursion), reference units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Worst {
    /// Grid time, s.
    pub t_s: f64,
    /// Signed excursion `max(lo − x, x − hi)`: > 0 outside the min–max envelope.
    pub excursion: f64,
    /// Candidate value there (shifted by whole turns for a wrapping angle).
    pub value: f64,
    /// Envelope minimum there.
    pub lo: f64,
    /// Envelope maximum there.
    pub hi: f64,
}

impl Worst {
    /// Envelope width `hi − lo` at the worst time.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }
}

/// Outcome of one column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnStatus {
    /// Inside the widened envelope at every compared time.
    Pass,
    /// Outside the widened envelope somewhere.
    Fail,
    /// The envelope has the column but the candidate does not (counts as not passed).
    NotProvided,
}

/// Statistics of one column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnStats {
    /// The quantity.
    pub quantity: Quantity,
    /// Outcome.
    pub status: ColumnStatus,
    /// Tolerance used, reference unit.
    pub tolerance: f64,
    /// Grid times compared.
    pub n_points: usize,
    /// Grid times where the excursion exceeds the tolerance.
    pub n_outside: usize,
    /// The worst time; `None` when nothing was compared.
    pub worst: Option<Worst>,
}

/// A candidate checked against one case's envelope.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Case number.
    pub case: u8,
    /// Participating simulations of the envelope.
    pub sims: Vec<u8>,
    /// Envelope grid: number of points, first and last time (s).
    pub grid: (usize, f64, f64),
    /// Candidate's first and last time, s.
    pub candidate_span_s: (f64, f64),
    /// Grid times outside the candidate's span (not compared).
    pub n_uncovered: usize,
    /// One entry per envelope column.
    pub columns: Vec<ColumnStats>,
}

impl Comparison {
    /// True when the candidate covers the grid and every column passes.
    pub fn passed(&self) -> bool {
        self.n_uncovered == 0 && self.columns.iter().all(|c| c.status == ColumnStatus::Pass)
    }

    /// Statistics of one quantity, if the envelope has it.
    pub fn column(&self, q: Quantity) -> Option<&ColumnStats> {
        self.columns.iter().find(|c| c.quantity == q)
    }
}

/// Checks `candidate` against `envelope` widened by `tol` (see the module doc).
pub fn compare(envelope: &Envelope, candidate: &Candidate, tol: &Tolerances) -> Comparison {
    let grid = envelope.grid_t_s();
    let ct = candidate.t_s();
    let (c0, c1) = (ct[0], ct[ct.len() - 1]);
    let covered = |t: f64| t >= c0 - TIME_MATCH_S && t <= c1 + TIME_MATCH_S;
    let n_uncovered = grid.iter().filter(|&&t| !covered(t)).count();
    let columns = envelope
        .columns()
        .iter()
        .map(|col| {
            let q = col.quantity;
            let tolerance = tol.get(q);
            let Some(y) = candidate.values(q) else {
                return ColumnStats {
                    quantity: q,
                    status: ColumnStatus::NotProvided,
                    tolerance,
                    n_points: 0,
                    n_outside: 0,
                    worst: None,
                };
            };
            let (mut n_points, mut n_outside, mut worst): (usize, usize, Option<Worst>) = (0, 0, None);
            for (k, &t) in grid.iter().enumerate().filter(|(_, &t)| covered(t)) {
                let (lo, hi) = (col.lo[k], col.hi[k]);
                let x = eval_at(ct, y, t, q.period_ref().map(|p| p * q.si_per_ref())) / q.si_per_ref();
                let x = unwrap_near(x, 0.5 * (lo + hi), q.period_ref());
                let e = (lo - x).max(x - hi);
                n_points += 1;
                n_outside += usize::from(e > tolerance);
                if worst.is_none_or(|w| e > w.excursion) {
                    worst = Some(Worst { t_s: t, excursion: e, value: x, lo, hi });
                }
            }
            let pass = n_points > 0 && n_outside == 0;
            ColumnStats {
                quantity: q,
                status: if pass { ColumnStatus::Pass } else { ColumnStatus::Fail },
                tolerance,
                n_points,
                n_outside,
                worst,
            }
        })
        .collect();
    Comparison {
        case: envelope.case(),
        sims: envelope.sims().to_vec(),
        grid: (grid.len(), grid[0], grid[grid.len() - 1]),
        candidate_span_s: (c0, c1),
        n_uncovered,
        columns,
    }
}
