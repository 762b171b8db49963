//! Deck input → validated `Mission`: units to SI, defaults, superseding, name resolution and
//! physical checks.

use super::locate::locate;
use super::schema::*;
use super::{DeckError, Location};

mod iterate;
mod rigid_body;
use crate::body::{CentralBody, Ellipsoid};
use crate::env::ephemeris::Body;
use crate::env::gravity::{GravityField, MoonTriaxial, ZonalSet};
use crate::frame::{B1950Realisation, EarthRotation, InertialFrames};
use crate::integrate::{Method, StepControl};
use crate::mission::{InitialState, IntegrationFrame, Mission, OutputConfig, Vehicle};
use crate::phase::{
    AltitudeTable, AtmosphereConfig, AtmosphereTables, Criterion, CrossOp, ForceConfig, GravityConfig, MassChange,
    Phase, Repeat, SrpConfig, WindConfig,
};
use crate::vars::elements::Elements;
use crate::vars::{suggest, Var};
use nalgebra::Vector3;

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
    let cx = Ctx { text, file };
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
        spk_path: input.ephemeris.as_ref().and_then(|e| e.spk.as_ref()).map(|p| {
            let p = std::path::PathBuf::from(p);
            match base_dir {
                Some(dir) if p.is_relative() && !p.exists() => dir.join(p),
                _ => p,
            }
        }),
    })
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

fn resolve_vehicle(
    cx: &Ctx,
    name: &str,
    v: &VehicleInput,
    names: &[String],
    phases: &[Phase],
    body: &CentralBody,
) -> Result<Vehicle, DeckError> {
    let p = |k: &'static str| ["vehicle", name, k];
    let mass_kg = cx.check(&p("mass_kg"), v.mass_kg, |x| x > 0.0, "must be positive (kg)")?;
    let area_m2 = cx.check(&p("area_m2"), v.area_m2.unwrap_or(0.0), |x| x >= 0.0, "must not be negative (m²)")?;
    let cd = match &v.cd {
        None => crate::vehicle::Quantity::Constant(2.2),
        Some(QuantityInput::Number(x)) => {
            crate::vehicle::Quantity::Constant(cx.check(&p("cd"), *x, |x| x >= 0.0, "must not be negative")?)
        }
        Some(q) => quantity(cx, &p("cd"), q)?,
    };
    let index = names.iter().position(|n| n == name).expect("name comes from the same map");
    let own: Vec<u32> = phases.iter().filter(|ph| ph.vehicle == index).map(|ph| ph.id).collect();
    let first_phase = match v.first_phase {
        Some(id) if own.contains(&id) => id,
        Some(id) => {
            return Err(cx.invalid(
                &p("first_phase"),
                format!("phase {id} is not a phase of vehicle `{name}` (its phases: {own:?})"),
            ))
        }
        None => *own.first().ok_or_else(|| cx.invalid(&["vehicle", name], format!("vehicle `{name}` has no phase")))?,
    };
    let initial = resolve_initial(cx, name, &v.initial, names, phases, body)?;
    let propellant_kg = cx.check(
        &p("propellant_kg"),
        v.propellant_kg.unwrap_or(0.0),
        |x| x >= 0.0 && x < mass_kg,
        "must be in [0, mass_kg)",
    )?;
    let engines = resolve_engines(cx, name, v)?;
    let rigid_body = v
        .rigid_body
        .as_ref()
        .map(|r| rigid_body::resolve_rigid_body(cx, name, r, mass_kg, propellant_kg))
        .transpose()?;
    let oq = |k: &'static str, q: &Option<QuantityInput>| q.as_ref().map(|q| quantity(cx, &p(k), q)).transpose();
    let aero = crate::vehicle::Aero {
        cn: oq("cn", &v.cn)?,
        cy: oq("cy", &v.cy)?,
        cg_x_m: oq("cg_x_m", &v.cg_x_m)?,
        cg_offset_pitch_m: oq("cg_offset_pitch_m", &v.cg_offset_pitch_m)?,
        cg_offset_yaw_m: oq("cg_offset_yaw_m", &v.cg_offset_yaw_m)?,
        cp_pitch_x_m: oq("cp_pitch_x_m", &v.cp_pitch_x_m)?,
        cp_yaw_x_m: oq("cp_yaw_x_m", &v.cp_yaw_x_m)?,
    };
    if aero.has_forces() && area_m2 == 0.0 {
        return Err(cx.invalid(&p("area_m2"), "normal- or side-force coefficients need a positive reference area"));
    }
    let ablation = match &v.ablation {
        None => None,
        Some(a) => {
            let ap = |k: &'static str| ["vehicle", name, "ablation", k];
            in_range(cx, &ap("mass_rate_kg_s"), &a.mass_rate_kg_s, 0.0, f64::INFINITY, "a mass-loss rate (kg/s)")?;
            if let Some(loss) = &a.area_loss_m2 {
                in_range(cx, &ap("area_loss_m2"), loss, 0.0, area_m2, "an area loss (m², at most the reference area)")?;
            }
            Some(crate::vehicle::Ablation {
                mass_rate_kg_s: quantity(cx, &ap("mass_rate_kg_s"), &a.mass_rate_kg_s)?,
                area_loss_m2: a.area_loss_m2.as_ref().map(|q| quantity(cx, &ap("area_loss_m2"), q)).transpose()?,
            })
        }
    };
    Ok(Vehicle {
        name: name.to_owned(),
        mass_kg,
        area_m2,
        cd,
        initial,
        first_phase,
        propellant_kg,
        engines,
        rigid_body,
        aero,
        ablation,
    })
}

/// Require a number, or every tabulated value, to lie in `[lo, hi]`.
fn in_range(cx: &Ctx, path: &[&str], q: &QuantityInput, lo: f64, hi: f64, what: &str) -> Result<(), DeckError> {
    fn collect(v: &crate::table::Values, out: &mut Vec<f64>) {
        match v {
            crate::table::Values::Flat(x) => out.extend_from_slice(x),
            crate::table::Values::Nested(n) => n.iter().for_each(|v| collect(v, out)),
        }
    }
    let mut values = Vec::new();
    match q {
        QuantityInput::Number(x) => values.push(*x),
        QuantityInput::Table(spec) => collect(&spec.values, &mut values),
    }
    match values.into_iter().find(|x| !(lo..=hi).contains(x)) {
        Some(bad) => Err(cx.invalid(path, format!("value {bad} is outside [{lo}, {hi}] for {what}"))),
        None => Ok(()),
    }
}

