//! `mats env`: print environment model values as CSV, for checking a model against a table or
//! feeding a plot without writing a deck.
//!
//! - `mats env atmosphere --model M --alt-m A[,B,…]`: temperature, pressure, density and speed of
//!   sound at geometric altitudes;
//! - `mats env gravity --model M [--degree N --order M] --r-m X,Y,Z`: acceleration and potential
//!   at body-fixed positions;
//! - `mats env ephemeris --body B --epoch E [--center C] [--spk FILE] [--frame F]`: geometric
//!   position of one body relative to another;
//! - `mats env` alone lists the models and bodies.
//!
//! Output is CSV on stdout: `#` comment lines first (the model, its source and valid range, the
//! frame), then one header line and one row per input. Numbers are printed in the shortest form
//! that reads back to the same `f64`. Every input is evaluated before anything is printed, so
//! an error (unknown model, altitude out of range, missing kernel) leaves no partial table.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand, ValueEnum};
use mats::env::atmosphere;
use mats::env::ephemeris::{AnalyticSunMoon, Body, Ephemeris, SpkEphemeris};
use mats::env::gravity::{EmbeddedModel, GravityField, GravitySpec, ZonalSet};
use mats::frame::{B1950Realisation, InertialFrame, InertialFrames};
use nalgebra::Vector3;

/// Arguments of `mats env`.
#[derive(Args)]
pub struct EnvArgs {
    /// Which model to evaluate; without one, the models and bodies are listed.
    #[command(subcommand)]
    pub what: Option<EnvCommand>,
}

/// The `mats env` subcommands.
#[derive(Subcommand)]
pub enum EnvCommand {
    /// Atmosphere state at geometric altitudes: T (K), p (Pa), ρ (kg/m³), speed of sound (m/s).
    Atmosphere(AtmosphereArgs),
    /// Gravity acceleration (m/s²) and potential (m²/s², U = +μ/r) at body-fixed positions.
    Gravity(GravityArgs),
    /// Geometric position (m) of a body relative to another, in J2000 or mean-of-1950 axes.
    Ephemeris(EphemerisArgs),
}

/// Arguments of `mats env atmosphere`.
#[derive(Args)]
pub struct AtmosphereArgs {
    /// Model: exponential, us1962, us1976 or ardc1959.
    #[arg(long)]
    pub model: String,
    /// Geometric altitudes above the reference surface, m, comma separated (or repeat the option).
    #[arg(long = "alt-m", value_delimiter = ',', required = true, allow_negative_numbers = true)]
    pub alt_m: Vec<f64>,
}

/// Arguments of `mats env gravity`.
#[derive(Args)]
pub struct GravityArgs {
    /// Model: point, zonal, egm96, jgm3, eigen6s, moon_triaxial, or a path to an ICGEM .gfc file.
    #[arg(long)]
    pub model: String,
    /// Truncation degree of a harmonics model (default 12 for the embedded ones; required for a
    /// .gfc file).
    #[arg(long)]
    pub degree: Option<usize>,
    /// Truncation order of a harmonics model (default: the degree).
    #[arg(long)]
    pub order: Option<usize>,
    /// Zonal constant set of model `zonal`: wgs84, egm96 (default) or jgm3.
    #[arg(long)]
    pub set: Option<String>,
    /// GM of model `point` (default WGS-84, 3.986004418e14) or override of a zonal set's, m³/s².
    #[arg(long = "mu-m3-s2")]
    pub mu_m3_s2: Option<f64>,
    /// Body-fixed position X,Y,Z in m (repeat the option for several positions).
    #[arg(long = "r-m", value_name = "X,Y,Z", required = true, allow_hyphen_values = true, value_parser = parse_xyz)]
    pub r_m: Vec<[f64; 3]>,
}

/// Axes of `mats env ephemeris` output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum EphemerisFrame {
    /// J2000 / ICRF axes (those of the JPL ephemerides).
    #[value(name = "j2000")]
    J2000,
    /// Mean equator and equinox of B1950 (realisation chosen by --b1950).
    #[value(name = "mean_of_1950")]
    MeanOf1950,
}

/// Realisation of the B1950 frame for `--frame mean_of_1950`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum B1950Arg {
    /// FK4 (Murray 1989 / Standish 1982), the frame of 1950s–1980s state vectors.
    #[value(name = "fk4")]
    Fk4,
    /// J2000 precessed back with IAU 1976 precession (SPICE "B1950").
    #[value(name = "iau1976")]
    Iau1976,
}

