//! `[phase.ID]` → [`Phase`]: built-in defaults, superseding from the vehicle's previous phase,
//! force models, steering, guidance and offline commands, each checked.

use super::*;

/// Built-in defaults a vehicle's first phase starts from.
pub(super) fn default_phase(vehicle: usize, engines: usize, body: &CentralBody) -> Phase {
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
        special: None,
        propulsion: crate::phase::PropulsionConfig { engines_on: vec![false; engines], throttle: vec![1.0; engines] },
        steering: crate::steering::Steering::LaunchVertical,
        steering_text: "launch_vertical".into(),
        guidance: None,
        six_dof: false,
        variational: false,
        save: false,
        attitude_init: None,
        ablation: false,
        gravity_gradient_torque: false,
    }
}

/// The series a `special = { first, through }` input names (`through` defaults to `first`).
fn special_of(s: &crate::deck::schema::SpecialInput) -> Special {
    Special { first: s.first, through: s.through.unwrap_or(s.first) }
}

/// The special series blocks `first ..= through` the phases declare: each with `first ≤
/// through`, none containing its own declaring phase, no two overlapping.
fn special_series_blocks(cx: &Ctx, ids: &[(u32, &str, &PhaseInput)]) -> Result<Vec<Special>, DeckError> {
    let mut blocks: Vec<Special> = Vec::new();
    for &(id, key, p) in ids {
        let Some(s) = &p.special else { continue };
        let block = special_of(s);
        let path = ["phase", key, "special"];
        if block.through < block.first {
            return Err(
                cx.invalid(&path, format!("series end {} is before its first phase {}", block.through, block.first))
            );
        }
        if (block.first..=block.through).contains(&id) {
            return Err(cx.invalid(&path, format!("phase {id} cannot start a special series that contains it")));
        }
        let overlaps = |b: &Special| block.first <= b.through && b.first <= block.through && *b != block;
        if let Some(b) = blocks.iter().find(|b| overlaps(b)) {
            return Err(cx.invalid(
                &path,
                format!(
                    "special series {}..={} overlaps series {}..={}; series are disjoint blocks of phase ids",
                    block.first, block.through, b.first, b.through
                ),
            ));
        }
        if !blocks.contains(&block) {
            blocks.push(block);
        }
    }
    Ok(blocks)
}

pub(super) fn resolve_phases(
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
    let series = special_series_blocks(cx, &ids)?;
    let in_series = |id: u32| series.iter().find(|s| (s.first..=s.through).contains(&id)).copied();
    // Main phases supersede main phases; a series phase supersedes the phase before it by id.
    let mut last_of_vehicle: Vec<Option<Phase>> = vec![None; vehicles.len()];
    let mut last_any_of_vehicle: Vec<Option<Phase>> = vec![None; vehicles.len()];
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
        let base = if in_series(id).is_some() { &last_any_of_vehicle } else { &last_of_vehicle };
        let mut ph = base[vehicle].clone().unwrap_or_else(|| default_phase(vehicle, engine_counts[vehicle], body));
        ph.id = id;
        ph.mass_change = None;
        ph.set_propellant_kg = None;
        ph.next = None;
        ph.repeat = None;
        ph.special = None;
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
        ph.special = p.special.as_ref().map(special_of);
        if in_series(id).is_none() {
            last_of_vehicle[vehicle] = Some(ph.clone());
        }
        last_any_of_vehicle[vehicle] = Some(ph.clone());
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
            // Within a special series the next phase of the series (none after its last: the
            // state is restored there); outside, the next phase that is in no series.
            let (id, vehicle) = (out[i].id, out[i].vehicle);
            let block = in_series(id);
            out[i].next = match block {
                Some(s) if id == s.through => None,
                _ => out[i + 1..].iter().find(|q| q.vehicle == vehicle && in_series(q.id) == block).map(|q| q.id),
            };
        }
        if let Some(s) = out[i].special {
            let vehicle = out[i].vehicle;
            for end in [s.first, s.through] {
                match out.iter().find(|q| q.id == end) {
                    Some(q) if q.vehicle == vehicle => {}
                    _ => {
                        return Err(cx.invalid(
                            &["phase", &key, "special"],
                            format!("special series phase {end} is not a phase of the same vehicle"),
                        ))
                    }
                }
            }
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
pub(super) fn check_six_dof(cx: &Ctx, phases: &[Phase], vehicles: &[Vehicle]) -> Result<(), DeckError> {
    for ph in phases.iter().filter(|p| p.variational) {
        let key = ph.id.to_string();
        if ph.six_dof {
            return Err(
                cx.invalid(&["phase", &key, "variational"], "variational equations are for 3DOF phases (dof = 3)")
            );
        }
        if ph.method == Method::GaussJackson8 {
            return Err(cx.invalid(
                &["phase", &key, "integrator"],
                "gauss_jackson8 cannot carry the variational equations; use a first-order method (rkf78, dopri5, …)",
            ));
        }
    }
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

pub(super) fn supersede(
    cx: &Ctx,
    key: &str,
    p: &PhaseInput,
    ph: &mut Phase,
    body: &CentralBody,
) -> Result<(), DeckError> {
    let path = |k: &'static str| ["phase", key, k];
    let positive = |k: &'static str, v: f64| cx.check(&path(k), v, |x| x > 0.0, "must be positive");
    if let Some(v) = p.variational {
        ph.variational = v;
    }
    ph.save = p.save.unwrap_or(false);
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
    if let Some(g) = p.gravity_gradient_torque {
        ph.gravity_gradient_torque = g;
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

pub(super) fn resolve_gravity(
    cx: &Ctx,
    key: &str,
    g: &GravityInput,
    body: &CentralBody,
) -> Result<GravityConfig, DeckError> {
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

pub(super) fn resolve_atmosphere(cx: &Ctx, key: &str, a: &AtmosphereInput) -> Result<AtmosphereConfig, DeckError> {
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
pub(super) fn altitude_table(
    cx: &Ctx,
    path: &[&str],
    t: &Option<AltitudeTable>,
) -> Result<Option<AltitudeTable>, DeckError> {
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

pub(super) fn resolve_wind(cx: &Ctx, key: &str, w: &WindInput) -> Result<WindConfig, DeckError> {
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

pub(super) fn resolve_steering(
    cx: &Ctx,
    key: &str,
    st: &SteeringInput,
) -> Result<(crate::steering::Steering, String), DeckError> {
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

pub(super) fn resolve_attitude_init(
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

pub(super) fn resolve_guidance(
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

pub(super) fn resolve_commands(cx: &Ctx, cmds: &[CommandInput]) -> Result<Vec<crate::cosim::Command>, DeckError> {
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
