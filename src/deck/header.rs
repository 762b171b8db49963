//! The header print: the fully resolved deck (defaults included) in readable form.

use crate::integrate::StepControl;
use crate::mission::{InitialState, Mission};
use crate::phase::{GravityConfig, MassChange};
use std::fmt::Write;

/// The resolved mission as readable text, every default shown.
pub fn header_print(m: &Mission) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "MATS mission `{}`", m.name);
    let _ = writeln!(s, "  epoch (T = 0)        {}", m.epoch_text);
    let _ = writeln!(s, "  integration frame    {}", m.frame.name());
    let b = &m.body;
    let _ = writeln!(s, "  central body         {}", b.name);
    let _ = writeln!(s, "    mu                 {:e} m^3/s^2", b.mu_m3_s2);
    let _ = writeln!(s, "    equatorial radius  {} m", b.ellipsoid.a_m);
    let inv_f =
        if b.ellipsoid.flattening > 0.0 { format!("1/{}", 1.0 / b.ellipsoid.flattening) } else { "0 (sphere)".into() };
    let _ = writeln!(s, "    flattening         {inv_f}");
    let _ = writeln!(s, "    rotation rate      {:e} rad/s", b.rotation.rate_rad_s);
    let _ = writeln!(s, "    meridian at T = 0  {} deg", b.rotation.theta0_rad.to_degrees());
    let _ = writeln!(s, "  max phase changes    {}", m.max_phase_changes);
    let names = |vs: &[crate::vars::Var]| vs.iter().map(|v| v.name()).collect::<Vec<_>>().join(", ");
    let _ = writeln!(s, "  print list           {}", names(&m.output.print));
    if !m.output.csv_extra.is_empty() {
        let _ = writeln!(s, "  extra csv columns    {}", names(&m.output.csv_extra));
    }
    if !m.overrides.is_empty() {
        let _ = writeln!(s, "  overrides            {}", m.overrides.join(" "));
    }
    for v in &m.vehicles {
        let _ = writeln!(s, "\nVehicle `{}`", v.name);
        let _ = writeln!(s, "  mass                 {} kg", v.mass_kg);
        let _ = writeln!(s, "  reference area       {} m^2", v.area_m2);
        let cd = match &v.cd {
            crate::vehicle::Quantity::Constant(c) => c.to_string(),
            crate::vehicle::Quantity::Table { args, .. } => {
                format!("table of {}", args.iter().map(|a| a.name()).collect::<Vec<_>>().join(", "))
            }
        };
        let _ = writeln!(s, "  drag coefficient     {cd}");
        let _ = writeln!(s, "  first phase          {}", v.first_phase);
        let init = match &v.initial {
            InitialState::Cartesian { r_m, v_m_s } => format!(
                "cartesian r = [{}, {}, {}] m, v = [{}, {}, {}] m/s",
                r_m.x, r_m.y, r_m.z, v_m_s.x, v_m_s.y, v_m_s.z
            ),
            InitialState::Keplerian(e) => format!(
                "keplerian a = {} m, e = {}, i = {} deg, raan = {} deg, argp = {} deg, ta = {} deg",
                e.sma_m,
                e.ecc,
                e.inc_rad.to_degrees(),
                e.raan_rad.to_degrees(),
                e.argp_rad.to_degrees(),
                e.ta_rad.to_degrees()
            ),
            InitialState::Geodetic { lat_rad, lon_rad, alt_m, speed_m_s, fpa_rad, az_rad, inertial } => format!(
                "geodetic lat = {} deg, lon = {} deg, alt = {} m, {} speed = {} m/s, fpa = {} deg, az = {} deg",
                lat_rad.to_degrees(),
                lon_rad.to_degrees(),
                alt_m,
                if *inertial { "inertial" } else { "Earth-relative" },
                speed_m_s,
                fpa_rad.to_degrees(),
                az_rad.to_degrees()
            ),
            InitialState::Pad { lat_rad, lon_rad, alt_m, azimuth_rad } => format!(
                "launch pad lat = {} deg, lon = {} deg, alt = {} m, firing azimuth = {} deg",
                lat_rad.to_degrees(),
                lon_rad.to_degrees(),
                alt_m,
                azimuth_rad.to_degrees()
            ),
            InitialState::FromVehicle { vehicle, phase } => {
                format!("separates from `{}` at the start of its phase {phase}", m.vehicles[*vehicle].name)
            }
            InitialState::Restore(r) => format!(
                "restored from the end of phase {} of `{}` in mission `{}` at t = {} s",
                r.phase, r.vehicle, r.mission, r.t_s
            ),
        };
        let _ = writeln!(s, "  initial state        {init}");
        if let Some(rb) = &v.rigid_body {
            let i = &rb.inertia;
            let inertia = if i.is_constant() {
                let t = i.tensor(&mut |_| 0.0);
                format!(
                    "Ixx {} Iyy {} Izz {} Ixy {} Ixz {} Iyz {} kg m^2",
                    t[(0, 0)],
                    t[(1, 1)],
                    t[(2, 2)],
                    -t[(0, 1)],
                    -t[(0, 2)],
                    -t[(1, 2)]
                )
            } else {
                "tables".into()
            };
            let _ = writeln!(s, "  rigid body           {inertia}");
            let att = match rb.initial.euler_ned_rad {
                Some(e) => format!(
                    "yaw {} pitch {} roll {} deg from NED",
                    e[0].to_degrees(),
                    e[1].to_degrees(),
                    e[2].to_degrees()
                ),
                None => "from the launch frame".into(),
            };
            let w = rb.initial.rates_rad_s.map(f64::to_degrees);
            let _ = writeln!(
                s,
                "  initial rotation     {att}; rates {w:?} deg/s relative to {:?}",
                rb.initial.rates_relative_to
            );
            if let Some(ap) = &rb.autopilot {
                let limit = match ap.max_moment_body_nm {
                    Some(m) => format!("limits {} {} {} N m", m.x, m.y, m.z),
                    None => "no moment limit".into(),
                };
                let _ = writeln!(
                    s,
                    "  autopilot            bandwidth {} rad/s, damping {}, {limit}",
                    ap.bandwidth_rad_s, ap.damping
                );
            }
        }
        if v.ablation.is_some() {
            let _ = writeln!(s, "  ablation             tables (in phases with ablation on)");
        }
    }
    for st in &m.stations {
        let g = &st.geodetic;
        let _ = writeln!(
            s,
            "\nStation `{}`\n  position             lat {} deg, lon {} deg, alt {} m; sees above {} deg",
            st.name,
            g.lat_rad.to_degrees(),
            g.lon_rad.to_degrees(),
            g.alt_m,
            st.min_elevation_rad.to_degrees()
        );
    }
    for p in &m.phases {
        let _ = writeln!(s, "\nPhase {} (vehicle `{}`)", p.id, m.vehicles[p.vehicle].name);
        let _ = writeln!(s, "  integrator           {}", p.method);
        let dof = if p.six_dof { "6 (rigid body)" } else { "3 (point mass)" };
        let extra = if p.variational { ", with the variational equations (STM)" } else { "" };
        let _ = writeln!(s, "  degrees of freedom   {dof}{extra}");
        if p.six_dof && p.gravity_gradient_torque {
            let _ = writeln!(s, "  gravity gradient     torque of the central body on the rigid body");
        }
        if p.ablation {
            let _ = writeln!(s, "  ablation             on");
        }
        if let Some(a) = &p.attitude_init {
            let _ = writeln!(s, "  attitude at start    {a:?}");
        }
        let step = match p.step {
            StepControl::Fixed { step_s } => format!("fixed {step_s} s"),
            StepControl::Variable { initial_step_s, min_step_s, max_step_s, rel_tol, abs_tol } => {
                format!("variable, initial {initial_step_s} s, min {min_step_s} s, max {max_step_s} s, rel_tol {rel_tol:e}, abs_tol {abs_tol:e}")
            }
        };
        let _ = writeln!(s, "  step control         {step}");
        let pi = p.print_interval_s.map_or("phase boundaries only".into(), |x| format!("{x} s"));
        let _ = writeln!(s, "  print interval       {pi}");
        for c in &p.criteria_text {
            let _ = writeln!(s, "  end when             {c}");
        }
        let _ =
            writeln!(s, "  event tolerance      {:e} s, check interval {} s", p.event_tol_s, p.max_check_interval_s);
        match p.mass_change {
            Some(MassChange::SetKg(x)) => {
                let _ = writeln!(s, "  at start             set mass {x} kg");
            }
            Some(MassChange::JettisonKg(x)) => {
                let _ = writeln!(s, "  at start             jettison {x} kg");
            }
            None => {}
        }
        let g = match &p.forces.gravity {
            GravityConfig::None => "none".to_owned(),
            GravityConfig::Point => "point mass".to_owned(),
            GravityConfig::Zonal { j, r_ref_m } => {
                format!("zonal J2 = {:e}, J3 = {:e}, J4 = {:e}, R = {r_ref_m} m", j[0], j[1], j[2])
            }
            GravityConfig::Harmonics { field, degree, order, .. } => {
                format!("spherical harmonics `{field}` {degree} x {order}")
            }
            GravityConfig::Triaxial { c20, c22, r_ref_m } => {
                format!("triaxial C20 = {c20:e}, C22 = {c22:e}, R = {r_ref_m} m (body-fixed)")
            }
        };
        let _ = writeln!(s, "  gravity              {g}");
        let a = &p.forces.atmosphere;
        let atm = if a.model == "exponential" {
            format!("exponential rho0 = {} kg/m^3, H = {} m, h0 = {} m", a.rho0_kg_m3, a.scale_height_m, a.ref_alt_m)
        } else {
            a.model.clone()
        };
        let _ = writeln!(
            s,
            "  atmosphere           {atm}{}",
            if p.forces.corotating_atmosphere { ", co-rotating" } else { ", inertial" }
        );
        let _ = writeln!(s, "  drag                 {}", if p.forces.drag { "on" } else { "off" });
        if let Some(sp) = p.special {
            let _ = writeln!(
                s,
                "  special series       phases {}..={} from this phase's end, then its state is restored",
                sp.first, sp.through
            );
        }
        if let Some(r) = p.repeat {
            let _ = writeln!(s, "  repeat               phases {}..={} x {}", p.id, r.through, r.count);
        }
        let _ = writeln!(s, "  next phase           {}", p.next.map_or("end of flight".into(), |n| n.to_string()));
    }
    s
}
