//! `stations.csv`: the radar observations of every vehicle from every tracking station of the
//! deck (`[station.NAME]`), at every print point, and with the variational equations the
//! observation partials of the paper's differential correction.

use crate::body::CentralBody;
use crate::mission::run::PrintPoint;
use crate::mission::{PhaseEventRecord, Sink};
use crate::vars::radar::Station;
use nalgebra::SMatrix;
use std::io::Write;

/// Observables of the partial-derivative columns, in row order of
/// [`crate::vars::radar::ObservationPartials`].
const OBSERVABLES: [&str; 4] = ["range", "range_rate", "az_rad", "el_rad"];
/// Initial-state components of the partial-derivative columns.
const INITIAL_STATE: [&str; 6] = ["x0", "y0", "z0", "vx0", "vy0", "vz0"];
/// The 24 empty partial-derivative fields of a row without a state transition matrix.
const EMPTY_PARTIALS: &str = ",,,,,,,,,,,,,,,,,,,,,,,,";

/// Writes `vehicle,phase,t_s,station,range_m,range_rate_m_s,az_deg,el_deg,visible` (one row
/// per print point and station; `visible` is 1 at or above the station's minimum elevation).
/// With `partials`, 24 more columns `d<obs>_d<x0…vz0>` hold ∂(range m, range rate m/s,
/// azimuth rad, elevation rad)/∂(r₀ m, v₀ m/s) = H Φ at print points that carry the state
/// transition matrix (empty elsewhere).
pub struct StationsCsv<'a, W: Write> {
    out: W,
    stations: &'a [Station],
    body: &'a CentralBody,
    partials: bool,
}

impl<'a, W: Write> StationsCsv<'a, W> {
    /// Write the header to `out`; observations of `stations` on `body` follow, with the
    /// observation partials when `partials` (the deck integrates the variational equations).
    pub fn new(mut out: W, stations: &'a [Station], body: &'a CentralBody, partials: bool) -> std::io::Result<Self> {
        write!(out, "vehicle,phase,t_s,station,range_m,range_rate_m_s,az_deg,el_deg,visible")?;
        if partials {
            for o in OBSERVABLES {
                for x in INITIAL_STATE {
                    write!(out, ",d{o}_d{x}")?;
                }
            }
        }
        writeln!(out)?;
        Ok(StationsCsv { out, stations, body, partials })
    }
}

impl<W: Write> Sink for StationsCsv<'_, W> {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        let s = &p.d.s;
        for st in self.stations {
            let o = st.observe(self.body, s.t_s, &s.r_m, &s.v_m_s);
            write!(
                self.out,
                "{},{},{:?},{},{:?},{:?},{:?},{:?},{}",
                p.vehicle,
                p.phase,
                s.t_s,
                st.name,
                o.range_m,
                o.range_rate_m_s,
                o.azimuth_rad.to_degrees(),
                o.elevation_rad.to_degrees(),
                u8::from(st.sees(&o))
            )?;
            if self.partials {
                match &s.stm {
                    Some(phi) => {
                        let h_phi =
                            st.partials(self.body, s.t_s, &s.r_m, &s.v_m_s) * SMatrix::<f64, 6, 6>::from_row_slice(phi);
                        for row in 0..4 {
                            for col in 0..6 {
                                write!(self.out, ",{:?}", h_phi[(row, col)])?;
                            }
                        }
                    }
                    None => self.out.write_all(EMPTY_PARTIALS.as_bytes())?,
                }
            }
            writeln!(self.out)?;
        }
        Ok(())
    }

    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        self.out.flush()
    }
}
