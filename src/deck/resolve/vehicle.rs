//! `[vehicle.NAME]` → [`Vehicle`]: mass, aerodynamics, engines, ablation, rigid body and the
//! initial state, each checked.

use super::*;

pub(super) fn resolve_vehicle(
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
pub(super) fn in_range(
    cx: &Ctx,
    path: &[&str],
    q: &QuantityInput,
    lo: f64,
    hi: f64,
    what: &str,
) -> Result<(), DeckError> {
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

pub(super) fn deg(cx: &Ctx, path: &[&str], v: f64, lo: f64, hi: f64) -> Result<f64, DeckError> {
    Ok(cx.check(path, v, |x| (lo..=hi).contains(&x), &format!("is outside [{lo}, {hi}] deg"))?.to_radians())
}

pub(super) fn resolve_initial(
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
        InitialInput::Restore(r) => {
            let path = ["vehicle", name, "initial", "restore", "file"];
            let file = std::path::PathBuf::from(&r.file);
            let file = match cx.base_dir {
                Some(dir) if file.is_relative() => dir.join(file),
                _ => file,
            };
            let snap = crate::mission::snapshot::Snapshot::read(&file).map_err(|e| cx.invalid(&path, e.to_string()))?;
            let state = snap.r_m.iter().chain(&snap.v_m_s).chain(&snap.attitude_wxyz).chain(&snap.omega_body_rad_s);
            if !(state.copied().all(f64::is_finite) && snap.t_s.is_finite() && snap.mass_kg > 0.0) {
                return Err(cx.invalid(&path, format!("{}: non-finite state or non-positive mass", file.display())));
            }
            if let Some(phi) = &snap.stm {
                if phi.len() != 36 || !phi.iter().all(|x| x.is_finite()) {
                    return Err(cx.invalid(
                        &path,
                        format!(
                            "{}: `stm` must be 36 finite numbers (6 × 6, row-major), got {}",
                            file.display(),
                            phi.len()
                        ),
                    ));
                }
            }
            InitialState::Restore(Box::new(snap))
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

pub(super) fn resolve_engines(
    cx: &Ctx,
    name: &str,
    v: &VehicleInput,
) -> Result<Vec<crate::vehicle::Engine>, DeckError> {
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
