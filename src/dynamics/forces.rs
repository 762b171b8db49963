//! The force models of a phase, built once at phase start from its `ForceConfig`, and the
//! run-wide context they share (ephemeris, frame rotation, epoch).

use crate::body::{CentralBody, SpinAxes};
use crate::env::atmosphere::{self, Atmosphere, AtmosphereError, Profiles, TabulatedAtmosphere, Wind, WindProfile};
use crate::env::ephemeris::{AnalyticSunMoon, Body, Ephemeris, EphemerisError, SpkEphemeris};
use crate::env::gravity::{
    third_body_acceleration, GravityError, GravityField, GravitySpec, MoonTriaxial, PointMass, Zonal,
};
use crate::env::radiation::{Occulter, RadiationError, ShadowModel, SolarRadiation, SrpGeometry};
use crate::frame::{B1950Realisation, FrameError, InertialFrame, InertialFrames};
use crate::mission::Mission;
use crate::phase::{AltitudeTable, ForceConfig, GravityConfig, WindConfig};
use crate::table::{Table, TableError};
use crate::vars::sample::Air;
use nalgebra::{Matrix3, Vector3};

/// Why the forces of a phase could not be built or evaluated.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// The gravity model could not be built.
    #[error("gravity model")]
    Gravity(#[from] GravityError),
    /// The atmosphere model could not be built or evaluated.
    #[error("atmosphere model")]
    Atmosphere(#[from] AtmosphereError),
    /// The ephemeris could not be loaded or evaluated.
    #[error("ephemeris")]
    Ephemeris(#[from] EphemerisError),
    /// A frame rotation could not be built.
    #[error("frames")]
    Frame(#[from] FrameError),
    /// Solar radiation pressure settings are invalid.
    #[error("solar radiation pressure")]
    Radiation(#[from] RadiationError),
    /// A table (wind, atmosphere) could not be built.
    #[error("table")]
    Table(#[from] TableError),
    /// The mass properties of a 6DOF phase are not physical.
    #[error("mass properties")]
    Inertia(#[from] crate::dynamics::rigid_body::InertiaError),
    /// A wind table gave a non-finite value (altitude outside the table?).
    #[error("wind table gave a non-finite value at altitude {alt_m} m")]
    Wind {
        /// Altitude, m.
        alt_m: f64,
    },
}

/// What all phases of a run share: the ephemeris, the rotation from J2000 to the integration
/// frame, the epoch in TDB and the body the frame is centred on.
pub struct RunContext {
    /// Source of third-body positions (J2000/ICRF axes).
    pub ephemeris: Box<dyn Ephemeris>,
    /// J2000 → integration frame.
    pub j2000_to_frame: Matrix3<f64>,
    /// TDB seconds past J2000 at T = 0 (TDB − TT periodic terms below 2 ms are neglected in t).
    pub tdb0_s: f64,
    /// The central body: third-body and Sun positions are taken relative to it.
    pub central: Body,
}

impl RunContext {
    /// Build the context of a mission: load its SPK kernel if it names one.
    pub fn new(mission: &Mission) -> Result<Self, DynamicsError> {
        let ephemeris: Box<dyn Ephemeris> = match &mission.spk_path {
            Some(p) => Box::new(SpkEphemeris::load(p)?),
            None => Box::new(AnalyticSunMoon),
        };
        let mut frames = InertialFrames::new(B1950Realisation::Fk4);
        if mission.frame == InertialFrame::Greenwich {
            frames = frames.with_greenwich_at(&mission.epoch, 0.0)?;
        }
        let j2000_to_frame = *frames.rotation(InertialFrame::J2000, mission.frame)?.matrix();
        let tdb0_s = crate::time::tdb_s_past_j2000(&mission.epoch);
        let central = mission.body.id;
        // Every body a phase needs must be reachable from the central body: fail here, at setup,
        // with the ephemeris's reason (e.g. mars needs an SPK kernel), not at the first step.
        for phase in &mission.phases {
            let srp = phase.forces.srp.as_ref().map(|_| [Body::Sun, shadowing_body(central)]);
            for &b in phase.forces.third_bodies.iter().chain(srp.iter().flatten()) {
                ephemeris.position_m(b, central, tdb0_s)?;
            }
        }
        Ok(RunContext { ephemeris, j2000_to_frame, tdb0_s, central })
    }

    /// Position of `body` relative to the central body at `t_s` after T = 0, integration
    /// frame, m.
    #[inline]
    pub fn centered_m(&self, body: Body, t_s: f64) -> Result<Vector3<f64>, EphemerisError> {
        Ok(self.j2000_to_frame * self.ephemeris.position_m(body, self.central, self.tdb0_s + t_s)?)
    }

    /// Position of `body` relative to the Earth at `t_s` after T = 0, integration frame, m.
    #[inline]
    pub fn geocentric_m(&self, body: Body, t_s: f64) -> Result<Vector3<f64>, EphemerisError> {
        Ok(self.j2000_to_frame * self.ephemeris.position_m(body, Body::Earth, self.tdb0_s + t_s)?)
    }
}

/// Central-body gravity, dispatched without a virtual call for the common models.
pub enum CentralGravity {
    /// No gravity.
    None,
    /// μ/r².
    Point(PointMass),
    /// Zonal J2–J4; axisymmetric about z, so evaluated directly in inertial axes.
    Zonal(Zonal),
    /// Any other field, evaluated in body-fixed axes.
    Field(Box<dyn GravityField>),
}

impl CentralGravity {
    /// Acceleration in the integration frame (m/s²) at inertial position `r_m` and time `t_s`.
    #[inline]
    pub fn acceleration(&self, t_s: f64, r_m: &Vector3<f64>, body: &CentralBody) -> Vector3<f64> {
        match self {
            CentralGravity::None => Vector3::zeros(),
            CentralGravity::Point(g) => g.acceleration(r_m),
            CentralGravity::Zonal(g) => g.acceleration(r_m),
            CentralGravity::Field(g) => {
                if let SpinAxes::FrameZ = body.rotation.axes {
                    let r_bf = body.rotation.to_body_fixed(t_s, r_m);
                    return body.rotation.to_inertial(t_s, &g.acceleration(&r_bf));
                }
                // One orientation evaluation (the Moon's libration series) for both directions.
                let m = body.rotation.inertial_to_body(t_s);
                m.transpose() * g.acceleration(&(m * r_m))
            }
        }
    }
}

/// A perturbing body.
pub struct ThirdBody {
    /// Which body.
    pub body: Body,
    /// Its gravitational parameter, m³/s².
    pub mu_m3_s2: f64,
}

/// The force models active in a phase.
pub struct Forces {
    /// Central-body gravity.
    pub gravity: CentralGravity,
    /// Atmosphere for drag and air data (`None`: vacuum).
    pub atmosphere: Option<Box<dyn Atmosphere>>,
    /// Whether drag acts.
    pub drag: bool,
    /// Whether the air co-rotates with the body.
    pub corotating: bool,
    /// Wind relative to the body, NED.
    pub wind: Wind,
    /// Perturbing bodies.
    pub third_bodies: Vec<ThirdBody>,
    /// Solar radiation pressure.
    pub srp: Option<SolarRadiation>,
}

impl Forces {
    /// Ambient air at geodetic altitude `alt_m`: zero above the model's top, an error below its
    /// bottom (the vehicle has gone underground of the model).
    #[inline]
    pub fn air(&self, alt_m: f64) -> Result<Air, AtmosphereError> {
        let Some(atm) = &self.atmosphere else { return Ok(Air::default()) };
        if alt_m > atm.valid_range_m().1 {
            return Ok(Air::default());
        }
        let s = atm.state(alt_m)?;
        Ok(Air {
            temperature_k: s.temperature_k,
            pressure_pa: s.pressure_pa,
            density_kg_m3: s.density_kg_m3,
            speed_of_sound_m_s: s.speed_of_sound_m_s,
        })
    }

    /// Third-body accelerations (with the indirect term) at `r_m`, integration frame, m/s².
    #[inline]
    pub fn third_body_accel(
        &self,
        ctx: &RunContext,
        t_s: f64,
        r_m: &Vector3<f64>,
    ) -> Result<Vector3<f64>, EphemerisError> {
        let mut a = Vector3::zeros();
        for tb in &self.third_bodies {
            let rb = ctx.centered_m(tb.body, t_s)?;
            a += third_body_acceleration(tb.mu_m3_s2, r_m, &rb);
        }
        Ok(a)
    }

    /// Solar radiation pressure acceleration at (`r_m`, `v_m_s`) for a vehicle of `mass_kg`.
    pub fn srp_accel(
        &self,
        ctx: &RunContext,
        body: &CentralBody,
        t_s: f64,
        r_m: &Vector3<f64>,
        v_m_s: &Vector3<f64>,
        mass_kg: f64,
    ) -> Result<Vector3<f64>, DynamicsError> {
        let Some(srp) = &self.srp else { return Ok(Vector3::zeros()) };
        let r_sun = ctx.centered_m(Body::Sun, t_s)?;
        let other = shadowing_body(ctx.central);
        let occulters = [
            Occulter { center_m: Vector3::zeros(), radius_m: body.ellipsoid.a_m },
            Occulter { center_m: ctx.centered_m(other, t_s)?, radius_m: other.mean_radius_m() },
        ];
        // The central body's heliocentric velocity, for the Poynting–Robertson term only.
        let v_rel_sun = if srp.poynting_robertson {
            let dt = 60.0;
            let v_central = -(ctx.centered_m(Body::Sun, t_s + dt)? - ctx.centered_m(Body::Sun, t_s - dt)?) / (2.0 * dt);
            v_m_s + v_central
        } else {
            *v_m_s
        };
        // About the Sun itself there is no shadow to cast.
        let occulters = if ctx.central == Body::Sun { &occulters[..0] } else { &occulters[..] };
        let g = SrpGeometry { r_sat_m: *r_m, r_sun_m: r_sun, v_sat_rel_sun_m_s: v_rel_sun, occulters };
        Ok(srp.acceleration(&g, mass_kg)?.accel_m_s2)
    }
}

/// The second body whose shadow solar radiation pressure accounts for, besides the central
/// body: the Moon, or the Earth when the Moon is central.
fn shadowing_body(central: Body) -> Body {
    if central == Body::Moon {
        Body::Earth
    } else {
        Body::Moon
    }
}

/// A closure over a validated altitude table (argument: geometric altitude, m).
fn altitude_fn(spec: &AltitudeTable) -> Result<atmosphere::AltitudeFn, TableError> {
    let t = Table::from_spec(spec)?;
    Ok(Box::new(move |alt_m| t.eval(&[alt_m]).unwrap_or(f64::NAN)))
}

fn opt_fn(spec: &Option<AltitudeTable>) -> Result<Option<atmosphere::AltitudeFn>, TableError> {
    spec.as_ref().map(altitude_fn).transpose()
}

/// Build the force models of a phase about `body`.
pub fn build_forces(cfg: &ForceConfig, body: &CentralBody) -> Result<Forces, DynamicsError> {
    let gravity = match &cfg.gravity {
        GravityConfig::None => CentralGravity::None,
        GravityConfig::Point => CentralGravity::Point(PointMass::new(body.mu_m3_s2)?),
        GravityConfig::Zonal { j, r_ref_m } => {
            let zonal = Zonal::new(body.mu_m3_s2, *r_ref_m, *j)?;
            // Axisymmetric about the spin axis: in inertial axes only when that is the frame's z.
            match body.rotation.axes {
                SpinAxes::FrameZ => CentralGravity::Zonal(zonal),
                _ => CentralGravity::Field(Box::new(zonal)),
            }
        }
        GravityConfig::Triaxial { c20, c22, r_ref_m } => {
            CentralGravity::Field(Box::new(MoonTriaxial::new(body.mu_m3_s2, *r_ref_m, *c20, *c22)?))
        }
        GravityConfig::Harmonics { field, degree, order } => {
            let spec = GravitySpec::Harmonics { model: field.clone(), degree: *degree, order: Some(*order) };
            CentralGravity::Field(spec.build()?)
        }
    };
    let a = &cfg.atmosphere;
    let base: Box<dyn Atmosphere> = if a.model == "exponential" || a.model == "none" {
        Box::new(atmosphere::Exponential::new(a.rho0_kg_m3, a.scale_height_m, a.ref_alt_m, 288.15)?)
    } else {
        atmosphere::model_by_name(&a.model)?
    };
    let t = &a.tables;
    let any_table = t.temperature_k.is_some()
        || t.pressure_pa.is_some()
        || t.density_kg_m3.is_some()
        || t.speed_of_sound_m_s.is_some();
    let atmosphere: Box<dyn Atmosphere> = if any_table {
        let profiles = Profiles {
            temperature_k: opt_fn(&t.temperature_k)?,
            pressure_pa: opt_fn(&t.pressure_pa)?,
            density_kg_m3: opt_fn(&t.density_kg_m3)?,
            speed_of_sound_m_s: opt_fn(&t.speed_of_sound_m_s)?,
        };
        Box::new(TabulatedAtmosphere::new(base, profiles))
    } else {
        base
    };
    let wind = match &cfg.wind {
        WindConfig::None => Wind::None,
        WindConfig::Constant(ned) => Wind::Constant { ned_m_s: *ned },
        WindConfig::Tables(w) => {
            Wind::Profile(WindProfile::new(opt_fn(&w.north_m_s)?, opt_fn(&w.east_m_s)?, opt_fn(&w.down_m_s)?))
        }
    };
    let third_bodies = cfg.third_bodies.iter().map(|&b| ThirdBody { body: b, mu_m3_s2: b.gm_m3_s2() }).collect();
    let srp = match &cfg.srp {
        None => None,
        Some(s) => {
            let mut r = SolarRadiation::new(s.cr, s.area_m2)?;
            r.shadow = match s.shadow.as_str() {
                "none" => ShadowModel::None,
                "cylindrical" => ShadowModel::Cylindrical,
                _ => ShadowModel::Conical,
            };
            r.poynting_robertson = s.poynting_robertson;
            Some(r)
        }
    };
    Ok(Forces {
        gravity,
        atmosphere: (a.model != "none" || any_table).then_some(atmosphere),
        drag: cfg.drag,
        corotating: cfg.corotating_atmosphere,
        wind,
        third_bodies,
        srp,
    })
}