/// Arguments of `mats env ephemeris`.
#[derive(Args)]
pub struct EphemerisArgs {
    /// Target body: sun, mercury, venus, earth, moon, earth_moon_barycenter, mars, jupiter,
    /// saturn, uranus, neptune, pluto.
    #[arg(long)]
    pub body: String,
    /// Epoch with its time scale, e.g. "2000-01-01T12:00:00 TDB", "JD 2451545.0 TDB", "B1950.0"
    /// (repeat the option for several epochs).
    #[arg(long, required = true)]
    pub epoch: Vec<String>,
    /// Center body.
    #[arg(long, default_value = "earth")]
    pub center: String,
    /// JPL SPK kernel (e.g. de421.bsp). Without it, the embedded analytic Sun/Moon series.
    #[arg(long)]
    pub spk: Option<PathBuf>,
    /// Axes of the output position.
    #[arg(long, value_enum, default_value = "j2000")]
    pub frame: EphemerisFrame,
    /// B1950 realisation for --frame mean_of_1950.
    #[arg(long, value_enum, default_value = "fk4")]
    pub b1950: B1950Arg,
}

/// Run `mats env`.
pub fn main(args: EnvArgs) -> Result<()> {
    let text = match args.what {
        None => list(),
        Some(EnvCommand::Atmosphere(a)) => atmosphere_table(&a)?,
        Some(EnvCommand::Gravity(g)) => gravity_table(&g)?,
        Some(EnvCommand::Ephemeris(e)) => ephemeris_table(&e)?,
    };
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// `x` in the shortest exponent form that reads back to the same `f64`, with −0 printed as 0.
fn sci(x: f64) -> String {
    format!("{:e}", x + 0.0)
}

/// "X,Y,Z" → [X, Y, Z].
fn parse_xyz(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("expected three comma-separated numbers X,Y,Z (m), got {} in `{s}`", parts.len()));
    }
    let mut v = [0.0; 3];
    for (slot, p) in v.iter_mut().zip(&parts) {
        *slot = p.parse().map_err(|_| format!("`{p}` is not a number (in `{s}`)"))?;
    }
    Ok(v)
}

/// What the header says about each atmosphere model: source and the meaning of the columns
/// where the standard stops defining them.
fn atmosphere_note(name: &str) -> &'static str {
    match name {
        "exponential" => {
            "isothermal exponential atmosphere, T = 288.15 K, rho0 = p0/(R_air T0) at 0 m, H = R_air T0/g0 = 8434.5 m; \
             its range is a modelling choice, not a source"
        }
        "us1962" => {
            "U.S. Standard Atmosphere 1962 (COESA); above 90 km temperature_k is the molecular-scale temperature \
             and speed_of_sound_m_s an ideal-gas extrapolation (the standard defines it only to 90 km)"
        }
        "us1976" => {
            "U.S. Standard Atmosphere 1976 (NOAA/NASA/USAF); speed_of_sound_m_s above 86 km is an ideal-gas \
             extrapolation (the standard defines it only to 86 km)"
        }
        "ardc1959" => {
            "ARDC 1959 model atmosphere (Minzner, Champion & Pond, AFCRC-TR-59-267), sourced only from 0 to 105 km: \
             its layers above 105 km were not found in any available source, so higher altitudes are refused"
        }
        _ => "",
    }
}

fn atmosphere_table(a: &AtmosphereArgs) -> Result<String> {
    let model = atmosphere::model_by_name(&a.model)?;
    let rows = a.alt_m.iter().map(|&alt| model.state(alt).map(|s| (alt, s))).collect::<Result<Vec<_>, _>>()?;
    let (lo, hi) = model.valid_range_m();
    let mut t = format!("# atmosphere model {}: {}\n", model.name(), atmosphere_note(model.name()));
    t += &format!("# valid geometric altitude range {lo} m to {hi} m\n");
    t += "alt_m,temperature_k,pressure_pa,density_kg_m3,speed_of_sound_m_s\n";
    for (alt, s) in rows {
        let [t_k, p, rho, a] = [s.temperature_k, s.pressure_pa, s.density_kg_m3, s.speed_of_sound_m_s].map(sci);
        t += &format!("{alt},{t_k},{p},{rho},{a}\n");
    }
    Ok(t)
}

/// Gravity model names other than a file path, for the did-you-mean hint.
const GRAVITY_NAMES: [&str; 6] = ["point", "zonal", "egm96", "jgm3", "eigen6s", "moon_triaxial"];

/// Whether a gravity model name is a path to an ICGEM file.
fn is_gfc_path(name: &str) -> bool {
    name.contains(['/', '\\']) || name.to_ascii_lowercase().ends_with(".gfc")
}

