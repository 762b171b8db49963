//! Deck input → validated `Mission`: units to SI, defaults, superseding, name resolution and
//! physical checks.

use super::locate::locate;
use super::schema::*;
use super::{DeckError, Location};

mod iterate;
mod phase;
mod rigid_body;
mod vehicle;

use crate::body::{CentralBody, Ellipsoid};
use crate::env::ephemeris::Body;
use crate::env::gravity::{GravityField, MoonTriaxial, ZonalSet};
use crate::frame::{B1950Realisation, EarthRotation, InertialFrames};
use crate::integrate::{Method, StepControl};
use crate::mission::{InitialState, IntegrationFrame, Mission, OutputConfig, Vehicle};
use crate::phase::{
    AltitudeTable, AtmosphereConfig, AtmosphereTables, Criterion, CrossOp, ForceConfig, GravityConfig, MassChange,
    Phase, Repeat, Special, SrpConfig, WindConfig,
};
use crate::vars::elements::Elements;
use crate::vars::{suggest, Var};
use nalgebra::Vector3;
use phase::*;
use vehicle::*;

/// The prebuilt "standard" print list.
pub const STANDARD_PRINT: &[Var] = &[
    Var::TimeS,
    Var::AltKm,
    Var::Lat,
    Var::Lon,
    Var::SpeedRel,
    Var::FpaRel,
    Var::AzimuthRel,
    Var::Mass,
    Var::Mach,
    Var::DynPressure,
];

/// The prebuilt "orbital" print list.
pub const ORBITAL_PRINT: &[Var] = &[
    Var::TimeS,
    Var::SmaKm,
    Var::Ecc,
    Var::Inc,
    Var::Raan,
    Var::Argp,
    Var::TrueAnomaly,
    Var::ApoAlt,
    Var::PeriAlt,
    Var::Fpa,
];

/// Map a toml/serde error to a deck error with location and, for unknown keys, a suggestion.
pub fn syntax_error(text: &str, file: &str, e: &toml::de::Error) -> DeckError {
    let location = e.span().map(|s| Location::of_offset(text, s.start));
    let msg = e.message();
    // serde's standard wording: "unknown field `x`, expected one of `a`, `b`" (or "variant").
    let unknown = msg.strip_prefix("unknown field `").or_else(|| msg.strip_prefix("unknown variant `"));
    if let Some((key, tail)) = unknown.and_then(|rest| rest.split_once('`')) {
        let expected: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
        let suggestion = suggest(key, expected.iter().copied()).first().map(|s| s.to_string());
        return DeckError::UnknownKey {
            file: file.to_owned(),
            location,
            key: key.to_owned(),
            table: table_at(text, e.span().map_or(0, |s| s.start)),
            suggestion,
        };
    }
    DeckError::Syntax { file: file.to_owned(), location, message: msg.trim().to_owned() }
}

/// The `[table]` header in force at byte `offset`.
fn table_at(text: &str, offset: usize) -> Option<String> {
    let before = &text[..offset.min(text.len())];
    before
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('[') && l.ends_with(']'))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_owned())
}

struct Ctx<'a> {
    text: &'a str,
    file: &'a str,
    /// Folder that relative file names in the deck are relative to.
    base_dir: Option<&'a std::path::Path>,
}

impl Ctx<'_> {
    fn invalid(&self, path: &[&str], reason: impl Into<String>) -> DeckError {
        DeckError::Invalid {
            file: self.file.to_owned(),
            location: locate(self.text, path),
            path: path.join("."),
            reason: reason.into(),
        }
    }

    /// Require a finite value satisfying `ok`, else an error saying `what`.
    fn check(&self, path: &[&str], v: f64, ok: impl Fn(f64) -> bool, what: &str) -> Result<f64, DeckError> {
        if !v.is_finite() {
            return Err(self.invalid(path, format!("value {v} is not finite")));
        }
        if !ok(v) {
            return Err(self.invalid(path, format!("value {v} {what}")));
        }
        Ok(v)
    }

    fn var(&self, path: &[&str], name: &str) -> Result<Var, DeckError> {
        name.parse::<Var>().map_err(|e| self.invalid(path, e.to_string()))
    }

    fn one_of<T>(
        &self,
        path: &[&str],
        a: Option<T>,
        a_key: &str,
        b: Option<T>,
        b_key: &str,
    ) -> Result<Option<(T, bool)>, DeckError> {
        match (a, b) {
            (Some(_), Some(_)) => Err(self.invalid(path, format!("give either `{a_key}` or `{b_key}`, not both"))),
            (Some(x), None) => Ok(Some((x, true))),
            (None, Some(x)) => Ok(Some((x, false))),
            (None, None) => Ok(None),
        }
    }
}

