//! `stations.csv`: the radar observations of every vehicle from every tracking station of the
//! deck (`[station.NAME]`), at every print point.

use crate::body::CentralBody;
use crate::mission::run::PrintPoint;
use crate::mission::{PhaseEventRecord, Sink};
use crate::vars::radar::Station;
use std::io::Write;

/// Writes `vehicle,phase,t_s,station,range_m,range_rate_m_s,az_deg,el_deg,visible` (one row
/// per print point and station; `visible` is 1 at or above the station's minimum elevation).
pub struct StationsCsv<'a, W: Write> {
    out: W,
    stations: &'a [Station],
    body: &'a CentralBody,
}

impl<'a, W: Write> StationsCsv<'a, W> {
    /// Write the header to `out`; observations of `stations` on `body` follow.
    pub fn new(mut out: W, stations: &'a [Station], body: &'a CentralBody) -> std::io::Result<Self> {
        writeln!(out, "vehicle,phase,t_s,station,range_m,range_rate_m_s,az_deg,el_deg,visible")?;
        Ok(StationsCsv { out, stations, body })
    }
}

impl<W: Write> Sink for StationsCsv<'_, W> {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        let s = &p.d.s;
        for st in self.stations {
            let o = st.observe(self.body, s.t_s, &s.r_m, &s.v_m_s);
            writeln!(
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
        }
        Ok(())
    }

    fn event(&mut self, _e: &PhaseEventRecord) -> std::io::Result<()> {
        self.out.flush()
    }
}