/// The gravity spec the arguments describe; options that do not apply to the model are errors.
fn gravity_spec(g: &GravityArgs) -> Result<GravitySpec> {
    let key = g.model.trim().to_ascii_lowercase();
    let only = |what: &str, given: bool, models: &str| -> Result<()> {
        if given {
            bail!("--{what} does not apply to gravity model `{}` (only to {models})", g.model);
        }
        Ok(())
    };
    let harmonics = !matches!(key.as_str(), "point" | "zonal" | "moon_triaxial");
    only("degree", g.degree.is_some() && !harmonics, "harmonics models")?;
    only("order", g.order.is_some() && !harmonics, "harmonics models")?;
    only("set", g.set.is_some() && key != "zonal", "zonal")?;
    only("mu-m3-s2", g.mu_m3_s2.is_some() && !matches!(key.as_str(), "point" | "zonal"), "point and zonal")?;
    Ok(match key.as_str() {
        "point" => GravitySpec::Point { mu_m3_s2: g.mu_m3_s2.unwrap_or(mats::body::wgs84::GM_M3_S2) },
        "zonal" => {
            let set = g.set.clone().unwrap_or_else(|| "egm96".to_owned());
            ZonalSet::from_name(&set)?;
            GravitySpec::Zonal { set: Some(set), mu_m3_s2: g.mu_m3_s2, r_ref_m: None, j2: None, j3: None, j4: None }
        }
        "moon_triaxial" => GravitySpec::MoonTriaxial,
        _ if is_gfc_path(&g.model) => {
            let Some(degree) = g.degree else {
                bail!("gravity model file {}: give the truncation degree with --degree", g.model);
            };
            GravitySpec::Harmonics { model: g.model.clone(), degree, order: g.order }
        }
        _ => {
            if EmbeddedModel::from_name(&key).is_err() {
                let suggestion = GRAVITY_NAMES
                    .iter()
                    .map(|n| (*n, strsim::normalized_damerau_levenshtein(&key, n)))
                    .filter(|(_, score)| *score >= 0.5)
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(n, _)| format!(" (did you mean `{n}`?)"))
                    .unwrap_or_default();
                bail!(
                    "unknown gravity model `{}`{suggestion}; known: {}, or a path to an ICGEM .gfc file",
                    g.model,
                    GRAVITY_NAMES.join(", ")
                );
            }
            let degree = g.degree.unwrap_or(EmbeddedModel::MAX_DEGREE);
            GravitySpec::Harmonics { model: key.clone(), degree, order: g.order }
        }
    })
}

fn describe_gravity(spec: &GravitySpec, field: &dyn GravityField) -> String {
    let what = match spec {
        GravitySpec::Point { .. } => "point mass".to_owned(),
        GravitySpec::Zonal { set, .. } => {
            format!("zonal J2-J4, constant set {}", set.as_deref().unwrap_or("egm96"))
        }
        GravitySpec::Harmonics { model, degree, order } => {
            format!("spherical harmonics {model}, degree {degree}, order {}", order.unwrap_or(*degree))
        }
        GravitySpec::MoonTriaxial => "DE421 triaxial Moon (point mass + C20 + C22), lunar principal axes".to_owned(),
        _ => "gravity field".to_owned(),
    };
    format!(
        "# gravity model: {what}; GM = {:e} m^3/s^2, reference radius = {} m\n\
         # positions and accelerations in the body-fixed frame; potential positive, a = +grad U\n",
        field.mu_m3_s2(),
        field.reference_radius_m()
    )
}

fn gravity_table(g: &GravityArgs) -> Result<String> {
    let spec = gravity_spec(g)?;
    let field = spec.build()?;
    let mut rows = Vec::with_capacity(g.r_m.len());
    for r in &g.r_m {
        let v = Vector3::from(*r);
        if !v.iter().all(|x| x.is_finite()) || v.norm() == 0.0 {
            bail!("position {},{},{} m must be finite and not the body's centre", r[0], r[1], r[2]);
        }
        rows.push((v, field.acceleration(&v), field.potential(&v)));
    }
    let mut t = describe_gravity(&spec, field.as_ref());
    t += "x_m,y_m,z_m,ax_m_s2,ay_m_s2,az_m_s2,potential_m2_s2\n";
    for (r, a, u) in rows {
        let [ax, ay, az, u] = [a.x, a.y, a.z, u].map(sci);
        t += &format!("{},{},{},{ax},{ay},{az},{u}\n", r.x, r.y, r.z);
    }
    Ok(t)
}