fn deg(cx: &Ctx, path: &[&str], v: f64, lo: f64, hi: f64) -> Result<f64, DeckError> {
    Ok(cx.check(path, v, |x| (lo..=hi).contains(&x), &format!("is outside [{lo}, {hi}] deg"))?.to_radians())
}

fn resolve_initial(
    cx: &Ctx,
    name: &str,
    init: &InitialInput,
    names: &[String],
    phases: &[Phase],
    body: &CentralBody,
) -> Result<InitialState, DeckError> {
    let base = ["vehicle", name, "initial"];
    Ok(match init {
        InitialInput::Cartesian(c) => {
            let path = |k: &'static str| ["vehicle", name, "initial", "cartesian", k];
            let (r, r_si) = cx
                .one_of(&path("r_m"), c.r_m, "r_m", c.r_km, "r_km")?
                .ok_or_else(|| cx.invalid(&base, "cartesian initial state needs `r_m` or `r_km`"))?;
            let (v, v_si) = cx
                .one_of(&path("v_m_s"), c.v_m_s, "v_m_s", c.v_km_s, "v_km_s")?
                .ok_or_else(|| cx.invalid(&base, "cartesian initial state needs `v_m_s` or `v_km_s`"))?;
            let r = Vector3::from(r) * if r_si { 1.0 } else { 1e3 };
            let v = Vector3::from(v) * if v_si { 1.0 } else { 1e3 };
            if !r.iter().chain(v.iter()).all(|x| x.is_finite()) {
                return Err(cx.invalid(&base, "position and velocity must be finite"));
            }
            if r.norm() < 1.0 {
                return Err(
                    cx.invalid(&path(if r_si { "r_m" } else { "r_km" }), "position is at the centre of the body")
                );
            }
            InitialState::Cartesian { r_m: r, v_m_s: v }
        }
        InitialInput::Keplerian(k) => {
            let path = |key: &'static str| ["vehicle", name, "initial", "keplerian", key];
            let (a, si) = cx
                .one_of(&path("sma_km"), k.sma_m, "sma_m", k.sma_km, "sma_km")?
                .ok_or_else(|| cx.invalid(&base, "keplerian initial state needs `sma_km` or `sma_m`"))?;
            let a_key = if si { "sma_m" } else { "sma_km" };
            let sma_m = cx.check(&path(a_key), a, |x| x != 0.0, "must not be zero")? * if si { 1.0 } else { 1e3 };
            let ecc = cx.check(&path("ecc"), k.ecc, |x| x >= 0.0, "must not be negative")?;
            if ecc >= 1.0 && sma_m > 0.0 {
                return Err(cx.invalid(&path("ecc"), format!("eccentricity {ecc} ≥ 1 with a positive semi-major axis {sma_m} m is not a conic (an open orbit needs a < 0)")));
            }
            if ecc < 1.0 && sma_m < 0.0 {
                return Err(cx.invalid(
                    &path(a_key),
                    format!("negative semi-major axis {sma_m} m with eccentricity {ecc} < 1 is not a conic"),
                ));
            }
            if (ecc - 1.0).abs() < 1e-12 {
                return Err(cx.invalid(&path("ecc"), "parabolic orbits (e = 1) cannot be given by a semi-major axis"));
            }
            let periapsis = sma_m * (1.0 - ecc);
            if periapsis <= 0.0 {
                return Err(cx.invalid(&path(a_key), format!("periapsis radius {periapsis} m is not positive")));
            }
            let el = Elements {
                sma_m,
                ecc,
                inc_rad: deg(cx, &path("inc_deg"), k.inc_deg, 0.0, 180.0)?,
                raan_rad: deg(cx, &path("raan_deg"), k.raan_deg, -360.0, 360.0)?,
                argp_rad: deg(cx, &path("argp_deg"), k.argp_deg, -360.0, 360.0)?,
                ta_rad: deg(cx, &path("ta_deg"), k.ta_deg, -360.0, 360.0)?,
            };
            if ecc > 1.0 {
                let limit = (-1.0 / ecc).acos();
                let nu = el.ta_rad.sin().atan2(el.ta_rad.cos());
                if nu.abs() >= limit {
                    return Err(cx.invalid(
                        &path("ta_deg"),
                        format!(
                            "true anomaly {} deg is beyond the asymptote ±{:.6} deg of this hyperbola",
                            k.ta_deg,
                            limit.to_degrees()
                        ),
                    ));
                }
            }
            let _ = body;
            InitialState::Keplerian(el)
        }
        InitialInput::Geodetic(g) => {
            let path = |key: &'static str| ["vehicle", name, "initial", "geodetic", key];
            InitialState::Geodetic {
                lat_rad: deg(cx, &path("lat_deg"), g.lat_deg, -90.0, 90.0)?,
                lon_rad: deg(cx, &path("lon_deg"), g.lon_deg, -360.0, 360.0)?,
                alt_m: cx.check(
                    &path("alt_m"),
                    g.alt_m,
                    |x| x > -body.ellipsoid.b_m() * 0.5,
                    "is below half the polar radius",
                )?,
                speed_m_s: cx.check(&path("speed_m_s"), g.speed_m_s, |x| x >= 0.0, "must not be negative")?,
                fpa_rad: deg(cx, &path("fpa_deg"), g.fpa_deg, -90.0, 90.0)?,
                az_rad: deg(cx, &path("az_deg"), g.az_deg, -360.0, 360.0)?,
                inertial: g.inertial,
            }
        }
        InitialInput::Pad(p) => {
            let path = |key: &'static str| ["vehicle", name, "initial", "pad", key];
            InitialState::Pad {
                lat_rad: deg(cx, &path("lat_deg"), p.lat_deg, -90.0, 90.0)?,
                lon_rad: deg(cx, &path("lon_deg"), p.lon_deg, -360.0, 360.0)?,
                alt_m: cx.check(
                    &path("alt_m"),
                    p.alt_m,
                    |x| (-500.0..=10_000.0).contains(&x),
                    "is not a plausible pad altitude (−500 m to 10 km)",
                )?,
                azimuth_rad: deg(cx, &path("azimuth_deg"), p.azimuth_deg, -360.0, 360.0)?,
            }
        }
        InitialInput::FromVehicle(f) => {
            let path = |key: &'static str| ["vehicle", name, "initial", "from_vehicle", key];
            let parent = names.iter().position(|n| *n == f.vehicle).ok_or_else(|| {
                let s = suggest(&f.vehicle, names.iter().map(String::as_str));
                let hint = s.first().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
                cx.invalid(&path("vehicle"), format!("unknown vehicle `{}`{hint}", f.vehicle))
            })?;
            if names[parent] == name {
                return Err(cx.invalid(&path("vehicle"), "a vehicle cannot separate from itself"));
            }
            if !phases.iter().any(|p| p.id == f.phase && p.vehicle == parent) {
                return Err(
                    cx.invalid(&path("phase"), format!("phase {} is not a phase of vehicle `{}`", f.phase, f.vehicle))
                );
            }
            InitialState::FromVehicle { vehicle: parent, phase: f.phase }
        }
    })
}