/// Resolve a parsed deck into a mission.
pub fn resolve(
    input: DeckInput,
    text: &str,
    file: &str,
    base_dir: Option<&std::path::Path>,
) -> Result<Mission, DeckError> {
    let cx = Ctx { text, file, base_dir };
    let epoch =
        crate::time::parse_epoch(&input.mission.epoch).map_err(|e| cx.invalid(&["mission", "epoch"], e.to_string()))?;
    let frame = match input.mission.frame.as_deref().unwrap_or("j2000") {
        "greenwich" => IntegrationFrame::Greenwich,
        "mean_of_1950" => IntegrationFrame::MeanOf1950,
        "j2000" => IntegrationFrame::J2000,
        other => {
            let s = suggest(other, ["greenwich", "mean_of_1950", "j2000"]);
            let hint = s.first().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
            return Err(cx.invalid(
                &["mission", "frame"],
                format!("unknown frame `{other}` (greenwich, mean_of_1950, j2000){hint}"),
            ));
        }
    };
    let mut body =
        resolve_body(&cx, input.mission.central_body.as_deref(), input.central_body.as_ref(), &epoch, frame)?;
    if body.id == Body::Earth && input.central_body.as_ref().and_then(|b| b.greenwich_angle_deg).is_none() {
        // θ0 from GMST at the epoch, carried into the integration frame (0 for greenwich).
        let frames = InertialFrames::new(B1950Realisation::Fk4);
        let rot = EarthRotation::from_gmst(&frames, frame, &epoch, 0.0, body.rotation.rate_rad_s).map_err(|e| {
            cx.invalid(
                &["mission", "epoch"],
                format!("cannot compute the Greenwich angle at the epoch ({e}); give central_body.greenwich_angle_deg"),
            )
        })?;
        body.rotation.theta0_rad = rot.theta0_rad;
    }
    let vehicle_names: Vec<String> = input.vehicle.keys().cloned().collect();
    if vehicle_names.is_empty() {
        return Err(cx.invalid(&["vehicle"], "the deck defines no vehicle"));
    }
    let engine_counts: Vec<usize> = input.vehicle.values().map(|v| v.engines.len()).collect();
    let phases = resolve_phases(&cx, &input.phase, &vehicle_names, &body, &engine_counts)?;
    let mut vehicles = Vec::with_capacity(vehicle_names.len());
    for (name, v) in &input.vehicle {
        vehicles.push(resolve_vehicle(&cx, name, v, &vehicle_names, &phases, &body)?);
    }
    check_six_dof(&cx, &phases, &vehicles)?;
    for v in &vehicles {
        if let InitialState::Restore(s) = &v.initial {
            if s.epoch != input.mission.epoch.trim() || s.frame != frame.name() {
                return Err(cx.invalid(
                    &["vehicle", &v.name, "initial", "restore", "file"],
                    format!(
                        "the snapshot was saved with epoch `{}` in frame {}, this deck has `{}` in {}",
                        s.epoch,
                        s.frame,
                        input.mission.epoch.trim(),
                        frame.name()
                    ),
                ));
            }
        }
    }
    for ph in phases.iter().filter(|ph| ph.ablation) {
        let v = &vehicles[ph.vehicle];
        if v.ablation.is_none() {
            let id = ph.id.to_string();
            return Err(cx.invalid(
                &["phase", &id, "ablation"],
                format!(
                    "phase {id} turns ablation on but vehicle `{}` has no [vehicle.{}.ablation] tables",
                    v.name, v.name
                ),
            ));
        }
    }
    let output = resolve_output(&cx, input.output.as_ref())?;
    let stations = resolve_stations(&cx, &input.station, &body)?;
    let iterate =
        input.iterate.as_ref().map(|it| iterate::resolve_iterate(&cx, it, &phases, &vehicle_names)).transpose()?;
    Ok(Mission {
        name: input.mission.name.clone(),
        epoch_text: input.mission.epoch.trim().to_owned(),
        epoch,
        frame,
        body,
        vehicles,
        phases,
        output,
        max_phase_changes: input.mission.max_phase_changes.unwrap_or(100_000),
        deck_text: String::new(),
        overrides: Vec::new(),
        commands: resolve_commands(&cx, &input.command)?,
        iterate,
        stations,
        spk_path: input.ephemeris.as_ref().and_then(|e| e.spk.as_ref()).map(|p| {
            let p = std::path::PathBuf::from(p);
            match base_dir {
                Some(dir) if p.is_relative() && !p.exists() => dir.join(p),
                _ => p,
            }
        }),
    })
}

