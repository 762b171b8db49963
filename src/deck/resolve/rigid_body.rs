//! `[vehicle.NAME.rigid_body]` → [`RigidBodyConfig`]: inertia (constants or tables), c.g.,
//! aerodynamic moment coefficients, initial attitude and rates, each checked.

use super::{quantity, Ctx};
use crate::deck::schema::{AutopilotInput, QuantityInput, RigidBodyInput};
use crate::deck::DeckError;
use crate::dynamics::rigid_body::euler_321_from_quat;
use crate::dynamics::six_dof::autopilot::AutopilotConfig;
use crate::dynamics::six_dof::config::{
    AeroMoments, InertiaModel, InitialRotation, RatesRelativeTo, RigidBodyConfig, INERTIA_TABLE_ARGS,
};
use crate::vars::Var;
use crate::vehicle::Quantity;
use nalgebra::Vector3;

/// The 3-2-1 angles of a quaternion body → NED that must be a rotation: finite, unit norm
/// within 1e-9 (a hand-typed or truncated quaternion is an error, not silently normalised).
fn quat_to_euler(cx: &Ctx, path: &[&str], q: [f64; 4]) -> Result<[f64; 3], DeckError> {
    let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !norm.is_finite() || (norm - 1.0).abs() > 1e-9 {
        return Err(
            cx.invalid(path, format!("quaternion {q:?} is not a rotation: its norm is {norm}, not 1 (within 1e-9)"))
        );
    }
    let e = euler_321_from_quat(&q);
    Ok([e.yaw_rad, e.pitch_rad, e.roll_rad])
}

/// The autopilot of vehicle `name`: a positive bandwidth, a positive damping ratio, positive
/// moment limits.
fn resolve_autopilot(cx: &Ctx, name: &str, a: &AutopilotInput) -> Result<AutopilotConfig, DeckError> {
    let path = |k: &'static str| ["vehicle", name, "rigid_body", "autopilot", k];
    let bandwidth_rad_s =
        cx.check(&path("bandwidth_rad_s"), a.bandwidth_rad_s, |x| x > 0.0, "must be positive (rad/s)")?;
    let damping = cx.check(&path("damping"), a.damping.unwrap_or(0.7), |x| x > 0.0, "must be positive")?;
    let max_moment_body_nm = match a.max_moment_nm {
        None => None,
        Some(m) => {
            for x in m {
                cx.check(&path("max_moment_nm"), x, |x| x > 0.0, "each axis limit must be positive (N·m)")?;
            }
            Some(Vector3::from(m))
        }
    };
    Ok(AutopilotConfig { bandwidth_rad_s, damping, max_moment_body_nm })
}