/// Built-in defaults a vehicle's first phase starts from.
fn default_phase(vehicle: usize, engines: usize, body: &CentralBody) -> Phase {
    let earth = body.id == Body::Earth;
    Phase {
        id: 0,
        vehicle,
        method: Method::Rkf78,
        step: StepControl::Variable {
            initial_step_s: 10.0,
            min_step_s: 1e-6,
            max_step_s: 3_600.0,
            rel_tol: 1e-12,
            abs_tol: 1e-6,
        },
        print_interval_s: None,
        criteria: Vec::new(),
        criteria_text: Vec::new(),
        mass_change: None,
        set_propellant_kg: None,
        next: None,
        forces: ForceConfig {
            // About any other body: a point mass, no drag, no atmosphere unless the deck sets them.
            gravity: if earth {
                GravityConfig::Zonal { j: ZonalSet::Egm96.constants().2, r_ref_m: ZonalSet::Egm96.constants().1 }
            } else {
                GravityConfig::Point
            },
            drag: earth,
            corotating_atmosphere: true,
            atmosphere: AtmosphereConfig {
                model: if earth { "exponential" } else { "none" }.into(),
                rho0_kg_m3: 1.225,
                scale_height_m: 8_500.0,
                ref_alt_m: 0.0,
                tables: AtmosphereTables::default(),
            },
            wind: WindConfig::None,
            third_bodies: Vec::new(),
            srp: None,
        },
        event_tol_s: 1e-9,
        max_check_interval_s: 60.0,
        repeat: None,
        propulsion: crate::phase::PropulsionConfig { engines_on: vec![false; engines], throttle: vec![1.0; engines] },
        steering: crate::steering::Steering::LaunchVertical,
        steering_text: "launch_vertical".into(),
        guidance: None,
        six_dof: false,
        attitude_init: None,
        ablation: false,
    }
}

fn resolve_phases(
    cx: &Ctx,
    inputs: &std::collections::BTreeMap<String, PhaseInput>,
    vehicles: &[String],
    body: &CentralBody,
    engine_counts: &[usize],
) -> Result<Vec<Phase>, DeckError> {
    let mut ids: Vec<(u32, &str, &PhaseInput)> = Vec::with_capacity(inputs.len());
    for (key, p) in inputs {
        let id: u32 = key
            .parse()
            .map_err(|_| cx.invalid(&["phase", key], format!("phase id `{key}` is not a non-negative integer")))?;
        ids.push((id, key, p));
    }
    ids.sort_by_key(|x| x.0);
    if ids.is_empty() {
        return Err(cx.invalid(&["phase"], "the deck defines no phase"));
    }
    let mut last_of_vehicle: Vec<Option<Phase>> = vec![None; vehicles.len()];
    let mut last_vehicle: Option<usize> = None;
    let mut out: Vec<Phase> = Vec::with_capacity(ids.len());
    for &(id, key, p) in &ids {
        let path = |k: &'static str| ["phase", key, k];
        let vehicle = match &p.vehicle {
            Some(name) => vehicles.iter().position(|v| v == name).ok_or_else(|| {
                let s = suggest(name, vehicles.iter().map(String::as_str));
                let hint = s.first().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
                cx.invalid(&path("vehicle"), format!("unknown vehicle `{name}`{hint}"))
            })?,
            None if vehicles.len() == 1 => 0,
            None => last_vehicle.ok_or_else(|| {
                cx.invalid(&["phase", key], "the first phase must name its `vehicle` when the deck has several")
            })?,
        };
        last_vehicle = Some(vehicle);
        let mut ph =
            last_of_vehicle[vehicle].clone().unwrap_or_else(|| default_phase(vehicle, engine_counts[vehicle], body));
        ph.id = id;
        ph.mass_change = None;
        ph.set_propellant_kg = None;
        ph.next = None;
        ph.repeat = None;
        ph.attitude_init = None;
        supersede(cx, key, p, &mut ph, body)?;
        if ph.criteria.is_empty() && !ph.propulsion.any_on() {
            return Err(cx.invalid(
                &["phase", key],
                "phase has no termination criterion (give `end = [...]` or `duration_s`; a powered phase also ends at burn-out)",
            ));
        }
        ph.next = p.next;
        if let Some(r) = &p.repeat {
            if r.count == 0 {
                return Err(cx.invalid(&path("repeat"), "repeat count must be at least 1"));
            }
            let through = r.through.unwrap_or(id);
            if through < id {
                return Err(cx.invalid(
                    &path("repeat"),
                    format!("repeat series must end at or after phase {id}, not at {through}"),
                ));
            }
            ph.repeat = Some(Repeat { count: r.count, through });
        }
        last_of_vehicle[vehicle] = Some(ph.clone());
        out.push(ph);
    }
    // Default `next`: the next higher id of the same vehicle. Validate explicit ones.
    for i in 0..out.len() {
        let key = out[i].id.to_string();
        if let Some(n) = out[i].next {
            match out.iter().find(|q| q.id == n) {
                None => return Err(cx.invalid(&["phase", &key, "next"], format!("phase {n} does not exist"))),
                Some(q) if q.vehicle != out[i].vehicle => {
                    return Err(cx.invalid(&["phase", &key, "next"], format!("phase {n} belongs to another vehicle")))
                }
                _ => {}
            }
        } else {
            out[i].next = out[i + 1..].iter().find(|q| q.vehicle == out[i].vehicle).map(|q| q.id);
        }
        if let Some(r) = out[i].repeat {
            match out.iter().find(|q| q.id == r.through) {
                Some(q) if q.vehicle == out[i].vehicle => {}
                _ => {
                    return Err(cx.invalid(
                        &["phase", &key, "repeat"],
                        format!("repeat series end {} is not a phase of the same vehicle", r.through),
                    ))
                }
            }
        }
    }
    Ok(out)
}