fn ephemeris_table(e: &EphemerisArgs) -> Result<String> {
    let target = Body::from_name(&e.body)?;
    let center = Body::from_name(&e.center)?;
    let (source, eph): (String, Box<dyn Ephemeris>) = match &e.spk {
        Some(path) => (format!("jpl spk kernel {}", path.display()), Box::new(SpkEphemeris::load(path)?)),
        None => (
            "embedded analytic sun/moon series (Montenbruck & Gill 2000; moon ~200 km rms vs de421, \
             give --spk for better)"
                .to_owned(),
            Box::new(AnalyticSunMoon),
        ),
    };
    let realisation = match e.b1950 {
        B1950Arg::Fk4 => B1950Realisation::Fk4,
        B1950Arg::Iau1976 => B1950Realisation::Iau1976,
    };
    let (to, axes) = match e.frame {
        EphemerisFrame::J2000 => (InertialFrame::J2000, "j2000 (icrf)".to_owned()),
        EphemerisFrame::MeanOf1950 => {
            let name = match e.b1950 {
                B1950Arg::Fk4 => "fk4",
                B1950Arg::Iau1976 => "iau1976",
            };
            (InertialFrame::MeanOf1950, format!("mean equator and equinox of b1950 ({name} realisation)"))
        }
    };
    let rot = InertialFrames::new(realisation).rotation(InertialFrame::J2000, to)?;
    let mut rows = Vec::with_capacity(e.epoch.len());
    for text in &e.epoch {
        let epoch = mats::time::parse_epoch(text).with_context(|| format!("--epoch `{text}`"))?;
        let tdb_s = mats::time::tdb_s_past_j2000(&epoch);
        rows.push((tdb_s, rot.apply(&eph.position_m(target, center, tdb_s)?)));
    }
    let mut t = format!("# {target} relative to {center}, geometric, from the {source}\n");
    t += &format!("# axes: {axes}; epoch as tdb seconds past j2000 (2000-01-01 12:00 tdb)\n");
    t += "tdb_s_past_j2000,x_m,y_m,z_m\n";
    for (tdb_s, r) in rows {
        t += &format!("{tdb_s},{},{},{}\n", r.x + 0.0, r.y + 0.0, r.z + 0.0);
    }
    Ok(t)
}

/// The list printed by `mats env` alone.
fn list() -> String {
    let mut t = String::from("atmosphere models (mats env atmosphere --model M --alt-m A,B,...):\n");
    for name in atmosphere::MODEL_NAMES {
        let (lo, hi) = atmosphere::model_by_name(name).map(|m| m.valid_range_m()).unwrap_or((f64::NAN, f64::NAN));
        t += &format!("  {name:<12} {lo} m to {hi} m: {}\n", atmosphere_note(name));
    }
    t += "gravity models (mats env gravity --model M [--degree N --order M] --r-m X,Y,Z):\n";
    t += "  point          --mu-m3-s2 (default WGS-84 3.986004418e14)\n";
    t += &format!("  zonal          --set {} (default egm96)\n", ZonalSet::NAMES.join("|"));
    t += &format!(
        "  {}  embedded spherical harmonics, degree <= {}\n",
        EmbeddedModel::NAMES.join(", "),
        EmbeddedModel::MAX_DEGREE
    );
    t += "  moon_triaxial  DE421 Moon, point mass + C20 + C22\n";
    t += "  PATH.gfc       an ICGEM gravity file, --degree required\n";
    t += "ephemeris bodies (mats env ephemeris --body B --epoch E [--center earth] [--spk FILE] \
          [--frame j2000|mean_of_1950]):\n  ";
    t += &Body::ALL.iter().map(|b| b.name()).collect::<Vec<_>>().join(", ");
    t += "\n  without --spk: only sun, earth, moon, earth_moon_barycenter (embedded analytic series)\n";
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_xyz_reads_three_numbers_and_rejects_others() {
        assert_eq!(parse_xyz("-7e6, 1,2.5").expect("valid"), [-7e6, 1.0, 2.5]);
        assert!(parse_xyz("1,2").unwrap_err().contains("three"));
        assert!(parse_xyz("1,x,2").unwrap_err().contains("`x` is not a number"));
    }

    #[test]
    fn every_atmosphere_model_has_a_note() {
        for name in atmosphere::MODEL_NAMES {
            assert!(!atmosphere_note(name).is_empty(), "{name}");
        }
    }

    #[test]
    fn gravity_model_names_cover_the_embedded_ones() {
        for name in EmbeddedModel::NAMES {
            assert!(GRAVITY_NAMES.contains(&name), "{name}");
        }
    }
}