/// `[station.NAME]` tables → stations on `body`: latitude in [−90, 90]°, longitude in
/// [−360, 360]°, height −500 m to 10 km, minimum elevation in [−90, 90]°.
fn resolve_stations(
    cx: &Ctx,
    input: &std::collections::BTreeMap<String, crate::deck::schema::StationInput>,
    body: &crate::body::CentralBody,
) -> Result<Vec<crate::vars::radar::Station>, DeckError> {
    let mut out = Vec::with_capacity(input.len());
    for (name, s) in input {
        let path = |k: &'static str| ["station", name.as_str(), k];
        let lat = cx.check(&path("lat_deg"), s.lat_deg, |x| (-90.0..=90.0).contains(&x), "is outside [−90, 90] deg")?;
        let lon =
            cx.check(&path("lon_deg"), s.lon_deg, |x| (-360.0..=360.0).contains(&x), "is outside [−360, 360] deg")?;
        let alt = cx.check(
            &path("alt_m"),
            s.alt_m.unwrap_or(0.0),
            |x| (-500.0..=10_000.0).contains(&x),
            "is not a plausible station height (−500 m to 10 km)",
        )?;
        let min_el = cx.check(
            &path("min_elevation_deg"),
            s.min_elevation_deg.unwrap_or(0.0),
            |x| (-90.0..=90.0).contains(&x),
            "is outside [−90, 90] deg",
        )?;
        let geodetic =
            crate::frame::geodetic::Geodetic { lat_rad: lat.to_radians(), lon_rad: lon.to_radians(), alt_m: alt };
        out.push(crate::vars::radar::Station::new(name, geodetic, min_el.to_radians(), body));
    }
    Ok(out)
}

fn resolve_body(
    cx: &Ctx,
    name: Option<&str>,
    b: Option<&CentralBodyInput>,
    epoch: &hifitime::Epoch,
    frame: IntegrationFrame,
) -> Result<CentralBody, DeckError> {
    let at = ["mission", "central_body"];
    let id = Body::from_name(name.unwrap_or("earth")).map_err(|e| cx.invalid(&at, e.to_string()))?;
    let mut body = if id == Body::Earth {
        CentralBody::earth_wgs84()
    } else {
        let mut frames = InertialFrames::new(B1950Realisation::Fk4);
        if frame == IntegrationFrame::Greenwich {
            frames =
                frames.with_greenwich_at(epoch, 0.0).map_err(|e| cx.invalid(&["mission", "frame"], e.to_string()))?;
        }
        let to_j2000 = frames
            .rotation(frame, IntegrationFrame::J2000)
            .map_err(|e| cx.invalid(&["mission", "frame"], e.to_string()))?;
        CentralBody::solar_system(id, crate::time::tdb_s_past_j2000(epoch), to_j2000.matrix())
            .map_err(|e| cx.invalid(&at, e.to_string()))?
    };
    let Some(b) = b else { return Ok(body) };
    if id == Body::Moon {
        for (key, given) in [
            ("rotation_rate_rad_s", b.rotation_rate_rad_s.is_some()),
            ("greenwich_angle_deg", b.greenwich_angle_deg.is_some()),
        ] {
            if given {
                return Err(cx.invalid(
                    &["central_body", key],
                    format!("`{key}` does not apply to the moon: it rotates by the IAU 2009 model with librations"),
                ));
            }
        }
    }
    let p = |k: &'static str| ["central_body", k];
    if let Some((mu, si)) = cx.one_of(&["central_body"], b.mu_m3_s2, "mu_m3_s2", b.mu_km3_s2, "mu_km3_s2")? {
        let key = if si { "mu_m3_s2" } else { "mu_km3_s2" };
        let mu = cx.check(&p(key), mu, |x| x > 0.0, "must be positive")?;
        body.mu_m3_s2 = if si { mu } else { mu * 1e9 };
    }
    if let Some((r, si)) = cx.one_of(
        &["central_body"],
        b.equatorial_radius_m,
        "equatorial_radius_m",
        b.equatorial_radius_km,
        "equatorial_radius_km",
    )? {
        let key = if si { "equatorial_radius_m" } else { "equatorial_radius_km" };
        let r = cx.check(&p(key), r, |x| x > 0.0, "must be positive")?;
        body.ellipsoid.a_m = if si { r } else { r * 1e3 };
    }
    if let Some((f, direct)) =
        cx.one_of(&["central_body"], b.flattening, "flattening", b.inverse_flattening, "inverse_flattening")?
    {
        body.ellipsoid = if direct {
            let f = cx.check(&p("flattening"), f, |x| (0.0..1.0).contains(&x), "must be in [0, 1)")?;
            Ellipsoid { flattening: f, ..body.ellipsoid }
        } else {
            let inv =
                cx.check(&p("inverse_flattening"), f, |x| x > 1.0 || x == 0.0, "must be > 1 (or 0 for a sphere)")?;
            Ellipsoid { flattening: if inv == 0.0 { 0.0 } else { 1.0 / inv }, ..body.ellipsoid }
        };
    }
    if let Some(w) = b.rotation_rate_rad_s {
        body.rotation.rate_rad_s = cx.check(
            &p("rotation_rate_rad_s"),
            w,
            |x| x.abs() < 1e-2,
            "is not a plausible rotation rate (|ω| < 0.01 rad/s)",
        )?;
    }
    if let Some(g) = b.greenwich_angle_deg {
        body.rotation.theta0_rad = cx.check(&p("greenwich_angle_deg"), g, |_| true, "")?.to_radians();
    }
    Ok(body)
}