/// A 6DOF phase needs its vehicle's rigid-body data and a first-order integrator.
fn check_six_dof(cx: &Ctx, phases: &[Phase], vehicles: &[Vehicle]) -> Result<(), DeckError> {
    for ph in phases.iter().filter(|p| p.six_dof) {
        let key = ph.id.to_string();
        let v = &vehicles[ph.vehicle];
        if v.rigid_body.is_none() {
            return Err(cx.invalid(
                &["phase", &key, "dof"],
                format!("a 6DOF phase needs [vehicle.{}.rigid_body] (inertia, initial attitude)", v.name),
            ));
        }
        if ph.method == Method::GaussJackson8 {
            return Err(cx.invalid(
                &["phase", &key, "integrator"],
                "gauss_jackson8 integrates second-order translational states only; a 6DOF phase needs a \
                 first-order method (rkf78, dopri5, rk_gill, am4, improved_euler)",
            ));
        }
    }
    Ok(())
}

fn supersede(cx: &Ctx, key: &str, p: &PhaseInput, ph: &mut Phase, body: &CentralBody) -> Result<(), DeckError> {
    let path = |k: &'static str| ["phase", key, k];
    let positive = |k: &'static str, v: f64| cx.check(&path(k), v, |x| x > 0.0, "must be positive");
    if let Some(d) = p.dof {
        ph.six_dof = match d {
            3 => false,
            6 => true,
            other => {
                return Err(cx.invalid(&path("dof"), format!("dof = {other}: use 3 (point mass) or 6 (rigid body)")))
            }
        };
    }
    if let Some(m) = &p.integrator {
        ph.method = m.parse::<Method>().map_err(|e| cx.invalid(&path("integrator"), e.to_string()))?;
    }
    let (mut h, mut variable, mut rel, mut abs, mut hmin, mut hmax) = match ph.step {
        StepControl::Fixed { step_s } => (step_s, false, 1e-12, 1e-6, 1e-6, 3_600.0),
        StepControl::Variable { initial_step_s, min_step_s, max_step_s, rel_tol, abs_tol } => {
            (initial_step_s, true, rel_tol, abs_tol, min_step_s, max_step_s)
        }
    };
    if let Some(v) = p.step_s {
        h = positive("step_s", v)?;
    }
    if let Some(v) = p.variable_step {
        variable = v;
    }
    if let Some(v) = p.rel_tol {
        rel = cx.check(&path("rel_tol"), v, |x| x > 0.0 && x < 1.0, "must be in (0, 1)")?;
    }
    if let Some(v) = p.abs_tol {
        abs = positive("abs_tol", v)?;
    }
    if let Some(v) = p.min_step_s {
        hmin = positive("min_step_s", v)?;
    }
    if let Some(v) = p.max_step_s {
        hmax = positive("max_step_s", v)?;
    }
    if variable && hmin > hmax {
        return Err(cx.invalid(&path("min_step_s"), format!("minimum step {hmin} s exceeds maximum step {hmax} s")));
    }
    ph.step = if variable {
        StepControl::Variable {
            initial_step_s: h.clamp(hmin, hmax),
            min_step_s: hmin,
            max_step_s: hmax,
            rel_tol: rel,
            abs_tol: abs,
        }
    } else {
        StepControl::Fixed { step_s: h }
    };
    if let Some(v) = p.print_interval_s {
        ph.print_interval_s = Some(positive("print_interval_s", v)?);
    }
    if let Some(v) = p.event_tol_s {
        ph.event_tol_s = cx.check(&path("event_tol_s"), v, |x| x > 0.0 && x <= 1.0, "must be in (0, 1] s")?;
    }
    if let Some(v) = p.max_check_interval_s {
        ph.max_check_interval_s = positive("max_check_interval_s", v)?;
    }
    if p.end.is_some() || p.duration_s.is_some() {
        let mut criteria = Vec::new();
        if let Some(d) = p.duration_s {
            let d = cx.check(&path("duration_s"), d, |x| x >= 0.0, "must not be negative")?;
            criteria.push(Criterion { var: Var::PhaseTimeS, op: CrossOp::Reach, value: d });
        }
        for (i, c) in p.end.iter().flatten().enumerate() {
            let idx = i.to_string();
            let var = cx.var(&["phase", key, "end", &idx], &c.var)?;
            let value = cx.check(&["phase", key, "end", &idx], c.value, |_| true, "")?;
            criteria.push(Criterion { var, op: c.op, value });
        }
        if criteria.len() > 4 {
            return Err(cx.invalid(
                &path("end"),
                format!("a phase takes at most 4 termination criteria, this one has {}", criteria.len()),
            ));
        }
        ph.criteria_text = criteria.iter().map(|c| c.to_string()).collect();
        ph.criteria = criteria;
    }
    match (p.set_mass_kg, p.jettison_kg) {
        (Some(_), Some(_)) => {
            return Err(cx.invalid(&path("jettison_kg"), "give either `set_mass_kg` or `jettison_kg`, not both"))
        }
        (Some(m), None) => ph.mass_change = Some(MassChange::SetKg(positive("set_mass_kg", m)?)),
        (None, Some(m)) => ph.mass_change = Some(MassChange::JettisonKg(positive("jettison_kg", m)?)),
        (None, None) => {}
    }
    if let Some(m) = p.set_propellant_kg {
        ph.set_propellant_kg = Some(cx.check(&path("set_propellant_kg"), m, |x| x >= 0.0, "must not be negative")?);
    }
    if let Some(g) = &p.gravity {
        ph.forces.gravity = resolve_gravity(cx, key, g, body)?;
    }
    if let Some(d) = p.drag {
        ph.forces.drag = d;
    }
    if let Some(c) = p.corotating_atmosphere {
        ph.forces.corotating_atmosphere = c;
    }
    if let Some(a) = &p.atmosphere {
        ph.forces.atmosphere = resolve_atmosphere(cx, key, a)?;
    }
    if let Some(w) = &p.wind {
        ph.forces.wind = resolve_wind(cx, key, w)?;
    }
    let n_engines = ph.propulsion.engines_on.len();
    if let Some(on) = &p.engines_on {
        ph.propulsion.engines_on = per_engine(cx, &path("engines_on"), on, n_engines)?;
    }
    if let Some(th) = &p.throttle {
        let th = per_engine(cx, &path("throttle"), th, n_engines)?;
        for t in &th {
            cx.check(&path("throttle"), *t, |x| (0.0..=1.0).contains(&x), "is outside [0, 1]")?;
        }
        ph.propulsion.throttle = th;
    }
    if let Some(g) = &p.guidance {
        ph.guidance = resolve_guidance(cx, key, g, n_engines)?;
    }
    if let Some(a) = p.ablation {
        ph.ablation = a;
    }
    if let Some(a) = &p.attitude_init {
        ph.attitude_init = Some(resolve_attitude_init(cx, key, a)?);
    }
    if let Some(st) = &p.steering {
        let (law, text) = resolve_steering(cx, key, st)?;
        ph.steering = law;
        ph.steering_text = text;
    }
    if let Some(bodies) = &p.third_bodies {
        let central = body;
        let mut out = Vec::with_capacity(bodies.len());
        for (i, b) in bodies.iter().enumerate() {
            let at = ["phase", key, "third_bodies", &i.to_string()].map(str::to_owned);
            let at: Vec<&str> = at.iter().map(String::as_str).collect();
            let body = Body::from_name(b).map_err(|e| cx.invalid(&at, e.to_string()))?;
            if body == central.id {
                return Err(cx.invalid(&at, format!("the central body ({body}) cannot also be a third body")));
            }
            if !out.contains(&body) {
                out.push(body);
            }
        }
        ph.forces.third_bodies = out;
    }
    if let Some(s) = &p.srp {
        let path = |k: &'static str| ["phase", key, "srp", k];
        let shadow = s.shadow.clone().unwrap_or_else(|| "conical".into());
        if !["none", "cylindrical", "conical"].contains(&shadow.as_str()) {
            return Err(
                cx.invalid(&path("shadow"), format!("unknown shadow model `{shadow}` (none, cylindrical, conical)"))
            );
        }
        ph.forces.srp = Some(SrpConfig {
            area_m2: cx.check(&path("area_m2"), s.area_m2, |x| x >= 0.0, "must not be negative")?,
            cr: cx.check(&path("cr"), s.cr.unwrap_or(1.3), |x| (0.0..=2.5).contains(&x), "is outside [0, 2.5]")?,
            shadow,
            poynting_robertson: s.poynting_robertson.unwrap_or(false),
        });
    }
    Ok(())
}