/// Resolve and validate the rigid-body data of vehicle `name` (initial mass `mass_kg`,
/// propellant `propellant_kg`).
pub(super) fn resolve_rigid_body(
    cx: &Ctx,
    name: &str,
    r: &RigidBodyInput,
    mass_kg: f64,
    propellant_kg: f64,
) -> Result<RigidBodyConfig, DeckError> {
    let path = |k: &'static str| ["vehicle", name, "rigid_body", k];
    let inertia_part = |k: &'static str, q: Option<&QuantityInput>| -> Result<Quantity, DeckError> {
        let Some(q) = q else { return Ok(Quantity::Constant(0.0)) };
        let out = quantity(cx, &path(k), q)?;
        if let Quantity::Table { args, .. } = &out {
            if let Some(bad) = args.iter().find(|a| !INERTIA_TABLE_ARGS.contains(a)) {
                let allowed: Vec<&str> = INERTIA_TABLE_ARGS.iter().map(|v| v.name()).collect();
                return Err(cx.invalid(
                    &path(k),
                    format!("inertia tables may depend on {} only, not `{}`", allowed.join(", "), bad.name()),
                ));
            }
        }
        Ok(out)
    };
    let inertia = InertiaModel {
        components: [
            inertia_part("ixx_kg_m2", Some(&r.ixx_kg_m2))?,
            inertia_part("iyy_kg_m2", Some(&r.iyy_kg_m2))?,
            inertia_part("izz_kg_m2", Some(&r.izz_kg_m2))?,
            inertia_part("ixy_kg_m2", r.ixy_kg_m2.as_ref())?,
            inertia_part("ixz_kg_m2", r.ixz_kg_m2.as_ref())?,
            inertia_part("iyz_kg_m2", r.iyz_kg_m2.as_ref())?,
        ],
    };
    let vec3 = |k: &'static str, v: Option<[f64; 3]>| -> Result<Vector3<f64>, DeckError> {
        let v = v.unwrap_or([0.0; 3]);
        for x in v {
            cx.check(&path(k), x, |_| true, "")?;
        }
        Ok(Vector3::from(v))
    };
    if r.euler_ned_deg.is_some() && r.quat_ned.is_some() {
        return Err(cx.invalid(&path("quat_ned"), "give either `euler_ned_deg` or `quat_ned`, not both"));
    }
    let euler_ned_rad = match r.euler_ned_deg {
        None => r.quat_ned.map(|q| quat_to_euler(cx, &path("quat_ned"), q)).transpose()?,
        Some([yaw, pitch, roll]) => {
            let k = path("euler_ned_deg");
            let yaw = cx.check(&k, yaw, |x| (-360.0..=360.0).contains(&x), "yaw is outside [−360, 360] deg")?;
            let pitch = cx.check(&k, pitch, |x| (-90.0..=90.0).contains(&x), "pitch is outside [−90, 90] deg")?;
            let roll = cx.check(&k, roll, |x| (-360.0..=360.0).contains(&x), "roll is outside [−360, 360] deg")?;
            Some([yaw.to_radians(), pitch.to_radians(), roll.to_radians()])
        }
    };
    let rates = vec3("rates_deg_s", r.rates_deg_s)?.map(f64::to_radians);
    let rates_relative_to = match r.rates_relative_to.as_deref() {
        None | Some("inertial") => RatesRelativeTo::Inertial,
        Some("earth") | Some("body") => RatesRelativeTo::Earth,
        Some(other) => {
            return Err(cx.invalid(
                &path("rates_relative_to"),
                format!("`{other}` is not a rates frame: use \"inertial\" or \"earth\" (the rotating central body)"),
            ))
        }
    };
    let aero = match &r.aero {
        None => AeroMoments::none(),
        Some(a) => {
            let apath = |k: &'static str| ["vehicle", name, "rigid_body", "aero", k];
            let length = |k: &'static str, v: Option<f64>| {
                cx.check(&apath(k), v.unwrap_or(0.0), |x| x >= 0.0, "must not be negative (m)")
            };
            let coeff = |k: &'static str, q: &Option<QuantityInput>| match q {
                None => Ok(Quantity::Constant(0.0)),
                Some(q) => quantity(cx, &apath(k), q),
            };
            let deriv = |k: &'static str, v: Option<f64>| cx.check(&apath(k), v.unwrap_or(0.0), |_| true, "");
            AeroMoments {
                span_m: length("span_m", a.span_m)?,
                chord_m: length("chord_m", a.chord_m)?,
                cl: coeff("cl", &a.cl)?,
                cm: coeff("cm", &a.cm)?,
                cn: coeff("cn", &a.cn)?,
                clp_per_rad: deriv("clp_per_rad", a.clp_per_rad)?,
                clr_per_rad: deriv("clr_per_rad", a.clr_per_rad)?,
                cmq_per_rad: deriv("cmq_per_rad", a.cmq_per_rad)?,
                cm_alpha_dot_per_rad: deriv("cm_alpha_dot_per_rad", a.cm_alpha_dot_per_rad)?,
                cnp_per_rad: deriv("cnp_per_rad", a.cnp_per_rad)?,
                cnr_per_rad: deriv("cnr_per_rad", a.cnr_per_rad)?,
            }
        }
    };
    let autopilot = r.autopilot.as_ref().map(|a| resolve_autopilot(cx, name, a)).transpose()?;
    let cfg = RigidBodyConfig {
        inertia,
        aero,
        initial: InitialRotation { euler_ned_rad, rates_rad_s: rates.into(), rates_relative_to },
        autopilot,
    };
    let mut at_start = |v: Var| match v {
        Var::Mass => mass_kg,
        Var::Propellant => propellant_kg,
        _ => 0.0,
    };
    cfg.check(mass_kg, &mut at_start).map_err(|e| cx.invalid(&["vehicle", name, "rigid_body"], e.to_string()))?;
    Ok(cfg)
}