fn resolve_output(cx: &Ctx, o: Option<&OutputInput>) -> Result<OutputConfig, DeckError> {
    let mut print = STANDARD_PRINT.to_vec();
    let mut csv_extra = Vec::new();
    if let Some(o) = o {
        if let Some(list) = &o.print {
            print = match list.as_str() {
                "standard" => STANDARD_PRINT.to_vec(),
                "orbital" => ORBITAL_PRINT.to_vec(),
                other => {
                    return Err(
                        cx.invalid(&["output", "print"], format!("unknown print list `{other}` (standard, orbital)"))
                    )
                }
            };
        }
        if let Some(vars) = &o.print_vars {
            print = vars
                .iter()
                .enumerate()
                .map(|(i, n)| cx.var(&["output", "print_vars", &i.to_string()], n))
                .collect::<Result<_, _>>()?;
        }
        if let Some(vars) = &o.append {
            for (i, n) in vars.iter().enumerate() {
                let v = cx.var(&["output", "append", &i.to_string()], n)?;
                if !print.contains(&v) {
                    print.push(v);
                }
            }
        }
        if let Some(vars) = &o.csv {
            csv_extra = vars
                .iter()
                .enumerate()
                .map(|(i, n)| cx.var(&["output", "csv", &i.to_string()], n))
                .collect::<Result<_, _>>()?;
        }
    }
    Ok(OutputConfig { print, csv_extra })
}

fn per_engine<T: Clone>(cx: &Ctx, path: &[&str], v: &PerEngine<T>, n: usize) -> Result<Vec<T>, DeckError> {
    match v {
        PerEngine::All(x) => Ok(vec![x.clone(); n]),
        PerEngine::Each(xs) if xs.len() == n => Ok(xs.clone()),
        PerEngine::Each(xs) => {
            Err(cx.invalid(path, format!("{} values given for a vehicle with {n} engines", xs.len())))
        }
    }
}

/// A number or a table of symbol-table variables.
fn quantity(cx: &Ctx, path: &[&str], q: &QuantityInput) -> Result<crate::vehicle::Quantity, DeckError> {
    match q {
        QuantityInput::Number(x) => Ok(crate::vehicle::Quantity::Constant(cx.check(path, *x, |_| true, "")?)),
        QuantityInput::Table(spec) => {
            let table = crate::table::Table::from_spec(spec).map_err(|e| cx.invalid(path, e.to_string()))?;
            let args = spec
                .args
                .iter()
                .map(|a| a.parse::<Var>().map_err(|e| cx.invalid(path, format!("table argument: {e}"))))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(crate::vehicle::Quantity::Table { table, args })
        }
    }
}