fn resolve_gravity(cx: &Ctx, key: &str, g: &GravityInput, body: &CentralBody) -> Result<GravityConfig, DeckError> {
    let path = |k: &'static str| ["phase", key, "gravity", k];
    let forbid = |name: &'static str, given: bool, model: &str| -> Result<(), DeckError> {
        if given {
            Err(cx.invalid(&path(name), format!("`{name}` does not apply to gravity model `{model}`")))
        } else {
            Ok(())
        }
    };
    match g.model.as_str() {
        "none" => Ok(GravityConfig::None),
        "point" => {
            for (n, given) in [
                ("set", g.set.is_some()),
                ("j2", g.j2.is_some()),
                ("field", g.field.is_some()),
                ("degree", g.degree.is_some()),
            ] {
                forbid(n, given, "point")?;
            }
            Ok(GravityConfig::Point)
        }
        "zonal" => {
            forbid("field", g.field.is_some(), "zonal")?;
            forbid("degree", g.degree.is_some(), "zonal")?;
            let any_j = g.j2.is_some() || g.j3.is_some() || g.j4.is_some();
            let earth = body.id == Body::Earth;
            if !earth && g.set.is_some() {
                return Err(cx.invalid(
                    &path("set"),
                    format!("the zonal sets (wgs84, egm96, jgm3) are earth fields; the central body is {}", body.id),
                ));
            }
            // The Moon's default is the DE421 J2 (J2M) at its reference radius; other bodies need j2.
            let moon = MoonTriaxial::de421();
            if !earth && !any_j && body.id != Body::Moon {
                return Err(cx.invalid(
                    &["phase", key, "gravity"],
                    format!(
                        "zonal gravity about {} needs `j2` (and `r_ref_m`, default its equatorial radius)",
                        body.id
                    ),
                ));
            }
            let set = match g.set.as_deref() {
                None if any_j || !earth => None,
                None => Some(ZonalSet::Egm96),
                Some(name) => Some(ZonalSet::from_name(name).map_err(|e| cx.invalid(&path("set"), e.to_string()))?),
            };
            let moon_default = body.id == Body::Moon && !any_j;
            let mut j = set.map_or(if moon_default { [-moon.c20(), 0.0, 0.0] } else { [0.0; 3] }, |s| s.constants().2);
            for (i, (name, v)) in [("j2", g.j2), ("j3", g.j3), ("j4", g.j4)].into_iter().enumerate() {
                if let Some(v) = v {
                    j[i] = cx.check(
                        &path(name),
                        v,
                        |x| x.abs() < 0.1,
                        "is not a plausible zonal coefficient (|J| < 0.1)",
                    )?;
                }
            }
            let r_ref_m = match (g.r_ref_m, set) {
                (Some(r), _) => cx.check(&path("r_ref_m"), r, |x| x > 0.0, "must be positive")?,
                (None, None) if moon_default => moon.reference_radius_m(),
                (None, None) => body.ellipsoid.a_m,
                (None, Some(s)) => s.constants().1,
            };
            Ok(GravityConfig::Zonal { j, r_ref_m })
        }
        "moon_triaxial" => {
            for (n, given) in [
                ("set", g.set.is_some()),
                ("j2", g.j2.is_some()),
                ("j3", g.j3.is_some()),
                ("j4", g.j4.is_some()),
                ("r_ref_m", g.r_ref_m.is_some()),
                ("field", g.field.is_some()),
                ("degree", g.degree.is_some()),
                ("order", g.order.is_some()),
            ] {
                forbid(n, given, "moon_triaxial")?;
            }
            if body.id != Body::Moon {
                return Err(cx.invalid(
                    &path("model"),
                    format!("gravity model `moon_triaxial` needs mission.central_body = \"moon\" (it is {})", body.id),
                ));
            }
            let m = MoonTriaxial::de421();
            Ok(GravityConfig::Triaxial { c20: m.c20(), c22: m.c22(), r_ref_m: m.reference_radius_m() })
        }
        "harmonics" => {
            for (n, given) in [
                ("set", g.set.is_some()),
                ("j2", g.j2.is_some()),
                ("j3", g.j3.is_some()),
                ("j4", g.j4.is_some()),
                ("r_ref_m", g.r_ref_m.is_some()),
            ] {
                forbid(n, given, "harmonics")?;
            }
            let field = g.field.clone().ok_or_else(|| {
                cx.invalid(
                    &["phase", key, "gravity"],
                    "harmonics gravity needs `field` (egm96, jgm3, eigen6s or a .gfc path)",
                )
            })?;
            let is_file = field.contains(['/', '\\']) || field.to_ascii_lowercase().ends_with(".gfc");
            if body.id != Body::Earth && !is_file {
                return Err(cx.invalid(
                    &path("field"),
                    format!("the embedded fields are earth fields; about {} give a .gfc file path", body.id),
                ));
            }
            let degree = g.degree.unwrap_or(12);
            let order = g.order.unwrap_or(degree);
            if order > degree {
                return Err(cx.invalid(&path("order"), format!("order {order} exceeds degree {degree}")));
            }
            Ok(GravityConfig::Harmonics { field, degree, order })
        }
        other => {
            let s = suggest(other, ["none", "point", "zonal", "harmonics", "moon_triaxial"]);
            let hint = s.first().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
            Err(cx.invalid(
                &path("model"),
                format!("unknown gravity model `{other}` (none, point, zonal, harmonics, moon_triaxial){hint}"),
            ))
        }
    }
}

fn resolve_atmosphere(cx: &Ctx, key: &str, a: &AtmosphereInput) -> Result<AtmosphereConfig, DeckError> {
    let path = |k: &'static str| ["phase", key, "atmosphere", k];
    const MODELS: [&str; 5] = ["exponential", "us1962", "us1976", "ardc1959", "none"];
    if !MODELS.contains(&a.model.as_str()) {
        let s = suggest(&a.model, MODELS);
        let hint = s.first().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
        return Err(
            cx.invalid(&path("model"), format!("unknown atmosphere model `{}` ({}){hint}", a.model, MODELS.join(", ")))
        );
    }
    if a.model != "exponential" && (a.rho0_kg_m3.is_some() || a.scale_height_m.is_some() || a.ref_alt_m.is_some()) {
        return Err(cx.invalid(
            &["phase", key, "atmosphere"],
            format!("rho0_kg_m3 / scale_height_m / ref_alt_m apply only to the exponential model, not `{}`", a.model),
        ));
    }
    let table =
        |name: &'static str, t: &Option<AltitudeTable>| altitude_table(cx, &["phase", key, "atmosphere", name], t);
    let tables = AtmosphereTables {
        temperature_k: table("temperature_k", &a.temperature_k)?,
        pressure_pa: table("pressure_pa", &a.pressure_pa)?,
        density_kg_m3: table("density_kg_m3", &a.density_kg_m3)?,
        speed_of_sound_m_s: table("speed_of_sound_m_s", &a.speed_of_sound_m_s)?,
    };
    Ok(AtmosphereConfig {
        tables,
        model: a.model.clone(),
        rho0_kg_m3: cx.check(
            &path("rho0_kg_m3"),
            a.rho0_kg_m3.unwrap_or(1.225),
            |x| x >= 0.0,
            "must not be negative",
        )?,
        scale_height_m: cx.check(
            &path("scale_height_m"),
            a.scale_height_m.unwrap_or(8_500.0),
            |x| x > 0.0,
            "must be positive",
        )?,
        ref_alt_m: cx.check(&path("ref_alt_m"), a.ref_alt_m.unwrap_or(0.0), |_| true, "")?,
    })
}

/// Check a table whose single argument must be geometric altitude `alt_m`.
fn altitude_table(cx: &Ctx, path: &[&str], t: &Option<AltitudeTable>) -> Result<Option<AltitudeTable>, DeckError> {
    let Some(spec) = t else { return Ok(None) };
    if spec.args.len() != 1 || spec.args[0] != "alt_m" {
        return Err(cx.invalid(
            path,
            format!("an altitude profile takes one argument, args = [\"alt_m\"], not {:?}", spec.args),
        ));
    }
    crate::table::Table::from_spec(spec).map_err(|e| cx.invalid(path, e.to_string()))?;
    Ok(Some(spec.clone()))
}

fn resolve_wind(cx: &Ctx, key: &str, w: &WindInput) -> Result<WindConfig, DeckError> {
    let path = |k: &'static str| ["phase", key, "wind", k];
    let tables = w.north_m_s.is_some() || w.east_m_s.is_some() || w.down_m_s.is_some();
    match (w.ned_m_s, tables) {
        (Some(_), true) => {
            Err(cx.invalid(&["phase", key, "wind"], "give either `ned_m_s` or component tables, not both"))
        }
        (Some(v), false) => {
            for c in v {
                cx.check(&path("ned_m_s"), c, |x| x.abs() < 500.0, "is not a plausible wind (|w| < 500 m/s)")?;
            }
            Ok(WindConfig::Constant(v))
        }
        (None, true) => Ok(WindConfig::Tables(Box::new(crate::phase::WindTables {
            north_m_s: altitude_table(cx, &path("north_m_s"), &w.north_m_s)?,
            east_m_s: altitude_table(cx, &path("east_m_s"), &w.east_m_s)?,
            down_m_s: altitude_table(cx, &path("down_m_s"), &w.down_m_s)?,
        }))),
        (None, false) => Ok(WindConfig::None),
    }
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

fn resolve_steering(cx: &Ctx, key: &str, st: &SteeringInput) -> Result<(crate::steering::Steering, String), DeckError> {
    use crate::steering::Steering;
    use crate::vehicle::Quantity;
    let path = |k: &'static str| ["phase", key, "steering", k];
    let q = |k: &'static str, v: &Option<QuantityInput>, default: f64| -> Result<Quantity, DeckError> {
        let Some(v) = v else { return Ok(Quantity::Constant(default)) };
        // The angle of attack follows from the attitude the law sets: it cannot be an argument.
        if let QuantityInput::Table(spec) = v {
            if let Some(a) =
                spec.args.iter().find(|a| ["alpha_deg", "alpha_pitch_deg", "alpha_yaw_deg"].contains(&a.as_str()))
            {
                return Err(cx.invalid(&path(k), format!("a steering table cannot take `{a}` as argument: the angle of attack follows from the attitude the law sets")));
            }
        }
        quantity(cx, &path(k), v)
    };
    const LAWS: [&str; 10] = [
        "launch_vertical",
        "pitch_program",
        "zero_lift",
        "inertial_velocity",
        "local_horizontal",
        "orbit_plane",
        "inertial_hold",
        "body_rates",
        "rate_tables",
        "fixed",
    ];
    let takes_roll = ["pitch_program", "local_horizontal", "orbit_plane"].contains(&st.law.as_str());
    if st.roll_deg.is_some() && !takes_roll {
        return Err(cx.invalid(
            &path("roll_deg"),
            format!("law `{}` takes no roll_deg (pitch_program, local_horizontal, orbit_plane do)", st.law),
        ));
    }
    let rate_keys = st.roll_rate_deg_s.is_some() || st.pitch_rate_deg_s.is_some() || st.yaw_rate_deg_s.is_some();
    if rate_keys && st.law != "rate_tables" {
        return Err(
            cx.invalid(&path("law"), format!("roll/pitch/yaw_rate_deg_s apply to law `rate_tables`, not `{}`", st.law))
        );
    }
    let law = match st.law.as_str() {
        "launch_vertical" => Steering::LaunchVertical,
        "pitch_program" => Steering::PitchProgram {
            pitch_deg: q("pitch_deg", &st.pitch_deg, 0.0)?,
            yaw_deg: q("yaw_deg", &st.yaw_deg, 0.0)?,
            roll_deg: q("roll_deg", &st.roll_deg, 0.0)?,
        },
        "orbit_plane" => Steering::OrbitPlane {
            pitch_deg: q("pitch_deg", &st.pitch_deg, 0.0)?,
            yaw_deg: q("yaw_deg", &st.yaw_deg, 0.0)?,
            roll_deg: q("roll_deg", &st.roll_deg, 0.0)?,
        },
        "rate_tables" => {
            if !rate_keys {
                return Err(cx.invalid(
                    &path("law"),
                    "rate_tables needs at least one of roll_rate_deg_s, pitch_rate_deg_s, yaw_rate_deg_s",
                ));
            }
            Steering::RateTables {
                rates_deg_s: Box::new([
                    q("roll_rate_deg_s", &st.roll_rate_deg_s, 0.0)?,
                    q("pitch_rate_deg_s", &st.pitch_rate_deg_s, 0.0)?,
                    q("yaw_rate_deg_s", &st.yaw_rate_deg_s, 0.0)?,
                ]),
            }
        }
        "zero_lift" => Steering::ZeroLift,
        "inertial_velocity" => Steering::InertialVelocity,
        "local_horizontal" => Steering::LocalHorizontal {
            pitch_deg: q("pitch_deg", &st.pitch_deg, 0.0)?,
            az_deg: q("az_deg", &st.az_deg, 90.0)?,
            roll_deg: q("roll_deg", &st.roll_deg, 0.0)?,
        },
        "inertial_hold" => Steering::InertialHold,
        "body_rates" => {
            let w =
                st.rates_deg_s.ok_or_else(|| cx.invalid(&path("law"), "body_rates needs `rates_deg_s = [p, q, r]`"))?;
            for x in w {
                cx.check(&path("rates_deg_s"), x, |v| v.abs() <= 360.0, "exceeds 360 deg/s")?;
            }
            Steering::BodyRates(Vector3::from(w).map(f64::to_radians))
        }
        "fixed" => {
            return Err(cx.invalid(&path("law"), "`fixed` attitudes come from guidance commands; for an instantaneous reorientation use pitch_program or local_horizontal with constant angles"));
        }
        other => {
            let s = suggest(other, LAWS);
            let hint = s.first().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
            return Err(cx.invalid(&path("law"), format!("unknown steering law `{other}` ({}){hint}", LAWS.join(", "))));
        }
    };
    Ok((law, st.law.clone()))
}

fn resolve_attitude_init(
    cx: &Ctx,
    key: &str,
    a: &AttitudeInitInput,
) -> Result<crate::steering::AttitudeInit, DeckError> {
    use crate::steering::AttitudeInit;
    let path = |k: &'static str| ["phase", key, "attitude_init", k];
    const ALIGN: [&str; 3] = ["launch_vertical", "inertial_velocity", "relative_velocity"];
    match (&a.align, &a.body_axes) {
        (Some(_), Some(_)) => {
            Err(cx.invalid(&["phase", key, "attitude_init"], "give either `align` or `body_axes`, not both"))
        }
        (None, None) => Err(cx.invalid(&["phase", key, "attitude_init"], "attitude_init needs `align` or `body_axes`")),
        (None, Some(rows)) => crate::steering::attitude_from_body_axes(rows)
            .map(AttitudeInit::BodyAxes)
            .map_err(|e| cx.invalid(&path("body_axes"), e.to_string())),
        (Some(name), None) => match name.as_str() {
            "launch_vertical" => Ok(AttitudeInit::LaunchVertical),
            "inertial_velocity" => Ok(AttitudeInit::InertialVelocity),
            "relative_velocity" => Ok(AttitudeInit::RelativeVelocity),
            other => {
                let s = suggest(other, ALIGN);
                let hint = s.first().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
                Err(cx.invalid(&path("align"), format!("unknown alignment `{other}` ({}){hint}", ALIGN.join(", "))))
            }
        },
    }
}

fn resolve_engines(cx: &Ctx, name: &str, v: &VehicleInput) -> Result<Vec<crate::vehicle::Engine>, DeckError> {
    let mut out = Vec::with_capacity(v.engines.len());
    for (i, e) in v.engines.iter().enumerate() {
        let idx = i.to_string();
        let path = ["vehicle", name, "engines", idx.as_str()];
        let given = [e.thrust_vac_n.is_some(), e.isp_vac_s.is_some(), e.mass_flow_kg_s.is_some()]
            .iter()
            .filter(|x| **x)
            .count();
        if given < 2 {
            return Err(cx.invalid(&path, format!("engine `{}` needs two of thrust_vac_n, isp_vac_s, mass_flow_kg_s to know its flow (it has {given})", e.name)));
        }
        let opt = |q: &Option<QuantityInput>| q.as_ref().map(|q| quantity(cx, &path, q)).transpose();
        let cant = e.cant_pitch_deg.is_some() || e.cant_yaw_deg.is_some();
        if cant && e.direction_body.is_some() {
            return Err(cx.invalid(&path, "give either direction_body or cant_pitch_deg / cant_yaw_deg, not both"));
        }
        let dir = if cant {
            let p = deg(cx, &path, e.cant_pitch_deg.unwrap_or(0.0), -90.0, 90.0)?;
            let y = deg(cx, &path, e.cant_yaw_deg.unwrap_or(0.0), -180.0, 180.0)?;
            crate::vehicle::cant_direction(p, y).into_inner()
        } else {
            Vector3::from(e.direction_body.unwrap_or([1.0, 0.0, 0.0]))
        };
        if dir.norm() <= 1e-9 || !dir.iter().all(|x| x.is_finite()) {
            return Err(cx.invalid(&path, "direction_body must be a non-zero finite vector"));
        }
        if !e.location_body_m.unwrap_or([0.0; 3]).iter().all(|x| x.is_finite()) {
            return Err(cx.invalid(&path, "location_body_m must be finite"));
        }
        out.push(crate::vehicle::Engine {
            name: e.name.clone(),
            thrust_vac_n: opt(&e.thrust_vac_n)?,
            isp_vac_s: opt(&e.isp_vac_s)?,
            mass_flow_kg_s: opt(&e.mass_flow_kg_s)?,
            exit_area_m2: cx.check(
                &path,
                e.exit_area_m2.unwrap_or(0.0),
                |x| x >= 0.0,
                "exit_area_m2 must not be negative",
            )?,
            direction_body: nalgebra::Unit::new_normalize(dir),
            location_body_m: Vector3::from(e.location_body_m.unwrap_or([0.0; 3])),
        });
    }
    Ok(out)
}

fn resolve_guidance(
    cx: &Ctx,
    key: &str,
    g: &GuidanceInput,
    engines: usize,
) -> Result<Option<crate::phase::GuidanceConfig>, DeckError> {
    use crate::cosim::{Command, TimeoutPolicy};
    let path = |k: &'static str| ["phase", key, "guidance", k];
    if g.enabled == Some(false) {
        return Ok(None);
    }
    let every_s = g.every_s.map(|x| cx.check(&path("every_s"), x, |x| x > 0.0, "must be positive")).transpose()?;
    let timeout_s = cx.check(&path("timeout_s"), g.timeout_s.unwrap_or(5.0), |x| x >= 0.0, "must not be negative")?;
    let name = g.on_timeout.clone().unwrap_or_else(|| "abort".into());
    let policy = match name.as_str() {
        "abort" => TimeoutPolicy::Abort,
        "hold" => TimeoutPolicy::Hold,
        "default" => {
            let throttle = g.default_throttle.clone().unwrap_or_default();
            let engine_on = g.default_engines_on.clone().unwrap_or_default();
            let cmd = Command { throttle, engine_on, ..Command::hold(0) };
            let cmd =
                cmd.validate(engines, |_| true).map_err(|e| cx.invalid(&path("default_throttle"), e.to_string()))?;
            TimeoutPolicy::Default(cmd)
        }
        other => {
            let s = suggest(other, ["abort", "hold", "default"]);
            let hint = s.first().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default();
            return Err(cx.invalid(
                &path("on_timeout"),
                format!("unknown timeout policy `{other}` (abort, hold, default){hint}"),
            ));
        }
    };
    let at_phase_start = g.at_phase_start.unwrap_or(true);
    if every_s.is_none() && !at_phase_start {
        return Err(cx.invalid(
            &["phase", key, "guidance"],
            "guidance with neither `every_s` nor `at_phase_start` never interrupts",
        ));
    }
    Ok(Some(crate::phase::GuidanceConfig { every_s, at_phase_start, timeout_s, policy, policy_name: name }))
}

fn resolve_commands(cx: &Ctx, cmds: &[CommandInput]) -> Result<Vec<crate::cosim::Command>, DeckError> {
    use crate::cosim::{AttitudeCommand, Command, PhaseRequest};
    let mut out: Vec<Command> = Vec::with_capacity(cmds.len());
    for (i, c) in cmds.iter().enumerate() {
        let idx = i.to_string();
        let path = ["command", idx.as_str()];
        if out.iter().any(|o| o.sequence == c.sequence) {
            return Err(cx.invalid(&path, format!("two commands for interrupt {}", c.sequence)));
        }
        let attitude = match (c.attitude_quat, c.body_rates_deg_s) {
            (Some(_), Some(_)) => return Err(cx.invalid(&path, "give attitude_quat or body_rates_deg_s, not both")),
            (Some([w, x, y, z]), None) => Command::from_raw_quaternion(w, x, y, z),
            (None, Some(r)) => AttitudeCommand::BodyRates(Vector3::from(r).map(f64::to_radians)),
            (None, None) => AttitudeCommand::Hold,
        };
        let phase_request = match (c.end_phase, c.jump_to_phase) {
            (Some(true), Some(_)) => return Err(cx.invalid(&path, "give end_phase or jump_to_phase, not both")),
            (_, Some(p)) => PhaseRequest::Jump(p),
            (Some(true), None) => PhaseRequest::EndPhase,
            _ => PhaseRequest::None,
        };
        let cmd = Command {
            sequence: c.sequence,
            attitude,
            throttle: c.throttle.clone(),
            engine_on: c.engines_on.clone(),
            phase_request,
        };
        // Engine counts and phase ids are checked when the command is applied, like a live one.
        let cmd = cmd.validate(usize::MAX, |_| true).map_err(|e| cx.invalid(&path, e.to_string()))?;
        out.push(cmd);
    }
    Ok(out)
}
